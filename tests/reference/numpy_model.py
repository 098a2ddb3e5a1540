"""The numpy formulation of :class:`hexadyn.BondGraphModel` (the implementation before the
kernels): the right-hand side, forward and inverse dynamics, Ĩ, gravity, energy and power,
and the complex-step Jacobian, batched and complex-analytic.

``NumpyModel(model)`` reads the model's platform, parameters and leg model (the papers' legs
or two-body legs, :mod:`reference.two_body_numpy`) and nothing else; the leg kinematics are
those of :mod:`reference.leg_kinematics_numpy` (numpy, not the kernels). The tests hold the kernels to this reference.
"""

from __future__ import annotations

import numpy as np

from hexadyn.dynamics.two_body import TwoBodyLegs
from hexadyn.rotations import cross, skew
from reference import leg_kinematics_numpy as bg
from reference.two_body_numpy import TwoBodyNumpy

H_CS = 1e-30
CURRENT = slice(13, 19)


# ---------------------------------------------------------------------- 30-entry layer
def transpose_times(K, f):
    """Kᵀ f for K (..., m, n), f (..., m) → (..., n)."""
    return (f[..., None, :] @ K)[..., 0, :]


def quaternion_rate(q, omega):
    """q̇ = ½ [0; ω] ⊗ q (..., 4), ω in the base frame."""
    shape = np.broadcast_shapes(q.shape, omega.shape[:-1] + (4,))
    out = np.empty(shape, dtype=np.result_type(q, omega))
    out[..., 0] = -0.5 * bg.dot(omega, q[..., 1:])
    out[..., 1:] = 0.5 * (q[..., :1] * omega + cross(omega, q[..., 1:]))
    return out


def platform_virtual_inertia(R, I_P, m_p):
    """blockdiag(R I_P Rᵀ, m_p E₃) (..., 6, 6)."""
    Iw = bg.platform_inertia_world(R, I_P)
    out = np.zeros(Iw.shape[:-2] + (6, 6), dtype=Iw.dtype)
    out[..., :3, :3] = Iw
    out[..., 3:, 3:] = m_p * np.eye(3)
    return out


def platform_bias(R, I_P, omega):
    """[ω × (I_P,world ω); 0₃] (..., 6), N·m."""
    Iw = bg.platform_inertia_world(R, I_P)
    h = np.einsum("...ij,...j->...i", Iw, omega)
    return np.concatenate([cross(omega, h), np.zeros_like(h)], axis=-1)


def virtual_inertia_product(T_I, inertia):
    """Ĩ = T_Iᵀ I T_I from the 30-entry layer, [Y12] eq. (17)."""
    return np.swapaxes(T_I, -1, -2) @ inertia @ T_I


def gyristor_product(T_I, inertia, T_I_dot, omega):
    """G_full = T_Iᵀ I Ṫ_I + blockdiag([ω]× I_P,world, 0), [Y12] eqs. (18)–(21)."""
    G = np.swapaxes(T_I, -1, -2) @ inertia @ T_I_dot
    G = G + 0.0 * G[..., :1, :1]
    G[..., :3, :3] += skew(omega) @ inertia[..., 24:27, 24:27]
    return G


def current_rate(V, i, Ldot, La, Ra, Kt):
    """di/dt = (V − Ra i − Kt L̇)/La."""
    return (V - Ra * i - Kt * Ldot) / La


# ---------------------------------------------------------------------- the papers' legs
def _flat(Kth):
    return Kth.reshape(Kth.shape[:-3] + (18, 6))


class PaperLegsNumpy:
    """The papers' legs' share of the model terms (numpy)."""

    def __init__(self, legs) -> None:
        self.m_u, self.I_b, self.m_g, self.c_g = legs.m_u, legs.I_b, legs.m_g, legs.c_g

    def virtual_inertia(self, kin):
        KL, Kt = kin.KL, _flat(kin.Ktheta)
        T = np.swapaxes
        return self.m_u * (T(KL, -1, -2) @ KL) + self.I_b * (T(Kt, -1, -2) @ Kt)

    def bias(self, kin):
        aL = kin.KL_dot_v()
        ath = kin.Ktheta_dot_v()
        return self.m_u * transpose_times(kin.KL, aL) + self.I_b * transpose_times(
            _flat(kin.Ktheta), ath.reshape(ath.shape[:-2] + (18,))
        )

    def gravity(self, kin, g):
        w = self.c_g * self.m_g * g
        q = kin.q
        out = np.zeros(q.shape[:-2] + (6,), dtype=q.dtype)
        out[..., 0] = -w * np.sum(q[..., 1], axis=-1)
        out[..., 1] = w * np.sum(q[..., 0], axis=-1)
        out[..., 5] = -6.0 * w
        return out

    def potential_energy(self, kin, g):
        bz = kin.base_points[:, 2]
        return self.m_g * g * np.sum(bz + self.c_g * kin.S[..., 2], axis=-1)

    def kinetic_energy(self, kin):
        return 0.5 * self.m_u * np.sum(kin.Ldot**2, axis=-1) + 0.5 * self.I_b * np.sum(
            kin.thetadot**2, axis=(-1, -2)
        )


def leg_reference(legs):
    """The numpy leg terms of a PaperLegs or TwoBodyLegs object."""
    if isinstance(legs, TwoBodyLegs):
        return TwoBodyNumpy(legs)
    return PaperLegsNumpy(legs)


