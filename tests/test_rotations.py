"""Rotations: the angle conventions of docs/model.md §1, the quaternion, exponential-map,
cross-product and skew kernels against scipy and numpy, complex-step derivatives through
the kernels, and the errors on non-finite or malformed input."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import hexadyn as hd
from hexadyn import rotations as rot
from hexadyn.errors import KinematicsError

ang = st.floats(-1.2, 1.2, allow_nan=False)
angles3 = st.tuples(ang, ang, ang)


def Rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def Ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def Rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def printed_eq3(g, t, u):
    """Literal transcription of [Y08] eq. (3), row by row (independent of the package's
    paper_matrix)."""
    from math import cos, sin

    return np.array(
        [
            [cos(u) * cos(t), cos(u) * sin(t) * sin(g) + sin(u) * cos(g),
             sin(u) * sin(g) - cos(g) * sin(t) * cos(u)],
            [-sin(u) * cos(t), cos(u) * cos(g) - sin(u) * sin(t) * sin(g),
             sin(u) * sin(t) * cos(g) + cos(u) * sin(g)],
            [sin(t), -cos(t) * sin(g), cos(t) * cos(g)],
        ]
    )  # fmt: skip


@given(angles3)
def test_paper_convention_equals_printed_eq3_entry_by_entry(a):
    R = hd.Pose.from_angles([0, 0, 0], a, convention="paper").rotation
    lit = printed_eq3(*a)
    np.testing.assert_allclose(R, lit, rtol=0, atol=1e-15)
    np.testing.assert_allclose(rot.paper_matrix(*a), lit, rtol=0, atol=1e-15)


@given(angles3)
def test_default_equals_scipy_XYZ_and_RxRyRz(a):
    R = hd.Pose.from_angles([0, 0, 0], a).rotation
    np.testing.assert_allclose(R, Rotation.from_euler("XYZ", a).as_matrix(), atol=1e-15)
    np.testing.assert_allclose(R, Rx(a[0]) @ Ry(a[1]) @ Rz(a[2]), atol=1e-15)
    # paper = transpose of default (docs/model.md §1)
    np.testing.assert_allclose(rot.matrix_from_angles(a, "paper"), R.T, atol=1e-15)


@given(angles3)
def test_zyx_is_aerospace_roll_pitch_yaw(a):
    roll, pitch, yaw = a
    R = rot.matrix_from_angles(a, "zyx")
    np.testing.assert_allclose(R, Rz(yaw) @ Ry(pitch) @ Rx(roll), atol=1e-15)


@pytest.mark.parametrize("conv", rot.CONVENTIONS)
@given(a=angles3)
def test_angle_round_trip(conv, a):
    R = rot.matrix_from_angles(a, conv)
    back = rot.angles_from_matrix(R, conv)
    np.testing.assert_allclose(back, a, atol=1e-12)
    pose = hd.Pose.from_angles([0.1, 0.2, 0.3], np.rad2deg(a), conv, degrees=True)
    np.testing.assert_allclose(pose.angles(conv), a, atol=1e-12)
    np.testing.assert_allclose(pose.angles(conv, degrees=True), np.rad2deg(a), atol=1e-10)


def _omega_fd(a, adot, conv, h=1e-6):
    """ω from central differences: [ω]× = Ṙ Rᵀ (ω in the base frame)."""
    a, adot = np.asarray(a), np.asarray(adot)
    Rp = rot.matrix_from_angles(a + h * adot, conv)
    Rm = rot.matrix_from_angles(a - h * adot, conv)
    W = (Rp - Rm) / (2 * h) @ rot.matrix_from_angles(a, conv).T
    return np.array([W[2, 1], W[0, 2], W[1, 0]]), W


@pytest.mark.parametrize("conv", rot.CONVENTIONS)
@given(a=angles3, adot=angles3)
def test_angle_rate_map_against_finite_differences(conv, a, adot):
    w_fd, W = _omega_fd(a, adot, conv)
    np.testing.assert_allclose(W, -W.T, atol=1e-8)  # skew
    w = rot.angle_rate_matrix(a, conv) @ np.asarray(adot)
    np.testing.assert_allclose(w, w_fd, atol=1e-8)


def test_angle_rate_map_printed_forms():
    g, t, u = 0.3, -0.4, 0.7
    c, s = np.cos, np.sin
    E = np.array([[1, 0, s(t)], [0, c(g), -s(g) * c(t)], [0, s(g), c(g) * c(t)]])
    np.testing.assert_allclose(rot.angle_rate_matrix([g, t, u]), E, atol=1e-15)
    Ep = -np.array([[c(t) * c(u), s(u), 0], [-c(t) * s(u), c(u), 0], [s(t), 0, 1]])
    np.testing.assert_allclose(rot.angle_rate_matrix([g, t, u], "paper"), Ep, atol=1e-15)


def test_batched_matrices_and_rate_maps():
    rng = np.random.default_rng(1)
    a = rng.uniform(-1, 1, (7, 3))
    for conv in rot.CONVENTIONS:
        R = rot.matrix_from_angles(a, conv)
        assert R.shape == (7, 3, 3)
        for k in range(7):
            np.testing.assert_allclose(R[k], rot.matrix_from_angles(a[k], conv), atol=1e-15)
        E = rot.angle_rate_matrix(a, conv)
        np.testing.assert_allclose(E[3], rot.angle_rate_matrix(a[3], conv), atol=1e-15)
        np.testing.assert_allclose(rot.angles_from_matrix(R, conv), a, atol=1e-12)


def test_quaternion_and_rotation_conversions():
    rng = np.random.default_rng(2)
    a = rng.uniform(-1, 1, 3)
    pose = hd.Pose.from_angles([0.1, 0.0, 0.4], a)
    q = pose.quaternion()  # scalar-last
    np.testing.assert_allclose(Rotation.from_quat(q).as_matrix(), pose.rotation, atol=1e-15)
    qw = pose.quaternion(scalar_first=True)
    np.testing.assert_allclose(qw, np.r_[q[3], q[:3]])
    for p2 in (
        hd.Pose.from_quaternion(pose.position, q),
        hd.Pose.from_quaternion(pose.position, qw, scalar_first=True),
        hd.Pose.from_rotation(pose.position, pose.as_rotation()),
        hd.Pose.from_matrix(pose.position, pose.rotation),
    ):
        np.testing.assert_allclose(p2.rotation, pose.rotation, atol=1e-14)
        np.testing.assert_allclose(p2.position, pose.position)
    # wxyz helpers: matrix <-> quaternion, and the Hamilton product composes rotations
    q1 = rot.quat_wxyz_from_matrix(pose.rotation)
    assert q1[0] >= 0
    np.testing.assert_allclose(rot.matrix_from_quat_wxyz(q1), pose.rotation, atol=1e-14)
    np.testing.assert_allclose(rot.matrix_from_quat_wxyz(3.0 * q1), pose.rotation, atol=1e-14)
    R2 = rot.matrix_from_angles([0.2, -0.5, 0.9])
    q2 = rot.quat_wxyz_from_matrix(R2)
    np.testing.assert_allclose(
        rot.matrix_from_quat_wxyz(rot.quat_multiply_wxyz(q1, q2)), pose.rotation @ R2, atol=1e-14
    )


def test_skew_cross_exp():
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(2, 5, 3))
    np.testing.assert_allclose(rot.cross(a, b), np.cross(a, b), atol=1e-15)
    np.testing.assert_allclose(rot.skew(a) @ b[..., None], np.cross(a, b)[..., None], atol=1e-15)
    from scipy.linalg import expm

    np.testing.assert_allclose(rot.exp_so3(a[0]), expm(rot.skew(a[0])), atol=1e-13)


def test_bad_convention_and_angles():
    with pytest.raises(hd.KinematicsError, match="unknown angle convention 'rpy'"):
        rot.matrix_from_angles([0, 0, 0], "rpy")
    with pytest.raises(hd.KinematicsError, match=r"shape \(3,\)"):
        rot.matrix_from_angles([0, 0], "xyz")
    with pytest.raises(hd.KinematicsError, match="finite"):
        hd.Pose.from_angles([0, 0, 0], [np.nan, 0, 0])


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
def test_non_finite_or_malformed_rotation_input_raises(call):
    """A KinematicsError instead of a bare scipy LinAlgError or a silent NaN matrix."""
    with pytest.raises(KinematicsError, match="finite|shape"):
        call()


def test_helpers_on_good_input():
    R = rot.matrix_from_angles([0.1, -0.2, 0.3])
    assert np.allclose(rot.angles_from_matrix(R), [0.1, -0.2, 0.3], atol=1e-14)
    q = rot.quat_wxyz_from_matrix(R)
    assert np.allclose(rot.matrix_from_quat_wxyz(2.0 * q), R, atol=1e-14)
    phi = np.array([0.3, -0.1, 0.2])
    assert np.allclose(rot.exp_so3(phi) @ phi, phi, atol=1e-14)  # axis is fixed
    batch = rot.matrix_from_quat_wxyz(np.tile(q, (4, 1)))
    assert batch.shape == (4, 3, 3)


@pytest.mark.pure_python
def test_quaternion_kernels_against_scipy():
    """matrix ↔ quaternion (scalar-first, w ≥ 0) and the rotation vector equal scipy's to
    round-off, over random rotations including angles near π and near 0."""
    rs = Rotation.random(200, random_state=5)
    extra = Rotation.from_rotvec([[np.pi - 1e-9, 0, 0], [0, 1e-7, 0], [0, 0, 0], [1, 1, 1]])
    mats = np.concatenate([rs.as_matrix(), extra.as_matrix()])
    q = rot.quat_wxyz_from_matrix(mats)
    ref = Rotation.from_matrix(mats).as_quat(canonical=True)
    np.testing.assert_allclose(q, np.c_[ref[:, 3], ref[:, :3]], atol=2e-15)
    np.testing.assert_allclose(rot.matrix_from_quat_wxyz(q), mats, atol=1e-15)
    np.testing.assert_allclose(
        rot.matrix_from_quat_wxyz(3.0 * q), Rotation.from_quat(ref).as_matrix(), atol=1e-15
    )
    out = np.empty(3)
    for A, phi in zip(mats, Rotation.from_matrix(mats).as_rotvec(), strict=True):
        rot.rotvec_from_matrix_kernel(A, out)
        np.testing.assert_allclose(out, phi, atol=1e-14)
    # a matrix that is not orthonormal: the nearest rotation's quaternion, as scipy
    skewed = mats[0] + 1e-4 * np.arange(9.0).reshape(3, 3)
    ref = Rotation.from_matrix(skewed).as_quat(canonical=True)
    np.testing.assert_allclose(
        rot.quat_wxyz_from_matrix(skewed), np.r_[ref[3], ref[:3]], atol=1e-14
    )


@pytest.mark.pure_python
def test_exp_so3_reorthonormalise_and_xyz_kernels():
    rng = np.random.default_rng(9)
    phis = np.concatenate([rng.normal(size=(50, 3)), 1e-6 * rng.normal(size=(5, 3))])
    np.testing.assert_allclose(
        rot.exp_so3(phis), Rotation.from_rotvec(phis).as_matrix(), atol=1e-15
    )
    E = np.empty((3, 3))
    rot.exp_so3_kernel(0.0, 0.0, 0.0, E)
    np.testing.assert_array_equal(E, np.eye(3))
    R = Rotation.random(random_state=2).as_matrix()
    out = np.empty((3, 3))
    rot.reorthonormalise_kernel(R * (1 + 1e-8), out)
    assert np.abs(out.T @ out - np.eye(3)).max() < 1e-15
    a = rng.uniform(-1.5, 1.5, 3)
    rot.matrix_from_angles_xyz_kernel(a[0], a[1], a[2], out)
    np.testing.assert_allclose(out, rot.matrix_from_angles(a), atol=1e-15)


def test_cross_skew_and_product_broadcast_and_stay_complex():
    rng = np.random.default_rng(4)
    a = rng.normal(size=(4, 6, 3))
    w = rng.normal(size=(4, 1, 3))
    np.testing.assert_allclose(rot.cross(w, a), np.cross(w, a), atol=1e-15)
    assert rot.cross(a[0, 0], a[0, 1]).shape == (3,)
    z = a + 1j * rng.normal(size=a.shape)
    np.testing.assert_allclose(rot.cross(z, a), np.cross(z, a), atol=1e-15)
    S = rot.skew(z)
    assert S.dtype == complex and S.shape == (4, 6, 3, 3)
    np.testing.assert_allclose((S @ a[..., None])[..., 0], np.cross(z, a), atol=1e-15)
    p, q = Rotation.random(5, random_state=1), Rotation.random(5, random_state=2)
    pq = rot.quat_multiply_wxyz(
        rot.quat_wxyz_from_matrix(p.as_matrix()), rot.quat_wxyz_from_matrix(q.as_matrix())
    )
    np.testing.assert_allclose(rot.matrix_from_quat_wxyz(pq), (p * q).as_matrix(), atol=1e-14)


def test_complex_step_through_the_kernels():
    """The quaternion → matrix and exponential-map kernels are complex-analytic: a complex
    step gives their derivatives to round-off (against central differences of the real
    kernels, and the exact derivative of exp at 0: d exp([hφ]×)/dh = [φ]×)."""
    h = 1e-30
    qc = np.array([0.9, 0.1, -0.3, 0.2], dtype=complex)
    dq = np.array([0.2, -0.5, 0.1, 0.4])
    Rc = np.empty((3, 3), dtype=complex)
    rot.matrix_from_quat_wxyz_kernel(qc + 1j * h * dq, Rc)
    d = 1e-6
    fd = rot.matrix_from_quat_wxyz(qc.real + d * dq) - rot.matrix_from_quat_wxyz(qc.real - d * dq)
    np.testing.assert_allclose(Rc.imag / h, fd / (2 * d), atol=1e-9)
    np.testing.assert_allclose(Rc.real, rot.matrix_from_quat_wxyz(qc.real), atol=1e-15)
    phi = np.array([0.3, -0.2, 0.5])
    E = np.empty((3, 3), dtype=complex)
    rot.exp_so3_kernel(1j * h * phi[0], 1j * h * phi[1], 1j * h * phi[2], E)
    np.testing.assert_allclose(E.imag / h, rot.skew(phi), atol=1e-15)
    x = phi * (1 + 0j)
    rot.exp_so3_kernel(x[0] + 1j * h, x[1], x[2], E)
    ed = 1e-6
    fd = rot.exp_so3(phi + [ed, 0, 0]) - rot.exp_so3(phi - [ed, 0, 0])
    np.testing.assert_allclose(E.imag / h, fd / (2 * ed), atol=1e-9)


@pytest.mark.parametrize("conv", ["xyz", "paper", "zyx"])
@pytest.mark.parametrize("middle", [np.pi / 2, -np.pi / 2])
def test_angles_at_gimbal_lock_give_the_rotation_back_without_a_warning(conv, middle, recwarn):
    R = rot.matrix_from_angles([0.4, middle, -0.7], conv)
    a = rot.angles_from_matrix(R, conv)
    assert not [w for w in recwarn if "Gimbal" in str(w.message)]
    assert abs(abs(a[1]) - np.pi / 2) < 1e-7 and a[0 if conv == "zyx" else 2] == 0.0
    np.testing.assert_allclose(rot.matrix_from_angles(a, conv), R, atol=1e-12)
