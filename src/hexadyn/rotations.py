"""Rotations: angle conventions, quaternions, the exponential map, cross products.

Three named angle conventions (docs/model.md §1, "Angle conventions"):

``"xyz"`` (default)
    Intrinsic x-y'-z'' Cardan angles (γ, ϑ, υ): R = Rx(γ)·Ry(ϑ)·Rz(υ), platform → base.
    This is ``Rotation.from_euler("XYZ", (γ, ϑ, υ))``. Not the aerospace roll–pitch–yaw.
``"paper"``
    The matrix printed in [Y08] eq. (3) / [Y12] eq. (6):
    R_paper(γ, ϑ, υ) = (Rx(γ)·Ry(ϑ)·Rz(υ))ᵀ. Use it to compare with the papers' angles.
``"zyx"``
    Aerospace (roll, pitch, yaw): R = Rz(yaw)·Ry(pitch)·Rx(roll), the convention of the
    outside kinematics test vectors (LinuxCNC genhexkins and others).

Quaternions crossing the public API are **scalar-last** (x, y, z, w), as scipy's
``as_quat()``, unless a function says otherwise (the ``*_wxyz`` helpers are scalar-first).

The rotation equations are written once, as numba kernels (``*_kernel``: scalar or small
array arguments, results returned as a tuple or written into an output array; callable from
other kernels and from Python); the array functions (batch axis first: angles (..., 3) →
matrices (..., 3, 3)) are thin loops over them. The quaternion → matrix, exponential-map,
cross-product, skew-matrix and quaternion-product kernels are complex-analytic (no
conjugation; a branch test only looks at a magnitude), so complex-step derivatives pass
through them.
"""

from __future__ import annotations

import warnings

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from hexadyn._jit import jit
from hexadyn.errors import KinematicsError

CONVENTIONS = ("xyz", "paper", "zyx")


# ------------------------------------------------------------------------------ kernels
@jit
def matrix_from_quat_wxyz_kernel(q, R):
    """R (3, 3) ← R(q/|q|) for a scalar-first quaternion q (4,) = (w, x, y, z).

    |q|² is taken as q·q (2/(q·q) scales the products, analytic: float or complex).
    The caller makes sure q·q ≠ 0.
    """
    w, x, y, z = q[0], q[1], q[2], q[3]
    s = 2.0 / (w * w + x * x + y * y + z * z)
    R[0, 0] = 1.0 - s * (y * y + z * z)
    R[0, 1] = s * (x * y - w * z)
    R[0, 2] = s * (x * z + w * y)
    R[1, 0] = s * (x * y + w * z)
    R[1, 1] = 1.0 - s * (x * x + z * z)
    R[1, 2] = s * (y * z - w * x)
    R[2, 0] = s * (x * z - w * y)
    R[2, 1] = s * (y * z + w * x)
    R[2, 2] = 1.0 - s * (x * x + y * y)


@jit
def quat_wxyz_from_matrix_kernel(A, q):
    """q (4,) ← the unit scalar-first quaternion (w ≥ 0) of a rotation matrix A (3, 3).

    Shepperd's method (the largest of trace and diagonal picks the stable formula, as
    scipy's ``Rotation.from_matrix``), for A orthonormal to rounding.
    """
    tr = A[0, 0] + A[1, 1] + A[2, 2]
    c = 3
    big = tr
    for i in range(3):
        if A[i, i] > big:
            big = A[i, i]
            c = i
    if c != 3:
        i = c
        j = (i + 1) % 3
        k = (j + 1) % 3
        q[1 + i] = 1.0 - tr + 2.0 * A[i, i]
        q[1 + j] = A[j, i] + A[i, j]
        q[1 + k] = A[k, i] + A[i, k]
        q[0] = A[k, j] - A[j, k]
    else:
        q[1] = A[2, 1] - A[1, 2]
        q[2] = A[0, 2] - A[2, 0]
        q[3] = A[1, 0] - A[0, 1]
        q[0] = 1.0 + tr
    n = np.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    if q[0] < 0.0:
        n = -n
    for m in range(4):
        q[m] = q[m] / n


@jit
def rotvec_from_matrix_kernel(A, out):
    """out (3,) ← the rotation vector (axis × angle, rad) of a rotation matrix A (3, 3).

    From the quaternion of :func:`quat_wxyz_from_matrix_kernel` (w ≥ 0, angle ≤ π):
    φ = angle / sin(angle/2) · (x, y, z), with its series below 1e-3 rad (as scipy's
    ``as_rotvec``).
    """
    q = np.empty(4)
    quat_wxyz_from_matrix_kernel(A, q)
    s = np.sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    angle = 2.0 * np.arctan2(s, q[0])
    if angle <= 1e-3:
        a2 = angle * angle
        scale = 2.0 + a2 / 12.0 + 7.0 * a2 * a2 / 2880.0
    else:
        scale = angle / np.sin(angle / 2.0)
    for m in range(3):
        out[m] = scale * q[1 + m]


