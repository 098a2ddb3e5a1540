"""Benchmark of the two-body leg (issue 8): µs per ``forward_dynamics`` for the papers' leg and
the two-body leg, beside MuJoCo's ``mj_forward`` on the exported MJCF, in the same run.

Run alone: ``.venv/bin/python benchmarks/bench_two_body.py``; benchmarks/run.py collects
``run()``. Target (issue 8): two-body forward dynamics ≤ 1 × mj_forward. The model's
``forward_dynamics`` (leg terms from the numba kernel when numba imports, the rest numpy) is
reported beside :class:`hexadyn.dynamics.two_body.CompiledForwardDynamics` (all in one kernel).
"""

from __future__ import annotations

import numpy as np

import hexadyn as hd
from _timing import median_us


def run() -> list[tuple[str, str, str]]:
    two = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    paper = two.with_legs(None)
    home = two.platform.home
    pose = hd.Pose.from_angles(home.position + [0.005, -0.004, 0.01], [0.03, -0.02, 0.05])
    twist = np.array([0.1, -0.2, 0.3, 0.01, 0.02, -0.03])
    F = two.holding_forces(home) + 0.5
    t_paper = median_us(lambda: paper.forward_dynamics(pose, twist, F), 300, 5)
    t_two = median_us(lambda: two.forward_dynamics(pose, twist, F), 300, 5)
    rows = [
        ("two-body: forward_dynamics, papers' leg (numpy)", f"{t_paper:.1f} µs", "-"),
    ]
    try:
        import mujoco
    except ImportError:
        rows.append(
            (
                "two-body: forward_dynamics, two-body leg (numpy + leg kernel)",
                f"{t_two:.1f} µs",
                "-",
            )
        )
        rows.append(("two-body: mj_forward (MuJoCo)", "mujoco not installed", "-"))
        return rows
    from hexadyn.analysis.verify import MujocoMechanism

    mech = MujocoMechanism(two.with_params(R_theta=0.0))
    mech.set_state(pose, twist, F)
    m, d = mech.m, mech.d
    t_mj = median_us(lambda: mujoco.mj_forward(m, d), 2000, 5)
    rows.append(
        (
            "two-body: forward_dynamics, two-body leg (numpy + leg kernel)",
            f"{t_two:.1f} µs = {t_two / t_mj:.0f} × mj_forward",
            "≤ 1 × mj_forward",
        )
    )
    try:
        from hexadyn.dynamics.two_body import CompiledForwardDynamics

        cfd = CompiledForwardDynamics(two)
        cfd(pose, twist, F)  # compile
        t_c = median_us(lambda: cfd(pose, twist, F), 2000, 5)
        rows.append(
            (
                "two-body: CompiledForwardDynamics (numba, one kernel)",
                f"{t_c:.1f} µs = {t_c / t_mj:.2f} × mj_forward",
                "≤ 1 × mj_forward",
            )
        )
    except hd.ParameterError as exc:  # numba missing
        rows.append(("two-body: CompiledForwardDynamics (numba)", str(exc), "-"))
    rows.append(("two-body: mj_forward on the exported MJCF", f"{t_mj:.1f} µs", "reference"))
    return rows


if __name__ == "__main__":
    for row in run():
        print(" | ".join(row))
