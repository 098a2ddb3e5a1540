"""The step-by-step integration paths of :func:`hexadyn.simulate`: scipy's solvers
(``method="Radau"``, ``"BDF"``, ``"LSODA"``, ``"RK45"``, ``"RK23"``, ``"DOP853"``) and the
classical fixed-step Runge–Kutta scheme (``fixed_method="rk4"``).

Each step is taken from Python; the stop events are checked once per accepted step with the
compiled event kernel (:mod:`hexadyn.simulation.events`) and a crossing is located on the
step's interpolant. :class:`AugmentedProblem` gives the solvers dy/dt and its Jacobian:
the compiled kernels of :mod:`hexadyn.simulation.model_problem` where the model has them,
else the model's own ``rhs`` / ``rhs_force``, ``power`` and ``jacobian``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import integrate

from hexadyn.dynamics.model import N_STATE, TWIST
from hexadyn.simulation import problem_data as pd
from hexadyn.simulation.events import Events
from hexadyn.simulation.inputs import LinearPiece
from hexadyn.simulation.model_problem import model_jacobian, model_rhs, status_text
from hexadyn.simulation.run_record import Recorder, RunFailure

#: scipy's solvers by name
SOLVERS: dict[str, type] = {
    "Radau": integrate.Radau,
    "BDF": integrate.BDF,
    "LSODA": integrate.LSODA,
    "RK45": integrate.RK45,
    "RK23": integrate.RK23,
    "DOP853": integrate.DOP853,
}
#: the solvers that take a Jacobian
IMPLICIT = {"Radau", "BDF", "LSODA"}
_POWER_NAMES = ("input", "resistive", "friction", "dissipation")


def model_parts(obj: Any, names) -> list[float]:
    """Named parts of a model's Energy / Power (a namedtuple, dataclass, dict or tuple)."""
    if isinstance(obj, dict):
        return [float(obj[n]) for n in names]
    if all(hasattr(obj, n) for n in names):
        return [float(getattr(obj, n)) for n in names]
    return [float(v) for v in list(obj)[: len(names)]]


def model_powers(model, x: NDArray, u: NDArray, mode: str) -> list[float]:
    """[input, resistive, friction, dissipation] (W) of a model evaluated from Python: its
    ``power(x, u)`` in voltage mode; in force mode P_in = Σ F_i L̇_i and the friction power
    (the currents are frozen, no resistive loss)."""
    if mode == "voltage":
        return model_parts(model.power(x, u), _POWER_NAMES)
    fric = model_parts(model.power(x, np.zeros(6)), _POWER_NAMES)[2]
    Ldot = model.platform.jacobian(model.pose_of(x)) @ x[TWIST]
    return [float(u @ Ldot), 0.0, fric, fric]


