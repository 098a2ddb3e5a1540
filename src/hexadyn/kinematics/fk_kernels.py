"""numba kernel: single-pose forward kinematics of extensible (UPS) legs.

The compiled twin of :func:`hexadyn.kinematics.ik.newton_fk` for :class:`hexadyn.legs.UPSLegs`,
step for step the same algorithm (spec yildiz-model.md §2.1, [Y08] eqs. 4–7 and 11):

* inverse kinematics q_i = R p_i, S_i = q_i + t − b_i, L_i = |S_i| (every L_i > 0, else a
  leg "cannot reach");
* the Newton matrix K^L_i = [(q_i × s_i)ᵀ, s_iᵀ], s_i = S_i / L_i, solved K dx = r with
  r = L − target by Gaussian elimination with partial pivoting (an exactly zero pivot is a
  singular Jacobian, like LAPACK dgesv's ``info > 0``; so is a non-finite step);
* the update on SE(3): R ← exp([−λ dx_φ]×) R (Rodrigues), t ← t − λ dx_t, with λ halved
  from 1 while the new pose is unreachable or does not reduce the 2-norm merit |r|₂²
  (below |r|₂ = 1e-9 m the full step is taken), failing below λ = 1e-6;
* stop at |r|₂ < tol (before the step of iteration ``max_iter``), then optionally one
  polishing Newton step (full step, kept only if it lowers |r|₂; not counted in the
  iterations), then R ← (3R − R RᵀR)/2.

The wrapper (:func:`hexadyn.kinematics.ik.newton_fk`) turns the status codes of
:mod:`hexadyn.kinematics.ik` (``_FK_OK``, ``_FK_UNREACHABLE_GUESS``, ``_FK_SINGULAR``,
``_FK_LINE_SEARCH``, ``_FK_MAX_ITER``) into the same errors and messages as the numpy path.
One explicit signature (C-contiguous float64 arrays, float tol, int max_iter, bool polish),
``cache=True``: this module is imported on the first forward-kinematics call only, and
compiles once per machine (the first FK call: ≈ 3 s with an empty numba cache, ≈ 0.25 s
warm, mostly importing numba).
"""

from __future__ import annotations

import math

import numpy as np

from hexadyn._jit import HAVE_NUMBA, jit_sig, nb
from hexadyn._jit import ijit as _ijit
from hexadyn.kinematics.ik import (
    _FK_LINE_SEARCH,
    _FK_MAX_ITER,
    _FK_OK,
    _FK_SINGULAR,
    _FK_UNREACHABLE_GUESS,
)
from hexadyn.linalg_kernels import lu_solve6 as _solve

if HAVE_NUMBA:
    _M2 = nb.float64[:, ::1]
    _V = nb.float64[::1]
    SIGNATURE = nb.types.Tuple((nb.int64, nb.int64, nb.float64, _V, _M2))(
        _M2, _M2, _V, _V, _M2, nb.float64, nb.int64, nb.boolean
    )
else:  # importable without numba (doctest collection); the kernel is never called then
    SIGNATURE = None


@_ijit
def _ik(b, p, t, R, q, S, L):
    """q = R p_i, S = q + t − b, L = |S| for the six legs; False if some L_i is not > 0."""
    ok = True
    for i in range(6):
        for k in range(3):
            q[i, k] = R[k, 0] * p[i, 0] + R[k, 1] * p[i, 1] + R[k, 2] * p[i, 2]
            S[i, k] = q[i, k] + (t[k] - b[i, k])
        L[i] = math.sqrt(S[i, 0] * S[i, 0] + S[i, 1] * S[i, 1] + S[i, 2] * S[i, 2])
        if not L[i] > 0.0:
            ok = False
    return ok


@_ijit
def _residual(L, target, r):
    """r = L − target; returns |r|₂²."""
    m = 0.0
    for i in range(6):
        r[i] = L[i] - target[i]
        m += r[i] * r[i]
    return m


@_ijit
def _jacobian(q, S, L, K):
    """K^L (6, 6), rows [(q_i × s_i)ᵀ, s_iᵀ] ([Y08] eq. 11)."""
    for i in range(6):
        sx, sy, sz = S[i, 0] / L[i], S[i, 1] / L[i], S[i, 2] / L[i]
        qx, qy, qz = q[i, 0], q[i, 1], q[i, 2]
        K[i, 0] = qy * sz - qz * sy
        K[i, 1] = qz * sx - qx * sz
        K[i, 2] = qx * sy - qy * sx
        K[i, 3] = sx
        K[i, 4] = sy
        K[i, 5] = sz


