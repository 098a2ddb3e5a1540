"""numba kernels of :class:`hexadyn.BondGraphModel` at a pose and twist: forward dynamics,
inverse dynamics and the assembled terms (Ĩ, Q_free, K^L, L̇) the model's accessors return
(docs/model.md §4–§10). They call the one assembly of :mod:`hexadyn.dynamics.model_kernels`.

Arguments: ``t`` (3,) m and ``R`` (3, 3) of the pose, twist ``v`` = [ω, ṫ] (6,), the packed
``data`` of :func:`hexadyn.dynamics.params.pack`; status codes of
:mod:`hexadyn.dynamics.params`, ``ws[0]`` the bad index, the Hadamard ratio or the condition
number of K^L.
"""

from __future__ import annotations

import math

import numpy as np

from hexadyn._jit import ijit as _ijit
from hexadyn._jit import jit as _jit
from hexadyn.dynamics.model_kernels import (
    SINGULAR_CONDITION,
    _accel,
    _strided,
    _terms,
    _unpack,
    kl_status,
)
from hexadyn.dynamics.params import BAD_INPUT, BAD_LAYOUT, BAD_SHAPE, BAD_STATE, OK, SINGULAR_KL
from hexadyn.linalg_kernels import lu_solve6


@_jit
def forward_dynamics(t, R, v, F, b, p, prm, out, info):
    """[ω̇, ẗ] (6,) into out under motor forces F (6,), N; status, ``info[0]`` the Hadamard
    ratio of K^L."""
    w = np.empty(84)  # one scratch block: L̇, rhs (6 each), K^L, M (36 each)
    KL = w[12:48].reshape((6, 6))
    st = _accel(t, R, v, F, b, p, prm, out, w[0:6], KL, w[48:84].reshape((6, 6)), w[6:12])
    if st != OK:
        return st
    return kl_status(KL, info)


@_ijit
def _check_pose_twist(t, R, v, w, ws):
    """Shape check of (t (3,), R (3, 3), v (6,), w (6,)) and finiteness of v and w
    (BAD_STATE: v, BAD_INPUT: w; the index into ws[0])."""
    if t.shape[0] != 3 or R.shape[0] != 3 or R.shape[1] != 3 or v.shape[0] != 6:
        return BAD_SHAPE
    if w.shape[0] != 6:
        return BAD_SHAPE
    if _strided(t, v) or _strided(w, w) or R.strides[0] != 24 or R.strides[1] != 8:
        return BAD_LAYOUT
    for k in range(6):
        if not math.isfinite(v[k]):
            ws[0] = k
            return BAD_STATE
    for k in range(6):
        if not math.isfinite(w[k]):
            ws[0] = k
            return BAD_INPUT
    return OK


@_jit
def forward_dynamics_entry(t, R, v, F, data, out, ws):
    """Python entry of :func:`forward_dynamics`: shapes and finiteness of the twist v and the
    leg forces F checked (BAD_STATE / BAD_INPUT, index in ws[0])."""
    st = _check_pose_twist(t, R, v, F, ws)
    if st != OK:
        return st
    b, p, prm = _unpack(data)
    return forward_dynamics(t, R, v, F, b, p, prm, out, ws)


@_ijit
def inverse_dynamics_core(t, R, v, a, b, p, prm, F, Ld, KL):
    """Motor leg forces F (6,), N, that give a = [ω̇, ẗ] (6,) at (t, R, v): K^Lᵀ F = Ĩ a −
    Q_free ([Y12] eq. (35) solved for the leg forces); L̇ (6,) into Ld, K^L (6, 6) into KL.
    No conditioning check (callers check cond K^L or its Hadamard ratio); returns a status."""
    M = np.empty((6, 6))
    Q = np.empty(6)
    st = _terms(t, R, v, b, p, prm, KL, M, Q, Ld)
    if st != OK:
        return st
    rhs = np.empty(6)
    KT_ = np.empty((6, 6))
    for r in range(6):
        a_r = -Q[r]
        for c in range(6):
            a_r += M[r, c] * a[c]
            KT_[r, c] = KL[c, r]
        rhs[r] = a_r
    if not lu_solve6(KT_, rhs, F):
        return SINGULAR_KL
    return OK


@_jit
def inverse_dynamics_entry(t, R, v, a, data, F, Ld, ws):
    """Motor leg forces F (6,), N, that give the acceleration a = [ω̇, ẗ] (6,) at (t, R, v):
    K^Lᵀ F = Ĩ a − Q_free; the leg rates L̇ (6,) into Ld. SINGULAR_KL (the condition number
    of K^L in ws[0]) where cond(K^L) ≥ :data:`SINGULAR_CONDITION`."""
    st = _check_pose_twist(t, R, v, a, ws)
    if st != OK:
        return st
    b, p, prm = _unpack(data)
    KL = np.empty((6, 6))
    st = inverse_dynamics_core(t, R, v, a, b, p, prm, F, Ld, KL)
    if st != OK and st != SINGULAR_KL:
        return st
    sv = np.linalg.svd(KL)[1]
    cond = sv[0] / sv[5] if sv[5] > 0.0 else np.inf
    ws[0] = cond
    if not cond < SINGULAR_CONDITION:
        return SINGULAR_KL
    return st


@_jit
def terms_entry(t, R, v, data, M, Q, KL, Ld):
    """Ĩ (6, 6), Q_free (6,), K^L (6, 6) and L̇ (6,) at one real pose and twist (the pieces
    of :func:`_terms` for the model's accessors). Returns a status."""
    if t.shape[0] != 3 or R.shape[0] != 3 or R.shape[1] != 3 or v.shape[0] != 6:
        return BAD_SHAPE
    b, p, prm = _unpack(data)
    return _terms(t, R, v, b, p, prm, KL, M, Q, Ld)
