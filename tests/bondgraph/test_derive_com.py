"""Equations derived from the graph of a platform whose centre of mass lies off its frame
origin, under a tilted gravity vector, against the hand-written model (docs/bondgraph.md):
rhs and Jacobian to 1e-12, the power balance of the derived equations."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.bondgraph import derive, stewart_graph
from hexadyn.dynamics.params import GRAVITY as GRAVITY_SLOT
from reference.derive_checks import BLOCKS, derived_pair, random_states
from reference.derive_checks import block_rel as _rel

TOL = 1e-12
COM = np.array([0.012, -0.018, 0.025])  # m, platform frame
GRAVITY = 9.81 * np.array([0.12, -0.2, -1.0]) / np.linalg.norm([0.12, -0.2, -1.0])


def _models():
    base = hd.preset("yildiz2012_damped")
    I_P = np.array([[0.020, 0.002, -0.001], [0.002, 0.015, 0.0015], [-0.001, 0.0015, 0.009]])
    papers = hd.BondGraphModel(base.replace(com=COM), I_P=I_P, R_L=0.7, m_g=0.3, c_g=0.5)
    two_body = hd.preset("yildiz2012_twobody")
    return {
        "papers": papers.with_params(gravity=GRAVITY),
        "two-body": hd.BondGraphModel(two_body.replace(com=COM), gravity=GRAVITY),
    }


MODELS = _models()


def _states(model, n, seed):
    return random_states(model, n, seed, twist_std=0.5)


@pytest.fixture(scope="module", params=list(MODELS))
def pair(request):
    return derived_pair(MODELS[request.param])


def test_the_rig_has_an_offset_centre_of_mass_and_tilted_gravity(pair):
    model, _ = pair
    m, c, _ = model.rigid_body
    assert np.allclose(c, COM) and m > 0.0
    np.testing.assert_allclose(model.kernel_args[2][GRAVITY_SLOT : GRAVITY_SLOT + 3], GRAVITY)


def test_derived_rhs_and_jacobian_equal_the_hand_written_model(pair):
    model, d = pair
    worst = max(_rel(model.rhs(0.0, x, u), d.rhs(0.0, x, u)) for x, u in _states(model, 300, 1))
    assert worst <= TOL
    for x, u in _states(model, 10, 2):
        Jm, Jd = model.jacobian(0.0, x, u), d.jacobian(0.0, x, u)
        for s in BLOCKS:
            assert np.max(np.abs(Jm[s] - Jd[s])) <= TOL * np.max(np.abs(Jm[s]))


def test_the_offset_matters():
    """The comparison can fail: the same rig with its COM at the origin moves otherwise."""
    model = MODELS["papers"]
    centred = hd.BondGraphModel.from_params(model.platform.replace(com=None), model.params)
    d = derive(stewart_graph(centred, view="full"))
    x, u = next(_states(model, 1, 3))
    assert _rel(model.rhs(0.0, x, u), d.rhs(0.0, x, u)) > 1e-4


def test_force_drive_and_power_balance(pair):
    model, _ = pair
    d = derive(stewart_graph(model, view="full", drive="force"))
    for x, F in _states(model, 30, 4):
        ref = model.rhs_force(0.0, x, F)[:13]
        assert _rel(ref, d.rhs(0.0, x[:13], F), BLOCKS[:4]) <= TOL
        E, P_in, P_diss, dE = d.energy_rate(x[:13], F)
        assert abs(dE - (P_in - P_diss)) <= 1e-10 * max(abs(dE), abs(P_in), abs(P_diss))
        kin_pot = model.energy(x)
        assert E == pytest.approx(kin_pot.kinetic + kin_pot.potential, rel=1e-12, abs=1e-12)
