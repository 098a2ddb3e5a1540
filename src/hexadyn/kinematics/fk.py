"""Forward kinematics: damped Newton–Raphson on SE(3) and a branch-keeping continuation
([Y08] eq. 11 as the Newton matrix; docs/model.md §3).

:func:`newton_fk` runs the compiled kernel
:func:`hexadyn.kinematics.fk_kernels.newton_fk_kernel` for both leg types;
:func:`continuation_fk` walks to the target in steps without crossing a type-II
singularity. :meth:`hexadyn.Platform.forward_kinematics` wraps them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexadyn.errors import KinematicsError, SingularityError
from hexadyn.kinematics import fk_kernels as fkk
from hexadyn.kinematics.ik import coordinates_and_jacobian, leg_arrays
from hexadyn.legs import LegSet
from hexadyn.pose import Pose


@dataclass(frozen=True)
class FKInfo:
    """How well a forward-kinematics solution is determined (single pose: floats; a batch
    of N: arrays (N,)).

    Attributes
    ----------
    condition : cond(K^L) = σ_max/σ_min at the solution (∞ where exactly singular)
    smallest_singular_value : σ_min of K^L at the solution (mixed units: m and m/rad)
    iterations : Newton iterations (the polishing step not counted)
    residual : |ρ(pose) − target|₂ at the stop, m
    near_singular : condition above the bound the solve was asked to respect
    bound : that bound
    """

    condition: float | NDArray[np.float64]
    smallest_singular_value: float | NDArray[np.float64]
    iterations: int | NDArray[np.int64]
    residual: float | NDArray[np.float64]
    near_singular: bool | NDArray[np.bool_]
    bound: float


#: the FKInfo fields that become arrays (N,) for a batch
FK_INFO_ARRAYS = ("condition", "smallest_singular_value", "iterations", "residual", "near_singular")


def solution_info(
    legs: LegSet,
    base_points: NDArray[np.float64],
    platform_points: NDArray[np.float64],
    pose: Pose,
    iterations: int,
    residual: float,
    bound: float,
) -> FKInfo:
    """The :class:`FKInfo` of a single solved pose: the singular values of K^L there against
    ``bound``, in one compiled call (:func:`~hexadyn.kinematics.fk_kernels.
    solution_singular_values`: ~3 µs, against ~50 µs for IK + numpy's SVD from Python)."""
    kind, e, c = leg_arrays(legs)
    smax, smin = fkk.solution_singular_values(
        kind, base_points, platform_points, e, c, pose.position, pose.rotation
    )
    cond = smax / smin if smin > 0.0 else math.inf
    return FKInfo(cond, smin, int(iterations), float(residual), not cond <= bound, float(bound))


def singular_solution_error(info: FKInfo) -> SingularityError:
    """The error of a solution too near a singularity (names cond(K^L) and the bound)."""
    return SingularityError(
        f"forward kinematics: the solution is near-singular, cond(K^L) = "
        f"{info.condition:.3e} > {info.bound:.1e} (smallest singular value "
        f"{info.smallest_singular_value:.3e}); its error may reach cond(K^L)·1e-16 and, "
        f"near an exact singularity, 1e-6 (m, rad). Pass max_condition to accept it, or "
        f"return_info=True to get the pose with the flag"
    )


def _fk_failure(code: int, it: int, residual: float, tol: float, max_iter: int) -> Exception:
    """The error of a failed FK solve, from the kernel's status code."""
    if code == fkk.FK_UNREACHABLE_GUESS:
        return KinematicsError(
            "forward kinematics: the initial guess is not reachable by every leg"
        )
    if code == fkk.FK_SINGULAR:
        return SingularityError(
            f"forward kinematics hit a singular leg Jacobian after {it} iterations "
            f"(residual {residual:.3e} m)"
        )
    if code == fkk.FK_LINE_SEARCH:
        return KinematicsError(
            f"forward kinematics did not converge: residual {residual:.3e} m after "
            f"{it} iterations (line search failed; the lengths may be unreachable)"
        )
    return KinematicsError(
        f"forward kinematics did not converge: residual {residual:.3e} m > {tol:.1e} m "
        f"after {max_iter} iterations"
    )


def _f64(a) -> NDArray[np.float64]:
    """A fresh writable C-ordered float64 copy (the kernel's one signature)."""
    return np.array(a, dtype=np.float64, order="C")


def newton_fk(
    legs: LegSet,
    base_points: NDArray[np.float64],
    platform_points: NDArray[np.float64],
    target: NDArray[np.float64],
    guess: Pose,
    *,
    tol: float = 1e-12,
    max_iter: int = 50,
    polish: bool = True,
) -> tuple[Pose, int, float]:
    """Damped Newton–Raphson for the pose with actuator coordinates ``target`` (6,), m.

    Update on SE(3): R ← exp([δφ]×) R, t ← t + δt with K [δφ; δt] = −(ρ(pose) − target)
    ([Y08] eq. 11 as the Newton matrix). The step is halved while it makes a leg unreachable
    or does not reduce |ρ − target|₂ (below 1e-9 m the full step is taken). Stops at
    |ρ − target|₂ < ``tol`` (m), which bounds every leg's error. Then, with ``polish``
    (default), one more full Newton step is taken and kept only if it lowers the residual
    (one Jacobian, one solve, one IK): the stop leaves a pose error up to about cond(K)·tol,
    the polished pose is at round-off, about cond(K)·ε (≈ 1e-16 on the presets instead of
    ≈ 1e-12 at tol = 1e-12). That holds while cond(K) ≲ 1e6: at and near an exact
    singularity the residual is quadratic in the pose error, which stays about √tol-sized
    (≈ 1e-6 rad, 5e-8 m on yildiz2012 at tol = 1e-12) with cond(K) ≈ 1e7 at the returned
    pose (:func:`solution_info` reports it). The polish is not counted in the iterations,
    and ``tol`` keeps its meaning (the stop test; the returned residual is below it).

    Runs the compiled kernel :func:`hexadyn.kinematics.fk_kernels.newton_fk_kernel`
    (UPS and PSS legs; ≈ 3 µs per solve in the kernel).

    Parameters
    ----------
    legs : UPSLegs or PSSLegs
    base_points, platform_points : (6, 3), m
    target : (6,)  actuator coordinates, m
    guess : Pose  single starting pose

    Returns
    -------
    pose, iterations, residual |ρ − target|₂ (m)

    Raises
    ------
    KinematicsError
        No convergence in ``max_iter`` iterations (the message gives residual and count),
        a line search that cannot reduce the residual, or a guess some leg cannot reach.
    SingularityError
        An exactly singular Jacobian on the way.
    """
    kind, e, c = leg_arrays(legs)
    code, it, res, t, R = fkk.newton_fk_kernel(
        kind,
        _f64(base_points),
        _f64(platform_points),
        e,
        c,
        _f64(target),
        _f64(guess.position),
        _f64(guess.rotation),
        float(tol),
        int(max_iter),
        bool(polish),
    )
    if code != fkk.FK_OK:
        raise _fk_failure(code, it, res, tol, max_iter)
    return Pose._trusted(t, R), it, res


def _det_sign(legs: LegSet, b: NDArray, p: NDArray, pose: Pose) -> float:
    """sign det K at a pose (the assembly branch)."""
    _, K, _ = coordinates_and_jacobian(legs, b, p, pose.position, pose.rotation)
    return float(np.sign(np.linalg.det(K)))


def continuation_fk(
    legs: LegSet,
    base_points: NDArray[np.float64],
    platform_points: NDArray[np.float64],
    target: NDArray[np.float64],
    start: Pose,
    *,
    tol: float = 1e-12,
    max_iter: int = 50,
    polish: bool = True,
) -> tuple[Pose, int, float]:
    """Forward kinematics by continuation from ``start`` that never changes assembly branch.

    The coordinates are moved from ρ(start) to ``target`` in N = 1, 4, 16, 64, 256 equal
    steps, each solved by :func:`newton_fk` from the previous pose; a step that changes the
    sign of det K (a type-II singularity crossed, i.e. a jump to another assembly mode)
    rejects that N and tries a finer one. ``tol``, ``max_iter`` and ``polish`` go to
    :func:`newton_fk`. Returns (pose, total iterations, last residual (m)).
    """
    rho0, K0, _ = coordinates_and_jacobian(
        legs, base_points, platform_points, start.position, start.rotation
    )
    sign0 = np.sign(np.linalg.det(K0))
    total = 0
    last = "no attempt"
    for n in (1, 4, 16, 64, 256):
        pose = start
        ok = True
        for k in range(1, n + 1):
            rho_k = rho0 + (k / n) * (target - rho0)
            try:
                pose, it, res = newton_fk(
                    legs,
                    base_points,
                    platform_points,
                    rho_k,
                    pose,
                    tol=tol,
                    max_iter=max_iter,
                    polish=polish,
                )
            except KinematicsError as exc:
                ok, last = False, str(exc)
                break
            total += it
            if _det_sign(legs, base_points, platform_points, pose) != sign0:
                ok, last = False, f"det K changed sign at step {k}/{n} (branch jump)"
                break
        if ok:
            return pose, total, res
    raise KinematicsError(
        f"forward kinematics by continuation failed to stay on the start branch ({last})"
    )