@jit
def exp_so3_kernel(x, y, z, E):
    """E (3, 3) ← exp([φ]×) for the rotation vector φ = (x, y, z), rad (Rodrigues).

    exp([φ]×) = I + a[φ]× + b(φφᵀ − θ²I), θ² = φ·φ, a = sin θ/θ, b = (1 − cos θ)/θ²;
    below θ² = 1e-8 the series a = 1 − θ²/6, b = 1/2 − θ²/24 (the next terms < 1e-18).
    Complex-analytic (complex φ for complex-step derivatives).
    """
    th2 = x * x + y * y + z * z
    if abs(th2) < 1e-8:
        a = 1.0 - th2 / 6.0
        b = 0.5 - th2 / 24.0
    else:
        th = np.sqrt(th2)
        a = np.sin(th) / th
        b = (1.0 - np.cos(th)) / th2
    bxy, bxz, byz = b * x * y, b * x * z, b * y * z
    E[0, 0] = 1.0 - b * (y * y + z * z)
    E[0, 1] = bxy - a * z
    E[0, 2] = bxz + a * y
    E[1, 0] = bxy + a * z
    E[1, 1] = 1.0 - b * (x * x + z * z)
    E[1, 2] = byz - a * x
    E[2, 0] = bxz - a * y
    E[2, 1] = byz + a * x
    E[2, 2] = 1.0 - b * (x * x + y * y)


@jit
def reorthonormalise_kernel(R, out):
    """out (3, 3) ← (3R − R RᵀR)/2, one Newton step of the polar decomposition: for R
    orthonormal to ε the result is orthonormal to O(ε²)."""
    G = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            G[i, j] = R[0, i] * R[0, j] + R[1, i] * R[1, j] + R[2, i] * R[2, j]
    for i in range(3):
        for j in range(3):
            out[i, j] = 1.5 * R[i, j] - 0.5 * (
                R[i, 0] * G[0, j] + R[i, 1] * G[1, j] + R[i, 2] * G[2, j]
            )


@jit
def matrix_from_angles_xyz_kernel(gamma, theta, upsilon, R):
    """R (3, 3) ← Rx(γ)·Ry(ϑ)·Rz(υ), the default ``"xyz"`` convention (radians)."""
    cg, sg = np.cos(gamma), np.sin(gamma)
    ct, st = np.cos(theta), np.sin(theta)
    cu, su = np.cos(upsilon), np.sin(upsilon)
    R[0, 0] = ct * cu
    R[0, 1] = -ct * su
    R[0, 2] = st
    R[1, 0] = sg * st * cu + cg * su
    R[1, 1] = cg * cu - sg * st * su
    R[1, 2] = -sg * ct
    R[2, 0] = sg * su - cg * st * cu
    R[2, 1] = cg * st * su + sg * cu
    R[2, 2] = cg * ct


@jit
def cross_kernel(a0, a1, a2, b0, b1, b2):
    """a × b of a = (a0, a1, a2), b = (b0, b1, b2) (float or complex), as a tuple."""
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@jit
def skew_kernel(v, S):
    """S (3, 3) ← [v]×, the cross-product matrix of v (3,): [v]× w = v × w."""
    S[0, 0] = 0.0
    S[0, 1] = -v[2]
    S[0, 2] = v[1]
    S[1, 0] = v[2]
    S[1, 1] = 0.0
    S[1, 2] = -v[0]
    S[2, 0] = -v[1]
    S[2, 1] = v[0]
    S[2, 2] = 0.0


@jit
def quat_multiply_wxyz_kernel(p, q, out):
    """out (4,) ← the Hamilton product p ⊗ q of scalar-first quaternions (w, x, y, z)."""
    pw, px, py, pz = p[0], p[1], p[2], p[3]
    qw, qx, qy, qz = q[0], q[1], q[2], q[3]
    out[0] = pw * qw - px * qx - py * qy - pz * qz
    out[1] = pw * qx + qw * px + py * qz - pz * qy
    out[2] = pw * qy + qw * py + pz * qx - px * qz
    out[3] = pw * qz + qw * pz + px * qy - py * qx


