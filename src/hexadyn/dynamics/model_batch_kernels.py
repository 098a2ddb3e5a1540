"""Batched kernels of :class:`hexadyn.BondGraphModel`: loops over a leading axis of the
scalar kernels of :mod:`hexadyn.dynamics.model_kernels` (the same code, one row at a time).

* :func:`rhs_batch` — dx/dt of N states (threaded over chunks);
* :func:`terms_batch` — Ĩ, Q_free and K^L at N poses and twists (the model's accessors);
* :func:`energy_power_batch` — energies and powers at N states (the output samples of a run).

Arguments ``b``, ``p``, ``prm`` as in :mod:`hexadyn.dynamics.model_kernels`; per-row
status codes of :mod:`hexadyn.dynamics.params`.
"""

from __future__ import annotations

import numpy as np

from hexadyn._jit import jit as _jit
from hexadyn._jit import pjit as _pjit
from hexadyn._jit import prange
from hexadyn.dynamics.model_kernels import (
    SINGULAR_HADAMARD,
    _check_inputs,
    _hadamard,
    _rhs_core,
    _terms,
    energy_power_entry,
)
from hexadyn.dynamics.params import DATA_PRM, OK, SINGULAR_KL


@_pjit
def rhs_batch(X, U, b, p, prm, mode, DX, status, info):
    """rhs over a leading axis (N, 19), (N, 6) → DX (N, 19); per-row status and info (the bad
    index or the Hadamard ratio of K^L)."""
    n = X.shape[0]
    nchunk = min(n, 64)
    for c in prange(nchunk):
        # scratch once per chunk
        R = np.empty((3, 3))
        KL = np.empty((6, 6))
        M = np.empty((6, 6))
        Ld = np.empty(6)
        F = np.empty(6)
        r = np.empty(6)
        acc = np.empty(6)
        for k in range(c * n // nchunk, (c + 1) * n // nchunk):
            st, j = _check_inputs(X[k], U[k])
            if st != OK:
                status[k] = st
                info[k] = j
                continue
            st = _rhs_core(X[k], U[k], b, p, prm, mode, DX[k], R, Ld, F, KL, M, r, acc)
            if st != OK:
                status[k] = st
                info[k] = 0.0
                continue
            h = _hadamard(KL)
            info[k] = h
            status[k] = OK if h >= SINGULAR_HADAMARD else SINGULAR_KL


@_jit
def terms_batch(T, Rs, V, data, M, Q, KL, Ld, status):
    """Ĩ (N, 6, 6), Q_free (N, 6), K^L (N, 6, 6), L̇ (N, 6) at N poses (T (N, 3),
    Rs (N, 3, 3)) and twists V (N, 6); per-row status."""
    b = data[0:18].reshape((6, 3))
    p = data[18:DATA_PRM].reshape((6, 3))
    prm = data[DATA_PRM:]
    for k in range(T.shape[0]):
        status[k] = _terms(T[k], Rs[k], V[k], b, p, prm, KL[k], M[k], Q[k], Ld[k])


@_jit
def energy_power_batch(X, U, data, mode, E, P):
    """Energies E (N, 3) (kinetic, potential, magnetic, J) and powers P (N, 3) (input,
    resistive, friction, W; force mode: Σ F L̇, 0, friction) of N real states."""
    ws = np.empty(2)
    for n in range(X.shape[0]):
        energy_power_entry(X[n], U[n], data, mode, E[n], P[n], ws)
