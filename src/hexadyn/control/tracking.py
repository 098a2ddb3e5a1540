"""Mechanism-independent tracking machinery: gains, closed-loop runs, metrics, plots.

* :func:`design_gains` — PD (or PID) outer-loop gains from a natural frequency ω_n and a
  damping ratio ζ (liu321.md §7): PD K_P = ω_n², K_D = 2ζω_n; PID places the poles of
  (s + ω_n)(s² + 2ζω_n s + ω_n²): K_D = (1 + 2ζ)ω_n, K_P = (1 + 2ζ)ω_n², K_I = ω_n³.
* :func:`pd_error_response` — the analytic error of ë + K_D ė + K_P e = 0, against which an
  exact-model computed-torque run is checked.
* :class:`Controller` — the protocol of a controller with an optional integral state;
  any callable ``u = f(t, y)`` also works.
* :class:`ZeroOrderHold` — marks a controller as sampled at ``rate`` Hz with the output
  held between samples, and optional measurement noise.
* :func:`simulate_closed_loop` — continuous (``solve_ivp``) or sampled (fixed-step RK4 between
  samples) closed loop of ``rhs(t, x, u)`` and a controller.
* :class:`TrackingResult`, :func:`tracking_metrics`, :func:`plot_tracking`,
  :func:`plot_errors` — RMS/max errors, settling time, CSV and figures.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.errors import HexadynError, ParameterError, SimulationError
from hexadyn.tables import write_csv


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
    """Gains from ω_n (rad/s) and ζ (liu321.md §7; defaults ω_n = 10, ζ = 1).

    PD: K_P = ω_n², K_D = 2ζω_n (error poles of s² + 2ζω_n s + ω_n²).
    PID: K_D = (1 + 2ζ)ω_n, K_P = (1 + 2ζ)ω_n², K_I = ω_n³ (poles of
    (s + ω_n)(s² + 2ζω_n s + ω_n²); ζ = 1 gives the spec's triple pole at −ω_n).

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

    ζ = 1: e = (e0 + (ė0 + ω_n e0) t) e^{−ω_n t} (liu321.md §7). ``t`` (N,), ``e0``/``ed0``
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
class ClosedLoopRun:
    """Raw closed-loop run: times t (N,), plant states x (N, n), inputs u (N, m), internal
    controller states z (N, k); ``status`` "completed" or "stopped" (a stop event fired)."""

    t: NDArray[np.float64]
    x: NDArray[np.float64]
    u: NDArray[np.float64]
    z: NDArray[np.float64]
    status: str = "completed"
    message: str = ""
    nfev: int = 0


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
) -> ClosedLoopRun:
    """Run the closed loop dx/dt = rhs(t, x, u), u = controller(t, x) for ``duration`` s.

    Continuous controllers are integrated with ``solve_ivp`` (``method``, ``rtol``,
    ``atol``; defaults as liu321.md §9), outputs every ``dt_out`` s. A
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
    from scipy.integrate import solve_ivp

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
    return ClosedLoopRun(T, X, U, Z, status, msg, sol.nfev)


def _run_sampled(rhs, zoh: ZeroOrderHold, x0, duration, stop, substeps) -> ClosedLoopRun:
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
    return ClosedLoopRun(np.array(T), np.array(X), np.array(U), np.array(Z), status, msg, nfev)


# --------------------------------------------------------------------------- results
def tracking_metrics(
    t: NDArray,
    error: NDArray,
    labels: Sequence[str],
    *,
    t_from: float = 0.0,
    bands: ArrayLike = 1e-3,
) -> dict[str, dict[str, float]]:
    """Per coordinate: RMS and max |e| over t >= ``t_from``, and the settling time (the last
    time |e| is outside its band; 0 if never, NaN if still outside at the end).

    Returns {label: {"rms", "max", "settle"}} (units of the coordinate; settle in s).
    """
    t = np.asarray(t, dtype=float)
    e = np.asarray(error, dtype=float)
    b = np.broadcast_to(np.asarray(bands, dtype=float), (e.shape[1],))
    sel = t >= t_from - 1e-12
    if not np.any(sel):
        raise ParameterError(f"no samples after t_from = {t_from} s (run ends at {t[-1]} s)")
    out = {}
    for j, name in enumerate(labels):
        ej = e[:, j]
        outside = np.flatnonzero(np.abs(ej) > b[j])
        if outside.size == 0:
            settle = 0.0
        elif outside[-1] == t.size - 1:
            settle = float("nan")
        else:
            settle = float(t[outside[-1] + 1])
        out[name] = {
            "rms": float(np.sqrt(np.mean(ej[sel] ** 2))),
            "max": float(np.max(np.abs(ej[sel]))),
            "settle": settle,
        }
    return out


@dataclass
class TrackingResult:
    """A tracking run in coordinates: t (N,), q and q_des (N, n), error = q_des − q,
    inputs u (N, m); labels/units of the coordinates and the inputs; free-form ``info``."""

    t: NDArray[np.float64]
    q: NDArray[np.float64]
    q_des: NDArray[np.float64]
    u: NDArray[np.float64]
    labels: tuple[str, ...]
    units: tuple[str, ...]
    input_labels: tuple[str, ...]
    input_unit: str = "N"
    status: str = "completed"
    message: str = ""
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def error(self) -> NDArray[np.float64]:
        return self.q_des - self.q

    def metrics(self, t_from: float | None = None, bands: ArrayLike = 1e-3):
        """:func:`tracking_metrics`; default ``t_from``: the last 2π s if the run is longer,
        else its second half."""
        if t_from is None:
            T = float(self.t[-1])
            t_from = T - 2 * np.pi if T > 4 * np.pi else 0.5 * T
        return tracking_metrics(self.t, self.error, self.labels, t_from=t_from, bands=bands)

    def summary(self, t_from: float | None = None) -> str:
        """A table of RMS / max error and settling time per coordinate, and the peak input."""
        m = self.metrics(t_from)
        lines = [
            f"{'coord':>6} {'unit':>4} {'RMS error':>12} {'max |error|':>12} {'settle [s]':>10}"
        ]
        for name, unit in zip(self.labels, self.units, strict=True):
            r = m[name]
            lines.append(
                f"{name:>6} {unit:>4} {r['rms']:12.3e} {r['max']:12.3e} {r['settle']:10.3f}"
            )
        lines.append(f"peak |input| = {np.max(np.abs(self.u)):.4g} {self.input_unit}")
        if self.status != "completed":
            lines.append(f"run {self.status}: {self.message}")
        return "\n".join(lines)

    def to_csv(self, path: str | Path) -> None:
        """Columns t, <label>, <label>_des, e_<label> per coordinate, then the inputs."""
        header = ["t"]
        header += list(self.labels)
        header += [f"{n}_des" for n in self.labels]
        header += [f"e_{n}" for n in self.labels]
        header += list(self.input_labels)
        rows = np.column_stack([self.t, self.q, self.q_des, self.error, self.u])
        write_csv(path, header, rows)


def plot_tracking(result: TrackingResult, *, axes=None, title: str | None = None):
    """Reference and actual trajectory per coordinate (the paper's Fig. 5 style).

    ``axes``: a sequence of n matplotlib axes (default: a new figure with one row per
    coordinate). Returns the figure.
    """
    fig, axes = _axes(result, axes)
    for ax, j in zip(axes, range(len(result.labels)), strict=False):
        ax.plot(result.t, result.q_des[:, j], "k--", lw=1.0, label="reference")
        ax.plot(result.t, result.q[:, j], lw=1.2, label="actual")
        ax.set_ylabel(f"{result.labels[j]} [{result.units[j]}]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("t [s]")
    if title:
        fig.suptitle(title)
    return fig


def plot_errors(result: TrackingResult, *, axes=None, title: str | None = None, log=False):
    """Tracking error per coordinate (the paper's Fig. 6 style); ``log`` for |e| on a log
    scale. Returns the figure."""
    fig, axes = _axes(result, axes)
    e = result.error
    for ax, j in zip(axes, range(len(result.labels)), strict=False):
        if log:
            ax.semilogy(result.t, np.maximum(np.abs(e[:, j]), 1e-18), lw=1.0)
        else:
            ax.plot(result.t, e[:, j], lw=1.0)
        ax.set_ylabel(f"e_{result.labels[j]} [{result.units[j]}]")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    if title:
        fig.suptitle(title)
    return fig


def plot_inputs(result: TrackingResult, *, ax=None, title: str | None = None):
    """The inputs (drive forces, pair sums, ...) against time on one axes; returns the figure."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 3))
    else:
        fig = ax.figure
    for j, name in enumerate(result.input_labels):
        ax.plot(result.t, result.u[:, j], lw=1.0, label=name)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"input [{result.input_unit}]")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8, ncol=min(len(result.input_labels), 6))
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig


def _axes(result: TrackingResult, axes):
    import matplotlib.pyplot as plt

    n = len(result.labels)
    if axes is None:
        fig, axes = plt.subplots(n, 1, sharex=True, figsize=(7, 1.6 * n + 0.8))
        axes = np.atleast_1d(axes)
    else:
        axes = list(np.ravel(axes))
        if len(axes) < n:
            raise ParameterError(f"need {n} axes, got {len(axes)}")
        fig = axes[0].figure
    return fig, list(axes)


__all__ = [
    "ClosedLoopRun",
    "Controller",
    "Gains",
    "TrackingResult",
    "ZeroOrderHold",
    "as_controller",
    "design_gains",
    "gaussian_noise",
    "pd_error_response",
    "plot_errors",
    "plot_inputs",
    "plot_tracking",
    "simulate_closed_loop",
    "tracking_metrics",
]
