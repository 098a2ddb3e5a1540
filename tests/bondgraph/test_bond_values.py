"""Numbers on the bonds: junction laws, two-port and element power balances, the model's
power balance, at ≥ 100 random states (issue "The bond graph itself", checks 2)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.bondgraph import BondGraph, BondGraphError
from hexadyn.bondgraph.bond_values import BondValues, Context, _mechanism_values, evaluate
from hexadyn.bondgraph.stewart import stewart_graph
from hexadyn.errors import StateError

N_STATES = 100
TOL = 1e-12


def _models():
    base = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    # an anisotropic, non-diagonal platform inertia and strong friction: every term works
    I_P = np.array([[0.020, 0.002, -0.001], [0.002, 0.015, 0.0015], [-0.001, 0.0015, 0.009]])
    other = base.with_params(I_P=I_P, R_L=0.7, m_g=0.3, c_g=0.5)
    return {"yildiz2012_damped": base, "anisotropic": other}


MODELS = _models()


def _random_states(model, n, seed):
    rng = np.random.default_rng(seed)
    home = model.platform.home
    out = []
    for _ in range(n):
        pose = hd.Pose.from_angles(
            home.position + rng.uniform(-0.03, 0.03, 3), rng.uniform(-0.15, 0.15, 3)
        )
        x = model.state(pose, rng.normal(0, 0.3, 6), rng.normal(0, 1.0, 6))
        out.append((x, rng.normal(0, 5.0, 6)))
    return out


@pytest.mark.parametrize("name", list(MODELS))
def test_junction_laws_and_power_balance_at_random_states(name):
    model = MODELS[name]
    graphs = {v: stewart_graph(model, v) for v in ("full", "reduced", "mgy", "leg-motor")}
    worst = dict.fromkeys(graphs, 0.0)
    worst_model = 0.0
    for x, u in _random_states(model, N_STATES, seed=11):
        vals = {v: evaluate(g, model, x, u) for v, g in graphs.items()}
        for v, bv in vals.items():
            bv.check(TOL)  # raises naming the junction/law that breaks
            worst[v] = max(worst[v], bv.worst())
        for v in ("full", "reduced"):
            mb = vals[v].model_balance()
            worst_model = max(worst_model, max(mb.values()))
            assert max(mb.values()) <= TOL, (v, mb)
        # the unreduced graph (24 leg storages, I_P, m_p) and the reduced one (Ĩ and G)
        # store power at the same rate
        sf, sr = vals["full"].power_summary(), vals["reduced"].power_summary()
        scale = max(abs(sf["stored"]), abs(sf["dissipated"]), abs(sf["supplied"]))
        assert abs(sf["stored"] - sr["stored"]) <= TOL * scale
        # the EJS and every MTF/GY convert without loss
        assert abs(sf["converters"]) <= TOL * scale
    print(f"\n{name}: worst relative residuals {worst}, against the model {worst_model:.2e}")


def test_force_driven_graph_balances():
    model = MODELS["yildiz2012_damped"]
    g = stewart_graph(model, "full", drive="force")
    for x, F in _random_states(model, 30, seed=5):
        bv = evaluate(g, model, x, 3.0 * F)
        bv.check(TOL)
        assert max(bv.model_balance().values()) <= TOL
        assert bv.effort["F_2->1_L_2"][0] == 3.0 * F[1]


def test_values_are_the_models_quantities():
    model = MODELS["anisotropic"]
    p = model.params
    (x, u), *_ = _random_states(model, 1, seed=3)
    pose, v, cur = model.unpack(x)
    KL = model.platform.jacobian(pose)
    Kth = model.platform.leg_angular_jacobian(pose)
    bv = evaluate(stewart_graph(model, "full"), model, x, u)
    for k in range(6):
        i = k + 1
        Ld = KL[k] @ v
        np.testing.assert_allclose(bv.flow[f"1_L_{i}->0_L_{i}"], [Ld], rtol=1e-13)
        np.testing.assert_allclose(bv.flow[f"1_th_{i}->0_th_{i}"], Kth[k] @ v, rtol=1e-12)
        np.testing.assert_allclose(bv.effort[f"GY_{i}->1_L_{i}"], [p.Kt * cur[k]], rtol=1e-15)
        np.testing.assert_allclose(bv.effort[f"1_i_{i}->GY_{i}"], [p.Kt * Ld], rtol=1e-13)
        assert bv.power(f"1_L_{i}->RL_{i}") == pytest.approx(p.R_L * Ld**2, rel=1e-13)
        assert bv.effort[f"V_{i}->1_i_{i}"][0] == u[k]
    # the stored power equals d/dt (kinetic + magnetic energy) along the model's motion,
    # by a central difference of model.energy (truncation-limited, ≈1e-8)
    dx = model.rhs(0.0, x, u)
    h = 1e-6

    def E(y):
        e = model.energy(y)
        return e.kinetic + e.magnetic

    dE = (E(x + h * dx) - E(x - h * dx)) / (2 * h)
    stored = bv.power_summary()["stored"]
    assert stored == pytest.approx(dE, rel=1e-7)
    # and gravity's power is −dU/dt
    dU = (model.energy(x + h * dx).potential - model.energy(x - h * dx).potential) / (2 * h)
    assert bv.power_summary()["gravity"] == pytest.approx(-dU, rel=1e-7)


def test_rest_at_holding_voltages():
    model = MODELS["yildiz2012_damped"]
    x = model.state(model.platform.home)
    bv = evaluate(stewart_graph(model, "reduced"), model, x)  # u: holding voltages
    s = bv.power_summary()
    i = x[13:19]
    assert s["input"] == pytest.approx(model.params.Ra * i @ i, rel=1e-12)
    assert abs(s["stored"]) < 1e-12 and abs(s["gravity"]) < 1e-15
    # the platform junctions balance gravity against the legs' forces
    bv.check(TOL)


def test_the_checks_catch_a_wrong_model():
    """Bond values from a model with 1 % more leg mass than the dynamics used: the laws fail."""
    model = MODELS["yildiz2012_damped"]
    wrong = model.with_params(m_u=1.01 * model.params.m_u)
    (x, u), *_ = _random_states(model, 1, seed=8)
    g = stewart_graph(model, "full")
    c = Context(wrong, model.pose_of(x), x, u, model.rhs(0.0, x, u), "voltage")
    vals = _mechanism_values(c, reduced=False)
    bv = BondValues(g, {b: vals[b][0] for b in g.bonds}, {b: vals[b][1] for b in g.bonds}, c)
    res = bv.junction_residuals()
    assert res["1_w"]["law"] > 1e-6 and res["1_t"]["law"] > 1e-6
    with pytest.raises(BondGraphError, match="junction 1_[wt]: law residual"):
        bv.check()
    # a tampered effort breaks the leg junction and the power balance
    good = evaluate(g, model, x, u)
    good.effort["1_L_3->RL_3"] = 1.5 * good.effort["1_L_3->RL_3"]
    with pytest.raises(BondGraphError, match="1_L_3"):
        good.check()


def test_bad_states_and_graphs():
    model = MODELS["yildiz2012_damped"]
    g = stewart_graph(model, "full")
    x = model.state(model.platform.home)
    with pytest.raises(StateError, match=r"shape \(19,\)"):
        evaluate(g, model, x[:13])
    bad = x.copy()
    bad[8] = np.nan
    with pytest.raises(StateError):
        evaluate(g, model, bad)
    with pytest.raises(StateError, match=r"shape \(6,\)"):
        evaluate(g, model, x, np.ones(5))
    with pytest.raises(StateError):
        evaluate(g, model, x, np.array([1, 2, np.inf, 4, 5, 6.0]))
    with pytest.raises(BondGraphError, match="built for platform 'generic66'"):
        evaluate(stewart_graph(hd.preset("generic66"), "full"), model, x)
    with pytest.raises(BondGraphError, match="no builder facts"):
        evaluate(BondGraph("hand-made"), model, x)
    with pytest.raises(BondGraphError, match="whole-mechanism"):
        evaluate(stewart_graph(model, "leg-motor"), model, x).model_balance()

    class OtherLegs:  # not the papers' leg model
        pass

    fake = type("FakeModel", (), {"legs": OtherLegs()})()
    with pytest.raises(BondGraphError, match="papers' leg"):
        evaluate(g, fake, x)
