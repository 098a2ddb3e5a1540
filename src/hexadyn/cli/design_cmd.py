"""``hexadyn design``: the design analyses of a rig (docs/design.md).

::

    hexadyn design stiffness    PRESET|FILE --leg-stiffness N_PER_M [--pose ...] [--payload KG]
                                [--no-preload]
    hexadyn design workspace    PRESET|FILE [--orientation A,B,C] [--resolution N]
                                [--max-condition C] [--orientation-at X,Y,Z]
    hexadyn design load         PRESET|FILE [--force-limit N] [--resolution N] [--circle R,F]
                                [--bounds XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX]
    hexadyn design requirements PRESET|FILE [--circle R,F] [--duration S] [--force-limit N]
                                [--current-limit A] [--voltage-limit V] [--speed-limit M_PER_S]
    hexadyn design dexterity    PRESET|FILE [--plane xy|xz|yz] [--resolution N]

The limits default to the rig file's ``[actuator]`` table. Every sub-command prints its
result and takes ``--csv FILE`` (the result's table) and ``--plot FILE`` (its figure, PNG).
Angles are typed in degrees; positions in metres. A Stewart platform (UPS legs) uses the
bond-graph model, a 3-2-1 platform (PSS legs) the orthogonal model.
"""

from __future__ import annotations

import argparse
import contextlib
from pathlib import Path

import numpy as np

from hexadyn.cli.common import add_force_argument, check_outputs, load_platform_arg
from hexadyn.cli.geometry_cmds import _check_pose_rows
from hexadyn.control.trajectories import circle
from hexadyn.design.dexterity import dexterity_map
from hexadyn.design.load import MAX_SAMPLED_DURATION, load_capacity
from hexadyn.design.requirements import actuator_requirements
from hexadyn.design.stiffness import stiffness
from hexadyn.design.workspace import orientation_workspace, workspace
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.dynamics.orthogonal.model import OrthogonalModel
from hexadyn.errors import ConfigError
from hexadyn.legs import UPSLegs
from hexadyn.output_files import atomic_path
from hexadyn.pose import Pose

#: file types of ``--plot`` (matplotlib picks the format from the suffix)
PLOT_SUFFIXES = (".png", ".pdf", ".svg")
#: N/m: the largest leg stiffness taken (a 1 m² steel bar 1 m long is 2e11 N/m)
MAX_LEG_STIFFNESS = 1e13
#: Hz: the fastest circle; the trajectory is sampled every 0.01 s, 50 Hz is its Nyquist rate
MAX_CIRCLE_FREQUENCY = 50.0


