"""The papers' bond-graph bookkeeping at a pose: the leg kinematics bundle, T_I, Ṫ_I, the
30 × 30 I and the gyristor G_full (docs/model.md §3–§4), as thin wrappers over the kernels
of :mod:`hexadyn.dynamics.leg_jacobian_kernels` (K^L, K^θ from
:mod:`hexadyn.kinematics.ik_kernels`).

[Y08] eqs. (15)–(21) = [Y12] eqs. (13)–(21), as corrected in docs/model.md §13::

    q̇_I = [L̇_1, θ̇_1(3), …, L̇_6, θ̇_6(3), ω(3), ṫ(3)]   (30)   = T_I v,  v = [ω, ṫ]
    I    = diag(m_u, I_b E₃, …, m_u, I_b E₃, I_P,world, m_p E₃)  (30 × 30)
    Ĩ    = T_Iᵀ I T_I                                          [Y12] eq. (17)
    G    = T_Iᵀ I Ṫ_I + blockdiag([ω]× I_P,world, 0₃)          [Y12] eq. (18) + the MGY (19–21)

so that Ĩ v̇ = Q − G v and dĨ/dt = G + Gᵀ. I_P,world = R I_P Rᵀ. The equations of motion
themselves (Ĩ, G v, gravity, friction) are evaluated by the numba kernels
(:mod:`hexadyn.dynamics.model_kernels`); this module serves the bond-graph views, the
gyristor matrix G and the leg kinematics bundle of the controllers.

Every function here accepts **complex** arrays (the kernels are complex-analytic), so that
complex-step differentiation through them is exact. Leading batch axes ``...`` are
supported.

Frames and signs::

        platform joint  t + q_i ●───── platform (COM at t, rotation R)
                               ╱  s_i (unit, base → platform), L̇_i > 0 extends the leg
                    S_i = L_i s_i
                             ╱
          base joint  b_i   ●      gravity −g e_z, base frame {B}
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

import hexadyn.dynamics.leg_jacobian_kernels as LJ
from hexadyn.errors import GeometryError
from hexadyn.rotations import _matrices_from_quats, _rows, cross, skew

__all__ = [
    "LegKinematics",
    "cross",
    "dot",
    "inertia_matrix",
    "inertial_velocity_matrix",
    "inertial_velocity_matrix_rate",
    "leg_kinematics",
    "papers_gyristor",
    "platform_inertia_world",
    "rotation_from_quaternion",
    "skew",
]

Array = NDArray  # float64 or complex128


def dot(a: Array, b: Array) -> Array:
    """a · b over the last axis (no conjugation; complex-analytic)."""
    return np.sum(a * b, axis=-1)


def rotation_from_quaternion(q: Array) -> Array:
    """R (..., 3, 3) from a scalar-first quaternion (w, x, y, z) (..., 4), using q/|q|
    (:func:`hexadyn.rotations.matrix_from_quat_wxyz_kernel`; complex q for the complex
    step: |q| is sqrt(q·q), analytic)."""
    shape, (rows,) = _rows((q,), 4)
    R = np.empty((rows.shape[0], 3, 3), dtype=rows.dtype)
    _matrices_from_quats(rows, R)
    return R.reshape(shape[:-1] + (3, 3))


@dataclass(frozen=True, eq=False)
class LegKinematics:
    """Positions, Jacobians and (when a twist is given) velocities of the six UPS legs.

    One bundle per pose (and twist), filled by
    :func:`hexadyn.dynamics.leg_jacobian_kernels.leg_kinematics_batch`: what the bond-graph
    views, the gyristor matrices of the leg models and the controllers read. Arrays may
    carry a leading batch axis and may be complex (complex step).

    Attributes
    ----------
    R : (..., 3, 3)  platform → base rotation
    t : (..., 3)  platform frame origin in {B}, m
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
    thetadot : (..., 6, 3) or None  θ̇_i = K^θ_i v, rad/s ([Y12] eq. 8)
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
    #: the rates (ṡ, q̇, K̇^L, K̇^θ) of the kernel, None without a twist
    rates: tuple[Array, Array, Array, Array] | None = None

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
        return self.rates[0]

    def qdot(self) -> Array:
        """q̇_i = ω × q_i (..., 6, 3), m/s."""
        self.require_twist()
        return self.rates[1]

    def KL_dot(self) -> Array:
        """dK^L/dt along the motion (..., 6, 6), analytic: rows [(q̇×s + q×ṡ)ᵀ, ṡᵀ]."""
        self.require_twist()
        return self.rates[2]

    def Ktheta_dot(self) -> Array:
        """dK^θ_i/dt along the motion (..., 6, 3, 6), analytic: (Ṁ − L̇ K^θ)/L with
        K^θ = M/L (:func:`hexadyn.dynamics.leg_jacobian_kernels.leg_jacobians`)."""
        self.require_twist()
        return self.rates[3]

    def KL_dot_v(self) -> Array:
        """(dK^L/dt) v (..., 6), m/s²."""
        return np.einsum("...ij,...j->...i", self.KL_dot(), self.v)

    def Ktheta_dot_v(self) -> Array:
        """(dK^θ_i/dt) v (..., 6, 3), rad/s²."""
        return np.einsum("...irj,...j->...ir", self.Ktheta_dot(), self.v)


