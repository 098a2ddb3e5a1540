"""Replays with their sensitivities: the Jacobian of step 2 along one replay
(docs/identification.md §6).

A segment's states x(t) (19,) depend on its initial state x₀ and on the parameters φ. Their
sensitivities S = ∂x/∂(x₀, φ) (19, n_col) obey the variational equation

    Ṡ = J(t) S + ∂f/∂φ (t),    S(t₀) = ∂x₀/∂(x₀, φ)

with J = ∂f/∂x the model's exact compiled Jacobian
(:func:`hexadyn.simulation.model_problem.model_jacobian`) and ∂f/∂φ the forward difference of
the compiled right-hand side (:func:`hexadyn.simulation.model_problem.model_rhs`) between the
data vector and the data vectors with one parameter changed (:meth:`ParameterSpace.kernel_data`
— the rhs is the one source; no derivative is written out). :func:`sensitivity_kernel` runs
the replay of :func:`hexadyn.identification.replay.replay_kernel` (the same Radau IIA calls,
the same states) and, alongside each of its Radau IIA steps, takes the same step of the
three-stage Radau IIA for the variational equation, with J frozen over the sample interval
at its midpoint (on the replay's collocation polynomial) and ∂f/∂φ at the step's three
stages (on the same polynomial): the stage system of a linear equation, solved exactly by
one transformed Newton step of radau5.f (one real and one complex 19 × 19 LU per sample
interval). The frozen J makes the sensitivities an approximation (of second order in the
sample period; measured against finite differences of replays: below 1e-4 relative): they
steer Gauss–Newton and give the covariance, while the residuals, hence the estimate, come
from the replay alone. One replay with sensitivities (eight parameters, eighteen initial-state
columns) costs about 3.5 replays with linear inputs, 4.5 with held ones
(tests/identification/test_sensitivity.py; the benchmark of docs/identification.md §8),
finite differences one replay per column.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hexadyn._jit import HAVE_NUMBA, jit_sig
from hexadyn.errors import SimulationError
from hexadyn.identification.replay import (
    fill_nan_rows,
    radau_sample,
    set_sample_inputs,
    store_last_state,
)
from hexadyn.simulation import problem_data as pd
from hexadyn.simulation import radau5_tableau as tab
from hexadyn.simulation.compiled_path import FIXED_NEWTON_TOL
from hexadyn.simulation.model_problem import model_jacobian, model_rhs
from hexadyn.simulation.radau5 import DONE, EVENT_SIG, JAC_SIG, NO_EVENTS, RHS_SIG
from hexadyn.simulation.radau5_solve import as_function

__all__ = ["replay_with_sensitivities", "sensitivity_kernel"]

#: the model's states (the two energy states of the augmented state feed nothing back)
NX = 19

if HAVE_NUMBA:
    from numba import types as _t

    _SENS_SIG = _t.int64(
        _t.FunctionType(RHS_SIG), _t.FunctionType(JAC_SIG), _t.FunctionType(EVENT_SIG),
        _t.float64[::1], _t.float64[:, ::1], _t.int64[::1], _t.int64[::1], _t.float64[:, ::1],
        _t.float64[:, :, ::1], _t.float64[::1], _t.float64[:, ::1], _t.float64[::1],
        _t.float64, _t.float64, _t.int64, _t.boolean, _t.float64[:, ::1],
        _t.float64[:, :, ::1], _t.int64[::1],
    )  # fmt: skip
else:  # plain Python
    _SENS_SIG = None


@jit_sig(_SENS_SIG)
def sensitivity_kernel(
    fun, jac, events, times, U, first, last, y0s, S0s, data, data_p, steps, rtol, atol,
    substeps, linear, out, S_out, status,
):  # fmt: skip
    """The fixed-step replay of segment s from y0s[s] (21,) (as
    :func:`hexadyn.identification.replay.replay_kernel`: ``substeps`` Radau IIA steps per
    sample interval, inputs U (n, 6) linear between samples or held) with the sensitivities
    from S0s[s] (19, n_col): the states into out (n, 21), the sensitivities into
    S_out (n, 19, n_col). Column j < p = data_p.shape[0] is forced by
    (f(data_p[j]) − f(data)) / steps[j] (data_p[j]: data with parameter j changed; its input
    slots are overwritten here); the others are initial-state columns. status[s]: DONE or
    the first failure (out and S_out NaN from there on). Returns the failed segments."""
    n_fail = 0
    ev_dir = np.zeros(0, dtype=np.int64)
    ev_term = np.zeros(0, dtype=np.int64)
    nstate = y0s.shape[1]
    n_col = S0s.shape[2]
    n_p = data_p.shape[0]
    c1, c2 = tab.C1, tab.C2
    g1, al, be = tab.U1, tab.ALPH, tab.BETA
    Jm = np.zeros((nstate, nstate))
    E1 = np.empty((NX, NX))
    E2 = np.empty((NX, NX), dtype=np.complex128)
    ip1 = np.empty(NX, dtype=np.int64)
    ip2 = np.empty(NX, dtype=np.int64)
    S = np.empty((NX, n_col))
    JS = np.empty((NX, n_col))
    B = np.zeros((3, NX, n_col))  # ∂f/∂φ at the three stages (initial-state columns 0)
    ys = np.empty((4, nstate))  # the stage states and the midpoint
    f0 = np.empty(nstate)
    f1 = np.empty(nstate)
    r1 = np.empty(NX)
    rc = np.empty(NX, dtype=np.complex128)
    tq = np.empty(4)
    for s in range(first.shape[0]):
        y = y0s[s].copy()
        out[first[s]] = y
        for i in range(NX):
            for c in range(n_col):
                S[i, c] = S0s[s, i, c]
                S_out[first[s], i, c] = S[i, c]
        J = np.zeros((nstate, nstate))
        have = False
        status[s] = DONE
        for k in range(first[s], last[s]):
            ta, tb = times[k], times[k + 1]
            h = tb - ta
            set_sample_inputs(data, times, U, k, linear)
            for q in range(n_p):
                for j in range(1, 16):
                    data_p[q, j] = data[j]
            st, T, Y, C, A, TE, YE, IE, counts, h_next, Jn = radau_sample(
                fun, jac, events, y, data, rtol, atol, h / substeps, True, ev_dir, ev_term, J,
                have,
            )  # fmt: skip
            ok = st == DONE
            if ok:  # J at the interval's midpoint on the replay's collocation polynomial
                tq[0] = ta + 0.5 * h
                yq = tab.dense_eval(T, Y, C, A, tq[:1])
                for i in range(nstate):
                    ys[3, i] = yq[0, i]
                    for j in range(nstate):
                        Jm[i, j] = 0.0
                st = jac(tq[0], ys[3], data, Jm)
                ok = st == 0
            if ok:
                hs = h / substeps
                for i in range(NX):
                    for j in range(NX):
                        E1[i, j] = -Jm[i, j]
                        E2[i, j] = -Jm[i, j]
                    E1[i, i] += g1 / hs
                    E2[i, i] += complex(al / hs, be / hs)
                ok = tab.lu_factor(E1, ip1) and tab.lu_factor(E2, ip2)
            for js in range(1, T.shape[0]):  # the replay's steps in this interval
                if not ok:
                    break
                t0 = T[js - 1]
                hj = T[js] - t0
                tq[0] = t0 + c1 * hj
                tq[1] = t0 + c2 * hj
                tq[2] = T[js]
                for m in range(3):  # ∂f/∂φ at the step's stages
                    tab.dense_point(C[js], tq[m], A[js, 0], A[js, 1], ys[m])
                    st = fun(tq[m], ys[m], data, f0)
                    ok = ok and st == 0
                    for q in range(n_p):
                        st = fun(tq[m], ys[m], data_p[q], f1)
                        ok = ok and st == 0
                        for i in range(NX):
                            B[m, i, q] = (f1[i] - f0[i]) / steps[q]
                if not ok:
                    break
                # the linear stage system of Ṡ = J S + B(t): W = (T⁻¹ ⊗ I) Z from
                # (Λ/h ⊗ I − I ⊗ J) W = (T⁻¹ ⊗ I)(1 ⊗ J S + B), then Z = (T ⊗ I) W, S += Z₃
                for i in range(NX):
                    for c in range(n_col):
                        acc = 0.0
                        for j in range(NX):
                            acc += Jm[i, j] * S[j, c]
                        JS[i, c] = acc
                for c in range(n_col):
                    for i in range(NX):
                        a1 = JS[i, c] + B[0, i, c]
                        a2 = JS[i, c] + B[1, i, c]
                        a3 = JS[i, c] + B[2, i, c]
                        r1[i] = tab.TI11 * a1 + tab.TI12 * a2 + tab.TI13 * a3
                        rc[i] = complex(
                            tab.TI21 * a1 + tab.TI22 * a2 + tab.TI23 * a3,
                            tab.TI31 * a1 + tab.TI32 * a2 + tab.TI33 * a3,
                        )
                    tab.lu_solve(E1, ip1, r1)
                    tab.lu_solve(E2, ip2, rc)
                    for i in range(NX):
                        S[i, c] += tab.T31 * r1[i] + rc[i].real
            if not ok:
                status[s] = st if st != DONE else -1
                n_fail += 1
                fill_nan_rows(out, k + 1, last[s] + 1)
                fill_nan_rows(S_out, k + 1, last[s] + 1)
                break
            y = store_last_state(Y, out, k + 1)
            for i in range(NX):
                for c in range(n_col):
                    S_out[k + 1, i, c] = S[i, c]
            J = Jn
            have = True
    return n_fail


def replay_with_sensitivities(
    model,
    times: NDArray[np.float64],
    inputs: NDArray[np.float64],
    first: NDArray[np.int64],
    last: NDArray[np.int64],
    x0s: NDArray[np.float64],
    S0s: NDArray[np.float64],
    data: NDArray[np.float64],
    data_p: NDArray[np.float64],
    steps: NDArray[np.float64],
    *,
    mode: str = "voltage",
    hold: str = "linear",
    substeps: int | None = None,
    newton_tol: float = FIXED_NEWTON_TOL,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int64]]:
    """The fixed-step replay of :func:`hexadyn.identification.replay.replay_segments` and
    its sensitivities (module docstring).

    Parameters
    ----------
    model : BondGraphModel (its platform; the parameters come from ``data``)
    times : (n,) s; inputs : (n, 6) V (or N); first, last : (n_seg,) sample indices
    x0s : (n_seg, 19) initial states; S0s : (n_seg, 19, n_col) their derivatives by the
        columns (the first p = data_p.shape[0] of them parameters, scaled as ``steps``)
    data : (k,) the packed data vector (:func:`hexadyn.simulation.problem_data.pack`)
    data_p : (p, k) data vectors with parameter j changed; steps : (p,) the changes, in
        the units of the parameter columns
    hold, substeps, newton_tol : as :func:`~hexadyn.identification.replay.replay_segments`

    Returns
    -------
    x : (n, 19) states, NaN outside the segments and after a failure
    S : (n, 19, n_col) ∂x/∂(columns), NaN likewise
    status : (n_seg,) DONE (0) or the failure per segment
    """
    if mode not in pd.MODE_CODE:
        raise SimulationError(f"mode must be 'voltage' or 'force', got {mode!r}")
    n_sub = int(substeps) if substeps is not None else (4 if hold == "zoh" else 1)
    if n_sub < 1:
        raise SimulationError(f"substeps = {substeps!r} must be a positive integer")
    t = np.array(times, dtype=float, order="C")
    U = np.array(inputs, dtype=float, order="C")
    first = np.ascontiguousarray(first, dtype=np.int64)
    last = np.ascontiguousarray(last, dtype=np.int64)
    y0 = np.zeros((first.size, pd.N_AUG))
    y0[:, :NX] = x0s
    S0 = np.ascontiguousarray(S0s, dtype=float)
    n_col = S0.shape[2]
    out = np.full((t.size, pd.N_AUG), np.nan)
    S = np.full((t.size, NX, n_col), np.nan)
    status = np.zeros(first.size, dtype=np.int64)
    sensitivity_kernel(
        as_function(model_rhs, RHS_SIG), as_function(model_jacobian, JAC_SIG),
        as_function(NO_EVENTS, EVENT_SIG), t, U, first, last, y0, S0,
        np.array(data, dtype=float), np.array(data_p, dtype=float).reshape(-1, np.size(data)),
        np.ascontiguousarray(steps, dtype=float), newton_tol, newton_tol, n_sub,
        hold != "zoh", out, S, status,
    )  # fmt: skip
    return out[:, :NX], S, status