# ------------------------------------------------------------- loops over a batch axis
@jit
def _matrices_from_quats(Q, R):
    for k in range(Q.shape[0]):
        matrix_from_quat_wxyz_kernel(Q[k], R[k])


@jit
def _quats_from_matrices(A, Q):
    for k in range(A.shape[0]):
        quat_wxyz_from_matrix_kernel(A[k], Q[k])


@jit
def _exp_so3_rows(phi, E):
    for k in range(phi.shape[0]):
        exp_so3_kernel(phi[k, 0], phi[k, 1], phi[k, 2], E[k])


@jit
def _cross_rows(a, b, out):
    for k in range(a.shape[0]):
        out[k, 0], out[k, 1], out[k, 2] = cross_kernel(
            a[k, 0], a[k, 1], a[k, 2], b[k, 0], b[k, 1], b[k, 2]
        )


@jit
def _skew_rows(v, S):
    for k in range(v.shape[0]):
        skew_kernel(v[k], S[k])


@jit
def _quat_products(p, q, out):
    for k in range(p.shape[0]):
        quat_multiply_wxyz_kernel(p[k], q[k], out[k])


def _rows(arrays: tuple[ArrayLike, ...], width: int) -> tuple[tuple[int, ...], list[NDArray]]:
    """Broadcast arrays with last axis ``width``; return the common shape and C-contiguous
    (M, width) copies, complex if any input is complex, else float64."""
    arrs = [np.asarray(a) for a in arrays]
    dtype = complex if any(a.dtype.kind == "c" for a in arrs) else float
    shape = arrs[0].shape
    if any(a.shape != shape for a in arrs):
        shape = np.broadcast_shapes(*(a.shape for a in arrs))
        arrs = [np.broadcast_to(a, shape) for a in arrs]
    if shape[-1:] != (width,):
        raise KinematicsError(f"expected a last axis of length {width}, got shape {shape}")
    return shape, [np.ascontiguousarray(a, dtype=dtype).reshape(-1, width) for a in arrs]


# ------------------------------------------------------------------------ conventions
def _check_convention(convention: str) -> str:
    if convention not in CONVENTIONS:
        raise KinematicsError(
            f"unknown angle convention {convention!r}; expected one of {', '.join(CONVENTIONS)}"
        )
    return convention