def _numbers(text: str, name: str, counts: tuple[int, ...]) -> np.ndarray:
    try:
        v = np.array([float(s) for s in text.split(",")])
    except ValueError as exc:
        raise ConfigError(f"{name} {text!r}: expected comma-separated numbers") from exc
    if v.size not in counts or not np.all(np.isfinite(v)):
        raise ConfigError(
            f"{name} {text!r}: expected {' or '.join(map(str, counts))} finite numbers"
        )
    return v


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("platform", metavar="PRESET|FILE", help="preset name or TOML file")
    p.add_argument("--csv", metavar="FILE", help="write the result's table as CSV")
    p.add_argument("--plot", metavar="FILE", help="write the result's figure (.png, .pdf, .svg)")
    add_force_argument(p)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "design",
        help="design analyses: stiffness, workspace, load, actuator requirements, dexterity",
        description=__doc__.split("::")[0].strip(),
    )
    dsub = p.add_subparsers(dest="analysis", metavar="ANALYSIS", required=True)
    s = dsub.add_parser("stiffness", help="Cartesian stiffness and natural frequencies")
    _common(s)
    s.add_argument(
        "--leg-stiffness",
        type=float,
        required=True,
        metavar="N_PER_M",
        help="axial stiffness of each leg, N/m",
    )
    s.add_argument("--pose", metavar="X,Y,Z[,A,B,C]", help="m and degrees (xyz); default home")
    s.add_argument(
        "--payload",
        type=float,
        default=0.0,
        metavar="KG",
        help="payload mass at the platform origin, kg",
    )
    s.add_argument("--no-preload", action="store_true", help="leave out the load-dependent term")
    s.set_defaults(func=_stiffness)
    w = dsub.add_parser("workspace", help="translational (m³) and orientation (sr) workspace")
    _common(w)
    w.add_argument(
        "--orientation", metavar="A,B,C", default="0,0,0", help="fixed orientation, degrees (xyz)"
    )
    w.add_argument("--resolution", type=int, default=41, help="cells per axis")
    w.add_argument("--max-condition", type=float, default=1e3, help="bound on cond K^L")
    w.add_argument(
        "--bounds",
        metavar="XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX",
        help="box to search, m (needed without strokes)",
    )
    w.add_argument(
        "--orientation-at",
        metavar="X,Y,Z",
        help="the orientation workspace (sr) at this position (m) instead",
    )
    w.set_defaults(func=_workspace)
    ld = dsub.add_parser("load", help="payload and force capacity within the force limits")
    _common(ld)
    ld.add_argument(
        "--force-limit", type=float, metavar="N", help="|F_i| limit (default: the file's force_max)"
    )
    ld.add_argument("--resolution", type=int, default=9, help="workspace cells per axis")
    ld.add_argument("--circle", metavar="R,F", help="also along a circle: radius m, frequency Hz")
    ld.add_argument(
        "--bounds",
        metavar="XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX",
        help="box of the workspace cells, m (needed without strokes)",
    )
    ld.set_defaults(func=_load)
    r = dsub.add_parser("requirements", help="actuator peaks and RMS along a circle")
    _common(r)
    r.add_argument(
        "--circle",
        metavar="R,F",
        default="0.02,0.5",
        help="x-y circle about home: radius m, frequency Hz (default 0.02,0.5)",
    )
    r.add_argument("--duration", type=float, help="s, default one period")
    for name, unit in (
        ("force", "N"),
        ("speed", "m/s"),
        ("current", "A"),
        ("voltage", "V"),
        ("power", "W"),
    ):
        r.add_argument(f"--{name}-limit", type=float, metavar=unit, help=f"{name} limit, {unit}")
    r.set_defaults(func=_requirements)
    d = dsub.add_parser("dexterity", help="cond K^L and singularity-distance maps on a plane")
    _common(d)
    d.add_argument("--plane", choices=["xy", "xz", "yz"], default="xy")
    d.add_argument("--resolution", type=int, default=61, help="points per axis")
    d.add_argument(
        "--bounds",
        metavar="UMIN,UMAX,VMIN,VMAX",
        help="the plane's two axes, m (needed without strokes)",
    )
    d.set_defaults(func=_dexterity)


def _model(plat):
    return BondGraphModel(plat) if isinstance(plat.legs, UPSLegs) else OrthogonalModel(plat)


def _start(args):
    """Check the output files (before any work) and load the platform."""
    if args.plot and Path(args.plot).suffix.lower() not in PLOT_SUFFIXES:
        raise ConfigError(f"--plot {args.plot!r} must end in {', '.join(PLOT_SUFFIXES)}")
    if args.csv and args.plot and Path(args.csv).resolve() == Path(args.plot).resolve():
        raise ConfigError(f"--csv and --plot are the same file {args.csv!r}; give two names")
    check_outputs([f for f in (args.csv, args.plot) if f], force=args.force, inputs=[args.platform])
    return load_platform_arg(args.platform)


def _finish(args, result, text: str) -> int:
    """Print the result, then write the CSV and the figure: both files or neither."""
    print(text)
    with contextlib.ExitStack() as stack:
        if args.csv:
            tmp = stack.enter_context(atomic_path(args.csv))
            result.to_pandas().to_csv(tmp, index=False)
        if args.plot:
            import matplotlib.pyplot as plt

            tmp = stack.enter_context(atomic_path(args.plot))
            fig = result.plot()
            stack.callback(plt.close, fig)
            fig.savefig(tmp, dpi=120)
    for name in (args.csv, args.plot):
        if name:
            print(f"wrote {name}")
    return 0


def _circle(model, text: str):
    r, f = _numbers(text, "--circle", (2,))
    lo = 1.0 / MAX_SAMPLED_DURATION  # one period of the longest sampled trajectory
    if not lo <= f <= MAX_CIRCLE_FREQUENCY:
        raise ConfigError(
            f"--circle {text!r}: frequency {f:g} Hz must lie in [{lo:g}, "
            f"{MAX_CIRCLE_FREQUENCY:g}] Hz"
        )
    home = model.platform.home
    centre = np.r_[home.position, home.angles()]
    return circle(centre, r, f)


