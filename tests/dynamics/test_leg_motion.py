"""Bond-graph bookkeeping (hexadyn.dynamics.leg_motion): T_I, Ṫ_I, I and the gyristor, and the
kernels' Ĩ and G·v against the 30-entry products ([Y12] eqs. 13–21, docs/model.md §4)."""

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.dynamics import leg_motion as bg
from hexadyn.rotations import exp_so3
from reference.numpy_model import (
    gyristor_product,
    platform_virtual_inertia,
    quaternion_rate,
    virtual_inertia_product,
)


@pytest.fixture(scope="module")
def model():
    # anisotropic, non-diagonal I_P and all leg terms active, so nothing cancels by symmetry
    I_P = np.array([[0.02, 0.001, -0.002], [0.001, 0.015, 0.0005], [-0.002, 0.0005, 0.01]])
    return hd.BondGraphModel(hd.preset("yildiz2012_damped"), I_P=I_P, R_L=0.7)


def random_poses(plat, n, rng):
    """n random workspace poses (inside the stroke) around home, batched."""
    out_t, out_R = [], []
    while len(out_t) < n:
        t = plat.home.position + rng.uniform([-0.05, -0.05, -0.045], [0.05, 0.05, 0.045], (n, 3))
        R = exp_so3(rng.uniform(-0.2, 0.2, (n, 3)))
        ok = plat.in_workspace(hd.Pose.from_matrix(t, R))
        out_t.extend(t[ok])
        out_R.extend(R[ok])
    return hd.Pose.from_matrix(np.array(out_t[:n]), np.array(out_R[:n]))


def moved(pose, twist, tau):
    """The pose after moving for time tau at constant twist [ω (base frame), ṫ]."""
    return hd.Pose.from_matrix(
        pose.position + tau * twist[3:], exp_so3(tau * twist[:3]) @ pose.rotation
    )


def cases(model, n, seed):
    rng = np.random.default_rng(seed)
    poses = random_poses(model.platform, n, rng)
    twists = rng.normal(0.0, 1.0, (n, 6)) * [1.0, 1.0, 1.0, 0.2, 0.2, 0.2]
    return list(zip(poses, twists, strict=True))


def test_virtual_inertia_spd_1000_poses(model):
    poses = random_poses(model.platform, 1000, np.random.default_rng(1))
    M = model.virtual_inertia(poses)
    assert M.shape == (1000, 6, 6)
    np.testing.assert_array_equal(M, np.swapaxes(M, -1, -2))
    lam = np.linalg.eigvalsh(M)
    assert np.all(lam[:, 0] > 0.0)
    # the platform alone bounds Ĩ from below: Ĩ − blockdiag(I_P,world, m_p E) is PSD
    p = model.params
    base = platform_virtual_inertia(poses.rotation, p.I_P, p.m_p)
    assert np.all(np.linalg.eigvalsh(M - base)[:, 0] > -1e-14)
    # the same values one pose at a time
    for k in (0, 17, 999):
        np.testing.assert_allclose(model.virtual_inertia(poses[k]), M[k], rtol=0, atol=1e-16)


def test_inertial_velocities_against_finite_differences(model):
    """T_I v against central FD of L_i and of s_i (θ̇_i = s_i × ṡ_i) along the motion."""
    h = 1e-6
    for pose, v in cases(model, 20, 2):
        T = model.inertial_velocity_matrix(pose)
        assert T.shape == (30, 6)
        qI = T @ v
        kp = model.leg_kinematics(moved(pose, v, h))
        km = model.leg_kinematics(moved(pose, v, -h))
        k0 = model.leg_kinematics(pose)
        Ld = (kp.L - km.L) / (2 * h)
        sd = (kp.s - km.s) / (2 * h)
        thd = np.cross(k0.s, sd)
        ref = np.concatenate([np.concatenate([Ld[:, None], thd], axis=1).ravel(), v])
        np.testing.assert_allclose(qI, ref, rtol=0, atol=1e-8 * np.abs(ref).max())


def test_T_I_rate_against_finite_differences(model):
    h = 1e-5
    for pose, v in cases(model, 20, 3):
        Td = model.inertial_velocity_matrix_rate(pose, v)
        fd = (
            model.inertial_velocity_matrix(moved(pose, v, h))
            - model.inertial_velocity_matrix(moved(pose, v, -h))
        ) / (2 * h)
        np.testing.assert_allclose(Td, fd, rtol=0, atol=1e-8 * np.abs(fd).max())


def test_blockwise_equals_30x30_products(model):
    for pose, v in cases(model, 10, 4):
        T = model.inertial_velocity_matrix(pose)
        Td = model.inertial_velocity_matrix_rate(pose, v)
        Ibig = model.inertia_matrix(pose)
        assert Ibig.shape == (30, 30)
        M = virtual_inertia_product(T, Ibig)
        G = gyristor_product(T, Ibig, Td, v[:3])
        np.testing.assert_allclose(model.virtual_inertia(pose), M, rtol=0, atol=1e-15)
        Gm = model.gyristor(pose, v)
        np.testing.assert_allclose(Gm, G, rtol=0, atol=1e-14 * np.abs(G).max())
        # the kernels' G v (Q_free = Q_grav + Q_fric − G v) is this gyristor times v
        kin = model.leg_kinematics(pose, v)
        p = model.params
        Q_fric = -p.R_L * kin.KL.T @ kin.Ldot - p.R_theta * np.einsum(
            "kai,ka->i", kin.Ktheta, kin.thetadot
        )
        _, Q_free, _, _ = model._terms(pose, v)
        Q_grav = model.generalized_gravity(pose)
        bias = Q_grav + Q_fric - Q_free
        scale = max(np.abs(Q_grav).max(), np.abs(Q_free).max(), np.abs(Gm @ v).max())
        np.testing.assert_allclose(bias, Gm @ v, rtol=0, atol=1e-14 * scale)


def test_inertia_rate_equals_G_plus_GT(model):
    """dĨ/dt (central FD along the motion) = G_full + G_fullᵀ (docs/model.md §4)."""
    h = 1e-5
    for pose, v in cases(model, 20, 5):
        fd = (
            model.virtual_inertia(moved(pose, v, h)) - model.virtual_inertia(moved(pose, v, -h))
        ) / (2 * h)
        G = model.gyristor(pose, v)
        np.testing.assert_allclose(G + G.T, fd, rtol=0, atol=1e-9 * np.abs(fd).max())
        # without the platform block the identity fails for an anisotropic I_P
        kin = model.leg_kinematics(pose, v)
        G_legs_only = model.legs.gyristor(kin)
        assert np.abs(G_legs_only + G_legs_only.T - fd).max() > 1e-4 * np.abs(fd).max()


def test_quaternion_rate_matches_rotation_rate():
    rng = np.random.default_rng(6)
    for _ in range(10):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        w = rng.normal(size=3)
        R = bg.rotation_from_quaternion(q)
        h = 1e-6
        Rd = (
            bg.rotation_from_quaternion(q + h * quaternion_rate(q, w))
            - bg.rotation_from_quaternion(q - h * quaternion_rate(q, w))
        ) / (2 * h)
        np.testing.assert_allclose(Rd, bg.skew(w) @ R, atol=1e-9)
        np.testing.assert_allclose(
            R, hd.Pose.from_quaternion([0, 0, 0], q, scalar_first=True).rotation, atol=1e-15
        )
