"""``hexadyn identify``: estimate a rig's parameters from measured runs.

::

    hexadyn identify RIG run1.csv [run2.csv ...] --params m_p I_P R_L Ra Kt [--out DIR]
                     [--method output-error|inverse-dynamics] [--validate run3.csv ...]
                     [--cutoff HZ] [--segment S] [--hold auto|linear|zoh] [--adaptive] [--force]

Each CSV has the columns ``t, V1..V6 | F1..F6, L1..L6[, i1..i6]`` (the layout ``hexadyn
simulate`` writes). Prints the estimates with their 95 % intervals, the unidentifiable
combinations and the flags, and writes into DIR (default ``identification``): ``<rig>.toml``
(the rig file with the estimated [model] values), ``estimates.csv`` and
``identification.png``.
"""

from __future__ import annotations

import argparse
import warnings
from pathlib import Path

from hexadyn.cli.common import add_force_argument, check_outputs, load_platform_arg
from hexadyn.errors import ConfigError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "identify",
        help="estimate model parameters from measured runs (CSV logs)",
        description="Inverse-dynamics least squares, then output-error refinement through the "
        "compiled model; writes the updated rig file, a table and a plot into --out.",
    )
    p.add_argument("platform", help="preset name or TOML file (needs a [model] section)")
    p.add_argument("runs", nargs="+", help="CSV logs: t, V1..V6 | F1..F6, L1..L6[, i1..i6]")
    p.add_argument("--params", nargs="+", required=True, help="parameters to estimate (SI names)")
    p.add_argument("--out", default="identification", help="output folder")
    p.add_argument("--method", default="output-error", choices=["output-error", "inverse-dynamics"])
    p.add_argument("--validate", nargs="+", metavar="CSV", help="held-out runs for validation")
    p.add_argument("--cutoff", type=float, default=20.0, help="filter cutoff, Hz (default 20)")
    p.add_argument("--segment", type=float, default=0.5, help="replay segment length, s")
    p.add_argument(
        "--hold", default="auto", choices=["auto", "linear", "zoh"],
        help="inputs between samples: auto (default: told from the currents where they show "
        "it, else linear), linear, or zoh (held, digital drives)",
    )  # fmt: skip
    p.add_argument(
        "--adaptive", action="store_true", help="adaptive replays (rtol 1e-10) instead of one "
        "Radau IIA step per sample"
    )  # fmt: skip
    add_force_argument(p)
    p.set_defaults(func=_identify)


def _identify(args) -> int:
    from hexadyn.dynamics.model import BondGraphModel
    from hexadyn.geometry.presets import preset_path, presets
    from hexadyn.identification.identify import identify
    from hexadyn.identification.measurement import Measurement
    from hexadyn.output_files import atomic_path

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {str(out)!r} is a file; give a folder")
    plat = load_platform_arg(args.platform)
    source = preset_path(args.platform) if args.platform in presets() else Path(args.platform)
    toml_out = out / f"{source.stem}_identified.toml"
    table, png = out / "estimates.csv", out / "identification.png"
    check_outputs(
        [toml_out, table, png], force=args.force, inputs=[*args.runs, *(args.validate or [])]
    )
    model = BondGraphModel(plat)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        runs = [Measurement.from_csv(r, hold=args.hold) for r in args.runs]
        held = [Measurement.from_csv(r, hold=args.hold) for r in args.validate or []]
        res = identify(
            model, runs, args.params, method=args.method, validation=held or None,
            cutoff=args.cutoff, segment=args.segment, fixed_step=not args.adaptive,
            rtol=1e-10,
        )  # fmt: skip
    print(res.summary())
    for r in runs:
        print(f"{r.name}: {r.hold_note}")
    for w in caught:
        if str(w.message) not in res.flags:
            print(f"warning: {w.message}")
    out.mkdir(parents=True, exist_ok=True)
    if res.model is not None:
        res.write_toml(toml_out, source, overwrite=args.force)
    with atomic_path(table) as tmp:
        res.to_pandas().to_csv(tmp)
    import matplotlib

    matplotlib.use("Agg")
    fig = res.plot()
    with atomic_path(png) as tmp:
        fig.savefig(tmp, dpi=120, format="png")
    if res.model is not None:
        print(f"wrote {toml_out}, {table}, {png}")
    else:
        print(f"wrote {table}, {png} (no rig file: an estimate leaves its physical range)")
    return 0
