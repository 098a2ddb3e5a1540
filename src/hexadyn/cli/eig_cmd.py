"""``hexadyn eig``: eigenvalues at rest (the papers' Table 1, workspace grids, one pose).

::

    hexadyn eig PRESET|FILE [--points table1 | --grid SPEC | --pose X,Y,Z[,A,B,C]]
                            [--phi-only] [--out DIR] [--quiet]

``--points table1`` (the default) prints the papers' Table 1 side by side with the model's
roots and the log-ratio per root, and the full linearisation's four largest eigenvalues.
``--grid`` takes comma-separated axes ``name=start:stop:count`` or ``name=value`` with names
x, y, z (m) and gamma, theta, upsilon (**degrees**, convention ``--convention``); axes not
named take the home value; only poses in the reachable workspace are analysed.
``--out DIR`` writes CSV files and the plots (roots, workspace maps).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from hexadyn.cli.common import (
    add_force_argument,
    add_progress_arguments,
    check_outputs,
    load_platform_arg,
    require_ups_legs,
    show_progress,
)
from hexadyn.errors import ConfigError

_GRID_NAMES = ("x", "y", "z", "gamma", "theta", "upsilon")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "eig",
        help="eigenvalues of Φ and of the full linearisation (Table 1, workspace grids)",
        description=__doc__.split("::")[0].strip(),
    )
    p.add_argument("platform", metavar="PRESET|FILE", help="preset name or TOML file")
    g = p.add_mutually_exclusive_group()
    g.add_argument(
        "--points",
        choices=["table1"],
        default=None,
        help="named point set (default: table1, the papers' 14 workspace points)",
    )
    g.add_argument(
        "--grid",
        metavar="SPEC",
        help="grid, e.g. 'x=-0.1:0.1:41,y=-0.1:0.1:41' (m; angles gamma/theta/upsilon in deg)",
    )
    g.add_argument(
        "--pose",
        metavar="X,Y,Z[,A,B,C]",
        help="one pose: position in m, optional angles in degrees (--convention)",
    )
    p.add_argument("--convention", default="xyz", choices=["xyz", "paper", "zyx"])
    p.add_argument(
        "--phi-only",
        action="store_true",
        help="grids: skip the full 18-state linearisation (faster)",
    )
    p.add_argument("--out", metavar="DIR", help="write CSV files and plots into DIR")
    add_progress_arguments(p)
    add_force_argument(p)
    p.set_defaults(func=_run)


def parse_grid(spec: str) -> dict[str, np.ndarray]:
    """Parse 'x=-0.1:0.1:41,z=0.4,gamma=-5:5:3' into axis arrays (m; angles in degrees)."""
    out: dict[str, np.ndarray] = {}
    for part in (s.strip() for s in spec.split(",")):
        if not part:
            continue
        if "=" not in part:
            raise ConfigError(f"grid item {part!r}: expected name=start:stop:count or name=value")
        name, val = (s.strip() for s in part.split("=", 1))
        if name not in _GRID_NAMES:
            raise ConfigError(f"grid axis {name!r}: expected one of {', '.join(_GRID_NAMES)}")
        if name in out:
            raise ConfigError(f"grid axis {name!r} given twice")
        try:
            bits = [float(b) for b in val.split(":")]
        except ValueError as exc:
            raise ConfigError(f"grid axis {name}: {val!r} is not a number or a:b:n") from exc
        if len(bits) == 1:
            arr = np.array(bits)
        elif len(bits) == 3:
            n = bits[2]
            if n != int(n) or not 1 <= n <= 100_000:
                raise ConfigError(f"grid axis {name}: count {n} must be an integer in [1, 100000]")
            arr = np.linspace(bits[0], bits[1], int(n))
        else:
            raise ConfigError(f"grid axis {name}: {val!r} must be a value or start:stop:count")
        if not np.all(np.isfinite(arr)):
            raise ConfigError(f"grid axis {name}: values must be finite")
        out[name] = arr
    if not out:
        raise ConfigError("empty --grid specification")
    return out


def _planned_outputs(args) -> list[str]:
    """The file names ``--out DIR`` will receive, known before any work."""
    if args.pose is not None:
        return ["roots.png"]
    if args.grid is not None:
        axes = parse_grid(args.grid)
        two_axes = sum(len(v) > 1 for v in axes.values()) >= 2
        return ["scan.csv", "roots.png"] + (["map.png"] if two_axes else [])
    return ["table1.csv", "table1_eigenvalues.csv", "roots.png"]


def _save_figure(fig, path: Path) -> Path:
    """``fig`` as a PNG at ``path``, written atomically; the figure is then closed (pyplot
    keeps every open figure: a process that calls the command often would pile them up)."""
    import matplotlib.pyplot as plt

    from hexadyn.output_files import atomic_path

    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=120, format="png")
    finally:
        plt.close(fig)
    return path


def _save_table(to_csv, path: Path) -> Path:
    """``to_csv(file)`` (an analysis result's writer) into ``path``, atomically."""
    from hexadyn.output_files import atomic_path

    with atomic_path(path) as tmp:
        to_csv(tmp)
    return path


def _run(args) -> int:
    from hexadyn.analysis.eigen import eigen_analysis
    from hexadyn.analysis.scan import stability_grid
    from hexadyn.analysis.table1 import table1_comparison
    from hexadyn.dynamics import BondGraphModel
    from hexadyn.plotting.stability import plot_roots, plot_stability_map, plot_workspace_maps
    from hexadyn.pose import Pose

    plat = load_platform_arg(args.platform)
    require_ups_legs(plat, "eig")
    model = BondGraphModel(plat)
    out = Path(args.out) if args.out else None
    if out is not None:
        if out.exists() and not out.is_dir():
            raise ConfigError(f"--out {str(out)!r} is a file; give a folder")
        check_outputs([out / n for n in _planned_outputs(args)], force=args.force)
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ConfigError(f"cannot create the folder {str(out)!r}: {exc.strerror}") from exc
    progress = show_progress(args)
    written: list[Path] = []

    if args.pose is not None:
        try:
            vals = [float(v) for v in args.pose.split(",")]
        except ValueError as exc:
            raise ConfigError(f"--pose {args.pose!r}: expected numbers X,Y,Z[,A,B,C]") from exc
        if len(vals) not in (3, 6):
            raise ConfigError(f"--pose needs 3 or 6 numbers, got {len(vals)}")
        ang = vals[3:] if len(vals) == 6 else [0.0, 0.0, 0.0]
        pose = Pose.from_angles(vals[:3], ang, args.convention, degrees=True)
        violations = plat.violations(pose)
        for v in violations:  # analysed all the same, but not a pose the rig can reach
            print(f"warning: --pose is outside the workspace: {v}", file=sys.stderr)
        res = eigen_analysis(model, pose)
        print(res.summary(args.convention))
        if out is not None:
            import matplotlib

            matplotlib.use("Agg")
            fig, _ = plot_roots(res, full=True)
            written.append(_save_figure(fig, out / "roots.png"))
    elif args.grid is not None:
        axes = parse_grid(args.grid)
        kw = dict(axes)
        for k in ("gamma", "theta", "upsilon"):
            if k in kw:
                kw[k] = np.deg2rad(kw[k])
        full = not args.phi_only
        scan = stability_grid(model, convention=args.convention, full=full, progress=progress, **kw)
        total = int(np.prod(scan.grid_shape))
        sm = scan.slowest_mechanical
        print(
            f"{len(scan)} of {total} grid poses lie in the workspace of {plat.name!r} "
            f"(angles: {args.convention} convention)"
        )
        print(
            f"Φ: slowest mechanical pole {sm.max():+.3f} … {sm.min():+.3f} s⁻¹; "
            f"{int(scan.all_real.sum())} poses with 12 real eigenvalues"
        )
        if full:
            fm = scan.full_max_real_part
            print(f"full linearisation: largest real part {fm.min():+.3f} … {fm.max():+.3f} s⁻¹")
        print(scan.statement())
        if out is not None:
            import matplotlib

            matplotlib.use("Agg")
            written.append(_save_table(scan.to_csv, out / "scan.csv"))
            sub = np.linspace(0, len(scan) - 1, min(len(scan), 200)).astype(int)
            fig, _ = plot_roots(
                scan.select(sub),
                full=full,
                title=f"Roots of Φ (pose frozen) at {len(sub)} of the grid poses"
                + (" and the full linearisation's pose modes (x)" if full else ""),
            )
            written.append(_save_figure(fig, out / "roots.png"))
            varying = [k for k, v in scan.grid.items() if len(v) > 1]
            if len(varying) >= 2:
                ax2 = tuple(varying[:2])
                if full:
                    fig, _ = plot_workspace_maps(scan, axes=ax2)
                else:
                    m = plot_stability_map(scan, "slowest_mechanical", axes=ax2)
                    fig = m.figure
                written.append(_save_figure(fig, out / "map.png"))
            else:
                print("(map.png needs two grid axes with more than one value)")
    else:
        comp = table1_comparison(model)
        if not plat.name.startswith("yildiz2012"):
            print(
                f"note: the papers' Table 1 belongs to the yildiz2012 rig; for {plat.name!r} the "
                "paper columns are for reference only"
            )
        elif plat.name != "yildiz2012":
            print(
                f"note: {plat.name!r} is not the Table 1 parameter set (docs/model.md §12: only "
                "'yildiz2012' reproduces Table 1)"
            )
        print(comp.table())
        if out is not None:
            import matplotlib

            matplotlib.use("Agg")
            written.append(_save_table(comp.to_csv, out / "table1.csv"))
            written.append(_save_table(comp.scan.to_csv, out / "table1_eigenvalues.csv"))
            fig, _ = plot_roots(comp, labels=[r.name for r in comp.rows], paper=True, full=True)
            written.append(_save_figure(fig, out / "roots.png"))
    for w in written:
        print(f"wrote {w}")
    return 0
