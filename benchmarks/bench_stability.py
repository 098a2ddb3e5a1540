"""Stability benchmarks: poses per second of a stability scan on `yildiz2012`.

20 000 random poses in the workspace around home (±30 mm, z 0.37–0.43 m, angles ±0.1 rad).
Φ-only scans compute Φ by the compiled kernel for chunks of poses and run
``numpy.linalg.eigvals`` on the (chunk, 12, 12) stacks, one thread per core; ``full=True``
adds the model's 18 × 18 linearisation pose by pose. Best of 3 runs (the machine is
shared), a few seconds in all.
Single-pose ``eigen_analysis`` (eigenvectors, mode shapes, full linearisation) is timed too.
"""

from __future__ import annotations

import numpy as np

import hexadyn as hd
from _timing import best_s


def run() -> list[tuple]:
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    rng = np.random.default_rng(0)
    n = 20_000
    pos = np.c_[rng.uniform(-0.03, 0.03, (n, 2)), rng.uniform(0.37, 0.43, n)]
    poses = hd.Pose.from_angles(pos, rng.uniform(-0.1, 0.1, (n, 3)))
    hd.stability_scan(model, poses[:100])  # warm-up
    t_phi = best_s(lambda: hd.stability_scan(model, poses))
    t_full = best_s(lambda: hd.stability_scan(model, poses, full=True))
    pose = poses[0]
    hd.eigen_analysis(model, pose)
    t_one = best_s(lambda: [hd.eigen_analysis(model, pose) for _ in range(200)]) / 200
    return [
        (f"stability_scan Φ eigenvalues ({n} poses)", f"{n / t_phi:,.0f} poses/s",
         ">= 65,000 poses/s", n / t_phi >= 65_000),
        (f"stability_scan full=True, Φ + 18x18 ({n} poses)", f"{n / t_full:,.0f} poses/s",
         "(for scale)", None),
        ("eigen_analysis, one pose (eig + modes + full)", f"{t_one * 1e6:,.0f} µs",
         "(for scale)", None),
    ]  # fmt: skip


if __name__ == "__main__":
    for row in run():
        print(" | ".join(str(c) for c in row))
