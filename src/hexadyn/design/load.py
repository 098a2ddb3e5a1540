"""Load capacity within the actuator force limits (docs/design.md §3).

Statically, at each pose: the leg forces of a payload of mass m are F(m) = F₀ + m F₁, with
F₀ the model's holding forces without payload and F₁ those of a 1 kg payload minus F₀ (the
model is linear in the payload mass), so the largest payload is
m_max = min_i (F_max,i − sign(F₁,i) F₀,i) / |F₁,i|. An external force f d (N, unit direction
d) at the platform origin adds f g_iᵀ d to leg i, g_i the rows of K⁻ᵀ [0; E₃] (virtual work,
Kᵀ F = wrench); the worst direction of leg i is ±g_i/|g_i|, so the force every direction
can take is f_max = min_i (F_max,i − |F₀,i|) / |g_i|, in the direction sign(F₀,i) g_i/|g_i|
of the minimising leg.
Along a trajectory the inverse dynamics are linear in the payload mass too, and the largest
payload keeps every leg force within its limit at every sample.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.control.trajectories import Trajectory, check_workspace
from hexadyn.design import mechanism as mech
from hexadyn.design.workspace import workspace
from hexadyn.errors import ParameterError, WorkspaceError
from hexadyn.pose import Pose


def _headroom(F0: NDArray, F1: NDArray, Fmax: NDArray) -> tuple[NDArray, NDArray]:
    """Largest s ≥ 0 with |F0 + s F1| ≤ Fmax in every leg (last axis), and the leg that
    limits it; ∞ (leg −1) where no leg force grows. F0 must be within the limits."""
    with np.errstate(divide="ignore", invalid="ignore"):
        room = np.where(F1 > 0, (Fmax - F0) / F1, np.where(F1 < 0, (Fmax + F0) / -F1, np.inf))
    room = np.maximum(room, 0.0)
    leg = np.argmin(room, axis=-1)
    s = np.take_along_axis(room, leg[..., None], axis=-1)[..., 0]
    return s, np.where(np.isfinite(s), leg, -1)


@dataclass(frozen=True, eq=False)
class LoadCapacityResult:
    """Payload and force capacity over a set of poses (and along a trajectory).

    Attributes
    ----------
    poses : Pose (N poses)
    force_limit : (6,) N
    holding_forces : (N, 6) N, without payload
    payload_capacity : (N,) kg, the largest payload at each pose (∞: no leg force grows)
    payload_leg : (N,) the leg (1-based) that limits it
    force_capacity : (N,) N, the largest external force at the platform origin in its worst
        direction
    worst_direction : (N, 3) unit vectors, base frame
    trajectory_payload : float or None, kg, the largest payload along the trajectory
    trajectory_time : float or None, s, when the limiting leg reaches its limit
    trajectory_leg : int or None (1-based)
    """

    poses: Pose
    force_limit: NDArray[np.float64]
    holding_forces: NDArray[np.float64]
    payload_capacity: NDArray[np.float64]
    payload_leg: NDArray[np.int64]
    force_capacity: NDArray[np.float64]
    worst_direction: NDArray[np.float64]
    trajectory_payload: float | None = None
    trajectory_time: float | None = None
    trajectory_leg: int | None = None
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def max_payload(self) -> float:
        """The payload (kg) every pose can hold: the minimum of :attr:`payload_capacity`."""
        return float(self.payload_capacity.min())

    @property
    def worst_pose(self) -> Pose:
        """The pose of :attr:`max_payload`."""
        return self.poses[int(np.argmin(self.payload_capacity))]

    @property
    def max_force(self) -> float:
        """The external force (N) every pose can take in every direction."""
        return float(self.force_capacity.min())

    @property
    def max_force_direction(self) -> NDArray[np.float64]:
        """The worst direction (3,) at the pose of :attr:`max_force`."""
        return self.worst_direction[int(np.argmin(self.force_capacity))]

    def summary(self) -> str:
        """A few lines: the static payload and force capacity and the trajectory's."""
        wp = self.worst_pose
        lines = [
            f"payload capacity over {len(self.poses)} poses: {self.max_payload:.6g} kg "
            f"(worst pose t = {np.round(wp.position, 4).tolist()} m, leg "
            f"{int(self.payload_leg[np.argmin(self.payload_capacity)]) + 1} at its "
            f"{self.force_limit.max():.6g} N limit)",
            f"external force capacity: {self.max_force:.6g} N in the worst direction "
            f"{np.round(self.max_force_direction, 3).tolist()}",
        ]
        if self.trajectory_payload is not None:
            lines.append(
                f"along the trajectory: {self.trajectory_payload:.6g} kg (leg "
                f"{self.trajectory_leg} at t = {self.trajectory_time:.4g} s)"
            )
        return "\n".join(lines)

    def to_pandas(self):
        """One row per pose: ``x_m``, ``y_m``, ``z_m``, ``payload_capacity_kg``,
        ``payload_leg``, ``force_capacity_N``, ``worst_dx`` … ``worst_dz``, and
        ``holding_force_1_N`` … ``holding_force_6_N``."""
        import pandas as pd

        t = np.atleast_2d(self.poses.position)
        data = {
            "x_m": t[:, 0],
            "y_m": t[:, 1],
            "z_m": t[:, 2],
            "payload_capacity_kg": self.payload_capacity,
            "payload_leg": self.payload_leg + 1,
            "force_capacity_N": self.force_capacity,
        }
        for k, c in enumerate("xyz"):
            data[f"worst_d{c}"] = self.worst_direction[:, k]
        for i in range(6):
            data[f"holding_force_{i + 1}_N"] = self.holding_forces[:, i]
        return pd.DataFrame(data)

    def plot(self, *, fig=None):
        """The payload capacity (kg) and the external force capacity (N, worst direction)
        over the poses, mapped on x and y (mm): each point the minimum over the poses that
        share its x and y (all heights and orientations)."""
        import matplotlib.pyplot as plt

        fig = fig or plt.figure(figsize=(11, 4.2), layout="constrained")
        axs = fig.subplots(1, 2)
        df = self.to_pandas()
        df["x_mm"], df["y_mm"] = (1e3 * df["x_m"]).round(6), (1e3 * df["y_m"]).round(6)
        low = df.groupby(["x_mm", "y_mm"], as_index=False)[
            ["payload_capacity_kg", "force_capacity_N"]
        ].min()
        for ax, (col, lab) in zip(
            axs,
            (
                ("payload_capacity_kg", "payload capacity (kg)"),
                ("force_capacity_N", "force capacity, worst direction (N)"),
            ),
            strict=True,
        ):
            sc = ax.scatter(low["x_mm"], low["y_mm"], c=low[col], s=40, cmap="viridis")
            ax.set_xlabel("x (mm)")
            ax.set_ylabel("y (mm)")
            ax.set_aspect("equal")
            ax.set_title(f"min over z: lowest {low[col].min():.4g}", fontsize=10)
            fig.colorbar(sc, ax=ax, label=lab)
        return fig


