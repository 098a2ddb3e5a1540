"""Kinematics benchmarks (issue "Foundation"): batched IK, one FK solve, one Jacobian.

On the ``yildiz2012`` preset at the README's worked-example pose t = (0.01, −0.02, 0.42) m,
angles (0.05, −0.03, 0.1) rad. FK starts from home (4 Newton iterations to 1e-12 m plus the
polishing step) through ``Platform.forward_kinematics`` (input checks included), once with
``backend="numba"`` (the compiled kernel :mod:`hexadyn.kinematics.fk_kernels`, where numba is installed;
its compile/cache load happens before the timing) and once with ``backend="numpy"``. IK and
the Jacobians are the numpy path. Medians of repeated timings; a few seconds in all.
"""

from __future__ import annotations

import numpy as np

import hexadyn as hd
from _timing import median_us
from hexadyn.dynamics.compiled import numba_available


def run() -> list[tuple[str, str, str]]:
    plat = hd.preset("yildiz2012")
    rng = np.random.default_rng(0)
    n = 100_000
    poses = hd.Pose.from_angles(
        plat.home.position + rng.uniform(-0.03, 0.03, (n, 3)), rng.uniform(-0.1, 0.1, (n, 3))
    )
    plat.inverse_kinematics(poses)  # warm-up
    t_ik = median_us(lambda: plat.inverse_kinematics(poses), number=1, repeat=7) * 1e-6
    pose = hd.Pose.from_angles([0.01, -0.02, 0.42], [0.05, -0.03, 0.1])
    L = plat.inverse_kinematics(pose).lengths
    fk_rows = []
    # the target is met by the default path (compiled where numba is installed); the numpy
    # twin is the fallback and is shown for comparison
    for backend, target in (("numba", "<= 50 us"), ("numpy", "(fallback; no target)")):
        name = f"one FK solve ({backend}, Newton from home)"
        if backend == "numba" and not numba_available():
            fk_rows.append((name, "numba not installed", target))
            continue
        back = plat.forward_kinematics(L, backend=backend)  # compiles / loads the kernel
        assert np.abs(back.position - pose.position).max() < 1e-14
        t_fk = median_us(lambda b=backend: plat.forward_kinematics(L, backend=b), number=300)
        fk_rows.append((name, f"{t_fk:.1f} us", target))
    t_j = median_us(lambda: plat.jacobian(pose), number=3000)
    t_jt = median_us(lambda: plat.leg_angular_jacobian(pose), number=3000)
    return [
        (f"batched IK ({n} poses)", f"{n / t_ik:.3g} poses/s", ">= 1e6 poses/s"),
        *fk_rows,
        ("one Jacobian K^L", f"{t_j:.1f} us", "<= 10 us"),
        ("one K^theta (6, 3, 6)", f"{t_jt:.1f} us", "(no target)"),
    ]


if __name__ == "__main__":
    for row in run():
        print(*row, sep="  |  ")
