"""An independent numpy formulation of the papers' bond-graph bookkeeping, for the tests:
leg kinematics, their rates, T_I, Ṫ_I, the 30 × 30 I and the platform's gyristor block
(docs/model.md §3–§4). The product computes these with the kernels of
:mod:`hexadyn.dynamics.leg_jacobian_kernels` (wrapped by :mod:`hexadyn.dynamics.leg_motion`);
the tests hold those to this module, and the numpy reference models are written on it.

[Y08] eqs. (15)–(21) = [Y12] eqs. (13)–(21), as corrected in docs/model.md §13::

    q̇_I = [L̇_1, θ̇_1(3), …, L̇_6, θ̇_6(3), ω(3), ṫ(3)]   (30)   = T_I v,  v = [ω, ṫ]
    I    = diag(m_u, I_b E₃, …, m_u, I_b E₃, I_P,world, m_p E₃)  (30 × 30)
    Ĩ    = T_Iᵀ I T_I                                          [Y12] eq. (17)
    G    = T_Iᵀ I Ṫ_I + blockdiag([ω]× I_P,world, 0₃)          [Y12] eq. (18) + the MGY (19–21)

so that Ĩ v̇ = Q − G v and dĨ/dt = G + Gᵀ. I_P,world = R I_P Rᵀ. The equations of motion
themselves (Ĩ, G v, gravity, friction) are evaluated by the numba kernels
(:mod:`hexadyn.dynamics.model_kernels`).

Every function here accepts **complex** arrays (no ``abs``, ``norm`` or in-place float
buffers), so that complex-step differentiation through them is exact. Leading batch axes
``...`` are supported.

Frames and signs::

        platform joint  t + q_i ●───── platform (COM at t, rotation R)
                               ╱  s_i (unit, base → platform), L̇_i > 0 extends the leg
                    S_i = L_i s_i
                             ╱
          base joint  b_i   ●      gravity −g e_z, base frame {B}
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from hexadyn.rotations import _fill_skew, cross, skew

Array = NDArray  # float64 or complex128


def dot(a: Array, b: Array) -> Array:
    """a · b over the last axis (no conjugation; complex-analytic)."""
    return np.sum(a * b, axis=-1)


def rotation_from_quaternion(q: Array) -> Array:
    """R (..., 3, 3) from a scalar-first quaternion (w, x, y, z) (..., 4), using q/|q|.

    |q| is taken as sqrt(q·q) (analytic), so complex-step derivatives pass through.
    """
    s = 2.0 / dot(q, q)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    R = np.empty(q.shape[:-1] + (3, 3), dtype=q.dtype)
    R[..., 0, 0] = 1 - s * (y * y + z * z)
    R[..., 0, 1] = s * (x * y - w * z)
    R[..., 0, 2] = s * (x * z + w * y)
    R[..., 1, 0] = s * (x * y + w * z)
    R[..., 1, 1] = 1 - s * (x * x + z * z)
    R[..., 1, 2] = s * (y * z - w * x)
    R[..., 2, 0] = s * (x * z - w * y)
    R[..., 2, 1] = s * (y * z + w * x)
    R[..., 2, 2] = 1 - s * (x * x + y * y)
    return R


@dataclass(frozen=True, eq=False)
class LegKinematics:
    """Positions, Jacobians and (when a twist is given) velocities of the six UPS legs.

    One bundle per pose (and twist): what the bond-graph views, the gyristor matrices of the
    leg models and the controllers read. Arrays may carry a leading batch axis and may be
    complex (complex step).

    Attributes
    ----------
    R : (..., 3, 3)  platform → base rotation
    t : (..., 3)  platform COM in {B}, m
    base_points : (6, 3)  b_i in {B}, m
    platform_points : (6, 3)  p_i in {P}, m
    q : (..., 6, 3)  q_i = R p_i, m ([Y08] eq. 4)
    S : (..., 6, 3)  S_i = q_i + t − b_i, m ([Y08] eq. 5)
    L : (..., 6)  leg lengths sqrt(S_i·S_i), m ([Y08] eq. 6)
    s : (..., 6, 3)  s_i = S_i / L_i ([Y08] eq. 7)
    KL : (..., 6, 6)  K^L, rows [(q_i × s_i)ᵀ, s_iᵀ] ([Y12] eq. 9)
    Ktheta : (..., 6, 3, 6)  K^θ_i = (1/L_i)[(s_i·q_i)E − q_i s_iᵀ, [s_i]×] ([Y12] eq. 10)
    v : (..., 6) or None  twist [ω, ṫ], ω in {B} (rad/s, m/s)
    Sdot : (..., 6, 3) or None  Ṡ_i = ω × q_i + ṫ, m/s ([Y08] eq. 9)
    Ldot : (..., 6) or None  L̇_i = K^L_i v, m/s
    thetadot : (..., 6, 3) or None  θ̇_i = s_i × Ṡ_i / L_i = K^θ_i v, rad/s ([Y12] eq. 8)
    """

    R: Array
    t: Array
    base_points: NDArray[np.float64]
    platform_points: NDArray[np.float64]
    q: Array
    S: Array
    L: Array
    s: Array
    KL: Array
    Ktheta: Array
    v: Array | None = None
    Sdot: Array | None = None
    Ldot: Array | None = None
    thetadot: Array | None = None

    @property
    def omega(self) -> Array:
        """ω (..., 3), rad/s (requires a twist)."""
        return self.v[..., :3]

    def require_twist(self) -> None:
        if self.v is None:
            raise ValueError("this leg-kinematics bundle was computed without a twist")

    # ------------------------------------------------------------------ rates (need v)
    def sdot(self) -> Array:
        """ṡ_i = (Ṡ_i − s_i L̇_i) / L_i (..., 6, 3), 1/s."""
        self.require_twist()
        return (self.Sdot - self.s * self.Ldot[..., None]) / self.L[..., None]

    def qdot(self) -> Array:
        """q̇_i = ω × q_i (..., 6, 3), m/s."""
        self.require_twist()
        return cross(self.omega[..., None, :], self.q)

    def KL_dot(self) -> Array:
        """dK^L/dt along the motion (..., 6, 6), analytic: rows [(q̇×s + q×ṡ)ᵀ, ṡᵀ]."""
        sd, qd = self.sdot(), self.qdot()
        return np.concatenate([cross(qd, self.s) + cross(self.q, sd), sd], axis=-1)

    def Ktheta_dot(self) -> Array:
        """dK^θ_i/dt along the motion (..., 6, 3, 6), analytic.

        With K^θ = M/L, M = [(s·q)E − q sᵀ, [s]×]: dK^θ/dt = (Ṁ − L̇ K^θ)/L,
        Ṁ = [(ṡ·q + s·q̇)E − q̇ sᵀ − q ṡᵀ, [ṡ]×].
        """
        sd, qd = self.sdot(), self.qdot()
        s, q = self.s, self.q
        c = dot(sd, q) + dot(s, qd)
        eye = np.eye(3)
        M1 = (
            c[..., None, None] * eye
            - qd[..., :, None] * s[..., None, :]
            - q[..., :, None] * sd[..., None, :]
        )
        Md = np.concatenate([M1, skew(sd)], axis=-1)
        return (Md - self.Ldot[..., None, None] * self.Ktheta) / self.L[..., None, None]

    def KL_dot_v(self) -> Array:
        """(dK^L/dt) v (..., 6), m/s²: ṡ·Ṡ + s·(ω × (ω × q)) = (|Ṡ|² − L̇²)/L + s·(ω×q̇)."""
        self.require_twist()
        a = self.centripetal()
        return (dot(self.Sdot, self.Sdot) - self.Ldot**2) / self.L + dot(self.s, a)

    def Ktheta_dot_v(self) -> Array:
        """(dK^θ_i/dt) v (..., 6, 3), rad/s²: (s × (ω × (ω × q)) − 2 L̇ θ̇)/L."""
        a = self.centripetal()
        return (cross(self.s, a) - 2.0 * self.Ldot[..., None] * self.thetadot) / self.L[..., None]

    @cached_property
    def _centripetal(self) -> Array:
        self.require_twist()
        w = self.omega[..., None, :]
        return w * dot(w, self.q)[..., None] - self.q * dot(w, w)[..., None]

    def centripetal(self) -> Array:
        """ω × (ω × q_i) = ω (ω·q_i) − q_i |ω|² (..., 6, 3), m/s² (computed once)."""
        return self._centripetal


def leg_kinematics(
    base_points: NDArray[np.float64],
    platform_points: NDArray[np.float64],
    position: Array,
    rotation: Array,
    twist: Array | None = None,
) -> LegKinematics:
    """Leg kinematics of the UPS legs at a pose, optionally with a twist (docs/model.md §3).

    Parameters
    ----------
    base_points, platform_points : (6, 3), m
    position : (..., 3), m
    rotation : (..., 3, 3), platform → base
    twist : (..., 6) or None, [ω, ṫ] with ω in the base frame (rad/s, m/s)

    Examples
    --------
    >>> import hexadyn as hd
    >>> plat = hd.preset("yildiz2012")
    >>> k = leg_kinematics(plat.base_points, plat.platform_points, plat.home.position,
    ...                    plat.home.rotation)
    >>> np.round(k.L, 5)
    array([0.39658, 0.39658, 0.39658, 0.39658, 0.39658, 0.39658])
    """
    q = np.einsum("...ij,kj->...ki", rotation, platform_points)
    S = q + position[..., None, :] - base_points
    L = np.sqrt(dot(S, S))
    s = S / L[..., None]
    KL = np.empty(s.shape[:-1] + (6,), dtype=s.dtype)
    KL[..., :3] = cross(q, s)
    KL[..., 3:] = s
    sq = dot(s, q)
    Kth = np.zeros(s.shape[:-1] + (3, 6), dtype=s.dtype)
    Kth[..., :3] = -q[..., :, None] * s[..., None, :]
    for k in range(3):
        Kth[..., k, k] += sq
    _fill_skew(Kth[..., 3:], s)
    Kth /= L[..., None, None]
    if twist is None:
        return LegKinematics(rotation, position, base_points, platform_points, q, S, L, s, KL, Kth)
    w = twist[..., None, :3]
    Sdot = cross(w, q) + twist[..., None, 3:]
    Ldot = dot(s, Sdot)
    thd = cross(s, Sdot) / L[..., None]
    return LegKinematics(
        rotation,
        position,
        base_points,
        platform_points,
        q,
        S,
        L,
        s,
        KL,
        Kth,
        twist,
        Sdot,
        Ldot,
        thd,
    )


# ---------------------------------------------------------------------- the 30-entry layer
def inertial_velocity_matrix(KL: Array, Ktheta: Array, com_arm: Array | None = None) -> Array:
    """T_I (..., 30, 6) with q̇_I = T_I v, [Y12] eqs. (13)–(16) (docs/model.md §4).

    Rows 4k…4k+3 are [K^L_k; K^θ_k] of leg k (L̇_k, θ̇_k), rows 24…29 are [E₃, 0; −[r]×, E₃]
    (ω and the COM velocity ṫ + ω × r; E₆ for the COM at the frame origin, r = 0).

    Parameters
    ----------
    KL : (..., 6, 6)  K^L
    Ktheta : (..., 6, 3, 6)  K^θ
    com_arm : (..., 3) or None
        r = R c, the COM arm in the base frame, m (None: 0).
    """
    legs = np.concatenate([KL[..., :, None, :], Ktheta], axis=-2)  # (..., 6, 4, 6)
    legs = legs.reshape(legs.shape[:-3] + (24, 6))
    plat = np.array(np.broadcast_to(np.eye(6), legs.shape[:-2] + (6, 6)), dtype=legs.dtype)
    if com_arm is not None:
        plat[..., 3:, :3] = -skew(np.asarray(com_arm))
    return np.concatenate([legs, plat], axis=-2)


def inertial_velocity_matrix_rate(
    KL_dot: Array, Ktheta_dot: Array, com_arm_rate: Array | None = None
) -> Array:
    """Ṫ_I (..., 30, 6), analytic (the papers differentiated T_I numerically); the COM rows
    [0, 0; −[ṙ]×, 0] with ṙ = ω × r (``com_arm_rate``, m/s; None: 0)."""
    legs = np.concatenate([KL_dot[..., :, None, :], Ktheta_dot], axis=-2)
    legs = legs.reshape(legs.shape[:-3] + (24, 6))
    plat = np.zeros(legs.shape[:-2] + (6, 6), legs.dtype)
    if com_arm_rate is not None:
        plat[..., 3:, :3] = -skew(np.asarray(com_arm_rate))
    return np.concatenate([legs, plat], axis=-2)


def platform_inertia_world(R: Array, I_P: NDArray[np.float64]) -> Array:
    """I_P,world = R I_P Rᵀ (..., 3, 3), kg·m²."""
    return R @ I_P @ np.swapaxes(R, -1, -2)


def inertia_matrix(R: Array, I_P: NDArray[np.float64], m_p: float, m_u: float, I_b: float) -> Array:
    """The papers' diagonal inertia I (..., 30, 30), [Y12] eq. (17), docs/model.md §4.

    I = diag(m_u, I_b E₃, …, m_u, I_b E₃, R I_P Rᵀ, m_p E₃) (kg, kg·m²).
    """
    Iw = R @ I_P @ np.swapaxes(R, -1, -2)
    out = np.zeros(Iw.shape[:-2] + (30, 30), dtype=Iw.dtype)
    for k in range(6):
        out[..., 4 * k, 4 * k] = m_u
        for j in range(1, 4):
            out[..., 4 * k + j, 4 * k + j] = I_b
    out[..., 24:27, 24:27] = Iw
    for j in range(27, 30):
        out[..., j, j] = m_p
    return out


def platform_gyristor(
    R: Array,
    I_P: NDArray[np.float64],
    omega: Array,
    m_p: float = 0.0,
    com: NDArray[np.float64] | None = None,
) -> Array:
    """The platform's block of G_full (..., 6, 6): the MGY blockdiag([ω]× R I_P Rᵀ, 0₃) and,
    for a COM c off the frame origin, m_p A_cᵀ Ȧ_c (A_c = [−[r]×, E₃], r = R c).

    [Y12] eqs. (19)–(21) (the modulated gyrator), written as a matrix on v so that
    G_platform v = [ω × (I_P,world ω) + m_p r × α; m_p α], α = ω × (ω × r)
    (docs/model.md §5, §13).
    """
    Iw = R @ I_P @ np.swapaxes(R, -1, -2)
    out = np.zeros(Iw.shape[:-2] + (6, 6), dtype=Iw.dtype)
    out[..., :3, :3] = skew(omega) @ Iw
    if com is not None and np.any(com):
        r = R @ np.asarray(com, dtype=float)
        r_dot = np.cross(omega, r)
        out[..., :3, :3] -= m_p * skew(r) @ skew(r_dot)
        out[..., 3:, :3] -= m_p * skew(r_dot)
    return out
