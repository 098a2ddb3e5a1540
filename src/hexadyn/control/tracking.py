"""Mechanism-independent tracking machinery: gains and closed-loop runs of Python controllers.

* :func:`design_gains` — PD (or PID) outer-loop gains from a natural frequency ω_n and a
  damping ratio ζ (docs/orthogonal.md): PD K_P = ω_n², K_D = 2ζω_n; PID places the poles of
  (s + ω_n)(s² + 2ζω_n s + ω_n²): K_D = (1 + 2ζ)ω_n, K_P = (1 + 2ζ)ω_n², K_I = ω_n³.
* :func:`pd_error_response` — the analytic error of ë + K_D ė + K_P e = 0, against which an
  exact-model computed-torque run is checked.
* :class:`Controller` — the protocol of a controller with an optional integral state;
  any callable ``u = f(t, y)`` also works.
* :class:`ZeroOrderHold` — marks a controller as sampled at ``rate`` Hz with the output
  held between samples, and optional measurement noise.
* :func:`simulate_closed_loop` — continuous (``solve_ivp``) or sampled (fixed-step RK4 between
  samples) closed loop of ``rhs(t, x, u)`` and a Python controller, one call per evaluation
  (the 3-2-1 platform's runs, plain callables). The Stewart platform's controllers run their
  sampled loops compiled instead (:func:`hexadyn.control.closed_loop.track`).

Results, metrics and figures: :mod:`hexadyn.control.metrics`, :mod:`hexadyn.control.plots`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from hexadyn.errors import HexadynError, ParameterError, SimulationError


# --------------------------------------------------------------------------- gains
@dataclass(frozen=True)
class Gains:
    """Outer-loop gains of v = q̈_d + K_D ė + K_P e + K_I ∫e (same for every coordinate
    unless arrays are given). Units: K_P 1/s², K_D 1/s, K_I 1/s³."""

    kp: float | NDArray[np.float64]
    kd: float | NDArray[np.float64]
    ki: float | NDArray[np.float64] = 0.0
    omega_n: float = float("nan")
    zeta: float = float("nan")

    @property
    def integral(self) -> bool:
        """True when K_I ≠ 0 (the controller then carries ∫e as a state)."""
        return bool(np.any(np.asarray(self.ki) != 0))

    def describe(self) -> str:
        kind = "PID" if self.integral else "PD"
        s = f"{kind}: K_P = {np.round(self.kp, 6)} 1/s², K_D = {np.round(self.kd, 6)} 1/s"
        if self.integral:
            s += f", K_I = {np.round(self.ki, 6)} 1/s³"
        if np.isfinite(self.omega_n):
            s += f" (omega_n = {self.omega_n:g} rad/s, zeta = {self.zeta:g})"
        return s


def design_gains(omega_n: float = 10.0, zeta: float = 1.0, *, integral: bool = False) -> Gains:
    """Gains from ω_n (rad/s) and ζ (docs/orthogonal.md; defaults ω_n = 10, ζ = 1).

    PD: K_P = ω_n², K_D = 2ζω_n (error poles of s² + 2ζω_n s + ω_n²).
    PID: K_D = (1 + 2ζ)ω_n, K_P = (1 + 2ζ)ω_n², K_I = ω_n³ (poles of
    (s + ω_n)(s² + 2ζω_n s + ω_n²); ζ = 1 gives a triple pole at −ω_n).

    Examples
    --------
    >>> design_gains(10.0, 1.0).kp, design_gains(10.0, 1.0).kd
    (100.0, 20.0)
    """
    if not (np.isfinite(omega_n) and omega_n > 0):
        raise ParameterError(f"natural frequency omega_n = {omega_n} rad/s must be > 0")
    if not (np.isfinite(zeta) and zeta > 0):
        raise ParameterError(f"damping ratio zeta = {zeta} must be > 0")
    w, z = float(omega_n), float(zeta)
    if integral:
        return Gains((1 + 2 * z) * w * w, (1 + 2 * z) * w, w**3, w, z)
    return Gains(w * w, 2 * z * w, 0.0, w, z)


def pd_error_response(
    t: ArrayLike, e0: ArrayLike, ed0: ArrayLike, omega_n: float, zeta: float
) -> NDArray[np.float64]:
    """Solution e(t) of ë + 2ζω_n ė + ω_n² e = 0, e(0) = e0, ė(0) = ed0.

    ζ = 1: e = (e0 + (ė0 + ω_n e0) t) e^{−ω_n t}. ``t`` (N,), ``e0``/``ed0``
    (n,) → (N, n).
    """
    t = np.asarray(t, dtype=float)[:, None]
    e0 = np.asarray(e0, dtype=float)[None, :]
    ed0 = np.asarray(ed0, dtype=float)[None, :]
    w, z = float(omega_n), float(zeta)
    if abs(z - 1.0) < 1e-12:
        return (e0 + (ed0 + w * e0) * t) * np.exp(-w * t)
    if z < 1.0:
        wd = w * np.sqrt(1 - z * z)
        return np.exp(-z * w * t) * (e0 * np.cos(wd * t) + (ed0 + z * w * e0) / wd * np.sin(wd * t))
    r = w * np.sqrt(z * z - 1)
    s1, s2 = -z * w + r, -z * w - r
    c1 = (ed0 - s2 * e0) / (s1 - s2)
    c2 = e0 - c1
    return c1 * np.exp(s1 * t) + c2 * np.exp(s2 * t)


# --------------------------------------------------------------------------- controllers
@runtime_checkable
class Controller(Protocol):
    """A controller with ``n_integral`` internal states z (the running ∫e).

    ``output(t, y, z)`` gives the input u from the measured state y; ``integrand(t, y)``
    gives dz/dt (the tracking error for a PID law). Plain callables u = f(t, y) are
    controllers with no internal state.
    """

    n_integral: int

    def output(self, t: float, y: NDArray, z: NDArray) -> NDArray: ...

    def integrand(self, t: float, y: NDArray) -> NDArray: ...


class _Plain:
    n_integral = 0

    def __init__(self, f: Callable[[float, NDArray], NDArray]) -> None:
        self.f = f

    def output(self, t, y, z):
        return np.asarray(self.f(t, y), dtype=float)

    def integrand(self, t, y):
        return np.zeros(0)


def as_controller(c: Any) -> Controller:
    """Wrap a plain callable u = f(t, y) as a :class:`Controller`."""
    if hasattr(c, "output") and hasattr(c, "integrand"):
        return c
    if callable(c):
        return _Plain(c)
    raise ParameterError(f"a controller must be callable or a Controller, got {type(c).__name__}")


@dataclass(frozen=True)
class ZeroOrderHold:
    """A controller sampled at ``rate`` Hz, its output held constant between samples.

    Parameters
    ----------
    controller : Controller or callable
    rate : float
        Sampling rate, Hz.
    noise : callable (rng, y) -> y_noisy, optional
        Measurement noise, applied to the state the controller sees at each sample.
    seed : int, optional
        Seed of the noise generator (runs are reproducible).
    """

    controller: Any
    rate: float
    noise: Callable[[np.random.Generator, NDArray], NDArray] | None = None
    seed: int | None = 0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.rate) and self.rate > 0):
            raise ParameterError(f"sampling rate {self.rate} Hz must be > 0")

    @property
    def period(self) -> float:
        return 1.0 / self.rate


def gaussian_noise(std: ArrayLike, indices: Sequence[int]) -> Callable:
    """Noise model adding N(0, std²) to the state entries ``indices`` (same length as std)."""
    s = np.broadcast_to(np.asarray(std, dtype=float), (len(indices),)).copy()
    idx = np.asarray(indices, dtype=int)

    def apply(rng: np.random.Generator, y: NDArray) -> NDArray:
        y = np.array(y, dtype=float)
        y[idx] += rng.normal(0.0, 1.0, idx.size) * s
        return y

    return apply


# --------------------------------------------------------------------------- runs
@dataclass
class ControlLoopRun:
    """Raw closed-loop run: times t (N,) s, plant states x (N, n), applied inputs u (N, m),
    internal controller states z (N, k); ``status`` "completed" or "stopped" (a stop
    condition fired; ``message`` says when), ``nfev`` plant rhs evaluations; ``u_raw``
    (N, m) the unclipped command where the loop saturates the inputs itself (else None)."""

    t: NDArray[np.float64]
    x: NDArray[np.float64]
    u: NDArray[np.float64]
    z: NDArray[np.float64]
    status: str = "completed"
    message: str = ""
    nfev: int = 0
    u_raw: NDArray[np.float64] | None = None


def simulate_closed_loop(
    rhs: Callable[[float, NDArray, NDArray], NDArray],
    controller: Any,
    x0: ArrayLike,
    duration: float,
    *,
    dt_out: float = 0.01,
    stop: Callable[[float, NDArray], float] | None = None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    method: str = "DOP853",
    substeps: int = 1,
) -> ControlLoopRun:
    """Run the closed loop dx/dt = rhs(t, x, u), u = controller(t, x) for ``duration`` s.

    Continuous controllers are integrated with ``solve_ivp`` (``method``, ``rtol``,
    ``atol``), outputs every ``dt_out`` s. A
    :class:`ZeroOrderHold` controller is sampled every 1/rate s (with its noise); between
    samples the plant is advanced by ``substeps`` classical RK4 steps with u held, and the
    integral state is updated z ← z + T·integrand (forward Euler, as a digital
    controller would). Outputs are then at the sample times.

    ``stop(t, x)`` (optional) ends the run where it becomes negative (e.g. a rod-tilt
    margin); the run's ``status`` is then "stopped".
    """
    if not (np.isfinite(duration) and duration > 0):
        raise ParameterError(f"duration {duration} s must be > 0")
    x0 = np.asarray(x0, dtype=float)
    if isinstance(controller, ZeroOrderHold):
        return _run_sampled(rhs, controller, x0, duration, stop, substeps)
    ctl = as_controller(controller)
    n, k = x0.size, int(ctl.n_integral)

    def f(t, s):
        x, z = s[:n], s[n:]
        u = ctl.output(t, x, z)
        dx = rhs(t, x, u)
        if k:
            return np.concatenate([dx, ctl.integrand(t, x)])
        return dx

    events = None
    if stop is not None:

        def ev(t, s):
            return stop(t, s[:n])

        ev.terminal = True
        ev.direction = -1
        events = [ev]
    t_eval = np.arange(0.0, duration + 0.5 * dt_out, dt_out)
    t_eval = t_eval[t_eval <= duration]
    try:
        sol = solve_ivp(
            f,
            (0.0, duration),
            np.concatenate([x0, np.zeros(k)]),
            method=method,
            t_eval=t_eval,
            rtol=rtol,
            atol=atol,
            events=events,
        )
    except HexadynError as exc:
        raise SimulationError(f"closed-loop run failed: {exc}") from exc
    if sol.status < 0:
        raise SimulationError(f"closed-loop integration failed: {sol.message}")
    X = sol.y[:n].T
    Z = sol.y[n:].T
    T = sol.t
    status, msg = "completed", ""
    if sol.status == 1 and sol.t_events and sol.t_events[0].size:
        te = float(sol.t_events[0][0])
        status, msg = "stopped", f"stop condition reached at t = {te:.6g} s"
        T = np.append(T, te)
        X = np.vstack([X, sol.y_events[0][0][:n]])
        Z = np.vstack([Z, sol.y_events[0][0][n:]])
    U = np.array([ctl.output(t, x, z) for t, x, z in zip(T, X, Z, strict=True)])
    return ControlLoopRun(T, X, U, Z, status, msg, sol.nfev)


def _run_sampled(rhs, zoh: ZeroOrderHold, x0, duration, stop, substeps) -> ControlLoopRun:
    ctl = as_controller(zoh.controller)
    rng = np.random.default_rng(zoh.seed)
    Ts = zoh.period
    nsteps = int(np.floor(duration / Ts + 1e-9))
    h = Ts / max(int(substeps), 1)
    k = int(ctl.n_integral)
    x = x0.copy()
    z = np.zeros(k)
    T, X, U, Z = [], [], [], []
    status, msg = "completed", ""
    nfev = 0
    for j in range(nsteps + 1):
        t = j * Ts
        y = zoh.noise(rng, x) if zoh.noise is not None else x
        u = ctl.output(t, y, z)
        T.append(t)
        X.append(x.copy())
        U.append(np.asarray(u, dtype=float))
        Z.append(z.copy())
        if stop is not None and stop(t, x) < 0:
            status, msg = "stopped", f"stop condition reached at t = {t:.6g} s"
            break
        if j == nsteps:
            break
        if k:
            z = z + Ts * ctl.integrand(t, y)
        try:
            for i in range(max(int(substeps), 1)):
                ti = t + i * h
                k1 = rhs(ti, x, u)
                k2 = rhs(ti + h / 2, x + h / 2 * k1, u)
                k3 = rhs(ti + h / 2, x + h / 2 * k2, u)
                k4 = rhs(ti + h, x + h * k3, u)
                x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
                nfev += 4
        except HexadynError as exc:
            raise SimulationError(
                f"sampled closed-loop run failed at t = {t:.6g} s: {exc}"
            ) from exc
    return ControlLoopRun(np.array(T), np.array(X), np.array(U), np.array(Z), status, msg, nfev)


__all__ = [
    "ControlLoopRun",
    "Controller",
    "Gains",
    "ZeroOrderHold",
    "as_controller",
    "design_gains",
    "gaussian_noise",
    "pd_error_response",
    "simulate_closed_loop",
]
