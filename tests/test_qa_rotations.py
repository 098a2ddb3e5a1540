"""QA: rotation helpers refuse non-finite / zero input with a KinematicsError instead of a
bare scipy LinAlgError or a silent NaN matrix."""

import numpy as np
import pytest

from hexadyn import rotations as rot
from hexadyn.errors import KinematicsError

NAN3 = np.full((3, 3), np.nan)


@pytest.mark.parametrize(
    "call",
    [
        lambda: rot.angles_from_matrix(NAN3),
        lambda: rot.angles_from_matrix(np.stack([np.eye(3), NAN3]), "zyx"),
        lambda: rot.angles_from_matrix(np.eye(2)),
        lambda: rot.quat_wxyz_from_matrix(NAN3),
        lambda: rot.matrix_from_quat_wxyz([0.0, 0.0, 0.0, 0.0]),
        lambda: rot.matrix_from_quat_wxyz([[1.0, 0, 0, 0], [np.nan, 0, 0, 0]]),
        lambda: rot.exp_so3([np.inf, 0.0, 0.0]),
        lambda: rot.exp_so3([1.0, 0.0]),
    ],
)
def test_bad_rotation_input_raises(call):
    with pytest.raises(KinematicsError, match="finite|shape"):
        call()


def test_good_input_unchanged():
    R = rot.matrix_from_angles([0.1, -0.2, 0.3])
    assert np.allclose(rot.angles_from_matrix(R), [0.1, -0.2, 0.3], atol=1e-14)
    q = rot.quat_wxyz_from_matrix(R)
    assert np.allclose(rot.matrix_from_quat_wxyz(2.0 * q), R, atol=1e-14)
    phi = np.array([0.3, -0.1, 0.2])
    assert np.allclose(rot.exp_so3(phi) @ phi, phi, atol=1e-14)  # axis is fixed
    batch = rot.matrix_from_quat_wxyz(np.tile(q, (4, 1)))
    assert batch.shape == (4, 3, 3)