def _trajectory_forces(model, trajectory: Trajectory, times: NDArray) -> NDArray:
    poses = trajectory.pose(times)
    V, A = trajectory.twist(times), trajectory.accel(times)
    return np.stack([mech.inverse_dynamics(model, poses[k], V[k], A[k]) for k in range(times.size)])


#: s: the longest trajectory sampled by default (100 001 samples every 0.01 s)
MAX_SAMPLED_DURATION = 1000.0


def sample_times(trajectory: Trajectory, times: ArrayLike | None, dt: float = 0.01) -> NDArray:
    """The sample times (s) of a trajectory: ``times``, else every ``dt`` s over its
    duration (ParameterError if it has none)."""
    if times is None:
        if trajectory.duration is None:
            raise ParameterError("the trajectory has no duration: give times (s)")
        T = float(trajectory.duration)
        if not (np.isfinite(T) and 0 < T <= MAX_SAMPLED_DURATION):
            raise ParameterError(
                f"the trajectory's duration {T:g} s must lie in (0, {MAX_SAMPLED_DURATION:g}] s "
                f"when sampled every {dt:g} s; give times (s) for a longer one"
            )
        n = max(2, int(np.ceil(T / dt)) + 1)
        return np.linspace(0.0, T, n)
    t = np.asarray(times, dtype=float)
    if t.ndim != 1 or t.size < 1 or not np.all(np.isfinite(t)):
        raise ParameterError(f"times must be a finite 1-D array (s), got shape {t.shape}")
    return t


def trajectory_samples(platform, trajectory: Trajectory, times: ArrayLike | None) -> NDArray:
    """:func:`sample_times`, after checking that the trajectory stays in the platform's
    workspace over them (WorkspaceError naming the first time and limit it breaks)."""
    t = sample_times(trajectory, times)
    check_workspace(platform, trajectory, float(t[-1] - t[0]), t0=float(t[0]))
    return t


