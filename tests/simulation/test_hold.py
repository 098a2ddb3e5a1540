"""hold_state (hexadyn.simulation.hold): rest at a pose for every actuator, against the
compiled model's statics (holding forces and voltages) and a run that stays at rest."""

from __future__ import annotations

import math

import numpy as np

import hexadyn as hd
from hexadyn.actuators import IdealForce, LinearDCMotor, SeriesCompliance
from hexadyn.simulation.derived_problem import derived_of
from hexadyn.simulation.hold import hold_state


def test_linear_motor_hold_is_the_model_state_and_the_holding_voltage():
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    x0, u0 = hold_state(model)
    np.testing.assert_array_equal(x0, model.state(model.platform.home))
    np.testing.assert_allclose(u0, 3.35704, atol=5e-6)


def test_an_ideal_force_source_holds_with_the_holding_forces_and_stays_at_rest():
    # a rig with motor constants driven by IdealForce() takes leg forces (N), not voltages
    model = hd.BondGraphModel(hd.preset("yildiz2012_damped"), actuator=IdealForce())
    x0, u0 = hold_state(model)
    np.testing.assert_allclose(u0, model.holding_forces(model.platform.home), rtol=1e-12)
    res = hd.simulate(model, x0, u0, 0.2, mode="force")
    assert res.status == 0, res.message
    np.testing.assert_allclose(res.leg_lengths[-1], res.leg_lengths[0], atol=1e-9)


def test_ballscrew_hold_is_the_linear_motor_with_kt_km_2pi_over_lead():
    model = hd.BondGraphModel(hd.preset("yildiz2012_ballscrew"))
    s = model.actuator
    lin = model.with_actuator(LinearDCMotor(s.La, s.Ra, s.Km * 2 * math.pi / s.lead))
    home = model.platform.home
    x0, u0 = hold_state(model)
    np.testing.assert_allclose(x0, lin.state(home), rtol=1e-11, atol=1e-14)
    np.testing.assert_allclose(u0, lin.holding_voltages(home), rtol=1e-11)


def test_cylinder_hold_balances_the_holding_force_with_equal_pressure_drops():
    model = hd.BondGraphModel(hd.preset("hydraulic66"))
    cyl = model.actuator
    home = model.platform.home
    x0, u0 = hold_state(model)
    assert np.all(u0 == 0.0) or np.max(np.abs(u0)) < 1e-12  # a closed valve
    d = derived_of(model)
    assert np.max(np.abs(d.rhs(0.0, x0, u0)[7:13])) < 1e-9  # no acceleration
    pa = x0[[d.state_names.index(f"p_a_{i}") for i in range(1, 7)]]
    pb = x0[[d.state_names.index(f"p_b_{i}") for i in range(1, 7)]]
    Aa, Ab = cyl.piston_area_a, cyl.piston_area_b
    F = model.holding_forces(home)  # the compiled model's statics
    np.testing.assert_allclose(Aa * pa - Ab * pb, F, rtol=1e-9)
    np.testing.assert_allclose(cyl.supply_pressure - pa, pb - cyl.return_pressure, rtol=1e-12)


def test_a_run_from_the_hold_stays_at_rest():
    plat = hd.preset("yildiz2012_ballscrew")
    screw = hd.BondGraphModel(plat).actuator
    model = hd.BondGraphModel(plat, actuator=SeriesCompliance(2e5, 20.0, screw))
    x0, u0 = hold_state(model)
    res = hd.simulate(model, x0, u0, 0.05, n_points=3)
    assert res.success
    assert np.max(np.abs(res.leg_rates)) < 1e-9
    np.testing.assert_allclose(res.per_leg("F_s")[-1], model.holding_forces(plat.home), rtol=1e-9)
