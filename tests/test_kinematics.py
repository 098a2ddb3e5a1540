"""Kinematics: IK/FK round trip, leg Jacobians vs finite differences, batching, continuation,
workspace and singularity checks ([Y08] eqs. 1–12, spec §2, issue "Foundation")."""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import hexadyn as hd
from hexadyn.kinematics import ik as kin

Y12 = hd.preset("yildiz2012")
G66 = hd.preset("generic66")


def _ball(radius):
    c = st.floats(-radius, radius, allow_nan=False)
    return st.tuples(c, c, c).filter(lambda v: np.linalg.norm(v) <= radius)


angle = st.floats(-0.15, 0.15, allow_nan=False)
angles = st.tuples(angle, angle, angle)


def _round_trip(plat, dt, a):
    pose = hd.Pose.from_angles(plat.home.position + np.asarray(dt), a)
    assume(bool(plat.in_workspace(pose)))  # strokes respected
    L = plat.inverse_kinematics(pose, strict=True).lengths
    back = plat.forward_kinematics(L)
    np.testing.assert_allclose(back.position, pose.position, rtol=0, atol=1e-10)
    dR = Rotation.from_matrix(back.rotation @ pose.rotation.T).magnitude()
    assert dR <= 1e-10
    np.testing.assert_allclose(back.angles(), a, rtol=0, atol=1e-10)
    np.testing.assert_allclose(plat.inverse_kinematics(back).lengths, L, rtol=0, atol=1e-12)


@given(_ball(0.05), angles)
def test_ik_fk_round_trip_yildiz2012(dt, a):
    """Workspace of spec §7: 50 mm sphere about home, angles up to 0.15 rad, within strokes."""
    _round_trip(Y12, dt, a)


@given(_ball(0.08), angles)
def test_ik_fk_round_trip_generic66(dt, a):
    _round_trip(G66, dt, a)


def _random_poses(plat, n, seed, dr=0.04, da=0.12):
    rng = np.random.default_rng(seed)
    t = plat.home.position + rng.uniform(-dr, dr, (n, 3))
    return hd.Pose.from_angles(t, rng.uniform(-da, da, (n, 3)))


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


def _moved(pose, twist, h):
    w, v = np.asarray(twist[:3]), np.asarray(twist[3:])
    R = Rotation.from_rotvec(h * w).as_matrix() @ pose.rotation  # ω in the base frame
    return hd.Pose.from_matrix(pose.position + h * v, R)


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


def test_fk_residual_is_machine_precision_and_tolerance_respected():
    pose = hd.Pose.from_angles([0.02, 0.01, 0.43], [0.1, -0.05, 0.12])
    L = Y12.inverse_kinematics(pose).lengths
    p, it, res = kin.newton_fk(Y12.legs, Y12.base_points, Y12.platform_points, L, Y12.home)
    assert res < 1e-12 and 1 <= it < 15


def test_fk_batch_and_continuation_keep_branch():
    poses = _random_poses(Y12, 5, 11, dr=0.03, da=0.1)
    L = Y12.inverse_kinematics(poses).lengths
    back = Y12.forward_kinematics(L)
    assert back.is_batch and len(back) == 5
    np.testing.assert_allclose(back.position, poses.position, atol=1e-10)
    sign_home = np.sign(np.linalg.det(Y12.jacobian(Y12.home)))
    for k in range(5):
        pc = Y12.forward_kinematics(L[k], continuation=True)
        np.testing.assert_allclose(pc.position, poses[k].position, atol=1e-10)
        assert np.sign(np.linalg.det(Y12.jacobian(pc))) == sign_home


def test_continuation_stays_on_the_start_branch():
    """Same six lengths, two assembly modes (the platform mirrored through the base plane,
    det K^L of opposite sign): continuation from each side returns that side's pose."""
    plat = G66
    home = plat.home
    # mirror pose below the base: same lengths, det K of opposite sign (reflection z -> -z)
    L = plat.inverse_kinematics(home).lengths
    mirror = hd.Pose.from_angles([0, 0, -0.6], [0, 0, 0])
    np.testing.assert_allclose(plat.inverse_kinematics(mirror).lengths, L, atol=1e-15)
    d_home = np.linalg.det(plat.jacobian(home))
    d_mirror = np.linalg.det(plat.jacobian(mirror))
    assert np.sign(d_home) != np.sign(d_mirror)
    near = hd.Pose.from_angles([0.01, 0.0, -0.58], [0.02, 0.0, 0.0])
    pc = plat.forward_kinematics(L, near, continuation=True, check_stroke=False)
    np.testing.assert_allclose(pc.position, mirror.position, atol=1e-10)
    assert np.sign(np.linalg.det(plat.jacobian(pc))) == np.sign(d_mirror)
    above = hd.Pose.from_angles([0.01, 0.0, 0.58], [0.02, 0.0, 0.0])
    pa = plat.forward_kinematics(L, above, continuation=True)
    np.testing.assert_allclose(pa.position, home.position, atol=1e-10)
    assert np.sign(np.linalg.det(plat.jacobian(pa))) == np.sign(d_home)


