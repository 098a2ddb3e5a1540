"""Constants, signatures and compiled helpers of the generic Radau IIA integrator
(:mod:`hexadyn.simulation.radau5`).

The three-stage Radau IIA method of order 5 (E. Hairer and G. Wanner, *Solving Ordinary
Differential Equations II*, 2nd ed., Springer 1996, §IV.8; their code radau5.f): the nodes
c = ((4 − √6)/10, (4 + √6)/10, 1), the eigenvalues of A⁻¹ (one real, γ = 1/U1, one complex
pair α ± iβ), the transformation T (and T⁻¹) that block-diagonalises A⁻¹, and the
coefficients DD of the embedded error estimate — the values of radau5.f (RADCOR, ESTRAD),
digit for digit.

The numba signatures of the functions a problem hands the integrator (:data:`RHS_SIG`,
:data:`JAC_SIG`, :data:`EVENT_SIG`, described in :mod:`hexadyn.simulation.radau5`) and
helpers: an in-place LU with partial pivoting for the real and the complex iteration matrix,
its solve, the collocation polynomial of one step (radau5.f's CONTR5) and
:func:`dense_eval` over a whole run, array growth, the forward-difference Jacobian of
radau5.f, and the Illinois root finder that locates an event on the polynomial.
"""

from __future__ import annotations

import math

import numpy as np

from hexadyn._jit import HAVE_NUMBA, jit_sig
from hexadyn._jit import ijit as _ijit
from hexadyn._jit import nb as _nb

_S6 = math.sqrt(6.0)
C1 = (4.0 - _S6) / 10.0
C2 = (4.0 + _S6) / 10.0
C1M1 = C1 - 1.0
C2M1 = C2 - 1.0
C1MC2 = C1 - C2
DD1 = -(13.0 + 7.0 * _S6) / 3.0
DD2 = (-13.0 + 7.0 * _S6) / 3.0
DD3 = -1.0 / 3.0
_U1 = (6.0 + 81.0 ** (1.0 / 3.0) - 9.0 ** (1.0 / 3.0)) / 30.0
_AL = (12.0 - 81.0 ** (1.0 / 3.0) + 9.0 ** (1.0 / 3.0)) / 60.0
_BE = (81.0 ** (1.0 / 3.0) + 9.0 ** (1.0 / 3.0)) * math.sqrt(3.0) / 60.0
_CNO = _AL * _AL + _BE * _BE
U1 = 1.0 / _U1
ALPH = _AL / _CNO
BETA = _BE / _CNO
T11, T12, T13 = 9.1232394870892942792e-02, -0.14125529502095420843, -3.0029194105147424492e-02
T21, T22, T23 = 0.24171793270710701896, 0.20412935229379993199, 0.38294211275726193779
T31 = 0.96604818261509293619
TI11, TI12, TI13 = 4.3255798900631553510, 0.33919925181580986954, 0.54177053993587487119
TI21, TI22, TI23 = -4.1787185915519047273, -0.32768282076106238708, 0.47662355450055045196
TI31, TI32, TI33 = -0.50287263494578687595, 2.5719269498556054292, -0.59603920482822492497

#: run status codes of :func:`hexadyn.simulation.radau5.radau5`
DONE, EVENT, FAILED_STEP, FAILED_RHS, MAX_STEPS = 0, 1, 2, 3, 4
STATUS = {
    DONE: "done",
    EVENT: "terminal event",
    FAILED_STEP: "step size too small (or no Newton convergence at the fixed step)",
    FAILED_RHS: "rhs, Jacobian or event function failed",
    MAX_STEPS: "max steps",
}

#: radau5.f's defaults: unit roundoff WORK(1), Newton iterations IWORK(3), safety WORK(2)
UROUND = 1e-16
NIT = 7
SAFE = 0.9
FACL = 5.0  # 1/WORK(8): the largest step decrease h/hnew
FACR = 0.125  # 1/WORK(9): the largest step increase
QUOT1 = 1.0  # WORK(5), WORK(6): keep h (and the LU) while hnew/h lies in [QUOT1, QUOT2]
QUOT2 = 1.2


if HAVE_NUMBA:
    _t = _nb.types
    _V = _t.float64[::1]
    _M = _t.float64[:, ::1]
    #: rhs ``status = f(t, y (n,), data (k,), dydt (n,))``
    RHS_SIG = _t.int64(_t.float64, _V, _V, _V)
    #: Jacobian ``status = jac(t, y, data, J)``, J (n, n) C-contiguous
    JAC_SIG = _t.int64(_t.float64, _V, _V, _M)
    #: events ``status = events(t, y, data, g)``, g (n_events,)
    EVENT_SIG = _t.int64(_t.float64, _V, _V, _V)
    _I = _t.int64[::1]
    #: the argument types of :func:`hexadyn.simulation.radau5.radau5`
    RADAU5_ARGS = (
        _t.FunctionType(RHS_SIG), _t.FunctionType(JAC_SIG), _t.FunctionType(EVENT_SIG),
        _t.float64, _t.float64, _V, _V, _t.float64, _t.float64, _t.float64, _t.float64,
        _t.int64, _I, _I, _M, _t.boolean, _t.float64, _t.boolean, _t.boolean, _t.boolean,
    )  # fmt: skip
    _DENSE_ARGS = (_V, _M, _t.float64[:, :, ::1], _M, _V)