def _dtype(*arrays) -> type:
    return complex if any(np.iscomplexobj(a) for a in arrays if a is not None) else float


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

    Raises
    ------
    GeometryError
        A leg of zero length (base and platform joints coincide).

    Examples
    --------
    >>> import hexadyn as hd
    >>> plat = hd.preset("yildiz2012")
    >>> k = leg_kinematics(plat.base_points, plat.platform_points, plat.home.position,
    ...                    plat.home.rotation)
    >>> np.round(k.L, 5)
    array([0.39658, 0.39658, 0.39658, 0.39658, 0.39658, 0.39658])
    """
    dt = _dtype(position, rotation, twist)
    position, rotation = np.asarray(position), np.asarray(rotation)
    batch = np.broadcast_shapes(
        position.shape[:-1],
        rotation.shape[:-2],
        () if twist is None else np.shape(twist)[:-1],
    )
    n = int(np.prod(batch))
    T = np.ascontiguousarray(np.broadcast_to(position, batch + (3,)), dtype=dt).reshape(n, 3)
    Rs = np.ascontiguousarray(np.broadcast_to(rotation, batch + (3, 3)), dtype=dt)
    Rs = Rs.reshape(n, 3, 3)
    V = np.zeros((n, 6), dt)
    if twist is not None:
        V[:] = np.broadcast_to(twist, batch + (6,)).reshape(n, 6)
    b = np.ascontiguousarray(base_points, dtype=float)
    p = np.ascontiguousarray(platform_points, dtype=float)
    v3 = [np.empty((n, 6, 3), dt) for _ in range(6)]  # q, S, s, Sdot, sdot, qdot
    L, Ld = np.empty((n, 6), dt), np.empty((n, 6), dt)
    KL, KLd = np.empty((n, 6, 6), dt), np.empty((n, 6, 6), dt)
    Kt, Ktd = np.empty((n, 6, 3, 6), dt), np.empty((n, 6, 3, 6), dt)
    thd = np.empty((n, 6, 3), dt)
    q, S, s, Sd, sd, qd = v3
    bad = LJ.leg_kinematics_batch(T, Rs, V, b, p, q, S, L, s, Sd, Ld, sd, qd, KL, Kt, KLd, Ktd, thd)
    if bad >= 0:
        raise GeometryError(f"pose {bad}: a leg has zero length (base and platform joints meet)")

    def shaped(a: Array) -> Array:
        return a.reshape(batch + a.shape[1:])

    kin = dict(q=shaped(q), S=shaped(S), L=shaped(L), s=shaped(s), KL=shaped(KL))
    kin["Ktheta"] = shaped(Kt)
    if twist is None:
        return LegKinematics(rotation, position, base_points, platform_points, **kin)
    return LegKinematics(
        rotation,
        position,
        base_points,
        platform_points,
        **kin,
        v=shaped(V),
        Sdot=shaped(Sd),
        Ldot=shaped(Ld),
        thetadot=shaped(thd),
        rates=(shaped(sd), shaped(qd), shaped(KLd), shaped(Ktd)),
    )


# ---------------------------------------------------------------------- the 30-entry layer
def _rows_of(a: Array, tail: tuple[int, ...], dt) -> tuple[tuple[int, ...], Array]:
    a = np.asarray(a)
    batch = a.shape[: a.ndim - len(tail)]
    return batch, np.ascontiguousarray(a, dtype=dt).reshape((-1,) + tail)


def _velocity_matrix(K: Array, Kth: Array, arm: Array | None, identity: float) -> Array:
    dt = _dtype(K, Kth, arm)
    batch, KL = _rows_of(K, (6, 6), dt)
    _, Kt = _rows_of(np.broadcast_to(Kth, batch + (6, 3, 6)), (6, 3, 6), dt)
    r = np.zeros((KL.shape[0], 3), dt)
    if arm is not None:
        r[:] = np.broadcast_to(arm, batch + (3,)).reshape(-1, 3)
    T = np.empty((KL.shape[0], 30, 6), dt)
    LJ.inertial_velocity_matrix_batch(KL, Kt, r, identity, T)
    return T.reshape(batch + (30, 6))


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
    return _velocity_matrix(KL, Ktheta, com_arm, 1.0)


def inertial_velocity_matrix_rate(
    KL_dot: Array, Ktheta_dot: Array, com_arm_rate: Array | None = None
) -> Array:
    """Ṫ_I (..., 30, 6), analytic (the papers differentiated T_I numerically); the COM rows
    [0, 0; −[ṙ]×, 0] with ṙ = ω × r (``com_arm_rate``, m/s; None: 0)."""
    return _velocity_matrix(KL_dot, Ktheta_dot, com_arm_rate, 0.0)


def platform_inertia_world(R: Array, I_P: NDArray[np.float64]) -> Array:
    """I_P,world = R I_P Rᵀ (..., 3, 3), kg·m² ([Y12] eq. 19, docs/model.md §13)."""
    return R @ I_P @ np.swapaxes(R, -1, -2)


def inertia_matrix(R: Array, I_P: NDArray[np.float64], m_p: float, m_u: float, I_b: float) -> Array:
    """The papers' diagonal inertia I (..., 30, 30), [Y12] eq. (17), docs/model.md §4.

    I = diag(m_u, I_b E₃, …, m_u, I_b E₃, R I_P Rᵀ, m_p E₃) (kg, kg·m²).
    """
    Iw = platform_inertia_world(R, I_P)
    out = np.zeros(Iw.shape[:-2] + (30, 30), dtype=Iw.dtype)
    for k in range(6):
        out[..., 4 * k, 4 * k] = m_u
        for j in range(1, 4):
            out[..., 4 * k + j, 4 * k + j] = I_b
    out[..., 24:27, 24:27] = Iw
    for j in range(27, 30):
        out[..., j, j] = m_p
    return out


def papers_gyristor(
    kin: LegKinematics,
    I_P: NDArray[np.float64],
    m_p: float = 0.0,
    com: NDArray[np.float64] | None = None,
    m_u: float = 0.0,
    I_b: float = 0.0,
) -> Array:
    """G_full (..., 6, 6) = T_Iᵀ I Ṫ_I + blockdiag([ω]× R I_P Rᵀ, 0) of the papers' legs
    (m_u, I_b) and a platform of mass m_p (kg), inertia I_P (3, 3, about the COM, kg m²) and
    COM ``com`` (3,) (platform frame, m; None: the origin), [Y12] eqs. (18)–(21)
    (:func:`hexadyn.dynamics.leg_jacobian_kernels.papers_gyristor`). With m_u = I_b = 0 it
    is the platform's block alone. ``kin`` must carry a twist.

    G v = [ω × (I_P,world ω) + m_p r × α; m_p α] + the legs' velocity products,
    α = ω × (ω × r) (docs/model.md §5, §13).
    """
    kin.require_twist()
    dt = _dtype(kin.R, kin.v)
    batch, Rs = _rows_of(kin.R, (3, 3), dt)
    W = np.ascontiguousarray(kin.omega, dtype=dt).reshape(-1, 3)
    c = np.zeros(3) if com is None else np.ascontiguousarray(com, dtype=float)
    KLd, Ktd = kin.KL_dot(), kin.Ktheta_dot()
    args = [
        np.ascontiguousarray(a, dtype=dt).reshape((-1,) + t)
        for a, t in ((kin.KL, (6, 6)), (kin.Ktheta, (6, 3, 6)), (KLd, (6, 6)), (Ktd, (6, 3, 6)))
    ]
    G = np.empty((Rs.shape[0], 6, 6), dt)
    I_P = np.ascontiguousarray(I_P, dtype=float)
    LJ.papers_gyristor_batch(Rs, I_P, W, float(m_p), c, float(m_u), float(I_b), *args, G)
    return G.reshape(batch + (6, 6))