class AugmentedProblem:
    """dy/dt (n + 2,) and ∂(dy/dt)/∂y (n + 2, n + 2) of a run (n = 19 for the compiled
    model, the derived model's state count else), for solvers stepping from Python.

    Parameters
    ----------
    model : the model (compiled kernels where ``kernels``, else its Python methods)
    schedule : the InputSchedule
    mode : "voltage" or "force"
    data : the run's data vector (:mod:`hexadyn.simulation.problem_data`)
    kernels : evaluate with :func:`model_rhs` / :func:`model_jacobian`
    problem : (rhs, jacobian, status text, n_state) of the compiled functions, default the
        compiled model's; a derived model's from :mod:`hexadyn.simulation.derived_problem`
    """

    def __init__(self, model, schedule, mode: str, data: NDArray, kernels: bool, problem=None):
        self.model, self.schedule, self.mode = model, schedule, mode
        self.data, self.kernels = data, kernels
        rhs, jac, text, n = problem or (model_rhs, model_jacobian, status_text, N_STATE)
        self._rhs, self._jac, self._text, self.n_state = rhs, jac, text, n
        self.rhs = model.rhs_force if mode == "force" else model.rhs
        self.has_jacobian = kernels or (
            callable(getattr(model, "jacobian", None)) and mode == "voltage"
        )
        self.piece: LinearPiece | None = None
        self.seg_end = math.inf

    def begin_segment(self, b: float, piece: LinearPiece | None, last: bool) -> None:
        """Integrate up to the breakpoint b (s) next: the schedule is evaluated at its left
        limit there, so a step at b never leaks into this segment."""
        self.seg_end = math.inf if last else b
        self.piece = piece
        if piece is not None:
            pd.set_piece(self.data, piece)

    def u(self, t: float, y: NDArray) -> NDArray:
        """The checked input (6,) at (t, y) of a schedule evaluated from Python."""
        if t >= self.seg_end:
            t = math.nextafter(self.seg_end, -math.inf)
        u = np.asarray(self.schedule(t, y[: self.n_state]), dtype=float)
        if u.shape != (6,):
            raise RunFailure(
                "error", t, f"input returned shape {u.shape} at t = {t:.6f} s, expected six values"
            )
        if not math.isfinite(u.sum()):
            k = int(np.flatnonzero(~np.isfinite(u))[0])
            raise RunFailure(
                "non-finite",
                t,
                f"non-finite input {u[k]} on leg {k + 1} at t = {t:.6f} s",
                leg=k + 1,
            )
        return u

    def _kernel_failure(self, t: float, y: NDArray, status: int) -> RunFailure:
        bad = np.flatnonzero(~np.isfinite(y[: self.n_state]))
        if bad.size:
            return RunFailure(
                "non-finite", t, f"the state became non-finite (entry {bad[0]}) at t = {t:.6f} s"
            )
        return RunFailure("error", t, f"{self._text(status)} at t = {t:.6f} s")

    def f(self, t: float, y: NDArray) -> NDArray:
        """[dx/dt (n), P_in, P_diss] (n + 2,)."""
        out = np.empty(self.n_state + 2)
        if self.kernels:
            if self.piece is None:
                pd.set_input(self.data, self.u(t, y))
            try:
                st = self._rhs(t, y, self.data, out)
            except TypeError:  # a strided view (a solver's finite differences)
                st = self._rhs(t, np.ascontiguousarray(y), self.data, out)
            if st:
                raise self._kernel_failure(t, y, st)
            return out
        if not math.isfinite(y.sum()):
            k = int(np.flatnonzero(~np.isfinite(y))[0])
            raise RunFailure(
                "non-finite", t, f"the state became non-finite (entry {k}) at t = {t:.6f} s"
            )
        x = y[:N_STATE]
        u = self.u(t, y)
        out[:N_STATE] = self.rhs(t, x, u)
        p = model_powers(self.model, x, u, self.mode)
        out[pd.E_IN], out[pd.E_DISS] = p[0], p[3]
        if not math.isfinite(out.sum()):
            raise RunFailure(
                "non-finite", t, f"the model returned non-finite derivatives at t = {t:.6f} s"
            )
        return out

    def jac(self, t: float, y: NDArray) -> NDArray:
        """The Jacobian (n + 2, n + 2): the model's n × n block; the energy rows and columns are
        zero (quadrature states: they feed nothing back)."""
        J = np.zeros((self.n_state + 2, self.n_state + 2))
        if self.kernels:
            if self.piece is None:
                pd.set_input(self.data, self.u(t, y))
            st = self._jac(t, y, self.data, J)
            if st:
                raise self._kernel_failure(t, y, st)
            return J
        J[:N_STATE, :N_STATE] = self.model.jacobian(t, y[:N_STATE], self.u(t, y))
        return J


def _dense(solver) -> Any:
    """The interpolant of the solver's last step, (k,) → (k, 21), exact at its end."""
    sol = solver.dense_output()
    t_new, y_new = solver.t, solver.y

    def interp(s):
        if np.ndim(s) == 0:
            return y_new if s == t_new else sol(s)
        out = sol(s).T
        out[s == t_new] = y_new
        return out

    return interp