else:  # plain Python (no numba): no signatures needed
    RHS_SIG = JAC_SIG = EVENT_SIG = RADAU5_ARGS = _DENSE_ARGS = None


_FIRST_CLASS: dict = {}


def as_function(fn, sig):
    """``fn`` as a first-class function of signature ``sig`` for :func:`radau5`.

    A numba dispatcher (``numba.njit(sig)``; one without a signature is compiled for sig)
    becomes its compiled overload's wrapper address (numba's ``CompileResultWAP``,
    remembered per dispatcher): a call of :func:`radau5` from Python then skips numba's
    address lookup of each function argument (its overhead ~150 µs → ~50 µs here). Anything
    else (a ``numba.cfunc``, a plain Python function under ``NUMBA_DISABLE_JIT=1``) is
    returned as it is. TypeError if the dispatcher does not compile to ``sig``.
    """
    if not HAVE_NUMBA:
        return fn
    from numba.core.dispatcher import Dispatcher
    from numba.core.types.function_type import CompileResultWAP

    if not isinstance(fn, Dispatcher):
        return fn
    key = (id(fn), str(sig))
    hit = _FIRST_CLASS.get(key)
    if hit is not None and hit[0] is fn:
        return hit[1]
    try:
        cres = fn.get_compile_result(sig)
    except Exception as exc:  # numba's TypingError: another return or argument type
        raise TypeError(f"{fn.__name__} does not match the signature {sig}: {exc}") from exc
    if cres.signature != sig:
        raise TypeError(f"{fn.__name__} has the signature {cres.signature}, expected {sig}")
    wap = CompileResultWAP(cres)
    _FIRST_CLASS[key] = (fn, wap)  # holds fn: its id stays unique
    return wap


@jit_sig(EVENT_SIG)
def NO_EVENTS(t, y, data, g):
    """The event function of a run without events (fills nothing)."""
    return 0


@jit_sig(JAC_SIG)
def NO_JAC(t, y, data, J):
    """Placeholder Jacobian of a forward-difference run (never called then)."""
    return 0


@_ijit
def lu_factor(A, piv):
    """In-place LU with partial pivoting of a square (real or complex) matrix; False if
    singular (radau5.f's DEC/DECC)."""
    n = A.shape[0]
    for k in range(n):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, n):
            a = abs(A[i, k])
            if a > big:
                big = a
                p = i
        piv[k] = p
        if big == 0.0:
            return False
        if p != k:
            for j in range(n):
                tmp = A[k, j]
                A[k, j] = A[p, j]
                A[p, j] = tmp
        inv = 1.0 / A[k, k]
        for i in range(k + 1, n):
            f = A[i, k] * inv
            A[i, k] = f
            if f != 0.0:
                for j in range(k + 1, n):
                    A[i, j] -= f * A[k, j]
    return True


@_ijit
def lu_solve(A, piv, b):
    """b ← A⁻¹ b with the factors of :func:`lu_factor` (radau5.f's SOL/SOLC)."""
    n = A.shape[0]
    for k in range(n):
        p = piv[k]
        if p != k:
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
    for i in range(n):
        a = b[i]
        for k in range(i):
            a -= A[i, k] * b[k]
        b[i] = a
    for i in range(n - 1, -1, -1):
        a = b[i]
        for k in range(i + 1, n):
            a -= A[i, k] * b[k]
        b[i] = a / A[i, i]


@_ijit
def dense_point(cont, s_abs, x, hold, out):
    """The collocation polynomial of a step at time s_abs (radau5.f's CONTR5): ``cont``
    (4, n), the step ending at x with length hold."""
    s = (s_abs - x) / hold
    for i in range(cont.shape[1]):
        out[i] = cont[0, i] + s * (cont[1, i] + (s - C2M1) * (cont[2, i] + (s - C1M1) * cont[3, i]))


@_ijit
def grow(a, n):
    """A copy of ``a`` (C-ordered) with room for at least n rows (doubling).

    An element loop over the flat views rather than ``out[:m] = a``: numba's broadcasting
    slice assignment costs ~1.5 s of cold compile per array rank, this nothing measurable."""
    shape = (max(2 * a.shape[0], n),) + a.shape[1:]
    out = np.empty(shape, dtype=a.dtype)
    src = a.reshape(-1)
    dst = out.reshape(-1)
    for i in range(src.shape[0]):
        dst[i] = src[i]
    return out


