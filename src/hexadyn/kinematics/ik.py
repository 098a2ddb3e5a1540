"""Kinematics of six-legged platforms: inverse kinematics, leg Jacobians, forward kinematics,
workspace and singularity checks (seed [Y08] eqs. 1–12 = [Y12] eqs. 1–10; spec §2).

This is the functional core: functions on arrays and leg-type objects, vectorised over a
leading batch axis of poses. :class:`hexadyn.Platform` wraps them as methods.

Twist convention: v = [ω, ṫ] with ω the platform angular velocity in the **base** frame
(dR/dt = [ω]× R); Ṡ_i = ω × q_i + ṫ ([Y08] eq. 9).
"""

from __future__ import annotations

from dataclasses import dataclass
from math import cos, isfinite, sin, sqrt

import numpy as np
from numpy.typing import NDArray
from scipy.linalg.lapack import dgesv as _dgesv

from hexadyn.errors import KinematicsError, SingularityError
from hexadyn.legs import LegSet, UPSLegs
from hexadyn.pose import Pose
from hexadyn.rotations import cross

#: default condition-number threshold of K^L above which a pose is reported near-singular
SINGULAR_CONDITION = 1e6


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


def leg_state(
    legs: LegSet,
    base_points: NDArray[np.float64],
    platform_points: NDArray[np.float64],
    position: NDArray[np.float64],
    rotation: NDArray[np.float64],
) -> LegState:
    """Inverse kinematics on arrays: q_i = R p_i, S_i = q_i + t − b_i, L_i = |S_i|, s_i = S_i/L_i.

    Parameters
    ----------
    legs : UPSLegs or PSSLegs
    base_points, platform_points : (6, 3), m
    position : (3,) or (N, 3), m
    rotation : (3, 3) or (N, 3, 3)
    """
    q = platform_points @ np.swapaxes(rotation, -1, -2)  # (..., 6, 3): R p_i
    P = q + position[..., None, :]
    coords, grad, u, ok = legs.actuator(base_points, P)
    if isinstance(legs, UPSLegs):
        base = np.broadcast_to(base_points, P.shape)
        lengths = coords
    else:
        base = base_points + coords[..., None] * legs.axes
        lengths = np.broadcast_to(legs.rod_lengths, coords.shape)
    return LegState(coords, lengths, u, P - base, q, P, base, grad, ok)


def jacobian_rows(state: LegState) -> NDArray[np.float64]:
    """Actuator Jacobian, rows [(q_i × a_i)ᵀ, a_iᵀ] so that ρ̇ = K [ω; ṫ].

    For UPS legs this is K^L of [Y08] eq. (11) / [Y12] eq. (9): K^L_i = [(q_i × s_i)ᵀ, s_iᵀ].
    Returns (..., 6, 6).
    """
    a = state.gradients
    return np.concatenate([cross(state.arms, a), a], axis=-1)


def angular_jacobian(state: LegState) -> NDArray[np.float64]:
    """Leg angular-velocity Jacobian K^θ (..., 6, 3, 6), θ̇_i = K^θ_i [ω; ṫ].

    K^θ_i = (1/L_i) [(s_i·q_i) E − q_i s_iᵀ, [s_i]×] ([Y08] eq. 12, [Y12] eq. 10; spec §2.1),
    i.e. θ̇_i = s_i × Ṡ_i / L_i, the leg's angular velocity perpendicular to its axis.
    """
    s, q, L = state.unit_vectors, state.arms, state.lengths
    sq = np.einsum("...i,...i->...", s, q)
    K = np.zeros(s.shape[:-1] + (3, 6))
    K[..., :, :3] = sq[..., None, None] * np.eye(3) - q[..., :, None] * s[..., None, :]
    K[..., 0, 4] = -s[..., 2]
    K[..., 0, 5] = s[..., 1]
    K[..., 1, 3] = s[..., 2]
    K[..., 1, 5] = -s[..., 0]
    K[..., 2, 3] = -s[..., 1]
    K[..., 2, 4] = s[..., 0]
    return K / L[..., None, None]


