"""Replays of measured runs through the model: the compiled simulation of the output-error
step (docs/identification.md, step 2).

A measured run is replayed in segments: each segment starts from its own initial state and
integrates the model under the measured inputs, linearly interpolated between the samples,
with the compiled Radau IIA of :mod:`hexadyn.simulation.radau5` on the model's kernels
(:mod:`hexadyn.simulation.model_problem`), one integrator call per sample interval inside one
compiled loop (the Jacobian and the step size carried over within a segment), so a 20 s run
at 1 kHz costs no Python call per sample.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hexadyn._jit import HAVE_NUMBA, ijit, jit_sig
from hexadyn.errors import SimulationError
from hexadyn.simulation import problem_data as pd
from hexadyn.simulation.compiled_path import FIXED_NEWTON_TOL, radau5f_tolerances
from hexadyn.simulation.model_problem import model_jacobian, model_rhs, run_data
from hexadyn.simulation.radau5 import DONE, EVENT_SIG, JAC_SIG, NO_EVENTS, RHS_SIG, radau5
from hexadyn.simulation.radau5_solve import as_function

__all__ = ["replay_segments"]

#: the most integrator steps of one sample interval
MAX_STEPS_PER_SAMPLE = 10_000
#: reuse the Jacobian while Newton's contraction stays below this (radau5.f WORK(3); the
#: model's exact Jacobian costs about 20 right-hand sides)
JAC_REUSE = 0.1

if HAVE_NUMBA:
    from numba import types as _t

    _REPLAY_SIG = _t.int64(
        _t.FunctionType(RHS_SIG), _t.FunctionType(JAC_SIG), _t.FunctionType(EVENT_SIG),
        _t.float64[::1], _t.float64[:, ::1], _t.int64[::1], _t.int64[::1], _t.float64[:, ::1],
        _t.float64[::1], _t.float64, _t.float64, _t.boolean, _t.int64, _t.boolean,
        _t.float64[:, ::1], _t.int64[::1],
    )  # fmt: skip
else:  # plain Python
    _REPLAY_SIG = None


@ijit
def set_sample_inputs(data, times, U, k, linear):
    """Pack the interval [times[k], times[k + 1]] (s) and its inputs U[k], U[k + 1] (6,) into
    ``data`` (slots 1-15 of :mod:`hexadyn.simulation.problem_data`); ``linear``: inputs
    interpolated between the samples, else U[k] held."""
    data[1] = times[k]
    data[2] = times[k + 1]
    data[3] = 1.0 if linear else 0.0
    for j in range(6):
        data[4 + j] = U[k, j]
        data[10 + j] = U[k + 1, j] if linear else U[k, j]


@ijit
def radau_sample(fun, jac, events, y, data, rtol, atol, h, fixed, ev_dir, ev_term, J, have):
    """One call of :func:`hexadyn.simulation.radau5.radau5` over the interval packed in
    ``data`` by :func:`set_sample_inputs`, from state y, first step h (s), Jacobian J (used
    when ``have``); returns radau5's tuple."""
    ta, tb = data[1], data[2]
    return radau5(
        fun, jac, events, ta, tb, y, data, rtol, atol, h, tb - ta, MAX_STEPS_PER_SAMPLE,
        ev_dir, ev_term, J, have, JAC_REUSE, True, False, fixed,
    )  # fmt: skip


@ijit
def fill_nan_rows(out, start, stop):
    """out[start:stop] = NaN (the samples after a failed interval)."""
    for kk in range(start, stop):
        out[kk] = np.nan


@ijit
def store_last_state(Y, out, row):
    """The last state of the interval's steps Y (m, n_state), copied into out[row]."""
    y = Y[Y.shape[0] - 1].copy()
    out[row] = y
    return y