def test_continuation_steps_sign_checked(monkeypatch):
    """If every Newton step lands on the other branch, continuation raises, never returns it."""
    real = kin.newton_fk
    mirror = hd.Pose.from_angles([0, 0, -0.6], [0, 0, 0])

    def fake(*args, **kw):
        return mirror, 1, 0.0

    monkeypatch.setattr(kin, "newton_fk", fake)
    with pytest.raises(hd.KinematicsError, match="det K changed sign"):
        G66.forward_kinematics(G66.inverse_kinematics(G66.home).lengths, continuation=True)
    monkeypatch.setattr(kin, "newton_fk", real)


def test_workspace_grid_and_in_workspace():
    x = np.linspace(-0.06, 0.06, 5)
    z = np.linspace(0.34, 0.46, 7)
    poses, ok = Y12.workspace_grid(x, [0.0], z, gamma=[0.0, 0.1])
    assert len(poses) == 5 * 1 * 7 * 2 and ok.shape == (70,)
    L = Y12.inverse_kinematics(poses).lengths
    ref = np.all((L >= 0.35) & (L <= 0.45), axis=1)
    np.testing.assert_array_equal(ok, ref)
    assert ok.any() and not ok.all()
    assert bool(Y12.in_workspace(Y12.home))
    assert not bool(Y12.in_workspace(hd.Pose.identity([0, 0, 0.30])))


def test_violations_name_leg_and_limit():
    pose = hd.Pose.identity([0, 0, 0.30])  # every leg shorter than 0.35 m
    v = Y12.violations(pose)
    assert [x.leg for x in v] == [1, 2, 3, 4, 5, 6]
    assert all(x.kind == "stroke_min" and x.limit == 0.35 for x in v)
    assert "leg 1" in str(v[0]) and "0.35" in str(v[0])
    with pytest.raises(
        hd.WorkspaceError, match=r"leg 1 coordinate 0\.\d+ m < stroke minimum 0\.35"
    ):
        Y12.inverse_kinematics(pose, strict=True)
    high = hd.Pose.identity([0, 0, 0.47])
    with pytest.raises(hd.WorkspaceError, match=r"leg 1 .* > stroke maximum 0\.45 m"):
        Y12.inverse_kinematics(high, strict=True)
    # batch: names the pose of the batch
    batch = hd.Pose.stack([Y12.home, high])
    with pytest.raises(hd.WorkspaceError, match="pose 1 of the batch"):
        Y12.inverse_kinematics(batch, strict=True)
    Y12.inverse_kinematics(high)  # not strict: no error


def test_joint_angle_limits():
    s_home = Y12.inverse_kinematics(Y12.home).unit_vectors
    a_home = np.arccos(s_home[:, 2])  # leg angle to the joint axes e_z (R = E at home)
    plat = Y12.replace(joint_limits=[a_home.max() + 0.05] * 2)
    assert bool(plat.in_workspace(plat.home)) and not plat.violations(plat.home)
    low = Y12.replace(joint_limits=[a_home.max() - 0.01, np.pi])
    assert not bool(low.in_workspace(low.home))
    tilted = hd.Pose.from_angles([0.05, 0.0, 0.40], [0.0, 0.0, 0.0])
    ab = np.arccos(plat.inverse_kinematics(tilted).unit_vectors[:, 2])
    tight = Y12.replace(joint_limits=[ab.max() - 1e-3, np.pi])
    v = tight.violations(tilted)
    assert {x.leg for x in v} == set(np.flatnonzero(ab > ab.max() - 1e-3) + 1)
    assert all(x.kind == "base_joint" and x.limit == ab.max() - 1e-3 for x in v)
    assert not bool(tight.in_workspace(tilted))
    with pytest.raises(hd.WorkspaceError, match=r"base joint angle .* rad > limit"):
        tight.check_pose(tilted)
    # platform joint: angle between leg and R e_z
    R = hd.Pose.from_angles([0, 0, 0.4], [0.15, 0, 0]).rotation
    pose = hd.Pose.from_matrix([0, 0, 0.4], R)
    s = Y12.inverse_kinematics(pose).unit_vectors
    ap = np.arccos(s @ R[:, 2])
    tp = Y12.replace(joint_limits=[np.pi, ap.max() - 1e-3])
    assert tp.violations(pose)[0].kind == "platform_joint"
    with pytest.raises(hd.GeometryError, match="joint_limits"):
        Y12.replace(joint_limits=[-1.0, 0.5])


