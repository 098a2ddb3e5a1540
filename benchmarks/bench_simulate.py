"""Simulation benchmarks (issue 4): wall time and real-time factor of the papers' scenarios.

2 s of each scenario on ``yildiz2012`` from home (holding currents), ``simulate`` with Radau
at rtol 1e-8, atol 1e-10, the model's exact (complex-step) Jacobian and the two energy
states; no end stops, so every run covers the full 2 s. Real-time factor = simulated time /
wall time. The numpy model (``backend="numpy"``) and the compiled twin of ``hexadyn.dynamics.compiled``
(``compile_model``; its ``rhs_aug`` gives the rhs and both energy rates in one call, what
``backend="auto"`` picks where numba is there), both through scipy's Radau; and
``method="compiled"``: hexadyn.dynamics.compiled's compiled Radau5 through the same public ``simulate``
(events, output energies and powers included; best of 3), issue 4's >= 200x. Also the cost
of one rhs and one power evaluation (what each solver call spends) and the papers' fixed
1e-4 s step over 0.1 s. About 15 s in all on the 2-core machine.
"""

from __future__ import annotations

import time

import hexadyn as hd
from _timing import median_us
from hexadyn.simulation.driver import simulate
from hexadyn.simulation.scenarios import initial_state, scenario

TARGET = ">= 200x (compiled integrator, performance issue); solve_ivp: errata expects 50-100x"


def run() -> list[tuple[str, str, str]]:
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    x0 = initial_state(model)
    rows = []
    u = scenario(1).voltages
    t_rhs = median_us(lambda: model.rhs(0.0, x0, u), number=300, repeat=5)
    t_pow = median_us(lambda: model.power(x0, u), number=300, repeat=5)
    t_jac = median_us(lambda: model.jacobian(0.0, x0, u), number=50, repeat=5)
    rows.append(("one model.rhs call", f"{t_rhs:.0f} us", "(no target)"))
    rows.append(("one model.power call (energy states)", f"{t_pow:.0f} us", "(no target)"))
    rows.append(("one model.jacobian (complex step)", f"{t_jac:.0f} us", "(no target)"))
    simulate(model, x0, u, 0.01, backend="numpy")  # warm-up
    for n in (1, 2, 3, 4):
        t0 = time.perf_counter()
        res = simulate(
            model,
            x0,
            scenario(n).inputs,
            2.0,
            rtol=1e-8,
            atol=1e-10,
            stop_at_stroke=False,
            backend="numpy",
        )
        wall = time.perf_counter() - t0
        rows.append(
            (
                f"scenario {n}, 2 s, Radau rtol 1e-8, numpy model",
                f"{wall:.2f} s wall = {res.duration / wall:.1f}x real time "
                f"({res.nfev} rhs, {res.njev} Jacobians, {res.nlu} LU)",
                TARGET,
            )
        )
    try:  # the compiled model of the performance layer, through the same simulate()
        from hexadyn.dynamics.compiled import compile_model

        fast = compile_model(model)
    except Exception as exc:  # numba missing or the layer absent: say so, keep the table
        rows.append(("simulate with a compiled model", f"unavailable: {exc}", ""))
        fast = None
    if fast is not None and getattr(fast, "backend", "") == "numba":
        simulate(fast, x0, u, 0.01)  # compile / warm-up
        for n in (1, 2, 3, 4):
            t0 = time.perf_counter()
            res = simulate(
                fast, x0, scenario(n).inputs, 2.0, rtol=1e-8, atol=1e-10, stop_at_stroke=False
            )
            wall = time.perf_counter() - t0
            rows.append(
                (
                    f"scenario {n}, 2 s, Radau rtol 1e-8, compiled model (hexadyn.dynamics.compiled)",
                    f"{wall:.3f} s wall = {res.duration / wall:.0f}x real time",
                    TARGET,
                )
            )
    if fast is not None and getattr(fast, "backend", "") == "numba":
        # the public simulate() on the compiled Radau5 (issue 4's >= 200x, errata): best of 3
        simulate(model, x0, u, 0.01, method="compiled")  # compile / warm-up
        for n in (1, 2, 3, 4):
            walls = []
            for _ in range(3):
                t0 = time.perf_counter()
                res = simulate(
                    model, x0, scenario(n).inputs, 2.0, method="compiled", rtol=1e-8,
                    atol=1e-10, stop_at_stroke=False,
                )  # fmt: skip
                walls.append(time.perf_counter() - t0)
            wall = min(walls)
            rows.append(
                (
                    f"simulate compiled, scenario {n}, 2 s, rtol 1e-8",
                    f"{1e3 * wall:.1f} ms wall = {res.duration / wall:.0f}x real time "
                    f"({len(res.t)} samples, energies and events included)",
                    ">= 200x (issue 4, errata: compiled integrator)",
                )
            )
    t0 = time.perf_counter()
    res = simulate(model, x0, u, 0.1, fixed_step=1e-4, fixed_method="rk4", backend="numpy")
    wall = time.perf_counter() - t0
    rows.append(
        (
            "scenario 1, 0.1 s, fixed step 1e-4 s (rk4), numpy model",
            f"{wall:.2f} s wall = {res.duration / wall:.2f}x real time",
            "(papers' sampling; no target)",
        )
    )
    return rows


if __name__ == "__main__":
    for r in run():
        print(" | ".join(r))
