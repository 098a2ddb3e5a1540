"""Time-domain simulation of a dynamic model: :func:`simulate`.

The run integrates the model's 19 states (:mod:`hexadyn.dynamics.model`) plus two energy
states, the input energy E_in = ∫ P_in dt and the dissipated energy E_diss = ∫ P_diss dt (J),
so every result carries its power balance. Voltage mode drives the armatures with six
voltages (V), force mode the legs with six forces (N; the currents stay frozen).

Integration paths (``method``):

* ``"compiled"`` (default): the compiled Radau IIA of order 5 (Hairer's RADAU5,
  :mod:`hexadyn.simulation.radau5`) on the model's compiled kernels, each input segment in
  one compiled call with the stop events located inside it
  (:mod:`hexadyn.simulation.compiled_path`). It covers the bond-graph model with either leg
  model (:func:`hexadyn.simulation.model_problem.has_kernels`) under schedules that are
  constant or linear between breakpoints (every :mod:`hexadyn.simulation.inputs` schedule
  but a callable); other models or callable inputs run scipy's ``Radau`` instead, the same
  method stepped from Python.
* a :func:`scipy.integrate.solve_ivp` method by name ("Radau", "BDF", "LSODA", "RK45",
  "RK23", "DOP853"), stepped from Python (:mod:`hexadyn.simulation.stepwise`).
* a :class:`~hexadyn.BondGraphModel` whose actuator is a ball screw, a hydraulic cylinder
  or a series compliance (docs/actuators.md) runs in voltage mode on its derived equations
  (:func:`hexadyn.bondgraph.derive`) in the same compiled Radau IIA
  (:mod:`hexadyn.simulation.derived_problem`): the state layout is ``model.state_names``,
  the inputs the actuator's own (``input_names``: motor voltages, valve commands).
* ``fixed_step=h``: a constant step, e.g. the papers' sampling time 1e-4 s ([Y12] §2.3.3):
  ``fixed_method="radau5"`` the compiled Radau IIA at that step, ``"rk4"`` the classical
  explicit Runge–Kutta scheme.

The electrical poles near −Ra/La ≈ −6 640 1/s make the problem stiff, hence the implicit
default. Stop events (:mod:`hexadyn.simulation.events`): a leg leaving its inclusive stroke
(``platform.stroke``), a pose near a singularity (cond K^L above a threshold); a non-finite
state or input and a solver failure end the run too. The result's ``status`` and
``message`` name the time, the leg and the limit; nothing is raised from inside a solver.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from hexadyn.errors import SimulationError
from hexadyn.simulation import arguments as check
from hexadyn.simulation import derived_problem as dp
from hexadyn.simulation.arguments import (
    ENERGY_BALANCE_LIMIT,
    MAX_MEMORY_GIB,
    MAX_OUTPUT_SAMPLES,
    MAX_STEPS,
    MIN_RTOL,
)
from hexadyn.simulation.compiled_path import run_compiled
from hexadyn.simulation.events import Events
from hexadyn.simulation.inputs import linear_piece
from hexadyn.simulation.model_problem import (
    has_kernels,
    model_jacobian,
    model_rhs,
    run_data,
    status_text,
)
from hexadyn.simulation.result import SimulationResult, StopEvent
from hexadyn.simulation.run_record import Recorder, RunFailure
from hexadyn.simulation.signals import build_result
from hexadyn.simulation.stepwise import SOLVERS, AugmentedProblem, run_rk4, run_scipy

__all__ = [
    "ENERGY_BALANCE_LIMIT",
    "MAX_MEMORY_GIB",
    "MAX_OUTPUT_SAMPLES",
    "MAX_STEPS",
    "METHODS",
    "MIN_RTOL",
    "simulate",
]

#: the adaptive methods by name: the compiled Radau IIA and scipy's solvers
METHODS = ("compiled", *SOLVERS)


def _progress_bar(t0: float, t1: float):
    try:
        from tqdm.auto import tqdm
    except ImportError:  # pragma: no cover - tqdm is optional
        return None
    total = int(round(1e3 * (t1 - t0)))
    return tqdm(total=total, unit="ms", desc="simulating (simulated ms)", leave=False)


def _not_compiled_reason(model) -> str:
    if not has_kernels(model):
        return f"the model is a {type(model).__name__}, not a BondGraphModel"
    return "the inputs are a callable (not constant or linear between breakpoints)"


def _stroke_excursion(found: list[StopEvent]) -> str:
    """The message tail of a run that went on past the stroke (``stop_at_stroke=False``): the
    first crossing recorded, or "" if the legs stayed inside their strokes."""
    for ev in found:
        if ev.kind in ("stroke_min", "stroke_max"):
            return f"; {ev} and the run went on outside the stroke (not stopped there)"
    return ""


def _check_energy_balance(res: SimulationResult, bound: float) -> None:
    """Mark ``res`` failed (status −1) when its relative power balance is NaN or above
    ``bound``. Round-off of the stored energy (10·eps·|E|) is allowed on top, so that a run
    in which no energy moves (a hold at rest) is not judged by 1e-16 / 1e-16."""
    balance = res.energy_balance()
    e = res.energy
    scale = max(
        abs(e["input"][-1]), abs(e["dissipated"][-1]), abs(e["stored"][-1] - e["stored"][0])
    )
    floor = 10 * np.finfo(float).eps * max(np.max(np.abs(e["stored"])), scale)
    residual = abs(res.energy_residual()[-1])
    if np.isfinite(balance) and residual <= bound * scale + floor:
        return
    res.events.append(StopEvent("energy_balance", float(res.t[-1]), terminal=True))
    res.status = -1
    res.message = (
        f"failed: relative energy balance error {balance:.2e} exceeds {bound:g}: the "
        f"integration is not to be trusted (outcome: {res.message})"
    )


def simulate(
    model,
    x0: ArrayLike,
    inputs: Any,
    t_span: float | tuple[float, float],
    *,
    mode: str = "voltage",
    method: str = "compiled",
    rtol: float = 1e-8,
    atol: float = 1e-10,
    max_step: float = np.inf,
    first_step: float | None = None,
    fixed_step: float | None = None,
    fixed_method: str = "radau5",
    t_eval: ArrayLike | None = None,
    n_points: int | None = None,
    stop_at_stroke: bool = True,
    stop_at_singularity: bool = True,
    singular_condition: float = 1e6,
    check_workspace: bool = True,
    progress: bool = False,
    description: str = "",
    energy_tolerance: float | None = None,
    max_memory: float | None = MAX_MEMORY_GIB,
    max_steps: float | None = MAX_STEPS,
) -> SimulationResult:
    """Integrate the model from ``x0`` under ``inputs`` over ``t_span``.

    Parameters
    ----------
    model : BondGraphModel
        Provides ``platform``, ``rhs(t, x, u)`` / ``rhs_force(t, x, F)``, ``energy(x)``,
        ``power(x, u)`` and (optional, used by implicit solvers) ``jacobian(t, x, u)``; a
        BondGraphModel runs on its compiled kernels instead.
    x0 : (n,) initial state in the layout ``model.state_names`` (19 entries for the linear
        motor, :mod:`hexadyn.dynamics.model`; e.g. ``model.state(pose)``, at rest with the
        holding currents); for another actuator in voltage mode its own layout, e.g.
        ``hold_state(model, pose).x`` (:func:`hexadyn.simulation.hold.hold_state`); in force
        mode always the 19 entries.
    inputs : constant (6,), an :class:`~hexadyn.simulation.inputs.InputSchedule`, a callable
        ``u(t, x)`` or a CSV path. Voltage mode: the actuator's inputs (motor voltages, V;
        a cylinder's valve commands x_v in [−1, 1]); force mode: leg forces, N.
    t_span : float or (t0, t1), s. A single number is the duration from t = 0.
    mode : {"voltage", "force"}: "voltage" drives the actuators by their inputs; "force"
        drives the legs' ports by forces (the actuator replaced by a force source: the
        compiled model's force mode, whatever the actuator)
    method : "compiled" (default; the compiled Radau IIA where it applies, else scipy's
        Radau: module docstring) or a :func:`scipy.integrate.solve_ivp` method name.
    rtol, atol : tolerances (relative; absolute in state units), for the energy states too.
        On every path they are the local error tolerances, as for scipy's Radau: the
        compiled Radau IIA undoes radau5.f's own map (rtol → 0.1·rtol^(2/3)) so that equal
        tolerances mean equal accuracy.
    max_step, first_step : s, the largest and the first step.
    fixed_step : s, optional: integrate with this constant step instead, with
        ``fixed_method`` "radau5" (compiled Radau IIA, implicit, order 5, L-stable; a
        BondGraphModel with non-callable inputs) or "rk4" (explicit, stable only for
        h·|λ| ≤ 2.785: at h = 1e-4 s the electrical poles give 0.67; a longer step is
        refused up front, naming h, the pole Ra/La and the limit).
    t_eval : (M,) output times, s, or ``n_points``: M equally spaced output times. Default:
        the integrator's own steps.
    stop_at_stroke : stop when a leg leaves its inclusive stroke ``platform.stroke``; False
        records the first crossing in ``result.events`` and runs on.
    stop_at_singularity : stop when cond(K^L) exceeds ``singular_condition`` (else record).
    check_workspace : raise :class:`~hexadyn.WorkspaceError` if x0 is outside the workspace.
    progress : show a tqdm progress bar over simulated time (stderr).
    description : a title kept in the result.
    energy_tolerance : the largest relative power-balance error
        (:meth:`SimulationResult.energy_balance`) of a run that counts as finished or
        stopped; above it, or NaN, the run is reported as failed (status −1, the message
        names the balance). None (default): max(1e-6, 100·rtol) for adaptive runs, 1e-3
        for fixed steps (they control no error; the bound catches instability); ``inf``
        accepts any balance.
    max_memory : GiB, the most result arrays the run may allocate (default 2; about
        800 B per output sample); a larger request is refused before the run, naming the
        estimate. None: no bound.
    max_steps : the most fixed steps a run may take (default 1e8), whatever ``n_points``
        or ``t_eval`` thin the output to. None: no bound.

    Returns
    -------
    SimulationResult
        Time-first arrays, ``status`` (0 end reached, 1 event, −1 failure) and ``message``.

    Raises
    ------
    StateError, SimulationError, ParameterError, WorkspaceError
        Bad arguments, up front (wrong number of inputs, non-finite values, non-positive
        duration, unknown method, x0 outside the workspace). Problems during the run are
        reported in the result instead.

    Examples
    --------
    >>> import hexadyn as hd
    >>> model = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> x0 = model.state(model.platform.home)      # at rest, holding currents
    >>> res = simulate(model, x0, [3.662] * 6, 0.05, n_points=6)
    >>> res.message
    'reached the end of the run at t = 0.050000 s'
    >>> res.t.shape, res.leg_lengths.shape
    ((6,), (6, 6))
    >>> bool(res.energy_balance() < 1e-9)
    True
    """
    wall0 = time.perf_counter()
    t0, t1 = check.time_span(t_span)
    derived = dp.derived_of(model) if dp.uses_derived(model, mode) else None
    x0 = check.initial_state(x0, None if derived is None else derived.state_names)
    schedule = check.schedule_for(inputs, mode, t0, t1, x0)
    if derived is not None:
        check.valve_commands(schedule, derived.input_names, t0, t1, x0)
    if mode == "voltage" and hasattr(model.params, "require_motor") and derived is None:
        model.params.require_motor("simulate(mode='voltage')")
    check.solver_settings(
        method, rtol, atol, max_step, first_step, fixed_step, fixed_method, t0, t1, METHODS
    )
    if fixed_step is not None:
        check.explicit_step_stable(model, fixed_step, fixed_method, mode)
    balance_bound = check.energy_bound(energy_tolerance, rtol, fixed_step)
    cond_limit = check.condition_limit(singular_condition)
    if check_workspace:
        check.start_in_workspace(
            model,
            x0,
            stop_at_stroke=stop_at_stroke,
            stop_at_singularity=stop_at_singularity,
            cond_limit=cond_limit,
        )
    t_out = check.output_times(t_eval, n_points, t0, t1, fixed_step)
    check.step_count(t0, t1, fixed_step, max_steps)
    check.run_size(t_out, t0, t1, fixed_step, max_memory)

    breaks = sorted(b for b in schedule.breakpoints if t0 < b < t1)
    segments = list(zip([t0, *breaks], [*breaks, t1], strict=True))
    pieces = [linear_piece(schedule, a, b) for a, b in segments]
    kernels = has_kernels(model)
    compiled = kernels and all(p is not None for p in pieces)
    if fixed_step is not None and fixed_method == "radau5" and not compiled:
        raise SimulationError(
            "fixed_method='radau5' runs the compiled Radau IIA, which covers the "
            "BondGraphModel under inputs that are constant or linear between breakpoints; "
            f"here {_not_compiled_reason(model)}: use fixed_method='rk4'"
        )
    stroke = model.platform.stroke
    if derived is None:
        data = run_data(model, mode, stroke=stroke, cond_limit=cond_limit)
        problem = (model_rhs, model_jacobian, status_text, len(x0))
    else:
        data = dp.pack(derived, model.platform, stroke=stroke, cond_limit=cond_limit)
        problem = (dp.derived_rhs, dp.derived_jacobian, dp.status_text, len(x0))
    events = Events(data, stroke, stop_at_stroke, stop_at_singularity, cond_limit)
    rec = Recorder(t0, np.concatenate([x0, [0.0, 0.0]]), t_out, None)
    if fixed_step is not None:
        label = f"fixed-step {fixed_method}, h = {fixed_step:g} s"
    elif method == "compiled" and compiled:
        label = f"compiled Radau IIA (rtol {rtol:g}, atol {atol:g})"
    else:
        method = "Radau" if method == "compiled" else method
        label = f"{method} (rtol {rtol:g}, atol {atol:g})"

    status, message = 0, f"reached the end of the run at t = {t1:.6f} s"
    if progress:
        rec.bar = _progress_bar(t0, t1)
    try:
        if compiled and (method == "compiled" if fixed_step is None else fixed_method == "radau5"):
            tol = {"rtol": rtol, "atol": atol, "max_step": max_step, "first_step": first_step}
            stop = run_compiled(
                data, events, segments, pieces, rec, fixed_step=fixed_step,
                problem=problem[:3], **tol,
            )  # fmt: skip
        else:
            prob = AugmentedProblem(model, schedule, mode, data, kernels, problem)
            if fixed_step is not None:
                stop = run_rk4(prob, events, segments, pieces, rec, h=fixed_step)
            else:
                stop = run_scipy(
                    prob, events, segments, pieces, rec, method=method, rtol=rtol,
                    atol=atol, max_step=max_step, first_step=first_step,
                )  # fmt: skip
        if stop is not None:
            status, message = 1, f"stopped: {stop}"
        elif not stop_at_stroke:
            message += _stroke_excursion(events.found)
    except RunFailure as fail:
        events.found.append(StopEvent(fail.kind, fail.t, fail.leg, terminal=True))
        status, message = -1, f"failed: {fail.message}"
    except Exception as exc:  # a model error deep inside a step (singular matrix, ...)
        events.found.append(StopEvent("error", rec.t))
        status = -1
        message = f"failed after t = {rec.t:.6f} s: {type(exc).__name__}: {exc}"
    finally:
        if rec.bar is not None:
            rec.bar.close()

    T, Y = rec.arrays()
    res = build_result(
        model, schedule, T, Y, mode, status, message, events.found,
        method=label, counts=(rec.nfev, rec.njev, rec.nlu),
        wall=time.perf_counter() - wall0, description=description, derived=derived, data=data,
    )  # fmt: skip
    if res.status >= 0:
        _check_energy_balance(res, balance_bound)
    return res
