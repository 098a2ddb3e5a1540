"""The keyword-friendly Python entry of the compiled Radau IIA integrator.

:func:`solve_radau5` checks and converts its arguments, calls the compiled
:func:`hexadyn.simulation.radau5.radau5` (Hairer & Wanner 1996, §IV.8; radau5.f) once and
returns a :class:`Radau5Result`, whose :meth:`Radau5Result.sol` evaluates the collocation
polynomials (radau5.f's CONTR5) at any times afterwards.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.errors import SimulationError, StateError
from hexadyn.simulation.radau5 import (
    EVENT_SIG,
    JAC_SIG,
    NO_EVENTS,
    NO_JAC,
    RHS_SIG,
    STATUS,
    dense_eval,
    radau5,
)
from hexadyn.simulation.radau5_tableau import as_function

#: the keys of :attr:`Radau5Result.stats`, radau5.f's NFCN, NJAC, NDEC, NACCPT, NREJCT,
#: NSTEP, NSOL
STAT_KEYS = ("nfev", "njev", "ndec", "naccept", "nreject", "nsteps", "nsol")


@dataclass(frozen=True, eq=False)
class Radau5Result:
    """One run of the compiled Radau IIA integrator.

    Attributes
    ----------
    t : (m,) t0 and the accepted step ends (with a terminal event, its time last)
    y : (m, n) the states at t
    cont, anchor : (m, 4, n), (m, 2) the collocation polynomial of each step (T[k−1], T[k]]
        (row 0 unused), see :func:`hexadyn.simulation.radau5_tableau.dense_eval`
    status : 0 done, 1 terminal event, 2 step too small, 3 rhs/Jacobian/event failed,
        4 max steps
    t_events, y_events, i_events : (q,), (q, n), (q,) the events found, in time order
    stats : counts nfev, njev, ndec, naccept, nreject, nsteps, nsol (:data:`STAT_KEYS`)
    h_next : the step size proposed for a continuation
    rhs_status : the nonzero status of the function that failed (else 0)
    jac : (n, n) the last Jacobian (``jac0`` of a continued run)
    """

    t: NDArray[np.float64]
    y: NDArray[np.float64]
    cont: NDArray[np.float64]
    anchor: NDArray[np.float64]
    status: int
    t_events: NDArray[np.float64]
    y_events: NDArray[np.float64]
    i_events: NDArray[np.int64]
    stats: dict
    h_next: float
    rhs_status: int
    jac: NDArray[np.float64]

    @property
    def message(self) -> str:
        return STATUS.get(self.status, str(self.status))

    @property
    def success(self) -> bool:
        """The run reached t1 or a terminal event."""
        return self.status in (0, 1)

    def sol(self, t: ArrayLike) -> NDArray[np.float64]:
        """The solution at t (scalar: (n,); array (p,): (p, n)) by the step's collocation
        polynomial; NaN outside [t[0], t[−1]]."""
        ts = np.asarray(t, dtype=float)
        out = dense_eval(
            self.t, self.y, self.cont, self.anchor, np.ascontiguousarray(ts.reshape(-1))
        )
        return out[0] if ts.ndim == 0 else out

    __call__ = sol


def _flags(value, n: int, name: str, allowed: tuple[int, ...]) -> NDArray[np.int64]:
    arr = np.array(np.broadcast_to(np.asarray(value, dtype=np.int64), (n,)))
    if any(int(v) not in allowed for v in arr):
        raise SimulationError(f"{name} must be in {allowed}, got {value!r}")
    return arr


def solve_radau5(
    fun: Callable,
    jac: Callable | None,
    t_span: tuple[float, float],
    y0: ArrayLike,
    data: ArrayLike | None = None,
    *,
    rtol: float = 1e-6,
    atol: float = 1e-6,
    first_step: float = 1e-6,
    max_step: float = np.inf,
    max_steps: int = 100_000,
    events: Callable | None = None,
    n_events: int = 0,
    direction: int | Sequence[int] = 0,
    terminal: bool | Sequence[bool] = True,
    fixed_step: float | None = None,
    jac_reuse: float = 0.1,
    fresh_exit: bool = True,
    jac0: ArrayLike | None = None,
) -> Radau5Result:
    """Integrate y' = fun(t, y, data) over t_span by RADAU5 (Hairer & Wanner 1996, §IV.8).

    Parameters
    ----------
    fun : compiled rhs of :data:`~hexadyn.simulation.radau5_tableau.RHS_SIG`
        (``numba.njit(RHS_SIG)``; a plain function under ``NUMBA_DISABLE_JIT=1``)
    jac : compiled Jacobian of ``JAC_SIG``, or None: radau5.f's forward differences
    t_span : (t0, t1), t1 > t0
    y0 : (n,) initial state; data : (k,) float vector handed to every function
    rtol, atol : scalar tolerances, as radau5.f's RTOL, ATOL (transformed internally)
    first_step : the initial step; max_step : the largest step; max_steps : step attempts
    events : compiled event function of ``EVENT_SIG`` filling n_events values g_k
    direction : per event (or one for all) −1 (g from ≥ 0 to < 0), +1 (≤ 0 to > 0), 0 both
    terminal : per event (or one for all): stop the run at its first crossing
    fixed_step : a constant step size instead of error control (the last step ends on t1)
    jac_reuse : keep the Jacobian while the Newton contraction θ ≤ jac_reuse (radau5.f's
        WORK(3), default there 0.001; 0.1 suits an expensive Jacobian)
    fresh_exit : Newton stops after one iteration only with a fresh Jacobian (False:
        radau5.f)
    jac0 : (n, n) a Jacobian to start from (``Radau5Result.jac`` of the previous run)

    Returns
    -------
    Radau5Result
    """
    y = np.array(y0, dtype=float).reshape(-1)
    n = y.size
    if n == 0 or not np.all(np.isfinite(y)):
        raise StateError(f"y0 must be a non-empty finite vector, got {y0!r}")
    d = np.zeros(0) if data is None else np.ascontiguousarray(data, dtype=float).reshape(-1)
    t0, t1 = (float(v) for v in t_span)
    if not (np.isfinite(t0) and np.isfinite(t1) and t1 > t0):
        raise SimulationError(f"t_span must be finite and increasing, got {t_span!r}")
    if not (rtol > 0 and atol > 0):
        raise SimulationError(f"rtol and atol must be positive, got {rtol}, {atol}")
    if fixed_step is not None and not (np.isfinite(fixed_step) and fixed_step > 0):
        raise SimulationError(f"fixed_step must be a positive step, got {fixed_step!r}")
    if events is None:
        if n_events:
            raise SimulationError("n_events > 0 needs an event function")
        events = NO_EVENTS
    if not (int(n_events) == n_events and n_events >= 0):
        raise SimulationError(f"n_events must be a count, got {n_events!r}")
    ne = int(n_events)
    ev_dir = _flags(direction, ne, "direction", (-1, 0, 1))
    ev_term = _flags(terminal, ne, "terminal", (0, 1))
    have = jac0 is not None
    J0 = np.zeros((n, n)) if jac0 is None else np.array(jac0, dtype=float).reshape(n, n)
    h0 = float(fixed_step) if fixed_step is not None else float(first_step)
    fd_jac = jac is None
    fun = as_function(fun, RHS_SIG)
    jac = as_function(NO_JAC if jac is None else jac, JAC_SIG)
    events = as_function(events, EVENT_SIG)
    st, T, Y, C, A, TE, YE, IE, counts, h_next, J = radau5(
        fun, jac, events, t0, t1, y, d, float(rtol), float(atol),
        h0, float(min(max_step, t1 - t0)), int(max_steps), ev_dir, ev_term, J0, have,
        float(jac_reuse), bool(fresh_exit), fd_jac, fixed_step is not None,
    )  # fmt: skip
    stats = {k: int(v) for k, v in zip(STAT_KEYS, counts[:7], strict=True)}
    return Radau5Result(
        T, Y, C, A, int(st), TE, YE, IE.astype(np.int64), stats, float(h_next), int(counts[7]), J
    )
