"""Closed-loop control of the Stewart platform with voltage-driven DC motors (issue 7).

Every controller is a plain callable ``u = controller(t, x)``: the six armature voltages (V)
from the 19-entry model state x = [t | quaternion wxyz | ω | ṫ | i] of
:class:`~hexadyn.BondGraphModel`. Forces become voltages through the motor model
(spec yildiz-model.md §4.1: F = Kt·i, La di/dt = V − Ra i − Kt L̇)::

    i_d = F / Kt,     V = Ra i_d + Kt L̇ + k_i (i_d − i)       (La di_d/dt neglected)

The electrical time constant La/Ra is 0.15 ms on ``yildiz2012``, so the current follows i_d
almost at once; ``current_gain`` k_i (V/A) stiffens that loop further.

Controllers
-----------
:class:`JointPD`
    PD on the leg lengths with gravity compensation from the model's inverse dynamics
    (the static holding forces at the measured pose) — the classical decentralised joint
    controller (Siciliano et al., *Robotics*, §8.5.1, "PD control with gravity compensation").
:class:`ComputedTorque`
    Computed torque in task space (Siciliano §8.5.2 "inverse dynamics control"; Spong,
    Hutchinson & Vidyasagar §8.3): a = a_d + K_D (v_d − v) + K_P e, F = inverse_dynamics(pose,
    v, a), so that with the exact model the pose error obeys ë + K_D ė + K_P e = 0.
:class:`LQR`
    Linear-quadratic regulator on the full 18-state linearisation (spec §5, python-control
    ``lqr`` on :func:`hexadyn.to_statespace`, or scipy's Riccati solver) about the holding
    equilibrium, with inverse-dynamics feed-forward along the reference.

Voltage limits: :class:`Saturation` clips every controller's output at ±``v_limit`` (default
10 V). **Assumption**: ±10 V is the range of the rig's *driver command* ([Y12] §3, force
mode); using it as the armature-voltage limit is our assumption (errata), not the papers'.

:func:`track` runs a trajectory in closed loop (continuous, or sampled at ``rate`` Hz with a
zero-order hold and optional leg-length measurement noise) and returns a
:class:`StewartTracking` result with metrics (RMS / max error per pose coordinate, settling
time, peak voltage, fraction of time saturated, electrical energy used) and plots.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from hexadyn.control.tracking import (
    Gains,
    TrackingResult,
    ZeroOrderHold,
    design_gains,
    simulate_closed_loop,
    tracking_metrics,
)
from hexadyn.control.trajectories import LABELS, UNITS, Trajectory, check_workspace, circle
from hexadyn.dynamics.model import CURRENT, POS, QUAT, TWIST
from hexadyn.errors import ParameterError
from hexadyn.pose import Pose
from hexadyn.rotations import matrix_from_quat_wxyz

#: default voltage limit, V (the drivers' ±10 V command range; an assumption, see module doc)
V_LIMIT = 10.0

# the model's state slices (one definition: hexadyn.dynamics.model)
_POS, _QUAT, _TWIST, _CUR = POS, QUAT, TWIST, CURRENT


def _pose_of(x: NDArray) -> Pose:
    return Pose(x[_POS], matrix_from_quat_wxyz(x[_QUAT]))


def pose_error(reference: Pose, actual: Pose) -> NDArray[np.float64]:
    """Task-space error e = [e_φ, e_t] (6,), ordered like the twist [ω, ṫ].

    e_t = t_d − t (m); e_φ = rotation vector of R_d Rᵀ (rad, base frame), so that for small
    errors ė = v_d − v.
    """
    e_t = reference.position - actual.position
    e_phi = Rotation.from_matrix(reference.rotation @ actual.rotation.T).as_rotvec()
    return np.concatenate([e_phi, e_t])


def forces_to_voltages(
    model: Any, x: NDArray, forces: NDArray, *, current_gain: float = 0.0
) -> NDArray[np.float64]:
    """Voltages that make the motors produce leg forces ``forces`` (N) at state x.

    V = Ra F/Kt + Kt L̇ + k_i (F/Kt − i) (spec §4.1 motor equation, La di_d/dt neglected).
    """
    p = model.params
    kin = model.leg_kinematics(_pose_of(x), x[_TWIST])
    i_d = np.asarray(forces, dtype=float) / p.Kt
    return p.Ra * i_d + p.Kt * kin.Ldot + current_gain * (i_d - x[_CUR])


# --------------------------------------------------------------------------- saturation
@dataclass
class Saturation:
    """Clip a controller's voltages at ±``v_limit`` (V); ``None`` disables the limit.

    Calling it returns the applied (clipped) voltages; :meth:`raw` the unclipped command, so
    results can report when and how often the limit was active.
    """

    controller: Any
    v_limit: float | None = V_LIMIT

    def __post_init__(self) -> None:
        if self.v_limit is not None and not (np.isfinite(self.v_limit) and self.v_limit > 0):
            raise ParameterError(f"voltage limit must be > 0 V or None, got {self.v_limit}")

    def raw(self, t: float, x: NDArray) -> NDArray[np.float64]:
        return np.asarray(self.controller(t, x), dtype=float)

    def __call__(self, t: float, x: NDArray) -> NDArray[np.float64]:
        u = self.raw(t, x)
        if self.v_limit is None:
            return u
        return np.clip(u, -self.v_limit, self.v_limit)


# --------------------------------------------------------------------------- controllers
def _reference(trajectory: Trajectory, t: float) -> tuple[Pose, NDArray, NDArray]:
    return trajectory.pose(t), trajectory.twist(t), trajectory.accel(t)


@dataclass
class ComputedTorque:
    """Task-space computed torque (inverse-dynamics control) for the Stewart model.

    a = a_d + K_D (v_d − v) + K_P e (e from :func:`pose_error`),
    F = model.inverse_dynamics(pose, v, a) (spec §4.1: F = K^L⁻ᵀ(Ĩ a + G v − Q_fric − Q_grav)),
    V = :func:`forces_to_voltages`. With the exact model and no saturation the error obeys
    ë + K_D ė + K_P e = 0 in every coordinate (up to the 0.15 ms current lag).

    Parameters
    ----------
    model : BondGraphModel
        The controller's model (may differ from the plant's for robustness studies).
    trajectory : Trajectory
    gains : Gains, optional
        Default :func:`~hexadyn.control.tracking.design_gains` (ω_n = 20 rad/s, ζ = 1).
    current_gain : float
        k_i, V/A, of the current loop (default 0: open-loop motor inversion).
    """

    model: Any
    trajectory: Trajectory
    gains: Gains = field(default_factory=lambda: design_gains(20.0, 1.0))
    current_gain: float = 0.0

    def forces(self, t: float, x: NDArray) -> NDArray[np.float64]:
        pose = _pose_of(x)
        v = x[_TWIST]
        ref, v_d, a_d = _reference(self.trajectory, t)
        a = a_d + self.gains.kd * (v_d - v) + self.gains.kp * pose_error(ref, pose)
        return self.model.inverse_dynamics(pose, v, a)

    def __call__(self, t: float, x: NDArray) -> NDArray[np.float64]:
        return forces_to_voltages(self.model, x, self.forces(t, x), current_gain=self.current_gain)


@dataclass
class JointPD:
    """Leg-space PD with gravity compensation.

    F = F_hold(pose) + K_P (L_d − L) + K_D (L̇_d − L̇), with F_hold the model's static holding
    forces at the measured pose (``inverse_dynamics(pose, 0, 0)``), L_d, L̇_d from the
    reference by inverse kinematics and K^L. Gains K_P (N/m), K_D (N·s/m) default to
    m_eff ω_n² and 2ζω_n m_eff with m_eff the mean diagonal of the leg-space inertia
    K^L⁻ᵀ Ĩ K^L⁻¹ at home (ω_n = 20 rad/s, ζ = 1).
    """

    model: Any
    trajectory: Trajectory
    kp: float | None = None
    kd: float | None = None
    omega_n: float = 20.0
    zeta: float = 1.0
    current_gain: float = 0.0

    def __post_init__(self) -> None:
        if self.kp is None or self.kd is None:
            plat = self.model.platform
            home = plat.home if plat.home is not None else self.trajectory.pose(0.0)
            K = plat.jacobian(home)
            Kinv = np.linalg.inv(K)
            m_eff = float(np.mean(np.diag(Kinv.T @ self.model.virtual_inertia(home) @ Kinv)))
            if self.kp is None:
                self.kp = m_eff * self.omega_n**2
            if self.kd is None:
                self.kd = 2 * self.zeta * self.omega_n * m_eff

    def forces(self, t: float, x: NDArray) -> NDArray[np.float64]:
        plat = self.model.platform
        pose = _pose_of(x)
        kin = self.model.leg_kinematics(pose, x[_TWIST])
        ref, v_d, _ = _reference(self.trajectory, t)
        st = plat.inverse_kinematics(ref)
        L_d = st.lengths
        Ld_d = plat.jacobian(ref) @ v_d
        hold = self.model.holding_forces(pose)
        return hold + self.kp * (L_d - kin.L) + self.kd * (Ld_d - kin.Ldot)

    def __call__(self, t: float, x: NDArray) -> NDArray[np.float64]:
        return forces_to_voltages(self.model, x, self.forces(t, x), current_gain=self.current_gain)


def _default_weights(model: Any) -> tuple[NDArray, NDArray]:
    """Bryson's rule: 1 mm, 10 mrad, 0.1 m/s, 1 rad/s, 1 A, 1 V."""
    q = np.r_[np.full(3, 1e-3), np.full(3, 1e-2), np.full(3, 1.0), np.full(3, 0.1), np.full(6, 1.0)]
    return np.diag(1.0 / q**2), np.eye(6)


