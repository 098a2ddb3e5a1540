"""The compiled integration path of :func:`hexadyn.simulate` (its default).

Each input segment (between two breakpoints of the schedule) is one call of the generic
compiled Radau IIA integrator (:func:`hexadyn.simulation.radau5_solve.solve_radau5`) on the
bond-graph model's kernels (:mod:`hexadyn.simulation.model_problem`), with the stop events
(:func:`hexadyn.simulation.events.platform_events`) located inside it on the collocation
polynomial: adaptive steps by default, or the constant step of a fixed-step run
(``fixed_method="radau5"``). Each segment starts afresh (first step, Jacobian), as a
restart at a discontinuity of the input should.
"""

from __future__ import annotations

from numpy.typing import NDArray

from hexadyn.simulation import problem_data as pd
from hexadyn.simulation.events import N_EVENTS, Events, platform_events
from hexadyn.simulation.model_problem import model_jacobian, model_rhs, status_text
from hexadyn.simulation.radau5 import DONE, EVENT, STATUS
from hexadyn.simulation.radau5_solve import solve_radau5
from hexadyn.simulation.run_record import Recorder, RunFailure

#: the Newton tolerances of a fixed-step run (rtol, atol as radau5.f's): the collocation
#: equations are solved to ~1e-15 relative, so the run carries only the scheme's error
FIXED_NEWTON_TOL = 1e-13
#: the most steps one segment may take
MAX_STEPS = 10_000_000


def radau5f_tolerances(rtol: float, atol: float) -> tuple[float, float]:
    """The RTOL, ATOL to hand radau5.f's tolerance map (rtol → 0.1·rtol^(2/3), atol →
    atol·rtol'/rtol) so that its local error tolerances are ``rtol``, ``atol`` themselves,
    as for scipy's Radau: equal tolerances mean equal accuracy on every path."""
    rtol_in = (10.0 * rtol) ** 1.5
    return rtol_in, atol * rtol_in / rtol


def run_compiled(
    data: NDArray,
    events: Events,
    segments,
    pieces,
    rec: Recorder,
    *,
    rtol: float,
    atol: float,
    max_step: float,
    first_step: float | None,
    fixed_step: float | None = None,
    problem=(model_rhs, model_jacobian, status_text),
):
    """Integrate the segments in compiled code; returns the terminal StopEvent or None.
    ``problem``: (rhs, jacobian, status text) of the run, default the compiled model's
    (:mod:`hexadyn.simulation.model_problem`); a derived model's are those of
    :mod:`hexadyn.simulation.derived_problem`.

    Raises RunFailure when the integrator gives up (step size too small, a kernel failure
    at an accepted state).
    """
    rhs, jac, text = problem
    h = 1e-6 if first_step is None else float(first_step)
    if fixed_step is not None:
        rtol = atol = FIXED_NEWTON_TOL
    else:
        rtol, atol = radau5f_tolerances(rtol, atol)
    for (a, b), piece in zip(segments, pieces, strict=True):
        pd.set_piece(data, piece)
        r = solve_radau5(
            rhs, jac, (a, b), rec.y, data,
            rtol=rtol, atol=atol, first_step=min(h, b - a), max_step=max_step,
            max_steps=MAX_STEPS, events=platform_events, n_events=N_EVENTS,
            direction=events.direction, terminal=events.terminal, fixed_step=fixed_step,
        )  # fmt: skip
        rec.nfev += r.stats["nfev"]
        rec.njev += r.stats["njev"]
        rec.nlu += 2 * r.stats["ndec"]  # one real and one complex LU per decomposition
        stop = None
        for te, ye, k in zip(r.t_events, r.y_events, r.i_events, strict=True):
            stop = events.add(int(k), float(te), ye)
            if stop is not None:
                break
        rec.sample(float(r.t[-1]), r.sol)
        rec.steps(r.t[1:], r.y[1:])
        if stop is not None:
            return stop
        if r.status not in (DONE, EVENT):
            detail = STATUS.get(r.status, str(r.status))
            if r.rhs_status:
                detail += f": {text(r.rhs_status)}"
            t = float(r.t[-1])
            raise RunFailure("solver", t, f"the compiled Radau5 stopped at t = {t:.6f} s: {detail}")
    return None
