"""The up-front checks of :func:`hexadyn.simulate`'s arguments.

Everything a run can know before it starts is checked here and raised as a hexadyn error
naming the value (wrong number of inputs, non-finite values, a non-positive duration, an
unknown method, tolerances the solvers cannot honour, output grids too large to hold);
problems during the run are reported in the result instead.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.dynamics.leg_motion import rotation_from_quaternion
from hexadyn.dynamics.model import N_STATE, POS, QUAT
from hexadyn.errors import ParameterError, SimulationError, StateError, WorkspaceError
from hexadyn.pose import Pose
from hexadyn.simulation.inputs import MODES, InputSchedule, TimeSeries, as_input, six_values

#: the most output samples one run may record (t_eval, n_points or fixed steps): 10^7 samples
#: of the 21 recorded signals are already ~1.7 GB of float64
MAX_OUTPUT_SAMPLES = 10**7
#: the smallest relative tolerance the solvers honour (scipy raises it to 100·eps with a warning)
MIN_RTOL = 100 * np.finfo(float).eps
FIXED_METHODS = ("radau5", "rk4")
#: the real-axis stability limit h·|λ| of the classical Runge–Kutta scheme: |R(z)| ≤ 1 on
#: the negative real axis for z ≥ −2.785 (Hairer & Wanner, Solving ODEs II, §IV.2)
RK4_REAL_STABILITY_LIMIT = 2.785
#: the largest relative power-balance error of an adaptive run at rtol ≤ 1e-8 counted as a
#: success (the compiled Radau IIA at the default tolerances stays near 1e-12; an unstable or
#: diverged run is O(1)); looser tolerances get 100·rtol
ENERGY_BALANCE_LIMIT = 1e-6
#: the same for fixed-step runs, which control no error: it catches instability, not
#: inaccuracy (rk4 at the papers' 1e-4 s gives 1e-9 … 1.5e-4 on the scenarios and stroke stops)
FIXED_STEP_BALANCE_LIMIT = 1e-3
#: the default bound on the result arrays one run may allocate, GiB (``max_memory``)
MAX_MEMORY_GIB = 2.0
#: the default bound on the integration steps (or controller samples) of one run
#: (``max_steps``): 10^8 RK4 steps of the compiled loop are minutes of work
MAX_STEPS = 10**8
#: bytes one output sample of :func:`hexadyn.simulate` holds: the 21 recorded signals while
#: it runs, then the result's t, x (19), inputs, pose, twist, leg lengths and rates,
#: currents, voltages, leg forces (6 each), float64 (measured: 624 B for the result)
RESULT_BYTES_PER_SAMPLE = 8 * (21 + 1 + 19 + 8 * 6)


def check_resources(
    what: str,
    *,
    samples: float,
    bytes_per_sample: float,
    steps: float = 0.0,
    max_memory: float | None = MAX_MEMORY_GIB,
    max_steps: float | None = MAX_STEPS,
    memory_option: str = "max_memory=GiB or --max-memory GiB",
    steps_option: str = "max_steps= or --max-steps",
) -> None:
    """Refuse a run before it allocates: ParameterError when ``samples`` × ``bytes_per_sample``
    exceeds ``max_memory`` GiB, or ``steps`` (the work: integration steps or samples)
    exceeds ``max_steps``. The message names the estimate, the limit and the option that
    raises it (``memory_option``, ``steps_option``); None disables a bound."""
    for name, v in (("max_memory", max_memory), ("max_steps", max_steps)):
        if v is not None and not (np.isscalar(v) and v > 0 and not math.isnan(v)):
            raise ParameterError(f"{name} must be > 0 (or None: no bound), got {v!r}")
    gib = float(samples) * float(bytes_per_sample) / 2**30
    if max_memory is not None and gib > max_memory:
        raise ParameterError(
            f"{what}: {float(samples):.3g} samples would need about {gib:.3g} GiB of result "
            f"arrays, more than the limit of {max_memory:g} GiB; shorten the run, sample it "
            f"more coarsely or raise the limit ({memory_option})"
        )
    if max_steps is not None and steps > max_steps:
        raise ParameterError(
            f"{what}: {float(steps):.3g} steps of work, more than the limit of "
            f"{max_steps:.3g}; shorten the run, use a longer step or raise the limit "
            f"({steps_option})"
        )


def energy_bound(energy_tolerance, rtol: float, fixed_step) -> float:
    """The relative power-balance bound of a run: ``energy_tolerance`` if given (> 0; inf
    accepts any balance), else :data:`FIXED_STEP_BALANCE_LIMIT` for a fixed step and
    max(:data:`ENERGY_BALANCE_LIMIT`, 100·rtol) for an adaptive run."""
    if energy_tolerance is None:
        if fixed_step is not None:
            return FIXED_STEP_BALANCE_LIMIT
        return max(ENERGY_BALANCE_LIMIT, 100.0 * float(rtol))
    if not (np.isscalar(energy_tolerance) and energy_tolerance > 0):
        raise ParameterError(
            f"energy_tolerance must be > 0 (inf accepts any balance) or None, got "
            f"{energy_tolerance!r}"
        )
    return float(energy_tolerance)


def time_span(t_span) -> tuple[float, float]:
    """(t0, t1) in s from a duration or a pair; SimulationError unless finite and t1 > t0."""
    if np.isscalar(t_span):
        t0, t1 = 0.0, float(t_span)
    else:
        ts = np.asarray(t_span, dtype=float).reshape(-1)
        if ts.shape != (2,):
            raise SimulationError(f"t_span must be a duration or (t0, t1) in s, got {t_span!r}")
        t0, t1 = float(ts[0]), float(ts[1])
    if not (math.isfinite(t0) and math.isfinite(t1)):
        raise SimulationError(f"t_span must be finite, got ({t0}, {t1}) s")
    if not t1 > t0:
        raise SimulationError(
            f"duration must be positive: t_span = ({t0:.6g}, {t1:.6g}) s gives {t1 - t0:.6g} s"
        )
    return t0, t1


def initial_state(x0: ArrayLike, names: tuple[str, ...] | None = None) -> NDArray[np.float64]:
    """x0 as floats with its quaternion normalised; StateError if it is not a finite state
    with a unit quaternion (to 1e-6). ``names``: the state names of the run's layout (a
    derived model's ``state_names``); None: the compiled model's 19 entries."""
    n = N_STATE if names is None else len(names)
    try:
        x = np.array(x0, dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise StateError(f"x0 must be a numeric state vector of {n} entries") from exc
    if x.size != n:
        layout = (
            "[t(3) | quaternion wxyz(4) | ω(3) | ṫ(3) | i(6)]"
            if names is None
            else f"(model.state_names: {', '.join(names[:2])}, …, {names[-1]})"
        )
        raise StateError(f"x0 must have {n} entries {layout}, got {x.size}")
    bad = np.flatnonzero(~np.isfinite(x))
    if bad.size:
        raise StateError(f"x0[{bad[0]}] = {x[bad[0]]} is not finite")
    n = float(np.linalg.norm(x[QUAT]))
    if abs(n - 1.0) > 1e-6:
        raise StateError(f"x0's quaternion must be a unit quaternion, |q| = {n:.9g}")
    x[QUAT] /= n
    return x


def schedule_for(inputs: Any, mode: str, t0: float, t1: float, x0) -> InputSchedule:
    """The InputSchedule of ``inputs`` for a run over (t0, t1) in ``mode``."""
    if mode not in MODES:
        raise SimulationError(f"mode must be 'voltage' or 'force', got {mode!r}")
    # a CSV path says itself what it holds (V or F columns); the mode must then match
    schedule = as_input(inputs, kind=None if isinstance(inputs, str | Path) else mode)
    if schedule.kind is not None and schedule.kind != mode:
        raise StateError(
            f"the inputs are {schedule.kind}s but mode is {mode!r}; "
            f"pass mode={schedule.kind!r} or other inputs"
        )
    if isinstance(schedule, TimeSeries) and not schedule.hold:
        lo, hi = schedule.times[0], schedule.times[-1]
        if t0 < lo - 1e-12 or t1 > hi + 1e-12:
            raise SimulationError(
                f"{schedule.source}: the series covers {lo:.6g}–{hi:.6g} s but the run needs "
                f"{t0:.6g}–{t1:.6g} s (shorten the duration or pass hold=True)"
            )
    six_values(f"input at t0 = {t0:g} s", schedule(t0, x0))
    return schedule


def valve_commands(schedule: InputSchedule, names: tuple[str, ...], t0: float, t1: float, x0):
    """StateError where a cylinder's valve command (inputs named x_v_i) leaves [−1, 1] at
    the start or at a breakpoint of the schedule (the valve's full opening is ±1)."""
    if not names or not names[0].startswith("x_v"):
        return
    times = [t0, *(b for b in schedule.breakpoints if t0 <= b <= t1)]
    for t in times:
        u = np.asarray(schedule(t, x0), dtype=float)
        k = int(np.argmax(np.abs(u)))
        if abs(u[k]) > 1.0:
            raise StateError(
                f"valve command {names[k]} = {u[k]:.6g} at t = {t:.6g} s is outside [-1, 1] "
                "(±1 is the valve's full opening)"
            )


def solver_settings(
    method: str, rtol, atol, max_step, first_step, fixed_step, fixed_method, t0, t1, methods
) -> None:
    """Check the tolerances, step limits and method names (``methods``: the adaptive ones)."""
    for name, v in (("rtol", rtol), ("atol", atol)):
        if not (np.isscalar(v) and math.isfinite(v) and v > 0):
            raise ParameterError(f"{name} must be a positive number, got {v!r}")
    if rtol < MIN_RTOL:
        raise ParameterError(
            f"rtol = {rtol:g} is below the smallest relative tolerance the solvers honour, "
            f"100·eps = {MIN_RTOL:.3g}; pass rtol ≥ {MIN_RTOL:.3g}"
        )
    if not (np.isscalar(max_step) and not math.isnan(max_step) and max_step > 0):
        raise SimulationError(f"max_step must be a positive number, got {max_step!r}")
    if first_step is not None and not (math.isfinite(first_step) and first_step > 0):
        raise SimulationError(f"first_step must be a positive time in s, got {first_step!r}")
    if fixed_step is None:
        if method not in methods:
            raise SimulationError(
                f"unknown method {method!r}; expected one of {', '.join(methods)} "
                "(or fixed_step=h for a fixed-step run)"
            )
        return
    if not (math.isfinite(fixed_step) and fixed_step > 0):
        raise SimulationError(f"fixed_step must be a positive time in s, got {fixed_step!r}")
    if fixed_step > t1 - t0:
        raise SimulationError(
            f"fixed_step h = {fixed_step:g} s is longer than the run ({t1 - t0:g} s); "
            f"pass h ≤ {t1 - t0:g} s (e.g. 1e-4) or a longer duration"
        )
    if fixed_method not in FIXED_METHODS:
        raise SimulationError(
            f"unknown fixed_method {fixed_method!r}; expected one of {', '.join(FIXED_METHODS)}"
        )


def fastest_electrical_pole(model) -> float | None:
    """|λ| of the fastest electrical pole, max over the legs of Ra/La (1/s), or None for a
    model without armature parameters. The full linearisation's electrical poles lie near
    −Ra/La ([Y12] Table 1: ≈ −6 640 1/s on ``yildiz2012``, Ra/La = 6 667 1/s)."""
    params = getattr(model, "params", None)
    Ra, La = getattr(params, "Ra", None), getattr(params, "La", None)
    if Ra is None or La is None:
        return None
    rate = np.asarray(Ra, dtype=float) / np.asarray(La, dtype=float)
    return float(np.max(rate)) if rate.size else None


def explicit_step_stable(model, h: float, fixed_method: str, mode: str) -> None:
    """SimulationError unless the explicit ``fixed_method``'s step ``h`` keeps h·|λ| of the
    fastest electrical pole inside its real-axis stability limit. The implicit Radau IIA is
    A-stable (no limit); in force mode the currents are frozen (no electrical pole)."""
    if fixed_method != "rk4" or mode != "voltage":
        return
    pole = fastest_electrical_pole(model)
    if pole is None or not h * pole > RK4_REAL_STABILITY_LIMIT:
        return
    raise SimulationError(
        f"fixed_step h = {h:g} s is unstable for rk4: the fastest electrical pole "
        f"|λ| = Ra/La = {pole:.6g} 1/s gives h·|λ| = {h * pole:.4g} > {RK4_REAL_STABILITY_LIMIT} "
        f"(the scheme's stability limit); pass h ≤ {RK4_REAL_STABILITY_LIMIT / pole:.3g} s or "
        "fixed_method='radau5' (A-stable)"
    )


def condition_limit(value) -> float:
    """The singularity event's condition-number limit (> 1)."""
    if not (np.isscalar(value) and math.isfinite(value) and value > 1):
        raise SimulationError(f"singular_condition must be > 1, got {value!r}")
    return float(value)


def output_times(t_eval, n_points, t0: float, t1: float, fixed_step) -> NDArray | None:
    """The requested output times (M,) in s, or None for every step."""
    if t_eval is not None and n_points is not None:
        raise SimulationError("give t_eval or n_points, not both")
    if n_points is not None:
        if int(n_points) < 2:
            raise SimulationError(f"n_points must be ≥ 2, got {n_points}")
        if int(n_points) > MAX_OUTPUT_SAMPLES:
            raise SimulationError(
                f"n_points = {int(n_points):.6g} output samples over {t1 - t0:g} s exceeds the "
                f"limit of {MAX_OUTPUT_SAMPLES:.0e} samples; ask for fewer points"
            )
        return np.linspace(t0, t1, int(n_points))
    if t_eval is not None:
        t_out = np.asarray(t_eval, dtype=float).reshape(-1)
        if t_out.size > MAX_OUTPUT_SAMPLES:
            raise SimulationError(
                f"t_eval has {t_out.size} output times, more than the limit of "
                f"{MAX_OUTPUT_SAMPLES:.0e} samples; ask for fewer times"
            )
        if t_out.size == 0 or np.any(np.diff(t_out) <= 0) or t_out[0] < t0 or t_out[-1] > t1:
            raise SimulationError(
                f"t_eval must be strictly increasing inside t_span = ({t0:g}, {t1:g}) s, got "
                f"{t_out.size} times from {t_out.min() if t_out.size else 'none'} to "
                f"{t_out.max() if t_out.size else 'none'} s"
            )
        return t_out
    if fixed_step is not None and (t1 - t0) / fixed_step > MAX_OUTPUT_SAMPLES:
        raise SimulationError(
            f"a fixed-step run records every step: {t1 - t0:g} s / h = {fixed_step:g} s is "
            f"{(t1 - t0) / fixed_step:.3g} samples, more than the limit of "
            f"{MAX_OUTPUT_SAMPLES:.0e}; pass n_points or t_eval to thin the output"
        )
    return None


def step_count(t0: float, t1: float, fixed_step: float | None, max_steps: float | None) -> None:
    """Refuse (:func:`check_resources`) a fixed-step run of more than ``max_steps`` steps,
    whatever its output is thinned to. Adaptive runs choose their steps themselves."""
    check_resources(
        f"a run over {t1 - t0:g} s" + ("" if fixed_step is None else f" at h = {fixed_step:g} s"),
        samples=0.0,
        bytes_per_sample=RESULT_BYTES_PER_SAMPLE,
        steps=0.0 if fixed_step is None else (t1 - t0) / fixed_step,
        max_memory=None,
        max_steps=max_steps,
    )


def run_size(
    t_out: NDArray | None,
    t0: float,
    t1: float,
    fixed_step: float | None,
    max_memory: float | None,
) -> None:
    """Refuse (:func:`check_resources`) a run whose output (``t_out``, or every fixed step)
    would hold more than ``max_memory`` GiB. The output of an adaptive run without
    ``t_out`` (its own steps) is not known before it runs."""
    if t_out is not None:
        samples = float(t_out.size)
    elif fixed_step is not None:
        samples = (t1 - t0) / fixed_step + 1.0
    else:
        samples = 0.0
    check_resources(
        f"a run over {t1 - t0:g} s",
        samples=samples,
        bytes_per_sample=RESULT_BYTES_PER_SAMPLE,
        max_memory=max_memory,
        max_steps=None,
    )


def start_in_workspace(model, x0, *, stop_at_stroke, stop_at_singularity, cond_limit) -> None:
    """WorkspaceError if x0's pose violates the platform's limits (the stroke ones only when
    the run stops at them) or is near a singularity (cond K^L > cond_limit)."""
    plat = model.platform
    pose0 = Pose.from_matrix(x0[POS], rotation_from_quaternion(x0[QUAT]))
    v = plat.violations(pose0)
    if stop_at_stroke is False:
        v = [e for e in v if not e.kind.startswith("stroke")]
    if v:
        raise WorkspaceError(f"initial state outside the workspace: {v[0]}")
    cond0, _ = plat.singularity(pose0)
    if stop_at_singularity and not cond0 <= cond_limit:
        raise WorkspaceError(
            f"initial state near a singularity: cond(K^L) = {cond0:.3e} > {cond_limit:.1e}"
        )