# ---------------------------------------------------------------------- the whole model
class NumpyModel:
    """The numpy model of ``model`` (a BondGraphModel): same parameters, legs and geometry."""

    def __init__(self, model) -> None:
        self.params = model.params
        self.legs = leg_reference(model.legs)
        self.b = np.array(model.platform.base_points, dtype=float)
        self.p = np.array(model.platform.platform_points, dtype=float)

    def kinematics(self, pos, R, v=None):
        return bg.leg_kinematics(self.b, self.p, pos, R, v)

    def gravity(self, kin):
        """Q_grav (..., 6): platform weight plus the legs' share."""
        Q = self.legs.gravity(kin, self.params.g) + 0.0
        Q[..., 5] = Q[..., 5] - self.params.m_p * self.params.g
        return Q

    def mass(self, kin):
        """Ĩ (..., 6, 6) = blockdiag(I_P,world, m_p E) + Ĩ_legs."""
        p = self.params
        Iw = bg.platform_inertia_world(kin.R, p.I_P)
        M = self.legs.virtual_inertia(kin) + 0.0
        M[..., :3, :3] += Iw
        for k in range(3, 6):
            M[..., k, k] += p.m_p
        return M

    def bias(self, kin):
        """G_full v (..., 6)."""
        p = self.params
        Iw = bg.platform_inertia_world(kin.R, p.I_P)
        w = kin.omega
        b = self.legs.bias(kin) + 0.0
        b[..., :3] += cross(w, (Iw @ w[..., None])[..., 0])
        return b

    def friction(self, kin):
        """−R_L K^Lᵀ L̇ − R_θ Σ K^θᵀ θ̇ (..., 6)."""
        p = self.params
        Q = -p.R_L * transpose_times(kin.KL, kin.Ldot)
        if p.R_theta != 0.0:
            th = kin.thetadot
            Kth = kin.Ktheta
            Q = Q - p.R_theta * transpose_times(
                Kth.reshape(Kth.shape[:-3] + (18, 6)), th.reshape(th.shape[:-2] + (18,))
            )
        return Q

    def accel(self, kin, F):
        """v̇ (..., 6) from Ĩ v̇ = K^Lᵀ F + Q_fric + Q_grav − G v."""
        rhs = transpose_times(kin.KL, F) + self.friction(kin) + self.gravity(kin) - self.bias(kin)
        return np.linalg.solve(self.mass(kin), rhs[..., None])[..., 0]

    def rhs_raw(self, x, u, force_mode=False):
        """(dx/dt (..., 19), kin) without checks; complex-safe and batchable."""
        q = x[..., 3:7]
        R = bg.rotation_from_quaternion(q)
        v = x[..., 7:13]
        kin = self.kinematics(x[..., 0:3], R, v)
        p = self.params
        i = x[..., CURRENT]
        F = u if force_mode else p.Kt * i
        dx = np.empty(np.broadcast_shapes(x.shape, u.shape[:-1] + (19,)), dtype=kin.KL.dtype)
        dx[..., 0:3] = x[..., 10:13]
        dx[..., 3:7] = quaternion_rate(q, x[..., 7:10])
        dx[..., 7:13] = self.accel(kin, F)
        if force_mode:
            dx[..., CURRENT] = 0.0
        else:
            dx[..., CURRENT] = current_rate(u, i, kin.Ldot, p.La, p.Ra, p.Kt)
        return dx, kin

    def rhs(self, x, u):
        return self.rhs_raw(np.asarray(x, float), np.asarray(u, float))[0]

    def rhs_force(self, x, F):
        return self.rhs_raw(np.asarray(x, float), np.asarray(F, float), force_mode=True)[0]

    def forward_dynamics(self, pose, twist, F):
        kin = self.kinematics(pose.position, pose.rotation, np.asarray(twist, float))
        return self.accel(kin, np.asarray(F, float))

    def inverse_dynamics(self, pose, twist, accel):
        kin = self.kinematics(pose.position, pose.rotation, np.asarray(twist, float))
        rhs = self.mass(kin) @ accel + self.bias(kin) - self.friction(kin) - self.gravity(kin)
        return np.linalg.solve(kin.KL.T, rhs)

    def virtual_inertia(self, pose):
        M = self.mass(self.kinematics(pose.position, pose.rotation))
        return 0.5 * (M + np.swapaxes(M, -1, -2))

    def generalized_gravity(self, pose):
        return self.gravity(self.kinematics(pose.position, pose.rotation))

    def energy(self, x):
        """(kinetic, potential, magnetic), J."""
        x = np.asarray(x, float)
        R = bg.rotation_from_quaternion(x[3:7])
        v = x[7:13]
        kin = self.kinematics(x[0:3], R, v)
        p = self.params
        Iw = bg.platform_inertia_world(R, p.I_P)
        w, td = v[:3], v[3:]
        T = 0.5 * (w @ Iw @ w + p.m_p * td @ td) + float(self.legs.kinetic_energy(kin))
        U = p.m_p * p.g * x[2] + float(self.legs.potential_energy(kin, p.g))
        i = x[CURRENT]
        return float(T), float(U), float(0.5 * p.La * i @ i)

    def power(self, x, u):
        """(input Σ V i, resistive Ra Σ i², friction), W."""
        x = np.asarray(x, float)
        R = bg.rotation_from_quaternion(x[3:7])
        kin = self.kinematics(x[0:3], R, x[7:13])
        p = self.params
        i = x[CURRENT]
        fric = p.R_L * float(kin.Ldot @ kin.Ldot) + p.R_theta * float(np.sum(kin.thetadot**2))
        return float(u @ i), float(p.Ra * i @ i), fric

    def jacobian(self, x, u, force_mode=False):
        """∂rhs/∂x (19, 19) by the complex step through the numpy rhs."""
        x = np.asarray(x, float)
        X = np.tile(x.astype(complex), (19, 1))
        X[np.arange(19), np.arange(19)] += 1j * H_CS
        dx, _ = self.rhs_raw(X, np.asarray(u, float).astype(complex), force_mode)
        return (dx.imag / H_CS).T.copy()