def singularity_measures(K: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
    """(condition number, smallest singular value) of Jacobians (..., 6, 6)."""
    sv = np.linalg.svd(K, compute_uv=False)
    smin = sv[..., -1]
    with np.errstate(divide="ignore"):
        cond = np.where(smin > 0, sv[..., 0] / np.where(smin > 0, smin, 1.0), np.inf)
    return cond, smin


# ---------------------------------------------------------------- lean single-pose path
# One pose of extensible (UPS) legs, arrays (6, 3): the same formulas as leg_state /
# jacobian_rows without the batch machinery, for the per-call cost of FK and one Jacobian.
_CA = np.array([1, 2, 0, 2, 0, 1])  # (q × s)_k = q_a s_b − q_b s_a, (a, b) cyclic after k
_CB = np.array([2, 0, 1, 1, 2, 0])


def ups_single(
    base_points: NDArray[np.float64],
    platform_points: NDArray[np.float64],
    position: NDArray[np.float64],
    rotation: NDArray[np.float64],
) -> tuple[NDArray, NDArray, NDArray]:
    """Single-pose UPS inverse kinematics ([Y08] eqs. 4–6).

    Returns q (6, 3) = R p_i, S (6, 3) = q_i + t − b_i and L (6,) = |S_i| (m).
    The caller checks L > 0 before forming s_i = S_i / L_i.
    """
    q = np.dot(platform_points, rotation.T)
    S = q + (position - base_points)
    return q, S, np.sqrt(np.add.reduce(S * S, axis=1))


def ups_jacobian_single(
    q: NDArray[np.float64], S: NDArray[np.float64], L: NDArray[np.float64]
) -> NDArray[np.float64]:
    """K^L (6, 6) = rows [(q_i × s_i)ᵀ, s_iᵀ], s_i = S_i / L_i ([Y08] eqs. 7, 11); L > 0."""
    s = S / L[:, None]
    C = q.take(_CA, axis=1) * s.take(_CB, axis=1)  # (6, 6): [q_y s_z, q_z s_x, q_x s_y, ...]
    K = np.empty((6, 6))
    np.subtract(C[:, :3], C[:, 3:], out=K[:, :3])  # q × s
    K[:, 3:] = s
    return K


def ups_angular_jacobian_single(
    q: NDArray[np.float64], S: NDArray[np.float64], L: NDArray[np.float64]
) -> NDArray[np.float64]:
    """K^θ (6, 3, 6) = (1/L_i)[(s_i·q_i)E − q_i s_iᵀ, [s_i]×] ([Y08] eq. 12) from
    ups_single's q, S, L (L > 0); the single-pose twin of :func:`angular_jacobian`."""
    s = S / L[:, None]
    K = np.zeros((6, 3, 6))
    K[:, :, :3] = q[:, :, None] * s[:, None, :]
    np.negative(K[:, :, :3], out=K[:, :, :3])
    K[:, _I3, _I3] += np.add.reduce(s * q, axis=1)[:, None]
    sx, sy, sz = s.T
    K[:, 0, 4], K[:, 0, 5] = -sz, sy
    K[:, 1, 3], K[:, 1, 5] = sz, -sx
    K[:, 2, 3], K[:, 2, 4] = -sy, sx
    K /= L[:, None, None]
    return K


_I3 = np.arange(3)


def _rodrigues(phi: NDArray[np.float64], scale: float = 1.0) -> NDArray[np.float64]:
    """exp([cφ]×) = E + a[cφ]× + b(c²φφᵀ − θ²E), θ = |cφ|, a = sin θ/θ, b = (1 − cos θ)/θ²,
    for a rotation vector φ (3,) scaled by c = ``scale``."""
    x, y, z = phi.tolist()
    x, y, z = scale * x, scale * y, scale * z
    th2 = x * x + y * y + z * z
    if th2 < 1e-8:  # Taylor series; the next terms are below 1e-18
        a, b = 1.0 - th2 / 6.0, 0.5 - th2 / 24.0
    else:
        th = sqrt(th2)
        a, b = sin(th) / th, (1.0 - cos(th)) / th2
    bxy, bxz, byz = b * x * y, b * x * z, b * y * z
    return np.array(
        (
            1.0 - b * (y * y + z * z), bxy - a * z, bxz + a * y,
            bxy + a * z, 1.0 - b * (x * x + z * z), byz - a * x,
            bxz - a * y, byz + a * x, 1.0 - b * (x * x + y * y),
        )
    ).reshape(3, 3)  # fmt: skip


def _reorthonormalise(R: NDArray[np.float64]) -> NDArray[np.float64]:
    """One Newton step of the polar decomposition, R ← (3R − R RᵀR)/2: for R orthonormal to
    ε it returns R orthonormal to O(ε²) (R here is a product of exact rotations)."""
    return 1.5 * R - 0.5 * (R @ (R.T @ R))


def _evaluator(legs: LegSet, base_points: NDArray, platform_points: NDArray):
    """f(t, R) -> (coordinates (6,), Jacobian thunk) or None where a leg cannot reach."""
    if isinstance(legs, UPSLegs):

        def f(t, R):
            q, S, L = ups_single(base_points, platform_points, t, R)
            if not L.min() > 0.0:
                return None
            return L, lambda: ups_jacobian_single(q, S, L)

    else:

        def f(t, R):
            st = leg_state(legs, base_points, platform_points, t, R)
            if not np.all(st.reachable):
                return None
            return st.coordinates, lambda: jacobian_rows(st)

    return f


# status codes of the FK solvers (shared with the compiled kernel hexadyn.kinematics.fk_kernels)
_FK_OK, _FK_UNREACHABLE_GUESS, _FK_SINGULAR, _FK_LINE_SEARCH, _FK_MAX_ITER = range(5)

_FK_KERNEL = (
    None  # hexadyn.kinematics.fk_kernels.ups_newton_fk once loaded; False where it cannot load
)


def _fk_failure(code: int, it: int, residual: float, tol: float, max_iter: int) -> Exception:
    """The error of a failed FK solve (one text for the numpy and the compiled path)."""
    if code == _FK_UNREACHABLE_GUESS:
        return KinematicsError(
            "forward kinematics: the initial guess is not reachable by every leg"
        )
    if code == _FK_SINGULAR:
        return SingularityError(
            f"forward kinematics hit a singular leg Jacobian after {it} iterations "
            f"(residual {residual:.3e} m)"
        )
    if code == _FK_LINE_SEARCH:
        return KinematicsError(
            f"forward kinematics did not converge: residual {residual:.3e} m after "
            f"{it} iterations (line search failed; the lengths may be unreachable)"
        )
    return KinematicsError(
        f"forward kinematics did not converge: residual {residual:.3e} m > {tol:.1e} m "
        f"after {max_iter} iterations"
    )


def _compiled_fk(legs: LegSet, backend: str):
    """The compiled UPS FK kernel for ``backend`` ("auto", "numba", "numpy"), or None for
    the numpy path. Imports numba and :mod:`hexadyn.kinematics.fk_kernels` on the first call only."""
    global _FK_KERNEL
    if backend == "numpy":
        return None
    if backend not in ("auto", "numba"):
        from hexadyn.dynamics.compiled import BackendError

        raise BackendError(f"backend must be 'auto', 'numba' or 'numpy', got {backend!r}")
    if _FK_KERNEL is None:
        from hexadyn.dynamics.compiled import numba_available

        _FK_KERNEL = False
        if numba_available():
            try:
                from hexadyn.kinematics.fk_kernels import ups_newton_fk
            except ImportError:  # a broken numba install: the numpy path
                pass
            else:
                _FK_KERNEL = ups_newton_fk
    if backend == "numba":
        from hexadyn.dynamics.compiled import BackendError

        if _FK_KERNEL is False:
            raise BackendError(
                "backend='numba' needs numba: pip install 'hexadyn[fast]' (or use backend='numpy')"
            )
        if not isinstance(legs, UPSLegs):
            raise BackendError(
                f"no compiled forward kinematics for {type(legs).__name__} "
                "(it covers extensible UPS legs); use backend='auto' or 'numpy'"
            )
    if _FK_KERNEL is False or not isinstance(legs, UPSLegs):
        return None
    return _FK_KERNEL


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
    backend: str = "auto",
) -> tuple[Pose, int, float]:
    """Damped Newton–Raphson for the pose with actuator coordinates ``target`` (6,).

    Update on SE(3): R ← exp([δφ]×) R, t ← t + δt with K [δφ; δt] = −(ρ(pose) − target)
    ([Y08] eq. 11 as the Newton matrix). The step is halved while it makes a leg unreachable
    or does not reduce |ρ − target|₂ (below 1e-9 m the full step is taken). Stops at
    |ρ − target|₂ < ``tol`` (m), which bounds every leg's error. Then, with ``polish``
    (default), one more full Newton step is taken and kept only if it lowers the residual
    (one Jacobian, one solve, one IK): the stop leaves a pose error up to about cond(K)·tol,
    the polished pose is at round-off, about cond(K)·ε (≈ 1e-16 on the presets instead of
    ≈ 1e-12 at tol = 1e-12). The polish is not counted in the iterations, and ``tol`` keeps
    its meaning (the stop test; the returned residual is below it).

    ``backend``: "auto" (default) runs extensible (UPS) legs through the compiled kernel
    :func:`hexadyn.kinematics.fk_kernels.ups_newton_fk` where numba is installed (the same algorithm step
    for step, the same errors and messages; 2.6 µs per solve in the kernel against ≈ 90 µs
    here), everything else through this numpy code; "numpy" forces the numpy twin; "numba"
    requires the kernel (:class:`hexadyn.dynamics.compiled.BackendError` without numba or for other legs).

    Returns
    -------
    pose, iterations, residual |ρ − target|₂ (m)

    Raises
    ------
    KinematicsError
        No convergence in ``max_iter`` iterations (the message gives residual and count),
        or a line search that cannot reduce the residual.
    SingularityError
        An exactly singular Jacobian on the way.
    """
    kernel = _compiled_fk(legs, backend)
    if kernel is not None:
        # fresh writable C-ordered float64 copies: the kernel's one signature
        code, it, res, t, R = kernel(
            np.array(base_points, dtype=np.float64, order="C"),
            np.array(platform_points, dtype=np.float64, order="C"),
            np.array(target, dtype=np.float64, order="C"),
            np.array(guess.position, dtype=np.float64, order="C"),
            np.array(guess.rotation, dtype=np.float64, order="C"),
            float(tol),
            int(max_iter),
            bool(polish),
        )
        if code != _FK_OK:
            raise _fk_failure(code, it, res, tol, max_iter)
        return Pose._trusted(t, R), it, res

    t = np.array(guess.position, dtype=float)
    R = np.array(guess.rotation, dtype=float)
    evaluate = _evaluator(legs, base_points, platform_points)
    tol2 = tol * tol

    ev = evaluate(t, R)
    if ev is None:
        raise _fk_failure(_FK_UNREACHABLE_GUESS, 0, float("nan"), tol, max_iter)
    rho, jac = ev
    r = rho - target
    merit = float(r @ r)  # |ρ − target|₂²
    for it in range(max_iter + 1):
        if merit < tol2:
            if polish and merit > 0.0:
                _, _, dx, info = _dgesv(jac(), r)
                if info == 0 and isfinite(float(dx @ dx)):
                    t_new, R_new = t - dx[3:], _rodrigues(dx[:3], -1.0) @ R
                    ev = evaluate(t_new, R_new)
                    if ev is not None:
                        r_new = ev[0] - target
                        merit_new = float(r_new @ r_new)
                        if merit_new < merit:
                            t, R, merit = t_new, R_new, merit_new
            return Pose._trusted(t, _reorthonormalise(R)), it, sqrt(merit)
        if it == max_iter:
            break
        _, _, dx, info = _dgesv(jac(), r)  # K dx = r; the Newton step is −dx
        if info != 0 or not isfinite(float(dx @ dx)):
            raise _fk_failure(_FK_SINGULAR, it, sqrt(merit), tol, max_iter)
        lam = 1.0
        while True:
            R_new = _rodrigues(dx[:3], -lam) @ R
            t_new = t - lam * dx[3:]
            ev = evaluate(t_new, R_new)
            if ev is not None:
                r_new = ev[0] - target
                merit_new = float(r_new @ r_new)
                # accept on a decrease of the 2-norm merit (a max-norm test can stall near
                # singular postures); near convergence take the full Newton step
                if merit_new < merit or merit < 1e-18:
                    break
            lam *= 0.5
            if lam < 1e-6:
                raise _fk_failure(_FK_LINE_SEARCH, it, sqrt(merit), tol, max_iter)
        t, R = t_new, R_new
        jac = ev[1]
        r, merit = r_new, merit_new
    raise _fk_failure(_FK_MAX_ITER, max_iter, sqrt(merit), tol, max_iter)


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
    backend: str = "auto",
) -> tuple[Pose, int, float]:
    """Forward kinematics by continuation from ``start`` that never changes assembly branch.

    The coordinates are moved from ρ(start) to ``target`` in N = 1, 4, 16, 64, 256 equal
    steps, each solved by Newton from the previous pose; a step that changes the sign of
    det K (a type-II singularity crossed, i.e. a jump to another assembly mode) rejects that
    N and tries a finer one (liu321.md §4; issue "Foundation"). ``polish`` and ``backend``
    go to :func:`newton_fk`.
    """
    st0 = leg_state(legs, base_points, platform_points, start.position, start.rotation)
    rho0 = st0.coordinates
    sign0 = np.sign(np.linalg.det(jacobian_rows(st0)))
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
                    backend=backend,
                )
            except KinematicsError as exc:
                ok, last = False, str(exc)
                break
            total += it
            st = leg_state(legs, base_points, platform_points, pose.position, pose.rotation)
            if np.sign(np.linalg.det(jacobian_rows(st))) != sign0:
                ok, last = False, f"det K changed sign at step {k}/{n} (branch jump)"
                break
        if ok:
            return pose, total, res
    raise KinematicsError(
        f"forward kinematics by continuation failed to stay on the start branch ({last})"
    )