def test_singularity_measures():
    cond, smin = Y12.singularity(Y12.home)
    sv = np.linalg.svd(Y12.jacobian(Y12.home), compute_uv=False)
    assert cond == pytest.approx(sv[0] / sv[-1], rel=1e-12)
    assert smin == pytest.approx(sv[-1], rel=1e-12)
    assert not Y12.is_near_singular(Y12.home)
    Y12.check_singularity(Y12.home)
    with pytest.raises(hd.SingularityError, match=r"cond\(K\^L\) = .* > 1\.0e\+00"):
        Y12.check_singularity(Y12.home, threshold=1.0)
    assert Y12.is_near_singular(Y12.home, threshold=1.0)
    # a batch
    c, s = Y12.singularity(_random_poses(Y12, 4, 3))
    assert c.shape == (4,) and s.shape == (4,)
    # an exactly singular Jacobian: rows repeated
    K = np.ones((6, 6))
    cnd, sm = kin.singularity_measures(K)
    assert cnd > 1e12 or not np.isfinite(cnd)
    # a pose where the platform is coplanar with the base: type-II singular (all s_i ⊥ e_z
    # is impossible, but at zero height every leg lies in one plane -> no z stiffness)
    flat = hd.Pose.identity([0.0, 0.0, G66.base_points[0, 2]])
    assert G66.is_near_singular(flat)


def test_pss_legs_round_trip_and_jacobian():
    """The generic (non-UPS) path: slider-rod legs of the liu2012 preset."""
    if "liu2012" not in hd.presets():
        pytest.skip("liu2012 preset (PSS legs) not present")
    plat = hd.preset("liu2012")
    assert isinstance(plat.legs, hd.PSSLegs)
    rng = np.random.default_rng(12)
    h = 1e-6
    for _ in range(5):
        pose = hd.Pose.from_angles(
            plat.home.position + rng.uniform(-0.01, 0.01, 3), rng.uniform(-0.05, 0.05, 3)
        )
        rho = plat.actuator_coordinates(pose)
        back = plat.forward_kinematics(rho, check_stroke=False)
        np.testing.assert_allclose(back.position, pose.position, rtol=0, atol=1e-10)
        np.testing.assert_allclose(back.rotation, pose.rotation, rtol=0, atol=1e-10)
        twist = rng.normal(size=6)
        fd = (
            plat.actuator_coordinates(_moved(pose, twist, h))
            - plat.actuator_coordinates(_moved(pose, twist, -h))
        ) / (2 * h)
        K = plat.jacobian(pose)
        assert np.linalg.norm(K @ twist - fd) <= 1e-7 * np.linalg.norm(fd)


def test_lean_jacobian_path_falls_back_on_unreachable_pose():
    b = G66.base_points.copy()
    p = G66.platform_points.copy()
    b[0], p[0] = [0.5, 0.0, 0.0], [0.25, 0.0, 0.0]  # exact in binary: L_1 = 0 at t below
    plat = hd.Platform.from_points(b, p)
    pose = hd.Pose.identity([0.25, 0.0, 0.0])
    with pytest.raises(hd.WorkspaceError, match="leg 1 cannot reach"):
        plat.jacobian(pose)
    with pytest.raises(hd.WorkspaceError, match="leg 1 cannot reach"):
        plat.inverse_kinematics(pose)


TABLE1_POINTS = [
    (0.05, 0, 0.40), (0, 0.05, 0.40), (-0.05, 0, 0.40), (0, -0.05, 0.40), (0, 0, 0.45),
    (0, 0, 0.35), (0.025, 0.025, 0.435), (-0.025, 0.025, 0.435), (-0.025, -0.025, 0.435),
    (0.025, -0.025, 0.435), (0.025, 0.025, 0.365), (-0.025, 0.025, 0.365),
    (-0.025, -0.025, 0.365), (0.025, -0.025, 0.365),
]  # fmt: skip


def test_table1_workspace_points_round_trip():
    """The 14 workspace points of [Y12] Table 1 (spec §7) lie inside the strokes at R = E
    and come back from FK to 1e-12 m, also through the batch path."""
    poses = hd.Pose.identity(np.array(TABLE1_POINTS, dtype=float))
    assert np.all(Y12.in_workspace(poses))
    L = Y12.inverse_kinematics(poses, strict=True).lengths
    assert L.min() >= 0.35 and L.max() <= 0.45
    back = Y12.forward_kinematics(L)
    np.testing.assert_allclose(back.position, poses.position, rtol=0, atol=1e-12)
    np.testing.assert_allclose(back.rotation, poses.rotation, rtol=0, atol=1e-12)