def lqr_gain(A: NDArray, B: NDArray, Q: NDArray, R: NDArray) -> NDArray[np.float64]:
    """K of u = −K x minimising ∫ xᵀQx + uᵀRu: python-control ``lqr`` when installed, else
    ``scipy.linalg.solve_continuous_are``."""
    try:
        import control

        K, _, _ = control.lqr(A, B, Q, R)
        return np.asarray(K, dtype=float)
    except ImportError:
        from scipy.linalg import solve_continuous_are

        P = solve_continuous_are(A, B, Q, R)
        return np.linalg.solve(R, B.T @ P)


@dataclass
class LQR:
    """LQR about the holding equilibrium at ``operating_pose`` with feed-forward.

    The gain K (6×18) comes from the full linearisation (spec §5; states [δt, δφ, ω, ṫ, i])
    at the operating pose. Along the reference, x_ref(t) is the trajectory's pose and twist
    with the currents of the model's inverse dynamics, u_ff those voltages, and

        V = u_ff(t) − K [t − t_d, rotvec(R R_dᵀ), ω − ω_d, ṫ − ṫ_d, i − i_d].

    Since the reference is an exact solution of the model under u_ff, a held step has no
    steady error in the design model.

    Parameters
    ----------
    Q, R : arrays (18, 18), (6, 6), optional
        Weights; default Bryson's rule (1 mm, 10 mrad, 0.1 m/s, 1 rad/s, 1 A; 1 V).
    """

    model: Any
    trajectory: Trajectory
    operating_pose: Pose | None = None
    Q: NDArray | None = None
    R: NDArray | None = None
    K: NDArray = field(init=False)
    A: NDArray = field(init=False)
    B: NDArray = field(init=False)

    def __post_init__(self) -> None:
        pose = self.operating_pose
        if pose is None:
            home = self.model.platform.home
            pose = home if home is not None else self.trajectory.pose(0.0)
            self.operating_pose = pose
        x0 = self.model.state(pose)
        u0 = self.model.holding_voltages(pose)
        self.A, self.B = self.model.linearize(x0, u0)
        Qd, Rd = _default_weights(self.model)
        Q = Qd if self.Q is None else np.asarray(self.Q, dtype=float)
        R = Rd if self.R is None else np.asarray(self.R, dtype=float)
        if Q.shape != (18, 18) or R.shape != (6, 6):
            raise ParameterError(
                f"LQR weights must be (18, 18) and (6, 6), got {Q.shape}, {R.shape}"
            )
        self.K = lqr_gain(self.A, self.B, Q, R)

    def closed_loop_poles(self) -> NDArray[np.complex128]:
        """Eigenvalues of A − BK of the design linearisation (all Re < 0 if it stabilises)."""
        return np.linalg.eigvals(self.A - self.B @ self.K)

    def __call__(self, t: float, x: NDArray) -> NDArray[np.float64]:
        ref, v_d, a_d = _reference(self.trajectory, t)
        ff = self.model.inverse_dynamics_full(ref, v_d, a_d)
        pose = _pose_of(x)
        dx = np.empty(18)
        dx[0:3] = pose.position - ref.position
        dx[3:6] = Rotation.from_matrix(pose.rotation @ ref.rotation.T).as_rotvec()
        dx[6:12] = x[_TWIST] - v_d
        dx[12:18] = x[_CUR] - ff.currents
        return ff.voltages - self.K @ dx


