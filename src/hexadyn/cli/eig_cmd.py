"""``hexadyn eig``: eigenvalues at rest (the papers' Table 1, workspace grids, one pose).

::

    hexadyn eig PRESET|FILE [--points table1 | --grid SPEC | --pose X,Y,Z[,A,B,C]]
                            [--phi-only] [--out DIR] [--quiet]

``--points table1`` (the default for the papers' rig) prints the papers' Table 1 side by side
with the model's roots and the log-ratio per root, and the full linearisation's four largest
eigenvalues; on any other rig the default is its home pose (as ``--pose``).
``--grid`` takes comma-separated axes ``name=start:stop:count`` or ``name=value`` with names
x, y, z (m) and gamma, theta, upsilon (**degrees**, convention ``--convention``); axes not
named take the home value; only poses in the reachable workspace are analysed.
``--out DIR`` writes CSV files and the plots, named by mode so they never overwrite each
other: Table 1 ``table1.csv``, ``table1_eigenvalues.csv``, ``roots.png``,
``table1_ranks.png``; ``--grid`` ``scan.csv``, ``scan_roots.png``, ``scan_map.png``;
``--pose`` ``pose_roots.png``.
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
        help="named point set (default: table1, the papers' 14 workspace points, on the "
        "papers' rig; the home pose on other rigs)",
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


def _papers_geometry(plat) -> bool:
    """True for the joints of the papers' rig (the Table 1 poses belong to it)."""
    from hexadyn.geometry.presets import preset

    ref = preset("yildiz2012")
    return bool(
        np.allclose(plat.base_points, ref.base_points, rtol=0, atol=1e-9)
        and np.allclose(plat.platform_points, ref.platform_points, rtol=0, atol=1e-9)
    )


def _planned_outputs(args) -> list[str]:
    """The file names ``--out DIR`` will receive, known before any work."""
    if args.pose is not None:
        return ["pose_roots.png"]
    if args.grid is not None:
        axes = parse_grid(args.grid)
        two_axes = sum(len(v) > 1 for v in axes.values()) >= 2
        return ["scan.csv", "scan_roots.png"] + (["scan_map.png"] if two_axes else [])
    return ["table1.csv", "table1_eigenvalues.csv", "roots.png", "table1_ranks.png"]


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
    from hexadyn.plotting.stability import (
        plot_roots,
        plot_stability_map,
        plot_table1_ranks,
        plot_workspace_maps,
    )
    from hexadyn.pose import Pose

    plat = load_platform_arg(args.platform)
    require_ups_legs(plat, "eig")
    model = BondGraphModel(plat)
    if args.points is None and args.grid is None and args.pose is None:
        if not _papers_geometry(plat) and plat.home is not None:  # another rig: its home
            h = plat.home
            ang = np.degrees(h.angles(args.convention))
            args.pose = ",".join(f"{v:.12g}" for v in (*h.position, *ang))
            print(f"{plat.name}: not the papers' rig, so its home pose instead of Table 1")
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
            written.append(_save_figure(fig, out / "pose_roots.png"))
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
            f"{int(scan.all_real.sum())} poses with {scan.phi_eigenvalues.shape[1]} real "
            "eigenvalues"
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
            shown = scan.select(sub)
            colour = shown.full_max_real_part if full else shown.slowest_mechanical
            fig, _ = plot_roots(
                shown,
                full=full,
                title=f"Roots of Φ (pose frozen) at {len(sub)} of the grid poses"
                + (" and the full linearisation's pose modes (x)" if full else ""),
                color_by=colour,
                color_label="largest Re λ of the full linearisation (1/s)"
                if full
                else "slowest mechanical pole of Φ, max Re λ (1/s)",
            )
            written.append(_save_figure(fig, out / "scan_roots.png"))
            varying = [k for k, v in scan.grid.items() if len(v) > 1]
            if len(varying) >= 2:
                ax2 = tuple(varying[:2])
                if full:
                    fig, _ = plot_workspace_maps(scan, axes=ax2)
                else:
                    m = plot_stability_map(scan, "slowest_mechanical", axes=ax2)
                    fig = m.figure
                written.append(_save_figure(fig, out / "scan_map.png"))
            else:
                print("(scan_map.png needs two grid axes with more than one value)")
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
            fig, _ = plot_table1_ranks(comp)
            written.append(_save_figure(fig, out / "table1_ranks.png"))
    for w in written:
        print(f"wrote {w}")
    return 0