def _check_step(events: Events, rec: Recorder, g_old, t_old, t_new, y_new, interp_of):
    """Events of the step (t_old, t_new]: returns (g_new, the terminal StopEvent or None);
    on a terminal event the stop point is recorded."""
    g_new = events.values(t_new, y_new)
    if g_new[0] >= 0.0 and g_new[1] >= 0.0:
        return g_new, None
    crossed = events.crossed(g_old, g_new)
    if not crossed:
        return g_new, None
    interp = interp_of()
    for te, k in events.crossings_in_step(g_old, g_new, interp, t_old, t_new):
        ye = interp(te)
        ev = events.add(k, te, ye)
        if ev is not None:
            rec.sample(te, interp)
            rec.step(te, ye)
            return g_new, ev
    return g_new, None


def run_scipy(prob, events, segments, pieces, rec, *, method, rtol, atol, max_step, first_step):
    """Integrate the segments with scipy's solver ``method``; returns the terminal StopEvent
    or None. Raises RunFailure when the solver gives up."""
    cls = SOLVERS[method]
    for n, ((a, b), piece) in enumerate(zip(segments, pieces, strict=True)):
        prob.begin_segment(b, piece, n == len(segments) - 1)
        kw: dict[str, Any] = {"rtol": rtol, "atol": atol, "max_step": max_step}
        if first_step is not None:
            kw["first_step"] = min(first_step, b - a)
        if method in IMPLICIT and prob.has_jacobian:
            kw["jac"] = prob.jac
        solver = cls(prob.f, a, rec.y, b, **kw)
        g_old = events.values(a, rec.y)
        while solver.status == "running":
            t_old = solver.t
            msg = solver.step()
            if solver.status == "failed":
                raise RunFailure(
                    "solver",
                    solver.t,
                    f"the {method} solver stopped at t = {solver.t:.6f} s: {msg}",
                )
            t_new, y_new = solver.t, solver.y
            g_old, stop = _check_step(
                events, rec, g_old, t_old, t_new, y_new, lambda s=solver: _dense(s)
            )
            if stop is not None:
                _count(rec, solver)
                return stop
            if rec.wants(t_new):
                rec.sample(t_new, _dense(solver))
            rec.step(t_new, y_new)
            rec.show_progress()
        _count(rec, solver)
    return None


def _count(rec: Recorder, solver) -> None:
    rec.nfev += int(solver.nfev)
    rec.njev += int(getattr(solver, "njev", 0))
    rec.nlu += int(getattr(solver, "nlu", 0))


def _rk4(f, t: float, y: NDArray, h: float) -> NDArray:
    """One classical Runge–Kutta step of length h from (t, y)."""
    k1 = f(t, y)
    k2 = f(t + h / 2, y + h / 2 * k1)
    k3 = f(t + h / 2, y + h / 2 * k2)
    k4 = f(t + h, y + h * k3)
    return y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def run_rk4(prob, events, segments, pieces, rec, *, h: float):
    """Fixed steps of length h (s) from each segment start, the last one ending on the
    segment end; a crossing is located on partial steps from the step's start (the scheme
    itself). Returns the terminal StopEvent or None."""
    for n, ((a, b), piece) in enumerate(zip(segments, pieces, strict=True)):
        prob.begin_segment(b, piece, n == len(segments) - 1)
        nsteps = max(1, int(math.ceil((b - a) / h - 1e-9)))
        t, y = a, rec.y
        g_old = events.values(t, y)
        for k in range(nsteps):
            t_new = a + (k + 1) * h if k < nsteps - 1 else b
            y_new = _rk4(prob.f, t, y, t_new - t)
            rec.nfev += 4

            def interp(s, t=t, y=y, t_new=t_new, y_new=y_new):
                if np.ndim(s) > 0:
                    return np.array([interp(float(v)) for v in s])
                if s >= t_new:
                    return y_new
                return y if s <= t else _rk4(prob.f, t, y, s - t)

            g_old, stop = _check_step(events, rec, g_old, t, t_new, y_new, lambda ip=interp: ip)
            if stop is not None:
                return stop
            rec.sample(t_new, interp)
            rec.step(t_new, y_new)
            t, y = t_new, y_new
        rec.show_progress()
    return None
