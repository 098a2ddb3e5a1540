"""``hexadyn simulate``: one open-loop run of a preset or geometry file, CSV + PNG out.

::

    hexadyn simulate PRESET|FILE (--scenario N | --voltages V1..V6 | --valve X1..X6 |
                     --forces F1..F6 | --inputs file.csv) [--duration T] [--out DIR]
                     [--method compiled]
                     [--rtol R] [--atol A] [--fixed-step H] [--start home|minimum]
                     [--no-stop] [--quiet]

The run starts at the platform's home pose (``--start minimum``: every leg at its stroke
minimum), at rest, with the holding currents (for other actuators the holding state of
:func:`hexadyn.simulation.hold.hold_state`: chamber pressures, spring forces), on
:func:`hexadyn.simulate`'s default path
(the compiled Radau IIA) unless ``--method`` names a scipy solver. It writes
``DIR/simulation.csv`` (every signal, :meth:`SimulationResult.to_csv`) and
``DIR/simulation.png`` (the papers' Fig. 14–17 layout) and prints a one-screen summary.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from hexadyn.cli.common import (
    add_force_argument,
    add_progress_arguments,
    check_outputs,
    load_platform_arg,
    require_ups_legs,
    show_progress,
)
from hexadyn.errors import SimulationError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "simulate",
        help="simulate a run (a paper scenario, constant voltages/forces or a CSV series)",
        description="Open-loop simulation from home at rest with the holding currents; writes "
        "simulation.csv and simulation.png into --out and prints a summary. Without an input "
        "option the start pose's holding voltages (holding leg forces where the rig file has "
        "no motor constants) drive it.",
    )
    p.add_argument("platform", help="preset name or TOML file (needs a [model] section)")
    g = p.add_mutually_exclusive_group()  # none given: hold the start pose
    g.add_argument("--scenario", type=int, choices=[1, 2, 3, 4], help="the papers' scenario")
    g.add_argument("--voltages", nargs=6, type=float, metavar="V", help="six constant voltages, V")
    g.add_argument(
        "--valve",
        nargs=6,
        type=float,
        metavar="X",
        help="six constant valve commands x_v in [-1, 1] (a rig with [actuator] type = "
        "'hydraulic')",
    )
    g.add_argument("--forces", nargs=6, type=float, metavar="F", help="six leg forces, N")
    g.add_argument("--inputs", metavar="CSV", help="time series: columns t,V1..V6 or t,F1..F6")
    p.add_argument(
        "--duration",
        type=float,
        help="simulated time, s (default 2; with --inputs the series' span, from its first "
        "time stamp)",
    )
    p.add_argument("--out", default="simulation", help="output folder (default: simulation)")
    p.add_argument(
        "--method",
        default="compiled",
        help="compiled (default: the compiled Radau IIA) or a solve_ivp method (Radau, LSODA, ...)",
    )
    p.add_argument("--rtol", type=float, default=1e-8)
    p.add_argument("--atol", type=float, default=1e-10)
    p.add_argument("--fixed-step", type=float, metavar="H", help="fixed step, s (e.g. 1e-4)")
    p.add_argument("--fixed-method", default="radau5", choices=["radau5", "rk4"])
    p.add_argument("--dt", type=float, default=0.005, help="output sampling, s (default 0.005)")
    p.add_argument(
        "--start",
        default="home",
        choices=["home", "minimum"],
        help="start pose: home (default) or every leg at its stroke minimum",
    )
    p.add_argument("--no-stop", action="store_true", help="do not stop at the stroke ends")
    add_progress_arguments(p)
    add_force_argument(p)
    p.add_argument(
        "--convention",
        default="xyz",
        choices=["xyz", "paper", "zyx"],
        help="angles of the printed summary and the plot",
    )
    p.add_argument(
        "--max-memory",
        type=float,
        default=2.0,
        metavar="GiB",
        help="refuse a run whose result arrays would exceed this, GiB (default 2)",
    )
    p.add_argument(
        "--max-steps",
        type=float,
        default=1e8,
        help="refuse a fixed-step run of more steps than this (default 1e8)",
    )
    p.set_defaults(func=_simulate)


def summary_in_convention(res, convention: str) -> str:
    """``res.summary()`` with its final angles in ``convention`` (xyz, paper or zyx), the
    convention the plot uses."""
    lines = res.summary().splitlines()
    if convention == "xyz":
        return "\n".join(lines)
    a = res.angles(convention)[-1]
    angles = (
        f"final angles (rad, {convention}): A_x = {a[0]:+.6f}, A_y = {a[1]:+.6f}, A_z = {a[2]:+.6f}"
    )
    return "\n".join(angles if ln.startswith("final angles") else ln for ln in lines)


def _check_input_kind(args, kind: str, valve: bool) -> None:
    """SimulationError where the input option does not fit the rig's actuator: a cylinder
    takes valve commands (--valve), a motor voltages (--scenario, --voltages)."""
    if valve and (args.voltages is not None or args.scenario is not None):
        opt = "--voltages" if args.voltages is not None else "--scenario"
        raise SimulationError(
            f"{opt} gives motor voltages, but this rig's actuator is {kind!r}: its inputs are "
            "the valve commands x_v_1..x_v_6 in [-1, 1]; pass --valve X1..X6 or --forces"
        )
    if not valve and args.valve is not None:
        raise SimulationError(
            f"--valve gives valve commands, but this rig's actuator is {kind!r} (no valves); "
            "pass --voltages or --forces"
        )


def _simulate(args) -> int:
    import numpy as np

    from hexadyn.dynamics import BondGraphModel
    from hexadyn.dynamics.leg_motion import rotation_from_quaternion
    from hexadyn.output_files import atomic_path
    from hexadyn.plotting.simulation import plot_result
    from hexadyn.pose import Pose
    from hexadyn.simulation.derived_problem import derived_of, uses_derived
    from hexadyn.simulation.driver import MAX_OUTPUT_SAMPLES, simulate
    from hexadyn.simulation.hold import hold_state
    from hexadyn.simulation.inputs import TimeSeries
    from hexadyn.simulation.scenarios import initial_state, scenario

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise SimulationError(f"--out {str(out)!r} is a file; give a folder")
    csv_path, png = out / "simulation.csv", out / "simulation.png"
    check_outputs([csv_path, png], force=args.force, inputs=[args.inputs])
    plat = load_platform_arg(args.platform)
    require_ups_legs(plat, "simulate")
    model = BondGraphModel(plat)
    mode = "voltage"
    kind = model.actuator.kind
    derived = uses_derived(model, "voltage")
    _check_input_kind(args, kind, derived and derived_of(model).input_names[0].startswith("x_v"))
    if args.scenario is not None:
        sc = scenario(args.scenario)
        inputs, desc = sc.inputs, f"{sc.describe()} on {plat.name}"
    elif args.voltages is not None:
        inputs, desc = np.array(args.voltages), f"constant voltages on {plat.name}"
    elif args.valve is not None:
        inputs, desc = np.array(args.valve), f"constant valve commands on {plat.name}"
    elif args.forces is not None:
        inputs, desc, mode = np.array(args.forces), f"constant leg forces on {plat.name}", "force"
    elif args.inputs is None:  # no input given: hold the start pose (holding voltages/forces)
        x_start = initial_state(model, args.start, mode)
        pose = Pose.from_matrix(x_start[0:3], rotation_from_quaternion(x_start[3:7]))
        if derived:
            inputs, desc = hold_state(model, pose).u, f"holding inputs ({kind}) on {plat.name}"
        elif model.params.has_motor:
            inputs, desc = model.holding_voltages(pose), f"holding voltages on {plat.name}"
        else:
            inputs, mode = model.holding_forces(pose), "force"
            desc = f"holding forces on {plat.name}"
    else:
        inputs = TimeSeries.from_csv(args.inputs)
        mode = inputs.kind
        desc = f"{args.inputs} on {plat.name}"
    duration = args.duration
    if duration is not None and not (np.isfinite(duration) and duration > 0):
        raise SimulationError(f"--duration must be a positive time in s, got {duration}")
    if isinstance(inputs, TimeSeries):
        # the run starts at the series' first time stamp and, by default, covers all of it
        first, last = float(inputs.times[0]), float(inputs.times[-1])
        span = last - first
        if duration is None:
            duration = span
        elif duration > span * (1 + 1e-12):
            raise SimulationError(
                f"--duration {duration:g} s runs past the end of {args.inputs}: the series "
                f"covers t = {first:g} … {last:g} s ({span:g} s, the run starts at its first "
                f"time stamp); pass --duration ≤ {span:g} or extend the series"
            )
    elif duration is None:
        duration = 2.0
    if not (np.isfinite(args.dt) and args.dt > 0):
        raise SimulationError(f"--dt must be a positive time in s, got {args.dt}")
    n_points = max(2, int(round(duration / args.dt)) + 1)
    if n_points > MAX_OUTPUT_SAMPLES:
        raise SimulationError(
            f"--duration {duration:g} s at --dt {args.dt:g} s asks for {n_points:.3g} output "
            f"samples, more than the limit of {MAX_OUTPUT_SAMPLES:.0e}; shorten --duration or "
            f"pass a larger --dt (≥ {duration / (MAX_OUTPUT_SAMPLES - 1):.3g} s)"
        )
    t0 = float(inputs.times[0]) if isinstance(inputs, TimeSeries) else 0.0
    res = simulate(
        model,
        initial_state(model, args.start, mode),
        inputs,
        (t0, t0 + duration),
        mode=mode,
        method=args.method,
        rtol=args.rtol,
        atol=args.atol,
        fixed_step=args.fixed_step,
        fixed_method=args.fixed_method,
        n_points=n_points,
        stop_at_stroke=not args.no_stop,
        progress=duration > 1.0 and show_progress(args),
        description=desc,
        max_memory=args.max_memory,
        max_steps=args.max_steps,
    )
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SimulationError(f"cannot create the folder {str(out)!r}: {exc.strerror}") from exc
    res.to_csv(csv_path)
    fig = plot_result(res, convention=args.convention)
    with atomic_path(png) as tmp:
        fig.savefig(tmp, dpi=90, format="png")
    print(summary_in_convention(res, args.convention))
    print(f"wrote {csv_path} and {png}")
    return 0 if res.success else 1
