"""Numbers on an actuator's bonds (ball screw, cylinder, series compliance): every junction
law and power balance at states of the derived equations, the derived model's energy rate,
and the actuator's efforts against textbook formulas (orifice law, piston force, screw)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.actuators import SeriesCompliance
from hexadyn.bondgraph import BondGraphError
from hexadyn.bondgraph.bond_values import evaluate
from hexadyn.bondgraph.stewart import stewart_graph
from hexadyn.dynamics.two_body import TwoBodyLegs
from hexadyn.errors import StateError

TOL = 1e-12


def _models():
    screw = hd.BondGraphModel(hd.preset("yildiz2012_ballscrew"))
    cyl = hd.BondGraphModel(hd.preset("hydraulic66"))
    return {
        "ballscrew": screw,
        "hydraulic": cyl,
        # a compliance behind an actuator with its own inertia (rotor) and behind a massless
        # one (the cylinder: the leg's m_u moves onto the actuator's junction)
        "compliance-ballscrew": screw.with_actuator(SeriesCompliance(2e5, 50.0, screw.actuator)),
        "compliance-hydraulic": cyl.with_actuator(SeriesCompliance(5e7, 1e3, cyl.actuator)),
    }


MODELS = _models()
HOLDS = {name: hd.hold_state(m) for name, m in MODELS.items()}


def _states(name, n, seed):
    """Random twists and actuator states near the hold, random inputs near the holding ones."""
    rng = np.random.default_rng(seed)
    h = HOLDS[name]
    out = []
    for _ in range(n):
        x = h.x.copy()
        x[7:13] += rng.normal(0.0, 0.1, 6)
        x[13:] *= 1.0 + rng.normal(0.0, 0.05, x.size - 13)
        du = rng.normal(0.0, 0.02, 6) if "hydraulic" in name else rng.normal(0.0, 1.0, 6)
        out.append((x, h.u + du))
    return out


@pytest.mark.parametrize("name", list(MODELS))
def test_junction_laws_and_model_balance_at_random_states(name):
    model = MODELS[name]
    views = (
        ("full", "motor")
        if name == "compliance-hydraulic"
        else ("full", "reduced", "leg-motor", "motor")
    )
    graphs = {v: stewart_graph(model, v) for v in views}
    for x, u in _states(name, 3, seed=5):
        for v, g in graphs.items():
            vals = evaluate(g, model, x, u)
            vals.check(TOL)  # raises naming the junction or two-port that breaks
            if v in ("full", "reduced"):
                mb = vals.model_balance()  # graph powers against the derived energy rate
                assert max(mb.values()) <= TOL, (v, mb)


def test_cylinder_values_are_the_chamber_pressures_the_orifice_law_and_the_piston_force():
    model = MODELS["hydraulic"]
    act = model.actuator
    g = stewart_graph(model, "full")
    ((x, u),) = _states("hydraulic", 1, seed=2)
    u = np.abs(u) + 0.01  # x_v ≥ 0: Q_a from the supply, Q_b to the return
    vals = evaluate(g, model, x, u)
    names = model.state_names
    k, ps, pr = act.valve.flow_gain, act.supply_pressure, act.return_pressure
    for i in range(1, 7):
        pa, pb = x[names.index(f"p_a_{i}")], x[names.index(f"p_b_{i}")]
        assert vals.effort[f"0_pa_{i}->Ca_{i}"][0] == pa
        assert vals.effort[f"0_pb_{i}->Cb_{i}"][0] == pb
        xv = u[i - 1]
        np.testing.assert_allclose(vals.flow[f"Qa_{i}->0_pa_{i}"][0], k * xv * np.sqrt(ps - pa))
        np.testing.assert_allclose(vals.flow[f"Qb_{i}->0_pb_{i}"][0], -k * xv * np.sqrt(pb - pr))
        F = vals.effort[f"TFa_{i}->1_L_{i}"][0] + vals.effort[f"TFb_{i}->1_L_{i}"][0]
        np.testing.assert_allclose(F, act.piston_area_a * pa - act.piston_area_b * pb, rtol=1e-14)
    # the chamber flows: ṗ V/β is the derived model's pressure rate
    dx = vals.context.actuator_state.dx
    C = act.chamber_volumes[0] / act.bulk_modulus
    np.testing.assert_allclose(vals.flow["0_pa_1->Ca_1"][0], C * dx[names.index("p_a_1")])


def test_ball_screw_values_are_the_motor_and_screw_laws():
    model = MODELS["ballscrew"]
    act = model.actuator
    g = stewart_graph(model, "full")
    ((x, u),) = _states("ballscrew", 1, seed=3)
    vals = evaluate(g, model, x, u)
    Ldot = model.leg_kinematics(model.pose_of(x), x[7:13]).KL @ x[7:13]  # kinematics
    n = 2 * np.pi * act.gear_ratio / act.lead
    for i in range(1, 7):
        wm = vals.flow[f"1_m_{i}->Jm_{i}"][0]
        np.testing.assert_allclose(wm, n * Ldot[i - 1], rtol=1e-12)
        cur = x[model.state_names.index(f"i_{i}")]
        tau = act.Km * cur - act.viscous * wm - vals.effort[f"1_m_{i}->Jm_{i}"][0]
        np.testing.assert_allclose(vals.effort[f"TFs_{i}->1_L_{i}"][0], n * tau, rtol=1e-12)
        np.testing.assert_allclose(vals.effort[f"1_i_{i}->GYm_{i}"][0], act.Km * wm, rtol=1e-12)


def test_actuator_views_show_the_actuators_parts():
    for name, model in MODELS.items():
        parts, _ = model.actuator.parts(1, "1_L_1")
        own = {p.name for p in parts}
        full = stewart_graph(model, "full")
        motor = stewart_graph(model, "motor")
        assert own <= set(motor.elements), name
        for n in own:  # one source: the same elements and labels as the full view
            assert motor.elements[n].label == full.elements[n].label
        if name != "compliance-hydraulic":
            assert own <= set(stewart_graph(model, "leg-motor").elements), name
    # massless compliance: m_u rides on the actuator's junction, drawn in the motor view
    assert "mu_1" in stewart_graph(MODELS["compliance-hydraulic"], "motor").elements


def test_refusals_are_one_line():
    model = MODELS["compliance-hydraulic"]
    with pytest.raises(BondGraphError, match="reduced views gather into Ĩ; draw the 'full'"):
        stewart_graph(model, "leg-motor")
    g = stewart_graph(MODELS["hydraulic"], "full")
    with pytest.raises(StateError, match=r"give the 6 inputs x_v_1, x_v_2, … of this 'hydraulic'"):
        evaluate(g, MODELS["hydraulic"], HOLDS["hydraulic"].x)
    with pytest.raises(StateError, match=r"shape \(19,\); this model needs \(25,\)"):
        evaluate(g, MODELS["hydraulic"], np.zeros(19), np.zeros(6))
    legs = TwoBodyLegs(
        cyl_mass=0.44, cyl_com=0.12, cyl_inertia_perp=3.4e-3, cyl_inertia_axial=1.4e-4,
        pis_mass=0.135, pis_com=0.125, pis_inertia_perp=7.1e-4, pis_inertia_axial=4.3e-6,
    )  # fmt: skip
    two = hd.BondGraphModel(hd.preset("yildiz2012_ballscrew"), legs=legs)
    with pytest.raises(BondGraphError, match="draws the papers' leg") as e:
        evaluate(stewart_graph(two, "full"), two, HOLDS["ballscrew"].x, HOLDS["ballscrew"].u)
    assert "\n" not in str(e.value)


def test_force_drive_of_an_actuator_rig_is_the_force_mode():
    """``drive="force"`` replaces the actuator by leg-force sources: the 19-entry state and
    the model's force mode, whatever the rig's actuator."""
    model = MODELS["hydraulic"]
    g = stewart_graph(model, "full", drive="force")
    assert "F_1" in g.elements and "Ca_1" not in g.elements
    home = model.platform.home
    x = model.state(home, twist=[0.05, -0.03, 0.02, 0.01, -0.02, 0.015])
    vals = evaluate(g, model, x, model.holding_forces(home) + 10.0)
    vals.check(TOL)
    assert max(vals.model_balance().values()) <= TOL