@jit_sig(_REPLAY_SIG)
def replay_kernel(
    fun, jac, events, times, U, first, last, y0s, data, rtol, atol, fixed, substeps, linear,
    out, status,
):  # fmt: skip
    """Integrate segment s from y0s[s] (21,) at times[first[s]] to times[last[s]] under the
    inputs U (n, 6), linear between samples; the states at every sample into out (n, 21);
    status[s] the integrator's status (DONE) or the first failure, out NaN from there on;
    ``fixed``: ``substeps`` equal Radau IIA steps per sample interval (rtol, atol then
    the Newton tolerances); ``linear``: inputs interpolated between samples, else held (zero-order
    hold). Returns the number of failed segments."""
    n_fail = 0
    ev_dir = np.zeros(0, dtype=np.int64)
    ev_term = np.zeros(0, dtype=np.int64)
    nstate = y0s.shape[1]
    for s in range(first.shape[0]):
        y = y0s[s].copy()
        out[first[s]] = y
        J = np.zeros((nstate, nstate))
        have = False
        h = 1e-6
        status[s] = DONE
        for k in range(first[s], last[s]):
            set_sample_inputs(data, times, U, k, linear)
            ta, tb = times[k], times[k + 1]
            h = (tb - ta) / substeps if fixed else min(h, tb - ta)
            st, T, Y, C, A, TE, YE, IE, counts, h_next, Jn = radau_sample(
                fun, jac, events, y, data, rtol, atol, h, fixed, ev_dir, ev_term, J, have
            )
            if st != DONE:
                status[s] = st
                n_fail += 1
                fill_nan_rows(out, k + 1, last[s] + 1)
                break
            y = store_last_state(Y, out, k + 1)
            J = Jn
            have = True
            h = max(h_next, 1e-12)
    return n_fail


def replay_segments(
    model,
    times: NDArray[np.float64],
    inputs: NDArray[np.float64],
    first: NDArray[np.int64],
    last: NDArray[np.int64],
    x0s: NDArray[np.float64],
    *,
    mode: str = "voltage",
    rtol: float = 1e-9,
    atol: float = 1e-11,
    fixed: bool = False,
    newton_tol: float = FIXED_NEWTON_TOL,
    hold: str = "linear",
    substeps: int | None = None,
    kernel_data: NDArray[np.float64] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The model's states (n, 19) at the samples of segments [first[s], last[s]].

    Parameters
    ----------
    model : BondGraphModel
    times : (n,) s, strictly increasing; inputs : (n, 6) V (or N, ``mode="force"``)
    first, last : (n_seg,) sample indices of each segment's start and end
    x0s : (n_seg, 19) each segment's initial state
    rtol, atol : local error tolerances as :func:`hexadyn.simulate`'s
    fixed : one Radau IIA step (order 5, L-stable) per sample interval instead of adaptive
        steps (as ``hd.simulate(fixed_step=...)``), the collocation equations solved to
        ``newton_tol`` (radau5.f's tolerance; default that of ``hd.simulate``, 1e-13)
    hold : "linear" (inputs interpolated between samples) or "zoh" (held)
    substeps : equal steps per sample interval of a fixed-step replay; default 1, or 4 with
        held inputs (each jump of a held voltage starts an electrical transient of La/Ra =
        0.15 ms that one 1 ms step of Radau IIA damps with R(−6.7) = 0.034 instead of
        e^−6.7 = 0.0012: a current error of ~7e-6 A on the benchmark log; four steps: ~1e-7)
    kernel_data : the model's data vector to use instead of ``model.kernel_data`` (the same
        layout: changed parameters without building a model)

    Returns
    -------
    x : (n, 19), NaN outside the segments and after a failed integration
    status : (n_seg,) the integrator's status per segment (:data:`DONE` = 0 done)
    """
    if mode not in pd.MODE_CODE:
        raise SimulationError(f"mode must be 'voltage' or 'force', got {mode!r}")
    if kernel_data is None:
        data = run_data(model, mode, stroke=None, cond_limit=1e300)
    else:
        data = pd.pack(model.platform, mode, stroke=None, cond_limit=1e300, kernel_data=kernel_data)
    t = np.array(times, dtype=float, order="C")  # writeable copies (inputs may be read-only)
    U = np.array(inputs, dtype=float, order="C")
    first = np.ascontiguousarray(first, dtype=np.int64)
    last = np.ascontiguousarray(last, dtype=np.int64)
    y0 = np.zeros((first.size, pd.N_AUG))
    y0[:, :19] = x0s
    out = np.full((t.size, pd.N_AUG), np.nan)
    status = np.zeros(first.size, dtype=np.int64)
    rt, at = (newton_tol, newton_tol) if fixed else radau5f_tolerances(rtol, atol)
    n_sub = int(substeps) if substeps is not None else (4 if hold == "zoh" else 1)
    if n_sub < 1:
        raise SimulationError(f"substeps = {substeps!r} must be a positive integer")
    replay_kernel(
        as_function(model_rhs, RHS_SIG), as_function(model_jacobian, JAC_SIG),
        as_function(NO_EVENTS, EVENT_SIG), t, U, first, last, y0, data, rt, at, bool(fixed),
        n_sub, hold != "zoh", out, status,
    )  # fmt: skip
    return out[:, :19], status
