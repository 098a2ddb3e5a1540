"""The leg kernels of hexadyn.dynamics.leg_jacobian_kernels (through hexadyn.dynamics.leg_motion):
K^L, K^θ, their rates, T_I, Ṫ_I and the papers' G_full against the numpy formulation of
tests/reference/leg_kinematics_numpy.py, and the rates against the complex step of K^L, K^θ
along the motion (docs/model.md §3–§4)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.dynamics import leg_motion as bg
from hexadyn.errors import GeometryError
from hexadyn.rotations import exp_so3
from reference import leg_kinematics_numpy as ref

PLAT = hd.preset("yildiz2012")
B, P = PLAT.base_points, PLAT.platform_points
I_P = np.array([[0.02, 0.001, -0.002], [0.001, 0.015, 0.0005], [-0.002, 0.0005, 0.01]])
COM = np.array([0.01, -0.02, 0.015])


def _poses(n, seed):
    rng = np.random.default_rng(seed)
    t = PLAT.home.position + rng.uniform(-0.04, 0.04, (n, 3))
    R = exp_so3(rng.uniform(-0.2, 0.2, (n, 3)))
    v = rng.normal(0.0, 1.0, (n, 6))
    return t, R, v


def _close(a, b, tol=1e-13):
    scale = max(float(np.max(np.abs(b))), 1.0)
    assert float(np.max(np.abs(a - b))) <= tol * scale


def test_bundle_equals_the_numpy_formulation_batched():
    t, R, v = _poses(50, 1)
    a = bg.leg_kinematics(B, P, t, R, v)
    b = ref.leg_kinematics(B, P, t, R, v)
    for name in ("q", "S", "L", "s", "KL", "Ktheta", "Sdot", "Ldot", "thetadot"):
        assert getattr(a, name).shape == getattr(b, name).shape
        _close(getattr(a, name), getattr(b, name))
    for name in ("sdot", "qdot", "KL_dot", "Ktheta_dot", "KL_dot_v", "Ktheta_dot_v"):
        _close(getattr(a, name)(), getattr(b, name)(), 1e-12)
    _close(
        bg.inertial_velocity_matrix(a.KL, a.Ktheta, R @ COM),
        ref.inertial_velocity_matrix(b.KL, b.Ktheta, R @ COM),
    )
    r_dot = np.cross(v[:, :3], R @ COM)
    _close(
        bg.inertial_velocity_matrix_rate(a.KL_dot(), a.Ktheta_dot(), r_dot),
        ref.inertial_velocity_matrix_rate(b.KL_dot(), b.Ktheta_dot(), r_dot),
        1e-12,
    )
    m_p, m_u, I_b = 1.7, 0.3, 0.01
    G = bg.papers_gyristor(a, I_P, m_p, COM, m_u, I_b)
    legs = m_u * np.swapaxes(b.KL, -1, -2) @ b.KL_dot() + I_b * np.swapaxes(
        b.Ktheta.reshape(-1, 18, 6), -1, -2
    ) @ b.Ktheta_dot().reshape(-1, 18, 6)
    _close(G, ref.platform_gyristor(R, I_P, v[:, :3], m_p, COM) + legs, 1e-12)


def test_the_rates_are_the_derivatives_along_the_motion():
    """K̇^L, K̇^θ, ṡ against the complex step of K^L, K^θ, s along (ω, ṫ): independent of
    the rate formulas."""
    h = 1e-30
    t, R, v = _poses(10, 2)
    for k in range(len(t)):
        kin = bg.leg_kinematics(B, P, t[k], R[k], v[k])
        # the pose after τ = i h at constant twist: R(τ) = exp(τ [ω]×) R, complex-analytic
        w = v[k, :3] * 1j * h
        W = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
        Rc = (np.eye(3) + W + W @ W / 2) @ R[k]
        moved = bg.leg_kinematics(B, P, t[k] + 1j * h * v[k, 3:], Rc)
        assert moved.KL.dtype == complex
        np.testing.assert_allclose(moved.KL.imag / h, kin.KL_dot(), rtol=0, atol=1e-13)
        np.testing.assert_allclose(moved.Ktheta.imag / h, kin.Ktheta_dot(), rtol=0, atol=1e-12)
        np.testing.assert_allclose(moved.s.imag / h, kin.sdot(), rtol=0, atol=1e-13)
        np.testing.assert_allclose(moved.L.imag / h, kin.Ldot, rtol=0, atol=1e-13)


def test_a_zero_length_leg_is_refused():
    base = B.copy()
    base[0] = P[0]  # at t = 0, R = E platform joint 1 sits on base joint 1
    with pytest.raises(GeometryError, match="zero length"):
        bg.leg_kinematics(base, P, np.zeros(3), np.eye(3))
