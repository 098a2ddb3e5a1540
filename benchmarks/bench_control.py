"""Closed-loop control benchmark: wall time and real-time factor of tracking the 20 mm, 0.5 Hz
circle on ``yildiz2012`` sampled at 1 kHz (zero-order hold, 4 RK4 sub-steps per period for
the −Ra/La pole): the whole ``track()`` call, reference sampling, workspace check and metrics
included. The compiled loop (:func:`hexadyn.control.closed_loop.sampled_run`, timed warm,
after one call that loads or compiles the kernels) for CTC, joint PD and LQR, and CTC with
1e-5 m leg-length noise (forward kinematics per sample); for comparison the same CTC as a
plain Python callable (the Python zero-order-hold loop) and the continuous LSODA run. The
controllers are designed once before the timed runs (the LQR's linearisation and Riccati
solve are reported apart). The README's user-written joint PID as a
:class:`~hexadyn.control.compiled.CompiledController` and as the same law in a plain Python
callable (speed and trajectory agreement). Target: ≥ 50× real time at 1 kHz on one core (the
compiled loop is single-threaded).

Run alone: ``.venv/bin/python benchmarks/bench_control.py``.
"""

from __future__ import annotations

import time

import numba
import numpy as np

from _timing import best_s
from hexadyn.control.closed_loop import default_circle, track
from hexadyn.control.compiled import (
    CONTROLLER_SIG,
    CompiledController,
    leg_lengths,
    reference_leg_lengths,
)
from hexadyn.control.controllers import make_controller
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.geometry.presets import preset
from hexadyn.pose import Pose
from hexadyn.rotations import matrix_from_quat_wxyz

TARGET = 50.0  # × real time


@numba.njit(CONTROLLER_SIG)
def pid(t, x, ref, z, p, u):  # the README's joint-space PID (feed-forward, anti-windup)
    L, Ld = leg_lengths(x, p[11:])
    Lr, Ldr = reference_leg_lengths(ref, p[11:])
    for i in range(6):
        e = Lr[i] - L[i]
        z[i] = min(max(z[i] + p[10] * e, -p[9] / p[7]), p[9] / p[7])
        u[i] = p[i] + p[6] * e + p[7] * z[i] + p[8] * (Ldr[i] - Ld[i])
    return 0


def _python_pid(model, traj, p):
    """The same PID as a plain callable V = f(t, x) (the Python loop)."""
    z = np.zeros(6)

    def f(t, x):
        kin = model.leg_kinematics(Pose(x[:3], matrix_from_quat_wxyz(x[3:7])), x[7:13])
        kin_d = model.leg_kinematics(traj.pose(t), traj.twist(t))
        e = kin_d.L - kin.L
        z[:] = np.clip(z + p[10] * e, -p[9] / p[7], p[9] / p[7])
        return p[:6] + p[6] * e + p[7] * z + p[8] * (kin_d.Ldot - kin.Ldot)

    return f


def _user_pid_rows(model, traj) -> list[tuple[str, str, str, bool | None]]:
    p = np.r_[model.holding_voltages(model.platform.home), 1e4, 1e5, 150.0, 2.0, 1e-3,
              model.kernel_data]  # fmt: skip
    ctl = CompiledController(pid, p, n_state=6)
    T = 4.0
    track(model, traj, ctl, duration=0.01, rate=1000.0)  # warm
    wall = best_s(lambda: track(model, traj, ctl, duration=T, rate=1000.0), repeat=3)
    Ts = 0.5
    fast = track(model, traj, ctl, duration=Ts, rate=1000.0)
    t0 = time.perf_counter()
    slow = track(model, traj, _python_pid(model, traj, p), duration=Ts, rate=1000.0)
    wall_py = time.perf_counter() - t0
    dev = float(np.max(np.abs(fast.x[:, :3] - slow.x[:, :3])))
    return [
        (
            "control: user joint PID (CompiledController) circle, 1 kHz ZOH",
            f"{wall * 1e3:.0f} ms for {T:g} s = {T / wall:.0f}× real time (best of 3)",
            f"≥ {TARGET:g}× on one core",
            T / wall >= TARGET,
        ),
        (
            "control: the same PID as a plain callable (Python loop)",
            f"{wall_py:.2f} s for {Ts:g} s = {Ts / wall_py:.2f}× real time; "
            f"max |Δt| {dev:.1e} m vs compiled",
            "≤ 1e-9 m",
            dev <= 1e-9,
        ),
    ]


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
    rows += _user_pid_rows(model, traj)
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