# --------------------------------------------------------------------------- runs
@dataclass
class StewartTracking(TrackingResult):
    """A Stewart-platform tracking run: :class:`TrackingResult` (t, q, q_des, u = applied
    voltages, …) plus the raw controller command ``u_raw`` (N, 6), the plant states ``x``
    (N, 19), the voltage limit and the electrical input energy."""

    x: NDArray[np.float64] | None = None
    u_raw: NDArray[np.float64] | None = None
    v_limit: float | None = V_LIMIT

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
        """Electrical input energy ∫ Σ V_i i_i dt (J), trapezoidal over the samples."""
        p = np.sum(self.u * self.x[:, _CUR], axis=1)
        return float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(self.t)))

    @property
    def peak_voltage(self) -> float:
        """max |V| applied, V."""
        return float(np.max(np.abs(self.u)))

    def report(self, t_from: float | None = None) -> dict[str, Any]:
        """Metrics: per-coordinate RMS / max error / settling time, peak voltage, saturated
        fraction, energy used."""
        m = self.metrics(t_from, bands=self.info.get("bands", 1e-4))
        return {
            "errors": m,
            "peak_voltage": self.peak_voltage,
            "saturation_fraction": self.saturation_fraction,
            "energy_used": self.energy_used,
            "status": self.status,
        }

    def summary(self, t_from: float | None = None) -> str:
        base = super().summary(t_from)
        extra = [
            f"voltage limit: {'none' if self.v_limit is None else f'±{self.v_limit:g} V'}; "
            f"saturated {100 * self.saturation_fraction:.1f} % of the time"
            + (
                f" (first at t = {self.t[np.argmax(self.saturated)]:.3g} s)"
                if self.saturated.any()
                else ""
            ),
            f"electrical energy used: {self.energy_used:.4g} J",
        ]
        return base + "\n" + "\n".join(extra)


