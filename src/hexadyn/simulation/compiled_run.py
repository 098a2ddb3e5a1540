"""Whole runs of the bond-graph model in compiled code, below :func:`hexadyn.simulate`.

:func:`integrate` runs one constant-input span in one call of the generic compiled Radau IIA
(:func:`hexadyn.simulation.radau5_solve.solve_radau5` on
:mod:`hexadyn.simulation.model_problem`), the stroke stop inside it; :func:`closed_loop`
runs a controller at a fixed rate (zero-order hold), the plant period by period with the
Jacobian and the step size carried over, so that a period costs about one LU pair and one or
two steps. Both take tolerances as :func:`hexadyn.simulate` does (local error tolerances,
as scipy's Radau) and return the augmented state y = [x (n) | E_in, E_diss (J)]: n = 19 for
the compiled model, a model with another actuator (docs/actuators.md) in voltage mode runs
its derived equations (:mod:`hexadyn.simulation.derived_problem`) in its own layout
``model.state_names``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.errors import SimulationError, StateError
from hexadyn.simulation import derived_problem as dp
from hexadyn.simulation import problem_data as pd
from hexadyn.simulation.arguments import valve_commands
from hexadyn.simulation.compiled_path import MAX_STEPS, radau5f_tolerances
from hexadyn.simulation.events import N_EVENTS, platform_events
from hexadyn.simulation.inputs import Constant, LinearPiece, six_values
from hexadyn.simulation.model_problem import has_kernels, model_jacobian, model_rhs, run_data
from hexadyn.simulation.radau5 import STATUS
from hexadyn.simulation.radau5_solve import Radau5Result, solve_radau5

__all__ = ["ClosedLoopRun", "closed_loop", "integrate"]


def _run_data(model, mode: str, stroke) -> tuple[NDArray, bool, tuple]:
    """(data vector, stroke stop on, (rhs, jacobian, n_state)) of a run."""
    if not has_kernels(model):
        raise SimulationError(
            f"the compiled integrator runs a BondGraphModel, got {type(model).__name__}"
        )
    if mode not in pd.MODE_CODE:
        raise SimulationError(f"mode must be 'voltage' or 'force', got {mode!r}")
    if stroke is True:
        lim = model.platform.stroke
    elif stroke is None or stroke is False:
        lim = None
    else:
        lim = np.asarray(stroke, dtype=float).reshape(6, 2)
    # no singularity stop here: its limit is out of reach (and the event is not terminal)
    if dp.uses_derived(model, mode):
        d = dp.derived_of(model)
        data = dp.pack(d, model.platform, stroke=lim, cond_limit=1e300)
        return data, lim is not None, (dp.derived_rhs, dp.derived_jacobian, d.n_state)
    data = run_data(model, mode, stroke=lim, cond_limit=1e300)
    return data, lim is not None, (model_rhs, model_jacobian, 19)


def _augmented(y0: ArrayLike, n: int = 19) -> NDArray[np.float64]:
    y = np.asarray(y0, dtype=float).reshape(-1)
    if y.size == n:
        y = np.concatenate([y, [0.0, 0.0]])
    if y.size != n + 2 or not np.all(np.isfinite(y)):
        raise StateError(
            f"y0 must be {n} or {n + 2} finite values (the model's states, then E_in and "
            f"E_diss), got {np.asarray(y0).shape}"
        )
    return y


def integrate(
    model,
    y0: ArrayLike,
    u: ArrayLike,
    t_span: tuple[float, float],
    *,
    mode: str = "voltage",
    rtol: float = 1e-8,
    atol: float = 1e-10,
    first_step: float = 1e-6,
    max_step: float = np.inf,
    stroke: ArrayLike | None | bool = True,
    max_steps: int = MAX_STEPS,
    jac0: NDArray | None = None,
) -> Radau5Result:
    """Integrate the model under a constant input from t0 to t1 in one compiled call.

    Parameters
    ----------
    model : BondGraphModel (any actuator)
    y0 : (n,) model state (n = 19, or ``len(model.state_names)`` for a derived run) or
        (n + 2,) with the two energy states (J)
    u : (6,) the actuator's inputs (voltages V, valve commands) or leg forces (N,
        ``mode="force"``), constant over the span
    t_span : (t0, t1), s
    rtol, atol : local error tolerances, as :func:`hexadyn.simulate`'s
    stroke : True: stop where a leg leaves ``platform.stroke`` (inclusive); (6, 2) m: those
        limits; None/False: no stop
    jac0 : (n + 2, n + 2) the Jacobian to start from (``result.jac`` of the run before)

    Returns
    -------
    Radau5Result
        ``t``, ``y`` (m, n + 2) the accepted steps (a stroke stop last, ``status`` 1), ``sol(t)``
        the collocation polynomials, ``stats``, ``h_next`` and ``jac`` for a continuation.
    """
    data, use_stroke, (rhs, jac, n) = _run_data(model, mode, stroke)
    u = six_values("u", u)
    t0, t1 = (float(v) for v in t_span)
    if not t1 > t0:
        raise SimulationError(f"t_span must be increasing, got ({t0}, {t1})")
    if not (rtol > 0 and atol > 0):
        raise SimulationError(f"rtol and atol must be positive, got {rtol}, {atol}")
    if dp.uses_derived(model, mode):
        valve_commands(Constant(u), dp.derived_of(model).input_names, t0, t1, None)
    pd.set_piece(data, LinearPiece(t0, t1, False, u, u))
    rt, at = radau5f_tolerances(rtol, atol)
    return solve_radau5(
        rhs, jac, (t0, t1), _augmented(y0, n), data, rtol=rt, atol=at,
        first_step=first_step, max_step=max_step, max_steps=max_steps,
        events=platform_events, n_events=N_EVENTS, direction=-1,
        terminal=[int(use_stroke), 0], jac0=jac0,
    )  # fmt: skip


@dataclass(frozen=True, eq=False)
class ClosedLoopRun:
    """A fixed-rate closed-loop run (zero-order hold).

    Attributes
    ----------
    t : (K + 1,) s, the control instants t0 + k/rate (the last one the end or the stop)
    x : (K + 1, n) states at t (the model's layout); energy : (K + 1, 2) E_in, E_diss (J)
    u : (K, 6) the inputs held over [t_k, t_k+1), V or N
    status : that of the last period (0 done, 1 stroke stop, ≥ 2 failure)
    stats : the integrator's counts summed over the periods
    """

    t: NDArray[np.float64]
    x: NDArray[np.float64]
    energy: NDArray[np.float64]
    u: NDArray[np.float64]
    status: int
    stats: dict

    @property
    def message(self) -> str:
        return STATUS.get(self.status, str(self.status))


def closed_loop(
    model,
    x0: ArrayLike,
    controller,
    rate: float,
    duration: float,
    *,
    mode: str = "voltage",
    rtol: float = 1e-8,
    atol: float = 1e-10,
    stroke: ArrayLike | None | bool = True,
) -> ClosedLoopRun:
    """Closed loop at a fixed control rate: u_k = controller(t_k, x_k) held over each period
    (zero-order hold, as a digital controller at ``rate`` Hz), the plant integrated by
    :func:`integrate` period by period (Jacobian and step size carried over).

    Parameters
    ----------
    model : BondGraphModel (any actuator)
    x0 : (n,) initial state (19 entries, or ``model.state_names`` of a derived run, e.g.
        ``hold_state(model).x``)
    controller : callable (t, x (n,)) → u (6,), the actuator's inputs (or N with
        ``mode="force"``)
    rate : control rate, Hz (> 0); duration : s (> 0)
    """
    if not (np.isfinite(rate) and rate > 0):
        raise SimulationError(f"rate must be a positive frequency in Hz, got {rate!r}")
    if not (np.isfinite(duration) and duration > 0):
        raise SimulationError(f"duration must be positive, got {duration!r} s")
    x = np.asarray(x0, dtype=float).reshape(-1)
    nx = len(dp.derived_of(model).state_names) if dp.uses_derived(model, mode) else 19
    if x.size != nx:
        raise StateError(f"x0 must have {nx} entries (the model's states), got {x.size}")
    period = 1.0 / rate
    n = int(np.ceil(duration * rate - 1e-9))
    ts, ys, us = [0.0], [_augmented(x, nx)], []
    h, J = min(1e-6, period), None
    total: dict = {}
    status = 0
    for k in range(n):
        t, t_next = k * period, min((k + 1) * period, duration)
        u = np.asarray(controller(t, ys[-1][:nx].copy()), dtype=float).reshape(-1)
        if u.shape != (6,) or not np.all(np.isfinite(u)):
            raise SimulationError(f"controller returned {u!r} at t = {t:.6f} s (six finite values)")
        r = integrate(
            model, ys[-1], u, (t, t_next), mode=mode, rtol=rtol, atol=atol, first_step=h,
            stroke=stroke, jac0=J,
        )  # fmt: skip
        for key, v in r.stats.items():
            total[key] = total.get(key, 0) + v
        h, J = max(min(r.h_next, period), 1e-12), r.jac
        us.append(u)
        ts.append(float(r.t[-1]))
        ys.append(r.y[-1].copy())
        if r.status != 0:
            status = r.status
            break
    Y = np.array(ys)
    return ClosedLoopRun(np.array(ts), Y[:, :nx], Y[:, nx:], np.array(us), status, total)
