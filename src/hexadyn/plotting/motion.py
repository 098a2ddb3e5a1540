"""A run as the animations need it: :class:`Motion`, from any result or CSV file.

:func:`motion_from` reads a :class:`~hexadyn.SimulationResult`, a tracking result of either
mechanism (:class:`~hexadyn.control.metrics.TrackingResult`: the Stewart platform's
``track`` with coordinates x, y, z, γ, β, α; the 3-2-1 platform's ``run_tracking`` with
X, Y, Z, γ, β, α or the planar Y, Z, γ), or the CSV files the command line writes
(``hexadyn simulate --out DIR`` → ``simulation.csv``, ``hexadyn track --out DIR`` →
``tracking.csv``). Angles are the default ``"xyz"`` convention, R = Rx Ry Rz, in all of
them (docs/guide.md), so one pose layout serves every source.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.control.metrics import TrackingResult
from hexadyn.dynamics.model import CURRENT
from hexadyn.errors import ConfigError
from hexadyn.geometry.platform import Platform
from hexadyn.simulation.result import SimulationResult
from hexadyn.tables import read_csv_columns

#: pose columns of a simulation CSV (SimulationResult.to_csv)
SIMULATION_POSE = ("x", "y", "z", "A_x", "A_y", "A_z")
#: coordinate columns of the tracking CSVs: Stewart platform, 3-2-1 platform, planar 3-2-1
TRACKING_POSE = (
    ("x", "y", "z", "gamma", "beta", "alpha"),
    ("X", "Y", "Z", "gamma", "beta", "alpha"),
)
PLANAR_POSE = ("Y", "Z", "gamma")


@dataclass
class Panel:
    """One time plot beside the animation: curves (name → (N,) values in ``unit``)."""

    title: str
    unit: str
    curves: dict[str, NDArray[np.float64]]
    dashed: tuple[str, ...] = ()


@dataclass
class Motion:
    """A run to animate.

    Attributes
    ----------
    t : (N,) s
    pose : (N, 6) position (m) and xyz angles (rad), R = Rx Ry Rz
    platform : Platform or None
    leg_forces : (N, 6) N or None  actuator forces (motor force K_t i, or the drive force)
    panels : list of Panel  the time plots
    title : str
    """

    t: NDArray[np.float64]
    pose: NDArray[np.float64]
    platform: Platform | None
    leg_forces: NDArray[np.float64] | None = None
    panels: list[Panel] = field(default_factory=list)
    title: str = ""

    def frame_indices(self, max_frames: int) -> NDArray[np.int64]:
        """Sample indices of at most ``max_frames`` frames, evenly spaced in time (nearest
        sample to each of ``max_frames`` equally spaced times; the first and last sample
        always included)."""
        n = self.t.size
        if n <= max_frames:
            return np.arange(n)
        times = np.linspace(self.t[0], self.t[-1], max_frames)
        idx = np.searchsorted(self.t, times).clip(1, n - 1)
        left = np.abs(self.t[idx - 1] - times) <= np.abs(self.t[idx] - times)
        return np.unique(np.where(left, idx - 1, idx))


def _pose_panels(t, pose) -> list[Panel]:
    return [
        Panel(
            "position change from the start",
            "mm",
            {f"d{n}": 1e3 * (pose[:, k] - pose[0, k]) for k, n in enumerate(("x", "y", "z"))},
        ),
        Panel(
            "angles (xyz: R = Rx Ry Rz)",
            "mrad",
            {n: 1e3 * pose[:, 3 + k] for k, n in enumerate(("A_x", "A_y", "A_z"))},
        ),
    ]


def _from_simulation(res: SimulationResult, platform: Platform | None) -> Motion:
    plat = platform if platform is not None else getattr(res.model, "platform", None)
    panels = _pose_panels(res.t, res.pose)
    panels.append(
        Panel("leg lengths", "mm", {f"L{i + 1}": 1e3 * res.leg_lengths[:, i] for i in range(6)})
    )
    if res.voltages is not None:
        panels.append(Panel("voltages", "V", {f"V{i + 1}": res.voltages[:, i] for i in range(6)}))
    return Motion(res.t, res.pose, plat, res.leg_forces, panels, res.description or "simulation")


def _from_tracking(res: TrackingResult, platform: Platform | None) -> Motion:
    labels = tuple(res.labels)
    n = res.t.size
    if labels in TRACKING_POSE:
        pose, ref = np.asarray(res.q, dtype=float), np.asarray(res.q_des, dtype=float)
    elif labels == PLANAR_POSE:
        pose, ref = np.zeros((n, 6)), np.zeros((n, 6))
        pose[:, [1, 2, 3]], ref[:, [1, 2, 3]] = res.q, res.q_des
    else:
        raise ConfigError(
            f"tracking result with coordinates {labels} cannot be animated; expected one of "
            f"{TRACKING_POSE + (PLANAR_POSE,)}"
        )
    names = ("x", "y", "z") if labels[0] == "x" else ("X", "Y", "Z")
    start = ref[0, :3]  # positions relative to the reference's start (mm-scale motions)
    pos = {f"d{names[k]}": 1e3 * (pose[:, k] - start[k]) for k in range(3)}
    pos.update({f"d{names[k]}_des": 1e3 * (ref[:, k] - start[k]) for k in range(3)})
    err = np.asarray(res.error, dtype=float)
    err_curves = {f"e_{lab}": err[:, k] * 1e3 for k, lab in enumerate(labels)}
    inputs = {lab: res.u[:, k] for k, lab in enumerate(res.input_labels)}
    panels = [
        Panel(
            "position from the reference start (dashed: reference)",
            "mm",
            pos,
            dashed=tuple(k for k in pos if "_des" in k),
        ),
        Panel("tracking error", "mm, mrad", err_curves),
        Panel("inputs", res.input_unit, inputs),
    ]
    forces = None
    if res.input_unit == "N" and res.u.shape[1] == 6:
        forces = np.asarray(res.u, dtype=float)
    kt = None
    if platform is not None and res.input_unit == "V":
        kt = platform.params.get("model", {}).get("Kt")
    x = getattr(res, "x", None)
    if kt is not None and x is not None:
        forces = float(kt) * np.asarray(x, dtype=float)[:, CURRENT]
    info = res.info if isinstance(res.info, dict) else {}
    ctl = info.get("controller") or getattr(info.get("setup"), "controller", None)
    name = f"{platform.name}: " if platform is not None else ""
    title = f"{name}tracking" + (f" ({ctl})" if ctl else "")
    return Motion(res.t, pose, platform, forces, panels, title)


def _header(path: Path) -> list[str]:
    try:
        with open(path, newline="") as fh:
            return next(csv.reader(fh), [])
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{str(path)!r} is not a CSV text file: {exc.reason}") from exc


def _csv_title(path: Path, platform: Platform | None) -> str:
    return path.name if platform is None else f"{platform.name}: {path.name}"


def _from_csv(path: Path, platform: Platform | None) -> Motion:
    cols = _header(path)
    have = set(cols)
    if set(SIMULATION_POSE) <= have:
        data = read_csv_columns(path, ["t", *SIMULATION_POSE])
        t, pose = data[:, 0], data[:, 1:]
        panels = _pose_panels(t, pose)
        legs = [f"L{i}" for i in range(1, 7)]
        if set(legs) <= have:
            L = read_csv_columns(path, legs)
            panels.append(
                Panel("leg lengths", "mm", {n: 1e3 * L[:, i] for i, n in enumerate(legs)})
            )
        volts = [f"V{i}" for i in range(1, 7)]
        if set(volts) <= have:
            V = read_csv_columns(path, volts)
            panels.append(Panel("voltages", "V", {n: V[:, i] for i, n in enumerate(volts)}))
        forces = None
        fcols = [f"F{i}" for i in range(1, 7)]
        if set(fcols) <= have:
            forces = read_csv_columns(path, fcols)
        return Motion(t, pose, platform, forces, panels, _csv_title(path, platform))
    for labels in (*TRACKING_POSE, PLANAR_POSE):
        need = ["t", *labels, *(f"{n}_des" for n in labels)]
        if set(need) <= have:
            data = read_csv_columns(path, need)
            k = len(labels)
            inputs = [c for c in cols if c.startswith("F") or c.startswith("V")]
            u = read_csv_columns(path, inputs) if inputs else np.zeros((data.shape[0], 0))
            res = TrackingResult(
                t=data[:, 0],
                q=data[:, 1 : 1 + k],
                q_des=data[:, 1 + k : 1 + 2 * k],
                u=u,
                labels=labels,
                units=tuple("m" if n in "xyzXYZ" else "rad" for n in labels),
                input_labels=tuple(inputs),
                input_unit="V" if inputs and inputs[0].startswith("V") else "N",
            )
            m = _from_tracking(res, platform)
            m.title = _csv_title(path, platform)
            return m
    raise ConfigError(
        f"{str(path)!r} has neither the pose columns {', '.join(SIMULATION_POSE)} of a "
        f"simulation CSV nor the coordinate columns of a tracking CSV (t, x..alpha, x_des...)"
    )


def motion_from(source: Any, platform: Platform | None = None) -> Motion:
    """A :class:`Motion` from a result object or a CSV path.

    Parameters
    ----------
    source : SimulationResult, TrackingResult, Motion, or str / Path of a CSV file
    platform : Platform, optional
        The mechanism; default the simulation result's model's platform. Needed for
        tracking results and CSV files.

    Raises
    ------
    ConfigError
        No platform is known, the CSV has neither layout, or the run has fewer than two
        samples or non-finite poses (the message names the first bad sample).
    """
    if isinstance(source, Motion):
        m = source if platform is None else Motion(**{**source.__dict__, "platform": platform})
    elif isinstance(source, SimulationResult):
        m = _from_simulation(source, platform)
    elif isinstance(source, TrackingResult):
        m = _from_tracking(source, platform)
    elif isinstance(source, str | Path):
        path = Path(source)
        if path.is_dir():
            raise ConfigError(f"{str(path)!r} is a folder; give the run's CSV file in it")
        if not path.is_file():
            raise ConfigError(f"{str(path)!r}: no such file")
        m = _from_csv(path, platform)
    else:
        raise ConfigError(
            f"cannot animate a {type(source).__name__}; give a SimulationResult, a tracking "
            "result or a CSV path"
        )
    if m.platform is None:
        raise ConfigError("no platform for the animation: pass platform= (a preset or file)")
    if m.t.size < 2:
        raise ConfigError(f"the run has {m.t.size} sample(s); an animation needs at least 2")
    bad = ~np.isfinite(m.pose).all(axis=1)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise ConfigError(f"pose at sample {k} (t = {m.t[k]:g} s) is not finite")
    return m


__all__ = ["Motion", "Panel", "motion_from"]
