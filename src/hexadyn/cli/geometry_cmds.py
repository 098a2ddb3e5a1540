"""``hexadyn presets | info | ik | fk``."""

from __future__ import annotations

import argparse
import csv
import sys

import numpy as np

from hexadyn.cli.common import add_force_argument, check_outputs, load_platform_arg
from hexadyn.errors import ConfigError, KinematicsError, SingularityError, WorkspaceError
from hexadyn.geometry.presets import presets
from hexadyn.kinematics.workspace import SINGULAR_CONDITION, outside_stroke
from hexadyn.output_files import atomic_open
from hexadyn.pose import Pose
from hexadyn.tables import format_value, read_csv_columns, write_csv

POSE_COLUMNS = ["x", "y", "z", "a", "b", "c"]
LEG_COLUMNS = [f"L{i}" for i in range(1, 7)]
CONVENTION_HELP = (
    "angle convention: xyz (default, R = Rx(a) Ry(b) Rz(c)), paper (the papers' printed "
    "matrix, its transpose) or zyx (roll, pitch, yaw: R = Rz Ry Rx)"
)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("presets", help="list the shipped presets")
    p.set_defaults(func=_presets)

    p = sub.add_parser(
        "info",
        help="summary of a preset or TOML file: geometry, holding forces, currents, voltages, "
        "linearised modes at home",
    )
    p.add_argument("platform", help="preset name or TOML file")
    p.set_defaults(func=_info)

    p = sub.add_parser("ik", help="inverse kinematics: pose -> actuator coordinates")
    p.add_argument("platform", help="preset name or TOML file")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument(
        "--pose",
        nargs=6,
        type=float,
        metavar=("X", "Y", "Z", "A", "B", "C"),
        help="position x y z (m) and angles a b c (rad unless --deg; see --convention)",
    )
    g.add_argument("--csv", help=f"input CSV with columns {','.join(POSE_COLUMNS)}")
    p.add_argument("--deg", action="store_true", help="angles in degrees")
    p.add_argument(
        "--convention", default="xyz", choices=["xyz", "paper", "zyx"], help=CONVENTION_HELP
    )
    p.add_argument("--strict", action="store_true", help="fail if a limit is broken")
    p.add_argument(
        "--allow-infeasible",
        action="store_true",
        help="--csv: exit 0 even when rows break a limit (they are flagged all the same)",
    )
    p.add_argument("--out", help="output CSV (with --csv)")
    add_force_argument(p)
    p.set_defaults(func=_ik)

    p = sub.add_parser("fk", help="forward kinematics: actuator coordinates -> pose")
    p.add_argument("platform", help="preset name or TOML file")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--lengths", nargs=6, type=float, metavar="L", help="six coordinates, m")
    g.add_argument("--csv", help=f"input CSV with columns {','.join(LEG_COLUMNS)}")
    p.add_argument("--deg", action="store_true", help="print angles in degrees")
    p.add_argument(
        "--convention", default="xyz", choices=["xyz", "paper", "zyx"], help=CONVENTION_HELP
    )
    p.add_argument("--continuation", action="store_true", help="branch-safe continuation")
    p.add_argument(
        "--max-condition",
        type=float,
        default=SINGULAR_CONDITION,
        help="refuse a solution whose cond(K^L) exceeds this (default "
        f"{SINGULAR_CONDITION:.0e}; the pose error may reach cond(K^L)·1e-16)",
    )
    p.add_argument("--out", help="output CSV (with --csv)")
    add_force_argument(p)
    p.set_defaults(func=_fk)


def _presets(args) -> int:
    for name in presets():
        from hexadyn.geometry.presets import preset

        print(f"{name:20s} {preset(name).description}")
    return 0


def _info(args) -> int:
    from hexadyn.analysis.rig_summary import rig_summary
    from hexadyn.dynamics.model import BondGraphModel
    from hexadyn.errors import HexadynError
    from hexadyn.legs import UPSLegs

    plat = load_platform_arg(args.platform)
    print(plat.summary())
    if isinstance(plat.legs, UPSLegs) and "model" in plat.params:
        try:
            model = BondGraphModel(plat)
        except HexadynError as exc:  # the geometry is fine; say what the dynamics lack
            print(f"dynamics: not available: {exc}")
        else:
            print(rig_summary(model))
    return 0


def _check_out(args) -> None:
    if args.out and args.csv is None:
        raise ConfigError(f"--out {args.out} needs --csv INPUT (batch mode)")
    if args.out:
        check_outputs([args.out], force=args.force, inputs=[args.csv])


#: the largest position (m) and angle (rad) a pose row may hold: beyond them the numbers are
#: no physical pose, and the angles' sines have lost every digit
MAX_POSITION = 1e6
MAX_ANGLE = 1e6


def _check_pose_rows(rows: np.ndarray, source: str, degrees: bool) -> None:
    """KinematicsError naming the first row whose position or angle is beyond the bounds."""
    ang = np.deg2rad(rows[:, 3:]) if degrees else rows[:, 3:]
    bad = (np.abs(rows[:, :3]) > MAX_POSITION).any(axis=1) | (np.abs(ang) > MAX_ANGLE).any(axis=1)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        where = f"{source}, line {k + 2}" if source else "--pose"
        raise KinematicsError(
            f"{where}: pose {', '.join(f'{v:g}' for v in rows[k])} is beyond |position| ≤ "
            f"{MAX_POSITION:g} m and |angle| ≤ {MAX_ANGLE:g} rad: not a pose of a rig"
        )


