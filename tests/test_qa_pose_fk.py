"""QA: Pose builders and forward kinematics refuse non-numeric input and bad solver
settings with a KinematicsError (``tol=-1`` used to return the guess as the answer)."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import hexadyn as hd
from hexadyn.errors import KinematicsError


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
def test_pose_builders(call, needle):
    with pytest.raises(KinematicsError, match=needle):
        call()


def test_pose_builders_still_work():
    r = Rotation.from_rotvec([0.0, 0.0, 0.1])
    a = hd.Pose.from_rotation([0, 0, 0.4], r)
    b = hd.Pose.from_angles([0, 0, 0.4], [0, 0, 0.1])
    assert np.allclose(a.rotation, b.rotation, atol=1e-15)


@pytest.mark.parametrize(
    ("kw", "needle"),
    [
        ({"tol": -1.0}, "tol = -1.0 m must be > 0"),
        ({"tol": np.nan}, "tol = nan m must be > 0"),
        ({"max_iter": -1}, "max_iter = -1"),
        ({"max_iter": 2.5}, "max_iter = 2.5"),
    ],
)
def test_fk_settings(kw, needle):
    plat = hd.preset("yildiz2012")
    with pytest.raises(KinematicsError, match=needle):
        plat.forward_kinematics([0.4, 0.4, 0.4, 0.4, 0.4, 0.41], **kw)


def test_fk_non_numeric():
    with pytest.raises(KinematicsError, match="actuator coordinates must be numeric"):
        hd.preset("yildiz2012").forward_kinematics(["a"] * 6)
