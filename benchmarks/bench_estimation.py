"""Estimation benchmark: the 20 mm, 0.5 Hz circle on ``yildiz2012`` sampled at 1 kHz with
encoders (1 µm resolution, 10 µm noise, one sample of delay), timed warm: the LQR as it is
(forward kinematics of the measured lengths) and the LQG (the LQR fed by the extended Kalman
filter on the model: per sample the exact 19-state Jacobian, the RK4 transition matrix of the
18-state linearisation and the update), the whole ``track()`` call; the filter's position
error. Target: the LQG's run at most 6× the LQR's wall time (a ratio, so that it holds on a
loaded machine; measured 2.0–3.9× here: 204 ms against 53 ms for 2 s, 10× against 38× real
time).

Run alone: ``.venv/bin/python benchmarks/bench_estimation.py``.
"""

from __future__ import annotations

import numpy as np

from _timing import best_s
from hexadyn.control.closed_loop import default_circle, track
from hexadyn.control.estimation import filter_estimates, lqg
from hexadyn.control.sensors import Sensors
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.geometry.presets import preset

TARGET = 6.0  # LQG wall time / LQR wall time


def run() -> list[tuple[str, str, str, bool | None]]:
    model = BondGraphModel(preset("yildiz2012"))
    traj = default_circle(model)
    sensors = Sensors(encoder_resolution=1e-6, encoder_noise=1e-5, delay_samples=1)
    ctl = lqg(model, traj, rate=1000.0, sensors=sensors)
    T = 2.0
    rows: list[tuple[str, str, str, bool | None]] = []
    walls = []
    for name, c in (("LQR (FK of the encoders)", "lqr"), ("LQG (EKF + LQR)", ctl)):
        track(model, traj, c, duration=0.01, rate=1000.0, sensors=sensors)  # warm

        def go(c=c):
            return track(model, traj, c, duration=T, rate=1000.0, sensors=sensors)

        wall = best_s(go, repeat=3)
        walls.append(wall)
        res = go()
        err = float(np.max(np.abs(res.error[500:, :3])))
        extra = ""
        if c is ctl:
            E = filter_estimates(res)
            est = np.linalg.norm(E[100:-1, :3] - res.x[100:-1, :3], axis=1)
            extra = f"; filter position error RMS {np.sqrt(np.mean(est**2)) * 1e6:.1f} µm"
        rows.append(
            (
                f"estimation: {name} circle, encoders, 1 kHz (compiled, track())",
                f"{wall * 1e3:.0f} ms for {T:g} s = {T / wall:.0f}× real time (best of 3, "
                f"{wall / walls[0]:.1f}× the LQR's); "
                f"max |e_t| {err * 1e6:.0f} µm after 0.5 s{extra}",
                f"≤ {TARGET:g}× the LQR's wall time" if c is ctl else "-",
                walls[-1] <= TARGET * walls[0] if c is ctl else None,
            )
        )
    return rows


if __name__ == "__main__":
    for row in run():
        print(" | ".join(str(c) for c in row))