@_ijit
def set_row(A, i, v):
    """A[i, :] = v by an element loop (see :func:`grow` on slice assignment)."""
    for j in range(v.shape[0]):
        A[i, j] = v[j]


@_ijit
def set_block(A, i, B):
    """A[i, :, :] = B by an element loop."""
    for j in range(B.shape[0]):
        for k in range(B.shape[1]):
            A[i, j, k] = B[j, k]


@_ijit
def grow_steps(T, Y, CONT, ANCH, m):
    """Room for row m of a run's step arrays."""
    if m < T.shape[0]:
        return T, Y, CONT, ANCH
    return grow(T, m + 1), grow(Y, m + 1), grow(CONT, m + 1), grow(ANCH, m + 1)


@_ijit
def illinois(events, data, k, sgn, ta, tb, ga, gb, cont, x, hold, ytmp, gtmp):
    """The crossing of event k inside (ta, tb] on the collocation polynomial.

    G = sgn · g_k with G(ta) = ga ≥ 0 > gb = G(tb); regula falsi with the Illinois
    modification, stopped when the bracket is below 1e-14 (1 + |t|). Returns the right end
    of the final bracket (the first time found with G < 0, i.e. just past the crossing)
    and the event function's status (nonzero: it failed there).
    """
    side = 0
    for _ in range(200):
        tc = tb - gb * (tb - ta) / (gb - ga)
        if not (ta < tc < tb):
            tc = 0.5 * (ta + tb)
        dense_point(cont, tc, x, hold, ytmp)
        st = events(tc, ytmp, data, gtmp)
        if st != 0:
            return tc, st
        gc = sgn * gtmp[k]
        if gc >= 0.0:
            ta, ga = tc, gc
            if side == -1:
                gb *= 0.5
            side = -1
        else:
            tb, gb = tc, gc
            if side == 1:
                ga *= 0.5
            side = 1
        if tb - ta <= 1e-14 * max(1.0, abs(tb)):
            break
    return tb, 0


@_ijit
def fd_jacobian(fun, x, y, data, y0f, J, tmp):
    """J ← ∂f/∂y by forward differences as radau5.f (IJAC = 0), y0f = f(x, y):
    δ_j = √(uround · max(1e-5, |y_j|)). Returns the rhs status."""
    n = y.shape[0]
    for j in range(n):
        ysafe = y[j]
        delt = math.sqrt(UROUND * max(1e-5, abs(ysafe)))
        y[j] = ysafe + delt
        st = fun(x, y, data, tmp)
        y[j] = ysafe
        if st != 0:
            return st
        for i in range(n):
            J[i, j] = (tmp[i] - y0f[i]) / delt
    return 0


@jit_sig(_DENSE_ARGS)
def dense_eval(T, Y, CONT, ANCH, t_eval):
    """The solution at the times t_eval (p,) by the collocation polynomial of the step that
    contains each (radau5.f's CONTR5), from the T, Y, CONT, ANCH of a run of
    :func:`hexadyn.simulation.radau5.radau5`: (p, n), NaN outside [T[0], T[−1]]; T[k]
    belongs to the step (T[k−1], T[k]] (its polynomial gives Y[k] there exactly)."""
    m = T.shape[0]
    n = Y.shape[1]
    out = np.empty((t_eval.shape[0], n))
    for j in range(t_eval.shape[0]):
        s = t_eval[j]
        if not (T[0] <= s <= T[m - 1]):
            for i in range(n):
                out[j, i] = np.nan
            continue
        k = np.searchsorted(T, s)  # side="left"
        if k == 0:
            for i in range(n):
                out[j, i] = Y[0, i]
            continue
        dense_point(CONT[k], s, ANCH[k, 0], ANCH[k, 1], out[j])
    return out


@_ijit
def locate_events(events, data, ev_dir, g_old, g_new, xold, x, hold, cont, ytmp, gtmp, ct, ck):
    """The events that fire in the step (xold, x]: g_k from g_old to g_new in the direction
    ev_dir[k], each located by :func:`illinois` on the step's polynomial ``cont``; their
    times into ct and indices into ck in time order (ties: by index). Returns their number
    and the event function's status."""
    nc = 0
    for k in range(ev_dir.shape[0]):
        go = g_old[k]
        gn = g_new[k]
        sgn = 0.0
        if ev_dir[k] <= 0 and go >= 0.0 and gn < 0.0:
            sgn = 1.0
        elif ev_dir[k] >= 0 and go <= 0.0 and gn > 0.0:
            sgn = -1.0
        if sgn == 0.0:
            continue
        tk, st = illinois(
            events, data, k, sgn, xold, x, sgn * go, sgn * gn, cont, x, hold, ytmp, gtmp
        )
        if st != 0:
            return nc, st
        j = nc
        while j > 0 and ct[j - 1] > tk:
            ct[j] = ct[j - 1]
            ck[j] = ck[j - 1]
            j -= 1
        ct[j] = tk
        ck[j] = k
        nc += 1
    return nc, 0
