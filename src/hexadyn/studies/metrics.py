"""The metrics a study keeps per sample, from the result objects the tasks return.

Every metric is a float64 (flags are 1.0 / 0.0; NaN where a sample failed), in SI units
(:data:`METRICS` names the unit and the meaning of each). The values come from the result
objects' own properties (:class:`~hexadyn.control.metrics.StewartTracking`,
:class:`~hexadyn.simulation.result.SimulationResult`,
:class:`~hexadyn.analysis.scan.StabilityScan`); nothing is recomputed here.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.errors import ConfigError

__all__ = [
    "METRICS",
    "POSE_METRICS",
    "passes",
    "simulation_metrics",
    "stability_metrics",
    "tracking_metrics",
]

#: the final pose of a run: position (m), xyz angles (rad)
POSE_METRICS = ("final_x", "final_y", "final_z", "final_gamma", "final_beta", "final_alpha")

#: name -> (unit, meaning) of every metric a task can keep
METRICS: dict[str, tuple[str, str]] = {
    **{n: ("m" if n[-1] in "xyz" else "rad", "final pose coordinate") for n in POSE_METRICS},
    "max_error": ("m", "largest max |error| of x, y, z over t >= t_from"),
    "max_angle_error": ("rad", "largest max |error| of the three angles over t >= t_from"),
    "rms_error": ("m", "RMS of the position error norm over t >= t_from"),
    "final_error": ("m", "position error norm at the end of the run"),
    "settle_time": ("s", "latest settling time of the six coordinates (NaN: never)"),
    "peak_voltage": ("V", "max |V| applied"),
    "peak_command": ("V", "max |V| commanded, before the saturation"),
    "saturation_fraction": ("", "fraction of the run with the voltage limit active"),
    "energy": ("J", "electrical input energy"),
    "energy_balance": ("", "relative energy-balance residual of the simulation"),
    "min_leg_length": ("m", "shortest leg length of the run"),
    "max_leg_length": ("m", "longest leg length of the run"),
    "t_end": ("s", "time the run ended (a stop event ends it early)"),
    "max_real_part": ("1/s", "largest real part of the eigenvalues of Phi"),
    "min_real_part": ("1/s", "smallest real part of the eigenvalues of Phi"),
    "slowest_mechanical": ("1/s", "largest real part of Phi's mechanical cluster"),
    "stable": ("", "1 where Phi is stable (all real parts < 0)"),
    "in_workspace": ("", "1 where the pose is inside the strokes and joint limits"),
    "full_max_real_part": ("1/s", "largest real part of the full linearisation"),
    "open_loop_stable": ("", "1 where the full linearisation is stable"),
    "workspace_volume": ("m^3", "translational workspace volume at the home orientation"),
    "min_stiffness": ("N/m", "smallest eigenvalue of the translational stiffness block"),
    "lowest_frequency": ("Hz", "lowest natural frequency on spring legs (0: unstable)"),
    "peak_current": ("A", "max |i| the motors must supply along the reference"),
    "peak_force": ("N", "max |F| of a leg along the reference"),
}


def _final_pose(position: NDArray, angles: NDArray) -> dict[str, float]:
    q = np.r_[position, angles]
    return {n: float(v) for n, v in zip(POSE_METRICS, q, strict=True)}


def tracking_metrics(res: Any, t_from: float | None = None) -> dict[str, float]:
    """The metrics of a :class:`~hexadyn.control.metrics.StewartTracking` run; errors over
    t >= ``t_from`` (default: the run's own window, :meth:`TrackingResult.metrics`)."""
    m = res.metrics(t_from)
    pos, ang = res.labels[:3], res.labels[3:]
    e_final = res.error[-1, :3]
    return {
        **_final_pose(res.q[-1, :3], res.q[-1, 3:]),
        "max_error": max(m[n]["max"] for n in pos),
        "max_angle_error": max(m[n]["max"] for n in ang),
        "rms_error": float(np.sqrt(sum(m[n]["rms"] ** 2 for n in pos))),
        "final_error": float(np.linalg.norm(e_final)),
        "settle_time": float(max(m[n]["settle"] for n in res.labels)),
        "peak_voltage": res.peak_voltage,
        "peak_command": float(np.max(np.abs(res.u_raw))),
        "saturation_fraction": res.saturation_fraction,
        "energy": res.energy_used,
        "t_end": float(res.t[-1]),
    }


def simulation_metrics(res: Any) -> dict[str, float]:
    """The metrics of a :class:`~hexadyn.simulation.result.SimulationResult`."""
    return {
        **_final_pose(res.position[-1], res.angles()[-1]),
        "peak_voltage": float(np.max(np.abs(res.inputs))) if res.mode == "voltage" else np.nan,
        "energy": float(res.energy["input"][-1]),
        "energy_balance": float(res.energy_balance()),
        "min_leg_length": float(np.min(res.leg_lengths)),
        "max_leg_length": float(np.max(res.leg_lengths)),
        "t_end": float(res.t[-1]),
    }


def stability_metrics(scan: Any) -> dict[str, NDArray[np.float64]]:
    """Per-pose metrics (N,) of a :class:`~hexadyn.analysis.scan.StabilityScan`."""
    out = {
        "max_real_part": scan.max_real_part,
        "min_real_part": scan.phi_eigenvalues.real.min(axis=-1),
        "slowest_mechanical": scan.slowest_mechanical,
        "stable": scan.stable.astype(float),
        "in_workspace": scan.in_workspace.astype(float),
    }
    if scan.full_eigenvalues is not None:
        out["full_max_real_part"] = scan.full_max_real_part
        out["open_loop_stable"] = scan.open_loop_stable.astype(float)
    return {k: np.asarray(v, dtype=float) for k, v in out.items()}


def check_limits(limits: Mapping[str, Any], available: tuple[str, ...]) -> None:
    """Refuse a limit on a metric the task does not compute."""
    for name in limits:
        if name not in available:
            raise ConfigError(
                f"study: [limits] {name!r} is not a metric of this task; "
                f"available: {', '.join(available)}"
            )


def passes(limits: Mapping[str, Any], values: Mapping[str, NDArray]) -> NDArray[np.bool_]:
    """(N,) True where every limited metric is within its bounds: ``{name: upper}`` or
    ``{name: {"min": lo, "max": hi}}`` (closed bounds; NaN fails)."""
    ok: NDArray[np.bool_] | None = None
    for name, lim in limits.items():
        v = np.asarray(values[name], dtype=float)
        lo, hi = (
            (lim.get("min", -np.inf), lim.get("max", np.inf))
            if isinstance(lim, Mapping)
            else (-np.inf, lim)
        )
        good = (v >= lo) & (v <= hi)
        ok = good if ok is None else ok & good
    return ok