@_ijit
def _step(dx, lam, t, R, t_new, R_new):
    """t_new = t − λ dx_t, R_new = exp([−λ dx_φ]×) R (Rodrigues, the Taylor series of
    sin θ/θ and (1 − cos θ)/θ² below θ² = 1e-8, as :func:`hexadyn.kinematics.ik._rodrigues`)."""
    x, y, z = -lam * dx[0], -lam * dx[1], -lam * dx[2]
    th2 = x * x + y * y + z * z
    if th2 < 1e-8:
        a, c = 1.0 - th2 / 6.0, 0.5 - th2 / 24.0
    else:
        th = math.sqrt(th2)
        a, c = math.sin(th) / th, (1.0 - math.cos(th)) / th2
    cxy, cxz, cyz = c * x * y, c * x * z, c * y * z
    e00, e01, e02 = 1.0 - c * (y * y + z * z), cxy - a * z, cxz + a * y
    e10, e11, e12 = cxy + a * z, 1.0 - c * (x * x + z * z), cyz - a * x
    e20, e21, e22 = cxz - a * y, cyz + a * x, 1.0 - c * (x * x + y * y)
    for j in range(3):
        r0, r1, r2 = R[0, j], R[1, j], R[2, j]
        R_new[0, j] = e00 * r0 + e01 * r1 + e02 * r2
        R_new[1, j] = e10 * r0 + e11 * r1 + e12 * r2
        R_new[2, j] = e20 * r0 + e21 * r1 + e22 * r2
    for k in range(3):
        t_new[k] = t[k] - lam * dx[3 + k]


@_ijit
def _reorthonormalise(R, out):
    """out = (3R − R RᵀR)/2, one Newton step of the polar decomposition."""
    G = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            G[i, j] = R[0, i] * R[0, j] + R[1, i] * R[1, j] + R[2, i] * R[2, j]
    for i in range(3):
        for j in range(3):
            out[i, j] = 1.5 * R[i, j] - 0.5 * (
                R[i, 0] * G[0, j] + R[i, 1] * G[1, j] + R[i, 2] * G[2, j]
            )


@jit_sig(SIGNATURE)
def ups_newton_fk(b, p, target, t0, R0, tol, max_iter, polish):
    """Damped Newton FK of UPS legs from the guess (t0 (3,), R0 (3, 3)) to the leg lengths
    ``target`` (6,), m; b, p (6, 3) the base and platform joints, m.

    Returns (status, iterations, residual |L − target|₂ (m), t (3,), R (3, 3)); t and R are
    the solution for status ``_FK_OK`` (else the last accepted iterate, not a solution).
    """
    q, S, L = np.empty((6, 3)), np.empty((6, 3)), np.empty(6)
    q2, S2, L2 = np.empty((6, 3)), np.empty((6, 3)), np.empty(6)
    r, r2 = np.empty(6), np.empty(6)
    K, dx = np.empty((6, 6)), np.empty(6)
    t, R = t0.copy(), R0.copy()
    t2, R2 = np.empty(3), np.empty((3, 3))
    R_out = np.empty((3, 3))
    if not _ik(b, p, t, R, q, S, L):
        return _FK_UNREACHABLE_GUESS, 0, math.nan, t, R
    merit = _residual(L, target, r)
    tol2 = tol * tol
    it = 0
    m2 = merit
    while True:
        if merit < tol2:
            if polish and merit > 0.0:
                _jacobian(q, S, L, K)
                if _solve(K, r, dx):
                    _step(dx, 1.0, t, R, t2, R2)
                    if _ik(b, p, t2, R2, q2, S2, L2):
                        m2 = _residual(L2, target, r2)
                        if m2 < merit:
                            t, t2 = t2, t
                            R, R2 = R2, R
                            merit = m2
            _reorthonormalise(R, R_out)
            return _FK_OK, it, math.sqrt(merit), t, R_out
        if it == max_iter:
            return _FK_MAX_ITER, it, math.sqrt(merit), t, R
        _jacobian(q, S, L, K)
        if not _solve(K, r, dx):
            return _FK_SINGULAR, it, math.sqrt(merit), t, R
        lam = 1.0
        while True:
            _step(dx, lam, t, R, t2, R2)
            if _ik(b, p, t2, R2, q2, S2, L2):
                m2 = _residual(L2, target, r2)
                # accept on a decrease of the 2-norm merit; near convergence the full step
                if m2 < merit or merit < 1e-18:
                    break
            lam *= 0.5
            if lam < 1e-6:
                return _FK_LINE_SEARCH, it, math.sqrt(merit), t, R
        t, t2 = t2, t
        R, R2 = R2, R
        q, q2 = q2, q
        S, S2 = S2, S
        L, L2 = L2, L
        r, r2 = r2, r
        merit = m2
        it += 1
