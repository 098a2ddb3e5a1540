"""numba kernels of the orthogonal 3-2-1 PSS platform (docs/orthogonal.md §1, §3, §4).

Massless rods and drives, a rigid platform of mass M and central inertia I (body frame):

* drive i: slider hinge C_i = C_i⁰ + Δl_i e_i, rod of length c_i to B_i = t + R p_i;
  w_i = B_i − C_i⁰, discriminant D_i = c_i² − (|w_i|² − (e_i · w_i)²) > 0 (rod i reaches);
* actuator Jacobian K (6, 6), Δl̇ = K [ω; ṫ], rows [(q_i × a_i)ᵀ, a_iᵀ] with q_i = R p_i,
  a_i = u_i c_i / √D_i (u_i the rod's unit vector; a_i = u_i / (u_i · e_i));
* wrench about the centre of mass [moment; force] = Kᵀ F;
* M ẗ = W_f + M γ (γ the gravity vector; the paper's −g e_z),
  R I Rᵀ ω̇ + ω × R I Rᵀ ω = W_m (ω in the base frame);
* coordinates q = (X, Y, Z, γ, β, α), A = Rx(γ) Ry(β) Rz(α), ω = E(θ) θ̇ ([L12] (24)).

Every kernel reads the model's numbers from one data vector whose layout is
:class:`OrthogonalData` (named fields, one :meth:`OrthogonalData.pack`); only
:func:`_fields` reads its slots. Status codes (the model turns them into hexadyn errors):
0 ok, 1…6 rod k cannot reach its platform joint, :data:`BAD_SHAPE`, :data:`NOT_FINITE`,
:data:`ZERO_QUATERNION`, :data:`SINGULAR` (|det K| ≤ :data:`DET_SINGULAR`),
:data:`GIMBAL_LOCK` (cos β = 0). Runs as plain Python under ``NUMBA_DISABLE_JIT=1``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexadyn._jit import ijit, jit, prange
from hexadyn.linalg_kernels import lu_solve6

#: slot offsets of the fields of the data vector (written only by OrthogonalData.pack)
OFFSET_BASE_POINTS = 0  # C_i⁰ (6, 3), m, row-major
OFFSET_PLATFORM_POINTS = 18  # p_i (6, 3), m, body frame
OFFSET_AXES = 36  # e_i (6, 3), unit
OFFSET_ROD_LENGTHS = 54  # c_i (6,), m
OFFSET_MASS = 60  # M, kg
OFFSET_GRAVITY = 61  # γ (3,), m/s², base frame
OFFSET_INERTIA = 64  # I (3, 3), kg m², body frame
OFFSET_INERTIA_INV = 73  # I⁻¹ (3, 3)
N_DATA = 82

BAD_SHAPE, NOT_FINITE, ZERO_QUATERNION, SINGULAR, GIMBAL_LOCK = -1, -2, -3, -4, -5
#: |det K| at or below which inverse dynamics reports a direct (type-II) singularity
DET_SINGULAR = 1e-10


@dataclass(frozen=True)
class OrthogonalData:
    """The numbers the kernels use, by name; :meth:`pack` lays them out in one vector.

    Attributes
    ----------
    base_points : (6, 3) slider hinges C_i⁰ at Δl = 0, m
    platform_points : (6, 3) platform joints p_i in the body frame, m
    axes : (6, 3) unit drive axes e_i
    rod_lengths : (6,) rod lengths c_i, m
    mass : platform mass M, kg
    gravity : (3,) gravity vector γ in the base frame, m/s² (the paper's (0, 0, −g))
    inertia : (3, 3) central inertia I in the body frame, kg m²
    """

    base_points: NDArray[np.float64]
    platform_points: NDArray[np.float64]
    axes: NDArray[np.float64]
    rod_lengths: NDArray[np.float64]
    mass: float
    gravity: NDArray[np.float64]
    inertia: NDArray[np.float64]

    def pack(self) -> NDArray[np.float64]:
        """The data vector (:data:`N_DATA`,) every kernel of this module reads."""
        data = np.empty(N_DATA)
        data[OFFSET_BASE_POINTS : OFFSET_BASE_POINTS + 18] = np.ravel(self.base_points)
        data[OFFSET_PLATFORM_POINTS : OFFSET_PLATFORM_POINTS + 18] = np.ravel(self.platform_points)
        data[OFFSET_AXES : OFFSET_AXES + 18] = np.ravel(self.axes)
        data[OFFSET_ROD_LENGTHS : OFFSET_ROD_LENGTHS + 6] = np.broadcast_to(
            np.asarray(self.rod_lengths, dtype=float), (6,)
        )
        data[OFFSET_MASS] = self.mass
        data[OFFSET_GRAVITY : OFFSET_GRAVITY + 3] = np.asarray(self.gravity, dtype=float)
        inertia = np.asarray(self.inertia, dtype=float)
        data[OFFSET_INERTIA : OFFSET_INERTIA + 9] = inertia.reshape(9)
        data[OFFSET_INERTIA_INV : OFFSET_INERTIA_INV + 9] = np.linalg.inv(inertia).reshape(9)
        return data


@ijit
def _fields(data):
    """(b, p, e, c, M, γ (3,), I, I⁻¹) views of the data vector."""
    b = data[OFFSET_BASE_POINTS : OFFSET_BASE_POINTS + 18].reshape((6, 3))
    p = data[OFFSET_PLATFORM_POINTS : OFFSET_PLATFORM_POINTS + 18].reshape((6, 3))
    e = data[OFFSET_AXES : OFFSET_AXES + 18].reshape((6, 3))
    c = data[OFFSET_ROD_LENGTHS : OFFSET_ROD_LENGTHS + 6]
    inertia = data[OFFSET_INERTIA : OFFSET_INERTIA + 9].reshape((3, 3))
    inertia_inv = data[OFFSET_INERTIA_INV : OFFSET_INERTIA_INV + 9].reshape((3, 3))
    gravity = data[OFFSET_GRAVITY : OFFSET_GRAVITY + 3]
    return b, p, e, c, data[OFFSET_MASS], gravity, inertia, inertia_inv


# ---------------------------------------------------------------------- rotations, angles
@ijit
def _rotation_of_quaternion(qu, R):
    """R (3, 3) of the scalar-first quaternion qu/|qu|; False if qu = 0."""
    n = math.sqrt(qu[0] * qu[0] + qu[1] * qu[1] + qu[2] * qu[2] + qu[3] * qu[3])
    if n == 0.0:
        return False
    w, x, y, z = qu[0] / n, qu[1] / n, qu[2] / n, qu[3] / n
    R[0, 0] = 1 - 2 * (y * y + z * z)
    R[0, 1] = 2 * (x * y - w * z)
    R[0, 2] = 2 * (x * z + w * y)
    R[1, 0] = 2 * (x * y + w * z)
    R[1, 1] = 1 - 2 * (x * x + z * z)
    R[1, 2] = 2 * (y * z - w * x)
    R[2, 0] = 2 * (x * z - w * y)
    R[2, 1] = 2 * (y * z + w * x)
    R[2, 2] = 1 - 2 * (x * x + y * y)
    return True


@jit
def rotation_xyz(theta, R):
    """A = Rx(γ) Ry(β) Rz(α) (3, 3) into R for θ = (γ, β, α), rad."""
    cg, sg = math.cos(theta[0]), math.sin(theta[0])
    cb, sb = math.cos(theta[1]), math.sin(theta[1])
    ca, sa = math.cos(theta[2]), math.sin(theta[2])
    R[0, 0] = cb * ca
    R[0, 1] = -cb * sa
    R[0, 2] = sb
    R[1, 0] = cg * sa + sg * sb * ca
    R[1, 1] = cg * ca - sg * sb * sa
    R[1, 2] = -sg * cb
    R[2, 0] = sg * sa - cg * sb * ca
    R[2, 1] = sg * ca + cg * sb * sa
    R[2, 2] = cg * cb


@jit
def rate_matrix(theta, E):
    """E(θ) (3, 3) into E, ω_base = E θ̇: [[1, 0, sβ], [0, cγ, −sγ cβ], [0, sγ, cγ cβ]]."""
    cg, sg = math.cos(theta[0]), math.sin(theta[0])
    cb, sb = math.cos(theta[1]), math.sin(theta[1])
    E[0, 0], E[0, 1], E[0, 2] = 1.0, 0.0, sb
    E[1, 0], E[1, 1], E[1, 2] = 0.0, cg, -sg * cb
    E[2, 0], E[2, 1], E[2, 2] = 0.0, sg, cg * cb


@jit
def rate_matrix_dot(theta, theta_dot, Ed):
    """dE/dt (3, 3) into Ed."""
    cg, sg = math.cos(theta[0]), math.sin(theta[0])
    cb, sb = math.cos(theta[1]), math.sin(theta[1])
    gd, bd = theta_dot[0], theta_dot[1]
    Ed[0, 0], Ed[0, 1], Ed[0, 2] = 0.0, 0.0, cb * bd
    Ed[1, 0], Ed[1, 1], Ed[1, 2] = 0.0, -sg * gd, -cg * cb * gd + sg * sb * bd
    Ed[2, 0], Ed[2, 1], Ed[2, 2] = 0.0, cg * gd, -sg * cb * gd - cg * sb * bd


@ijit
def _solve_rate(theta, y, z):
    """z = E(θ)⁻¹ y (3,), closed form (det E = cos β); False at cos β = 0."""
    cg, sg = math.cos(theta[0]), math.sin(theta[0])
    cb, sb = math.cos(theta[1]), math.sin(theta[1])
    if cb == 0.0:
        return False
    z[1] = cg * y[1] + sg * y[2]
    z[2] = (cg * y[2] - sg * y[1]) / cb
    z[0] = y[0] - sb * z[2]
    return True


@ijit
def _angles_xyz(R, theta):
    """(γ, β, α) of A = Rx(γ) Ry(β) Rz(α) into theta; β = asin(a_13) in [−π/2, π/2]."""
    s = min(max(R[0, 2], -1.0), 1.0)
    theta[0] = math.atan2(-R[1, 2], R[2, 2])
    theta[1] = math.asin(s)
    theta[2] = math.atan2(-R[0, 1], R[0, 0])


@jit
def angles_xyz(Rs, thetas):
    """:func:`_angles_xyz` over a leading axis: Rs (N, 3, 3) → thetas (N, 3)."""
    for k in range(Rs.shape[0]):
        _angles_xyz(Rs[k], thetas[k])


# ---------------------------------------------------------------------- legs and wrench
@ijit
def _jacobian(t, R, b, p, e, c, K):
    """K (6, 6) at the pose (t, R) into K; returns the 1-based rod with D ≤ 0, else 0."""
    for i in range(6):
        qx = R[0, 0] * p[i, 0] + R[0, 1] * p[i, 1] + R[0, 2] * p[i, 2]
        qy = R[1, 0] * p[i, 0] + R[1, 1] * p[i, 1] + R[1, 2] * p[i, 2]
        qz = R[2, 0] * p[i, 0] + R[2, 1] * p[i, 1] + R[2, 2] * p[i, 2]
        wx = qx + t[0] - b[i, 0]
        wy = qy + t[1] - b[i, 1]
        wz = qz + t[2] - b[i, 2]
        ew = wx * e[i, 0] + wy * e[i, 1] + wz * e[i, 2]
        D = c[i] * c[i] - ((wx * wx + wy * wy + wz * wz) - ew * ew)
        if not D > 0.0:
            return i + 1
        root = math.sqrt(D)
        dl = ew - root
        f = c[i] / root
        ax = (wx - dl * e[i, 0]) / c[i] * f
        ay = (wy - dl * e[i, 1]) / c[i] * f
        az = (wz - dl * e[i, 2]) / c[i] * f
        K[i, 0] = qy * az - qz * ay
        K[i, 1] = qz * ax - qx * az
        K[i, 2] = qx * ay - qy * ax
        K[i, 3] = ax
        K[i, 4] = ay
        K[i, 5] = az
    return 0


@ijit
def _world_inertia_times(R, inertia, v, out):
    """out (3,) = R I Rᵀ v."""
    r0 = R[0, 0] * v[0] + R[1, 0] * v[1] + R[2, 0] * v[2]
    r1 = R[0, 1] * v[0] + R[1, 1] * v[1] + R[2, 1] * v[2]
    r2 = R[0, 2] * v[0] + R[1, 2] * v[1] + R[2, 2] * v[2]
    i0 = inertia[0, 0] * r0 + inertia[0, 1] * r1 + inertia[0, 2] * r2
    i1 = inertia[1, 0] * r0 + inertia[1, 1] * r1 + inertia[1, 2] * r2
    i2 = inertia[2, 0] * r0 + inertia[2, 1] * r1 + inertia[2, 2] * r2
    for k in range(3):
        out[k] = R[k, 0] * i0 + R[k, 1] * i1 + R[k, 2] * i2


@ijit
def _accel(t, R, v, F, data, acc):
    """[ω̇, ẗ] (6,) into acc under drive forces F (6,) N at twist v = [ω; ṫ]; status."""
    b, p, e, c, M, g, inertia, inertia_inv = _fields(data)
    K = np.empty((6, 6))
    st = _jacobian(t, R, b, p, e, c, K)
    if st != 0:
        return st
    W = np.zeros(6)
    for i in range(6):
        for j in range(6):
            W[j] += K[i, j] * F[i]
    h = np.empty(3)
    _world_inertia_times(R, inertia, v, h)
    m = np.empty(3)
    m[0] = W[0] - (v[1] * h[2] - v[2] * h[1])
    m[1] = W[1] - (v[2] * h[0] - v[0] * h[2])
    m[2] = W[2] - (v[0] * h[1] - v[1] * h[0])
    _world_inertia_times(R, inertia_inv, m, acc)
    for k in range(3):
        acc[3 + k] = W[3 + k] * (1.0 / M) + g[k]
    return 0


@ijit
def _inverse(t, R, w, a, data, F, det):
    """Drive forces F (6,) giving [ω̇, ẗ] = a at angular velocity w: F = K⁻ᵀ W,
    W = [R I Rᵀ ω̇ + ω × R I Rᵀ ω; M (ẗ − γ)]; |det K| into det[0]; status."""
    b, p, e, c, M, g, inertia, _ = _fields(data)
    K = np.empty((6, 6))
    st = _jacobian(t, R, b, p, e, c, K)
    if st != 0:
        return st
    h = np.empty(3)
    _world_inertia_times(R, inertia, w, h)
    W = np.empty(6)
    _world_inertia_times(R, inertia, a, W)  # first three entries: R I Rᵀ ω̇
    W[0] += w[1] * h[2] - w[2] * h[1]
    W[1] += w[2] * h[0] - w[0] * h[2]
    W[2] += w[0] * h[1] - w[1] * h[0]
    for k in range(3):
        W[3 + k] = M * (a[3 + k] - g[k])
    KT = np.empty((6, 6))
    for i in range(6):
        for j in range(6):
            KT[i, j] = K[j, i]
    solved = lu_solve6(KT, W, F)
    d = 1.0
    for i in range(6):
        d *= KT[i, i]  # U of the LU factors: |det Kᵀ| = |Π U_ii|
    det[0] = abs(d) if solved else 0.0
    if not det[0] > DET_SINGULAR:
        return SINGULAR
    return 0


# ---------------------------------------------------------------------- entry points
@jit
def jacobian(t, R, data, K):
    """K (6, 6) into K at the pose (t (3,) m, R (3, 3)); status."""
    b, p, e, c, _, _, _, _ = _fields(data)
    return _jacobian(t, R, b, p, e, c, K)


@jit
def wrench(t, R, F, data, W):
    """[moment about the centre of mass; force] (6,) = Kᵀ F into W; status."""
    b, p, e, c, _, _, _, _ = _fields(data)
    K = np.empty((6, 6))
    st = _jacobian(t, R, b, p, e, c, K)
    if st != 0:
        return st
    for j in range(6):
        W[j] = 0.0
        for i in range(6):
            W[j] += K[i, j] * F[i]
    return 0


@jit
def forward_dynamics(t, R, v, F, data, acc):
    """[ω̇, ẗ] (6,) into acc at the pose (t, R), twist v = [ω; ṫ], drive forces F; status."""
    return _accel(t, R, v, F, data, acc)


@jit
def inverse_dynamics(t, R, v, a, data, F, det):
    """Drive forces F (6,) N giving a = [ω̇, ẗ] at (t, R), twist v; |det K| into det[0]."""
    return _inverse(t, R, v[0:3], a, data, F, det)


@jit
def rhs(x, F, data, dx):
    """dx/dt (13,) into dx for x = [t, quaternion wxyz, ω (base frame), ṫ] under F (6,) N:
    ṫ, q̇ = ½ [0, ω] ⊗ q, [ω̇, ẗ] from the rotation of q/|q|; status."""
    if x.shape[0] != 13 or F.shape[0] != 6:
        return BAD_SHAPE
    for k in range(13):
        if not math.isfinite(x[k]):
            return NOT_FINITE
    for k in range(6):
        if not math.isfinite(F[k]):
            return NOT_FINITE
    R = np.empty((3, 3))
    if not _rotation_of_quaternion(x[3:7], R):
        return ZERO_QUATERNION
    acc = np.empty(6)
    st = _accel(x[0:3], R, x[7:13], F, data, acc)
    if st != 0:
        return st
    ox, oy, oz = x[7], x[8], x[9]
    dx[0] = x[10]
    dx[1] = x[11]
    dx[2] = x[12]
    dx[3] = -0.5 * (ox * x[4] + oy * x[5] + oz * x[6])
    dx[4] = 0.5 * (x[3] * ox + (oy * x[6] - oz * x[5]))
    dx[5] = 0.5 * (x[3] * oy + (oz * x[4] - ox * x[6]))
    dx[6] = 0.5 * (x[3] * oz + (ox * x[5] - oy * x[4]))
    for k in range(6):
        dx[7 + k] = acc[k]
    return 0


@jit  # serial: far above its target on one core, and a faster cold compile
def rhs_batch(X, F, data, DX, status):
    """:func:`rhs` over a leading axis: X (N, 13), F (N, 6) → DX (N, 13), status (N,)."""
    for k in prange(X.shape[0]):
        status[k] = rhs(X[k], F[k], data, DX[k])


@jit
def energies(x, data, out):
    """[T, P] into out (2,), J: T = ½ M |ṫ|² + ½ ωᵀ R I Rᵀ ω, P = −M γ·t_C; status."""
    _, _, _, _, M, g, inertia, _ = _fields(data)
    R = np.empty((3, 3))
    if not _rotation_of_quaternion(x[3:7], R):
        return ZERO_QUATERNION
    h = np.empty(3)
    _world_inertia_times(R, inertia, x[7:10], h)
    T_rot = x[7] * h[0] + x[8] * h[1] + x[9] * h[2]
    out[0] = 0.5 * M * (x[10] * x[10] + x[11] * x[11] + x[12] * x[12]) + 0.5 * T_rot
    out[1] = -M * (g[0] * x[0] + g[1] * x[1] + g[2] * x[2])
    return 0


@jit
def drive_rates(x, data, out):
    """Δl̇ (6,) = K [ω; ṫ] into out, m/s, for a packed state x (13,); status."""
    b, p, e, c, _, _, _, _ = _fields(data)
    R = np.empty((3, 3))
    if not _rotation_of_quaternion(x[3:7], R):
        return ZERO_QUATERNION
    K = np.empty((6, 6))
    st = _jacobian(x[0:3], R, b, p, e, c, K)
    if st != 0:
        return st
    for i in range(6):
        out[i] = 0.0
        for j in range(6):
            out[i] += K[i, j] * x[7 + j]
    return 0


@jit
def rod_tilts_at(t, R, data, out):
    """Angle (6,) rad between rod i and drive i, acos(√D_i / c_i), into out at the pose
    (t, R); π/2 where a rod cannot reach (D_i ≤ 0). Returns the first such rod (1-based),
    else 0."""
    b, p, e, c, _, _, _, _ = _fields(data)
    st = 0
    for i in range(6):
        wx = R[0, 0] * p[i, 0] + R[0, 1] * p[i, 1] + R[0, 2] * p[i, 2] + t[0] - b[i, 0]
        wy = R[1, 0] * p[i, 0] + R[1, 1] * p[i, 1] + R[1, 2] * p[i, 2] + t[1] - b[i, 1]
        wz = R[2, 0] * p[i, 0] + R[2, 1] * p[i, 1] + R[2, 2] * p[i, 2] + t[2] - b[i, 2]
        ew = wx * e[i, 0] + wy * e[i, 1] + wz * e[i, 2]
        D = c[i] * c[i] - ((wx * wx + wy * wy + wz * wz) - ew * ew)
        if not D > 0.0 and st == 0:
            st = i + 1
        out[i] = math.acos(min(math.sqrt(max(D, 0.0)) / c[i], 1.0))
    return st


@jit
def rod_tilts(x, data, out):
    """:func:`rod_tilts_at` of a packed state x (13,) (rotation of its quaternion)."""
    R = np.empty((3, 3))
    if not _rotation_of_quaternion(x[3:7], R):
        return ZERO_QUATERNION
    return rod_tilts_at(x[0:3], R, data, out)


# ---------------------------------------------------------------------- coordinates q
@jit
def coordinates(x, q, qd):
    """(q, q̇) (6,), (6,) of a packed state: θ from R(q/|q|), θ̇ = E(θ)⁻¹ ω; status."""
    R = np.empty((3, 3))
    if not _rotation_of_quaternion(x[3:7], R):
        return ZERO_QUATERNION
    for k in range(3):
        q[k] = x[k]
        qd[k] = x[10 + k]
    _angles_xyz(R, q[3:6])
    if not _solve_rate(q[3:6], x[7:10], qd[3:6]):
        return GIMBAL_LOCK
    return 0


@jit
def coordinate_jacobian(q, data, J):
    """J_q (6, 6) into J, Δl̇ = J_q q̇: J_q = K [[0, E], [I, 0]]; status."""
    b, p, e, c, _, _, _, _ = _fields(data)
    R = np.empty((3, 3))
    E = np.empty((3, 3))
    rotation_xyz(q[3:6], R)
    rate_matrix(q[3:6], E)
    K = np.empty((6, 6))
    st = _jacobian(q[0:3], R, b, p, e, c, K)
    for i in range(6):
        for j in range(3):
            J[i, j] = K[i, 3 + j]
            J[i, 3 + j] = K[i, 0] * E[0, j] + K[i, 1] * E[1, j] + K[i, 2] * E[2, j]
    return st


@jit
def mass_matrix_q(q, data, Mq):
    """M_q (6, 6) = blockdiag(M I₃, Eᵀ R I Rᵀ E) into Mq (Lagrange form in q)."""
    M, inertia = data[OFFSET_MASS], _fields(data)[6]
    R = np.empty((3, 3))
    E = np.empty((3, 3))
    rotation_xyz(q[3:6], R)
    rate_matrix(q[3:6], E)
    IE = np.empty((3, 3))
    for j in range(3):
        _world_inertia_times(R, inertia, E[:, j], IE[:, j])
    for i in range(6):
        for j in range(6):
            Mq[i, j] = 0.0
    for i in range(3):
        Mq[i, i] = M
        for j in range(3):
            Mq[3 + i, 3 + j] = E[0, i] * IE[0, j] + E[1, i] * IE[1, j] + E[2, i] * IE[2, j]


@ijit
def _twist_of_rates(q, qd, E, Ed, v, ang):
    """E, Ė of θ; twist v = [E θ̇; ṫ] and ang = Ė θ̇ (3,)."""
    rate_matrix(q[3:6], E)
    rate_matrix_dot(q[3:6], qd[3:6], Ed)
    for k in range(3):
        v[k] = E[k, 0] * qd[3] + E[k, 1] * qd[4] + E[k, 2] * qd[5]
        ang[k] = Ed[k, 0] * qd[3] + Ed[k, 1] * qd[4] + Ed[k, 2] * qd[5]
        v[3 + k] = qd[k]


@jit
def forward_dynamics_q(q, qd, F, data, qdd):
    """q̈ (6,) into qdd under drive forces F (6,) N: θ̈ = E⁻¹ (ω̇ − Ė θ̇); status."""
    R = np.empty((3, 3))
    E = np.empty((3, 3))
    Ed = np.empty((3, 3))
    v = np.empty(6)
    ang = np.empty(3)
    rotation_xyz(q[3:6], R)
    _twist_of_rates(q, qd, E, Ed, v, ang)
    acc = np.empty(6)
    st = _accel(q[0:3], R, v, F, data, acc)
    if st != 0:
        return st
    for k in range(3):
        qdd[k] = acc[3 + k]
        ang[k] = acc[k] - ang[k]
    if not _solve_rate(q[3:6], ang, qdd[3:6]):
        return GIMBAL_LOCK
    return 0


@jit
def inverse_dynamics_q(q, qd, qdd, data, F, det):
    """Drive forces F (6,) N giving q̈: ω̇ = E θ̈ + Ė θ̇, F = K⁻ᵀ W; |det K| into det[0]."""
    R = np.empty((3, 3))
    E = np.empty((3, 3))
    Ed = np.empty((3, 3))
    v = np.empty(6)
    ang = np.empty(3)
    rotation_xyz(q[3:6], R)
    _twist_of_rates(q, qd, E, Ed, v, ang)
    a = np.empty(6)
    for k in range(3):
        a[k] = E[k, 0] * qdd[3] + E[k, 1] * qdd[4] + E[k, 2] * qdd[5] + ang[k]
        a[3 + k] = qdd[k]
    return _inverse(q[0:3], R, v[0:3], a, data, F, det)
