"""Pose: builders, batching, validation, and the errors on non-numeric input."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import hexadyn as hd


def test_batched_from_angles():
    rng = np.random.default_rng(0)
    t = rng.normal(size=(5, 3))
    a = rng.uniform(-0.5, 0.5, (5, 3))
    for conv in ("xyz", "paper", "zyx"):
        pose = hd.Pose.from_angles(t, a, conv)
        assert pose.is_batch and len(pose) == 5
        assert pose.position.shape == (5, 3) and pose.rotation.shape == (5, 3, 3)
        for k in range(5):
            single = hd.Pose.from_angles(t[k], a[k], conv)
            np.testing.assert_allclose(pose[k].rotation, single.rotation, atol=1e-15)
        np.testing.assert_allclose(pose.angles(conv), a, atol=1e-12)
    # broadcasting one position over many angles and vice versa
    assert hd.Pose.from_angles([0, 0, 0.4], a).position.shape == (5, 3)
    assert hd.Pose.from_angles(t, [0, 0, 0]).rotation.shape == (5, 3, 3)
    np.testing.assert_allclose(
        hd.Pose.from_angles(t, [0, 0, 0]).rotation, np.broadcast_to(np.eye(3), (5, 3, 3))
    )
    # stack / iterate / slice
    s = hd.Pose.stack(list(pose))
    np.testing.assert_array_equal(s.rotation, pose.rotation)
    assert len(pose[1:3]) == 2
    assert "batch of 5" in repr(pose)
    with pytest.raises(TypeError):
        len(pose[0])


def test_degrees_and_transform():
    p = hd.Pose.from_angles([1, 2, 3], [0, 0, 90], degrees=True)
    np.testing.assert_allclose(p.transform([1, 0, 0]), [1, 3, 3], atol=1e-15)
    np.testing.assert_allclose(p.transform([[1, 0, 0], [0, 0, 1]]), [[1, 3, 3], [1, 2, 4]])
    assert "angles_xyz" in repr(p)


def test_identity_and_readonly():
    p = hd.Pose.identity([0, 0, 0.4])
    np.testing.assert_array_equal(p.rotation, np.eye(3))
    with pytest.raises(ValueError):
        p.position[0] = 1.0


@pytest.mark.parametrize(
    "t, R, match",
    [
        ([0, 0], np.eye(3), r"position must have shape \(3,\) or \(N, 3\), got \(2,\)"),
        ([0, 0, 0], np.eye(2), r"rotation shape \(2, 2\) does not match"),
        ([0, 0, np.nan], np.eye(3), "pose must be finite"),
        ([0, 0, 0], 2 * np.eye(3), r"not a proper rotation matrix .* > 1e-6"),
        ([0, 0, 0], np.diag([1.0, 1.0, -1.0]), "not a proper rotation matrix"),
        (np.zeros((2, 3)), np.eye(3), "does not match position shape"),
    ],
)
def test_bad_poses(t, R, match):
    with pytest.raises(hd.KinematicsError, match=match):
        hd.Pose.from_matrix(t, R)


def test_bad_quaternions():
    with pytest.raises(hd.KinematicsError, match=r"shape \(4,\)"):
        hd.Pose.from_quaternion([0, 0, 0], [1, 0, 0])
    with pytest.raises(hd.KinematicsError, match="finite and non-zero"):
        hd.Pose.from_quaternion([0, 0, 0], [0, 0, 0, 0])


def test_batched_quaternion_round_trip():
    R = Rotation.random(4, random_state=3)
    pose = hd.Pose.from_rotation(np.zeros((4, 3)), R)
    q = pose.quaternion(scalar_first=True)
    back = hd.Pose.from_quaternion(np.zeros((4, 3)), q, scalar_first=True)
    np.testing.assert_allclose(back.rotation, R.as_matrix(), atol=1e-14)
    np.testing.assert_allclose(pose.as_rotation().as_matrix(), R.as_matrix(), atol=1e-15)


@pytest.mark.parametrize(
    ("call", "needle"),
    [
        (lambda: hd.Pose("abc", np.eye(3)), "position must be numeric, got 'abc'"),
        (lambda: hd.Pose.from_angles([0, 0, 0.4], ["x", 0, 0]), "angles must be numeric"),
        (lambda: hd.Pose.from_matrix([0, 0, 0.4], "R"), "rotation must be numeric"),
        (lambda: hd.Pose.from_quaternion([0, 0, 0.4], ["a"] * 4), "quaternion must be numeric"),
        (lambda: hd.Pose.from_rotation([0, 0, 0.4], np.eye(3)), "must be a scipy"),
        (lambda: hd.Pose.identity({"z": 1}), "position must be numeric"),
    ],
)
def test_pose_builders_refuse_non_numeric_input(call, needle):
    with pytest.raises(hd.KinematicsError, match=needle):
        call()


def test_from_rotation_equals_from_angles():
    r = Rotation.from_rotvec([0.0, 0.0, 0.1])
    a = hd.Pose.from_rotation([0, 0, 0.4], r)
    b = hd.Pose.from_angles([0, 0, 0.4], [0, 0, 0.1])
    assert np.allclose(a.rotation, b.rotation, atol=1e-15)
