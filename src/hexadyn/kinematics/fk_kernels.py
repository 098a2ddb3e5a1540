"""numba kernel: single-pose forward kinematics by damped Newton–Raphson on SE(3).

The implementation behind :func:`hexadyn.kinematics.fk.newton_fk`, for both leg types
(``kind`` = :data:`~hexadyn.kinematics.ik_kernels.UPS` or
:data:`~hexadyn.kinematics.ik_kernels.PSS`; [Y08] eqs. 4–7 and 11, docs/model.md §3):

* inverse kinematics by :func:`hexadyn.kinematics.ik_kernels.legs_kernel` (a pose where
  some leg cannot reach its joint is "unreachable");
* the Newton matrix K_i = [(q_i × a_i)ᵀ, a_iᵀ] (:func:`~hexadyn.kinematics.ik_kernels.
  jacobian_kernel`), solved K dx = r with r = ρ − target by Gaussian elimination with
  partial pivoting (:func:`hexadyn.linalg_kernels.lu_solve6`: an exactly zero pivot or a
  non-finite step is a singular Jacobian);
* the update R ← exp([−λ dx_φ]×) R (:func:`hexadyn.rotations.exp_so3_kernel`),
  t ← t − λ dx_t, with λ halved from 1 while the new pose is unreachable or does not reduce
  the 2-norm merit |r|₂² (below |r|₂ = 1e-9 the full step is taken), failing below λ = 1e-6;
* stop at |r|₂ < tol (before the step of iteration ``max_iter``), then optionally one
  polishing Newton step (full step, kept only if it lowers |r|₂; not counted in the
  iterations), then R ← (3R − R RᵀR)/2 (:func:`hexadyn.rotations.reorthonormalise_kernel`).

Status codes (returned first): :data:`FK_OK`, :data:`FK_UNREACHABLE_GUESS`,
:data:`FK_SINGULAR`, :data:`FK_LINE_SEARCH`, :data:`FK_MAX_ITER`; the wrapper turns them
into errors. Compiled once per machine (``cache=True``): the first FK call takes ≈ 3 s with
an empty numba cache, a fraction of a second after.
"""

from __future__ import annotations

import math

import numpy as np

from hexadyn._jit import ijit, jit
from hexadyn.kinematics.ik_kernels import UPS, jacobian_kernel, legs_kernel
from hexadyn.linalg_kernels import lu_solve6, singular_value_range
from hexadyn.rotations import exp_so3_kernel, reorthonormalise_kernel

#: status codes of :func:`newton_fk_kernel`
FK_OK, FK_UNREACHABLE_GUESS, FK_SINGULAR, FK_LINE_SEARCH, FK_MAX_ITER = range(5)


@ijit
def _residual(rho, target, r):
    """r = ρ − target; returns |r|₂²."""
    m = 0.0
    for i in range(6):
        r[i] = rho[i] - target[i]
        m += r[i] * r[i]
    return m


@ijit
def _step(dx, lam, t, R, E, t_new, R_new):
    """t_new = t − λ dx_t, R_new = exp([−λ dx_φ]×) R (E (3, 3) is scratch)."""
    exp_so3_kernel(-lam * dx[0], -lam * dx[1], -lam * dx[2], E)
    for j in range(3):
        r0, r1, r2 = R[0, j], R[1, j], R[2, j]
        for i in range(3):
            R_new[i, j] = E[i, 0] * r0 + E[i, 1] * r1 + E[i, 2] * r2
    for k in range(3):
        t_new[k] = t[k] - lam * dx[3 + k]


