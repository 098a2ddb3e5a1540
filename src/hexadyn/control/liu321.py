"""Tracking control of the orthogonal 3-2-1 platform ([L12]; docs/orthogonal.md §6).

* Scenario (docs/orthogonal.md §6.2): the paper's ellipse Y_d = 2s sin(t + π/6),
  Z_d = s cos(t + π/6), γ_d = 0 (and X_d = β_d = α_d = 0), scaled by s (default 0.05; the
  paper's s = 1 is infeasible); initial pose s·(−1, …, −1) (6-DOF) or s·(−1, −1, −1) in
  (Y, Z, γ) (planar), at rest.
* Controllers (docs/orthogonal.md §6.1), all computed torque with the outer loop
  v = q̈_d + K_D ė + K_P e (+ K_I ∫e):

  - :class:`OrthogonalComputedTorque` — full 6-DOF: F = J_q⁻ᵀ (M_q v + C q̇ + G) through
    :meth:`~hexadyn.OrthogonalModel.inverse_dynamics_q`;
  - :class:`PlanarComputedTorque` — planar: u = B⁻¹ [diag(M, M, J_x) v + (0, M g, 0)];
  - :class:`PlanarOnFull` — the planar law driving the full mechanism (F = S u; unstable
    out of the plane, docs/orthogonal.md §6.3);
  - :class:`DrivePD` — PD on the drive coordinates with static gravity compensation.

* :func:`run_tracking` — one closed-loop run (continuous or ZOH-sampled, with optional
  position noise and plant-parameter error) returning a
  :class:`~hexadyn.control.metrics.TrackingResult`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.control.metrics import TrackingResult
from hexadyn.control.tracking import Gains, ZeroOrderHold, design_gains, simulate_closed_loop
from hexadyn.control.trajectories import Ellipse, Trajectory, check_workspace, describe_violation
from hexadyn.dynamics.orthogonal.model import COORDINATE_LABELS, COORDINATE_UNITS, OrthogonalModel
from hexadyn.dynamics.orthogonal.planar import (
    PLANAR_LABELS,
    PLANAR_UNITS,
    PlanarModel,
    out_of_plane_growth_rates,
)
from hexadyn.errors import ParameterError, WorkspaceError
from hexadyn.geometry.platform import Platform
from hexadyn.rotations import quat_multiply_wxyz

#: default scale of the paper's ellipse (docs/orthogonal.md §6.2)
NOMINAL_SCALE = 0.05
#: the planar coordinates (Y, Z, γ) inside q = (X, Y, Z, γ, β, α)
PLANAR_INDEX = (1, 2, 3)


def scaled_ellipse(scale: float = NOMINAL_SCALE) -> Ellipse:
    """The paper's reference scaled by s (docs/orthogonal.md §6.2): Y = 2s sin(t + π/6),
    Z = s cos(t + π/6), all other coordinates 0; period 2π s. ``scale=1`` is the paper's."""
    if not (np.isfinite(scale) and scale > 0):
        raise ParameterError(f"trajectory scale s = {scale} must be > 0")
    u = np.array([0.0, 2 * scale, 0, 0, 0, 0])
    v = np.array([0.0, 0, scale, 0, 0, 0])
    return Ellipse(np.zeros(6), u, v, 1.0, np.pi / 6)


def initial_coordinates(scale: float = NOMINAL_SCALE, *, planar: bool = False):
    """The paper's initial state (−1, −1, −1) scaled by s: q (6,) = −s·1
    for the 6-DOF model, q_p (3,) = −s·(1, 1, 1) for the planar one."""
    return -scale * np.ones(3 if planar else 6)


