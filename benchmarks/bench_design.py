"""Design-analysis benchmarks on ``yildiz2012``: the workspace volume (two 41³ grid passes:
IK, joint limits and cond K^L per cell) as poses evaluated per second, and one stiffness
analysis (kernel, holding forces, inertia, generalised eigenproblem). Medians of repeated
timings after a warm-up call."""

from __future__ import annotations

import hexadyn as hd
from _timing import median_us


def run() -> list[tuple]:
    plat = hd.preset("yildiz2012")
    model = hd.BondGraphModel(plat)
    hd.workspace(plat, resolution=11)  # warm-up (kernels loaded)
    n = 2 * 41**3
    t_ws = median_us(lambda: hd.workspace(plat, resolution=41), number=1, repeat=3) * 1e-6
    hd.stiffness(model, None, 1e6)
    t_k = median_us(lambda: hd.stiffness(model, None, 1e6), number=50)
    return [
        (
            "workspace volume, 2 x 41^3 cells",
            f"{n / t_ws:.3g} poses/s",
            ">= 1e5 poses/s",
            n / t_ws >= 1e5,
        ),
        ("one stiffness analysis", f"{t_k:.0f} us", "<= 2000 us", t_k <= 2000.0),
    ]
