"""The papers' dynamic model on ``yildiz2012``: µs per call from Python of ``model.rhs``,
``forward_dynamics``, the exact 19 × 19 ``jacobian`` and the 18 × 18 ``linearize``
(median over repeats), and the per-state cost of ``rhs_batch`` over 100 000 states on one
thread and on every thread. The comparison with MuJoCo's ``mj_forward`` on the same
mechanism is in ``bench_two_body.py``.
"""

from __future__ import annotations

import numba
import numpy as np

import hexadyn as hd
from _timing import best_s, median_us


def run() -> list[tuple]:
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    home = model.platform.home
    rng = np.random.default_rng(0)
    x = model.state(home, twist=rng.normal(0, 0.2, 6))
    u = model.holding_voltages(home) + 0.3
    F = model.holding_forces(home)
    v = x[7:13]
    model.linearize(x, u)  # load every kernel
    t_rhs = median_us(lambda: model.rhs(0.0, x, u), 20000)
    t_fd = median_us(lambda: model.forward_dynamics(home, v, F), 20000)
    t_j = median_us(lambda: model.jacobian(0.0, x, u), 2000)
    t_lin = median_us(lambda: model.linearize(x, u), 500)
    rows = [
        ("model.rhs, one call", f"{t_rhs:.2f} µs", "≤ 3 µs", t_rhs <= 3.0),
        ("model.forward_dynamics, one call", f"{t_fd:.2f} µs", "≤ 3 µs", t_fd <= 3.0),
        ("model.jacobian 19×19 (exact)", f"{t_j:.1f} µs", "(for scale)", None),
        ("model.linearize 18×18 (exact)", f"{t_lin:.1f} µs", "(for scale)", None),
    ]
    n = 100_000
    X = np.tile(x, (n, 1))
    X[:, 7:13] += rng.normal(0, 0.2, (n, 6))
    U = np.tile(u, (n, 1))
    model.rhs_batch(X[:100], U[:100])
    nt = numba.get_num_threads()
    for threads in sorted({1, nt}):
        numba.set_num_threads(threads)
        w = best_s(lambda: model.rhs_batch(X, U), 3) / n * 1e6
        rows.append(
            (
                f"model.rhs_batch, {n} states, {threads} thread(s)",
                f"{w:.3f} µs/state",
                "≤ 0.5 µs/state" if threads > 1 else "(for scale)",
                w <= 0.5 if threads > 1 else None,
            )
        )
    numba.set_num_threads(nt)
    return rows


if __name__ == "__main__":
    for row in run():
        print(" | ".join(str(c) for c in row))
