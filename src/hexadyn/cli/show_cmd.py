"""``hexadyn show``: a 3-D view of a platform at a pose, as a PNG (or PDF / SVG).

::

    hexadyn show PRESET|FILE [--pose x y z a b c [--deg]] [--convention xyz|paper|zyx]
                 --out view.png [--dpi N] [--no-labels] [--force]

The pose defaults to the platform's home; positions in m, angles in rad (degrees with
``--deg``). The view: :func:`hexadyn.plot_platform` (docs/visualisation.md).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from hexadyn.cli.common import add_force_argument, check_outputs, load_platform_arg
from hexadyn.cli.geometry_cmds import CONVENTION_HELP, _check_pose_rows
from hexadyn.errors import ConfigError
from hexadyn.pose import Pose

#: file types the view is written as
SUFFIXES = (".png", ".pdf", ".svg")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "show",
        help="3-D view of a platform at a pose (PNG)",
        description="Draw the base, platform, legs (cylinder and piston, or rail, slider and "
        "rod), joints and frames at a pose; write the picture to --out.",
    )
    p.add_argument("platform", help="preset name or TOML file")
    p.add_argument(
        "--pose",
        nargs=6,
        type=float,
        metavar=("x", "y", "z", "a", "b", "c"),
        help="position x y z (m) and angles a b c (rad unless --deg); default: home",
    )
    p.add_argument("--deg", action="store_true", help="angles in degrees")
    p.add_argument(
        "--convention", default="xyz", choices=["xyz", "paper", "zyx"], help=CONVENTION_HELP
    )
    p.add_argument("--out", required=True, help="output picture: .png, .pdf or .svg")
    p.add_argument("--dpi", type=float, default=110.0, help="PNG resolution (default 110)")
    p.add_argument("--no-labels", action="store_true", help="leave out the leg numbers")
    add_force_argument(p)
    p.set_defaults(func=_show)


def _show(args) -> int:
    import numpy as np

    from hexadyn.output_files import atomic_path
    from hexadyn.plotting.platform_view import plot_platform

    out = Path(args.out)
    if out.suffix.lower() not in SUFFIXES:
        raise ConfigError(f"--out {str(out)!r} must end in {', '.join(SUFFIXES)}")
    if not (np.isfinite(args.dpi) and 10 <= args.dpi <= 1200):
        raise ConfigError(f"--dpi must be between 10 and 1200, got {args.dpi:g}")
    check_outputs([out], force=args.force)
    plat = load_platform_arg(args.platform)
    if args.pose is None:
        pose = plat.home if plat.home is not None else Pose.identity([0.0, 0.0, 0.0])
    else:
        rows = np.array([args.pose])
        _check_pose_rows(rows, "", args.deg)
        pose = Pose.from_angles(rows[0, :3], rows[0, 3:], args.convention, degrees=args.deg)
    art = plot_platform(plat, pose, labels=not args.no_labels)
    v = plat.violations(pose)
    if v:
        print(f"note: the pose is outside the workspace: {'; '.join(map(str, v))}")
    with atomic_path(out) as tmp:
        art.axes.figure.savefig(tmp, dpi=args.dpi)
    print(f"wrote {out}")
    return 0
