"""The Stewart platform's controllers and sampled closed loop in plain numpy: the independent
check of :mod:`hexadyn.control.closed_loop_kernels` (tests only).

Controllers from the model's public methods (``inverse_dynamics``, ``leg_kinematics``,
``holding_forces``, ``inverse_dynamics_full``) and scipy's rotation vector; the loop a
zero-order hold with classical RK4 sub-steps of ``plant.rhs``, voltages clipped at ±v_limit,
the run stopped at the first sample where a leg leaves its stroke, optional leg-length noise
(one pre-drawn row per sample; measured pose = FK of the noisy lengths from the true pose).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from hexadyn.pose import Pose
from hexadyn.rotations import matrix_from_quat_wxyz

POS, QUAT, TWIST, CUR = slice(0, 3), slice(3, 7), slice(7, 13), slice(13, 19)


def pose_of(x: NDArray) -> Pose:
    return Pose(x[POS], matrix_from_quat_wxyz(x[QUAT]))


def pose_error(reference: Pose, actual: Pose) -> NDArray:
    """[rotvec(R_d Rᵀ), t_d − t] (6,)."""
    e_t = reference.position - actual.position
    e_phi = Rotation.from_matrix(reference.rotation @ actual.rotation.T).as_rotvec()
    return np.concatenate([e_phi, e_t])


def forces_to_voltages(model, x, forces, current_gain=0.0):
    p = model.params
    kin = model.leg_kinematics(pose_of(x), x[TWIST])
    i_d = np.asarray(forces, dtype=float) / p.Kt
    return p.Ra * i_d + p.Kt * kin.Ldot + current_gain * (i_d - x[CUR])


class ComputedTorque:
    """a = a_d + K_D (v_d − v) + K_P e, F = inverse_dynamics(pose, v, a)."""

    def __init__(self, model, trajectory, kp, kd, current_gain=0.0):
        self.model, self.trajectory = model, trajectory
        self.kp, self.kd, self.current_gain = kp, kd, current_gain

    def __call__(self, t, x):
        tr = self.trajectory
        pose, v = pose_of(x), x[TWIST]
        ref, v_d, a_d = tr.pose(t), tr.twist(t), tr.accel(t)
        a = a_d + self.kd * (v_d - v) + self.kp * pose_error(ref, pose)
        F = self.model.inverse_dynamics(pose, v, a)
        return forces_to_voltages(self.model, x, F, self.current_gain)


class JointPD:
    """F = F_hold(pose) + K_P (L_d − L) + K_D (L̇_d − L̇)."""

    def __init__(self, model, trajectory, kp, kd, current_gain=0.0):
        self.model, self.trajectory = model, trajectory
        self.kp, self.kd, self.current_gain = kp, kd, current_gain

    def __call__(self, t, x):
        plat, tr = self.model.platform, self.trajectory
        pose = pose_of(x)
        kin = self.model.leg_kinematics(pose, x[TWIST])
        ref, v_d = tr.pose(t), tr.twist(t)
        L_d = plat.inverse_kinematics(ref).lengths
        Ld_d = plat.jacobian(ref) @ v_d
        F = self.model.holding_forces(pose) + self.kp * (L_d - kin.L) + self.kd * (Ld_d - kin.Ldot)
        return forces_to_voltages(self.model, x, F, self.current_gain)


class LQR:
    """V = u_ff − K [t − t_d, rotvec(R R_dᵀ), v − v_d, i − i_d]."""

    def __init__(self, model, trajectory, K):
        self.model, self.trajectory, self.K = model, trajectory, K

    def __call__(self, t, x):
        tr = self.trajectory
        ref, v_d, a_d = tr.pose(t), tr.twist(t), tr.accel(t)
        ff = self.model.inverse_dynamics_full(ref, v_d, a_d)
        pose = pose_of(x)
        dx = np.empty(18)
        dx[0:3] = pose.position - ref.position
        dx[3:6] = Rotation.from_matrix(pose.rotation @ ref.rotation.T).as_rotvec()
        dx[6:12] = x[TWIST] - v_d
        dx[12:18] = x[CUR] - ff.currents
        return ff.voltages - self.K @ dx


def twin_of(controller):
    """The numpy twin of a :mod:`hexadyn.control.controllers` instance."""
    name = type(controller).__name__
    if name == "ComputedTorque":
        kp, kd = controller.outer_gains
        return ComputedTorque(
            controller.model, controller.trajectory, kp, kd, controller.current_gain
        )
    if name == "JointPD":
        kp, kd = controller.leg_gains
        return JointPD(controller.model, controller.trajectory, kp, kd, controller.current_gain)
    if name == "LQR":
        return LQR(controller.model, controller.trajectory, controller.K)
    raise TypeError(name)


@dataclass
class Run:
    t: NDArray
    x: NDArray
    u: NDArray
    u_raw: NDArray
    status: str


def sampled_run(
    controller, plant, x0, duration, rate, *, v_limit, substeps, stroke, noise=None
) -> Run:
    """The zero-order-hold loop of the module doc; ``controller(t, x)`` gives raw voltages."""
    plat = controller.model.platform
    Ts = 1.0 / rate
    nsteps = int(np.floor(duration / Ts + 1e-9))
    h = Ts / substeps
    x = np.array(x0, dtype=float)
    T, X, U, UR = [], [], [], []
    status = "completed"
    for j in range(nsteps + 1):
        t = j * Ts
        y = x
        if noise is not None:
            pose = pose_of(x)
            L = plat.inverse_kinematics(pose).lengths + noise[j]
            meas = plat.forward_kinematics(L, pose, check_stroke=False)
            y = np.array(x)
            y[POS] = meas.position
            y[QUAT] = Rotation.from_matrix(meas.rotation).as_quat(scalar_first=True)
        ur = np.asarray(controller(t, y), dtype=float)
        u = ur if v_limit is None else np.clip(ur, -v_limit, v_limit)
        T.append(t)
        X.append(x.copy())
        U.append(u)
        UR.append(ur)
        if stroke is not None:
            L = plat.inverse_kinematics(pose_of(x)).lengths
            if min(np.min(L - stroke[:, 0]), np.min(stroke[:, 1] - L)) < 0:
                status = "stopped"
                break
        if j == nsteps:
            break
        for i in range(substeps):
            ti = t + i * h
            k1 = plant.rhs(ti, x, u)
            k2 = plant.rhs(ti + h / 2, x + h / 2 * k1, u)
            k3 = plant.rhs(ti + h / 2, x + h / 2 * k2, u)
            k4 = plant.rhs(ti + h, x + h * k3, u)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return Run(np.array(T), np.array(X), np.array(U), np.array(UR), status)