# --------------------------------------------------------------------------- controllers
class OrthogonalComputedTorque:
    """Full 6-DOF computed torque (docs/orthogonal.md §6.1): F = K⁻ᵀ W with the outer-loop v.

    Parameters
    ----------
    model : OrthogonalModel
        The controller's model (may differ from the plant's parameters).
    trajectory : Trajectory
        Reference q_d(t) in (X, Y, Z, γ, β, α).
    gains : Gains
        From :func:`~hexadyn.control.tracking.design_gains`.

    Called on the 13-entry state of :class:`~hexadyn.OrthogonalModel`; returns F (6,) N.
    """

    def __init__(self, model: OrthogonalModel, trajectory: Trajectory, gains: Gains) -> None:
        self.model, self.trajectory, self.gains = model, trajectory, gains
        self.n_integral = 6 if gains.integral else 0

    def error(self, t: float, y: NDArray) -> tuple[NDArray, NDArray]:
        q, qd = self.model.coordinates(y)
        qr, qrd, _ = self.trajectory.evaluate(t)
        return qr - q, qrd - qd

    def output(self, t: float, y: NDArray, z: NDArray | None = None) -> NDArray:
        q, qd = self.model.coordinates(y)
        qr, qrd, qrdd = self.trajectory.evaluate(t)
        g = self.gains
        v = qrdd + g.kd * (qrd - qd) + g.kp * (qr - q)
        if self.n_integral:
            v = v + g.ki * z
        return self.model.inverse_dynamics_q(q, qd, v)

    def integrand(self, t: float, y: NDArray) -> NDArray:
        return self.error(t, y)[0]

    def __call__(self, t: float, y: NDArray) -> NDArray:
        return self.output(t, y, np.zeros(self.n_integral))


class PlanarComputedTorque:
    """Planar computed torque (docs/orthogonal.md §6.1): u = B⁻¹ [diag(M, M, J_x) v + (0, M g, 0)].

    On the planar state [Y, Z, γ, Ẏ, Ż, γ̇]; returns the pair sums u (3,) N. The trajectory
    is a 6-coordinate one; its (Y, Z, γ) entries are used. ``printed=True`` uses the paper's
    γ = 0 matrix form; ``mass_diagonal=(M, M, M)`` the paper's printed mass matrix
    (docs/orthogonal.md §7).
    """

    def __init__(
        self,
        model: PlanarModel,
        trajectory: Trajectory,
        gains: Gains,
        *,
        printed: bool = False,
        mass_diagonal: ArrayLike | None = None,
    ) -> None:
        self.model, self.trajectory, self.gains = model, trajectory, gains
        self.n_integral = 3 if gains.integral else 0
        self.printed = printed
        self._ip = list(PLANAR_INDEX)
        #: diag(M, M, J_x) of the law; the paper prints (M, M, M)
        self.mass_diagonal = (
            model._Mdiag.copy() if mass_diagonal is None else np.asarray(mass_diagonal, float)
        )

    def _ref(self, t):
        qr, qrd, qrdd = self.trajectory.evaluate(t)
        return qr[self._ip], qrd[self._ip], qrdd[self._ip]

    def law(self, t: float, qp: NDArray, qpd: NDArray, z: NDArray | None = None) -> NDArray:
        qr, qrd, qrdd = self._ref(t)
        g = self.gains
        v = qrdd + g.kd * (qrd - qpd) + g.kp * (qr - qp)
        if self.n_integral:
            v = v + g.ki * z
        m = self.model
        rhs = self.mass_diagonal * v
        rhs[1] += m.mass * m.g
        B = m.printed_input_matrix(qp) if self.printed else m.input_matrix(qp)
        return np.linalg.solve(B, rhs)

    def output(self, t: float, y: NDArray, z: NDArray | None = None) -> NDArray:
        return self.law(t, y[:3], y[3:6], z)

    def integrand(self, t: float, y: NDArray) -> NDArray:
        return self._ref(t)[0] - y[:3]

    def __call__(self, t: float, y: NDArray) -> NDArray:
        return self.output(t, y, np.zeros(self.n_integral))


class PlanarOnFull:
    """The planar law applied to the full mechanism (docs/orthogonal.md §6.3): reads (Y, Z, γ) from
    the 13-entry state, returns F = S u (6,) with F_1 = 0, F_2 = F_3, F_4 = F_5."""

    def __init__(self, full: OrthogonalModel, planar: PlanarComputedTorque) -> None:
        self.full, self.planar = full, planar
        self.n_integral = planar.n_integral
        self._ip = list(PLANAR_INDEX)

    def _qp(self, y):
        q, qd = self.full.coordinates(y)
        return q[self._ip], qd[self._ip]

    def output(self, t, y, z=None):
        qp, qpd = self._qp(y)
        return self.planar.model.drive_forces(self.planar.law(t, qp, qpd, z))

    def integrand(self, t, y):
        return self.planar._ref(t)[0] - self._qp(y)[0]

    def __call__(self, t, y):
        return self.output(t, y, np.zeros(self.n_integral))


