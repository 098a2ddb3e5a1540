"""Benchmark of the model kernels against MuJoCo: µs per ``model.rhs`` and
``model.forward_dynamics`` (one call from Python, argument checks included) for the papers'
leg and the two-body leg, beside MuJoCo's ``mj_forward`` on the exported two-body MJCF, in
the same run.

Run alone: ``.venv/bin/python benchmarks/bench_two_body.py``; benchmarks/run.py collects
``run()``. Target: ``rhs`` and ``forward_dynamics`` ≤ 0.3 × mj_forward (and
``forward_dynamics`` ≤ 3 µs).
"""

from __future__ import annotations

import numpy as np

import hexadyn as hd
from _timing import median_us


def run() -> list[tuple]:
    two = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    paper = two.with_legs(None)
    home = two.platform.home
    pose = hd.Pose.from_angles(home.position + [0.005, -0.004, 0.01], [0.03, -0.02, 0.05])
    twist = np.array([0.1, -0.2, 0.3, 0.01, 0.02, -0.03])
    F = two.holding_forces(home) + 0.5
    u = two.holding_voltages(home) + 0.1
    calls = {}
    for name, m in (("papers' leg", paper), ("two-body leg", two)):
        x = m.state(pose, twist)
        m.rhs(0.0, x, u)
        m.forward_dynamics(pose, twist, F)  # compile / load the kernels
        calls[name] = (
            median_us(lambda m=m, x=x: m.rhs(0.0, x, u), 20000, 7),
            median_us(lambda m=m: m.forward_dynamics(pose, twist, F), 20000, 7),
        )
    try:
        import mujoco
    except ImportError:
        rows = []
        for name, (t_rhs, t_fd) in calls.items():
            rows.append((f"model.rhs, {name}", f"{t_rhs:.2f} µs", "-", None))
            rows.append((f"model.forward_dynamics, {name}", f"{t_fd:.2f} µs", "≤ 3 µs", t_fd <= 3))
        rows.append(("mj_forward (MuJoCo)", "mujoco not installed", "-", None))
        return rows
    from hexadyn.analysis.verify import MujocoMechanism

    mech = MujocoMechanism(two.with_params(R_theta=0.0))
    mech.set_state(pose, twist, F)
    m, d = mech.m, mech.d
    t_mj = median_us(lambda: mujoco.mj_forward(m, d), 5000, 7)
    rows = []
    for name, (t_rhs, t_fd) in calls.items():
        rows.append(
            (
                f"model.rhs, {name}",
                f"{t_rhs:.2f} µs = {t_rhs / t_mj:.2f} × mj_forward",
                "≤ 0.3 × mj_forward",
                t_rhs <= 0.3 * t_mj,
            )
        )
        rows.append(
            (
                f"model.forward_dynamics, {name}",
                f"{t_fd:.2f} µs = {t_fd / t_mj:.2f} × mj_forward",
                "≤ 0.3 × mj_forward and ≤ 3 µs",
                t_fd <= 0.3 * t_mj and t_fd <= 3.0,
            )
        )
    rows.append(("mj_forward on the exported two-body MJCF", f"{t_mj:.2f} µs", "(reference)", None))
    return rows


if __name__ == "__main__":
    for row in run():
        print(" | ".join(str(c) for c in row))
