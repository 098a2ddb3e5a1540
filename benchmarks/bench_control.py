"""Closed-loop control benchmark (issue 7): wall time and real-time factor of tracking the
20 mm, 0.5 Hz circle on ``yildiz2012`` sampled at 1 kHz (zero-order hold, 4 RK4 sub-steps per
period for the −Ra/La pole): the whole ``track()`` call, reference sampling, workspace check
and metrics included. Compiled loop (hexadyn.control.closed_loop, ``backend="numba"``; timed
warm, after one call that loads or compiles the kernels) for CTC, joint PD and LQR; the numpy
twin and the continuous LSODA run for comparison. The controllers are designed once before
the timed runs (the LQR's linearisation and Riccati solve are reported apart). Target: ≥ 50×
real time at 1 kHz on one core (the compiled loop is single-threaded).

Run alone: ``.venv/bin/python benchmarks/bench_control.py``.
"""

from __future__ import annotations

import time

import hexadyn as hd
from hexadyn.control import stewart as cs


def _rtf(fn, sim_time: float, repeat: int = 1) -> tuple[float, float]:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best, sim_time / best


def run() -> list[tuple[str, str, str]]:
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    traj = cs.default_circle(model)
    rows = []
    try:
        import numba  # noqa: F401

        have_numba = True
    except ImportError:
        have_numba = False
    if have_numba:
        T = 4.0
        for kind in ("ctc", "pd", "lqr"):
            t0 = time.perf_counter()
            ctl = cs.make_controller(model, traj, kind)  # the design (LQR: linearise + CARE)
            design = time.perf_counter() - t0

            def go(ctl=ctl, T=T):
                return cs.track(model, traj, ctl, duration=T, rate=1000.0, backend="numba")

            cs.track(model, traj, ctl, duration=0.01, rate=1000.0, backend="numba")  # warm
            wall, rtf = _rtf(go, T, repeat=3)
            extra = f"; design {design * 1e3:.0f} ms once" if kind == "lqr" else ""
            rows.append(
                (
                    f"control: {kind.upper()} circle, 1 kHz ZOH (compiled, track())",
                    f"{wall * 1e3:.0f} ms for {T:g} s = {rtf:.0f}× real time (best of 3){extra}",
                    "≥ 50× on one core",
                )
            )
    else:
        rows.append(("control: 1 kHz ZOH (compiled)", "skipped: numba not installed", "≥ 50×"))
    T = 0.5
    wall, rtf = _rtf(
        lambda: cs.track(model, traj, "ctc", duration=T, rate=1000.0, backend="numpy"), T
    )
    rows.append(
        (
            "control: CTC circle, 1 kHz ZOH (numpy twin)",
            f"{wall:.2f} s for {T:g} s = {rtf:.2f}× real time",
            "-",
        )
    )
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
