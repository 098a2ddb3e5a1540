"""Small numba linear-algebra kernels shared by the compiled code.

:func:`chol_solve` (symmetric positive definite, n × n, complex-analytic) serves the model
kernels (:mod:`hexadyn.dynamics.model_kernels`: Ĩ v̇ = Q, through :func:`chol_solve6`) and
the derived bond-graph equations (:mod:`hexadyn.bondgraph.derive_kernels`: M ḟ = Q);
:func:`lu_solve6` (general, partial pivoting) serves the inverse dynamics
(K^Lᵀ F = Ĩ a − Q), the compiled forward kinematics and the compiled closed loop.
"""

from __future__ import annotations

import math

import numpy as np

from hexadyn._jit import ijit as _ijit
from hexadyn._jit import jit as _jit


@_ijit
def chol_factor(M, n):
    """Cholesky factor of the symmetric positive definite leading (n, n) block of M, in
    place (no conjugation: complex-analytic): only the lower triangle is read, and on return
    it holds L with M = L Lᵀ. Returns False if a pivot is not positive (real part)."""
    for j in range(n):
        d = M[j, j]
        for k in range(j):
            d -= M[j, k] * M[j, k]
        if not d.real > 0.0:
            return False
        d = np.sqrt(d)
        M[j, j] = d
        for i in range(j + 1, n):
            a = M[i, j]
            for k in range(j):
                a -= M[i, k] * M[j, k]
            M[i, j] = a / d
    return True


@_ijit
def chol_substitute(C, col, n):
    """Solve C Cᵀ y = col in place for the first n entries, C the lower Cholesky factor of
    :func:`chol_factor` (lower triangle read): the forward and back substitutions, for a
    factor already made (generic dtype)."""
    for i in range(n):
        a = col[i]
        for k in range(i):
            a -= C[i, k] * col[k]
        col[i] = a / C[i, i]
    for i in range(n - 1, -1, -1):
        a = col[i]
        for k in range(i + 1, n):
            a -= C[k, i] * col[k]
        col[i] = a / C[i, i]


@_ijit
def chol_solve(M, rhs, out, n):
    """Solve M out = rhs for the symmetric positive definite leading (n, n) block of M, in
    place of M (:func:`chol_factor`, then :func:`chol_substitute`; complex-analytic).
    Returns False if M is not positive definite (out then untouched)."""
    if not chol_factor(M, n):
        return False
    for i in range(n):
        out[i] = rhs[i]
    chol_substitute(M, out, n)
    return True


@_ijit
def chol_solve6(M, rhs, out):
    """:func:`chol_solve` of a (6, 6) M: the model's Ĩ v̇ = Q."""
    return chol_solve(M, rhs, out, 6)


@_ijit
def chol_substitute6(C, col):
    """:func:`chol_substitute` of a (6, 6) factor."""
    chol_substitute(C, col, 6)


@_ijit
def lu_solve6(K, rhs, x):
    """x = K⁻¹ rhs by Gaussian elimination with partial pivoting (K overwritten).
    False on an exactly zero pivot or a non-finite solution (a singular Jacobian)."""
    for i in range(6):
        x[i] = rhs[i]
    for k in range(6):
        piv = k
        big = abs(K[k, k])
        for i in range(k + 1, 6):
            if abs(K[i, k]) > big:
                big = abs(K[i, k])
                piv = i
        if big == 0.0:
            return False
        if piv != k:
            for j in range(k, 6):
                tmp = K[k, j]
                K[k, j] = K[piv, j]
                K[piv, j] = tmp
            tmp = x[k]
            x[k] = x[piv]
            x[piv] = tmp
        inv = 1.0 / K[k, k]
        for i in range(k + 1, 6):
            f = K[i, k] * inv
            if f != 0.0:
                for j in range(k + 1, 6):
                    K[i, j] -= f * K[k, j]
                x[i] -= f * x[k]
    for i in range(5, -1, -1):
        a = x[i]
        for j in range(i + 1, 6):
            a -= K[i, j] * x[j]
        x[i] = a / K[i, i]
    n2 = 0.0
    for i in range(6):
        n2 += x[i] * x[i]
    return math.isfinite(n2)


@_jit
def singular_value_range(A):
    """(σ_max, σ_min) of a square matrix by one-sided Jacobi rotations (Hestenes), which
    gives the singular values to high relative accuracy (Demmel & Veselić 1992). A is
    overwritten (its columns orthogonalised)."""
    n = A.shape[0]
    for _ in range(60):
        rotated = False
        for i in range(n - 1):
            for j in range(i + 1, n):
                alpha = 0.0
                beta = 0.0
                gamma = 0.0
                for k in range(n):
                    alpha += A[k, i] * A[k, i]
                    beta += A[k, j] * A[k, j]
                    gamma += A[k, i] * A[k, j]
                if gamma == 0.0 or abs(gamma) <= 1e-16 * math.sqrt(alpha * beta):
                    continue
                rotated = True
                zeta = (beta - alpha) / (2.0 * gamma)
                t = math.copysign(1.0, zeta) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
                c = 1.0 / math.sqrt(1.0 + t * t)
                s = c * t
                for k in range(n):
                    a = A[k, i]
                    A[k, i] = c * a - s * A[k, j]
                    A[k, j] = s * a + c * A[k, j]
        if not rotated:
            break
    smax = 0.0
    smin = math.inf
    for j in range(n):
        v = 0.0
        for k in range(n):
            v += A[k, j] * A[k, j]
        v = math.sqrt(v)
        smax = max(smax, v)
        smin = min(smin, v)
    return smax, smin