@jit
def newton_fk_kernel(kind, b, p, e, c, target, t0, R0, tol, max_iter, polish):
    """Damped Newton FK from the guess (t0 (3,), R0 (3, 3)) to the actuator coordinates
    ``target`` (6,), m; b, p, e, c the leg geometry of :mod:`hexadyn.kinematics.ik_kernels`.

    Returns (status, iterations, residual |ρ − target|₂ (m), t (3,), R (3, 3)); t and R are
    the solution for status :data:`FK_OK` (else the last accepted iterate, not a solution).
    """
    q, P, rho = np.empty((6, 3)), np.empty((6, 3)), np.empty(6)
    unit, grad, ok = np.empty((6, 3)), np.empty((6, 3)), np.empty(6, dtype=np.bool_)
    q2, P2, rho2 = np.empty((6, 3)), np.empty((6, 3)), np.empty(6)
    unit2, grad2 = np.empty((6, 3)), np.empty((6, 3))
    r, r2 = np.empty(6), np.empty(6)
    K, dx = np.empty((6, 6)), np.empty(6)
    t, R = t0.copy(), R0.copy()
    t2, R2 = np.empty(3), np.empty((3, 3))
    E, R_out = np.empty((3, 3)), np.empty((3, 3))
    if not legs_kernel(kind, b, p, e, c, t, R, q, P, rho, unit, grad, ok):
        return FK_UNREACHABLE_GUESS, 0, math.nan, t, R
    merit = _residual(rho, target, r)
    tol2 = tol * tol
    it = 0
    m2 = merit
    while True:
        if merit < tol2:
            if polish and merit > 0.0:
                jacobian_kernel(q, grad, K)
                if lu_solve6(K, r, dx):
                    _step(dx, 1.0, t, R, E, t2, R2)
                    if legs_kernel(kind, b, p, e, c, t2, R2, q2, P2, rho2, unit2, grad2, ok):
                        m2 = _residual(rho2, target, r2)
                        if m2 < merit:
                            t, t2 = t2, t
                            R, R2 = R2, R
                            merit = m2
            reorthonormalise_kernel(R, R_out)
            return FK_OK, it, math.sqrt(merit), t, R_out
        if it == max_iter:
            return FK_MAX_ITER, it, math.sqrt(merit), t, R
        jacobian_kernel(q, grad, K)
        if not lu_solve6(K, r, dx):
            return FK_SINGULAR, it, math.sqrt(merit), t, R
        lam = 1.0
        while True:
            _step(dx, lam, t, R, E, t2, R2)
            if legs_kernel(kind, b, p, e, c, t2, R2, q2, P2, rho2, unit2, grad2, ok):
                m2 = _residual(rho2, target, r2)
                # accept on a decrease of the 2-norm merit (a max-norm test can stall near
                # singular postures); near convergence take the full Newton step
                if m2 < merit or merit < 1e-18:
                    break
            lam *= 0.5
            if lam < 1e-6:
                return FK_LINE_SEARCH, it, math.sqrt(merit), t, R
        t, t2 = t2, t
        R, R2 = R2, R
        q, q2 = q2, q
        P, P2 = P2, P
        rho, rho2 = rho2, rho
        unit, unit2 = unit2, unit
        grad, grad2 = grad2, grad
        r, r2 = r2, r
        merit = m2
        it += 1


@jit
def ups_newton_fk(b, p, target, t0, R0, tol, max_iter, polish):
    """:func:`newton_fk_kernel` for extensible (UPS) legs, for other kernels (the compiled
    closed loop measures its pose by it)."""
    return newton_fk_kernel(
        UPS, b, p, np.zeros((6, 3)), np.zeros(6), target, t0, R0, tol, max_iter, polish
    )


@jit
def solution_singular_values(kind, b, p, e, c, t, R):
    """(σ_max, σ_min) of K^L at the pose (t (3,), R (3, 3)): the conditioning that forward
    kinematics reports with its solution, in one compiled call (NaN, NaN where a leg cannot
    reach). Singular values by one-sided Jacobi (:func:`hexadyn.linalg_kernels.
    singular_value_range`)."""
    q, P, rho = np.empty((6, 3)), np.empty((6, 3)), np.empty(6)
    unit, grad, ok = np.empty((6, 3)), np.empty((6, 3)), np.empty(6, dtype=np.bool_)
    K = np.empty((6, 6))
    if not legs_kernel(kind, b, p, e, c, t, R, q, P, rho, unit, grad, ok):
        return math.nan, math.nan
    jacobian_kernel(q, grad, K)
    return singular_value_range(K)
