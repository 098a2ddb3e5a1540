"""Actuator requirements along a motion: leg forces, speeds, currents, voltages and
electrical power, peak and RMS per leg, against the actuator limits (docs/design.md §4).

The motion is a :class:`~hexadyn.SimulationResult`, a tracking run (the Stewart platform's
:func:`hexadyn.control.closed_loop.track`, or the 3-2-1 platform's in coordinates) or a
reference
:class:`~hexadyn.control.trajectories.Trajectory`. For a trajectory the leg forces come from
the model's inverse dynamics, the currents i = F/Kt and the voltages from the motor equation
V = Ra i + Kt L̇ + La di/dt (:func:`hexadyn.dynamics.motors.steady_voltage`, di/dt by
differences of the sampled currents). The 3-2-1 platform's drives are force-controlled:
its requirements are forces, speeds and the mechanical power F·Δl̇.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.control.metrics import StewartTracking, TrackingResult
from hexadyn.control.trajectories import Trajectory
from hexadyn.design import mechanism as mech
from hexadyn.design.load import trajectory_samples
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.dynamics.motors import steady_voltage
from hexadyn.dynamics.state import CURRENT, POS, QUAT, TWIST
from hexadyn.errors import ParameterError
from hexadyn.pose import Pose
from hexadyn.simulation.result import SimulationResult

#: the quantities, their units, and the limit each is compared with
QUANTITIES = {
    "force": ("N", "force"),
    "speed": ("m/s", "speed"),
    "current": ("A", "current"),
    "voltage": ("V", "voltage"),
    "power": ("W", "power"),
}


def _rms(a: NDArray, t: NDArray) -> NDArray:
    """Time-weighted RMS over the rows (trapezoidal); the plain RMS for one sample."""
    if t.size < 2 or t[-1] == t[0]:
        return np.sqrt(np.mean(a * a, axis=0))
    sq = a * a
    return np.sqrt(np.trapezoid(sq, t, axis=0) / (t[-1] - t[0]))


@dataclass(frozen=True, eq=False)
class RequirementsResult:
    """Actuator signals along a motion and their peaks, RMS and limits.

    Attributes
    ----------
    t : (N,) s
    signals : dict name → (N, 6): ``force`` N, ``speed`` m/s (leg or drive rates), and for
        the Stewart model ``current`` A, ``voltage`` V, ``power`` W (electrical, V·i); for
        the 3-2-1 platform ``power`` is the mechanical F·Δl̇
    limits : dict name → (6,) or None (no limit known)
    source : str, what the motion was
    """

    t: NDArray[np.float64]
    signals: dict[str, NDArray[np.float64]]
    limits: dict[str, NDArray[np.float64] | None]
    source: str

    def peak(self, name: str) -> NDArray[np.float64]:
        """max |signal| per leg (6,)."""
        return np.max(np.abs(self.signals[name]), axis=0)

    def rms(self, name: str) -> NDArray[np.float64]:
        """Time-weighted RMS per leg (6,)."""
        return _rms(self.signals[name], self.t)

    @property
    def passed(self) -> NDArray[np.bool_]:
        """(6,) True where every peak with a known limit is within it."""
        ok = np.ones(6, dtype=bool)
        for name in self.signals:
            lim = self.limits.get(name)
            if lim is not None:
                ok &= self.peak(name) <= lim
        return ok

    def to_pandas(self):
        """One row per leg: ``leg``, ``peak_force_N``, ``rms_force_N``, ``limit_force_N``,
        … for each signal (the limit NaN where none is known), and ``passed``."""
        import pandas as pd

        data: dict[str, Any] = {"leg": np.arange(1, 7)}
        for name, arr in self.signals.items():
            unit = QUANTITIES[name][0].replace("/", "_per_")
            data[f"peak_{name}_{unit}"] = self.peak(name)
            data[f"rms_{name}_{unit}"] = _rms(arr, self.t)
            lim = self.limits.get(name)
            data[f"limit_{name}_{unit}"] = np.full(6, np.nan) if lim is None else lim
        data["passed"] = self.passed
        return pd.DataFrame(data)

    def summary(self) -> str:
        """A per-leg table of the peaks (and limits) and the verdict."""
        names = list(self.signals)
        checked = any(self.limits.get(n) is not None for n in names)
        head = "leg " + "".join(f"{f'{n} ({QUANTITIES[n][0]})':>22}" for n in names) + "  result"
        lines = [f"actuator requirements along {self.source}", head]
        for i in range(6):
            cells = []
            for n in names:
                lim = self.limits.get(n)
                txt = f"{self.peak(n)[i]:.4g}" + ("" if lim is None else f" / {lim[i]:.4g}")
                cells.append(f"{txt:>22}")
            verdict = ("  pass" if self.passed[i] else "  FAIL") if checked else "  -"
            lines.append(f"{i + 1:>3} " + "".join(cells) + verdict)
        if checked:
            lines.append("(peak |value| / limit; no limit given where only the peak is shown)")
        else:
            lines.append(
                "(peak |value|; no limit given, so nothing is checked: give the limits in the "
                "rig file's [actuator] table or as --force-limit, --voltage-limit, …)"
            )
        return "\n".join(lines)

    def plot(self, *, fig=None):
        """One panel per signal against time, six legs, the limits as dashed lines."""
        import matplotlib.pyplot as plt

        names = list(self.signals)
        fig = fig or plt.figure(figsize=(10, 2.3 * len(names)), layout="constrained")
        axs = np.atleast_1d(fig.subplots(len(names), 1, sharex=True))
        for ax, n in zip(axs, names, strict=True):
            for i in range(6):
                ax.plot(self.t, self.signals[n][:, i], lw=1, label=f"leg {i + 1}")
            lim = self.limits.get(n)
            if lim is not None:
                for sgn in (1, -1):
                    ax.axhline(sgn * lim.max(), color="k", ls="--", lw=0.8)
            ax.set_ylabel(f"{n} ({QUANTITIES[n][0]})")
            ax.grid(alpha=0.3)
        axs[0].legend(ncol=6, fontsize=8, loc="lower center", bbox_to_anchor=(0.5, 1.0))
        axs[-1].set_xlabel("t (s)")
        return fig


def _electrical(model: BondGraphModel, t, F, Ld, voltages=None):
    """(currents, voltages, electrical power) from leg forces F and rates L̇ (N, 6)."""
    p = model.params
    i = F / p.Kt
    if voltages is None:
        di = np.gradient(i, t, axis=0) if t.size > 1 else np.zeros_like(i)
        voltages = steady_voltage(i, Ld, p.Ra, p.Kt, p.La, di)
    return i, voltages, voltages * i


def actuator_requirements(
    model: Any,
    motion: Any,
    *,
    times: ArrayLike | None = None,
    force_limit: ArrayLike | None = None,
    speed_limit: ArrayLike | None = None,
    current_limit: ArrayLike | None = None,
    voltage_limit: ArrayLike | None = None,
    power_limit: ArrayLike | None = None,
) -> RequirementsResult:
    """Leg forces, speeds, currents, voltages and power along a motion, against the limits.

    Parameters
    ----------
    model : BondGraphModel or OrthogonalModel
    motion : SimulationResult, StewartTracking, TrackingResult or Trajectory
        A 3-2-1 platform's tracking run (:func:`hexadyn.control.liu321.run_tracking`, a
        TrackingResult in coordinates) gives its drive speeds by second-order differences of
        the drive coordinates (the run records no velocities).
    times : (N,) s, optional
        Sample times of a trajectory (default every 0.01 s over its duration).
    force_limit, speed_limit, current_limit, voltage_limit, power_limit : float or (6,)
        N, m/s, A, V, W; default the platform's ``actuator_limits``; None and none there:
        not checked.

    Returns
    -------
    RequirementsResult
    """
    model = mech.check_model(model)
    limits = mech.actuator_limits(
        model,
        force=force_limit,
        speed=speed_limit,
        current=current_limit,
        voltage=voltage_limit,
        power=power_limit,
    )
    stewart = isinstance(model, BondGraphModel)
    if isinstance(motion, SimulationResult):
        if not stewart:
            raise ParameterError("a SimulationResult is a run of the BondGraphModel")
        t, F, Ld = motion.t, motion.leg_forces, motion.leg_rates
        i, V, P = _electrical(model, t, F, Ld, motion.voltages)
        if motion.mode == "voltage":
            i = motion.currents
            P = V * i
        signals = {"force": F, "speed": Ld, "current": i, "voltage": V, "power": P}
        source = "a simulation"
    elif isinstance(motion, StewartTracking):
        if not stewart or motion.x is None:
            raise ParameterError("a tracking run needs the BondGraphModel and its states x")
        x = motion.x
        poses = Pose.from_quaternion(x[:, POS], x[:, QUAT], scalar_first=True)
        Ld = np.einsum("nij,nj->ni", mech.actuator_jacobian(model, poses), x[:, TWIST])
        i = x[:, CURRENT]
        signals = {
            "force": model.params.Kt * i,
            "speed": Ld,
            "current": i,
            "voltage": motion.u,
            "power": motion.u * i,
        }
        t, source = motion.t, "a tracking run"
    elif isinstance(motion, TrackingResult):
        if stewart or motion.q.shape[1:] != (6,) or motion.u.shape[1:] != (6,):
            raise ParameterError(
                "a tracking run in coordinates needs the OrthogonalModel and the full 6-DOF "
                f"run (q and u of six columns), got q {motion.q.shape}, u {motion.u.shape}"
            )
        if motion.t.size < 3:
            raise ParameterError(f"a tracking run of {motion.t.size} samples: need >= 3")
        t = motion.t
        poses = [model.pose_from_coordinates(q) for q in motion.q]
        rho = np.stack([model.platform.actuator_coordinates(p) for p in poses])
        speed = np.gradient(rho, t, axis=0, edge_order=2)  # the run keeps no velocities
        signals = {"force": motion.u, "speed": speed, "power": motion.u * speed}
        source = "a tracking run"
    elif isinstance(motion, Trajectory):
        t = trajectory_samples(model.platform, motion, times)
        poses = motion.pose(t)
        V, A = motion.twist(t), motion.accel(t)
        F = np.stack([mech.inverse_dynamics(model, poses[k], V[k], A[k]) for k in range(t.size)])
        Ld = np.einsum("nij,nj->ni", mech.actuator_jacobian(model, poses), V)
        if stewart:
            i, U, P = _electrical(model, t, F, Ld)
            signals = {"force": F, "speed": Ld, "current": i, "voltage": U, "power": P}
        else:
            signals = {"force": F, "speed": Ld, "power": F * Ld}
        source = "a trajectory"
    else:
        raise ParameterError(
            "motion must be a SimulationResult, a StewartTracking run or a Trajectory, got "
            f"{type(motion).__name__}"
        )
    used = {k: limits[k] for k in signals}
    return RequirementsResult(np.asarray(t, dtype=float), signals, used, source)
