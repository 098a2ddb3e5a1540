"""``hexadyn bondgraph``: draw one of the papers' bond-graph views, with SCAP causality and,
at a state, the effort and flow on every bond (hexadyn.bondgraph)."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from hexadyn.bondgraph.graph import BondGraphError
from hexadyn.cli.common import add_force_argument, check_outputs, load_platform_arg
from hexadyn.errors import StateError

_STATE_HELP = (
    "state to annotate: 'rest' (home, at rest, holding currents; another actuator's holding "
    "state), 'random[:SEED]', a file (.npy or text with the model's n numbers, 19 for the "
    "DC motor) or n comma-separated numbers [t | q wxyz | ω | ṫ | actuator states]"
)


#: names ending so are taken for files by --state (a missing one is reported as missing)
_FILE_SUFFIXES = (".npy", ".txt", ".csv", ".dat", ".npz")


def register(sub: argparse._SubParsersAction) -> None:
    from hexadyn.bondgraph.stewart import VIEWS

    p = sub.add_parser(
        "bondgraph",
        help="draw the model's vector bond graph (papers' Figs. 2–9) to SVG/PNG",
        description="Draw a view of the Stewart platform's bond graph; print its structure "
        "counts, the SCAP causality result and, with --state, the junction-law and power checks.",
    )
    p.add_argument("preset", metavar="PRESET", help="preset name or TOML geometry file")
    p.add_argument(
        "--view", choices=list(VIEWS), default="full", help="which figure (default full)"
    )
    p.add_argument("--state", default=None, help=_STATE_HELP)
    p.add_argument(
        "--input",
        default=None,
        help="with --state: 6 comma-separated inputs (voltages V, valve commands x_v; N with "
        "--drive force), or 'hold' (default: the holding inputs)",
    )
    p.add_argument("--leg", type=int, default=1, help="leg of the one-leg views (1…6)")
    p.add_argument("--drive", choices=["voltage", "force"], default="voltage")
    p.add_argument("--out", default="bondgraph.svg", help="output file .svg/.png/.pdf")
    p.add_argument("--png", action="store_true", help="also write a PNG beside the output")
    p.add_argument("--no-causality", action="store_true", help="do not draw causal strokes")
    add_force_argument(p)
    p.set_defaults(func=_run)


def _numbers(text: str, n: int, what: str) -> np.ndarray:
    try:
        a = np.array([float(s) for s in text.replace(";", ",").split(",") if s.strip()])
    except ValueError as exc:
        raise StateError(f"{what}: not a list of numbers ({exc})") from exc
    if a.shape != (n,):
        raise StateError(f"{what}: expected {n} numbers, got {a.size}")
    if not np.all(np.isfinite(a)):
        raise StateError(f"{what}: non-finite values {a.tolist()}")
    return a


def parse_state(model, spec: str, drive: str = "voltage") -> np.ndarray:
    """A state (``model.state_names`` layout; 19 entries in force mode) from the
    ``--state`` text (see its help)."""
    from hexadyn.bondgraph.actuator_values import has_foreign_actuator
    from hexadyn.pose import Pose
    from hexadyn.simulation.hold import hold_state

    plat = model.platform
    foreign = has_foreign_actuator(model) and drive != "force"
    n = len(model.state_names) if foreign else 19
    if spec == "rest":
        if plat.home is None:
            raise StateError("--state rest needs a platform with a home pose")
        return hold_state(model).x if foreign else model.state(plat.home)
    if spec.startswith("random"):
        _, _, seed = spec.partition(":")
        try:
            rng = np.random.default_rng(int(seed) if seed else 0)
        except ValueError as exc:
            raise StateError(f"--state {spec!r}: the seed must be an integer") from exc
        if plat.home is None:
            raise StateError("--state random needs a platform with a home pose")
        pose = Pose.from_angles(
            plat.home.position + rng.uniform(-0.02, 0.02, 3), rng.uniform(-0.1, 0.1, 3)
        )
        x = model.state(pose, rng.normal(0, 0.2, 6), rng.normal(0, 0.5, 6))
        if not foreign:
            return x
        return np.concatenate([x[:13], hold_state(model).x[13:]])  # the actuator at its hold
    path = Path(spec)
    if path.exists():
        try:
            a = np.load(path) if path.suffix == ".npy" else np.loadtxt(path, delimiter=None)
        except (OSError, ValueError) as exc:
            raise StateError(f"--state file {spec!r}: {exc}") from exc
        try:
            a = np.asarray(a, dtype=float).ravel()
        except (TypeError, ValueError) as exc:
            raise StateError(
                f"--state file {spec!r}: expected {n} numbers, the file holds "
                f"{getattr(a, 'dtype', type(a).__name__)} data ({exc})"
            ) from exc
        if a.shape != (n,) or not np.all(np.isfinite(a)):
            raise StateError(f"--state file {spec!r}: expected {n} finite numbers, got {a.size}")
        return a
    if path.suffix.lower() in _FILE_SUFFIXES or "," not in spec:
        raise StateError(
            f"--state file {spec!r} does not exist (--state takes 'rest', 'random[:SEED]', "
            f"a .npy/text file or {n} comma-separated numbers)"
        )
    return _numbers(spec, n, "--state")


def _run(args) -> int:
    from hexadyn.bondgraph import assign_causality
    from hexadyn.bondgraph.actuator_values import has_foreign_actuator
    from hexadyn.bondgraph.bond_values import evaluate
    from hexadyn.bondgraph.drawing import render, save
    from hexadyn.bondgraph.stewart import VIEWS, stewart_graph
    from hexadyn.output_files import atomic_path
    from hexadyn.simulation.hold import hold_state

    if args.input is not None and args.state is None:
        raise StateError(
            f"--input {args.input!r} sets the inputs at the annotated state: give --state too "
            "(e.g. --state rest)"
        )
    out_path = Path(args.out)
    if out_path.suffix.lower() not in (".svg", ".png", ".pdf"):
        raise BondGraphError(f"--out {args.out!r}: use a .svg, .png or .pdf file name")
    outputs = [out_path]
    if args.png and out_path.suffix.lower() != ".png":
        outputs.append(out_path.with_suffix(".png"))
    state_file = Path(args.state) if args.state is not None and Path(args.state).is_file() else None
    check_outputs(outputs, force=args.force, inputs=[state_file])
    plat = load_platform_arg(args.preset)
    model = x = u = None
    g = stewart_graph(plat, args.view, leg=args.leg, drive=args.drive)  # structure errors first
    if args.state is not None:
        from hexadyn.dynamics import BondGraphModel

        model = BondGraphModel(plat)
        x = parse_state(model, args.state, args.drive)
        u = None if args.input in (None, "hold") else _numbers(args.input, 6, "--input")
        if u is None and has_foreign_actuator(model) and args.drive != "force":
            # the actuator's holding inputs
            u = hold_state(model).u
        g = stewart_graph(model, args.view, leg=args.leg, drive=args.drive)
    c = g.counts()
    print(f"{g.name}: {g.figure or VIEWS[args.view].figure}")
    print(
        f"  {c['elements']} elements, {c['junctions']} junctions, {c['bonds']} bonds "
        f"({c['scalar_bonds']} scalar); "
        + ", ".join(
            f"{k} {c[k]}" for k in ("Se", "Sf", "I", "C", "R", "TF", "MTF", "GY", "MGY") if k in c
        )
    )
    res = assign_causality(g, apply=not args.no_causality)
    print("  SCAP: " + res.summary().replace("\n", "\n  "))
    values = None
    if model is not None:
        values = evaluate(g, model, x, u)
        s = values.power_summary()
        print(
            f"  at the state: worst junction/two-port/power residual {values.worst():.2e} "
            f"(relative); supplied {s['supplied']:.6g} W, stored {s['stored']:.6g} W, "
            f"dissipated {s['dissipated']:.6g} W"
        )
    fig = render(g, values=values, causality=not args.no_causality)
    try:
        out_path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BondGraphError(
            f"cannot create the folder {str(out_path.parent)!r}: {exc.strerror}"
        ) from exc
    for path in outputs:
        with atomic_path(path) as tmp:
            save(fig, tmp)
        print(f"  written: {path}")
    return 0
