"""Input schedules of :func:`hexadyn.simulate`: six voltages (V) or leg forces (N) over time.

:func:`as_input` accepts six numbers (a :class:`Constant`), a :class:`Step`,
:class:`Ramp`, :class:`Piecewise` schedule, a :class:`TimeSeries` (e.g. from a CSV file with
columns ``t, V1..V6`` or ``t, F1..F6``, linearly interpolated), a callable ``u(t, x)`` or a
CSV path. Every schedule names its ``breakpoints`` (the integrator restarts there) and,
between two breakpoints, is constant or linear in time: :func:`linear_piece` gives that
piece, which the compiled integrator evaluates inside its right-hand side.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.errors import StateError
from hexadyn.tables import read_csv_table

__all__ = [
    "Constant",
    "InputSchedule",
    "LinearPiece",
    "Piecewise",
    "Ramp",
    "Step",
    "TimeSeries",
    "as_input",
    "linear_piece",
    "values_at",
]

MODES = ("voltage", "force")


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


def six_values(name: str, value: ArrayLike) -> NDArray[np.float64]:
    """``value`` as a read-only float (6,), one entry per leg; StateError naming ``name``
    if it has another shape or a non-finite entry."""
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
        self.values = six_values("constant input", values)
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
        b, a = six_values("step 'before'", before), six_values("step 'after'", after)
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
        """Read a CSV with a header: ``t`` and ``V1..V6`` (voltages, V), ``x_v_1..x_v_6`` (a
        cylinder's valve commands, voltage mode: the actuator's inputs) or ``F1..F6``
        (forces, N). ``kind`` picks one set when both are present (default: voltages)."""
        volts = [f"V{i}" for i in range(1, 7)]
        valves = [f"x_v_{i}" for i in range(1, 7)]
        forces = [f"F{i}" for i in range(1, 7)]
        chosen = {}

        def choose(header: list[str]) -> list[str]:
            has_v, has_f = all(c in header for c in volts), all(c in header for c in forces)
            if not has_v and all(c in header for c in valves):
                volts[:] = valves
                has_v = True
            k = kind if kind is not None else ("voltage" if has_v or not has_f else "force")
            cols = ["t", *(volts if _kind(k) == "voltage" else forces)]
            missing = [c for c in cols if c not in header]
            if missing:
                raise StateError(
                    f"{path}: missing column(s) {', '.join(missing)} for {k} inputs "
                    f"(header: {', '.join(header)}; expected t,V1..V6 or t,F1..F6)"
                )
            chosen["kind"] = k
            return cols

        a, lines = read_csv_table(
            path, choose, error=StateError, what="input file ", expected="t,V1..V6 or t,F1..F6"
        )
        kind = chosen["kind"]
        d = np.diff(a[:, 0])
        if np.any(~(d > 0)):  # named by the file's line, comments and blank lines counted
            k = int(np.flatnonzero(~(d > 0))[0])
            raise StateError(
                f"{path}, line {lines[k + 1]}: time is not strictly increasing "
                f"(t = {a[k + 1, 0]:.6g} s after {a[k, 0]:.6g} s on line {lines[k]})"
            )
        return cls(a[:, 0], a[:, 1:], kind=kind, hold=hold, source=str(path))

    @property
    def breakpoints(self):
        """The inner sample times, and with ``hold`` the two ends (kinks to the held values)."""
        inner = self.times if self.hold else self.times[1:-1]
        return tuple(float(s) for s in inner)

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
            [six_values("ramp start", start), six_values("ramp end", end)],
            kind=kind,
            hold=True,
            source="ramp",
        )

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


class LinearPiece(NamedTuple):
    """A schedule between two breakpoints: u(t) = (1 − w) va + w vb, w = (t − ta)/(tb − ta)
    (``linear``), or u(t) = va (constant); ta, tb in s, va, vb (6,) in V or N."""

    ta: float
    tb: float
    linear: bool
    va: NDArray[np.float64]
    vb: NDArray[np.float64]


def _own_call(schedule: InputSchedule, cls: type) -> bool:
    """True if ``schedule`` evaluates as ``cls`` does (a subclass may override ``__call__``)."""
    return isinstance(schedule, cls) and type(schedule).__call__ is cls.__call__


def linear_piece(schedule: InputSchedule, a: float, b: float) -> LinearPiece | None:
    """The schedule on the segment [a, b] between two of its breakpoints as a
    :class:`LinearPiece` (the values :meth:`InputSchedule.__call__` gives there), or None
    for schedules that are no such piece (callables, overridden ``__call__``)."""
    mid = 0.5 * (a + b)
    if _own_call(schedule, Constant):
        v = schedule.values
        return LinearPiece(a, b, False, v, v)
    if _own_call(schedule, Piecewise):
        v = schedule(mid, None)
        return LinearPiece(a, b, False, v, v)
    if _own_call(schedule, TimeSeries):
        tt, vv = schedule.times, schedule.values
        if mid <= tt[0] or mid >= tt[-1]:
            v = vv[0] if mid <= tt[0] else vv[-1]
            return LinearPiece(a, b, False, v, v)
        k = int(np.searchsorted(tt, mid, side="right")) - 1
        if a < tt[k] or b > tt[k + 1]:  # the segment spans a sample time: not one piece
            return None
        return LinearPiece(float(tt[k]), float(tt[k + 1]), True, vv[k], vv[k + 1])
    return None


def values_at(schedule: InputSchedule, T: ArrayLike, X: NDArray[np.float64]) -> NDArray:
    """(N, 6) the schedule at times T (N,) and states X (N, 19): piecewise-constant schedules
    by one ``searchsorted`` (the same row as :meth:`Piecewise.__call__`), others sample by
    sample."""
    T = np.asarray(T, dtype=float)
    if _own_call(schedule, Constant):
        return np.tile(schedule.values, (len(T), 1))
    if _own_call(schedule, Piecewise):
        k = np.maximum(np.searchsorted(schedule.times, T, side="right") - 1, 0)
        return schedule.values[k].copy()
    return np.array([schedule(t, x) for t, x in zip(T, X, strict=True)], dtype=float)
