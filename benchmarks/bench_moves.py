"""Minimum-time move benchmark on ``yildiz2012``: one voltage-limited
:func:`hexadyn.point_to_point` (201 path samples, rtol 1e-6: the duration bisection, each
step the inverse dynamics at every sample) and one speed-limited (closed form). Medians of
repeated timings after a warm-up call."""

from __future__ import annotations

import hexadyn as hd
from _timing import median_us


def run() -> list[tuple]:
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    home = model.platform.home
    end = hd.Pose.from_angles(home.position + [0.02, -0.01, 0.015], [0.03, -0.02, 0.05])

    def volt():
        return hd.point_to_point(model, home, end, voltage_limit=8.0)

    def speed():
        return hd.point_to_point(model, home, end, speed_limit=0.05)

    volt()
    t_v = median_us(volt, number=1, repeat=3) * 1e-6
    t_s = median_us(speed, number=5) * 1e-3
    return [
        ("voltage-limited point_to_point, 201 samples", f"{t_v:.3g} s", "<= 2 s", t_v <= 2.0),
        ("speed-limited point_to_point, 201 samples", f"{t_s:.3g} ms", "<= 50 ms", t_s <= 50.0),
    ]
