"""The leg-inertia interface (spec §4.2), more reference values, and the module doctests."""

import doctest

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.dynamics import leg_inertia, linearize, model, params
from hexadyn.dynamics import leg_motion as bondgraph
from hexadyn.dynamics.model import CURRENT, TWIST


class ScaledBias:
    """A LegInertiaModel that wraps PaperLegs and scales its gyristor (a deliberate error)."""

    def __init__(self, inner, scale):
        self.inner, self.scale = inner, scale

    def virtual_inertia(self, kin):
        return self.inner.virtual_inertia(kin)

    def gyristor(self, kin):
        return self.scale * self.inner.gyristor(kin)

    def bias(self, kin):
        return self.scale * self.inner.bias(kin)

    def gravity(self, kin, g):
        return self.inner.gravity(kin, g)

    def potential_energy(self, kin, g):
        return self.inner.potential_energy(kin, g)

    def kinetic_energy(self, kin):
        return self.inner.kinetic_energy(kin)


@pytest.fixture(scope="module")
def plat():
    return hd.preset("yildiz2012_damped")


def _power_residual(m, x, V):
    f = m.rhs(0.0, x, V)
    h = 1e-6
    dE = (m.energy(x + h * f).total - m.energy(x - h * f).total) / (2 * h)
    P = m.power(x, V)
    return abs(dE - (P.input - P.dissipation)) / max(abs(P.input), P.dissipation)


def test_custom_leg_model_plugs_in(plat):
    m = hd.BondGraphModel(plat)
    assert isinstance(m.legs, hd.LegInertiaModel)
    wrapped = hd.BondGraphModel(plat, legs=ScaledBias(m.legs, 1.0))
    assert isinstance(wrapped.legs, ScaledBias)
    x = m.state(
        hd.Pose.from_angles([0.01, 0.0, 0.41], [0.02, -0.01, 0.03]), [1, -2, 1.5, 0.1, 0, 0]
    )
    V = m.holding_voltages(plat.home)
    np.testing.assert_array_equal(wrapped.rhs(0, x, V), m.rhs(0, x, V))
    # with_params keeps a custom leg model; with_legs(None) returns to the papers' legs
    assert isinstance(wrapped.with_params(R_L=0.1).legs, ScaledBias)
    assert isinstance(wrapped.with_legs(None).legs, hd.PaperLegs)
    # the energy check catches a wrong gyristor
    good = _power_residual(m, x, V)
    bad = _power_residual(hd.BondGraphModel(plat, legs=ScaledBias(m.legs, 0.9)), x, V)
    assert good < 1e-8 and bad > 1e-5 and bad > 1000 * good


def test_not_a_leg_model(plat):
    with pytest.raises(hd.ParameterError, match="LegInertiaModel"):
        hd.BondGraphModel(plat, legs=object())


def test_pss_platform_rejected():
    names = [n for n in hd.presets() if "liu" in n]
    if not names:
        pytest.skip("no PSS preset available")
    with pytest.raises(hd.GeometryError, match="UPS"):
        hd.BondGraphModel(hd.preset(names[0]), **_yildiz_params())


def _yildiz_params():
    return dict(hd.preset("yildiz2012").params["model"])


def test_state_matrix_P6_and_pairing():
    m = hd.BondGraphModel(hd.preset("yildiz2012"))
    lam = np.sort(np.linalg.eigvals(m.state_matrix(hd.Pose.identity([0.0, 0.0, 0.35]))).real)
    np.testing.assert_allclose(lam[6:], [-28.62, -25.72, -25.72, -14.90, -3.37, -3.37], atol=0.006)
    # electrical and mechanical roots pair to about −Ra/La (spec §5)
    np.testing.assert_allclose(lam[:6] + lam[6:][::-1], -10.0 / 0.0015, rtol=1e-3)


def test_damped_saddle_at_home(plat):
    m = hd.BondGraphModel(plat)
    A, _ = m.linearize(m.state(plat.home), m.holding_voltages(plat.home))
    lam = np.linalg.eigvals(A)
    up = np.sort(lam.real[lam.real > 0])[::-1]
    # spec §5: +0.78 (sway, ×2), +0.48 (yaw), +0.11 (heave)
    np.testing.assert_allclose(up, [0.78, 0.78, 0.48, 0.11], atol=0.01)