def load_capacity(
    model: Any,
    poses: Pose | None = None,
    *,
    force_limit: ArrayLike | None = None,
    trajectory: Trajectory | None = None,
    times: ArrayLike | None = None,
    resolution: int = 9,
    payload: Any = None,
    bounds: ArrayLike | None = None,
) -> LoadCapacityResult:
    """The largest payload and external force within the actuator force limits.

    Parameters
    ----------
    model : BondGraphModel or OrthogonalModel
    poses : Pose (batch), optional
        Default: the cell centres of :func:`~hexadyn.design.workspace.workspace` at the home
        orientation (``resolution`` cells per axis).
    force_limit : float or (6,), N
        |F_i| ≤ force_limit; default the platform's ``actuator_limits`` (force).
    trajectory : Trajectory, optional
        Also the largest payload along it (inverse dynamics at ``times``, default every
        0.01 s over its duration).
    resolution : int
        Workspace cells per axis of the default poses.
    payload : hexadyn.Payload, optional
        The shape of the payload (COM, inertia per kg), scaled in mass with its inertia, in
        place of any payload the model has; default a point mass added at the platform COM.
        The capacities are in kg of this payload.
    bounds : ((xmin, xmax), (ymin, ymax), (zmin, zmax)), m, optional
        The box of the default poses' workspace (needed for a platform without strokes).

    Raises
    ------
    ParameterError
        No force limit, or a bad one.
    WorkspaceError
        A pose where the holding forces already exceed the limit.
    """
    model = mech.check_model(model)
    Fmax = mech.actuator_limits(model, force=force_limit)["force"]
    if Fmax is None:
        raise ParameterError(
            "no actuator force limit: give force_limit (N; --force-limit on the command line) "
            "or force_max in the rig file's [actuator] table"
        )
    if poses is None:
        w = workspace(
            model.platform, model.platform.home.angles(), bounds=bounds, resolution=resolution
        )
        if not w.inside.any():
            raise WorkspaceError(
                f"none of the {resolution}^3 cells at the home orientation is inside the "
                "workspace: raise resolution (--resolution) or change the bounds (--bounds)"
            )
        X, Y, Z = np.meshgrid(*w.axes, indexing="ij")
        pts = np.stack([X[w.inside], Y[w.inside], Z[w.inside]], axis=1)
        poses = Pose(pts, np.broadcast_to(w.rotation, (len(pts), 3, 3)).copy())
    if not isinstance(poses, Pose):
        raise ParameterError(f"poses must be a hexadyn.Pose, got {type(poses).__name__}")
    if not poses.is_batch:
        poses = Pose(poses.position[None], poses.rotation[None])
    if poses.position.shape[0] == 0:
        raise ParameterError("poses is an empty batch: give at least one pose")
    if mech.is_rigid_payload(payload):
        per_unit = mech.payload_mass(payload)
        if not per_unit > 0:
            raise ParameterError(f"payload mass {per_unit} kg must be > 0 (a payload shape)")
        unit = mech.with_payload(model, payload)  # ParameterError where the model takes none
        model = model.with_payload(None)
    else:
        if payload is not None:
            raise ParameterError(f"payload must be a hexadyn.Payload (a shape), got {payload!r}")
        per_unit, unit = 1.0, mech.with_payload(model, 1.0)
    F0 = np.stack([mech.holding_forces(model, p) for p in poses])
    F1 = np.stack([mech.holding_forces(unit, p) for p in poses]) - F0
    over = np.abs(F0) > Fmax
    if over.any():
        k, i = (int(v) for v in np.argwhere(over)[0])
        raise WorkspaceError(
            f"pose {k}: holding force of leg {i + 1} = {F0[k, i]:.6g} N exceeds the "
            f"{Fmax[i]:.6g} N force limit without payload"
        )
    m_cap, m_leg = _headroom(F0, F1, Fmax)
    m_cap = m_cap * per_unit
    K = mech.actuator_jacobian(model, poses)  # (N, 6, 6)
    unit_forces = np.broadcast_to(np.vstack([np.zeros((3, 3)), np.eye(3)]), (K.shape[0], 6, 3))
    G = np.linalg.solve(np.swapaxes(K, -1, -2), unit_forces)  # leg forces (N) per N of force
    gnorm = np.linalg.norm(G, axis=-1)  # (N, 6)
    with np.errstate(divide="ignore"):
        f_leg = np.where(gnorm > 0, (Fmax - np.abs(F0)) / gnorm, np.inf)
    leg = np.argmin(f_leg, axis=1)
    rows = np.arange(len(leg))
    sign = np.where(F0[rows, leg] < 0, -1.0, 1.0)
    worst = sign[:, None] * G[rows, leg] / gnorm[rows, leg][:, None]
    res = dict(
        poses=poses,
        force_limit=Fmax,
        holding_forces=F0,
        payload_capacity=m_cap,
        payload_leg=m_leg,
        force_capacity=f_leg[rows, leg],
        worst_direction=worst,
    )
    if trajectory is not None:
        t = trajectory_samples(model.platform, trajectory, times)
        T0 = _trajectory_forces(model, trajectory, t)
        T1 = _trajectory_forces(unit, trajectory, t) - T0
        if np.any(np.abs(T0) > Fmax):
            k, i = (int(v) for v in np.argwhere(np.abs(T0) > Fmax)[0])
            raise WorkspaceError(
                f"the trajectory needs {T0[k, i]:.6g} N on leg {i + 1} at t = {t[k]:.4g} s "
                f"without payload, over the {Fmax[i]:.6g} N force limit"
            )
        s, leg = _headroom(T0, T1, Fmax)
        k = int(np.argmin(s))
        res.update(
            trajectory_payload=float(s[k]) * per_unit,
            trajectory_time=float(t[k]),
            trajectory_leg=int(leg[k]) + 1,
        )
    return LoadCapacityResult(**res)
