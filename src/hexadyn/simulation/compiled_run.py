"""The compiled stiff integrator: :func:`integrate` (numba Radau IIA, order 5).

Choice (issue 10 "Fast integration"), measured on this 2-core VM (`yildiz2012`, 2 s of the
papers' scenarios, no end stops, compiled rhs and exact Jacobian for every integrator;
benchmarks/bench_fast.py; error = |Δt| at 2 s against a rtol 1e-12 reference):

==========================================  ===============================================
integrator (rtol 1e-8, atol 1e-10)           real time factor, scenario 1 | scenarios 2–4
==========================================  ===============================================
scipy solve_ivp Radau                        65 × (4.6e-12 m) | 33–36 × (2e-10 m)
scipy solve_ivp BDF                          103 × (2.2e-9 m) | 70–76 × (2–3e-7 m)
CVODE BDF, scikit-sundae 1.2.0 (callbacks)   806 × (5.7e-9 m) | 658–679 × (5–6e-7 m)
this module: RADAU5 compiled with numba      1 657 × (3.8e-10 m) | 838–879 × (2.2–2.4e-8 m)
==========================================  ===============================================

At equal accuracy the gap is wider: CVODE needs rtol 1e-10 on scenario 1 (1.7e-10 m,
496 ×) and 1e-9 on scenario 2 (3.0e-8 m, 473 ×), so the compiled Radau5 is 1.8–3.2 ×
faster, and only it reaches the issue's ≥ 1 000 × on scenario 1. CVODE pays a Python
callback for every rhs and Jacobian call (~1–2 µs each, as much as the rhs itself).
sundials4py has no wheel for CPython 3.11 on PyPI here; numbalsoda 0.3.4 (LSODA callable
from numba) is an sdist whose build needs a Fortran compiler, so pip cannot install it on a
bare machine. Hence the home-made integrator — Hairer and Wanner's published algorithm
(radau5.f) transcribed, no new dependency beyond numba — checked against ``solve_ivp``
(tests/test_fast_integrate.py: ≤ 1e-8 m over 2 s of each scenario, or up to the stroke stop,
the stroke-stop time, the energy balance).

Scope: the papers' model (papers' legs) with piecewise-constant inputs (the scenarios, steps),
voltage or force mode, the two energy states of :func:`hexadyn.simulation.driver`, the stroke stop
inside the compiled loop. :func:`closed_loop` runs a controller at a fixed rate (zero-order
hold; the plant period by period in compiled code, Jacobian and step size carried over).
Other time-varying inputs go through :func:`hexadyn.simulation.driver`.

Two deliberate departures from radau5.f's defaults, both measured: the Jacobian is reused
while the Newton contraction θ ≤ 0.1 (radau5.f: 0.001; its WORK(3) advice for expensive
Jacobians) — this halves the cost per step — and, because a reused Jacobian can be stale,
Newton exits after one iteration only with a fresh Jacobian (otherwise it measures this
step's contraction first); without that guard a restarted run lost 1e-4 m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.dynamics.compiled import BackendError, FastModel, NumpyModel, compile_model
from hexadyn.errors import SimulationError, StateError

N_AUG = 21
STATUS = {0: "done", 1: "event", 2: "step size too small", 3: "rhs failed", 4: "max steps"}


@dataclass(frozen=True, eq=False)
class CompiledRun:
    """The accepted steps of one compiled run.

    Attributes
    ----------
    t : (m,) s, step ends (the first row is t0; an event row ends the run)
    y : (m, 21) [x (19) | E_in, E_diss (J)] at t
    status : 0 end reached, 1 stroke event, 2 step too small, 3 rhs failed (singular
        K^L, non-finite), 4 too many steps
    event_leg : the leg (1-based) that left its stroke, or None
    stats : dict nfev, njev, nsteps, naccept, nreject, ndec, nsol
    """

    t: NDArray[np.float64]
    y: NDArray[np.float64]
    cont: NDArray[np.float64]
    anchor: NDArray[np.float64]
    status: int
    event_leg: int | None
    stats: dict
    rhs_status: int = 0

    @property
    def message(self) -> str:
        return STATUS.get(self.status, str(self.status))

    def __call__(self, s: float) -> NDArray[np.float64]:
        """y (21,) at time s by the collocation polynomial of the step containing s."""
        t = self.t
        if not (t[0] <= s <= t[-1]):
            raise SimulationError(f"t = {s} s is outside the run ({t[0]}, {t[-1]}) s")
        k = int(np.searchsorted(t, s, side="left"))
        if k == 0:
            return self.y[0].copy()
        x, hold = self.anchor[k]
        c = self.cont[k]
        r = (s - x) / hold
        from hexadyn.simulation.model_radau5 import C1M1, C2M1

        return c[0] + r * (c[1] + (r - C2M1) * (c[2] + (r - C1M1) * c[3]))


def _fast(model) -> FastModel:
    if isinstance(model, NumpyModel):
        raise BackendError("the compiled integrator needs the compiled model, got a NumpyModel")
    fm = compile_model(model, backend="auto")
    if not isinstance(fm, FastModel):
        raise BackendError(
            "the compiled integrator needs numba and the papers' leg model "
            "(pip install 'hexadyn[fast]')"
        )
    return fm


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
    max_steps: int = 1_000_000,
    _jac: NDArray | None = None,
) -> CompiledRun:
    """Integrate the model under a constant input from t0 to t1 in one compiled call.

    Parameters
    ----------
    model : BondGraphModel (papers' legs) or its FastModel
    y0 : (19,) model state or (21,) with the two energy states (J)
    u : (6,) voltages (V) or leg forces (N, ``mode="force"``), constant over the span
    t_span : (t0, t1), s
    rtol, atol : tolerances as for ``solve_ivp`` (transformed internally as radau5.f does)
    stroke : True: stop where a leg leaves ``platform.stroke`` (inclusive); (6, 2) m: those
        limits; None/False: no stop

    Returns
    -------
    CompiledRun
    """
    from hexadyn.simulation import model_radau5 as _radau

    fm = _fast(model)
    y = np.asarray(y0, dtype=float).reshape(-1)
    if y.size == 19:
        y = np.concatenate([y, [0.0, 0.0]])
    if y.size != N_AUG or not np.all(np.isfinite(y)):
        raise StateError(f"y0 must be 19 or 21 finite values, got {np.asarray(y0).shape}")
    u = np.ascontiguousarray(u, dtype=float).reshape(-1)
    if u.shape != (6,) or not np.all(np.isfinite(u)):
        raise StateError(f"u must be six finite values, got {u}")
    t0, t1 = (float(v) for v in t_span)
    if not t1 > t0:
        raise SimulationError(f"t_span must be increasing, got ({t0}, {t1})")
    if not (rtol > 0 and atol > 0):
        raise SimulationError(f"rtol and atol must be positive, got {rtol}, {atol}")
    if mode not in ("voltage", "force"):
        raise SimulationError(f"mode must be 'voltage' or 'force', got {mode!r}")
    if stroke is True:
        lim = fm.platform.stroke
    elif stroke is None or stroke is False:
        lim = None
    else:
        lim = np.asarray(stroke, dtype=float).reshape(6, 2)
    use = lim is not None
    lim = np.ascontiguousarray(lim if use else np.zeros((6, 2)), dtype=float)
    stats = np.zeros(9)
    Jio = np.zeros((N_AUG, N_AUG)) if _jac is None else _jac
    have = _jac is not None and bool(np.any(_jac))
    T, Y, C, A, st, leg = _radau.radau5(
        y,
        t0,
        t1,
        u,
        fm._data,
        int(mode == "force"),
        float(rtol),
        float(atol),
        float(first_step),
        float(min(max_step, t1 - t0)),
        lim,
        use,
        int(max_steps),
        stats,
        Jio,
        have,
    )
    names = ("nfev", "njev", "nsteps", "naccept", "nreject", "ndec", "nsol")
    return CompiledRun(
        T,
        Y,
        C,
        A,
        int(st),
        int(leg) + 1 if st == 1 else None,
        {k: int(v) for k, v in zip(names, stats[:7], strict=True)} | {"h_next": float(stats[8])},
        int(stats[7]),
    )


def _step_interp(cont: NDArray, x: float, hold: float, t_new: float, y_new: NDArray):
    from hexadyn.simulation.model_radau5 import C1M1, C2M1

    def interp(s: float) -> NDArray[np.float64]:
        if s == t_new:
            return y_new
        r = (s - x) / hold
        return cont[0] + r * (cont[1] + (r - C2M1) * (cont[2] + (r - C1M1) * cont[3]))

    return interp


def simulate_stepper(prob, rtol: float, atol: float, max_step: float, first_step: float | None):
    """The stepper protocol of :func:`hexadyn.simulation.driver` (``method="compiled"``) over the
    compiled Radau5: per input segment (a, b] one compiled run, whose accepted steps are
    yielded as (t_old, y_old, t_new, y_new, interp) with the collocation polynomial as
    ``interp``, so that simulate's own event location, output sampling and result apply.

    ``prob`` is simulate's problem: ``model`` (a :class:`FastModel`), ``u(t, y)``, ``mode``,
    ``nfev``, ``njev``. The inputs must be constant on each segment (Constant, Step,
    Piecewise schedules); simulate checks that before it builds this stepper.

    :func:`hexadyn.simulation.driver` itself no longer steps through this generator: its compiled
    path (``simulate._compiled_loop``) takes each segment's :class:`CompiledRun` whole and
    checks the events on the step grid in one vectorised pass (the per-step Python event
    checks cost ~16 ms a run). Kept as the step-by-step protocol for callers of the stepper.
    """
    from hexadyn.simulation.driver import _SolverFailure

    fm = prob.model
    if not isinstance(fm, FastModel):
        raise BackendError("method='compiled' needs the compiled model (numba)")
    h0 = 1e-6 if first_step is None else float(first_step)

    def run(a, y, b, state):
        u = np.array(prob.u(0.5 * (a + b), y), dtype=float)
        r = integrate(
            fm,
            y,
            u,
            (a, b),
            mode=prob.mode,
            rtol=rtol,
            atol=atol,
            first_step=min(h0, b - a),
            max_step=max_step,
            stroke=None,
        )
        prob.nfev += r.stats["nfev"]
        prob.njev += r.stats["njev"]
        state["nlu"] = state.get("nlu", 0) + 2 * r.stats["ndec"]
        for k in range(1, len(r.t)):
            x, hold = r.anchor[k]
            yield (
                float(r.t[k - 1]),
                r.y[k - 1],
                float(r.t[k]),
                r.y[k],
                _step_interp(r.cont[k], float(x), float(hold), float(r.t[k]), r.y[k]),
            )
        if r.status not in (0, 1):
            detail = f" (rhs status {r.rhs_status})" if r.rhs_status else ""
            raise _SolverFailure("compiled Radau5", float(r.t[-1]), r.message + detail)

    return run


@dataclass(frozen=True, eq=False)
class ClosedLoopRun:
    """A fixed-rate closed-loop run (zero-order hold).

    Attributes
    ----------
    t : (K + 1,) s, the control instants t0 + k/rate (the last one the end or the stop)
    x : (K + 1, 19) states at t (the two energy states in ``energy`` (K + 1, 2): E_in,
        E_diss, J)
    u : (K, 6) the inputs held over [t_k, t_k+1), V or N
    status, event_leg, message : as :class:`CompiledRun` (of the last period)
    stats : summed over the periods
    """

    t: NDArray[np.float64]
    x: NDArray[np.float64]
    energy: NDArray[np.float64]
    u: NDArray[np.float64]
    status: int
    event_leg: int | None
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
    (zero-order hold, as a digital controller at ``rate`` Hz), the plant integrated by the
    compiled Radau5 period by period; the Jacobian and the step size carry over between
    periods, so a period costs about one LU pair and one or two steps.

    Parameters
    ----------
    model : BondGraphModel (papers' legs) or its FastModel
    x0 : (19,) initial state
    controller : callable (t, x (19,)) → u (6,), V (or N with ``mode="force"``)
    rate : control rate, Hz (> 0)
    duration : s (> 0)

    Returns
    -------
    ClosedLoopRun
    """
    fm = _fast(model)
    if not (np.isfinite(rate) and rate > 0):
        raise SimulationError(f"rate must be a positive frequency in Hz, got {rate!r}")
    if not (np.isfinite(duration) and duration > 0):
        raise SimulationError(f"duration must be positive, got {duration!r} s")
    x = np.asarray(x0, dtype=float).reshape(-1)
    if x.size != 19:
        raise StateError(f"x0 must have 19 entries, got {x.size}")
    period = 1.0 / rate
    n = int(np.ceil(duration * rate - 1e-9))
    ts = [0.0]
    ys = [np.concatenate([x, [0.0, 0.0]])]
    us = []
    J = np.zeros((N_AUG, N_AUG))
    h = min(1e-6, period)
    total: dict = {}
    status, leg = 0, None
    for k in range(n):
        t, t_next = k * period, min((k + 1) * period, duration)
        y = ys[-1]
        u = np.asarray(controller(t, y[:19].copy()), dtype=float).reshape(-1)
        if u.shape != (6,) or not np.all(np.isfinite(u)):
            raise SimulationError(f"controller returned {u!r} at t = {t:.6f} s (six finite values)")
        r = integrate(
            fm, y, u, (t, t_next), mode=mode, rtol=rtol, atol=atol, first_step=h,
            stroke=stroke, _jac=J,
        )  # fmt: skip
        for key, v in r.stats.items():
            if key != "h_next":
                total[key] = total.get(key, 0) + v
        h = max(min(r.stats["h_next"], period), 1e-12)
        us.append(u)
        ts.append(float(r.t[-1]))
        ys.append(r.y[-1].copy())
        if r.status != 0:
            status, leg = r.status, r.event_leg
            break
    Y = np.array(ys)
    return ClosedLoopRun(np.array(ts), Y[:, :19], Y[:, 19:], np.array(us), status, leg, total)