def plot_voltages(result: StewartTracking, *, ax=None):
    """Applied voltages V1…V6 over time with the limit drawn; returns the figure."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 3))
    else:
        fig = ax.figure
    for j in range(result.u.shape[1]):
        ax.plot(result.t, result.u[:, j], lw=1.0, label=f"V{j + 1}")
    if result.v_limit is not None:
        for sgn in (-1, 1):
            ax.axhline(sgn * result.v_limit, color="k", ls=":", lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("armature voltage [V]")
    ax.legend(ncol=6, fontsize=7, loc="upper right")
    ax.grid(alpha=0.3)
    return fig


def make_controller(model: Any, trajectory: Trajectory, kind: str = "ctc", **kw: Any):
    """Controller by name: ``"pd"`` (:class:`JointPD`), ``"ctc"`` (:class:`ComputedTorque`)
    or ``"lqr"`` (:class:`LQR`); keyword arguments go to the class."""
    kinds = {"pd": JointPD, "ctc": ComputedTorque, "lqr": LQR}
    if kind not in kinds:
        raise ParameterError(f"unknown controller {kind!r}; expected one of {', '.join(kinds)}")
    return kinds[kind](model, trajectory, **kw)


def default_circle(model: Any, radius: float = 0.02, frequency: float = 0.5) -> Trajectory:
    """The "20 mm, 0.5 Hz circle": horizontal, centred at home (errata)."""
    home = model.platform.home
    centre = np.r_[home.position, home.angles()]
    return circle(centre, radius, frequency, plane=(0, 1))


def track(
    model: Any,
    trajectory: Trajectory,
    controller: Any = "ctc",
    *,
    duration: float | None = None,
    x0: ArrayLike | None = None,
    plant: Any | None = None,
    v_limit: float | None = V_LIMIT,
    rate: float | None = None,
    noise: float = 0.0,
    seed: int | None = 0,
    dt_out: float = 0.005,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    method: str = "LSODA",
    check: bool = True,
    bands: float = 1e-4,
    backend: str = "auto",
    **controller_kw: Any,
) -> StewartTracking:
    """Run ``trajectory`` in closed loop on the Stewart model.

    Parameters
    ----------
    model : BondGraphModel
        The controller's model, and the plant unless ``plant`` is given.
    trajectory : Trajectory
        Checked against strokes and joint limits first (``check``): a reference leaving the
        workspace is rejected with the first infeasible time and leg.
    controller : "pd" | "ctc" | "lqr" | callable u = f(t, x)
    duration : float, s
        Default: the trajectory's own duration, else 2 s.
    x0 : (19,), optional
        Initial state; default: at rest at home with the holding currents.
    v_limit : float or None
        Voltage saturation, V (default ±10 V, see module doc); None disables it.
    rate : float, optional
        Sample the controller at ``rate`` Hz with a zero-order hold (the plant is advanced by
        RK4 sub-steps short enough for the −Ra/La electrical pole); default continuous.
    noise : float
        σ (m) of Gaussian noise on the measured leg lengths, applied through the pose (the
        measured pose is FK of the noisy lengths); needs ``rate``.
    method, rtol, atol, dt_out
        Continuous runs: ``solve_ivp`` method (default LSODA, which switches to its stiff
        BDF mode for the −Ra/La electrical poles: about 4× faster than Radau here), tolerances
        and output spacing (s).
    backend : "auto" | "numpy" | "numba"
        Sampled runs (``rate`` given) of the named controllers (or a :class:`ComputedTorque`,
        :class:`JointPD` or :class:`LQR` instance) on the papers' model, without ``noise``,
        run in one compiled call (:func:`hexadyn.control.closed_loop.sampled_tracking`: the same
        RK4 sub-steps, equal to the numpy loop to ≤ 1e-9 m / rad; at 1 kHz ≈ 50× real time
        against the numpy loop's 0.2×) with "auto" (the default) when numba is installed,
        else on the numpy path; "numba" demands the compiled loop
        (:class:`hexadyn.dynamics.compiled.BackendError` if it does not apply), "numpy" the plain loop.
        Measurement noise, plain callables and continuous runs always take the numpy path
        (noise needs forward kinematics per sample). ``info["backend"]`` says which ran.

    Raises
    ------
    BackendError
        ``backend="numba"`` where the compiled loop does not apply (reason named).
    """
    if backend not in ("auto", "numpy", "numba"):
        raise ParameterError(f"backend must be 'auto', 'numpy' or 'numba', got {backend!r}")
    plant = model if plant is None else plant
    plat = model.platform
    if duration is None:
        duration = trajectory.duration or 2.0
    if not (np.isfinite(duration) and duration > 0):
        raise ParameterError(f"duration must be > 0 s, got {duration}")
    if rate is not None and not (np.isfinite(rate) and rate > 0):
        raise ParameterError(f"sampling rate {rate} Hz must be finite and > 0")
    if not (np.isfinite(noise) and noise >= 0):
        raise ParameterError(f"measurement noise σ = {noise} m must be finite and >= 0")
    if check:
        check_workspace(plat, trajectory, duration, what="reference trajectory")
    if isinstance(controller, str):
        ctl = make_controller(model, trajectory, controller, **controller_kw)
    elif callable(controller):
        ctl = controller
    else:
        raise ParameterError(f"controller must be a name or callable, got {controller!r}")
    sat = Saturation(ctl, v_limit)
    if x0 is None:
        home = plat.home if plat.home is not None else trajectory.pose(0.0)
        x0 = plant.state(home)
    x0 = np.asarray(x0, dtype=float)
    if noise and not rate:
        raise ParameterError("measurement noise needs a sampled controller: give rate (Hz)")

    def stop(t: float, x: NDArray) -> float:
        st = plat.inverse_kinematics(_pose_of(x))
        if plat.stroke is None:
            return 1.0
        return float(
            min(np.min(st.lengths - plat.stroke[:, 0]), np.min(plat.stroke[:, 1] - st.lengths))
        )

    use_fast = False
    if backend != "numpy":
        from hexadyn.control.closed_loop import supports_tracking

        use_fast = bool(rate) and not noise and supports_tracking(ctl, plant)
        if backend == "numba" and not use_fast:
            _why_not_compiled(ctl, plant, rate, noise)
    U_raw = None
    if rate and use_fast:
        from hexadyn.control.closed_loop import sampled_tracking

        p = plant.params
        substeps = max(1, int(np.ceil((1.0 / rate) * (p.Ra / p.La) / 2.0)))
        run = sampled_tracking(
            ctl, plant, x0, duration, rate, v_limit=v_limit, substeps=substeps, stroke=plat.stroke
        )
        U_raw = run.u_raw
    elif rate:
        p = plant.params
        Ts = 1.0 / rate
        substeps = max(1, int(np.ceil(Ts * (p.Ra / p.La) / 2.0)))
        noisy = None
        if noise:
            noisy = _leg_noise(plat, noise)
        run = simulate_closed_loop(
            plant.rhs,
            ZeroOrderHold(sat, rate, noisy, seed),
            x0,
            duration,
            stop=stop,
            substeps=substeps,
        )
    else:
        run = simulate_closed_loop(
            plant.rhs,
            sat,
            x0,
            duration,
            dt_out=dt_out,
            stop=stop,
            rtol=rtol,
            atol=atol,
            method=method,
        )
    T, X = run.t, run.x
    poses = Pose(X[:, _POS], matrix_from_quat_wxyz(X[:, _QUAT]))
    q = np.c_[poses.position, poses.angles()]
    q_des = trajectory.coordinates(T)
    U = run.u
    # the run records the applied (clipped) voltages; recompute the raw command at the same
    # samples for the saturation report (noise-free measurement)
    if U_raw is None:
        U_raw = np.array([sat.raw(t, x) for t, x in zip(T, X, strict=True)])
    name = controller if isinstance(controller, str) else type(controller).__name__
    return StewartTracking(
        t=T,
        q=q,
        q_des=q_des,
        u=U,
        labels=LABELS,
        units=UNITS,
        input_labels=tuple(f"V{i}" for i in range(1, 7)),
        input_unit="V",
        status=run.status,
        message=(run.message + ": a leg reached its stroke limit") if run.message else "",
        info={
            "controller": name,
            "rate": rate,
            "noise": noise,
            "bands": bands,
            "backend": "numba" if use_fast else "numpy",
        },
        x=X,
        u_raw=U_raw,
        v_limit=v_limit,
    )


def _why_not_compiled(ctl: Any, plant: Any, rate: float | None, noise: float) -> None:
    """Raise BackendError saying why ``backend="numba"`` cannot run this loop compiled."""
    from hexadyn.dynamics.compiled import BackendError, _kernels, supports

    if not rate:
        raise BackendError("the compiled closed loop is sampled: give rate (Hz) or backend='auto'")
    if noise:
        raise BackendError(
            "measurement noise runs on the numpy path only (it needs forward kinematics per "
            "sample): use backend='auto' or 'numpy'"
        )
    if type(ctl) not in (ComputedTorque, JointPD, LQR):
        raise BackendError(
            f"no compiled kernel for controller {type(ctl).__name__}; compiled: "
            "ComputedTorque, JointPD, LQR ('ctc', 'pd', 'lqr'); use backend='numpy'"
        )
    from hexadyn.control.closed_loop import _unwrap

    for what, m in (("controller model", ctl.model), ("plant", plant)):
        if not supports(_unwrap(m)):
            raise BackendError(
                f"no compiled kernels for the {what} ({type(m).__name__}); the compiled loop "
                "covers the papers' model (BondGraphModel with PaperLegs)"
            )
    _kernels()  # numba missing: BackendError with the install hint
    raise BackendError("the compiled closed loop does not apply")  # pragma: no cover


def _leg_noise(plat, sigma: float):
    """Noise on the measured leg lengths, mapped to the measured pose by forward kinematics."""

    def apply(rng: np.random.Generator, x: NDArray) -> NDArray:
        pose = _pose_of(x)
        L = plat.inverse_kinematics(pose).lengths + rng.normal(0.0, sigma, 6)
        meas = plat.forward_kinematics(L, pose, check_stroke=False)
        y = np.array(x, dtype=float)
        y[_POS] = meas.position
        y[_QUAT] = Rotation.from_matrix(meas.rotation).as_quat(scalar_first=True)
        return y

    return apply


__all__ = [
    "LQR",
    "V_LIMIT",
    "ComputedTorque",
    "JointPD",
    "Saturation",
    "StewartTracking",
    "default_circle",
    "forces_to_voltages",
    "lqr_gain",
    "make_controller",
    "plot_voltages",
    "pose_error",
    "track",
    "tracking_metrics",
]
