"""Time-domain simulation of a dynamic model: :func:`simulate` and :class:`SimulationResult`.

The integrator drives the model's right-hand side ``model.rhs(t, x, u)`` (voltage mode, u the
six armature voltages in V) or ``model.rhs_force(t, x, F)`` (force mode, F the six leg forces
in N) with scipy's step-by-step ODE solvers (``Radau`` by default: the electrical poles near
−Ra/La ≈ −6 640 1/s make the problem stiff), or with a fixed-step scheme at the papers'
sampling time of 1e-4 s ([Y12] §2.3.3).

State layout (spec yildiz-model.md §4.1, :mod:`hexadyn.dynamics.model`)::

    x (19,) = [ t (3) | quaternion q (4, scalar first w, x, y, z) | ω (3) | ṫ (3) | i (6) ]
               m        platform → base                            rad/s   m/s     A

with ω the platform angular velocity in the base frame. The integrator appends two energy
states, the input energy E_in = ∫ P_in dt and the dissipated energy E_diss = ∫ P_diss dt (J)
(errata "Power-balance test conditions"), so every result carries an energy balance.

Inputs (:func:`as_input`): a constant (6,), a :class:`Constant`, :class:`Step`,
:class:`Ramp`, :class:`Piecewise` schedule, a :class:`TimeSeries` (e.g. from a CSV file with
columns ``t, V1..V6`` or ``t, F1..F6``, linearly interpolated), or a callable ``u(t, x)``.

Stop events: a leg leaving its stroke (inclusive limits, ``platform.stroke``), a pose near a
singularity (cond K^L above a threshold) and a non-finite state or input end the run cleanly;
the result's ``status`` and ``message`` name the time, the leg and the limit. A solver failure
is reported in the result, never raised from inside scipy.

Every array of a :class:`SimulationResult` is **time-first**: shape (N,) or (N, k), row n at
time ``t[n]``.

Importing: ``hexadyn.simulation.driver`` (the attribute) is the function :func:`simulate`, which hides
this module's name in the package, so ``import hexadyn.simulation.driver as m`` binds the *function*.
Use ``hd.simulate(...)`` / ``from hexadyn.simulation.driver import SimulationResult, Step, ...``, or
``importlib.import_module("hexadyn.simulation.driver")`` for the module object.
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import integrate, optimize

from hexadyn.dynamics.model import CURRENT, N_STATE, OMEGA, POS, QUAT, TWIST, VEL  # noqa: F401
from hexadyn.errors import ParameterError, SimulationError, StateError, WorkspaceError
from hexadyn.kinematics import ik as kin
from hexadyn.rotations import angles_from_matrix, matrix_from_quat_wxyz

__all__ = [
    "Constant",
    "InputSchedule",
    "Piecewise",
    "Ramp",
    "SimulationResult",
    "Step",
    "StopEvent",
    "TimeSeries",
    "as_input",
    "simulate",
]

#: state slices: one source, hexadyn.dynamics.model (re-exported here for existing callers)
#: the two appended energy states: E_in, E_diss (J)
E_IN, E_DISS = N_STATE, N_STATE + 1

#: the most output samples one run may record (t_eval, n_points or fixed steps): 10^7 samples
#: of the 21 recorded signals are already ~1.7 GB of float64
MAX_OUTPUT_SAMPLES = 10**7
#: the smallest relative tolerance the solvers honour (scipy raises it to 100·eps with a warning)
MIN_RTOL = 100 * np.finfo(float).eps

MODES = ("voltage", "force")
SOLVERS: dict[str, type] = {
    "Radau": integrate.Radau,
    "BDF": integrate.BDF,
    "LSODA": integrate.LSODA,
    "RK45": integrate.RK45,
    "RK23": integrate.RK23,
    "DOP853": integrate.DOP853,
}
FIXED_METHODS = ("radau5", "rk4")
_IMPLICIT = {"Radau", "BDF", "LSODA"}


# ================================================================== inputs
class InputSchedule:
    """Base class of the input schedules: ``u = schedule(t, x)`` gives six values.

    Attributes
    ----------
    kind : {"voltage", "force", None}
        What the six values are (V or N); None when the schedule does not say, in which case
        it takes the mode of :func:`simulate`.
    breakpoints : tuple of float
        Times (s) where the schedule is discontinuous (or has a kink); the integrator restarts
        there instead of stepping over them.
    """

    kind: str | None = None

    @property
    def breakpoints(self) -> tuple[float, ...]:
        return ()

    def __call__(self, t: float, x: NDArray[np.float64]) -> NDArray[np.float64]:
        raise NotImplementedError

    def describe(self) -> str:
        return type(self).__name__


def _six(name: str, value: ArrayLike) -> NDArray[np.float64]:
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise StateError(f"{name} must be six numbers, got {value!r}") from exc
    if a.shape != (6,):
        raise StateError(f"{name} must have six entries (one per leg), got shape {a.shape}")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        raise StateError(f"{name}: entry {bad[0] + 1} is {a[bad[0]]}, not finite")
    a.setflags(write=False)
    return a


def _kind(kind: str | None) -> str | None:
    if kind is not None and kind not in MODES:
        raise StateError(f"input kind must be 'voltage' or 'force', got {kind!r}")
    return kind


class Constant(InputSchedule):
    """Constant inputs u(t) = values (6,), V or N.

    Examples
    --------
    >>> Constant([3.662] * 6)(0.5, None)
    array([3.662, 3.662, 3.662, 3.662, 3.662, 3.662])
    """

    def __init__(self, values: ArrayLike, *, kind: str | None = None):
        self.values = _six("constant input", values)
        self.kind = _kind(kind)

    def __call__(self, t, x=None):
        return self.values

    def describe(self) -> str:
        return "constant " + ", ".join(f"{v:.6g}" for v in self.values)


class Piecewise(InputSchedule):
    """Piecewise-constant schedule: ``values[k]`` (6,) holds on [times[k], times[k+1]).

    Before ``times[0]`` the first row holds, after the last time the last row.

    Parameters
    ----------
    times : (K,) strictly increasing, s
    values : (K, 6), V or N
    """

    def __init__(self, times: ArrayLike, values: ArrayLike, *, kind: str | None = None):
        t = np.array(times, dtype=float).reshape(-1)
        v = np.array(values, dtype=float)
        if v.ndim != 2 or v.shape[1] != 6 or v.shape[0] != t.size or t.size == 0:
            raise StateError(
                f"piecewise schedule needs K times and (K, 6) values, got {t.shape} and {v.shape}"
            )
        _check_times("piecewise schedule", t)
        if not np.all(np.isfinite(v)):
            raise StateError("piecewise schedule: values must be finite")
        self.times, self.values, self.kind = t, v, _kind(kind)

    @property
    def breakpoints(self):
        return tuple(float(s) for s in self.times[1:])

    def __call__(self, t, x=None):
        k = int(np.searchsorted(self.times, t, side="right")) - 1
        return self.values[max(k, 0)]

    def describe(self) -> str:
        return f"piecewise constant, {self.times.size} pieces"


class Step(Piecewise):
    """A step at ``t_step`` (s) from ``before`` (6,) to ``after`` (6,)."""

    def __init__(
        self, t_step: float, before: ArrayLike, after: ArrayLike, *, kind: str | None = None
    ):
        b, a = _six("step 'before'", before), _six("step 'after'", after)
        if not math.isfinite(t_step):
            raise StateError(f"step time must be finite, got {t_step}")
        super().__init__([-np.inf, t_step], [b, a], kind=kind)
        self.times = np.array([-np.inf, float(t_step)])

    @property
    def breakpoints(self):
        return (float(self.times[1]),)

    def describe(self) -> str:
        return f"step at {self.times[1]:.6g} s"


def _check_times(name: str, t: NDArray) -> None:
    finite = t[np.isfinite(t)]
    if finite.size != t.size and not (t.size > 1 and np.isneginf(t[0])):
        raise StateError(f"{name}: times must be finite")
    d = np.diff(t)
    if np.any(~(d > 0)):
        k = int(np.flatnonzero(~(d > 0))[0])
        raise StateError(
            f"{name}: time is not strictly increasing at row {k + 2} "
            f"(t = {t[k + 1]:.6g} s after {t[k]:.6g} s)"
        )


class TimeSeries(InputSchedule):
    """Samples (t_k, u_k), linearly interpolated in time.

    Parameters
    ----------
    times : (K,) strictly increasing, s (K ≥ 2)
    values : (K, 6), V or N
    hold : bool
        Outside [times[0], times[-1]] hold the end values (default False: a simulation that
        runs beyond the series raises :class:`~hexadyn.SimulationError` up front).
    """

    def __init__(
        self,
        times: ArrayLike,
        values: ArrayLike,
        *,
        kind: str | None = None,
        hold: bool = False,
        source: str = "time series",
    ):
        t = np.array(times, dtype=float).reshape(-1)
        v = np.array(values, dtype=float)
        if v.ndim != 2 or v.shape[1] != 6 or v.shape[0] != t.size:
            raise StateError(f"{source}: needs K times and (K, 6) values, got {t.shape}, {v.shape}")
        if t.size < 2:
            raise StateError(f"{source}: needs at least two samples, got {t.size}")
        if not np.all(np.isfinite(t)):
            raise StateError(f"{source}: times must be finite")
        _check_times(source, t)
        bad = np.argwhere(~np.isfinite(v))
        if bad.size:
            raise StateError(
                f"{source}: value in row {bad[0][0] + 1}, column {bad[0][1] + 1} is not finite"
            )
        self.times, self.values, self.kind, self.hold, self.source = t, v, _kind(kind), hold, source

    @classmethod
    def from_csv(cls, path: str | Path, *, kind: str | None = None, hold: bool = False):
        """Read a CSV with a header: ``t`` and ``V1..V6`` (voltages, V) or ``F1..F6`` (forces,
        N). ``kind`` picks one set when both are present (default: voltages)."""
        import csv

        p = Path(path)
        try:
            with p.open(newline="", encoding="utf-8") as fh:
                reader = csv.reader(fh)
                rows = [r for r in reader if r and not r[0].lstrip().startswith("#")]
        except OSError as exc:
            raise StateError(f"cannot read input file {str(path)!r}: {exc.strerror}") from exc
        if not rows:
            raise StateError(f"{path}: empty input file (expected a header t,V1..V6 or t,F1..F6)")
        header = [h.strip() for h in rows[0]]
        volts = [f"V{i}" for i in range(1, 7)]
        forces = [f"F{i}" for i in range(1, 7)]
        has_v, has_f = all(c in header for c in volts), all(c in header for c in forces)
        if kind is None:
            kind = "voltage" if has_v or not has_f else "force"
        cols = volts if _kind(kind) == "voltage" else forces
        missing = [c for c in ["t", *cols] if c not in header]
        if missing:
            raise StateError(
                f"{path}: missing column(s) {', '.join(missing)} for {kind} inputs "
                f"(header: {', '.join(header)}; expected t,V1..V6 or t,F1..F6)"
            )
        idx = [header.index(c) for c in ["t", *cols]]
        data = []
        for k, r in enumerate(rows[1:], start=2):
            try:
                data.append([float(r[j]) for j in idx])
            except (IndexError, ValueError) as exc:
                raise StateError(f"{path}, line {k}: not a number or too few columns") from exc
        if not data:
            raise StateError(f"{path}: no data rows")
        a = np.array(data)
        return cls(a[:, 0], a[:, 1:], kind=kind, hold=hold, source=str(path))

    @property
    def breakpoints(self):
        return tuple(float(s) for s in self.times[1:-1])

    def __call__(self, t, x=None):
        tt, v = self.times, self.values
        if t <= tt[0]:
            return v[0]
        if t >= tt[-1]:
            return v[-1]
        k = int(np.searchsorted(tt, t, side="right")) - 1
        w = (t - tt[k]) / (tt[k + 1] - tt[k])
        return (1.0 - w) * v[k] + w * v[k + 1]

    def describe(self) -> str:
        return (
            f"{self.source}: {self.times.size} samples, {self.times[0]:.6g}–{self.times[-1]:.6g} s"
        )


class Ramp(TimeSeries):
    """A linear ramp from ``start`` (6,) at ``t0`` to ``end`` (6,) at ``t1`` (s), held outside."""

    def __init__(
        self, t0: float, t1: float, start: ArrayLike, end: ArrayLike, *, kind: str | None = None
    ):
        if not (math.isfinite(t0) and math.isfinite(t1) and t1 > t0):
            raise StateError(f"ramp needs finite t0 < t1, got {t0}, {t1}")
        super().__init__(
            [t0, t1],
            [_six("ramp start", start), _six("ramp end", end)],
            kind=kind,
            hold=True,
            source="ramp",
        )

    @property
    def breakpoints(self):
        return (float(self.times[0]), float(self.times[1]))

    def describe(self) -> str:
        return f"ramp {self.times[0]:.6g}–{self.times[1]:.6g} s"


class _CallableInput(InputSchedule):
    def __init__(self, func: Callable, kind: str | None):
        self.func, self.kind = func, _kind(kind)

    def __call__(self, t, x):
        return self.func(t, x)

    def describe(self) -> str:
        return f"callable {getattr(self.func, '__name__', repr(self.func))}"


def as_input(inputs: Any, *, kind: str | None = None) -> InputSchedule:
    """Normalise ``inputs`` to an :class:`InputSchedule`.

    Accepts an :class:`InputSchedule`, six numbers (constant), a callable ``u(t, x)`` returning
    six numbers, or a path (str or :class:`pathlib.Path`) to a CSV time series.
    """
    if isinstance(inputs, InputSchedule):
        return inputs
    if isinstance(inputs, str | Path):
        return TimeSeries.from_csv(inputs, kind=kind)
    if callable(inputs):
        return _CallableInput(inputs, kind)
    return Constant(inputs, kind=kind)


# ================================================================== events and result
@dataclass(frozen=True)
class StopEvent:
    """Why (or where) a run stopped or crossed a limit.

    Attributes
    ----------
    kind : {"stroke_min", "stroke_max", "singularity", "non-finite", "solver", "error"}
    time : float, s
    leg : int or None, 1-based leg number (stroke events)
    limit : float or None (m for strokes; the condition-number threshold)
    value : float or None (leg length, m; cond K^L)
    terminal : bool, whether it ended the run
    legs : tuple of int, every leg within 1e-9 m of that limit at that time (symmetric runs
        reach it together)
    """

    kind: str
    time: float
    leg: int | None = None
    limit: float | None = None
    value: float | None = None
    terminal: bool = True
    legs: tuple[int, ...] = ()

    def __str__(self) -> str:
        if self.kind in ("stroke_min", "stroke_max"):
            which = "minimum" if self.kind == "stroke_min" else "maximum"
            legs = self.legs or (self.leg,)
            who = (
                f"leg {legs[0]} reached its"
                if len(legs) == 1
                else f"legs {', '.join(map(str, legs))} reached their"
            )
            return f"{who} stroke {which} {self.limit:.6g} m at t = {self.time:.6f} s"
        if self.kind == "singularity":
            return (
                f"near-singular pose at t = {self.time:.6f} s: cond(K^L) reached {self.limit:.3g}"
            )
        return f"{self.kind} at t = {self.time:.6f} s"


_POSE_COLS = ["x", "y", "z", "A_x", "A_y", "A_z"]


@dataclass(eq=False)
class SimulationResult:
    """The outcome of :func:`simulate`. All arrays are time-first, row n at ``t[n]``.

    Attributes
    ----------
    t : (N,) s
    x : (N, 19) states, layout of the module docstring; quaternions renormalised
    mode : "voltage" or "force"
    inputs : (N, 6) the applied inputs, V (voltage mode) or N (force mode)
    pose : (N, 6) [x, y, z, A_x, A_y, A_z]: position (m) and angles (rad) in the default
        ``"xyz"`` convention (R = Rx(A_x) Ry(A_y) Rz(A_z)); :meth:`angles` for others
    twist : (N, 6) [ω (rad/s, base frame), ṫ (m/s)]
    leg_lengths : (N, 6) m; leg_rates : (N, 6) m/s
    currents : (N, 6) A
    voltages : (N, 6) V in voltage mode, None in force mode
    leg_forces : (N, 6) N: motor forces Kt·i (voltage mode) or the applied forces (force mode)
    energy : dict of (N,) arrays, J: ``kinetic``, ``potential``, ``magnetic``, ``stored``
        (their sum), ``input`` (∫P_in dt) and ``dissipated`` (∫P_diss dt) from t[0]
    power : dict of (N,) arrays, W: ``input``, ``resistive``, ``friction``, ``dissipation``
    status : 0 reached the end of t_span; 1 stopped by an event; −1 failed
    message : str, a sentence naming the stop (time, leg, limit)
    events : list of :class:`StopEvent` (non-terminal crossings too)
    nfev, njev, nlu : solver counters; wall_time : s
    """

    t: NDArray[np.float64]
    x: NDArray[np.float64]
    mode: str
    inputs: NDArray[np.float64]
    pose: NDArray[np.float64]
    twist: NDArray[np.float64]
    leg_lengths: NDArray[np.float64]
    leg_rates: NDArray[np.float64]
    currents: NDArray[np.float64]
    voltages: NDArray[np.float64] | None
    leg_forces: NDArray[np.float64]
    energy: dict[str, NDArray[np.float64]]
    power: dict[str, NDArray[np.float64]]
    status: int
    message: str
    events: list[StopEvent] = field(default_factory=list)
    method: str = ""
    nfev: int = 0
    njev: int = 0
    nlu: int = 0
    wall_time: float = 0.0
    model: Any = None
    description: str = ""

    @property
    def success(self) -> bool:
        """True unless the solver failed or the state became non-finite (status ≥ 0)."""
        return self.status >= 0

    @property
    def stop_event(self) -> StopEvent | None:
        """The terminal event, if a limit ended the run."""
        for ev in self.events:
            if ev.terminal:
                return ev
        return None

    @property
    def duration(self) -> float:
        """Simulated time t[-1] − t[0], s."""
        return float(self.t[-1] - self.t[0])

    @property
    def position(self) -> NDArray[np.float64]:
        """(N, 3) platform COM position, m."""
        return self.pose[:, :3]

    @property
    def quaternion(self) -> NDArray[np.float64]:
        """(N, 4) unit quaternion, scalar first (w, x, y, z)."""
        return self.x[:, QUAT]

    def rotation(self) -> NDArray[np.float64]:
        """(N, 3, 3) rotation matrices (platform → base)."""
        return matrix_from_quat_wxyz(self.x[:, QUAT])

    def angles(self, convention: str = "xyz") -> NDArray[np.float64]:
        """(N, 3) angles (rad) in a named convention: ``"xyz"`` (default), ``"paper"`` (the
        papers' printed matrix, [Y12] eq. (6); use it to compare with Figs. 14–17) or
        ``"zyx"``."""
        return angles_from_matrix(self.rotation(), convention)

    def paper_angles(self) -> NDArray[np.float64]:
        """(N, 3) angles (rad) in the papers' printed-matrix convention, [Y12] eq. (6), the
        one to compare with [Y12] Figs. 14–17 (= ``angles("paper")``)."""
        return self.angles("paper")

    def energy_residual(self) -> NDArray[np.float64]:
        """(N,) power-balance residual ΔE_stored − E_in + E_diss, J (zero for exact
        integration)."""
        e = self.energy
        return e["stored"] - e["stored"][0] - e["input"] + e["dissipated"]

    def energy_balance(self) -> float:
        """Relative power-balance error at the end of the run:
        |ΔE_stored − E_in + E_diss| / max(E_in, E_diss, |ΔE_stored|) (errata)."""
        e = self.energy
        d = e["stored"][-1] - e["stored"][0]
        scale = max(abs(e["input"][-1]), abs(e["dissipated"][-1]), abs(d))
        if scale == 0.0:
            return 0.0
        return float(abs(d - e["input"][-1] + e["dissipated"][-1]) / scale)

    def at(self, time: float) -> int:
        """Index of the output sample nearest to ``time`` (s)."""
        return int(np.argmin(np.abs(self.t - time)))

    # ------------------------------------------------------------- export
    def columns(self) -> dict[str, NDArray[np.float64]]:
        """Every signal as named (N,) columns, SI units (the CSV layout)."""
        cols: dict[str, NDArray] = {"t": self.t}
        for k, n in enumerate(_POSE_COLS):
            cols[n] = self.pose[:, k]
        for k, n in enumerate(["qw", "qx", "qy", "qz"]):
            cols[n] = self.x[:, 3 + k]
        for k, n in enumerate(["wx", "wy", "wz", "vx", "vy", "vz"]):
            cols[n] = self.twist[:, k]
        for i in range(6):
            cols[f"L{i + 1}"] = self.leg_lengths[:, i]
        for i in range(6):
            cols[f"Ldot{i + 1}"] = self.leg_rates[:, i]
        for i in range(6):
            cols[f"i{i + 1}"] = self.currents[:, i]
        if self.voltages is not None:
            for i in range(6):
                cols[f"V{i + 1}"] = self.voltages[:, i]
        for i in range(6):
            cols[f"F{i + 1}"] = self.leg_forces[:, i]
        for k in ("kinetic", "potential", "magnetic", "stored", "input", "dissipated"):
            cols[f"E_{k}"] = self.energy[k]
        for k in ("input", "resistive", "friction", "dissipation"):
            cols[f"P_{k}"] = self.power[k]
        return cols

    def to_csv(self, path: str | Path) -> Path:
        """Write every signal (see :meth:`columns`) to a CSV file with a header row.

        Units: s, m, rad (angles in the default ``"xyz"`` convention), m/s, rad/s, A, V, N,
        J, W. The voltage columns ``t, V1..V6`` make the file usable as an input series.
        """
        import csv

        cols = self.columns()
        path = Path(path)
        data = np.column_stack(list(cols.values()))
        with path.open("w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(list(cols))
            for row in data:
                w.writerow([repr(float(v)) for v in row])
        return path

    def to_pandas(self):
        """The :meth:`columns` as a :class:`pandas.DataFrame` indexed by ``t`` (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from exc
        cols = self.columns()
        return pd.DataFrame(cols).set_index("t")

    def plot(self, *, fig=None, convention: str = "xyz"):
        """The papers' Fig. 14–17 layout plus currents and inputs; returns the Figure
        (:func:`hexadyn.plotting.simulation.plot_result`)."""
        from hexadyn.plotting.simulation import plot_result

        return plot_result(self, fig=fig, convention=convention)

    def summary(self) -> str:
        """A one-screen text summary: stop reason, final pose, leg lengths, energy balance."""
        a = self.pose[-1]
        lines = [
            f"{self.description or 'simulation'}: {self.mode} mode, {self.method}, "
            f"{self.t[0]:.4g}–{self.t[-1]:.6g} s, {len(self.t)} samples, "
            f"{self.wall_time:.2f} s wall",
            f"status {self.status}: {self.message}",
            f"final position (m): x = {a[0]:+.6f}, y = {a[1]:+.6f}, z = {a[2]:.6f}",
            f"final angles (rad, xyz): A_x = {a[3]:+.6f}, A_y = {a[4]:+.6f}, A_z = {a[5]:+.6f}",
            "final leg lengths (m): " + " ".join(f"{v:.5f}" for v in self.leg_lengths[-1]),
            "final currents (A):    " + " ".join(f"{v:.4f}" for v in self.currents[-1]),
            f"energy (J): in {self.energy['input'][-1]:.6g}, dissipated "
            f"{self.energy['dissipated'][-1]:.6g}, stored change "
            f"{self.energy['stored'][-1] - self.energy['stored'][0]:+.6g} "
            f"(relative balance error {self.energy_balance():.1e})",
        ]
        return "\n".join(lines)

    def __repr__(self) -> str:
        return (
            f"SimulationResult({len(self.t)} samples, t = {self.t[0]:.4g}..{self.t[-1]:.6g} s, "
            f"status={self.status}, message={self.message!r})"
        )


# ================================================================== model adapters
def _parts(obj: Any, names: Sequence[str]) -> list[float]:
    """Read named parts from a namedtuple, dataclass, dict or plain tuple."""
    if isinstance(obj, dict):
        return [float(obj[n]) for n in names]
    if all(hasattr(obj, n) for n in names):
        return [float(getattr(obj, n)) for n in names]
    seq = list(obj)
    return [float(v) for v in seq[: len(names)]]


_ENERGY_NAMES = ("kinetic", "potential", "magnetic", "total")
_POWER_NAMES = ("input", "resistive", "friction", "dissipation")


def _power(model, x, u, mode) -> tuple[float, float]:
    """(P_in, P_diss) in W: the model's ``power(x, u)`` in voltage mode; in force mode
    P_in = Σ F_i L̇_i and P_diss = the friction power (the currents are frozen)."""
    if mode == "force":
        parts = _power_parts(model, x, u, mode)
        return parts[0], parts[3]
    p = model.power(x, u)
    if hasattr(p, "dissipation"):  # hexadyn.dynamics.Power
        return float(p.input), float(p.dissipation)
    q = _parts(p, _POWER_NAMES)
    return q[0], q[3]


def _power_parts(model, x, u, mode) -> list[float]:
    """[input, resistive, friction, dissipation] (W) at one state."""
    if mode == "voltage":
        return _parts(model.power(x, u), _POWER_NAMES)
    fric = _parts(model.power(x, np.zeros(6)), _POWER_NAMES)[2]
    pose = model.pose_of(x)
    Ldot = model.platform.jacobian(pose) @ x[TWIST]
    return [float(u @ Ldot), 0.0, fric, fric]


# ================================================================== the integrator
class _Stop(Exception):
    def __init__(self, event: StopEvent, message: str):
        super().__init__(message)
        self.event, self.message = event, message


def _validate_span(t_span) -> tuple[float, float]:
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


def _validate_x0(model, x0) -> NDArray[np.float64]:
    try:
        x = np.array(x0, dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise StateError(f"x0 must be a numeric state vector of {N_STATE} entries") from exc
    if x.size != N_STATE:
        raise StateError(
            f"x0 must have {N_STATE} entries [t(3) | quaternion wxyz(4) | ω(3) | ṫ(3) | i(6)], "
            f"got {x.size}"
        )
    bad = np.flatnonzero(~np.isfinite(x))
    if bad.size:
        raise StateError(f"x0[{bad[0]}] = {x[bad[0]]} is not finite")
    n = float(np.linalg.norm(x[QUAT]))
    if abs(n - 1.0) > 1e-6:
        raise StateError(f"x0's quaternion must be a unit quaternion, |q| = {n:.9g}")
    x[QUAT] /= n
    return x


class _Problem:
    """The augmented ODE (19 model states + 2 energy states) with a leg-state cache."""

    def __init__(self, model, schedule, mode, cond_limit):
        self.model = model
        self.plat = model.platform
        self.schedule = schedule
        self.mode = mode
        self.cond_limit = cond_limit
        self.rhs = model.rhs_force if mode == "force" else model.rhs
        self.rhs_aug = getattr(model, "rhs_aug", None)
        self.mode_code = 1 if mode == "force" else 0
        self.constant = schedule.values if isinstance(schedule, Constant) else None
        self.nfev = 0
        self.njev = 0
        self._cache_key: bytes | None = None
        self._cache: tuple | None = None
        self.stroke = self.plat.stroke

    #: end of the current integration segment: at it the schedule is evaluated just before
    #: (its left limit), so a step at a breakpoint never leaks into the segment before it
    seg_end = math.inf

    def u(self, t, x):
        if t >= self.seg_end:
            t = math.nextafter(self.seg_end, -math.inf)
        if self.constant is not None:  # validated once (Constant checks its values)
            return self.constant
        u = np.asarray(self.schedule(t, x[:N_STATE]), dtype=float)
        if u.shape != (6,):
            raise _Stop(
                StopEvent("error", t),
                f"input returned shape {u.shape} at t = {t:.6f} s, expected six values",
            )
        if not math.isfinite(u.sum()):
            k = int(np.flatnonzero(~np.isfinite(u))[0])
            raise _Stop(
                StopEvent("non-finite", t, leg=k + 1),
                f"non-finite input {u[k]} on leg {k + 1} at t = {t:.6f} s",
            )
        return u

    def f(self, t, y):
        """[dx/dt (19), P_in, P_diss] (21,). Uses the model's ``rhs_aug(x, u, mode)`` when it
        has one (compiled models: one call), else ``rhs``/``rhs_force`` and ``power``."""
        self.nfev += 1
        if not math.isfinite(y.sum()):
            k = int(np.flatnonzero(~np.isfinite(y))[0])
            raise _Stop(
                StopEvent("non-finite", t),
                f"the state became non-finite (entry {k}) at t = {t:.6f} s",
            )
        x = y[:N_STATE]
        u = self.u(t, y)
        if self.rhs_aug is not None:
            out = self.rhs_aug(x, u, self.mode_code)
        else:
            out = np.empty(N_STATE + 2)
            out[:N_STATE] = self.rhs(t, x, u)
            out[E_IN], out[E_DISS] = _power(self.model, x, u, self.mode)
        if not math.isfinite(out.sum()):
            raise _Stop(
                StopEvent("non-finite", t),
                f"the model returned non-finite derivatives at t = {t:.6f} s",
            )
        return out

    def jac(self, t, y):
        """Jacobian of the augmented system: the model's (19, 19) block; the energy rows and
        columns are zero (quadrature states: they feed nothing back, so simplified Newton
        still converges on them exactly)."""
        self.njev += 1
        x = y[:N_STATE]
        J = np.zeros((N_STATE + 2, N_STATE + 2))
        J[:N_STATE, :N_STATE] = self.model.jacobian(t, x, self.u(t, y))
        return J

    # ---- leg state, cached per state (events call it several times per step)
    def legs(self, y):
        key = y[:7].tobytes()
        if key != self._cache_key:
            R = matrix_from_quat_wxyz(y[QUAT])
            st = kin.leg_state(
                self.plat.legs,
                self.plat.base_points,
                self.plat.platform_points,
                y[POS],
                R,
            )
            self._cache_key, self._cache = key, (st, None)
        return self._cache[0]

    def cond(self, y):
        st = self.legs(y)
        if self._cache[1] is None:
            c, _ = kin.singularity_measures(kin.jacobian_rows(st))
            self._cache = (st, float(c))
        return self._cache[1]

    def stroke_margin(self, t, y) -> float:
        """min over legs of min(L − L_min, L_max − L), m (≥ 0 inside the inclusive stroke)."""
        c = self.legs(y).coordinates
        return float(np.min(np.minimum(c - self.stroke[:, 0], self.stroke[:, 1] - c)))

    def singular_margin(self, t, y) -> float:
        """log10(limit) − log10(cond K^L): ≥ 0 while the pose is well conditioned."""
        c = self.cond(y)
        return math.log10(self.cond_limit) - (math.log10(c) if math.isfinite(c) else 400.0)

    def stroke_event(self, t, y, terminal) -> StopEvent:
        c = self.legs(y).coordinates
        lo = c - self.stroke[:, 0]
        hi = self.stroke[:, 1] - c
        k_lo, k_hi = int(np.argmin(lo)), int(np.argmin(hi))
        if lo[k_lo] <= hi[k_hi]:
            kind, k, lim, m = "stroke_min", k_lo, self.stroke[:, 0], lo
        else:
            kind, k, lim, m = "stroke_max", k_hi, self.stroke[:, 1], hi
        legs = tuple(int(j) + 1 for j in np.flatnonzero(m <= m[k] + 1e-9))
        return StopEvent(kind, t, k + 1, float(lim[k]), float(c[k]), terminal, legs)


def _locate(g: Callable[[float], float], ta: float, tb: float) -> float:
    """The first time in (ta, tb] where g crosses from ≥ 0 to < 0 (g(ta) ≥ 0 > g(tb))."""
    if g(tb) >= 0:
        return tb
    # the crossing itself (to ~1e-14 s): the leg is at its limit there, about to leave it
    r = optimize.brentq(g, ta, tb, xtol=1e-14, rtol=4 * np.finfo(float).eps, maxiter=200)
    return float(r)


def simulate(
    model,
    x0: ArrayLike,
    inputs: Any,
    t_span: float | tuple[float, float],
    *,
    mode: str = "voltage",
    method: str = "Radau",
    backend: str = "auto",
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
) -> SimulationResult:
    """Integrate the model from ``x0`` under ``inputs`` over ``t_span``.

    Parameters
    ----------
    model : BondGraphModel
        Provides ``platform``, ``rhs(t, x, u)`` / ``rhs_force(t, x, F)``, ``energy(x)``,
        ``power(x, u)`` and (optional, used by implicit solvers) ``jacobian(t, x, u)``.
    x0 : (19,) initial state (layout in the module docstring); e.g. ``model.state(pose)``,
        which starts at rest with the holding currents.
    inputs : constant (6,), :class:`InputSchedule`, callable ``u(t, x)`` or CSV path.
        Volts in voltage mode, newtons in force mode.
    t_span : float or (t0, t1), s. A single number is the duration from t = 0.
    mode : {"voltage", "force"}
    method : a :func:`scipy.integrate.solve_ivp` method name: "Radau" (default, stiff, uses the
        model's analytic Jacobian when it has one), "BDF", "LSODA", "RK45", "RK23", "DOP853";
        or "compiled": hexadyn.dynamics.compiled's compiled Radau5 (numba; piecewise-constant inputs only:
        Constant, Step, Piecewise): each constant segment in one compiled call with the
        terminal stroke stop inside it; the stroke and singularity event functions on the
        accepted-step grid in one vectorised pass, each crossing located on its step's
        collocation polynomial as for the scipy solvers: the same events and result
        (≈ 400–700 × real time on the papers' scenarios at rtol 1e-8,
        benchmarks/bench_simulate.py).
    backend : {"auto", "numpy", "numba"} (issue 10, :mod:`hexadyn.dynamics.compiled`): "auto" evaluates the
        rhs, Jacobian and power with the compiled twin of the model where numba is installed
        and the model has kernels (the papers' legs), else with the model itself; "numba"
        requires the compiled twin; "numpy" always uses the model as given. The twin equals
        the model to ≤ 1e-12 relative; ``result.model`` is the model given.
    rtol, atol : solver tolerances (relative; absolute in state units). The energy states use
        the same tolerances.
    max_step, first_step : s, passed to the scipy solver.
    fixed_step : s, optional. Integrate with a fixed step instead, e.g. 1e-4 (the papers'
        sampling time, [Y12] §2.3.3). ``fixed_method="radau5"``: the 3-stage Radau IIA
        collocation scheme (implicit, order 5, L-stable) solved by simplified Newton with
        the model's Jacobian; ``"rk4"``: the classical explicit Runge–Kutta scheme (stable
        only for h·|λ| ≤ 2.78: at h = 1e-4 s the electrical poles give 0.67).
    t_eval : (M,) output times, s, or ``n_points``: M equally spaced output times. Default:
        the solver's own steps (every step for fixed-step runs).
    stop_at_stroke : stop when a leg leaves its inclusive stroke ``platform.stroke``
        (errata "Simulation"); False records the first crossing in ``result.events`` and runs on.
    stop_at_singularity : stop when cond(K^L) exceeds ``singular_condition``.
    check_workspace : raise :class:`~hexadyn.WorkspaceError` if x0 is outside the workspace.
    progress : show a tqdm progress bar over simulated time (stderr).

    Returns
    -------
    SimulationResult
        Time-first arrays, ``status`` (0 end reached, 1 event, −1 failure) and ``message``.

    Raises
    ------
    StateError, SimulationError, WorkspaceError
        Bad inputs up front: wrong number of inputs, non-finite values, non-positive
        duration, unknown method, x0 outside the workspace. Problems during the run are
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
    wall0 = _time.perf_counter()
    if mode not in MODES:
        raise SimulationError(f"mode must be 'voltage' or 'force', got {mode!r}")
    t0, t1 = _validate_span(t_span)
    x0 = _validate_x0(model, x0)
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
    _six(f"input at t0 = {t0:g} s", schedule(t0, x0))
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
        if method not in SOLVERS and method != "compiled":
            raise SimulationError(
                f"unknown method {method!r}; expected one of {', '.join(SOLVERS)} "
                "(or fixed_step=h for a fixed-step run)"
            )
    else:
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
    if not (math.isfinite(singular_condition) and singular_condition > 1):
        raise SimulationError(f"singular_condition must be > 1, got {singular_condition!r}")

    plat = model.platform
    pose0 = model.pose_of(x0)
    if check_workspace:
        v = plat.violations(pose0)
        if stop_at_stroke is False:
            v = [e for e in v if not e.kind.startswith("stroke")]
        if v:
            raise WorkspaceError(f"initial state outside the workspace: {v[0]}")
        cond0, _ = plat.singularity(pose0)
        if stop_at_singularity and not cond0 <= singular_condition:
            raise WorkspaceError(
                f"initial state near a singularity: cond(K^L) = {cond0:.3e} > "
                f"{singular_condition:.1e}"
            )

    # -- hook of the performance layer (issue 10, hexadyn.dynamics.compiled): the model that computes the
    # rhs / Jacobian / power (the compiled twin or the model itself); results keep `model`
    from hexadyn.simulation.solver_model import solver_model

    prob = _Problem(
        solver_model(model, backend, method, schedule, fixed_step),
        schedule,
        mode,
        singular_condition,
    )
    y0 = np.concatenate([x0, [0.0, 0.0]])

    # event functions g(t, y) ≥ 0 inside; (name, g, terminal)
    checks: list[tuple[str, Callable, bool]] = []
    if plat.stroke is not None:
        checks.append(("stroke", prob.stroke_margin, stop_at_stroke))
    checks.append(("singularity", prob.singular_margin, stop_at_singularity))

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
        t_out = np.linspace(t0, t1, int(n_points))
    elif t_eval is not None:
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
    else:
        t_out = None
        if fixed_step is not None and (t1 - t0) / fixed_step > MAX_OUTPUT_SAMPLES:
            raise SimulationError(
                f"a fixed-step run records every step: {t1 - t0:g} s / h = {fixed_step:g} s is "
                f"{(t1 - t0) / fixed_step:.3g} samples, more than the limit of "
                f"{MAX_OUTPUT_SAMPLES:.0e}; pass n_points or t_eval to thin the output"
            )

    bar = None
    if progress:
        try:
            from tqdm.auto import tqdm
        except ImportError:  # pragma: no cover
            tqdm = None
        if tqdm is not None:
            bar = tqdm(
                total=int(round(1e3 * (t1 - t0))),
                unit="ms",
                desc="simulating (simulated ms)",
                leave=False,
            )

    bps = sorted(b for b in schedule.breakpoints if t0 < b < t1)
    segments = list(zip([t0, *bps], [*bps, t1], strict=True))
    compiled = method == "compiled" and fixed_step is None
    if fixed_step is not None:
        stepper = _fixed_stepper(prob, fixed_method, fixed_step)
    elif compiled:  # hexadyn.dynamics.compiled's compiled Radau5 (issue 10): _compiled_loop below
        stepper = None
    else:
        stepper = _scipy_stepper(prob, method, rtol, atol, max_step, first_step)

    ts: list[float] = [t0]
    ys: list[NDArray] = [y0]
    dense_t: list[float] = []  # for t_eval output: evaluated in each step
    dense_y: list[NDArray] = []
    events: list[StopEvent] = []
    status, message = 0, f"reached the end of the run at t = {t1:.6f} s"
    terminal_hit = False
    pending = {name: True for name, _, _ in checks}  # non-terminal crossings recorded once
    state = {"nlu": 0}
    y = y0
    try:
        if compiled:
            status, message, terminal_hit = _compiled_loop(
                prob, segments, y0, t_out, checks, rtol, atol, max_step, first_step,
                stop_at_stroke, singular_condition, ts, ys, dense_t, dense_y, events,
                pending, state, bar, t0, (status, message),
            )  # fmt: skip
        else:
            for a, b in segments:
                prob.seg_end = b if b < t1 else math.inf
                for t_old, y_old, t_new, y_new, interp in stepper(a, y, b, state):
                    # events
                    hit = None
                    for name, g, terminal in checks:
                        if g(t_new, y_new) < 0 and g(t_old, y_old) >= 0:
                            te = _locate(lambda s, g=g, ip=interp: g(s, ip(s)), t_old, t_new)
                            if hit is None or te < hit[0]:
                                hit = (te, name, terminal)
                    if hit is not None:
                        te, name, terminal = hit
                        ye = interp(te)
                        if name == "stroke":
                            ev = prob.stroke_event(te, ye, terminal)
                        else:
                            ev = StopEvent(
                                "singularity", te, None, singular_condition, prob.cond(ye), terminal
                            )
                        if terminal:
                            _collect(t_out, dense_t, dense_y, t_old, te, interp)
                            ts.append(te)
                            ys.append(ye)
                            events.append(ev)
                            status, message = 1, f"stopped: {ev}"
                            terminal_hit = True
                            break
                        if pending[name]:
                            events.append(ev)
                            pending[name] = False
                    _collect(t_out, dense_t, dense_y, t_old, t_new, interp)
                    ts.append(t_new)
                    ys.append(y_new)
                    if bar is not None:
                        done = int(1e3 * (t_new - t0))
                        if done > bar.n:
                            bar.update(done - bar.n)
                if terminal_hit:
                    break
                y = ys[-1]
    except _Stop as stop:
        ev = StopEvent(stop.event.kind, stop.event.time, stop.event.leg, terminal=True)
        events.append(ev)
        status, message = -1, f"failed: {stop.message}"
    except _SolverFailure as fail:
        events.append(StopEvent("solver", fail.t))
        status, message = (
            -1,
            f"failed: the {fail.method} solver stopped at t = {fail.t:.6f} s: {fail.msg}",
        )
    except Exception as exc:  # a model error deep inside a step (singular matrix, ...)
        tt = ts[-1]
        events.append(StopEvent("error", tt))
        status, message = -1, f"failed after t = {tt:.6f} s: {type(exc).__name__}: {exc}"
    finally:
        if bar is not None:
            bar.close()

    T = np.array(ts)
    Y = np.array(ys)
    if t_out is not None:
        if dense_t:
            T, Y = np.array(dense_t), np.array(dense_y)
            if T[-1] < ts[-1]:  # keep the stop point
                T, Y = np.append(T, ts[-1]), np.vstack([Y, ys[-1]])
        else:
            T, Y = np.array(ts), np.array(ys)
    return _build_result(
        model,
        prob,
        T,
        Y,
        mode,
        status,
        message,
        events,
        method=(
            f"fixed-step {fixed_method}, h = {fixed_step:g} s"
            if fixed_step
            else f"{method} (rtol {rtol:g}, atol {atol:g})"
        ),
        nlu=state["nlu"],
        wall=_time.perf_counter() - wall0,
        description=description,
    )


def _collect(t_out, dense_t, dense_y, ta, tb, interp):
    """Sample the step's interpolant at the output times in (ta, tb]."""
    if t_out is None:
        return
    if not dense_t:
        sel = t_out[(t_out >= ta) & (t_out <= tb)]
    else:
        sel = t_out[(t_out > ta) & (t_out <= tb)]
    for s in sel:
        dense_t.append(float(s))
        dense_y.append(interp(float(s)))


def _grid_margins(prob, Y: NDArray[np.float64], names) -> dict[str, NDArray[np.float64]]:
    """The event functions of :class:`_Problem` (``stroke_margin``, ``singular_margin``) at
    every row of Y (k, 21) in one vectorised pass (batched leg state and SVD)."""
    plat = prob.plat
    R = matrix_from_quat_wxyz(Y[:, QUAT])
    st = kin.leg_state(plat.legs, plat.base_points, plat.platform_points, Y[:, POS], R)
    out = {}
    if "stroke" in names:
        c = st.coordinates
        out["stroke"] = np.min(np.minimum(c - prob.stroke[:, 0], prob.stroke[:, 1] - c), axis=1)
    if "singularity" in names:
        cond, _ = kin.singularity_measures(kin.jacobian_rows(st))
        with np.errstate(divide="ignore", invalid="ignore"):
            lg = np.where(
                np.isfinite(cond), np.log10(np.where(np.isfinite(cond), cond, 1.0)), 400.0
            )
        out["singularity"] = math.log10(prob.cond_limit) - lg
    return out


def _poly(cont, anchor, s) -> NDArray[np.float64]:
    """Collocation polynomials of the compiled Radau5 (the form of
    ``hexadyn.simulation.model_radau5._dense``), rows cont (M, 4, 21), anchor (M, 2), at times s (M,)."""
    from hexadyn.simulation.model_radau5 import C1M1, C2M1

    r = ((s - anchor[:, 0]) / anchor[:, 1])[:, None]
    return cont[:, 0] + r * (cont[:, 1] + (r - C2M1) * (cont[:, 2] + (r - C1M1) * cont[:, 3]))


def _compiled_loop(
    prob, segments, y0, t_out, checks, rtol, atol, max_step, first_step, stop_at_stroke,
    singular_condition, ts, ys, dense_t, dense_y, events, pending, state, bar, t0, sm,
):  # fmt: skip
    """``method="compiled"``: each input segment in one compiled Radau5 call (the stroke stop
    inside it when it is terminal), the event functions on the accepted-step grid in one
    vectorised pass, each crossing located on its step's collocation polynomial by
    :func:`_locate` exactly as the step-by-step loop does; appends to ts, ys, dense_t,
    dense_y, events. Returns (status, message, terminal_hit)."""
    from hexadyn.simulation.compiled_run import _step_interp, integrate

    status, message = sm
    fm = prob.model
    h0 = 1e-6 if first_step is None else float(first_step)
    names = [name for name, _, _ in checks]
    inside = stop_at_stroke and prob.stroke is not None
    y = y0
    for a, b in segments:
        prob.seg_end = b if b < segments[-1][1] else math.inf
        u = np.array(prob.u(0.5 * (a + b), y), dtype=float)
        r = integrate(
            fm, y, u, (a, b), mode=prob.mode, rtol=rtol, atol=atol,
            first_step=min(h0, b - a), max_step=max_step, stroke=True if inside else None,
        )  # fmt: skip
        prob.nfev += r.stats["nfev"]
        prob.njev += r.stats["njev"]
        state["nlu"] = state.get("nlu", 0) + 2 * r.stats["ndec"]
        t_old, y_old = r.t[:-1], r.y[:-1]
        t_new, y_new = r.t[1:].copy(), r.y[1:].copy()
        cont, anch = r.cont[1:], r.anchor[1:]
        stroke_stop = r.status == 1 and t_new.size > 0
        if stroke_stop:  # the compiled stop's row: see its whole step, as the loop does
            t_new[-1], y_new[-1] = anch[-1, 0], cont[-1, 0]
        G = _grid_margins(prob, np.vstack([y_old[:1], y_new]), names) if t_new.size else {}
        cross = {n: (g[1:] < 0) & (g[:-1] >= 0) for n, g in G.items()}
        if stroke_stop and "stroke" in cross:
            cross["stroke"][-1] = True  # the compiled margin crossed there (one-ulp safety)
        steps = sorted(set().union(*(np.flatnonzero(c).tolist() for c in cross.values())))
        n_keep, stop = t_new.size, None
        for k in steps:
            interp = _step_interp(cont[k], float(anch[k, 0]), float(anch[k, 1]),
                                  float(t_new[k]), y_new[k])  # fmt: skip
            hit = None
            for name, g, terminal in checks:
                if cross[name][k]:
                    te = _locate(lambda s, g=g, ip=interp: g(s, ip(s)), t_old[k], t_new[k])
                    if hit is None or te < hit[0]:
                        hit = (te, name, terminal)
            te, name, terminal = hit
            ye = interp(te)
            if name == "stroke":
                ev = prob.stroke_event(te, ye, terminal)
            else:
                ev = StopEvent("singularity", te, None, singular_condition, prob.cond(ye), terminal)
            if terminal:
                n_keep, stop = k, (te, ye, ev)
                break
            if pending[name]:
                events.append(ev)
                pending[name] = False
        TT, YN = t_new[:n_keep], y_new[:n_keep]
        CC, AA = cont[:n_keep], anch[:n_keep]
        if stop is not None:
            k = n_keep
            TT, YN = np.append(TT, stop[0]), np.vstack([YN, stop[1]])
            CC, AA = np.concatenate([CC, cont[k : k + 1]]), np.concatenate([AA, anch[k : k + 1]])
        if t_out is not None and TT.size:
            lo = t_old[0]
            sel = t_out[((t_out >= lo) if not dense_t else (t_out > lo)) & (t_out <= TT[-1])]
            if sel.size:
                idx = np.minimum(np.searchsorted(TT, sel, side="left"), TT.size - 1)
                vals = _poly(CC[idx], AA[idx], sel)
                exact = sel == TT[idx]
                vals[exact] = YN[idx[exact]]
                dense_t.extend(sel.tolist())
                dense_y.extend(vals)
        ts.extend(TT.tolist())
        ys.extend(YN)
        if bar is not None and TT.size:
            done = int(1e3 * (TT[-1] - t0))
            if done > bar.n:
                bar.update(done - bar.n)
        if stop is not None:
            events.append(stop[2])
            return 1, f"stopped: {stop[2]}", True
        if r.status not in (0, 1):
            detail = f" (rhs status {r.rhs_status})" if r.rhs_status else ""
            raise _SolverFailure("compiled Radau5", float(r.t[-1]), r.message + detail)
        y = ys[-1]
    return status, message, False


class _SolverFailure(Exception):
    def __init__(self, method, t, msg):
        super().__init__(msg)
        self.method, self.t, self.msg = method, t, msg


def _interpolant(solver):
    sol = solver.dense_output()
    t_new, y_new = solver.t, solver.y.copy()

    def interp(s):
        return y_new if s == t_new else sol(s)

    return interp


def _scipy_stepper(prob, method, rtol, atol, max_step, first_step):
    cls = SOLVERS[method]
    has_jac = callable(getattr(prob.model, "jacobian", None)) and prob.mode == "voltage"

    def run(a, y, b, state):
        kw: dict[str, Any] = {"rtol": rtol, "atol": atol, "max_step": max_step}
        if first_step is not None:
            kw["first_step"] = min(first_step, b - a)
        if method in _IMPLICIT and has_jac:
            kw["jac"] = prob.jac
        solver = cls(prob.f, a, y, b, **kw)
        while solver.status == "running":
            t_old, y_old = solver.t, solver.y.copy()
            msg = solver.step()
            if solver.status == "failed":
                raise _SolverFailure(method, solver.t, msg)
            yield t_old, y_old, solver.t, solver.y.copy(), _interpolant(solver)
        state["nlu"] = state.get("nlu", 0) + int(getattr(solver, "nlu", 0))

    return run


# Radau IIA, 3 stages (Hairer & Wanner, Solving ODEs II, Table IV.5.6)
_S6 = math.sqrt(6.0)
_RC = np.array([(4 - _S6) / 10, (4 + _S6) / 10, 1.0])
_RA = np.array(
    [
        [(88 - 7 * _S6) / 360, (296 - 169 * _S6) / 1800, (-2 + 3 * _S6) / 225],
        [(296 + 169 * _S6) / 1800, (88 + 7 * _S6) / 360, (-2 - 3 * _S6) / 225],
        [(16 - _S6) / 36, (16 + _S6) / 36, 1 / 9],
    ]
)


# extrapolation of the collocation polynomial P (P(0) = 0, P(c_i) = Z_i) to the next step's
# nodes: Z_new_j = P(1 + c_j) − P(1)
def _extrapolation_matrix() -> NDArray[np.float64]:
    nodes = np.concatenate([[0.0], _RC])
    E = np.zeros((3, 3))
    for j, c in enumerate(_RC):
        for i in range(1, 4):
            others = [nodes[k] for k in range(4) if k != i]
            ell = np.prod([(1 + c - o) / (nodes[i] - o) for o in others])
            E[j, i - 1] = ell
    E -= np.array([[0.0, 0.0, 1.0]] * 3)
    return E


_RX = _extrapolation_matrix()


def _fixed_stepper(prob, fixed_method, h, *, jac_every: int = 50, newton_tol: float = 1e-13):
    """Fixed-step integration: yields (t_old, y_old, t_new, y_new, interp) per step.

    ``interp(s)`` re-integrates one partial step from (t_old, y_old) to s, so event times are
    located consistently with the scheme itself.
    """
    n = N_STATE + 2
    has_jac = callable(getattr(prob.model, "jacobian", None)) and prob.mode == "voltage"

    def jacobian(t, y):
        if has_jac:
            return prob.jac(t, y)
        f0 = prob.f(t, y)
        J = np.zeros((n, n))
        for j in range(N_STATE):
            dy = 1e-7 * max(1.0, abs(y[j]))
            yp = y.copy()
            yp[j] += dy
            J[:, j] = (prob.f(t, yp) - f0) / dy
        prob.njev += 1
        return J

    cache: dict[str, Any] = {"J": None, "age": 0, "lu": None, "h": None}

    def rk4(t, y, hh):
        k1 = prob.f(t, y)
        k2 = prob.f(t + hh / 2, y + hh / 2 * k1)
        k3 = prob.f(t + hh / 2, y + hh / 2 * k2)
        k4 = prob.f(t + hh, y + hh * k3)
        return y + hh / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    def radau(t, y, hh, state, keep=True):
        from scipy.linalg import lu_factor, lu_solve

        if cache["J"] is None or cache["age"] >= jac_every:
            cache["J"] = jacobian(t, y)
            cache["age"] = 0
            cache["lu"] = None
        if cache["lu"] is None or cache["h"] != hh:
            M = np.eye(3 * n) - hh * np.kron(_RA, cache["J"])
            cache["lu"] = lu_factor(M)
            cache["h"] = hh
            state["nlu"] = state.get("nlu", 0) + 1
        Zp = cache.get("Z")
        if keep and Zp is not None and cache.get("Zh") == hh:
            # predictor: the previous step's collocation polynomial, extrapolated
            Z = _RX @ Zp
        else:
            Z = (hh * _RC)[:, None] * prob.f(t, y)[None, :]  # explicit predictor
        scale = atol_fixed + 1e-11 * np.abs(y)
        for _ in range(12):
            F = np.array([prob.f(t + c * hh, y + Z[k]) for k, c in enumerate(_RC)])
            G = -Z + hh * (_RA @ F)
            dZ = lu_solve(cache["lu"], G.reshape(-1)).reshape(3, n)
            Z += dZ
            # converged on the model states (the energy rows have no Jacobian entries, so
            # their Newton update Z_q = h A F_q(y + Z) is already exact for the last iterate)
            if np.max(np.abs(dZ[:, :N_STATE]) / scale[:N_STATE]) < 1.0:
                break
        else:
            raise _SolverFailure(
                "fixed-step radau5", t, "simplified Newton did not converge in 12 iterations"
            )
        if keep:
            cache["Z"], cache["Zh"] = Z, hh
        return y + Z[2]

    atol_fixed = newton_tol

    def step(t, y, hh, state, keep=True):
        return rk4(t, y, hh) if fixed_method == "rk4" else radau(t, y, hh, state, keep)

    def run(a, y, b, state):
        nsteps = max(1, int(math.ceil((b - a) / h - 1e-9)))
        t = a
        for k in range(nsteps):
            t_new = a + (k + 1) * h if k < nsteps - 1 else b
            hh = t_new - t
            y_new = step(t, y, hh, state)
            cache["age"] += 1

            def interp(s, t=t, y=y, y_new=y_new, t_new=t_new):
                if s >= t_new:
                    return y_new
                if s <= t:
                    return y
                return step(t, y, s - t, {}, keep=False)

            yield t, y, t_new, y_new, interp
            t, y = t_new, y_new

    return run


def _inputs_at(schedule, T, X) -> NDArray[np.float64]:
    """(N, 6) the schedule at the output samples: piecewise-constant schedules by one
    ``searchsorted`` (the same row as ``Piecewise.__call__``), others sample by sample."""
    T = np.asarray(T, dtype=float)
    if isinstance(schedule, Constant) and type(schedule).__call__ is Constant.__call__:
        return np.tile(schedule.values, (len(T), 1))
    if isinstance(schedule, Piecewise) and type(schedule).__call__ is Piecewise.__call__:
        k = np.maximum(np.searchsorted(schedule.times, T, side="right") - 1, 0)
        return schedule.values[k].copy()
    return np.array([schedule(t, x) for t, x in zip(T, X, strict=True)], dtype=float)


def _build_result(
    model, prob, T, Y, mode, status, message, events, *, method, nlu, wall, description
):
    plat = model.platform
    Y = np.array(Y, dtype=float)
    q = Y[:, QUAT]
    q /= np.linalg.norm(q, axis=1, keepdims=True)  # renormalise at output
    Y[:, QUAT] = q
    X = Y[:, :N_STATE]
    R = matrix_from_quat_wxyz(q)
    st = kin.leg_state(plat.legs, plat.base_points, plat.platform_points, X[:, POS], R)
    K = kin.jacobian_rows(st)
    twist = X[:, TWIST]
    rates = np.einsum("nij,nj->ni", K, twist)
    U = _inputs_at(prob.schedule, T, X)
    ang = angles_from_matrix(R, "xyz")
    pose = np.column_stack([X[:, POS], ang])
    em = (
        prob.model
    )  # the compiled twin where simulate ran on one (hexadyn.dynamics.compiled, issue 10)
    batch = getattr(em, "energy_power_batch", None)
    if batch is not None and np.all(np.isfinite(X)):
        # every sample in one compiled call: the same formulas as model.energy / power
        # (the compiled twin equals them to ≤ 1e-13 relative, tests/test_fast.py)
        E, P = batch(X, U, mode=mode)
        energy = {"kinetic": E[:, 0], "potential": E[:, 1], "magnetic": E[:, 2]}
        energy["stored"] = E[:, 0] + E[:, 1] + E[:, 2]
        if mode == "voltage":
            p_in, p_res = P[:, 0], P[:, 1]
        else:  # P_in = Σ F_i L̇_i; the currents are frozen
            p_in, p_res = np.einsum("ni,ni->n", U, rates), np.zeros(len(T))
        power = {
            "input": p_in,
            "resistive": p_res,
            "friction": P[:, 2].copy(),
            "dissipation": p_res + P[:, 2],
        }
    else:
        energy = {k: np.empty(len(T)) for k in ("kinetic", "potential", "magnetic", "stored")}
        power = {k: np.empty(len(T)) for k in _POWER_NAMES}
        for n, (x, u) in enumerate(zip(X, U, strict=True)):
            e = _parts(model.energy(x), _ENERGY_NAMES)
            energy["kinetic"][n], energy["potential"][n], energy["magnetic"][n] = e[:3]
            energy["stored"][n] = e[3]
            p = _power_parts(em, x, u, mode)
            for k, name in enumerate(_POWER_NAMES):
                power[name][n] = p[k]
    energy["input"] = Y[:, E_IN].copy()
    energy["dissipated"] = Y[:, E_DISS].copy()
    if mode == "voltage":
        Kt = float(model.params.Kt)
        forces = Kt * X[:, CURRENT]
        voltages = U
    else:
        forces = U
        voltages = None
    return SimulationResult(
        t=np.asarray(T, dtype=float),
        x=X,
        mode=mode,
        inputs=U,
        pose=pose,
        twist=twist.copy(),
        leg_lengths=st.coordinates.copy(),
        leg_rates=rates,
        currents=X[:, CURRENT].copy(),
        voltages=voltages,
        leg_forces=forces,
        energy=energy,
        power=power,
        status=status,
        message=message,
        events=events,
        method=method,
        nfev=prob.nfev,
        njev=prob.njev,
        nlu=nlu,
        wall_time=wall,
        model=model,
        description=description,
    )
