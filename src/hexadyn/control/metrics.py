"""Tracking-run results and their metrics, mechanism-independent and for the Stewart platform.

* :func:`tracking_metrics` — per coordinate RMS and max |e| over a window and the settling
  time (last exit from a band).
* :class:`TrackingResult` — a run in task coordinates (reference, actual, error, inputs):
  metrics, a summary table, CSV.
* :class:`StewartTracking` — a Stewart-platform run: plus the plant states, the raw
  (unclipped) voltages, the voltage limit; saturated fraction, peak voltage and electrical
  input energy.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.dynamics.model import CURRENT
from hexadyn.errors import ParameterError
from hexadyn.tables import write_csv

#: the settling band of a result that names none (``info["bands"]``), m and rad
DEFAULT_BAND = 1e-3


def describe_band(bands: ArrayLike, labels: Sequence[str] = ()) -> str:
    """The settling band in words, in mm and mrad: "0.1 mm / 0.1 mrad" for one value (m for
    positions, rad for angles), else one entry per coordinate ("x 0.1, y 0.2, …" ×1e-3)."""
    b = np.asarray(bands, dtype=float).reshape(-1)
    if b.size == 1 or np.all(b == b[0]):
        return f"{1e3 * b[0]:g} mm / {1e3 * b[0]:g} mrad"
    return ", ".join(f"{n} {1e3 * v:g}e-3" for n, v in zip(labels, b, strict=False))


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

    @property
    def bands(self) -> ArrayLike:
        """The settling band of the run (m for positions, rad for angles; a scalar or one per
        coordinate): ``info["bands"]``, else :data:`DEFAULT_BAND`."""
        return self.info.get("bands", DEFAULT_BAND)

    def metrics(self, t_from: float | None = None, bands: ArrayLike | None = None):
        """:func:`tracking_metrics`; default ``t_from``: the last 2π s if the run is longer,
        else its second half; default ``bands``: the run's own (:attr:`bands`)."""
        if t_from is None:
            T = float(self.t[-1])
            t_from = T - 2 * np.pi if T > 4 * np.pi else 0.5 * T
        bands = self.bands if bands is None else bands
        return tracking_metrics(self.t, self.error, self.labels, t_from=t_from, bands=bands)

    def summary(self, t_from: float | None = None) -> str:
        """A table of RMS / max error and settling time per coordinate (the run's band,
        :attr:`bands`, named in the table), and the peak input."""
        m = self.metrics(t_from)
        lines = [
            f"settle: the last exit from a {describe_band(self.bands, self.labels)} band",
            f"{'coord':>6} {'unit':>4} {'RMS error':>12} {'max |error|':>12} {'settle [s]':>10}",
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


@dataclass
class StewartTracking(TrackingResult):
    """A Stewart-platform tracking run: :class:`TrackingResult` (t, q, q_des, u = applied
    voltages, …) plus the raw controller command ``u_raw`` (N, 6) V, the plant states ``x``
    (N, 19), the voltage limit ``v_limit`` (V, None: no limit)."""

    x: NDArray[np.float64] | None = None
    u_raw: NDArray[np.float64] | None = None
    v_limit: float | None = 10.0

    @property
    def bands(self) -> ArrayLike:
        """The settling band: ``info["bands"]`` (:func:`~hexadyn.control.closed_loop.track`'s
        ``bands``), else 1e-4 (0.1 mm / 0.1 mrad)."""
        return self.info.get("bands", 1e-4)

    @property
    def saturated(self) -> NDArray[np.bool_]:
        """(N,) True where any commanded voltage exceeded the limit."""
        if self.v_limit is None or self.u_raw is None:
            return np.zeros(self.t.size, dtype=bool)
        return np.any(np.abs(self.u_raw) > self.v_limit, axis=1)

    @property
    def saturation_fraction(self) -> float:
        """Fraction of the run (time-weighted) with the voltage limit active."""
        s = self.saturated.astype(float)
        if self.t.size < 2:
            return float(s.mean()) if s.size else 0.0
        dt = np.diff(self.t)
        return float(np.sum(dt * s[:-1]) / (self.t[-1] - self.t[0]))

    @property
    def energy_used(self) -> float:
        """Electrical input energy ∫ Σ V_i i_i dt (J), trapezoidal over the samples (NaN
        where the inputs are not motor voltages: valve commands, leg forces)."""
        if self.input_unit != "V":
            return float("nan")
        names = self.info.get("state_names")  # a derived model's layout (docs/actuators.md)
        cols = CURRENT if names is None else [names.index(f"i_{k}") for k in range(1, 7)]
        p = np.sum(self.u * self.x[:, cols], axis=1)
        return float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(self.t)))

    @property
    def peak_voltage(self) -> float:
        """max |V| applied, V."""
        return float(np.max(np.abs(self.u)))

    def report(self, t_from: float | None = None) -> dict[str, Any]:
        """Metrics: per-coordinate RMS / max error / settling time, peak voltage, saturated
        fraction, energy used."""
        m = self.metrics(t_from)
        return {
            "errors": m,
            "peak_voltage": self.peak_voltage,
            "saturation_fraction": self.saturation_fraction,
            "energy_used": self.energy_used,
            "status": self.status,
        }

    def summary(self, t_from: float | None = None) -> str:
        """:meth:`TrackingResult.summary` plus the voltage limit, the saturated fraction (and
        its first time) and the electrical energy used."""
        base = super().summary(t_from)
        unit = f" {self.input_unit}" if self.input_unit != "1" else ""
        what = "voltage" if self.input_unit == "V" else "input"
        extra = [
            f"{what} limit: {'none' if self.v_limit is None else f'±{self.v_limit:g}{unit}'}; "
            f"saturated {100 * self.saturation_fraction:.1f} % of the time"
            + (
                f" (first at t = {self.t[np.argmax(self.saturated)]:.3g} s)"
                if self.saturated.any()
                else ""
            ),
        ]
        if self.input_unit == "V":
            extra.append(f"electrical energy used: {self.energy_used:.4g} J")
        return base + "\n" + "\n".join(extra)


__all__ = [
    "DEFAULT_BAND",
    "StewartTracking",
    "TrackingResult",
    "describe_band",
    "tracking_metrics",
]
