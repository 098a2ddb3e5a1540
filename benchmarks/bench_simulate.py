"""Simulation benchmarks: wall time and real-time factor of ``hd.simulate``.

* The default path (the compiled Radau IIA, events and output energies included) on 2 s of
  scenario 2 with ``yildiz2012_damped`` from the scenario's start state, rtol 1e-8, atol
  1e-10: target ≥ 300× real time, and within 1e-8 m of scipy's Radau at rtol 1e-11.
* The same default path on 2 s of each scenario on ``yildiz2012`` (no end stops), and
  scipy's Radau through ``simulate`` for scale.
* The step-by-step wrapper of ``simulate`` around scipy's solvers (events checked at every
  step, output energies): LSODA and Radau through ``simulate`` against plain ``solve_ivp``
  with the same compiled rhs and Jacobian (``model.rhs_aug``, ``model.jacobian``); target
  ≤ 2× plain.
* The papers' fixed 1e-4 s step ([Y12] §2.3.3) over 0.1 s, compiled Radau IIA and rk4.

Real-time factor = simulated time / wall time; best of several runs (the machine is shared:
timings vary with its load).
"""

from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp

import hexadyn as hd
from _timing import best_s, median_us
from hexadyn.simulation.driver import simulate
from hexadyn.simulation.scenarios import initial_state, scenario

TOL = {"rtol": 1e-8, "atol": 1e-10}
#: the default path's real-time target on 2 s of scenario 2 (yildiz2012_damped)
TARGET_RT = 300.0
#: the default path's agreement with scipy's Radau at rtol 1e-11, m
TARGET_DEV = 1e-8
#: simulate's step-by-step wrapper against plain solve_ivp with the same rhs and Jacobian
TARGET_WRAPPER = 2.0


def _best_cpu_s(fn, repeat: int) -> float:
    """Best CPU time of this process over ``repeat`` calls, s (the machine is shared: the
    wall time also counts the other jobs' share of the cores)."""
    best = np.inf
    for _ in range(repeat):
        t0 = time.process_time()
        fn()
        best = min(best, time.process_time() - t0)
    return best


def _plain_solve_ivp(model, x0, u, duration, method):
    def fun(t, y):
        return model.rhs_aug(y[:19], u, 0)

    def jac(t, y):
        J = np.zeros((21, 21))
        J[:19, :19] = model.jacobian(t, y[:19], u)
        return J

    kw = {"jac": jac} if method in ("Radau", "BDF", "LSODA") else {}
    return solve_ivp(fun, (0.0, duration), np.r_[x0, 0.0, 0.0], method=method, **TOL, **kw)


def run() -> list[tuple]:
    rows: list[tuple] = []
    damped = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    x0 = initial_state(damped)
    u = scenario(2).voltages
    simulate(damped, x0, u, 0.01)  # compile / load the kernels
    wall = best_s(lambda: simulate(damped, x0, u, 2.0), 15)
    cpu = _best_cpu_s(lambda: simulate(damped, x0, u, 2.0), 15)
    res = simulate(damped, x0, u, 2.0)
    rows.append(
        (
            "hd.simulate default path, scenario 2, 2 s, yildiz2012_damped",
            f"{1e3 * wall:.2f} ms wall = {2.0 / wall:.0f}x real time "
            f"(CPU {1e3 * cpu:.2f} ms; {len(res.t)} steps, {res.nfev} rhs, {res.method})",
            f">= {TARGET_RT:.0f}x real time",
            2.0 / wall >= TARGET_RT,
        )
    )
    grid = np.linspace(0.0, 2.0, 201)
    ref = simulate(damped, x0, u, 2.0, method="Radau", rtol=1e-11, atol=1e-13, t_eval=grid)
    dev = float(np.max(np.abs(simulate(damped, x0, u, 2.0, t_eval=grid).position - ref.position)))
    rows.append(
        (
            "default path vs scipy Radau rtol 1e-11 (same run, 201 times)",
            f"max |Δt| = {dev:.2e} m",
            f"<= {TARGET_DEV:.0e} m",
            dev <= TARGET_DEV,
        )
    )

    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    x0 = initial_state(model)
    for n in (1, 2, 3, 4):
        v = scenario(n).inputs
        w = best_s(lambda v=v: simulate(model, x0, v, 2.0, stop_at_stroke=False), 3)
        rows.append(
            (
                f"default path, scenario {n}, 2 s, yildiz2012, no end stops",
                f"{1e3 * w:.2f} ms wall = {2.0 / w:.0f}x real time",
                "(for scale)",
                None,
            )
        )
    v = scenario(2).inputs
    w = best_s(lambda: simulate(model, x0, v, 2.0, method="Radau", stop_at_stroke=False), 3)
    rows.append(
        (
            "scipy Radau through simulate, scenario 2, 2 s, yildiz2012",
            f"{1e3 * w:.1f} ms wall = {2.0 / w:.0f}x real time",
            "(for scale)",
            None,
        )
    )

    # simulate's step-by-step wrapper against plain solve_ivp, same compiled rhs and Jacobian
    x0 = initial_state(damped)
    for method in ("LSODA", "Radau"):
        w_sim = best_s(lambda m=method: simulate(damped, x0, u, 2.0, method=m), 5)
        w_raw = best_s(lambda m=method: _plain_solve_ivp(damped, x0, u, 2.0, m), 5)
        ratio = w_sim / w_raw
        rows.append(
            (
                f"simulate(method={method!r}) vs plain solve_ivp, scenario 2, 2 s",
                f"{1e3 * w_sim:.1f} ms vs {1e3 * w_raw:.1f} ms = {ratio:.2f}x",
                f"<= {TARGET_WRAPPER:.0f}x plain solve_ivp",
                ratio <= TARGET_WRAPPER,
            )
        )

    t_rhs = median_us(lambda: model.rhs(0.0, x0, u), number=300, repeat=5)
    t_jac = median_us(lambda: model.jacobian(0.0, x0, u), number=50, repeat=5)
    rows.append(("one model.rhs call from Python", f"{t_rhs:.1f} us", "(for scale)", None))
    rows.append(("one model.jacobian (complex step)", f"{t_jac:.1f} us", "(for scale)", None))
    for fixed_method in ("radau5", "rk4"):
        w = best_s(
            lambda fm=fixed_method: simulate(
                model, x0, scenario(1).inputs, 0.1, fixed_step=1e-4, fixed_method=fm
            ),
            2,
        )
        rows.append(
            (
                f"scenario 1, 0.1 s, fixed step 1e-4 s ({fixed_method})",
                f"{w:.3f} s wall = {0.1 / w:.2f}x real time",
                "(the papers' sampling; for scale)",
                None,
            )
        )
    return rows


if __name__ == "__main__":
    for r in run():
        print(" | ".join(str(c) for c in r))
