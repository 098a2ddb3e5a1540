"""Rotation conventions, thin over :class:`scipy.spatial.transform.Rotation`.

Three named angle conventions (spec yildiz-model.md §0–§1, errata "Angle conventions"):

``"xyz"`` (default)
    Intrinsic x-y'-z'' Cardan angles (γ, ϑ, υ): R = Rx(γ)·Ry(ϑ)·Rz(υ), platform → base.
    This is ``Rotation.from_euler("XYZ", (γ, ϑ, υ))``. Not the aerospace roll–pitch–yaw.
``"paper"``
    The matrix printed in seed eq. (3) of [Y08] / eq. (6) of [Y12]:
    R_paper(γ, ϑ, υ) = (Rx(γ)·Ry(ϑ)·Rz(υ))ᵀ. Use it to compare with the papers' angles.
``"zyx"``
    Aerospace (roll, pitch, yaw): R = Rz(yaw)·Ry(pitch)·Rx(roll), the convention of the
    outside kinematics test vectors (LinuxCNC genhexkins and others).

Quaternions crossing the API are **scalar-last** (x, y, z, w), as scipy's ``as_quat()``,
unless a function says otherwise.

All functions accept a leading batch axis: angles (..., 3) → matrices (..., 3, 3).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from hexadyn.errors import KinematicsError

CONVENTIONS = ("xyz", "paper", "zyx")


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
    conventions as in the module doc (spec yildiz-model.md §0–§1).

    Parameters
    ----------
    R : array_like, shape (3, 3) or (N, 3, 3)
        Rotation matrices, platform → base; finite.
    convention : {"xyz", "paper", "zyx"}

    Returns
    -------
    ndarray, shape (3,) or (N, 3)
        Angles in radians, ordered as the convention names them.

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
    """E(a) with ω = E(a)·ȧ, ω the angular velocity in the base frame (spec §0.3).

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


def skew(v: ArrayLike) -> NDArray[np.float64]:
    """[v]×, the cross-product matrix, for v of shape (..., 3).

    Complex v gives a complex result (complex-step differentiation,
    :mod:`hexadyn.dynamics.linearize`); any other input is converted to float64.
    """
    v = np.asarray(v)
    v = np.asarray(v, dtype=complex if v.dtype.kind == "c" else float)
    S = np.zeros(v.shape[:-1] + (3, 3), dtype=v.dtype)
    _fill_skew(S, v)
    return S


def _fill_skew(S: NDArray, v: NDArray) -> None:
    """Write [v]× into the (..., 3, 3) array or view S (off-diagonal entries only)."""
    S[..., 0, 1] = -v[..., 2]
    S[..., 0, 2] = v[..., 1]
    S[..., 1, 0] = v[..., 2]
    S[..., 1, 2] = -v[..., 0]
    S[..., 2, 0] = -v[..., 1]
    S[..., 2, 1] = v[..., 0]


def cross(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """a × b over the last axis, broadcasting; faster than :func:`numpy.cross` on small arrays.

    Complex a or b gives a complex result (complex-step differentiation), else float64.
    """
    cplx = a.dtype.kind == "c" or b.dtype.kind == "c"
    out = np.empty(np.broadcast_shapes(a.shape, b.shape), dtype=complex if cplx else float)
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def exp_so3(phi: ArrayLike) -> NDArray[np.float64]:
    """exp([φ]×) for rotation vectors φ, shape (3,) or (N, 3), radians (Rodrigues).

    Returns the rotation matrices, shape (3, 3) or (N, 3, 3); non-finite φ raises
    :class:`KinematicsError` (scipy would return NaN matrices silently).
    """
    a = np.asarray(phi, dtype=float)
    if a.shape[-1:] != (3,):
        raise KinematicsError(f"rotation vector must have shape (3,) or (N, 3), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise KinematicsError(f"rotation vector must be finite, got {a.tolist()}")
    return Rotation.from_rotvec(a).as_matrix()


def quat_multiply_wxyz(p: NDArray[np.float64], q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Hamilton product p ⊗ q of scalar-first quaternions (w, x, y, z)."""
    pw, pv = p[..., 0], p[..., 1:]
    qw, qv = q[..., 0], q[..., 1:]
    out = np.empty(np.broadcast_shapes(p.shape, q.shape))
    out[..., 0] = pw * qw - np.sum(pv * qv, axis=-1)
    out[..., 1:] = pw[..., None] * qv + qw[..., None] * pv + cross(pv, qv)
    return out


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
    w, x, y, z = np.moveaxis(q / n, -1, 0)
    R = np.empty(q.shape[:-1] + (3, 3))
    R[..., 0, 0] = 1 - 2 * (y * y + z * z)
    R[..., 0, 1] = 2 * (x * y - w * z)
    R[..., 0, 2] = 2 * (x * z + w * y)
    R[..., 1, 0] = 2 * (x * y + w * z)
    R[..., 1, 1] = 1 - 2 * (x * x + z * z)
    R[..., 1, 2] = 2 * (y * z - w * x)
    R[..., 2, 0] = 2 * (x * z - w * y)
    R[..., 2, 1] = 2 * (y * z + w * x)
    R[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def quat_wxyz_from_matrix(R: ArrayLike) -> NDArray[np.float64]:
    """Scalar-first unit quaternion (w ≥ 0) of a rotation matrix.

    R : array_like, shape (3, 3) or (N, 3, 3), finite (else :class:`KinematicsError`);
    returns shape (4,) or (N, 4), (w, x, y, z).
    """
    xyzw = Rotation.from_matrix(_as_matrices(R)).as_quat()
    wxyz = np.concatenate([xyzw[..., 3:], xyzw[..., :3]], axis=-1)
    sign = np.where(wxyz[..., :1] < 0, -1.0, 1.0)
    return wxyz * sign
