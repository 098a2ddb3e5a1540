"""Workspace and singularity measures (hexadyn.kinematics.workspace) and the Platform
methods built on them: condition number of K^L, strokes, joint-angle limits, the grid."""

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.kinematics import workspace as ws

Y12 = hd.preset("yildiz2012")
G66 = hd.preset("generic66")


def _random_poses(plat, n, seed, dr=0.04, da=0.12):
    rng = np.random.default_rng(seed)
    t = plat.home.position + rng.uniform(-dr, dr, (n, 3))
    return hd.Pose.from_angles(t, rng.uniform(-da, da, (n, 3)))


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
    assert ws.SINGULAR_CONDITION == 1e6
    c, s = Y12.singularity(_random_poses(Y12, 4, 3))
    assert c.shape == (4,) and s.shape == (4,)
    # an exactly singular Jacobian: rows repeated
    cnd, sm = ws.singularity_measures(np.ones((6, 6)))
    assert cnd > 1e12 or not np.isfinite(cnd)
    assert ws.singularity_measures(np.zeros((6, 6)))[0] == np.inf
    # the platform coplanar with the base: every leg in one plane, no z stiffness
    flat = hd.Pose.identity([0.0, 0.0, G66.base_points[0, 2]])
    assert G66.is_near_singular(flat)


def test_workspace_grid_and_in_workspace():
    x = np.linspace(-0.06, 0.06, 5)
    z = np.linspace(0.34, 0.46, 7)
    poses, ok = Y12.workspace_grid(x, [0.0], z, gamma=[0.0, 0.1])
    assert len(poses) == 5 * 1 * 7 * 2 and ok.shape == (70,)
    L = Y12.inverse_kinematics(poses).lengths
    ref = np.all((L >= 0.35) & (L <= 0.45), axis=1)
    np.testing.assert_array_equal(ok, ref)
    np.testing.assert_array_equal(ws.within_limits(L, L > 0, Y12.stroke), ref)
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
    batch = hd.Pose.stack([Y12.home, high])
    with pytest.raises(hd.WorkspaceError, match="pose 1 of the batch"):
        Y12.inverse_kinematics(batch, strict=True)
    Y12.inverse_kinematics(high)  # not strict: no error
    with pytest.raises(hd.KinematicsError, match="takes a single pose"):
        Y12.violations(batch)


def test_joint_angle_limits():
    s_home = Y12.inverse_kinematics(Y12.home).unit_vectors
    a_home = np.arccos(s_home[:, 2])  # leg angle to the joint axes e_z (R = E at home)
    ab, ap = ws.joint_angles(s_home, np.eye(3), Y12.base_axes, Y12.platform_axes)
    np.testing.assert_allclose(ab, a_home, atol=1e-15)
    np.testing.assert_allclose(ap, a_home, atol=1e-15)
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


def test_fk_at_an_inclusive_stroke_limit_is_inside_everywhere():
    """FK of lengths exactly at a stroke limit gives a pose whose IK lies an ulp outside it
    (0.45000000000000007 m on yildiz2012); every workspace check accepts it, within
    STROKE_ROUNDOFF, and a pose 1e-9 m outside is still rejected by all of them."""
    top = Y12.forward_kinematics(Y12.stroke[:, 1].copy())
    L = Y12.inverse_kinematics(top).coordinates
    assert np.all(L >= 0.45) and np.any(L > 0.45)  # the round-off this is about
    assert np.all(L - 0.45 <= ws.STROKE_ROUNDOFF)
    assert bool(Y12.in_workspace(top)) and Y12.violations(top) == []
    Y12.check_pose(top)
    Y12.inverse_kinematics(top, strict=True)
    assert np.all(Y12.in_workspace(hd.Pose.stack([top, Y12.home])))
    np.testing.assert_allclose(Y12.forward_kinematics(L).position, top.position, atol=1e-15)
    for limit, kind in ((0.45 + 1e-9, "stroke_max"), (0.35 - 1e-9, "stroke_min")):
        out = Y12.forward_kinematics(np.full(6, limit), check_stroke=False)  # 1e-9 m outside
        assert not bool(Y12.in_workspace(out))
        assert {v.kind for v in Y12.violations(out)} == {kind}
        with pytest.raises(hd.WorkspaceError, match=kind.replace("_m", " m")):
            Y12.inverse_kinematics(out, strict=True)
        with pytest.raises(hd.WorkspaceError, match="outside its stroke"):
            Y12.forward_kinematics(Y12.inverse_kinematics(out).coordinates)


def test_outside_stroke_tolerance():
    stroke = np.tile([0.35, 0.45], (6, 1))
    tol = ws.STROKE_ROUNDOFF
    c = np.array([0.35 - tol, 0.45 + tol, 0.35 - 3 * tol, 0.45 + 3 * tol, 0.4, 0.45])
    below, above = ws.outside_stroke(c, stroke)
    np.testing.assert_array_equal(below, [False, False, True, False, False, False])
    np.testing.assert_array_equal(above, [False, False, False, True, False, False])
