"""Voltage-limited controllers of the Stewart platform with voltage-driven DC motors.

Every controller is a callable ``u = controller(t, x)``: the six armature voltages (V) from
the 19-entry model state x = [t | quaternion wxyz | ω | ṫ | i] of
:class:`~hexadyn.dynamics.model.BondGraphModel`. Forces become voltages through the motor
model (docs/model.md: F = Kt·i, La di/dt = V − Ra i − Kt L̇)::

    i_d = F / Kt,     V = Ra i_d + Kt L̇ + k_i (i_d − i)       (La di_d/dt neglected)

The electrical time constant La/Ra is 0.15 ms on ``yildiz2012``, so the current follows i_d
almost at once; ``current_gain`` k_i (V/A) stiffens that loop further.

The control laws are the kernels of :mod:`hexadyn.control.closed_loop_kernels`; ``__call__``
evaluates them with the controller model's own inverse dynamics and leg kinematics (any leg
model), and :func:`hexadyn.control.closed_loop.track` runs sampled loops of these three
classes in one compiled call.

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
    Linear-quadratic regulator on the full 18-state linearisation (docs/model.md; python-control
    ``lqr`` on :func:`hexadyn.to_statespace`, or scipy's Riccati solver) about the holding
    equilibrium, with inverse-dynamics feed-forward along the reference.

Voltage limits: :class:`Saturation` clips every controller's output at ±``v_limit`` (default
10 V). **Assumption**: ±10 V is the range of the rig's *driver command* ([Y12] §3, force
mode); using it as the armature-voltage limit is our assumption, not the papers'.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import solve_continuous_are

import hexadyn.control.closed_loop_kernels as kc
from hexadyn.control.tracking import Gains, design_gains
from hexadyn.control.trajectories import Trajectory
from hexadyn.dynamics.model import CURRENT, POS, QUAT, TWIST
from hexadyn.errors import ParameterError
from hexadyn.pose import Pose
from hexadyn.rotations import matrix_from_quat_wxyz

#: default voltage limit, V (the drivers' ±10 V command range; an assumption, see module doc)
V_LIMIT = 10.0


def _c(a: Any, shape: tuple[int, ...] | None = None) -> NDArray[np.float64]:
    """``a`` as a C-contiguous float64 array (broadcast to ``shape`` if given)."""
    a = np.asarray(a, dtype=float)
    if shape is not None:
        a = np.broadcast_to(a, shape)
    return np.ascontiguousarray(a, dtype=float)


def _pose_of(x: NDArray) -> Pose:
    return Pose(x[POS], matrix_from_quat_wxyz(x[QUAT]))


def reference_at(trajectory: Trajectory, t: float) -> tuple[Pose, NDArray, NDArray]:
    """(pose, twist [ω, ṫ] (6,), accel [ω̇, ẗ] (6,)) of the reference at time t, s."""
    return trajectory.pose(t), _c(trajectory.twist(t)), _c(trajectory.accel(t))


def pose_error(reference: Pose, actual: Pose) -> NDArray[np.float64]:
    """Task-space error e = [e_φ, e_t] (6,), ordered like the twist [ω, ṫ].

    e_t = t_d − t (m); e_φ = rotation vector of R_d Rᵀ (rad, base frame), so that for small
    errors ė = v_d − v.
    """
    e = np.empty(6)
    kc.pose_error(
        _c(reference.position), _c(reference.rotation), _c(actual.position), _c(actual.rotation), e
    )
    return e


def forces_to_voltages(
    model: Any, x: NDArray, forces: NDArray, *, current_gain: float = 0.0
) -> NDArray[np.float64]:
    """Voltages (6,), V, that make the motors produce leg forces ``forces`` (6,), N, at
    state x (19,): V = Ra F/Kt + Kt L̇ + k_i (F/Kt − i) (La di_d/dt neglected)."""
    x = _c(x)
    _, Ld = kc.leg_lengths(x, model.kernel_data)  # L̇ = K^L v, compiled
    return _voltages(model, x, _c(forces, (6,)), Ld, current_gain)


def _voltages(model: Any, x: NDArray, F: NDArray, Ld: NDArray, current_gain: float) -> NDArray:
    p = model.params
    u = np.empty(6)
    kc.motor_voltages(F, _c(Ld), _c(x[CURRENT]), float(p.Ra), float(p.Kt), float(current_gain), u)
    return u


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
        """The unclipped command (6,), V."""
        return np.asarray(self.controller(t, x), dtype=float)

    def __call__(self, t: float, x: NDArray) -> NDArray[np.float64]:
        u = self.raw(t, x)
        if self.v_limit is None:
            return u
        return np.clip(u, -self.v_limit, self.v_limit)


# --------------------------------------------------------------------------- controllers
@dataclass
class ComputedTorque:
    """Task-space computed torque (inverse-dynamics control) for the Stewart model.

    a = a_d + K_D (v_d − v) + K_P e (e from :func:`pose_error`),
    F = model.inverse_dynamics(pose, v, a) ([Y12] eq. (17): F = K^L⁻ᵀ(Ĩ a + G v − Q_fric −
    Q_grav)), V = :func:`forces_to_voltages`. With the exact model and no saturation the error
    obeys ë + K_D ė + K_P e = 0 in every coordinate (up to the 0.15 ms current lag).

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

    @property
    def outer_gains(self) -> tuple[NDArray, NDArray]:
        """(K_P, K_D) as (6,) arrays, 1/s², 1/s."""
        return _c(self.gains.kp, (6,)), _c(self.gains.kd, (6,))

    def forces(self, t: float, x: NDArray) -> NDArray[np.float64]:
        """Leg forces F (6,), N, at time t (s) and state x (19,)."""
        x = _c(x)
        pose = _pose_of(x)
        v = x[TWIST]
        ref, v_d, a_d = reference_at(self.trajectory, t)
        kp, kd = self.outer_gains
        a = np.empty(6)
        kc.ctc_acceleration(
            _c(pose.position), _c(pose.rotation), v, _c(ref.position), _c(ref.rotation),
            v_d, a_d, kp, kd, a,
        )  # fmt: skip
        return self.model.inverse_dynamics(pose, v, a)

    def __call__(self, t: float, x: NDArray) -> NDArray[np.float64]:
        x = _c(x)
        F = _c(self.forces(t, x))
        _, Ld = kc.leg_lengths(x, self.model.kernel_data)  # L̇ = K^L v, compiled
        return _voltages(self.model, x, F, Ld, self.current_gain)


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

    @property
    def leg_gains(self) -> tuple[NDArray, NDArray]:
        """(K_P, K_D) as (6,) arrays, N/m, N·s/m."""
        return _c(self.kp, (6,)), _c(self.kd, (6,))

    def _forces(self, t: float, x: NDArray) -> tuple[NDArray, NDArray]:
        pose = _pose_of(x)
        kin = self.model.leg_kinematics(pose, x[TWIST])
        ref, v_d, _ = reference_at(self.trajectory, t)
        kin_d = self.model.leg_kinematics(ref, v_d)
        hold = _c(self.model.holding_forces(pose))
        kp, kd = self.leg_gains
        F = np.empty(6)
        kc.pd_forces(hold, kp, kd, _c(kin_d.L), _c(kin.L), _c(kin_d.Ldot), _c(kin.Ldot), F)
        return F, kin.Ldot

    def forces(self, t: float, x: NDArray) -> NDArray[np.float64]:
        """Leg forces F (6,), N, at time t (s) and state x (19,)."""
        return self._forces(t, _c(x))[0]

    def __call__(self, t: float, x: NDArray) -> NDArray[np.float64]:
        x = _c(x)
        F, Ld = self._forces(t, x)
        return _voltages(self.model, x, F, Ld, self.current_gain)


