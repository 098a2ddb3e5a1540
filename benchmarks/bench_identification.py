"""Benchmark of the identification: eight parameters from 20 s of logs at 1 kHz (noise 1e-5 m
on the lengths, 1 mA on the currents; a closed-loop log, inputs held between samples), both
steps, wall time of ``hd.identify``; and the regressor of those 20 000 samples.

Run alone: ``.venv/bin/python benchmarks/bench_identification.py``; benchmarks/run.py collects
``run()`` (about two minutes on two free cores, most of it building the log). Target:
identify < 60 s of CPU time (every thread of the process; the wall time, shown too, also
counts the other jobs of a shared VM, whose load average the row shows). The log:
``yildiz2012_damped`` with changed parameters in a sampled P loop on the leg lengths around
multisine voltages (the compiled plant of ``hexadyn.simulation.compiled_run.closed_loop``).
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np

import hexadyn as hd
from hexadyn.identification.parameters import ParameterSpace
from hexadyn.simulation.compiled_run import closed_loop

PARAMS = ["m_p", "I_xx", "I_yy", "I_zz", "R_L", "La", "Ra", "Kt"]


def _log(duration: float = 20.0, dt: float = 1e-3, seed: int = 1):
    """A 20 s log of a rig under a sampled joint-space P loop (zero-order hold at 1 kHz,
    ``compiled_run.closed_loop``) around multisine voltages: the open-loop platform is a
    saddle and would leave its stroke."""
    start = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    true = start.with_params(
        m_p=1.52, I_P=np.diag([0.0205, 0.0198, 0.0101]), R_L=0.09, La=0.0018, Ra=9.4, Kt=10.6
    )
    f = np.array([[0.7, 1.9, 3.1], [0.9, 2.3, 3.7], [1.1, 2.9, 4.3], [1.3, 1.7, 4.9],
                  [0.8, 2.1, 3.3], [1.2, 2.7, 4.1]])  # fmt: skip
    ph = np.random.default_rng(0).uniform(0, 2 * np.pi, f.shape)
    plat = true.platform
    home = plat.home
    Vh = true.holding_voltages(home)
    L0 = plat.inverse_kinematics(home).lengths

    def controller(t, x):
        pose = hd.Pose.from_quaternion(x[:3], x[3:7], scalar_first=True)
        L = plat.inverse_kinematics(pose).lengths
        s = np.sin(2 * np.pi * f * t + ph).sum(axis=1)
        return Vh + 0.15 * s - 300.0 * (L - L0)

    run = closed_loop(true, true.state(home), controller, 1.0 / dt, duration)
    x = run.x
    L = plat.inverse_kinematics(hd.Pose.from_quaternion(x[:, :3], x[:, 3:7], scalar_first=True))
    U = np.vstack([run.u, run.u[-1:]])
    rng = np.random.default_rng(seed)
    log = hd.Measurement(
        run.t, L.lengths + rng.normal(0, 1e-5, L.lengths.shape), voltages=U,
        currents=x[:, 13:] + rng.normal(0, 1e-3, (len(run.t), 6)), hold="zoh",
    )  # fmt: skip
    return start, true, log, run.message


def run() -> list[tuple]:
    start, true, log, message = _log()
    if len(log) < 20001:
        return [("identify, 8 parameters, 20 s at 1 kHz", f"log stopped: {message}", "< 60 s",
                 False)]  # fmt: skip
    load0 = os.getloadavg()[0]
    t0, c0 = time.perf_counter(), time.process_time()
    res = hd.identify(start, log, PARAMS)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    load = 0.5 * (load0 + os.getloadavg()[0])
    inside = sum(
        res.intervals[n][0] <= float(ParameterSpace(true, [n]).start()[0]) <= res.intervals[n][1]
        for n in PARAMS
    )
    f = res.filtered[0]
    t1 = time.perf_counter()
    start.regressor(f.pose, f.twist, f.accel)
    t_reg = time.perf_counter() - t1
    return [
        (
            "identify, 8 parameters, 20 s at 1 kHz (steps 1 + 2)",
            f"{cpu:.1f} s CPU, {wall:.1f} s wall at load {load:.1f} on {os.cpu_count()} cores "
            f"({res.step2.n_jacobians} replays with sensitivities; {inside}/8 inside their "
            "95 % intervals)",
            "< 60 s CPU",
            cpu < 60.0,
        ),
        ("model.regressor, 20 001 states (12 columns)", f"{t_reg:.2f} s", "-", None),
    ]


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).parent))
    for row in run():
        print(row)
