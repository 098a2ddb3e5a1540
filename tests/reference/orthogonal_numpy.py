"""The 3-2-1 platform's dynamics in plain numpy: the independent check of
:mod:`hexadyn.dynamics.orthogonal.kernels` (tests only).

Massless PSS legs and a rigid platform (docs/orthogonal.md §4): actuator Jacobian K (6, 6)
with rows [(q_i × a_i)ᵀ, a_iᵀ], a_i = u_i / (u_i · e_i); wrench [moment; force] = Kᵀ F;
M ẗ = W_f − M g e_z, I_w ω̇ + ω × I_w ω = W_m with I_w = R I Rᵀ. State
x = [t (3), quaternion wxyz (4), ω base frame (3), ṫ (3)]; coordinates
q = (X, Y, Z, γ, β, α), A = Rx(γ) Ry(β) Rz(α), ω = E(θ) θ̇ ([L12] (24)).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

E_Z = np.array([0.0, 0.0, 1.0])


def angles_xyz(R: NDArray) -> NDArray:
    """(γ, β, α) of A = Rx(γ) Ry(β) Rz(α), (..., 3, 3) → (..., 3)."""
    beta = np.arcsin(np.clip(R[..., 0, 2], -1.0, 1.0))
    alpha = np.arctan2(-R[..., 0, 1], R[..., 0, 0])
    gamma = np.arctan2(-R[..., 1, 2], R[..., 2, 2])
    return np.stack([gamma, beta, alpha], axis=-1)


def rate_matrix(theta: NDArray) -> NDArray:
    """E(θ) (3, 3) with ω_base = E θ̇."""
    cg, sg = np.cos(theta[0]), np.sin(theta[0])
    cb, sb = np.cos(theta[1]), np.sin(theta[1])
    return np.array([[1.0, 0.0, sb], [0.0, cg, -sg * cb], [0.0, sg, cg * cb]])


def rate_matrix_dot(theta: NDArray, theta_dot: NDArray) -> NDArray:
    """dE/dt (3, 3)."""
    cg, sg = np.cos(theta[0]), np.sin(theta[0])
    cb, sb = np.cos(theta[1]), np.sin(theta[1])
    gd, bd = theta_dot[0], theta_dot[1]
    return np.array(
        [
            [0.0, 0.0, cb * bd],
            [0.0, -sg * gd, -cg * cb * gd + sg * sb * bd],
            [0.0, cg * gd, -sg * cb * gd - cg * sb * bd],
        ]
    )


def rotation_xyz(theta: NDArray) -> NDArray:
    """A = Rx(γ) Ry(β) Rz(α) (3, 3)."""
    cg, sg = np.cos(theta[0]), np.sin(theta[0])
    cb, sb = np.cos(theta[1]), np.sin(theta[1])
    ca, sa = np.cos(theta[2]), np.sin(theta[2])
    return np.array(
        [
            [cb * ca, -cb * sa, sb],
            [cg * sa + sg * sb * ca, cg * ca - sg * sb * sa, -sg * cb],
            [sg * sa - cg * sb * ca, sg * ca + cg * sb * sa, cg * cb],
        ]
    )


def quat_matrix(q: NDArray) -> NDArray:
    """Rotation matrix of a scalar-first quaternion, normalised here."""
    w, x, y, z = q / np.sqrt(q @ q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


class NumpyOrthogonal:
    """The 6-DOF 3-2-1 model written with numpy arrays, from a platform and M, I, g."""

    def __init__(self, platform, mass: float, inertia: NDArray, g: float) -> None:
        self.mass, self.g = float(mass), float(g)
        self.inertia = np.asarray(inertia, dtype=float)
        self._Iinv = np.linalg.inv(self.inertia)
        self._b = platform.base_points
        self._p = platform.platform_points
        self._e = platform.legs.axes
        self._c = np.broadcast_to(np.asarray(platform.legs.rod_lengths, dtype=float), (6,))

    @classmethod
    def of(cls, model) -> NumpyOrthogonal:
        """The reference for an :class:`~hexadyn.OrthogonalModel`'s platform and parameters."""
        return cls(model.platform, model.mass, model.inertia, model.g)

    def jacobian(self, t: NDArray, R: NDArray) -> NDArray:
        """K (6, 6) at one pose."""
        e, c = self._e, self._c
        q = self._p @ R.T
        w = q + t - self._b
        ew = (w * e).sum(axis=1)
        D = c**2 - ((w * w).sum(axis=1) - ew * ew)
        if not D.min() > 0:
            raise ValueError(f"rod {int(np.argmin(D)) + 1} cannot reach")
        root = np.sqrt(D)
        u = (w - (ew - root)[:, None] * e) / c[:, None]
        a = u * (c / root)[:, None]
        return np.concatenate([np.cross(q, a), a], axis=1)

    def forward_dynamics(self, t, R, twist, F) -> NDArray:
        """[ω̇, ẗ] (6,)."""
        w = twist[:3]
        W = self.jacobian(t, R).T @ F
        h = R @ (self.inertia @ (R.T @ w))
        wd = R @ (self._Iinv @ (R.T @ (W[:3] - np.cross(w, h))))
        return np.concatenate([wd, W[3:] / self.mass - self.g * E_Z])

    def inverse_dynamics(self, t, R, twist, accel) -> NDArray:
        """F (6,) = K⁻ᵀ [I_w ω̇ + ω × I_w ω; M (ẗ + g e_z)]."""
        w = twist[:3]
        Iw = R @ self.inertia @ R.T
        W = np.concatenate(
            [Iw @ accel[:3] + np.cross(w, Iw @ w), self.mass * (accel[3:] + self.g * E_Z)]
        )
        return np.linalg.solve(self.jacobian(t, R).T, W)

    def rhs(self, x: NDArray, F: NDArray) -> NDArray:
        """dx/dt (13,)."""
        qu, w = x[3:7], x[7:10]
        acc = self.forward_dynamics(x[:3], quat_matrix(qu), x[7:13], F)
        dq = np.concatenate([[-0.5 * (w @ qu[1:])], 0.5 * (qu[0] * w + np.cross(w, qu[1:]))])
        return np.concatenate([x[10:13], dq, acc])

    def kinetic_energy(self, x: NDArray) -> float:
        """½ M |ṫ|² + ½ ωᵀ I_w ω, J."""
        R = quat_matrix(x[3:7])
        w = x[7:10]
        return float(0.5 * self.mass * x[10:13] @ x[10:13] + 0.5 * w @ R @ self.inertia @ R.T @ w)

    def coordinates(self, x: NDArray) -> tuple[NDArray, NDArray]:
        """(q, q̇) of a packed state."""
        th = angles_xyz(quat_matrix(x[3:7]))
        thd = np.linalg.solve(rate_matrix(th), x[7:10])
        return np.concatenate([x[:3], th]), np.concatenate([x[10:13], thd])

    def coordinate_jacobian(self, q: NDArray) -> NDArray:
        """J_q (6, 6) = K [[0, E], [I, 0]]."""
        K = self.jacobian(q[:3], rotation_xyz(q[3:]))
        return np.concatenate([K[:, 3:], K[:, :3] @ rate_matrix(q[3:])], axis=1)

    def mass_matrix_q(self, q: NDArray) -> NDArray:
        """blockdiag(M I₃, Eᵀ I_w E)."""
        R, E = rotation_xyz(q[3:]), rate_matrix(q[3:])
        Mq = np.zeros((6, 6))
        Mq[:3, :3] = self.mass * np.eye(3)
        Mq[3:, 3:] = E.T @ R @ self.inertia @ R.T @ E
        return Mq

    def forward_dynamics_q(self, q, qd, F) -> NDArray:
        """q̈ (6,): θ̈ = E⁻¹ (ω̇ − Ė θ̇)."""
        th, thd = q[3:], qd[3:]
        E = rate_matrix(th)
        a = self.forward_dynamics(q[:3], rotation_xyz(th), np.concatenate([E @ thd, qd[:3]]), F)
        thdd = np.linalg.solve(E, a[:3] - rate_matrix_dot(th, thd) @ thd)
        return np.concatenate([a[3:], thdd])

    def inverse_dynamics_q(self, q, qd, qdd) -> NDArray:
        """F (6,) giving q̈: ω̇ = E θ̈ + Ė θ̇."""
        th, thd = q[3:], qd[3:]
        E = rate_matrix(th)
        wd = E @ qdd[3:] + rate_matrix_dot(th, thd) @ thd
        twist = np.concatenate([E @ thd, qd[:3]])
        return self.inverse_dynamics(q[:3], rotation_xyz(th), twist, np.concatenate([wd, qdd[:3]]))

    def rod_tilt_of_state(self, x: NDArray) -> NDArray:
        """Angle (6,) rad between rod i and drive i; π/2 where a rod cannot reach."""
        R = quat_matrix(x[3:7])
        w = self._p @ R.T + x[:3] - self._b
        ew = (w * self._e).sum(axis=1)
        D = self._c**2 - ((w * w).sum(axis=1) - ew * ew)
        return np.arccos(np.clip(np.sqrt(np.maximum(D, 0.0)) / self._c, -1.0, 1.0))