def test_leg_kinematics_batched_equals_single(plat):
    m = hd.BondGraphModel(plat)
    poses = hd.Pose.from_angles(
        np.array([[0.0, 0.0, 0.4], [0.01, 0.02, 0.38]]), np.array([[0, 0, 0], [0.1, 0, -0.1]])
    )
    kb = m.leg_kinematics(poses)
    for k in range(2):
        ks = m.leg_kinematics(poses[k])
        np.testing.assert_allclose(kb.KL[k], ks.KL, atol=0)
        np.testing.assert_allclose(kb.Ktheta[k], ks.Ktheta, atol=0)
    np.testing.assert_allclose(
        m.generalized_gravity(poses)[1], m.generalized_gravity(poses[1]), atol=1e-15
    )


def test_force_mode_holds_with_holding_forces(plat):
    m = hd.BondGraphModel(plat)
    x = m.state(plat.home)
    dx = m.rhs_force(0.0, x, m.holding_forces(plat.home))
    assert np.abs(dx[TWIST]).max() < 1e-12 and np.all(dx[CURRENT] == 0)


def test_force_mode_power_balance(plat):
    m = hd.BondGraphModel(plat)
    x = m.state(
        hd.Pose.from_angles([0.01, 0.0, 0.41], [0.02, -0.01, 0.03]), [1, -2, 1.5, 0.1, 0, 0]
    )
    F = m.holding_forces(plat.home) + np.arange(6.0)
    f = m.rhs_force(0.0, x, F)
    h = 1e-6
    dE = (m.energy(x + h * f).total - m.energy(x - h * f).total) / (2 * h)
    P = m.power_force(x, F)
    assert P.resistive == 0.0
    assert abs(dE - (P.input - P.dissipation)) < 1e-8 * max(abs(P.input), P.dissipation)


def test_scenario1_dz_at_1s():
    """spec §9.3: S1 (all legs 3.662 V) from home, `yildiz2012`: dz(1 s) = 30.1209 mm,
    integrated with the exact Jacobian."""
    from scipy.integrate import solve_ivp

    m = hd.BondGraphModel(hd.preset("yildiz2012"))
    u = np.full(6, 3.662)
    sol = solve_ivp(
        lambda t, x: m.rhs(t, x, u),
        (0.0, 1.0),
        m.state(m.platform.home),
        method="Radau",
        rtol=1e-8,
        atol=1e-10,
        jac=lambda t, x: m.jacobian(t, x, u),
    )
    assert sol.success
    assert (sol.y[2, -1] - 0.4) * 1e3 == pytest.approx(30.1209, abs=2e-4)


@pytest.mark.parametrize("mod", [params, bondgraph, leg_inertia, model, linearize])
def test_doctests(mod):
    res = doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS)
    assert res.failed == 0


def test_property_forward_inverse_roundtrip_and_gyristor_identity():
    from hypothesis import given
    from hypothesis import strategies as st

    m = hd.BondGraphModel(hd.preset("yildiz2012_damped"), I_P=[0.02, 0.015, 0.01], R_L=0.3)
    f = st.floats(-1.0, 1.0)

    @given(st.tuples(*[f] * 6), st.tuples(*[f] * 6), st.tuples(*[f] * 6))
    def check(a, b, c):
        pose = hd.Pose.from_angles(
            np.array([0.0, 0.0, 0.4]) + 0.04 * np.array(a[:3]), 0.15 * np.array(a[3:])
        )
        v = 2.0 * np.array(b)
        F = m.holding_forces(pose) + 5.0 * np.array(c)
        acc = m.forward_dynamics(pose, v, F)
        np.testing.assert_allclose(m.inverse_dynamics(pose, v, acc), F, rtol=1e-9, atol=1e-9)
        # the platform's gyroscopic block does no work: vᵀ G_full v = vᵀ G_legs v
        G = m.gyristor(pose, v)
        G_legs = m.legs.gyristor(m.leg_kinematics(pose, v))
        assert abs(v @ G @ v - v @ G_legs @ v) < 1e-12

    check()
