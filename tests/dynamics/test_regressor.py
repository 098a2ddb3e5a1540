"""The regressor form F = Y θ (hexadyn.dynamics.regressor) against an independent Newton–Euler
regressor, the numpy model's inverse dynamics at random θ, and the base parameters."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.dynamics import regressor as rg
from hexadyn.pose import Pose
from reference.newton_euler_regressor import NAMES, newton_euler_regressor
from reference.numpy_model import NumpyModel


def _one(P, k):
    return Pose(P.position[k], P.rotation[k])


def _offset_model():
    """yildiz2012_damped with a COM offset, a payload and a tilted gravity vector."""
    base = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    plat = base.platform.replace(com=[0.004, -0.003, 0.012])
    g = 9.81 * np.array([0.1, -0.05, -1.0]) / np.linalg.norm([0.1, -0.05, -1.0])
    m = hd.BondGraphModel.from_params(plat, base.params.replace(gravity=g))
    return m.with_payload(
        hd.Payload(mass=0.3, com=[0.02, 0.01, 0.03], inertia=np.diag([1e-4, 2e-4, 3e-4]))
    )


@pytest.fixture(scope="module", params=["papers", "offset"])
def states(request):
    model = (
        hd.BondGraphModel(hd.preset("yildiz2012_damped"))
        if request.param == "papers"
        else _offset_model()
    )
    return model, rg.random_states(model, 40, np.random.default_rng(3))


def test_columns_equal_newton_euler(states):
    model, (P, v, a) = states
    assert rg.linear_parameter_names(model) == list(NAMES)
    Y = model.regressor(P, v, a)
    b, p = model.platform.base_points, model.platform.platform_points
    for k in range(len(v)):
        ref = newton_euler_regressor(
            b, p, model.params.gravity, P.position[k], P.rotation[k], v[k], a[k]
        )
        scale = np.abs(ref).max(axis=0)
        assert np.all(np.abs(Y[k] - ref) <= 1e-10 * scale)
        assert np.allclose(model.regressor(_one(P, k), v[k], a[k]), Y[k], rtol=0, atol=0)


def _random_papers_model(rng):
    base = hd.BondGraphModel(hd.preset("yildiz2012"))
    A = rng.normal(size=(3, 3)) * 0.01
    return base.with_params(
        m_p=rng.uniform(0.5, 3), I_P=A @ A.T + 0.01 * np.eye(3), m_u=rng.uniform(0.05, 0.5),
        I_b=rng.uniform(1e-3, 2e-2), m_g=rng.uniform(0.05, 0.5), c_g=rng.uniform(0.2, 0.9),
        R_L=rng.uniform(0, 2), R_theta=rng.uniform(0, 2),
    )  # fmt: skip


def _random_two_body_model(rng):
    base = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    legs = hd.TwoBodyLegs(
        cyl_mass=rng.uniform(0.2, 0.6, 6), cyl_com=rng.uniform(0.05, 0.15, 6),
        cyl_inertia_perp=rng.uniform(1e-3, 5e-3, 6), cyl_inertia_axial=rng.uniform(1e-5, 2e-4, 6),
        pis_mass=rng.uniform(0.05, 0.3, 6), pis_com=rng.uniform(0.05, 0.2, 6),
        pis_inertia_perp=rng.uniform(1e-4, 1e-3, 6), pis_inertia_axial=rng.uniform(1e-6, 1e-5, 6),
    )  # fmt: skip
    A = rng.normal(size=(3, 3)) * 0.01
    return base.with_params(
        m_p=rng.uniform(0.5, 3),
        I_P=A @ A.T + 0.01 * np.eye(3),
        R_L=rng.uniform(0, 2),
        R_theta=rng.uniform(0, 2),
    ).with_legs(legs)


def _random_offset_model(rng):
    m = _random_papers_model(rng)
    plat = m.platform.replace(com=rng.normal(size=3) * 0.01)
    g = rng.normal(size=3)
    return hd.BondGraphModel.from_params(
        plat, m.params.replace(gravity=9.81 * g / np.linalg.norm(g))
    )


@pytest.mark.parametrize(
    "make", [_random_papers_model, _random_two_body_model, _random_offset_model]
)
def test_y_theta_equals_inverse_dynamics_at_random_theta(make):
    rng = np.random.default_rng(11)
    for _ in range(3):
        model = make(rng)
        ref = NumpyModel(model)
        P, v, a = rg.random_states(model, 15, rng)
        Y = model.regressor(P, v, a)
        theta = rg.linear_parameters(model)
        for k in range(len(v)):
            F = model.inverse_dynamics(_one(P, k), v[k], a[k])
            scale = np.abs(F).max()
            assert np.abs(Y[k] @ theta - F).max() <= 1e-10 * scale
            if not np.any(model.platform.com):  # the numpy model has no COM offset
                F_np = ref.inverse_dynamics(_one(P, k), v[k], a[k])
                assert np.abs(Y[k] @ theta - F_np).max() <= 1e-10 * scale


def test_base_parameters_papers_legs_full_rank():
    model = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    bp = rg.base_parameters(model, n_samples=60)
    assert bp.dependent == [] and bp.absent == []
    assert sorted(bp.independent) == sorted(NAMES)


def test_base_parameters_name_the_dependent_columns_of_paired_joints():
    # the 3 × 3 rig's paired platform joints: two legs meeting at one joint contribute the
    # same joint-mass column, so only their sums (and one with m_p) are identifiable
    model = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    P, v, a = rg.random_states(model, 60, np.random.default_rng(0))
    Y = model.regressor(P, v, a)
    bp = rg.base_parameters(model, Y)
    assert bp.dependent and bp.absent == []
    names = bp.names
    Yf = Y.reshape(-1, len(names))
    ind = Yf[:, [names.index(n) for n in bp.independent]]
    dep = Yf[:, [names.index(n) for n in bp.dependent]]
    assert np.abs(ind @ bp.K - dep).max() <= 1e-9 * np.abs(Yf).max()
    theta = rg.linear_parameters(model)
    assert np.allclose(
        ind @ bp.to_base(theta), Yf @ theta, rtol=0, atol=1e-10 * np.abs(Yf @ theta).max()
    )
    assert len(bp.combinations()) == len(bp.independent)


def test_bad_shapes_are_refused():
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    home = model.platform.home
    with pytest.raises(hd.StateError, match="twist"):
        model.regressor(home, np.zeros(5), np.zeros(6))
    with pytest.raises(hd.StateError, match="accel"):
        model.regressor(home, np.zeros(6), [np.nan] * 6)