class DrivePD:
    """PD on the drive coordinates with static gravity compensation:

    F = F_eq(pose) + M [K_P (Δl_d − Δl) + K_D (Δl̇_d − Δl̇)], Δl_d = IK(q_d), Δl̇_d = K(q_d) v_d.

    A simple decentralised baseline; the gains scale with the platform mass M so that
    the translational axes get roughly the poles the gains name (the rotations do not).
    """

    def __init__(self, model: OrthogonalModel, trajectory: Trajectory, gains: Gains) -> None:
        self.model, self.trajectory, self.gains = model, trajectory, gains
        self.n_integral = 0

    def output(self, t, y, z=None):
        m = self.model
        pose, v = m.unpack(y)
        plat = m.platform
        pd = self.trajectory.pose(t)
        dl, dld = plat.actuator_coordinates(pose), m.jacobian(pose) @ v
        rl = plat.actuator_coordinates(pd)
        rld = m.jacobian(pd) @ self.trajectory.twist(t)
        g = self.gains
        return m.equilibrium_forces(pose) + m.mass * (g.kp * (rl - dl) + g.kd * (rld - dld))

    def integrand(self, t, y):
        return np.zeros(0)

    def __call__(self, t, y):
        return self.output(t, y)


def pose_noise(std_position: float, std_rotation: float):
    """Measurement noise on the 13-entry state: t += N(0, σ_t²) (m), A ← exp([δφ]×) A with
    δφ ~ N(0, σ_φ²) (rad); velocities exact (as from an ideal observer)."""

    for name, sd in (("std_position", std_position), ("std_rotation", std_rotation)):
        if not (np.isfinite(sd) and sd >= 0):
            raise ParameterError(f"{name} σ = {sd} must be finite and >= 0 (a standard deviation)")

    def apply(rng: np.random.Generator, y: NDArray) -> NDArray:
        y = np.array(y, dtype=float)
        y[:3] += rng.normal(0.0, std_position, 3)
        phi = rng.normal(0.0, std_rotation, 3)
        th = float(np.sqrt(phi @ phi))
        dq = np.r_[np.cos(th / 2), np.sinc(th / (2 * np.pi)) * 0.5 * phi]  # exp(φ) as wxyz
        y[3:7] = quat_multiply_wxyz(dq, y[3:7])  # A ← exp([φ]×) A
        return y

    return apply


def planar_noise(std_position: float, std_rotation: float):
    """Measurement noise on the planar state: Y, Z += N(0, σ_t²), γ += N(0, σ_φ²)."""

    for name, sd in (("std_position", std_position), ("std_rotation", std_rotation)):
        if not (np.isfinite(sd) and sd >= 0):
            raise ParameterError(f"{name} σ = {sd} must be finite and >= 0 (a standard deviation)")

    def apply(rng, y):
        y = np.array(y, dtype=float)
        y[:2] += rng.normal(0.0, std_position, 2)
        y[2] += rng.normal(0.0, std_rotation)
        return y

    return apply


def measured_growth_rate(
    t: NDArray, out_of_plane: NDArray, lo: float = 1e-12, hi: float = 1e-2
) -> float:
    """Exponential growth rate (1/s) of max |out-of-plane coordinate| in a run: the slope of
    log max|X, β, α| fitted where it lies between max(``lo``, 2 × its start) and ``hi``
    (NaN if it has fewer than five samples there)."""
    a = np.abs(np.asarray(out_of_plane)).max(axis=1)
    lo = max(lo, 2 * a[0])
    sel = (a > lo) & (a < hi)
    if np.count_nonzero(sel) < 5:
        return float("nan")
    return float(np.polyfit(np.asarray(t)[sel], np.log(a[sel]), 1)[0])


# --------------------------------------------------------------------------- runs
MODELS = ("full", "planar", "planar-on-full")
CONTROLLERS = ("ctc", "pd")


@dataclass(frozen=True)
class TrackingSetup:
    """What :func:`run_tracking` ran: model kind, controller kind, gains, scale, rate."""

    model: str
    controller: str
    gains: Gains
    scale: float
    rate: float | None
    noise: float
    plant_error: float


