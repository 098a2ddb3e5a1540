"""Inverse kinematics and leg Jacobians of six-legged platforms on arrays
([Y08] eqs. 1–12 = [Y12] eqs. 1–10; docs/model.md §3).

The functional core: functions on arrays and leg-type objects, single poses or a leading
batch axis of poses, each a thin wrapper over the kernels of
:mod:`hexadyn.kinematics.ik_kernels`. :class:`hexadyn.Platform` wraps them as methods.

Twist convention: v = [ω, ṫ] with ω the platform angular velocity in the **base** frame
(dR/dt = [ω]× R); Ṡ_i = ω × q_i + ṫ ([Y08] eq. 9).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexadyn.errors import KinematicsError
from hexadyn.kinematics import ik_kernels as kk
from hexadyn.legs import LegSet, UPSLegs
from hexadyn.pose import Pose

_NO_AXES = np.zeros((6, 3))  # the PSS-only kernel arguments, for UPS legs
_NO_RODS = np.zeros(6)


@dataclass(frozen=True, eq=False)
class LegState:
    """Inverse-kinematics result for one pose (arrays (6, ...)) or a batch (N, 6, ...).

    Attributes
    ----------
    coordinates : (..., 6)  actuator coordinates (UPS: leg lengths L_i; PSS: slider Δl_i), m
    lengths : (..., 6)  leg lengths |S_i| (UPS) or rod lengths (PSS), m
    unit_vectors : (..., 6, 3)  s_i = S_i / L_i (UPS, [Y08] eq. 7) or rod unit vectors u_i (PSS)
    leg_vectors : (..., 6, 3)  S_i = q_i + t − b_i ([Y08] eq. 5), base-joint → platform-joint
    arms : (..., 6, 3)  q_i = R p_i ([Y08] eq. 4), base-frame vectors COM → platform joint
    platform_joints : (..., 6, 3)  t + q_i, base frame, m
    base_joints : (..., 6, 3)  b_i (UPS) or the slider hinges C_i (PSS), base frame, m
    gradients : (..., 6, 3)  a_i with ρ̇_i = a_i · Ṗ_i (UPS: s_i)
    reachable : (..., 6) bool
    """

    coordinates: NDArray[np.float64]
    lengths: NDArray[np.float64]
    unit_vectors: NDArray[np.float64]
    leg_vectors: NDArray[np.float64]
    arms: NDArray[np.float64]
    platform_joints: NDArray[np.float64]
    base_joints: NDArray[np.float64]
    gradients: NDArray[np.float64]
    reachable: NDArray[np.bool_]


def leg_arrays(legs: LegSet) -> tuple[int, NDArray[np.float64], NDArray[np.float64]]:
    """(kind, drive axes e (6, 3), rod lengths c (6,)) of a leg set, the kernel arguments."""
    if isinstance(legs, UPSLegs):
        return kk.UPS, _NO_AXES, _NO_RODS
    return kk.PSS, np.array(legs.axes), np.array(legs.rod_lengths)


def _points(a: NDArray) -> NDArray[np.float64]:
    """A writable C-ordered float64 copy of joint points (6, 3) (one kernel signature)."""
    return np.array(a, dtype=np.float64, order="C")


def _poses(position: NDArray, rotation: NDArray) -> tuple[tuple[int, ...], NDArray, NDArray]:
    """(batch shape, T (N, 3), R (N, 3, 3)) C-ordered float64 rows of single or batched poses."""
    t = np.asarray(position, dtype=np.float64)
    R = np.asarray(rotation, dtype=np.float64)
    if t.shape[-1:] != (3,) or R.shape != t.shape + (3,):
        raise KinematicsError(
            f"position (..., 3) and rotation (..., 3, 3) do not match: {t.shape}, {R.shape}"
        )
    shape = t.shape[:-1]
    # (read-only Pose arrays and writable ones compile as two numba signatures of the batch
    # kernel; copying to avoid that costs ~1 µs a call, measured: the compile is paid once)
    return shape, np.ascontiguousarray(t).reshape(-1, 3), np.ascontiguousarray(R).reshape(-1, 3, 3)


def leg_state(
    legs: LegSet,
    base_points: NDArray[np.float64],
    platform_points: NDArray[np.float64],
    position: NDArray[np.float64],
    rotation: NDArray[np.float64],
) -> LegState:
    """Inverse kinematics on arrays: q_i = R p_i, P_i = t + q_i, then the leg equations
    (UPS: S_i = P_i − b_i, L_i = |S_i|, s_i = S_i / L_i, [Y08] eqs. 4–7).

    Parameters
    ----------
    legs : UPSLegs or PSSLegs
    base_points, platform_points : (6, 3), m
    position : (3,) or (N, 3), m
    rotation : (3, 3) or (N, 3, 3)
    """
    shape, T, R = _poses(position, rotation)
    kind, e, c = leg_arrays(legs)
    b = _points(base_points)
    n = T.shape[0]
    q, P, S, unit = (np.empty((n, 6, 3)) for _ in range(4))
    coords = np.empty((n, 6))
    ok = np.empty((n, 6), dtype=np.bool_)
    ups = kind == kk.UPS
    grad = unit if ups else np.empty((n, 6, 3))  # UPS: a_i = s_i
    base = np.empty((1, 6, 3)) if ups else np.empty((n, 6, 3))  # UPS: b_i, not written
    kk.leg_state_batch(
        kind, b, _points(platform_points), e, c, T, R, q, P, base, S, coords, unit, grad, ok
    )
    s3, s1 = shape + (6, 3), shape + (6,)
    coords = coords.reshape(s1)
    if ups:
        base, lengths = np.broadcast_to(b, s3), coords
    else:
        base, lengths = base.reshape(s3), np.broadcast_to(c, s1)
    unit = unit.reshape(s3)
    return LegState(
        coords,
        lengths,
        unit,
        S.reshape(s3),
        q.reshape(s3),
        P.reshape(s3),
        base,
        unit if ups else grad.reshape(s3),
        ok.reshape(s1),
    )


def jacobian_rows(state: LegState) -> NDArray[np.float64]:
    """Actuator Jacobian, rows [(q_i × a_i)ᵀ, a_iᵀ] so that ρ̇ = K [ω; ṫ].

    For UPS legs this is K^L of [Y08] eq. (11) / [Y12] eq. (9): K^L_i = [(q_i × s_i)ᵀ, s_iᵀ].
    Returns (..., 6, 6).
    """
    shape = state.arms.shape[:-2]
    q = np.ascontiguousarray(state.arms, dtype=np.float64).reshape(-1, 6, 3)
    a = np.ascontiguousarray(state.gradients, dtype=np.float64).reshape(-1, 6, 3)
    K = np.empty((q.shape[0], 6, 6))
    kk.jacobian_batch(q, a, K)
    return K.reshape(shape + (6, 6))


def angular_jacobian(state: LegState) -> NDArray[np.float64]:
    """Leg angular-velocity Jacobian K^θ (..., 6, 3, 6), θ̇_i = K^θ_i [ω; ṫ].

    K^θ_i = (1/L_i) [(s_i·q_i) E − q_i s_iᵀ, [s_i]×] ([Y08] eq. 12, [Y12] eq. 10),
    i.e. θ̇_i = s_i × Ṡ_i / L_i, the leg's angular velocity perpendicular to its axis.
    """
    shape = state.arms.shape[:-2]
    q = np.ascontiguousarray(state.arms, dtype=np.float64).reshape(-1, 6, 3)
    s = np.ascontiguousarray(state.unit_vectors, dtype=np.float64).reshape(-1, 6, 3)
    L = np.ascontiguousarray(state.lengths, dtype=np.float64).reshape(-1, 6)
    Kt = np.empty((q.shape[0], 6, 3, 6))
    kk.angular_jacobian_batch(q, s, L, Kt)
    return Kt.reshape(shape + (6, 3, 6))


def coordinates_and_jacobian(
    legs: LegSet,
    base_points: NDArray[np.float64],
    platform_points: NDArray[np.float64],
    position: NDArray[np.float64],
    rotation: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
    """Actuator coordinates (..., 6) (m), the Jacobian K (..., 6, 6) of :func:`jacobian_rows`
    and the reach mask (..., 6) of single or batched poses, in one kernel call (the lean
    path: no other leg state is kept)."""
    shape, T, R = _poses(position, rotation)
    kind, e, c = leg_arrays(legs)
    n = T.shape[0]
    coords, K = np.empty((n, 6)), np.empty((n, 6, 6))
    ok = np.empty((n, 6), dtype=np.bool_)
    kk.coordinates_jacobian_batch(
        kind, _points(base_points), _points(platform_points), e, c, T, R, coords, K, ok
    )
    return coords.reshape(shape + (6,)), K.reshape(shape + (6, 6)), ok.reshape(shape + (6,))


def inverse_kinematics_batch(platform, poses: Pose) -> tuple[NDArray[np.float64], NDArray]:
    """Actuator coordinates (N, 6) (UPS legs: the leg lengths L, m) and Jacobians K^L
    (N, 6, 6) of N poses of a platform (anything with ``legs``, ``base_points`` and
    ``platform_points``), in one compiled loop; no stroke checks.

    The same numbers as ``platform.inverse_kinematics(poses).coordinates`` and
    ``platform.jacobian(poses)`` ([Y08] eqs. 4–7, 11).

    Raises
    ------
    KinematicsError
        ``poses`` is not a Pose, or some leg cannot reach its joint (names the pose).
    """
    if not isinstance(poses, Pose):
        raise KinematicsError(f"expected a hexadyn.Pose, got {type(poses).__name__}")
    T = np.atleast_2d(poses.position)
    R = poses.rotation.reshape(-1, 3, 3)
    coords, K, ok = coordinates_and_jacobian(
        platform.legs, platform.base_points, platform.platform_points, T, R
    )
    if not np.all(ok):
        k, i = (int(x) for x in np.argwhere(~ok)[0])
        if isinstance(platform.legs, UPSLegs):
            raise KinematicsError(f"pose {k} of the batch: a leg has zero length")
        raise KinematicsError(f"pose {k} of the batch: leg {i + 1} cannot reach its joint")
    return coords, K