def _default_weights() -> tuple[NDArray, NDArray]:
    """Bryson's rule: 1 mm, 10 mrad, 0.1 m/s, 1 rad/s, 1 A, 1 V."""
    q = np.r_[np.full(3, 1e-3), np.full(3, 1e-2), np.full(3, 1.0), np.full(3, 0.1), np.full(6, 1.0)]
    return np.diag(1.0 / q**2), np.eye(6)


def lqr_gain(A: NDArray, B: NDArray, Q: NDArray, R: NDArray) -> NDArray[np.float64]:
    """K (m, n) of u = −K x minimising ∫ xᵀQx + uᵀRu for A (n, n), B (n, m), Q (n, n),
    R (m, m): python-control's ``lqr`` when installed, else K = R⁻¹ Bᵀ P with P from
    ``scipy.linalg.solve_continuous_are``."""
    try:
        import control
    except ImportError:
        P = solve_continuous_are(A, B, Q, R)
        return np.linalg.solve(R, B.T @ P)
    K, _, _ = control.lqr(A, B, Q, R)
    return np.asarray(K, dtype=float)


@dataclass
class LQR:
    """LQR about the holding equilibrium at ``operating_pose`` with feed-forward.

    The gain K (6×18) comes from the full linearisation (docs/model.md; states [δt, δφ, ω, ṫ,
    i]) at the operating pose. Along the reference, x_ref(t) is the trajectory's pose and
    twist with the currents of the model's inverse dynamics, u_ff those voltages, and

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
        Qd, Rd = _default_weights()
        Q = Qd if self.Q is None else np.asarray(self.Q, dtype=float)
        R = Rd if self.R is None else np.asarray(self.R, dtype=float)
        if Q.shape != (18, 18) or R.shape != (6, 6):
            raise ParameterError(
                f"LQR weights must be (18, 18) and (6, 6), got {Q.shape}, {R.shape}"
            )
        self.K = _c(lqr_gain(self.A, self.B, Q, R))

    def closed_loop_poles(self) -> NDArray[np.complex128]:
        """Eigenvalues of A − BK of the design linearisation (all Re < 0 if it stabilises)."""
        return np.linalg.eigvals(self.A - self.B @ self.K)

    def __call__(self, t: float, x: NDArray) -> NDArray[np.float64]:
        x = _c(x)
        ref, v_d, a_d = reference_at(self.trajectory, t)
        ff = self.model.inverse_dynamics_full(ref, v_d, a_d)
        pose = _pose_of(x)
        u = np.empty(6)
        kc.lqr_voltages(
            _c(pose.position), _c(pose.rotation), _c(x[TWIST]), _c(x[CURRENT]),
            _c(ref.position), _c(ref.rotation), v_d, _c(ff.voltages), _c(ff.currents),
            self.K, u,
        )  # fmt: skip
        return u


#: the controllers by name (``track(..., controller="ctc")``)
CONTROLLERS: dict[str, type] = {"pd": JointPD, "ctc": ComputedTorque, "lqr": LQR}


def make_controller(model: Any, trajectory: Trajectory, kind: str = "ctc", **kw: Any):
    """Controller by name: ``"pd"`` (:class:`JointPD`), ``"ctc"`` (:class:`ComputedTorque`)
    or ``"lqr"`` (:class:`LQR`); keyword arguments go to the class."""
    if kind not in CONTROLLERS:
        raise ParameterError(
            f"unknown controller {kind!r}; expected one of {', '.join(CONTROLLERS)}"
        )
    return CONTROLLERS[kind](model, trajectory, **kw)


__all__ = [
    "CONTROLLERS",
    "LQR",
    "V_LIMIT",
    "ComputedTorque",
    "JointPD",
    "Saturation",
    "forces_to_voltages",
    "lqr_gain",
    "make_controller",
    "pose_error",
    "reference_at",
]
