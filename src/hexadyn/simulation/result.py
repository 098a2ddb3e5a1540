"""The outcome of :func:`hexadyn.simulate`: :class:`SimulationResult` and :class:`StopEvent`.

Every array of a result is **time-first**: shape (N,) or (N, k), row n at time ``t[n]``.
State layout (:mod:`hexadyn.dynamics.model`)::

    x (19,) = [ t (3) | quaternion q (4, scalar first w, x, y, z) | ω (3) | ṫ (3) | i (6) ]
               m        platform → base                            rad/s   m/s     A

A model with another actuator (docs/actuators.md) records its own layout: the same 13
pose and twist entries, then the actuator's states, named by ``state_names`` (e.g. the
chamber pressures ``p_a_1, p_b_1, …`` of a cylinder); :meth:`SimulationResult.state` and
:meth:`SimulationResult.per_leg` pick them by name.

The result exports to CSV (:meth:`SimulationResult.to_csv`, reusable as an input series),
pandas (:meth:`SimulationResult.to_pandas`) and a figure (:meth:`SimulationResult.plot`).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.dynamics.model import QUAT
from hexadyn.dynamics.state import INPUT_NAMES, STATE_NAMES
from hexadyn.output_files import atomic_open
from hexadyn.rotations import angles_from_matrix, matrix_from_quat_wxyz
from hexadyn.simulation.result_plot import column_name, plot_result

__all__ = ["SimulationResult", "StopEvent"]


@dataclass(frozen=True)
class StopEvent:
    """Why (or where) a run stopped or crossed a limit.

    Attributes
    ----------
    kind : {"stroke_min", "stroke_max", "singularity", "non-finite", "solver", "error",
        "energy_balance"} (the last: the run's power balance broke ``energy_tolerance``)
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
    x : (N, n) states in the layout ``state_names`` (19 entries for the linear motor,
        :mod:`hexadyn.dynamics.model`); quaternions renormalised
    mode : "voltage" or "force"
    inputs : (N, 6) the applied inputs named ``input_names``: V (motor voltages), the valve
        commands x_v (1, in [−1, 1]) of a cylinder, or N (force mode)
    pose : (N, 6) [x, y, z, A_x, A_y, A_z]: position (m) and angles (rad) in the default
        ``"xyz"`` convention (R = Rx(A_x) Ry(A_y) Rz(A_z)); :meth:`angles` for others
    twist : (N, 6) [ω (rad/s, base frame), ṫ (m/s)]
    leg_lengths : (N, 6) m; leg_rates : (N, 6) m/s
    currents : (N, 6) A, the armature currents i_1 … i_6; None for an actuator without
        them (a cylinder)
    voltages : (N, 6) V in voltage mode of a motor, None in force mode or for a cylinder
    leg_forces : (N, 6) N: motor forces Kt·i (voltage mode of the linear motor) or the
        applied forces (force mode); None for the other actuators
    energy : dict of (N,) arrays, J: ``stored``, ``input`` (∫P_in dt) and ``dissipated``
        (∫P_diss dt) from t[0]; the linear motor's runs also ``kinetic``, ``potential``,
        ``magnetic`` (their sum is ``stored``)
    power : dict of (N,) arrays, W: ``input``, ``dissipation``; the linear motor's runs also
        ``resistive`` and ``friction``
    status : 0 reached the end of t_span; 1 stopped by an event; −1 failed
    message : str, a sentence naming the stop (time, leg, limit)
    events : list of :class:`StopEvent` (non-terminal crossings too)
    nfev, njev, nlu : solver counters; wall_time : s
    state_names, input_names : tuple of str, the names of the columns of ``x`` and
        ``inputs`` (``model.state_names`` …)
    """

    t: NDArray[np.float64]
    x: NDArray[np.float64]
    mode: str
    inputs: NDArray[np.float64]
    pose: NDArray[np.float64]
    twist: NDArray[np.float64]
    leg_lengths: NDArray[np.float64]
    leg_rates: NDArray[np.float64]
    currents: NDArray[np.float64] | None
    voltages: NDArray[np.float64] | None
    leg_forces: NDArray[np.float64] | None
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
    state_names: tuple[str, ...] = STATE_NAMES
    input_names: tuple[str, ...] = INPUT_NAMES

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
        |ΔE_stored − E_in + E_diss| / max(E_in, E_diss, |ΔE_stored|) (docs/model.md).

        NaN when an energy is not finite (a diverged run): a balance that cannot be computed
        is never reported as 0. 0 when no energy moved at all (every term exactly 0).
        """
        e = self.energy
        ends = (e["stored"][0], e["stored"][-1], e["input"][-1], e["dissipated"][-1])
        if not np.all(np.isfinite(ends)):
            return float("nan")
        d = e["stored"][-1] - e["stored"][0]
        scale = max(abs(e["input"][-1]), abs(e["dissipated"][-1]), abs(d))
        if scale == 0.0:
            return 0.0
        return float(abs(d - e["input"][-1] + e["dissipated"][-1]) / scale)

    def state(self, name: str) -> NDArray[np.float64]:
        """(N,) the state named ``name`` (one of ``state_names``, e.g. ``"p_a_1"``), in SI
        units."""
        if name not in self.state_names:
            raise KeyError(
                f"no state {name!r} in this run; its states are {', '.join(self.state_names)}"
            )
        return self.x[:, self.state_names.index(name)]

    def per_leg(self, base: str) -> NDArray[np.float64]:
        """(N, 6) the states ``base``_1 … ``base``_6 (e.g. ``"p_a"``: the six cap-side
        chamber pressures, Pa; ``"omega_m"``, ``"F_s"``, ``"i"``)."""
        return np.column_stack([self.state(f"{base}_{i}") for i in range(1, 7)])

    @property
    def actuator_state_names(self) -> tuple[str, ...]:
        """The names of the actuators' states (every state after pose and twist)."""
        return self.state_names[13:]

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
        if self.state_names == STATE_NAMES:  # the linear motor's layout: i1..i6
            for i in range(6):
                cols[f"i{i + 1}"] = self.currents[:, i]
        else:  # another actuator: its states by their names (currents i1..i6)
            for k, n in enumerate(self.state_names[13:], start=13):
                cols[column_name(n)] = self.x[:, k]
        if self.voltages is not None:
            for i in range(6):
                cols[f"V{i + 1}"] = self.voltages[:, i]
        elif self.mode == "voltage":  # the actuator's own inputs (valve commands, ...)
            for k, n in enumerate(self.input_names):
                cols[n] = self.inputs[:, k]
        if self.leg_forces is not None:
            for i in range(6):
                cols[f"F{i + 1}"] = self.leg_forces[:, i]
        for k in ("kinetic", "potential", "magnetic", "stored", "input", "dissipated"):
            if k in self.energy:
                cols[f"E_{k}"] = self.energy[k]
        for k in ("input", "resistive", "friction", "dissipation"):
            if k in self.power:
                cols[f"P_{k}"] = self.power[k]
        return cols

    def to_csv(self, path: str | Path) -> Path:
        """Write every signal (see :meth:`columns`) to a CSV file with a header row.

        Units: s, m, rad (angles in the default ``"xyz"`` convention), m/s, rad/s, A, V, N,
        Pa, J, W. The voltage columns ``t, V1..V6`` make the file usable as an input series.
        The motors' currents are ``i1..i6`` (state names i_1 … i_6) in every layout; the
        other actuator states and inputs are named by ``state_names`` / ``input_names``
        (``p_a_1``, ``omega_m_1``, ``F_s_1``, ``x_v_1``, …).
        The file is written atomically (:func:`hexadyn.output_files.atomic_open`): whole, or
        the previous file untouched.
        """
        cols = self.columns()
        path = Path(path)
        data = np.column_stack(list(cols.values()))
        with atomic_open(path) as fh:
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
        (:func:`hexadyn.simulation.result_plot.plot_result`)."""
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
            *self._actuator_lines(),
            f"energy (J): in {self.energy['input'][-1]:.6g}, dissipated "
            f"{self.energy['dissipated'][-1]:.6g}, stored change "
            f"{self.energy['stored'][-1] - self.energy['stored'][0]:+.6g} "
            f"(relative balance error {self.energy_balance():.1e})",
        ]
        return "\n".join(lines)

    def _actuator_lines(self) -> list[str]:
        if self.currents is not None:
            return ["final currents (A):    " + " ".join(f"{v:.4f}" for v in self.currents[-1])]
        names = self.actuator_state_names
        return ["final actuator states: " + ", ".join(
            f"{n} = {v:.6g}" for n, v in zip(names, self.x[-1, 13:], strict=True)
        )]  # fmt: skip

    def __repr__(self) -> str:
        return (
            f"SimulationResult({len(self.t)} samples, t = {self.t[0]:.4g}..{self.t[-1]:.6g} s, "
            f"status={self.status}, message={self.message!r})"
        )
