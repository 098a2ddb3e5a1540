"""Closed-loop control benchmark: wall time and real-time factor of tracking the 20 mm, 0.5 Hz
circle on ``yildiz2012`` sampled at 1 kHz (zero-order hold, 4 RK4 sub-steps per period for
the −Ra/La pole): the whole ``track()`` call, reference sampling, workspace check and metrics
included. The compiled loop (:func:`hexadyn.control.closed_loop.sampled_run`, timed warm,
after one call that loads or compiles the kernels) for CTC, joint PD and LQR, and CTC with
1e-5 m leg-length noise (forward kinematics per sample); for comparison the same CTC as a
plain Python callable (the Python zero-order-hold loop) and the continuous LSODA run. The
controllers are designed once before the timed runs (the LQR's linearisation and Riccati
solve are reported apart). Target: ≥ 50× real time at 1 kHz on one core (the compiled loop
is single-threaded).

Run alone: ``.venv/bin/python benchmarks/bench_control.py``.
"""

from __future__ import annotations

import time

from _timing import best_s
from hexadyn.control.closed_loop import default_circle, track
from hexadyn.control.controllers import make_controller
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.geometry.presets import preset

TARGET = 50.0  # × real time


def run() -> list[tuple[str, str, str, bool | None]]:
    model = BondGraphModel(preset("yildiz2012"))
    traj = default_circle(model)
    rows: list[tuple[str, str, str, bool | None]] = []
    T = 4.0
    for kind, noise in (("ctc", 0.0), ("pd", 0.0), ("lqr", 0.0), ("ctc", 1e-5)):
        t0 = time.perf_counter()
        ctl = make_controller(model, traj, kind)  # the design (LQR: linearise + CARE)
        design = time.perf_counter() - t0

        def go(ctl=ctl, noise=noise):
            return track(model, traj, ctl, duration=T, rate=1000.0, noise=noise)

        track(model, traj, ctl, duration=0.01, rate=1000.0, noise=noise)  # warm
        wall = best_s(go, repeat=3)
        rtf = T / wall
        extra = f"; design {design * 1e3:.0f} ms once" if kind == "lqr" else ""
        what = f"{kind.upper()} circle" + (f", {noise:g} m leg noise" if noise else "")
        rows.append(
            (
                f"control: {what}, 1 kHz ZOH (compiled, track())",
                f"{wall * 1e3:.0f} ms for {T:g} s = {rtf:.0f}× real time (best of 3){extra}",
                f"≥ {TARGET:g}× on one core",
                rtf >= TARGET,
            )
        )
    T = 0.5
    ctl = make_controller(model, traj, "ctc")
    wall = best_s(
        lambda: track(model, traj, lambda t, x: ctl(t, x), duration=T, rate=1000.0), repeat=1
    )
    rows.append(
        (
            "control: CTC circle, 1 kHz ZOH (plain callable, Python loop)",
            f"{wall:.2f} s for {T:g} s = {T / wall:.2f}× real time",
            "-",
            None,
        )
    )
    wall = best_s(lambda: track(model, traj, ctl, duration=T), repeat=1)
    rows.append(
        (
            "control: CTC circle, continuous LSODA",
            f"{wall:.2f} s for {T:g} s = {T / wall:.2f}× real time",
            "-",
            None,
        )
    )
    return rows


if __name__ == "__main__":
    for row in run():
        print(" | ".join(str(c) for c in row))
