"""Workspace and singularity measures on arrays: the condition of the actuator Jacobian,
the joint angles of the legs and the limits mask ([Y08] eq. 11; docs/model.md §3).

:class:`hexadyn.Platform` wraps them (``singularity``, ``is_near_singular``,
``in_workspace``, ``violations``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

#: default condition-number threshold of K^L above which a pose is reported near-singular
SINGULAR_CONDITION = 1e6
#: a leg coordinate this close (m) to an inclusive stroke limit counts as on it: evaluating
#: a 0.35 m leg length rounds to ~1e-16 m, so the lengths of a pose found by forward
#: kinematics at a limit may lie an ulp outside it, and a run started exactly at a limit must
#: not report the round-off of its first step as the leg leaving its stroke. Used by
#: :func:`outside_stroke` (``Platform.in_workspace``, ``violations``, ``check_pose``, strict
#: IK, the start check of ``simulate``) and by the stroke events of the simulation.
STROKE_ROUNDOFF = 1e-14


def outside_stroke(
    coordinates: NDArray[np.float64], stroke: NDArray[np.float64]
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """(below, above) masks (..., 6): coordinates (m) more than :data:`STROKE_ROUNDOFF` below
    the minimum or above the maximum of their inclusive stroke (6, 2), m."""
    c = np.asarray(coordinates, dtype=float)
    return c < stroke[:, 0] - STROKE_ROUNDOFF, c > stroke[:, 1] + STROKE_ROUNDOFF


def singularity_measures(K: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
    """(condition number, smallest singular value) of Jacobians K (..., 6, 6).

    The condition number is σ_max/σ_min, ∞ where σ_min = 0.
    """
    sv = np.linalg.svd(K, compute_uv=False)
    smin = sv[..., -1]
    with np.errstate(divide="ignore"):
        cond = np.where(smin > 0, sv[..., 0] / np.where(smin > 0, smin, 1.0), np.inf)
    return cond, smin


def joint_angles(
    unit_vectors: NDArray[np.float64],
    rotation: NDArray[np.float64],
    base_axes: NDArray[np.float64],
    platform_axes: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Angles (rad) of the legs to their joint axes, (base (..., 6), platform (..., 6)).

    Parameters
    ----------
    unit_vectors : (..., 6, 3)  leg/rod unit vectors, base frame
    rotation : (3, 3) or (N, 3, 3)  platform → base
    base_axes : (6, 3)  base joint axes, base frame (unit)
    platform_axes : (6, 3)  platform joint axes, platform frame (unit)
    """
    u = unit_vectors
    cb = np.einsum("...ki,ki->...k", u, base_axes)
    npw = platform_axes @ np.swapaxes(rotation, -1, -2)
    cp = np.einsum("...ki,...ki->...k", u, npw)
    return np.arccos(np.clip(cb, -1, 1)), np.arccos(np.clip(cp, -1, 1))


def within_limits(
    coordinates: NDArray[np.float64],
    reachable: NDArray[np.bool_],
    stroke: NDArray[np.float64] | None,
    angles: tuple[NDArray, NDArray] | None = None,
    joint_limits: NDArray[np.float64] | None = None,
) -> NDArray[np.bool_]:
    """Mask (...) of poses where every leg reaches its joint, every coordinate (..., 6) lies
    in its stroke (6, 2) (m, inclusive up to :data:`STROKE_ROUNDOFF`; None: no limits) and,
    if given, the joint angles of :func:`joint_angles` are within ``joint_limits`` (base,
    platform), rad."""
    ok = np.all(reachable, axis=-1)
    c = np.where(reachable, coordinates, 0.0)
    if stroke is not None:
        below, above = outside_stroke(c, stroke)
        ok &= ~np.any(below | above, axis=-1)
    if joint_limits is not None and angles is not None:
        ok &= np.all(angles[0] <= joint_limits[0], axis=-1)
        ok &= np.all(angles[1] <= joint_limits[1], axis=-1)
    return ok
