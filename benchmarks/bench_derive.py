"""Benchmark of the equations derived from the bond graph (hexadyn.bondgraph.derive) beside
the hand-written compiled model in the same run: µs per ``rhs`` and per ``jacobian`` call
from Python for the papers' rig, and per derived ``rhs`` of the ball-screw and hydraulic
actuators (docs/bondgraph.md, docs/actuators.md).

Run alone: ``.venv/bin/python benchmarks/bench_derive.py``; benchmarks/run.py collects
``run()``. Figures for scale (no target): the derived model is the method's check, the
hand-written one stays the default.
"""

from __future__ import annotations

import numpy as np

import hexadyn as hd
from _timing import median_us
from hexadyn.bondgraph import derive, stewart_graph


def run() -> list[tuple]:
    model = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    home = model.platform.home
    x = model.state(home, np.array([0.1, -0.2, 0.3, 0.01, 0.02, -0.03]))
    u = model.holding_voltages(home) + 0.1
    d = derive(stewart_graph(model, "full"))
    d.rhs(0.0, x, u), d.jacobian(0.0, x, u), model.jacobian(0.0, x, u)
    rows = [
        ("rhs, hand-written", f"{median_us(lambda: model.rhs(0.0, x, u), 5000):.1f} us", "-", None),
        ("rhs, derived", f"{median_us(lambda: d.rhs(0.0, x, u), 2000):.1f} us", "-", None),
        (
            "jacobian, hand-written",
            f"{median_us(lambda: model.jacobian(0.0, x, u), 500):.0f} us",
            "-",
            None,
        ),
        ("jacobian, derived", f"{median_us(lambda: d.jacobian(0.0, x, u), 100):.0f} us", "-", None),
    ]
    for name in ("yildiz2012_ballscrew", "hydraulic66"):
        m = hd.BondGraphModel(hd.preset(name))
        dm = derive(stewart_graph(m, "full"))
        xm = np.r_[m.platform.home.position, m.platform.home.quaternion(scalar_first=True)]
        xm = np.r_[xm, np.full(dm.n_state - 7, 0.01)]
        if name == "hydraulic66":
            xm[-12:] = 5e6
        um = np.zeros(dm.n_input)
        dm.rhs(0.0, xm, um)
        t = median_us(lambda dm=dm, xm=xm, um=um: dm.rhs(0.0, xm, um), 2000)
        rows.append((f"rhs, derived, {name}", f"{t:.1f} us", "-", None))
    return rows


if __name__ == "__main__":
    for row in run():
        print(row)