def _as_angles(angles: ArrayLike) -> NDArray[np.float64]:
    a = np.asarray(angles, dtype=float)
    if a.shape[-1:] != (3,):
        raise KinematicsError(f"angles must have shape (3,) or (N, 3), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise KinematicsError(f"angles must be finite, got {a.tolist()}")
    return a


def matrix_from_angles(angles: ArrayLike, convention: str = "xyz") -> NDArray[np.float64]:
    """Rotation matrix (platform → base) from three angles in radians.

    Parameters
    ----------
    angles : array_like, shape (3,) or (N, 3)
        Angles in radians, ordered as the convention names them: (γ, ϑ, υ) for ``"xyz"``
        and ``"paper"``, (roll, pitch, yaw) for ``"zyx"``.
    convention : {"xyz", "paper", "zyx"}

    Returns
    -------
    ndarray, shape (3, 3) or (N, 3, 3)

    Examples
    --------
    >>> R = matrix_from_angles([0.0, 0.0, np.pi / 2])
    >>> np.round(R @ [1.0, 0.0, 0.0], 12)
    array([0., 1., 0.])
    """
    convention = _check_convention(convention)
    a = _as_angles(angles)
    if convention == "zyx":
        return Rotation.from_euler("ZYX", a[..., ::-1]).as_matrix()
    R = Rotation.from_euler("XYZ", a).as_matrix()
    if convention == "paper":
        R = np.swapaxes(R, -1, -2)
    return R


def _as_matrices(R: ArrayLike) -> NDArray[np.float64]:
    """R as a float array (..., 3, 3) with finite entries, else :class:`KinematicsError`
    (scipy would raise a bare ``LinAlgError: SVD did not converge`` on NaN)."""
    try:
        a = np.asarray(R, dtype=float)
    except (TypeError, ValueError) as exc:
        raise KinematicsError(f"rotation matrix must be numeric: {exc}") from exc
    if a.shape[-2:] != (3, 3):
        raise KinematicsError(f"rotation matrix must have shape (3, 3) or (N, 3, 3), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise KinematicsError("rotation matrix must be finite (it has NaN/inf entries)")
    return a


def angles_from_matrix(R: ArrayLike, convention: str = "xyz") -> NDArray[np.float64]:
    """Angles (radians) of a rotation matrix in a named convention.

    The inverse of :func:`matrix_from_angles` away from gimbal lock (middle angle ±π/2);
    conventions as in the module doc.

    Parameters
    ----------
    R : array_like, shape (3, 3) or (N, 3, 3)
        Rotation matrices, platform → base; finite.
    convention : {"xyz", "paper", "zyx"}

    Returns
    -------
    ndarray, shape (3,) or (N, 3)
        Angles in radians, ordered as the convention names them. At gimbal lock (the middle
        angle at ±π/2) one outer angle is set to zero (the last for "xyz" and "paper", the
        first, roll, for "zyx") and the other carries the rest, so the angles still give
        back ``R`` exactly.

    Raises
    ------
    KinematicsError
        Unknown convention, wrong shape or non-finite entries.
    """
    convention = _check_convention(convention)
    R = _as_matrices(R)
    if convention == "paper":
        R = np.swapaxes(R, -1, -2)
    rot = Rotation.from_matrix(R)
    with warnings.catch_warnings():
        # at gimbal lock (middle angle ±90°) only the sum or difference of the outer angles
        # is defined: scipy sets the third to zero and warns; the angles are still exact
        # for the rotation (documented above), so the warning is not passed on
        warnings.filterwarnings("ignore", message="Gimbal lock detected")
        if convention == "zyx":
            return rot.as_euler("ZYX")[..., ::-1]
        return rot.as_euler("XYZ")


def paper_matrix(gamma: float, theta: float, upsilon: float) -> NDArray[np.float64]:
    """The rotation matrix exactly as printed in [Y08] eq. (3) / [Y12] eq. (6).

    Written out entry by entry (c = cos, s = sin) so tests can hold it against the paper;
    equals ``matrix_from_angles((γ, ϑ, υ), "paper")``.
    """
    cg, sg = np.cos(gamma), np.sin(gamma)
    ct, st = np.cos(theta), np.sin(theta)
    cu, su = np.cos(upsilon), np.sin(upsilon)
    return np.array(
        [
            [cu * ct, cu * st * sg + su * cg, su * sg - cg * st * cu],
            [-su * ct, cu * cg - su * st * sg, su * st * cg + cu * sg],
            [st, -ct * sg, ct * cg],
        ]
    )


def angle_rate_matrix(angles: ArrayLike, convention: str = "xyz") -> NDArray[np.float64]:
    """E(a) (..., 3, 3) with ω = E(a)·ȧ, ω the angular velocity in the base frame
    (docs/model.md §1).

    Default: E = [[1, 0, sϑ], [0, cγ, −sγcϑ], [0, sγ, cγcϑ]];
    paper: E = −[[cϑcυ, sυ, 0], [−cϑsυ, cυ, 0], [sϑ, 0, 1]];
    zyx (roll, pitch, yaw): E = [[cy cp, −sy, 0], [sy cp, cy, 0], [−sp, 0, 1]].
    """
    convention = _check_convention(convention)
    a = _as_angles(angles)
    c, s = np.cos(a), np.sin(a)
    E = np.zeros(a.shape[:-1] + (3, 3))
    if convention == "xyz":
        cg, ct = c[..., 0], c[..., 1]
        sg, st = s[..., 0], s[..., 1]
        E[..., 0, 0] = 1.0
        E[..., 0, 2] = st
        E[..., 1, 1] = cg
        E[..., 1, 2] = -sg * ct
        E[..., 2, 1] = sg
        E[..., 2, 2] = cg * ct
    elif convention == "paper":
        ct, cu = c[..., 1], c[..., 2]
        st, su = s[..., 1], s[..., 2]
        E[..., 0, 0] = -ct * cu
        E[..., 0, 1] = -su
        E[..., 1, 0] = ct * su
        E[..., 1, 1] = -cu
        E[..., 2, 0] = -st
        E[..., 2, 2] = -1.0
    else:
        cp, cy = c[..., 1], c[..., 2]
        sp, sy = s[..., 1], s[..., 2]
        E[..., 0, 0] = cy * cp
        E[..., 0, 1] = -sy
        E[..., 1, 0] = sy * cp
        E[..., 1, 1] = cy
        E[..., 2, 0] = -sp
        E[..., 2, 2] = 1.0
    return E


# ------------------------------------------------------------- vectors and matrices
def skew(v: ArrayLike) -> NDArray:
    """[v]× (..., 3, 3), the cross-product matrix, for v of shape (..., 3).

    Complex v gives a complex result (complex-step differentiation,
    :mod:`hexadyn.dynamics.linearize`); any other input is converted to float64.
    """
    shape, (rows,) = _rows((v,), 3)
    S = np.empty((rows.shape[0], 3, 3), dtype=rows.dtype)
    _skew_rows(rows, S)
    return S.reshape(shape + (3,))


def _fill_skew(S: NDArray, v: NDArray) -> None:
    """Write [v]× into the (..., 3, 3) array or view S (off-diagonal entries only).

    For callers that fill a block of a larger (possibly strided) array in place; the
    entries are those of :func:`skew_kernel`.
    """
    S[..., 0, 1] = -v[..., 2]
    S[..., 0, 2] = v[..., 1]
    S[..., 1, 0] = v[..., 2]
    S[..., 1, 2] = -v[..., 0]
    S[..., 2, 0] = -v[..., 1]
    S[..., 2, 1] = v[..., 0]


def cross(a: ArrayLike, b: ArrayLike) -> NDArray:
    """a × b over the last axis (length 3), broadcasting the leading axes.

    Complex a or b gives a complex result (complex-step differentiation), else float64.
    """
    shape, (ra, rb) = _rows((a, b), 3)
    out = np.empty_like(ra)
    _cross_rows(ra, rb, out)
    return out.reshape(shape)


def exp_so3(phi: ArrayLike) -> NDArray[np.float64]:
    """exp([φ]×) for rotation vectors φ, shape (3,) or (N, 3), radians (Rodrigues).

    Returns the rotation matrices, shape (3, 3) or (N, 3, 3); non-finite φ raises
    :class:`KinematicsError` (instead of NaN matrices).
    """
    a = np.asarray(phi, dtype=float)
    if a.shape[-1:] != (3,):
        raise KinematicsError(f"rotation vector must have shape (3,) or (N, 3), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise KinematicsError(f"rotation vector must be finite, got {a.tolist()}")
    rows = np.ascontiguousarray(a).reshape(-1, 3)
    E = np.empty((rows.shape[0], 3, 3))
    _exp_so3_rows(rows, E)
    return E.reshape(a.shape + (3,))


# ------------------------------------------------------------------------ quaternions
def quat_multiply_wxyz(p: ArrayLike, q: ArrayLike) -> NDArray:
    """Hamilton product p ⊗ q of scalar-first quaternions (w, x, y, z), shape (..., 4)."""
    shape, (rp, rq) = _rows((p, q), 4)
    out = np.empty_like(rp)
    _quat_products(rp, rq, out)
    return out.reshape(shape)


def matrix_from_quat_wxyz(q: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrix from a scalar-first quaternion (w, x, y, z); q need not be unit.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Quaternions (w, x, y, z), normalised here; finite and non-zero.

    Returns
    -------
    ndarray, shape (3, 3) or (N, 3, 3)
        R(q/|q|), platform → base.

    Raises
    ------
    KinematicsError
        A non-finite or zero quaternion (which would otherwise give a NaN matrix silently).
    """
    q = np.asarray(q, dtype=float)
    n = np.sqrt(np.sum(q * q, axis=-1, keepdims=True))
    if not (np.all(np.isfinite(n)) and np.all(n > 0.0)):
        bad = ~(np.isfinite(n) & (n > 0.0))[..., 0]
        raise KinematicsError(
            f"quaternion (w, x, y, z) must be finite and non-zero, got "
            f"{np.atleast_2d(q)[np.atleast_1d(bad)][0].tolist()}"
        )
    rows = np.ascontiguousarray(q).reshape(-1, 4)
    R = np.empty((rows.shape[0], 3, 3))
    _matrices_from_quats(rows, R)
    return R.reshape(q.shape[:-1] + (3, 3))


def quat_wxyz_from_matrix(R: ArrayLike) -> NDArray[np.float64]:
    """Scalar-first unit quaternion (w ≥ 0) of a rotation matrix.

    R : array_like, shape (3, 3) or (N, 3, 3), finite (else :class:`KinematicsError`);
    returns shape (4,) or (N, 4), (w, x, y, z). A matrix that is not orthonormal to 1e-12
    is first replaced by the nearest rotation (polar factor U Vᵀ of its SVD), as scipy's
    ``Rotation.from_matrix`` does.
    """
    A = _as_matrices(R)
    rows = np.array(A.reshape(-1, 3, 3))
    G = rows @ np.swapaxes(rows, -1, -2)
    off = np.abs(G - np.eye(3)).max(axis=(-2, -1)) > 1e-12
    if off.any():
        U, _, Vt = np.linalg.svd(rows[off])
        rows[off] = U @ Vt
    Q = np.empty((rows.shape[0], 4))
    _quats_from_matrices(rows, Q)
    return Q.reshape(A.shape[:-2] + (4,))
