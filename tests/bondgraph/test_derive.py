"""Equations derived from the graph (hexadyn.bondgraph.derive) against the hand-written model:
1 000 random states per leg model, rhs and Jacobian to 1e-12 (docs/bondgraph.md)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.bondgraph import BondGraphError, derive, stewart_graph
from hexadyn.dynamics.state import STATE_NAMES
from reference.derive_checks import BLOCKS, derived_pair
from reference.derive_checks import block_rel as _rel
from reference.derive_checks import random_states as _states

TOL = 1e-12


def _models():
    base = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    I_P = np.array([[0.020, 0.002, -0.001], [0.002, 0.015, 0.0015], [-0.001, 0.0015, 0.009]])
    return {
        "papers": base.with_params(I_P=I_P, R_L=0.7, m_g=0.3, c_g=0.5),
        "two-body": hd.BondGraphModel(hd.preset("yildiz2012_twobody")),
    }


MODELS = _models()


@pytest.fixture(scope="module", params=list(MODELS))
def pair(request):
    return derived_pair(MODELS[request.param])


def test_state_layout_follows_from_the_graph(pair):
    model, d = pair
    assert d.state_names == STATE_NAMES
    assert d.input_names == tuple(f"V_{k}" for k in range(1, 7))
    assert set(d.independent) == {"I_P", "m_p", *(f"La_{i}" for i in range(1, 7))}
    dep = {"mu", "Ib"} if model.legs.__class__.__name__ == "PaperLegs" else {"Ma"}
    assert {n.split("_")[0] for n in d.dependent} == dep


def test_derived_rhs_equals_the_hand_written_model(pair):
    model, d = pair
    worst = max(_rel(model.rhs(0.0, x, u), d.rhs(0.0, x, u)) for x, u in _states(model, 1000, 7))
    assert worst <= TOL


def test_derived_jacobian_equals_the_hand_written_model(pair):
    model, d = pair
    for x, u in _states(model, 20, 8):
        Jm, Jd = model.jacobian(0.0, x, u), d.jacobian(0.0, x, u)
        rows = [slice(s.start, s.stop) for s in BLOCKS]
        for s in rows:
            assert np.max(np.abs(Jm[s] - Jd[s])) <= TOL * np.max(np.abs(Jm[s]))


def test_force_drive_has_no_current_states(pair):
    model, _ = pair
    d = derive(stewart_graph(model, view="full", drive="force"))
    assert d.state_names == STATE_NAMES[:13]
    assert d.input_names == tuple(f"F_{k}" for k in range(1, 7))
    for x, F in _states(model, 50, 9):
        ref = model.rhs_force(0.0, x, F)[:13]
        assert _rel(ref, d.rhs(0.0, x[:13], F), BLOCKS[:4]) <= TOL


def test_a_wrong_graph_gives_other_equations():
    """The comparison can fail: without leg 1's friction element the equations change."""
    model = MODELS["papers"]
    g = stewart_graph(model, view="full")
    for b in g.bonds_of("RL_1"):
        del g.bonds[b.name]
    del g.elements["RL_1"]
    d = derive(g)
    x, u = next(_states(model, 1, 3))
    assert _rel(model.rhs(0.0, x, u), d.rhs(0.0, x, u)) > 1e-6


def test_refuses_graphs_it_cannot_derive():
    model = MODELS["papers"]
    with pytest.raises(BondGraphError, match="built from a model"):
        derive(stewart_graph(model.platform, view="full"))
    with pytest.raises(BondGraphError, match="unreduced"):
        derive(stewart_graph(model, view="reduced"))
    d = derive(stewart_graph(model, view="full"))
    with pytest.raises(hd.StateError, match="shape"):
        d.rhs(0.0, np.zeros(18), np.zeros(6))


def test_input_matrix_of_the_derived_model():
    """B = ∂f/∂u: the voltages enter only di/dt, as 1/La (docs/model.md §7)."""
    model = MODELS["papers"]
    d = derive(stewart_graph(model, view="full"))
    x, u = next(_states(model, 1, 5))
    A, B = d.linearize(x, u)
    np.testing.assert_array_equal(A, d.jacobian(0.0, x, u))
    expect = np.zeros((19, 6))
    expect[13:, :] = np.eye(6) / model.params.La
    np.testing.assert_allclose(B, expect, rtol=1e-14, atol=0.0)
