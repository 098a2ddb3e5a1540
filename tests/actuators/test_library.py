"""The actuator sub-models through the equations derived from the graph (docs/actuators.md):
ball screw = linear motor with reflected constants, compliance → rigid leg like 1/k, the
hydraulic spring ω_h, and the power balance of every actuator."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.actuators import (
    BallScrew,
    Hydraulic,
    IdealForce,
    LinearDCMotor,
    SeriesCompliance,
    Valve,
)
from hexadyn.bondgraph import BondGraph, derive, stewart_graph
from hexadyn.bondgraph.laws import attach_actuator
from hexadyn.errors import ParameterError

BASE = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
P = BASE.params
LEAD, J, KM = 0.005, 2e-6, 0.05
HYD = Hydraulic(1e-3, 8e-4, (5e-4, 4e-4), 1.4e9, 2e7, 1e5, Valve(2e-9))


def _derived(actuator):
    model = BASE.with_actuator(actuator)
    return model, derive(stewart_graph(model, "full"))


def _rest(model):
    x = model.state(model.platform.home)
    return x


def test_ballscrew_is_the_linear_motor_with_reflected_constants():
    n = 2 * math.pi / LEAD
    _, d = _derived(BallScrew(LEAD, J, KM, P.Ra, P.La))
    lin = BASE.with_params(Kt=KM * n, m_u=P.m_u + J * n * n)
    rng = np.random.default_rng(4)
    for _ in range(200):
        x = lin.state(lin.platform.home, rng.normal(0, 0.3, 6), rng.normal(0, 1.0, 6))
        x[:3] += rng.uniform(-0.02, 0.02, 3)
        u = rng.normal(0, 5.0, 6)
        a, b = lin.rhs(0.0, x, u), d.rhs(0.0, x, u)
        for s in (slice(7, 13), slice(13, 19)):
            assert np.max(np.abs(a[s] - b[s])) <= 1e-12 * np.max(np.abs(a[s]))


def test_state_layout_follows_from_the_sub_models():
    for act in (BallScrew(LEAD, J, KM, P.Ra, P.La), HYD, SeriesCompliance(1e6, 10.0, HYD)):
        model, d = _derived(act)
        assert d.state_names == model.state_names
    model, d = _derived(SeriesCompliance(1e6, 10.0, BASE.actuator))
    assert d.state_names == model.state_names
    assert model.state_names[13:15] == ("xdot_a_1", "i_1") and model.state_names[-1] == "F_s_6"
    assert BASE.state_names == hd.BondGraphModel(hd.preset("yildiz2012")).state_names
    assert len(BASE.state_names) == 19


def _slow_eigs(J, n=12):
    ev = np.linalg.eigvals(J)
    ev = ev[np.abs(ev) > 1e-6]
    return ev[np.argsort(np.abs(ev))][:n]


@pytest.mark.slow  # 10-20 s: compiles and runs a whole loop (make test-slow)
def test_compliance_converges_to_the_rigid_leg_like_one_over_k():
    x0 = _rest(BASE)
    V = BASE.holding_voltages(BASE.platform.home)
    rigid = _slow_eigs(BASE.jacobian(0.0, x0, V))
    errs = []
    for k in (1e6, 1e7, 1e8):
        model, d = _derived(SeriesCompliance(k, 0.0, BASE.actuator))
        x = np.concatenate([x0[:13], np.ravel(np.c_[np.zeros(6), x0[13:]]), P.Kt * x0[13:]])
        assert np.max(np.abs(d.rhs(0.0, x, V))) < 1e-9  # the same equilibrium
        ev = _slow_eigs(d.jacobian(0.0, x, V), 40)
        errs.append(max(np.min(np.abs(ev - lam)) / abs(lam) for lam in rigid))
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    assert errs[-1] < 1e-4
    assert np.all((ratios > 7) & (ratios < 13))  # ∝ 1/k


def test_hydraulic_natural_frequency_of_a_point_mass():
    mass = 50.0
    g = BondGraph("cylinder and mass")
    g.add("1", "1_L_1", dim=1)
    g.add("I", "m", dim=1, meta={"law": "const", "value": mass, "states": ("v",)})
    g.connect("1_L_1", "m")
    attach_actuator(g, HYD, 1, 0.0)
    g.meta["data"] = BASE.kernel_data
    d = derive(g)
    assert d.state_names == ("v", "p_a_1", "p_b_1")
    Va, Vb = HYD.chamber_volumes
    x = np.array([0.0, 8e6, 1e7])  # any pressures; the valve closed
    ev = np.linalg.eigvals(d.jacobian(0.0, x, np.zeros(1)))
    w = np.max(np.abs(ev.imag))
    wh = math.sqrt(HYD.bulk_modulus * (1e-3**2 / Va + 8e-4**2 / Vb) / mass)
    assert w == pytest.approx(wh, rel=1e-12)
    assert wh == pytest.approx(HYD.natural_frequency(mass), rel=1e-14)
    sym = Hydraulic(1e-3, 1e-3, (5e-4, 5e-4), 1.4e9, 2e7, 0.0, Valve(1e-9))
    A, V0 = 1e-3, 5e-4
    assert sym.natural_frequency(mass) == pytest.approx(
        math.sqrt(1.4e9 * A * A * (2 / V0) / mass), rel=1e-14
    )


ACTUATORS = {
    "linear-dc": LinearDCMotor(P.La, P.Ra, P.Kt),
    "ballscrew": BallScrew(LEAD, J, KM, P.Ra, P.La, gear_ratio=2.0, viscous=1e-4),
    "hydraulic": HYD,
    "force": IdealForce(),
    "compliant ballscrew": SeriesCompliance(2e5, 20.0, BallScrew(LEAD, J, KM, P.Ra, P.La)),
    "compliant linear-dc": SeriesCompliance(2e5, 20.0, LinearDCMotor(P.La, P.Ra, P.Kt)),
}


@pytest.mark.parametrize("name", list(ACTUATORS))
def test_power_balance_of_every_actuator(name):
    """dE/dt (exact, along the motion) = source power − dissipation at states sampled over
    a 2 s voltage/valve/force history."""
    model, d = _derived(ACTUATORS[name])
    rng = np.random.default_rng(11)
    x0 = BASE.state(BASE.platform.home)
    nflow = d.n_state - 7
    for t in np.linspace(0.0, 2.0, 41):
        x = np.zeros(d.n_state)
        x[:7] = x0[:7]
        x[:3] += 0.01 * np.sin(3 * t) * rng.uniform(-1, 1, 3)
        x[7:] = rng.normal(0, 0.3, nflow)
        if name == "hydraulic":
            x[-12:] = rng.uniform(2e6, 1.5e7, 12)
        u = rng.uniform(-1, 1, d.n_input) * (1.0 if name == "hydraulic" else 5.0)
        E, Pin, Pd, dE = d.energy_rate(x, u)
        scale = max(abs(Pin), abs(Pd), abs(dE))
        assert abs(dE - (Pin - Pd)) <= 1e-10 * scale


def test_bad_parameters_are_refused():
    with pytest.raises(ParameterError, match="lead"):
        BallScrew(0.0, J, KM, P.Ra, P.La)
    with pytest.raises(ParameterError, match="efficiency"):
        BallScrew(LEAD, J, KM, P.Ra, P.La, efficiency=0.9)
    with pytest.raises(ParameterError, match="return_pressure"):
        Hydraulic(1e-3, 1e-3, (5e-4, 5e-4), 1.4e9, 1e5, 2e5, Valve(1e-9))
    with pytest.raises(ParameterError, match="actuator must be"):
        hd.BondGraphModel(hd.preset("yildiz2012"), actuator="ballscrew")
    m = hd.BondGraphModel(hd.preset("yildiz2012"), actuator=LinearDCMotor(0.002, 5.0, 9.0))
    assert (m.params.La, m.params.Ra, m.params.Kt) == (0.002, 5.0, 9.0)


def test_actuator_tables_and_presets():
    from hexadyn.actuators import from_table

    bs = hd.BondGraphModel(hd.preset("yildiz2012_ballscrew"))
    assert isinstance(bs.actuator, BallScrew)
    assert bs.actuator.Km * bs.actuator.ratio == pytest.approx(11.0, rel=1e-5)
    hy = hd.BondGraphModel(hd.preset("hydraulic66"))
    assert isinstance(hy.actuator, Hydraulic) and len(hy.state_names) == 25
    for model in (bs, hy):
        d = derive(stewart_graph(model, "full"))
        assert d.state_names == model.state_names
    x = bs.with_actuator(None).state(bs.platform.home)
    with pytest.raises(ParameterError, match="derive"):
        bs.rhs(0.0, x, np.zeros(6))
    with pytest.raises(ParameterError, match="missing"):  # no motor constants at all
        hy.rhs(0.0, x, np.zeros(6))
    act = from_table({"type": "linear-dc", "La": 1e-3, "Ra": 2.0, "Kt": 5.0,
                      "compliance": {"k": 1e5, "c": 3.0}})  # fmt: skip
    assert isinstance(act, SeriesCompliance) and act.actuator == LinearDCMotor(1e-3, 2.0, 5.0)
    with pytest.raises(ParameterError, match="type"):
        from_table({"type": "pneumatic"})
    with pytest.raises(ParameterError, match="missing"):
        from_table({"type": "ballscrew", "lead": 0.005})
    with pytest.raises(ParameterError, match="takes no"):
        from_table({"type": "force", "Kt": 1.0})


def _trajectory_case(name):
    """(derived model, x0, u(t)) near home for a 2 s run of actuator ``name``."""
    home = BASE.platform.home
    x0, Fh = BASE.state(home), BASE.holding_forces(home)
    wave = np.array([1.0, -1.0, 0.5, 0.0, 1.0, -0.5])
    act = ACTUATORS[name]
    _, d = _derived(act)
    if name == "force":
        return d, x0[:13], lambda t: Fh + 0.05 * np.sin(2 * np.pi * t) * wave
    if name == "hydraulic":
        pb = np.full(6, 5e6)
        pa = (Fh + HYD.piston_area_b * pb) / HYD.piston_area_a
        x = np.r_[x0[:13], np.ravel(np.c_[pa, pb])]
        return d, x, lambda t: 0.02 * np.sin(2 * np.pi * t) * wave
    screw = act.actuator if name.startswith("compliant") else act
    kt = screw.Km * screw.ratio if isinstance(screw, BallScrew) else P.Kt
    i_h = Fh / kt
    if name.startswith("compliant"):
        rest = np.zeros(6)  # the actuator side at rest: ω_m or ẋ_a
        pair = np.c_[i_h, rest] if name.endswith("ballscrew") else np.c_[rest, i_h]
        x = np.r_[x0[:13], np.ravel(pair), Fh]
    else:
        x = np.r_[x0[:13], i_h]
    return d, x, lambda t: P.Ra * i_h + 0.3 * np.sin(2 * np.pi * t) * wave


@pytest.mark.slow
@pytest.mark.parametrize("name", list(ACTUATORS))
def test_power_balance_over_two_seconds(name):
    """E(2 s) − E(0) = ∫ (P_sources − P_dissipated) dt along a 2 s run (scipy Radau with the
    exact Jacobian), relative to the energy throughput ∫ (|P_sources| + P_dissipated) dt."""
    from scipy.integrate import solve_ivp

    d, x, uf = _trajectory_case(name)
    n = d.n_state

    def f(t, y):
        u = uf(t)
        E, Pin, Pd, _ = d.energy_rate(y[:n], u)
        return np.r_[d.rhs(t, y[:n], u), Pin - Pd, abs(Pin) + Pd]

    def jac(t, y):
        J = np.zeros((n + 2, n + 2))
        J[:n, :n] = d.jacobian(t, y[:n], uf(t))
        return J

    sol = solve_ivp(f, (0.0, 2.0), np.r_[x, 0.0, 0.0], method="Radau", jac=jac, rtol=1e-10,
                    atol=1e-12)  # fmt: skip
    assert sol.status == 0
    dE = d.energy_rate(sol.y[:n, -1], uf(2.0))[0] - d.energy_rate(x, uf(0.0))[0]
    assert abs(dE - sol.y[n, -1]) <= 1e-10 * sol.y[n + 1, -1]


def test_the_graph_holds_the_actuator_sub_graph():
    model, _ = _derived(SeriesCompliance(1e6, 10.0, BallScrew(LEAD, J, KM, P.Ra, P.La)))
    g = stewart_graph(model, "full")
    for i in range(1, 7):
        parts = {f"GYm_{i}", f"Jm_{i}", f"TFs_{i}", f"k_{i}", f"c_{i}", f"1_x_{i}"}
        assert parts <= set(g.elements)
        assert {g.elements[n].group for n in parts} == {f"motor {i}"}
    assert "GY_1" not in g.elements  # no linear motor beside the screw
