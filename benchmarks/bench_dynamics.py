"""Benchmark of the plain-numpy dynamic model (issue 3): µs per call, median over repeats.

Run alone: ``.venv/bin/python benchmarks/bench_dynamics.py``; benchmarks/run.py collects
``run()``. Targets: ``rhs`` ≤ 20 µs is the compiled fast path's target (the performance
issue); this numpy twin is the obviously-right reference (spec §9.3: ~175–200 µs).
"""

from __future__ import annotations

import numpy as np

import hexadyn as hd
from _timing import median_us


def run() -> list[tuple[str, str, str]]:
    model = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    home = model.platform.home
    twist = np.array([0.1, -0.2, 0.3, 0.01, 0.02, -0.03])
    x = model.state(home, twist)
    u = model.holding_voltages(home) + 0.1
    F = model.holding_forces(home)
    rows = [
        (
            "dynamics: rhs (numpy)",
            f"{median_us(lambda: model.rhs(0.0, x, u), 500, 7):.1f} µs",
            "≤ 20 µs (compiled path); numpy twin ~200 µs",
        ),
        (
            "dynamics: forward_dynamics (numpy)",
            f"{median_us(lambda: model.forward_dynamics(home, twist, F), 500, 7):.1f} µs",
            "-",
        ),
        (
            "dynamics: jacobian 19×19 (complex step)",
            f"{median_us(lambda: model.jacobian(0.0, x, u), 50, 5):.0f} µs",
            "-",
        ),
        (
            "dynamics: linearize 18×18 (complex step)",
            f"{median_us(lambda: model.linearize(x, u), 50, 5):.0f} µs",
            "-",
        ),
    ]
    return rows


if __name__ == "__main__":
    for name, value, target in run():
        print(f"{name:45s} {value:>12s}   target {target}")
