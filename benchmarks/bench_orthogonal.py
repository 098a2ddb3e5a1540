"""Benchmarks of the 3-2-1 platform: model ``rhs`` µs and tracking-run wall time.

Run alone: ``.venv/bin/python benchmarks/bench_orthogonal.py``; benchmarks/run.py collects
``run()``. ``liu2012`` preset; the 6-DOF model runs its numba kernels, the planar model is
numpy. The tracking runs are the nominal scenario of docs/orthogonal.md (the scaled
ellipse s = 0.05, exact-model computed torque) for 5 s of
simulated time (DOP853, rtol 1e-10 / atol 1e-12 continuous; RK4 per sample at 1 kHz ZOH);
the real-time factor is simulated time / wall time. About 10 s in all.
"""

from __future__ import annotations

import time

import numpy as np

import hexadyn as hd
from _timing import median_us
from hexadyn.control.liu321 import OrthogonalComputedTorque, run_tracking, scaled_ellipse
from hexadyn.control.tracking import design_gains


def run() -> list[tuple]:
    plat = hd.preset("liu2012")
    model = hd.OrthogonalModel(plat)
    planar = hd.PlanarModel(plat)
    x = model.state_from_coordinates(np.full(6, 0.01), np.full(6, 0.05))
    F = model.equilibrium_forces(plat.home) + 0.5
    ctl = OrthogonalComputedTorque(model, scaled_ellipse(), design_gains())
    xp = np.array([0.01, -0.01, 0.02, 0.1, 0.0, -0.1])
    up = np.array([0.5, 26.0, 14.0])
    t_rhs = median_us(lambda: model.rhs(0.0, x, F), 2000)
    t_planar = median_us(lambda: planar.rhs(0.0, xp, up), 2000)
    t_ctl = median_us(lambda: ctl(0.3, x), 1000)
    rows = [
        ("3-2-1 rhs, 6-DOF", f"{t_rhs:.2f} µs", "≤ 3 µs", t_rhs <= 3.0),
        ("3-2-1 rhs, planar (numpy)", f"{t_planar:.1f} µs", "(for scale)", None),
        ("3-2-1 computed-torque law, 6-DOF", f"{t_ctl:.1f} µs", "(for scale)", None),
    ]
    T = 5.0
    for label, kw in (
        ("6-DOF CTC, continuous", {}),
        ("planar CTC, continuous", {"model": "planar"}),
        ("6-DOF CTC, 1 kHz ZOH + noise", {"rate": 1000.0, "noise": 1e-5}),
    ):
        t0 = time.perf_counter()
        run_tracking(plat, duration=T, **kw)
        wall = time.perf_counter() - t0
        rows.append(
            (
                f"tracking run {T:g} s, {label}",
                f"{wall:.2f} s wall ({T / wall:.2g}× real time)",
                "(for scale)",
                None,
            )
        )
    return rows


if __name__ == "__main__":
    for row in run():
        print(" | ".join(str(c) for c in row))
