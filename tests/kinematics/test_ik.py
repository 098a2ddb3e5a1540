"""Inverse kinematics and leg Jacobians ([Y08] eqs. 4–12): the kernels against the
independent numpy formulation (tests/reference/kinematics_numpy.py), single poses against
batches, the Jacobians against central differences, and the batched helper
inverse_kinematics_batch."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import hexadyn as hd
from hexadyn.kinematics import ik as kin
from reference import kinematics_numpy as ref

Y12 = hd.preset("yildiz2012")
G66 = hd.preset("generic66")
LIU = hd.preset("liu2012")


def _random_poses(plat, n, seed, dr=0.04, da=0.12):
    rng = np.random.default_rng(seed)
    t = plat.home.position + rng.uniform(-dr, dr, (n, 3))
    return hd.Pose.from_angles(t, rng.uniform(-da, da, (n, 3)))


def _moved(pose, twist, h):
    w, v = np.asarray(twist[:3]), np.asarray(twist[3:])
    R = Rotation.from_rotvec(h * w).as_matrix() @ pose.rotation  # ω in the base frame
    return hd.Pose.from_matrix(pose.position + h * v, R)


@pytest.mark.parametrize(
    ("plat", "dr", "da"),
    [(Y12, 0.04, 0.12), (G66, 0.08, 0.12), (LIU, 0.05, 0.1)],
    ids=["yildiz2012", "generic66", "liu2012"],
)
def test_leg_state_kernels_equal_the_numpy_reference(plat, dr, da):
    """Every LegState field and both Jacobians, 200 poses, to round-off."""
    poses = _random_poses(plat, 200, 3, dr, da)
    st = plat.inverse_kinematics(poses)
    r = ref.leg_state(
        plat.legs, plat.base_points, plat.platform_points, poses.position, poses.rotation
    )
    for got, want in [
        (st.coordinates, r.coords), (st.lengths, r.lengths), (st.unit_vectors, r.unit),
        (st.leg_vectors, r.S), (st.arms, r.q), (st.platform_joints, r.P),
        (st.base_joints, r.base), (st.gradients, r.grad),
    ]:  # fmt: skip
        np.testing.assert_allclose(got, want, rtol=0, atol=2e-15)
    np.testing.assert_array_equal(st.reachable, r.ok)
    np.testing.assert_allclose(plat.jacobian(poses), ref.jacobian_rows(r.q, r.grad), atol=2e-15)
    if isinstance(plat.legs, hd.UPSLegs):
        Kt = plat.leg_angular_jacobian(poses)
        np.testing.assert_allclose(Kt, ref.angular_jacobian(r.q, r.unit, r.lengths), atol=1e-14)


@pytest.mark.pure_python
def test_leg_state_runs_as_plain_python():
    """The same kernels uncompiled (NUMBA_DISABLE_JIT=1 in the pure-Python sample)."""
    poses = _random_poses(Y12, 3, 1)
    st = Y12.inverse_kinematics(poses)
    r = ref.leg_state(
        Y12.legs, Y12.base_points, Y12.platform_points, poses.position, poses.rotation
    )
    np.testing.assert_allclose(st.lengths, r.lengths, rtol=0, atol=2e-15)
    np.testing.assert_allclose(LIU.actuator_coordinates(LIU.home), 0.0, atol=1e-15)


@pytest.mark.parametrize("plat", [Y12, G66], ids=["yildiz2012", "generic66"])
def test_batched_ik_and_jacobians_equal_single(plat):
    poses = _random_poses(plat, 9, 4)
    st_b = plat.inverse_kinematics(poses)
    assert st_b.lengths.shape == (9, 6) and st_b.unit_vectors.shape == (9, 6, 3)
    K = plat.jacobian(poses)
    Kt = plat.leg_angular_jacobian(poses)
    assert K.shape == (9, 6, 6) and Kt.shape == (9, 6, 3, 6)
    for k, pose in enumerate(poses):
        s1 = plat.inverse_kinematics(pose)
        np.testing.assert_allclose(st_b.lengths[k], s1.lengths, rtol=0, atol=1e-15)
        np.testing.assert_allclose(st_b.unit_vectors[k], s1.unit_vectors, rtol=0, atol=1e-15)
        np.testing.assert_allclose(K[k], plat.jacobian(pose), rtol=0, atol=1e-14)
        np.testing.assert_allclose(Kt[k], plat.leg_angular_jacobian(pose), rtol=0, atol=1e-13)
        # independent IK: L_i = |R p_i + t - b_i| ([Y08] eqs. 4-6)
        S = pose.rotation @ plat.platform_points.T + pose.position[:, None] - plat.base_points.T
        np.testing.assert_allclose(s1.lengths, np.linalg.norm(S, axis=0), rtol=1e-15)
        np.testing.assert_allclose(s1.leg_vectors, S.T, atol=1e-15)


@pytest.mark.parametrize("plat", [Y12, G66], ids=["yildiz2012", "generic66"])
def test_jacobians_against_central_differences(plat):
    rng = np.random.default_rng(7)
    h = 1e-5
    for pose in _random_poses(plat, 12, 8):
        twist = rng.normal(size=6) * np.r_[0.5, 0.5, 0.5, 0.1, 0.1, 0.1]
        sp = plat.inverse_kinematics(_moved(pose, twist, h))
        sm = plat.inverse_kinematics(_moved(pose, twist, -h))
        Ldot_fd = (sp.lengths - sm.lengths) / (2 * h)
        Ldot = plat.jacobian(pose) @ twist
        assert np.linalg.norm(Ldot - Ldot_fd) <= 1e-7 * np.linalg.norm(Ldot_fd)
        s = plat.inverse_kinematics(pose).unit_vectors
        sdot_fd = (sp.unit_vectors - sm.unit_vectors) / (2 * h)
        thdot_fd = np.cross(s, sdot_fd)  # leg angular velocity ⊥ its axis
        thdot = plat.leg_angular_jacobian(pose) @ twist
        assert np.linalg.norm(thdot - thdot_fd) <= 1e-7 * np.linalg.norm(thdot_fd)
        # K^θ is perpendicular to the leg and gives ṡ = θ̇ × s
        np.testing.assert_allclose(np.einsum("ki,ki->k", thdot, s), 0, atol=1e-12)
        np.testing.assert_allclose(np.cross(thdot, s), sdot_fd, atol=1e-8)


def test_jacobian_matches_printed_rows():
    """K^L_i = [(q_i × s_i)ᵀ, s_iᵀ] ([Y08] eq. 11), built independently."""
    pose = hd.Pose.from_angles([0.01, -0.02, 0.42], [0.05, -0.03, 0.1])
    q = Y12.platform_points @ pose.rotation.T
    S = q + pose.position - Y12.base_points
    s = S / np.linalg.norm(S, axis=1)[:, None]
    np.testing.assert_allclose(Y12.jacobian(pose), np.c_[np.cross(q, s), s], atol=1e-15)


def test_pss_jacobian_against_central_differences():
    """The generic (non-UPS) rows [(q_i × a_i)ᵀ, a_iᵀ]: slider-rod legs of liu2012."""
    rng = np.random.default_rng(12)
    h = 1e-6
    for _ in range(5):
        pose = hd.Pose.from_angles(
            LIU.home.position + rng.uniform(-0.01, 0.01, 3), rng.uniform(-0.05, 0.05, 3)
        )
        twist = rng.normal(size=6)
        fd = (
            LIU.actuator_coordinates(_moved(pose, twist, h))
            - LIU.actuator_coordinates(_moved(pose, twist, -h))
        ) / (2 * h)
        assert np.linalg.norm(LIU.jacobian(pose) @ twist - fd) <= 1e-7 * np.linalg.norm(fd)


def test_arrays_of_any_layout_and_plain_functions():
    """leg_state / jacobian_rows / coordinates_and_jacobian on Fortran-ordered, strided and
    integer inputs give the numbers of the Platform methods."""
    poses = _random_poses(Y12, 4, 2)
    t = np.asfortranarray(np.repeat(poses.position, 2, axis=0)[::2])
    R = np.asfortranarray(poses.rotation)
    b = np.asfortranarray(Y12.base_points)
    st = kin.leg_state(Y12.legs, b, Y12.platform_points, t, R)
    np.testing.assert_array_equal(st.lengths, Y12.inverse_kinematics(poses).lengths)
    L, K, ok = kin.coordinates_and_jacobian(Y12.legs, b, Y12.platform_points, t[1], R[1])
    assert L.shape == (6,) and K.shape == (6, 6) and ok.all()
    np.testing.assert_array_equal(
        K, kin.jacobian_rows(kin.leg_state(Y12.legs, b, Y12.platform_points, t[1], R[1]))
    )
    bi = np.round(G66.base_points * 1000).astype(int)
    pi = np.round(G66.platform_points * 1000).astype(int)
    st = kin.leg_state(G66.legs, bi, pi, np.array([0, 0, 600]), np.eye(3, dtype=int))
    np.testing.assert_allclose(st.lengths, np.linalg.norm(pi + [0, 0, 600] - bi, axis=1))


def test_inverse_kinematics_batch_equals_the_platform_methods():
    poses = _random_poses(Y12, 500, 6)
    L, K = kin.inverse_kinematics_batch(Y12, poses)
    np.testing.assert_array_equal(L, Y12.inverse_kinematics(poses).lengths)
    np.testing.assert_array_equal(K, Y12.jacobian(poses))
    L1, K1 = kin.inverse_kinematics_batch(Y12, Y12.home)  # a single pose: a batch of one
    assert L1.shape == (1, 6) and K1.shape == (1, 6, 6)
    rho, Kp = kin.inverse_kinematics_batch(LIU, _random_poses(LIU, 5, 1, 0.01, 0.05))
    assert rho.shape == (5, 6) and Kp.shape == (5, 6, 6)
    with pytest.raises(hd.KinematicsError, match="expected a hexadyn.Pose"):
        kin.inverse_kinematics_batch(Y12, np.zeros(3))
    far = hd.Pose.identity([[0.0, 0.35, 0.0], [0.0, 0.0, 0.0]])
    with pytest.raises(hd.KinematicsError, match="pose 0 of the batch: leg 1 cannot reach"):
        kin.inverse_kinematics_batch(LIU, far)
    b = G66.base_points.copy()
    p = G66.platform_points.copy()
    b[0], p[0] = [0.5, 0.0, 0.0], [0.25, 0.0, 0.0]  # L_1 = 0 at t = (0.25, 0, 0)
    zero = hd.Platform.from_points(b, p)
    with pytest.raises(hd.KinematicsError, match="pose 1 of the batch: a leg has zero length"):
        kin.inverse_kinematics_batch(zero, hd.Pose.identity([[0, 0, 0.6], [0.25, 0, 0]]))


def test_lean_jacobian_path_reports_an_unreachable_pose():
    b = G66.base_points.copy()
    p = G66.platform_points.copy()
    b[0], p[0] = [0.5, 0.0, 0.0], [0.25, 0.0, 0.0]  # exact in binary: L_1 = 0 at t below
    plat = hd.Platform.from_points(b, p)
    pose = hd.Pose.identity([0.25, 0.0, 0.0])
    with pytest.raises(hd.WorkspaceError, match="leg 1 cannot reach"):
        plat.jacobian(pose)
    with pytest.raises(hd.WorkspaceError, match="leg 1 cannot reach"):
        plat.inverse_kinematics(pose)
    with pytest.raises(hd.KinematicsError, match="expected a hexadyn.Pose, got list"):
        plat.jacobian([0, 0, 0.4])
