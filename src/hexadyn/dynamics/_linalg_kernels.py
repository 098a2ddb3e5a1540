"""Small numba linear-algebra kernels shared by the compiled models.

:func:`chol_solve6` serves the two-body leg kernels (:mod:`hexadyn.dynamics._two_body_kernels`)
and the compiled papers' model (:mod:`hexadyn.fast._kernels`); it lives here so that
``hexadyn.fast`` imports ``hexadyn.dynamics`` and never the other way round. Importable
without numba (the fast modules are collected then); the function is never called so.
"""

from __future__ import annotations

import numpy as np

try:
    import numba as nb

    _ijit = nb.njit(cache=True, nogil=True, no_cpython_wrapper=True)
except ImportError:  # importable without numba; never called then

    def _ijit(f):
        return f


@_ijit
def chol_solve6(M, rhs, out):
    """Solve M out = rhs for a symmetric positive definite (6, 6) M in place of M (Cholesky,
    no conjugation: complex-analytic). Only M's lower triangle is read; on return it holds
    the Cholesky factor L (M = L Lᵀ). Returns False if a pivot is not positive."""
    for j in range(6):
        d = M[j, j]
        for k in range(j):
            d -= M[j, k] * M[j, k]
        if not d.real > 0.0:
            return False
        d = np.sqrt(d)
        M[j, j] = d
        for i in range(j + 1, 6):
            a = M[i, j]
            for k in range(j):
                a -= M[i, k] * M[j, k]
            M[i, j] = a / d
    for i in range(6):
        a = rhs[i]
        for k in range(i):
            a -= M[i, k] * out[k]
        out[i] = a / M[i, i]
    for i in range(5, -1, -1):
        a = out[i]
        for k in range(i + 1, 6):
            a -= M[k, i] * out[k]
        out[i] = a / M[i, i]
    return True
