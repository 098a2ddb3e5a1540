"""Simulation of the other actuators (docs/actuators.md): ``hd.simulate`` on the derived
equations in the compiled Radau IIA (:mod:`hexadyn.simulation.derived_problem`).

* ``yildiz2012_ballscrew``, 1 s from the hold with a voltage step (+0.3 V on three legs,
  −0.3 V on the others at 0.1 s), default tolerances (rtol 1e-8, atol 1e-10). Target
  ≥ 5× real time. Why: every rhs is the derived program's interpreter (~40 µs, against
  2.2 µs for the compiled linear-motor kernel, so the equivalent linear-motor run is
  printed beside it for scale) and every Jacobian n complex-step passes (~0.9 ms); a
  1 s run of the papers' rig takes ~1 000 rhs calls, 5× real time leaves a factor ~4
  for the shared machine's load.
* ``hydraulic66``, 1 s from the hold with valve commands ±0.02: at the default tolerances
  (for scale) and at rtol 1e-6, atol 1e-6 (a simulator's working accuracy: 1e-6 of the
  ~10 MPa pressures is 10 Pa). Target ≥ 1× real time at rtol 1e-6: the cylinders'
  hydraulic resonance (ω_h = √(β(A_a²/V_a + A_b²/V_b)/m), tens of Hz on this rig, lightly
  damped) has to be resolved, so the step count is set by the oil column, not by the
  interpreter; real time is what a motion simulator's offline tuning needs.

Best of several runs (the machine is shared: timings vary with its load).
"""

from __future__ import annotations

import hexadyn as hd
from _timing import best_s
from hexadyn.actuators import LinearDCMotor
from hexadyn.simulation.hold import hold_state

#: real-time targets (simulated s per wall s)
TARGET_SCREW = 5.0
TARGET_CYLINDER = 1.0


def _screw_rows() -> list[tuple]:
    model = hd.BondGraphModel(hd.preset("yildiz2012_ballscrew"))
    x0, u0 = hold_state(model)
    du = [0.3, -0.3, 0.3, -0.3, 0.3, -0.3]
    u = hd.Step(0.1, u0, u0 + du)
    hd.simulate(model, x0, u, 0.01)  # compile / load the kernels
    wall = best_s(lambda: hd.simulate(model, x0, u, 1.0), 5)
    res = hd.simulate(model, x0, u, 1.0)
    s = model.actuator
    n = 6.283185307179586 / s.lead
    lin = hd.BondGraphModel(
        model.platform,
        actuator=LinearDCMotor(s.La, s.Ra, s.Km * n),
        m_u=model.params.m_u + s.rotor_inertia * n * n,
    )
    lin_wall = best_s(lambda: hd.simulate(lin, x0, u, 1.0), 5)
    return [
        (
            "hd.simulate ball screw (derived), 1 s voltage step, yildiz2012_ballscrew",
            f"{1e3 * wall:.1f} ms = {1.0 / wall:.1f}x real time ({len(res.t)} steps, "
            f"{res.nfev} rhs, {res.njev} Jacobians; balance {res.energy_balance():.1e})",
            f">= {TARGET_SCREW:g}x real time",
            1.0 / wall >= TARGET_SCREW and res.success,
        ),
        (
            "the same run on the equivalent linear motor (compiled kernels, for scale)",
            f"{1e3 * lin_wall:.2f} ms = {1.0 / lin_wall:.0f}x real time",
            "",
            None,
        ),
    ]


def _cylinder_rows() -> list[tuple]:
    model = hd.BondGraphModel(hd.preset("hydraulic66"))
    x0, _ = hold_state(model)
    u = [0.02, -0.02, 0.02, -0.02, 0.02, -0.02]
    hd.simulate(model, x0, u, 0.01)
    rows = []
    for tol, target in (({"rtol": 1e-8, "atol": 1e-10}, None), ({"rtol": 1e-6, "atol": 1e-6}, 1)):
        wall = best_s(lambda tol=tol: hd.simulate(model, x0, u, 1.0, **tol), 3)
        res = hd.simulate(model, x0, u, 1.0, **tol)
        rows.append(
            (
                f"hd.simulate hydraulic (derived), 1 s valve commands, hydraulic66, "
                f"rtol {tol['rtol']:g}",
                f"{1e3 * wall:.0f} ms = {1.0 / wall:.2f}x real time ({len(res.t)} steps, "
                f"{res.nfev} rhs; balance {res.energy_balance():.1e})",
                f">= {TARGET_CYLINDER:g}x real time" if target else "",
                (1.0 / wall >= TARGET_CYLINDER and res.success) if target else None,
            )
        )
    return rows


def run() -> list[tuple]:
    return _screw_rows() + _cylinder_rows()
