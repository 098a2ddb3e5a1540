"""Closed-loop control benchmark (issue 7): wall time and real-time factor of a computed-torque
run of the 20 mm, 0.5 Hz circle on ``yildiz2012``, sampled at 1 kHz (zero-order hold) and
continuous. Target: ≥ 50× real time at 1 kHz on one core (through compiled code, issue 10).

Run alone: ``.venv/bin/python benchmarks/bench_control.py``.
"""

from __future__ import annotations

import time

import hexadyn as hd
from hexadyn.control import stewart as cs


def _rtf(fn, sim_time: float) -> tuple[float, float]:
    t0 = time.perf_counter()
    fn()
    wall = time.perf_counter() - t0
    return wall, sim_time / wall


def run() -> list[tuple[str, str, str]]:
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    traj = cs.default_circle(model)
    T = 0.5
    wall, rtf = _rtf(lambda: cs.track(model, traj, "ctc", duration=T, rate=1000.0), T)
    rows = [
        (
            "control: CTC circle, 1 kHz ZOH (numpy)",
            f"{wall:.2f} s for {T:g} s = {rtf:.2f}× real time",
            "≥ 50× (compiled path)",
        )
    ]
    wall, rtf = _rtf(lambda: cs.track(model, traj, "ctc", duration=T), T)
    rows.append(
        (
            "control: CTC circle, continuous LSODA (numpy)",
            f"{wall:.2f} s for {T:g} s = {rtf:.2f}× real time",
            "-",
        )
    )
    return rows


if __name__ == "__main__":
    for row in run():
        print(" | ".join(row))