def _row_violations(plat, pose: Pose, feasible: np.ndarray) -> list[str]:
    """Per row: "" when feasible, else every broken limit (leg and limit), "; "-joined."""
    return [
        "" if ok else "; ".join(str(v) for v in plat.violations(pose[k]))
        for k, ok in enumerate(feasible)
    ]


def _ik(args) -> int:
    _check_out(args)
    plat = load_platform_arg(args.platform)
    if args.pose is not None:
        rows = np.array([args.pose])
    else:
        rows = read_csv_columns(args.csv, POSE_COLUMNS)
    _check_pose_rows(rows, args.csv or "", args.deg)
    pose = Pose.from_angles(rows[:, :3], rows[:, 3:], args.convention, degrees=args.deg)
    st = plat.inverse_kinematics(pose, strict=args.strict)
    coords = st.coordinates
    if args.pose is not None:
        print("leg  coordinate (m)")
        for i, c in enumerate(coords[0]):
            print(f"{i + 1:>3}  {c:.9f}")
        v = plat.violations(pose[0])
        for item in v:
            print(f"warning: {item}")
        return 0
    feasible = np.atleast_1d(plat.in_workspace(pose)) & np.isfinite(coords).all(axis=1)
    why = _row_violations(plat, pose, feasible)
    header = POSE_COLUMNS + LEG_COLUMNS + ["feasible", "violation"]
    lines = (
        [format_value(v) for v in r] + [str(int(ok)), text]
        for r, ok, text in zip(np.c_[rows, coords], feasible, why, strict=True)
    )
    if args.out:
        with atomic_open(args.out) as fh:
            w = csv.writer(fh)
            w.writerow(header)
            w.writerows(lines)
        print(f"wrote {len(rows)} rows to {args.out}")
    else:
        w = csv.writer(sys.stdout, lineterminator="\n")
        w.writerow(header)
        w.writerows(lines)
    n_bad = int((~feasible).sum())
    if n_bad:
        k = int(np.flatnonzero(~feasible)[0])
        print(
            f"warning: {n_bad} of {len(rows)} poses are outside the workspace (first: "
            f"{args.csv}, line {k + 2}: {why[k].split('; ')[0]}); see the feasible and "
            "violation columns"
            + ("" if args.allow_infeasible else "; exit 1 (--allow-infeasible to accept)"),
            file=sys.stderr,
        )
        return 0 if args.allow_infeasible else 1
    return 0


def _f9(v: float) -> str:
    """``v`` to 9 decimals, without the sign of a value that rounds to zero ("-0.000000000")."""
    s = f"{v:.9f}"
    return s[1:] if s.startswith("-") and float(s) == 0.0 else s


def _fk_where(args, lines, k: int) -> str:
    """Where row ``k`` came from: the file and line, or the --lengths option."""
    return f"{args.csv}, line {lines[k]}" if lines is not None else "--lengths"


def _fk(args) -> int:
    _check_out(args)
    plat = load_platform_arg(args.platform)
    if args.lengths is not None:
        rows, lines = np.array([args.lengths]), None
    else:
        rows, lines = read_csv_columns(args.csv, LEG_COLUMNS, line_numbers=True)
    if plat.home is None:
        raise KinematicsError("this platform has no home pose to start forward kinematics from")
    if not args.max_condition >= 1.0:
        raise KinematicsError(f"--max-condition {args.max_condition:g} must be >= 1")
    if plat.stroke is not None:  # the first row off its stroke, named by its line
        bad = np.logical_or(*outside_stroke(rows, plat.stroke))
        if bad.any():
            k, i = (int(v) for v in np.argwhere(bad)[0])
            lo, hi = plat.stroke[i]
            raise WorkspaceError(
                f"{_fk_where(args, lines, k)}: leg {i + 1} coordinate {rows[k, i]:.6g} m is "
                f"outside its stroke [{lo:.6g}, {hi:.6g}] m"
            )
    poses, info = plat.forward_kinematics(
        rows, continuation=args.continuation, max_condition=args.max_condition, return_info=True
    )
    cond = np.atleast_1d(info.condition)
    near = np.atleast_1d(info.near_singular)
    if near.any():
        k = int(np.flatnonzero(near)[0])
        raise SingularityError(
            f"{_fk_where(args, lines, k)}: the forward-kinematics solution is near-singular, "
            f"cond(K^L) = {cond[k]:.3e} > --max-condition {args.max_condition:.1e}; its pose "
            "error may reach cond(K^L)·1e-16 (m, rad); pass a larger --max-condition to accept it"
        )
    ang = poses.angles(args.convention, degrees=args.deg)
    out = np.c_[poses.position, ang]
    unit = "deg" if args.deg else "rad"
    if args.lengths is not None:
        x = [_f9(v) for v in out[0]]
        print(f"position (m): x = {x[0]}, y = {x[1]}, z = {x[2]}")
        print(f"angles ({args.convention}, {unit}): {x[3]} {x[4]} {x[5]}")
        print(f"cond(K^L) = {cond[0]:.4g} (refused above {args.max_condition:.0e})")
        # the lengths were checked against the strokes; the joint-angle limits were not
        for item in plat.violations(poses[0]):
            if item.kind.endswith("joint"):
                print(f"warning: {item}")
        return 0
    header = LEG_COLUMNS + POSE_COLUMNS + ["condition"]  # condition: cond(K^L), FKInfo
    if args.out:
        write_csv(args.out, header, np.c_[rows, out, cond])
        print(f"wrote {len(rows)} rows to {args.out}")
    else:
        print(",".join(header))
        for r in np.c_[rows, out, cond]:
            print(",".join(format_value(v) for v in r))
    return 0
