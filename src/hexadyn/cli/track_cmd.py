"""``hexadyn track PRESET``: closed-loop trajectory tracking, one command for every mechanism.

::

    hexadyn track PRESET [--trajectory circle|sine|step|ellipse|FILE]
                         [--controller pd|ctc|lqr] [--model full|planar|planar-on-full]
                         [--scale s] [--rate Hz] [--duration T] [--out DIR]
    hexadyn track PRESET --move DX DY DZ DGAMMA DBETA DALPHA
                         [--speed-limit m/s] [--voltage-limit V] [--deg]

Defaults depend on the preset: ``liu2012`` ellipse, ctc, full; ``yildiz2012`` circle, ctc.
The run is dispatched on the platform's leg kind (:data:`TRACKERS`): PSS legs → the 3-2-1
platform (:mod:`hexadyn.control.liu321`); UPS legs → the Stewart platform
(:func:`hexadyn.control.closed_loop.track`).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

import numpy as np

from hexadyn.cli.common import add_force_argument, check_outputs, load_platform_arg
from hexadyn.control.closed_loop import TRACK_BYTES_PER_SAMPLE, default_circle, track
from hexadyn.control.estimation import kalman_controller
from hexadyn.control.liu321 import (
    NOMINAL_SCALE,
    initial_coordinates,
    run_tracking,
    scaled_ellipse,
)
from hexadyn.control.moves import point_to_point
from hexadyn.control.plots import plot_errors, plot_inputs, plot_tracking, plot_voltages
from hexadyn.control.sensors import Sensors
from hexadyn.control.tracking import design_gains
from hexadyn.control.trajectories import Ellipse, Sampled, Sinusoid, StepReference, circle
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.errors import HexadynError, ParameterError
from hexadyn.geometry.platform import Platform
from hexadyn.output_files import atomic_path
from hexadyn.pose import Pose
from hexadyn.simulation.arguments import MAX_MEMORY_GIB, MAX_STEPS, check_resources
from hexadyn.simulation.derived_problem import uses_derived

TRAJECTORIES = ("circle", "sine", "step", "ellipse")
#: the control rate of a model with another actuator when --rate is not given, Hz
DERIVED_RATE = 1000.0
CONTROLLERS = ("pd", "ctc", "lqr")

#: the gain design of the Stewart platform's ctc and pd when --omega-n / --zeta are not
#: given: the API's (ComputedTorque's design_gains(20, 1), JointPD's omega_n = 20)
UPS_OMEGA_N = 20.0
#: the same for the 3-2-1 platform (:func:`hexadyn.control.liu321.run_tracking`)
PSS_OMEGA_N = 10.0
#: the output spacing of a continuous 3-2-1 run (run_tracking's dt_out), s
PSS_DT_OUT = 0.01

#: per-preset defaults; platforms not named here use :data:`KIND_DEFAULTS` by leg kind
DEFAULTS: dict[str, dict[str, object]] = {
    "liu2012": {"trajectory": "ellipse", "controller": "ctc", "model": "full", "duration": 20.0},
    "yildiz2012": {"trajectory": "circle", "controller": "ctc"},
}
KIND_DEFAULTS: dict[str, dict[str, object]] = {
    "pss": DEFAULTS["liu2012"],
    "ups": DEFAULTS["yildiz2012"],
}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "track",
        help="closed-loop trajectory tracking (summary, CSV and plots)",
        description=__doc__.split("\n\n")[0],
    )
    p.add_argument("platform", help="preset name (liu2012, yildiz2012, ...) or TOML file")
    p.add_argument(
        "--trajectory",
        default=None,
        help="circle | sine | step | ellipse | a CSV file (columns t,x,y,z,gamma,beta,alpha); "
        "default per preset",
    )
    p.add_argument("--controller", choices=CONTROLLERS, default=None, help="default per preset")
    p.add_argument(
        "--model",
        choices=("full", "planar", "planar-on-full"),
        default=None,
        help="3-2-1 only: 6-DOF model, the planar model, or the planar controller on the "
        "6-DOF plant (unstable; docs/orthogonal.md)",
    )
    p.add_argument("--scale", type=float, default=None, help="trajectory scale s (3-2-1: 0.05)")
    p.add_argument("--rate", type=float, default=None, help="zero-order-hold control rate, Hz")
    p.add_argument("--duration", type=float, default=None, help="run length, s")
    p.add_argument("--out", default=None, help="folder for tracking.csv and the plots")
    add_force_argument(p)
    p.add_argument(
        "--omega-n",
        type=float,
        default=None,
        help="gain design ω_n, rad/s (default: the API's, 20 for the Stewart platform's "
        "ctc and pd, 10 for the 3-2-1 platform)",
    )
    p.add_argument("--zeta", type=float, default=1.0, help="gain design damping ratio")
    p.add_argument("--pid", action="store_true", help="PID outer loop (triple pole at -ω_n)")
    p.add_argument("--noise", type=float, default=0.0, help="position noise σ (m, rad); --rate")
    p.add_argument(
        "--encoder-resolution", type=float, default=0.0, metavar="M",
        help="Stewart, --rate: leg-length encoder quantisation step, m",
    )  # fmt: skip
    p.add_argument(
        "--encoder-noise", type=float, default=0.0, metavar="M",
        help="Stewart, --rate: encoder noise σ, m (instead of --noise)",
    )  # fmt: skip
    p.add_argument(
        "--delay", type=int, default=None, metavar="SAMPLES",
        help="Stewart, --rate: measurement delay in samples (default 1 with encoders)",
    )  # fmt: skip
    p.add_argument(
        "--ekf", action="store_true",
        help="Stewart, --rate, encoders: feed the controller the extended Kalman filter's "
        "estimate (with lqr: LQG)",
    )  # fmt: skip
    p.add_argument(
        "--max-memory",
        type=float,
        default=MAX_MEMORY_GIB,
        metavar="GiB",
        help=f"refuse a run whose sample arrays exceed this, GiB (default {MAX_MEMORY_GIB:g})",
    )
    p.add_argument(
        "--max-steps",
        type=float,
        default=MAX_STEPS,
        help=f"refuse a sampled run of more RK4 sub-steps than this (default {MAX_STEPS:.0e})",
    )
    p.add_argument(
        "--plant-error",
        type=float,
        default=0.0,
        help="relative plant mass/inertia error, e.g. 0.2 for a 20 %% heavier plant",
    )
    p.add_argument(
        "--perturb",
        type=float,
        default=None,
        help="planar-on-full: initial out-of-plane offset in X, beta, alpha (m, rad); default 1e-3",
    )
    p.add_argument(
        "--move",
        nargs=6,
        type=float,
        default=None,
        metavar=("DX", "DY", "DZ", "DGAMMA", "DBETA", "DALPHA"),
        help="Stewart platform: track the minimum-time move from home to home + this offset "
        "(m, rad; --deg for degrees) within --speed-limit / --voltage-limit",
    )
    p.add_argument("--deg", action="store_true", help="--move angles in degrees")
    p.add_argument(
        "--speed-limit",
        type=float,
        default=None,
        help="--move: leg speed limit, m/s (default the rig's [actuator] speed_max)",
    )
    p.add_argument(
        "--voltage-limit",
        type=float,
        default=None,
        help="--move: voltage limit, V (default the rig's [actuator] voltage_max)",
    )
    p.set_defaults(func=_track)


def defaults_for(plat: Platform) -> dict[str, object]:
    """The defaults of a platform: by preset name, else by leg kind."""
    return dict(DEFAULTS.get(plat.name, KIND_DEFAULTS.get(plat.legs.kind, {})))


def _track(args) -> int:
    plat = load_platform_arg(args.platform)
    runner = TRACKERS.get(plat.legs.kind)
    if args.move is None and (
        args.deg or args.speed_limit is not None or args.voltage_limit is not None
    ):
        raise ParameterError("--deg, --speed-limit and --voltage-limit go with --move")
    if args.move is not None and (
        plat.legs.kind != "ups" or args.trajectory is not None or args.scale is not None
    ):
        raise ParameterError(
            "--move is a Stewart-platform (UPS legs) reference; it replaces --trajectory "
            "and --scale"
        )
    if runner is None:
        raise HexadynError(f"tracking is not available for {plat.legs.kind!r} legs")
    return runner(plat, args, defaults_for(plat))


def _check_pid(args, controller: str) -> None:
    """``--pid`` adds the integral action of the computed-torque law only."""
    if args.pid and controller != "ctc":
        raise ParameterError(
            f"--pid adds an integral term to the computed-torque controller (ctc) only; "
            f"it has no effect with --controller {controller}"
        )


def _duration(args, default: float) -> float:
    """``--duration`` if given (it must be a finite time > 0 s), else ``default``."""
    if args.duration is None:
        return default
    duration = float(args.duration)
    if not (np.isfinite(duration) and duration > 0):
        raise ParameterError(f"duration must be > 0 s, got {args.duration:g} s (--duration)")
    return duration


# --------------------------------------------------------------------------- 3-2-1 (PSS)
def _pss_trajectory(name: str, scale: float):
    if name == "ellipse":
        return scaled_ellipse(scale), True
    if name == "circle":
        return circle(np.zeros(6), scale, 1 / (2 * np.pi), plane=(1, 2)), False
    if name == "sine":
        return Sinusoid([0, 2 * scale, 0, 0, 0, 0], 1.0), False
    if name == "step":
        return StepReference(np.zeros(6), [0, scale, scale, 0, 0, 0], t0=0.5, rise=1.0), False
    path = Path(name)
    if not path.exists():
        raise ParameterError(
            f"--trajectory {name!r} is neither one of {', '.join(TRAJECTORIES)} nor a file"
        )
    return Sampled.from_csv(path), False


def _check_out(args, figure: str) -> None:
    """Refuse existing outputs (unless --force) and an output that is the trajectory file,
    before any work (the files are then written atomically)."""
    if args.out:
        out = Path(args.out)
        names = ("tracking.csv", "tracking.png", "errors.png", figure)
        check_outputs([out / n for n in names], force=args.force, inputs=[args.trajectory])


def _save(fig, path: Path) -> None:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120, format="png")


def _check_pss_size(args, duration: float) -> None:
    """Refuse a 3-2-1 run whose samples (one per 1/rate s, else per 0.01 s: run_tracking's
    output spacing) would exceed --max-memory GiB or --max-steps, before any work."""
    step = 1.0 / args.rate if args.rate else PSS_DT_OUT
    samples = float(np.floor(duration / step)) + 2.0
    check_resources(
        f"tracking {duration:g} s sampled every {step:g} s",
        samples=samples,
        bytes_per_sample=TRACK_BYTES_PER_SAMPLE,
        steps=samples if args.rate else 0.0,
        max_memory=args.max_memory,
        max_steps=args.max_steps,
    )


def _track_pss(plat: Platform, args, defaults: dict) -> int:
    _check_out(args, "forces.png")
    if args.encoder_resolution or args.encoder_noise or args.delay is not None or args.ekf:
        raise ParameterError(
            "--encoder-resolution, --encoder-noise, --delay and --ekf are for the Stewart "
            "platform's compiled loop; the 3-2-1 platform has --noise"
        )
    traj_name = args.trajectory or defaults.get("trajectory", "ellipse")
    controller = args.controller or defaults.get("controller", "ctc")
    model = args.model or defaults.get("model", "full")
    scale = NOMINAL_SCALE if args.scale is None else args.scale
    duration = _duration(args, float(defaults.get("duration", 20.0)))
    if controller == "lqr":
        raise ParameterError(
            "controller 'lqr' is not available for the 3-2-1 platform; use ctc (computed "
            "torque) or pd (drive-space PD with gravity compensation)"
        )
    _check_pid(args, controller)
    if args.perturb is not None and model != "planar-on-full":
        raise ParameterError(
            f"--perturb sets the out-of-plane offset of --model planar-on-full; it has no "
            f"effect with --model {model}"
        )
    _check_pss_size(args, duration)
    traj, is_ellipse = _pss_trajectory(traj_name, scale)
    q0 = None
    if model == "planar-on-full":
        d = 1e-3 if args.perturb is None else args.perturb
        q0 = initial_coordinates(scale) if is_ellipse else traj.coordinates(0.0).copy()
        q0[[0, 4, 5]] = d
    res = run_tracking(
        plat,
        model=model,
        controller=controller,
        trajectory=None if is_ellipse else traj,
        scale=scale,
        duration=duration,
        q0=q0,
        omega_n=PSS_OMEGA_N if args.omega_n is None else args.omega_n,
        zeta=args.zeta,
        integral=args.pid,
        rate=args.rate,
        noise=args.noise,
        plant_error=args.plant_error,
    )
    setup = res.info["setup"]
    print(
        f"hexadyn track {plat.name}: trajectory {traj_name} (scale s = {scale:g}), model "
        f"{model}, controller {controller}, {setup.gains.describe()}"
    )
    sampling = f"zero-order hold at {args.rate:g} Hz" if args.rate else "continuous"
    print(
        f"  {sampling}; position noise {args.noise:g}; plant mass/inertia error "
        f"{100 * args.plant_error:+g} %; duration {duration:g} s"
    )
    t_from = res.t[-1] - 2 * np.pi if res.t[-1] > 4 * np.pi else 0.7
    t_from = min(t_from, float(res.t[-1]))
    print(f"  errors over t >= {t_from:.3g} s:")
    for line in res.summary(t_from).splitlines():
        print("  " + line)
    print(f"  max rod tilt {res.info['max_tilt_deg']:.1f} deg")
    if "out_of_plane" in res.info:
        print("  " + res.info["out_of_plane"].summary())
        if "measured_growth_rate" in res.info:
            print(
                f"  measured growth of max|X, beta, alpha| in this run: "
                f"{res.info['measured_growth_rate']:.3g} 1/s"
            )
    if args.out:
        title = f"{plat.name}: {traj_name}, {model}, {controller}"
        _write_outputs(res, Path(args.out), title)
        import matplotlib.pyplot as plt

        fig = plot_inputs(res, title=f"drive forces ({title})")
        _save(fig, Path(args.out) / "forces.png")
        plt.close(fig)
    return 0


def _write_outputs(res, out: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    res.to_csv(out / "tracking.csv")
    fig = plot_tracking(res, title=f"tracking ({title})")
    _save(fig, out / "tracking.png")
    plt.close(fig)
    fig = plot_errors(res, title=f"tracking error ({title})")
    _save(fig, out / "errors.png")
    plt.close(fig)
    print(f"  wrote {out / 'tracking.csv'}, {out / 'tracking.png'}, {out / 'errors.png'}")


# --------------------------------------------------------------------------- Stewart (UPS)
def _ups_trajectory(name: str, plat: Platform, scale: float, model):
    home = plat.home
    q0 = np.r_[home.position, home.angles()]
    if name == "circle":
        return default_circle(model, radius=0.02 * scale, frequency=0.5)
    if name == "ellipse":
        return Ellipse(q0, [0, 0.01 * scale, 0, 0, 0, 0], [0.02 * scale, 0, 0, 0, 0, 0], np.pi)
    if name == "sine":
        return Sinusoid([0, 0, 0.01 * scale, 0, 0, 0], 2 * np.pi * 0.5, offset=q0)
    if name == "step":
        return StepReference(q0, q0 + [0, 0, 0.005 * scale, 0, 0, 0], t0=0.2, rise=0.5)
    path = Path(name)
    if not path.exists():
        raise ParameterError(
            f"--trajectory {name!r} is neither one of {', '.join(TRAJECTORIES)} nor a file"
        )
    return Sampled.from_csv(path)


def _ups_move(args, plat: Platform, model):
    """The minimum-time move of ``--move`` (:func:`hexadyn.point_to_point`) and its name."""
    d = np.asarray(args.move, dtype=float)
    if not np.all(np.isfinite(d)):
        raise ParameterError(f"--move offsets must be finite, got {d.tolist()}")
    if args.deg:
        d[3:] = np.radians(d[3:])
    home = plat.home
    end = Pose.from_angles(home.position + d[:3], home.angles() + d[3:])
    move = point_to_point(
        model, home, end, speed_limit=args.speed_limit, voltage_limit=args.voltage_limit
    )
    peaks = f"peak leg speed {move.peak_speed:.4g} m/s" + (
        "" if move.peak_voltage is None else f", peak voltage {move.peak_voltage:.4g} V"
    )
    return move, f"minimum-time move of {move.duration:.6g} s ({move.binding} limit binds; {peaks})"


def _ups_gains(args, controller: str) -> tuple[dict, str]:
    """The controller keywords of ``--omega-n`` / ``--zeta`` (default: the API's ω_n =
    20 rad/s, ζ = 1) and the gains in words for the header."""
    omega_n = UPS_OMEGA_N if args.omega_n is None else float(args.omega_n)
    if controller == "ctc":
        gains = design_gains(omega_n, args.zeta, integral=args.pid)
        return {"gains": gains}, gains.describe()
    if controller == "pd":
        words = (
            f"leg-space PD, K_P = m_eff omega_n², K_D = 2 zeta omega_n m_eff "
            f"(omega_n = {omega_n:g} rad/s, zeta = {args.zeta:g})"
        )
        return {"omega_n": omega_n, "zeta": args.zeta}, words
    if args.omega_n is not None or args.zeta != 1.0:
        raise ParameterError(
            "--omega-n and --zeta set the ctc and pd gain design; the lqr controller has "
            "its own weights (no effect with --controller lqr)"
        )
    return {}, (
        "LQR on the linearisation at home, Bryson's-rule weights (1 mm, 10 mrad, 0.1 m/s, "
        "1 rad/s, 1 A; 1 V)"
    )


def _sensors(args) -> Sensors | None:
    """The encoders of ``--encoder-resolution`` / ``--encoder-noise`` / ``--delay`` (None
    when none is given; ``--ekf`` needs them)."""
    given = args.encoder_resolution or args.encoder_noise or args.delay is not None
    if not given:
        if args.ekf:
            raise ParameterError(
                "--ekf needs encoders: give --encoder-noise or --encoder-resolution"
            )
        return None
    if not args.rate:
        raise ParameterError("the encoder options need a sampled run: give --rate (Hz)")
    if args.noise:
        raise ParameterError(
            "--noise and the encoder options exclude each other: use --encoder-noise"
        )
    delay = 1 if args.delay is None else args.delay
    return Sensors(args.encoder_resolution, args.encoder_noise, delay_samples=delay)


def _track_ups(plat: Platform, args, defaults: dict) -> int:
    """The Stewart platform: :func:`hexadyn.control.closed_loop.track`."""
    _check_out(args, "voltages.png")
    if args.model not in (None, "full"):
        raise ParameterError(f"--model {args.model} is for the 3-2-1 platform only")
    if plat.home is None:
        raise ParameterError(f"platform {plat.name!r} has no home pose to track around")
    traj_name = args.trajectory or defaults.get("trajectory", "circle")
    model = BondGraphModel(plat)
    derived = uses_derived(model, "voltage")  # docs/actuators.md: joint laws at 1 kHz by default
    controller = args.controller or ("pd" if derived else defaults.get("controller", "ctc"))
    if derived:
        kind = model.actuator.kind
        if args.move is not None or args.ekf:
            raise ParameterError(
                f"--move and --ekf need the linear-motor model; {plat.name} has a {kind!r} "
                "actuator (docs/actuators.md)"
            )
        if args.rate is None:
            args.rate = DERIVED_RATE
    for flag, value, given in (
        ("--plant-error", args.plant_error, args.plant_error != 0.0),
        ("--perturb", args.perturb, args.perturb is not None),
    ):  # (the encoder options are checked by _sensors)
        if given:
            raise ParameterError(
                f"{flag} {value:g} is for the 3-2-1 platform only (hexadyn track liu2012); "
                f"the Stewart tracking of {plat.name} has no such option"
            )
    if not (derived and controller == "pd"):  # a derived model's pd takes --pid
        _check_pid(args, controller)
    scale = 1.0 if args.scale is None else float(args.scale)
    if args.move is None:
        traj = _ups_trajectory(traj_name, plat, scale, model)
        default = 4.0 if traj_name == "circle" else float(traj.duration or 2.0)
    else:
        traj, traj_name = _ups_move(args, plat, model)
        default = traj.duration + 0.2
    duration = _duration(args, default)
    kw, gains = _ups_gains(args, controller)
    if derived and controller == "pd" and args.pid:
        controller, gains = "pid", gains.replace("leg-space PD", "leg-space PID")
    if derived and controller == "lqr":
        gains = "LQR on the derived linearisation at home, weights of docs/actuators.md"
    if args.move is not None:  # saturate at the voltage the move was planned for
        v_max = plat.params.get("actuator", {}).get("voltage_max")
        v_max = args.voltage_limit if args.voltage_limit is not None else v_max
        if v_max is not None:
            kw["v_limit"] = float(np.max(v_max))
    sensors = _sensors(args)
    ctl: object = controller
    if args.ekf:  # the filter predicts with the clipped voltages: it gets v_limit too
        limit = {k: kw.pop(k) for k in ("v_limit",) if k in kw}
        ctl = kalman_controller(
            model, controller, rate=args.rate, sensors=sensors, trajectory=traj, **kw, **limit
        )
        kw = limit
    res = track(
        model, traj, ctl, duration=duration, rate=args.rate, noise=args.noise,
        sensors=sensors, max_memory=args.max_memory, max_steps=args.max_steps, **kw,
    )  # fmt: skip
    print(
        f"hexadyn track {plat.name}: trajectory {traj_name}"
        + ("" if args.move is not None else f" (scale {scale:g})")
        + ", controller "
        f"{controller}"
        + (" with the extended Kalman filter" if args.ekf else "")
        + f", duration {duration:g} s, "
        + (f"zero-order hold at {args.rate:g} Hz" if args.rate else "continuous")
        + (f", leg-length noise {args.noise:g} m" if args.noise else "")
        + (
            f", encoders {sensors.encoder_resolution:g} m step, {sensors.encoder_noise:g} m "
            f"noise, {sensors.delay_samples} sample(s) delay"
            if sensors is not None
            else ""
        )
    )
    print(f"  gains: {gains}")
    t_from = min(1.0, 0.5 * duration)
    print(f"  errors over t >= {t_from:.3g} s:")
    for line in res.summary(t_from).splitlines():
        print("  " + line)
    if args.out:
        import matplotlib.pyplot as plt

        out = Path(args.out)
        _write_outputs(res, out, f"{plat.name}: {traj_name}, {controller}")
        fig = plot_voltages(res)
        _save(fig, out / "voltages.png")
        plt.close(fig)
    return 0


#: leg kind -> runner(platform, args, defaults) -> exit code
TRACKERS: dict[str, Callable[[Platform, argparse.Namespace, dict], int]] = {
    "pss": _track_pss,
    "ups": _track_ups,
}