def _stiffness(args) -> int:
    k = args.leg_stiffness
    if not (np.isfinite(k) and 0 < k <= MAX_LEG_STIFFNESS):
        raise ConfigError(f"--leg-stiffness {k:g} N/m must lie in (0, {MAX_LEG_STIFFNESS:g}] N/m")
    plat = _start(args)
    pose = None
    if args.pose:
        v = _numbers(args.pose, "--pose", (3, 6))
        v = np.r_[v, np.zeros(6 - v.size)]
        _check_pose_rows(v[None, :], "", degrees=True)
        pose = Pose.from_angles(v[:3], v[3:], degrees=True)
        for item in plat.violations(pose):
            print(f"note: the pose is outside the workspace: {item}")
    res = stiffness(
        _model(plat), pose, args.leg_stiffness, not args.no_preload, payload=args.payload
    )
    lines = [
        f"stiffness of {plat.name} (leg stiffness {args.leg_stiffness:g} N/m, "
        f"payload {args.payload:g} kg, {'with' if res.preload else 'without'} preload)",
        "K on [ω (rad); t (m)]: N·m/rad | N/rad | N/m",
        np.array2string(res.matrix, precision=5, max_line_width=120),
        "natural frequencies (Hz): " + ", ".join(f"{f:.5g}" for f in res.natural_frequencies),
    ]
    return _finish(args, res, "\n".join(lines))


def _workspace(args) -> int:
    plat = _start(args)
    if args.orientation_at:
        t = _numbers(args.orientation_at, "--orientation-at", (3,))
        res = orientation_workspace(plat, t, max_condition=args.max_condition)
        text = (
            f"orientation workspace of {plat.name} at {t.tolist()} m: {res.solid_angle:.6g} sr "
            f"of platform-normal directions (tilt-and-torsion, torsion 0), largest tilt "
            f"{np.rad2deg(res.max_tilt):.4g} deg"
        )
        return _finish(args, res, text)
    ang = np.deg2rad(_numbers(args.orientation, "--orientation", (3,)))
    bounds = None
    if args.bounds:
        bounds = _numbers(args.bounds, "--bounds", (6,)).reshape(3, 2)
    res = workspace(
        plat, ang, bounds=bounds, resolution=args.resolution, max_condition=args.max_condition
    )
    text = (
        f"translational workspace of {plat.name} at orientation {args.orientation} deg: "
        f"{res.volume:.6g} m³ ({res.inside.sum()} cells of {res.cell_volume:.3g} m³, "
        f"cond K^L <= {args.max_condition:g})"
    )
    return _finish(args, res, text)


def _load(args) -> int:
    plat = _start(args)
    model = _model(plat)
    tr = _circle(model, args.circle) if args.circle else None
    bounds = _numbers(args.bounds, "--bounds", (6,)).reshape(3, 2) if args.bounds else None
    res = load_capacity(
        model,
        force_limit=args.force_limit,
        resolution=args.resolution,
        trajectory=tr,
        bounds=bounds,
    )
    return _finish(args, res, res.summary())


def _requirements(args) -> int:
    plat = _start(args)
    model = _model(plat)
    tr = _circle(model, args.circle)
    if args.duration is not None:
        if not (np.isfinite(args.duration) and 0 < args.duration <= MAX_SAMPLED_DURATION):
            raise ConfigError(
                f"--duration {args.duration:g} s must lie in (0, {MAX_SAMPLED_DURATION:g}] s"
            )
        tr.duration = args.duration
    res = actuator_requirements(
        model,
        tr,
        force_limit=args.force_limit,
        speed_limit=args.speed_limit,
        current_limit=args.current_limit,
        voltage_limit=args.voltage_limit,
        power_limit=args.power_limit,
    )
    return _finish(args, res, res.summary())


def _dexterity(args) -> int:
    plat = _start(args)
    bounds = None
    if args.bounds:
        bounds = _numbers(args.bounds, "--bounds", (4,)).reshape(2, 2)
    res = dexterity_map(plat, plane=args.plane, resolution=args.resolution, bounds=bounds)
    if not res.inside.any():  # no statistics to print (the min of no values)
        n = args.resolution
        raise ConfigError(
            f"none of the {n} x {n} points of the {args.plane} plane at {res.offset:.4g} m is "
            "inside the workspace; raise --resolution or change --bounds"
        )
    c = res.condition[res.inside]
    text = (
        f"dexterity of {plat.name} on the {args.plane} plane at {res.offset:.4g} m: "
        f"cond K^L {c.min():.4g} .. {c.max():.4g}; Hadamard ratio "
        f"{res.hadamard[res.inside].min():.3g} .. {res.hadamard[res.inside].max():.3g}"
    )
    return _finish(args, res, text)