def check_scenario(
    platform: Platform,
    trajectory: Trajectory,
    duration: float,
    q0: ArrayLike | None = None,
    *,
    dt: float = 0.01,
) -> None:
    """Reject an infeasible scenario before running (docs/orthogonal.md §6.2): the initial pose and
    every sample of the reference must be inside the workspace.

    Raises
    ------
    WorkspaceError
        "... is outside the workspace at t = … s: drive i …", first time and drive.
    """
    check_workspace(platform, trajectory, duration, dt=dt, what="the reference trajectory")
    if q0 is not None:
        q0 = np.asarray(q0, dtype=float)
        pose0 = OrthogonalModel.pose_from_coordinates(q0)
        if not platform.in_workspace(pose0):
            raise WorkspaceError(
                "the initial pose is outside the workspace: " + describe_violation(platform, pose0)
            )


def run_tracking(
    platform: Platform,
    *,
    model: str = "full",
    controller: str = "ctc",
    trajectory: Trajectory | None = None,
    scale: float = NOMINAL_SCALE,
    duration: float = 20.0,
    q0: ArrayLike | None = None,
    gains: Gains | None = None,
    omega_n: float = 10.0,
    zeta: float = 1.0,
    integral: bool = False,
    rate: float | None = None,
    noise: float = 0.0,
    plant_error: float = 0.0,
    dt_out: float = 0.01,
    max_tilt_deg: float = 87.0,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    seed: int = 0,
) -> TrackingResult:
    """One closed-loop tracking run of the 3-2-1 platform (docs/orthogonal.md §6).

    Parameters
    ----------
    platform : Platform
        ``hd.preset("liu2012")`` or another 3-2-1 layout with a ``[rigid_body]`` section.
    model : {"full", "planar", "planar-on-full"}
        Plant and controller: 6-DOF computed torque on the 6-DOF model; the planar law on
        the planar model; or the planar law on the 6-DOF model (unstable, docs/orthogonal.md §6.3).
    controller : {"ctc", "pd"}
        Computed torque, or PD on drive coordinates with gravity compensation (full only).
    trajectory : Trajectory, optional
        Default :func:`scaled_ellipse` (``scale``).
    q0 : (6,) or (3,), optional
        Initial coordinates (rest). Default: :func:`initial_coordinates` for the ellipse,
        else the reference at t = 0.
    gains : Gains, optional
        Default :func:`design_gains` (``omega_n``, ``zeta``, ``integral``).
    rate : float, optional
        Zero-order-hold sampling rate, Hz (default continuous).
    noise : float
        Position-noise standard deviation, m and rad alike (needs ``rate``; e.g.
        1e-5 at 1 kHz).
    plant_error : float
        Relative error of the plant's mass and inertia (0.2 = plant 20 % heavier than the
        controller's model).
    max_tilt_deg : float
        The run stops when a rod tilts this far from its drive axis (short of the leg
        singularity at 90°).

    Returns
    -------
    TrackingResult
        coordinates q, reference, error, inputs (drive forces F_1..F_6, or pair sums for the
        planar model), ``info`` with the setup, max rod tilt (deg) and, for planar runs, the
        out-of-plane growth rates.
    """
    if model not in MODELS:
        raise ParameterError(f"unknown model {model!r}; expected one of {', '.join(MODELS)}")
    if controller not in CONTROLLERS:
        raise ParameterError(
            f"controller {controller!r} is not available for the 3-2-1 platform; expected one "
            f"of {', '.join(CONTROLLERS)}"
        )
    if controller == "pd" and model != "full":
        raise ParameterError("controller 'pd' (drive-space PD) runs on model 'full' only")
    if not (np.isscalar(noise) and np.isfinite(noise) and noise >= 0):
        raise ParameterError(
            f"measurement noise σ = {noise} (m, rad) must be finite and >= 0 (a standard deviation)"
        )
    if noise and rate is None:
        raise ParameterError("measurement noise needs a sampling rate (rate=... Hz)")
    if not (np.isfinite(plant_error) and plant_error > -1):
        raise ParameterError(f"plant_error = {plant_error} must be > -1")
    default_traj = trajectory is None
    traj = scaled_ellipse(scale) if default_traj else trajectory
    planar_plant = model == "planar"
    if q0 is None:
        if default_traj:
            q_init = initial_coordinates(scale)
        else:
            q_init = np.asarray(traj.coordinates(0.0), dtype=float)
    else:
        q_init = np.asarray(q0, dtype=float)
        if q_init.shape == (3,):
            q_init = np.array([0.0, *q_init, 0.0, 0.0])
        if q_init.shape != (6,):
            raise ParameterError(f"q0 must have 3 (planar) or 6 entries, got {q_init.shape}")
    if model != "full":
        q_init = q_init.copy()
        if planar_plant or q0 is None:
            q_init[[0, 4, 5]] = 0.0  # the planar scenario starts exactly planar
        ref = traj.evaluate(np.linspace(0.0, duration, 64))[0]
        off = np.abs(ref[:, [0, 4, 5]]).max()
        if off > 0:
            raise ParameterError(
                f"the planar controller needs X_d = beta_d = alpha_d = 0; the reference has "
                f"|out-of-plane| up to {off:.3g}"
            )
    check_scenario(platform, traj, duration, q_init)
    g = gains if gains is not None else design_gains(omega_n, zeta, integral=integral)

    full = OrthogonalModel(platform)
    k = 1.0 + plant_error
    info: dict[str, Any] = {}
    tilt_limit = np.deg2rad(max_tilt_deg)
    if planar_plant:
        pm = PlanarModel(platform)
        plant = pm.with_params(mass=pm.mass * k, inertia=pm.inertia * k)
        ctl: Any = PlanarComputedTorque(pm, traj, g)
        x0 = np.concatenate([q_init[list(PLANAR_INDEX)], np.zeros(3)])

        def tilt_of(x):
            q, _ = pm.embed(x[:3])
            return full.rod_tilt(full.pose_from_coordinates(q))

        noise_fn = planar_noise(noise, noise) if noise else None
    else:
        plant = full.with_params(mass=full.mass * k, inertia=full.inertia * k)
        if model == "planar-on-full":
            ctl = PlanarOnFull(full, PlanarComputedTorque(PlanarModel(platform), traj, g))
        elif controller == "pd":
            ctl = DrivePD(full, traj, g)
        else:
            ctl = OrthogonalComputedTorque(full, traj, g)
        x0 = full.state_from_coordinates(q_init)

        tilt_of = full.rod_tilt_of_state

        noise_fn = pose_noise(noise, noise) if noise else None

    def stop(t, x):
        try:
            return float(tilt_limit - np.max(tilt_of(x)))
        except WorkspaceError:
            return -1.0

    runner = ctl if rate is None else ZeroOrderHold(ctl, rate, noise_fn, seed)
    run = simulate_closed_loop(
        plant.rhs, runner, x0, duration, dt_out=dt_out, stop=stop, rtol=rtol, atol=atol
    )
    if planar_plant:
        q = run.x[:, :3]
        q_des = traj.coordinates(run.t)[:, list(PLANAR_INDEX)]
        labels, units = PLANAR_LABELS, PLANAR_UNITS
        inputs = ("F23", "F45", "F6")
        info["out_of_plane"] = out_of_plane_growth_rates(platform, omega_n=omega_n, zeta=zeta)
    else:
        q = np.array([full.coordinates(x)[0] for x in run.x])
        q_des = traj.coordinates(run.t)
        labels, units = COORDINATE_LABELS, COORDINATE_UNITS
        inputs = tuple(f"F{i}" for i in range(1, 7))
        if model == "planar-on-full":
            info["out_of_plane"] = out_of_plane_growth_rates(platform, omega_n=omega_n, zeta=zeta)
            info["measured_growth_rate"] = measured_growth_rate(run.t, q[:, [0, 4, 5]])
    tilts = np.array([tilt_of(x) for x in run.x])
    info["max_tilt_deg"] = float(np.rad2deg(tilts.max()))
    info["setup"] = TrackingSetup(model, controller, g, scale, rate, noise, plant_error)
    info["nfev"] = run.nfev
    return TrackingResult(
        run.t,
        q,
        q_des,
        run.u,
        labels,
        units,
        inputs,
        "N",
        run.status,
        run.message,
        info,
    )


__all__ = [
    "CONTROLLERS",
    "OrthogonalComputedTorque",
    "DrivePD",
    "MODELS",
    "NOMINAL_SCALE",
    "PlanarComputedTorque",
    "PlanarOnFull",
    "TrackingSetup",
    "check_scenario",
    "initial_coordinates",
    "measured_growth_rate",
    "planar_noise",
    "pose_noise",
    "run_tracking",
    "scaled_ellipse",
]
