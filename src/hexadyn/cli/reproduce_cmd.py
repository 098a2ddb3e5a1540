"""``hexadyn reproduce``: the main job (what ``make demo`` runs).

At this stage it prints the preset summary and a worked IK/FK example; the simulation and
stability layers add the papers' scenarios and Table 1 to it.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from ..pose import Pose
from ..presets import preset


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("reproduce", help="reproduce the papers' results into a report folder")
    p.add_argument("--preset", default="yildiz2012")
    p.add_argument("--out", default="report", help="report folder (default: report)")
    p.set_defaults(func=_reproduce)


def _reproduce(args) -> int:
    plat = preset(args.preset)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    lines = [plat.summary(), ""]
    pose = Pose.from_angles([0.01, -0.02, 0.42], [0.05, -0.03, 0.1])
    L = plat.inverse_kinematics(pose, strict=True).lengths
    back = plat.forward_kinematics(L)
    lines.append(
        "worked example: IK then FK at t = (0.01, -0.02, 0.42) m, angles (0.05, -0.03, 0.1) rad"
    )
    lines.append(f"  leg lengths (m): {np.array2string(L, precision=6)}")
    lines.append(
        f"  FK error: {np.max(np.abs(back.position - pose.position)):.2e} m, "
        f"{np.max(np.abs(back.rotation - pose.rotation)):.2e} (rotation matrix)"
    )
    text = "\n".join(lines)
    print(text)
    (out / "index.md").write_text("# hexadyn report\n\n```\n" + text + "\n```\n", encoding="utf-8")
    print(f"\nreport written to {out / 'index.md'}")
    return 0
