"""Kinematics benchmarks: batched IK, one FK solve, one Jacobian, on ``yildiz2012``.

At the README's worked-example pose t = (0.01, −0.02, 0.42) m, angles (0.05, −0.03, 0.1)
rad. FK starts from home (4 Newton iterations to 1e-12 m plus the polishing step) through
``Platform.forward_kinematics`` (input checks included; the compiled Newton kernel of
:mod:`hexadyn.kinematics.fk_kernels`, loaded before the timing). Medians of repeated
timings; a few seconds in all.
"""

from __future__ import annotations

import numpy as np

import hexadyn as hd
from _timing import median_us


def run() -> list[tuple]:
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
    back = plat.forward_kinematics(L)  # compiles / loads the kernel
    assert np.abs(back.position - pose.position).max() < 1e-14
    t_fk = median_us(lambda: plat.forward_kinematics(L), number=300)
    t_j = median_us(lambda: plat.jacobian(pose), number=3000)
    t_jt = median_us(lambda: plat.leg_angular_jacobian(pose), number=3000)
    return [
        (f"batched IK ({n} poses)", f"{n / t_ik:.3g} poses/s", ">= 1e6 poses/s", n / t_ik >= 1e6),
        ("one FK solve (Newton from home)", f"{t_fk:.1f} us", "<= 50 us", t_fk <= 50.0),
        ("one Jacobian K^L", f"{t_j:.1f} us", "<= 10 us", t_j <= 10.0),
        ("one K^theta (6, 3, 6)", f"{t_jt:.1f} us", "(for scale)", None),
    ]


if __name__ == "__main__":
    for row in run():
        print(*row, sep="  |  ")
