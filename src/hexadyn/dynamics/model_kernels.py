"""numba kernels of :class:`hexadyn.BondGraphModel`: the assembly of the equation of motion,
the right-hand side, its exact Jacobian, energies and powers, for both leg models
(docs/model.md §4–§10, docs/two-body-leg.md; forward and inverse dynamics at a pose:
:mod:`hexadyn.dynamics.model_pose_kernels`).

One assembly serves every kernel (:func:`_terms`)::

    Ĩ      = blockdiag(R I_P Rᵀ, 0) + A_cᵀ m_p A_c + Σ_i A_iᵀ M_a,i A_i     [Y12] eq. (17)
    Q_free = −[ω × (R I_P Rᵀ ω); 0] − [r × f_c; f_c] + Σ_i [q_i × f_i; f_i]  G v, Q_grav, Q_fric
    f_c    = m_p (ω × (ω × r) − γ),   r = R c,   A = [−[·]×, E₃]

(c the COM in the platform frame, γ the gravity vector in the base frame; with c = 0 and
γ = −g e_z the papers' blockdiag(R I_P Rᵀ, m_p E₃) and −m_p g e₆; docs/model.md §5),
    Ĩ v̇ = K^Lᵀ F + Q_free,       F = Kt i (voltage mode) or the given leg forces,

with the leg terms M_a,i, f_i of :mod:`hexadyn.dynamics.leg_kernels` (the papers' legs and
the two-body legs are two parameter sets of one leg formula), and the state equations
ṫ = ṫ, q̇ = ½ [0; ω] ⊗ q (R from q/|q|), La di/dt = V − Ra i − Kt L̇ (docs/model.md §7). The
6 × 6 solve is a Cholesky factorisation.

Every kernel the Jacobian uses is generic over float64 / complex128 and complex-analytic,
so the complex step f'(x) = Im f(x + i h)/h (h = 1e-30) gives the exact Jacobian.

Arguments ``b`` (6, 3), ``p`` (6, 3) and ``prm`` are the three parts of the data vector of
:func:`hexadyn.dynamics.params.pack` (:func:`_unpack`); ``prm`` carries the two-body leg
table after its first :data:`~hexadyn.dynamics.params.N_PRM` slots. Status codes:
:mod:`hexadyn.dynamics.params` (OK, BAD_STATE, BAD_INPUT, ZERO_QUAT, SINGULAR_KL, NOT_PD,
ZERO_LEG, BAD_SHAPE, SPIN).
"""

from __future__ import annotations

import math

import numpy as np

from hexadyn._jit import ijit as _ijit
from hexadyn._jit import jit as _jit
from hexadyn.dynamics.leg_kernels import add_leg_inertia, leg_energy, leg_terms
from hexadyn.dynamics.params import (
    BAD_INPUT,
    BAD_LAYOUT,
    BAD_SHAPE,
    BAD_STATE,
    COM,
    DATA_PLATFORM,
    DATA_PRM,
    GRAVITY,
    I_P,
    KT,
    LA,
    M_P,
    N_DATA,
    N_PRM,
    NOT_PD,
    OK,
    R_L,
    R_THETA,
    RA,
    SINGULAR_KL,
    SPIN,
    ZERO_LEG,
    ZERO_QUAT,
)
from hexadyn.kinematics.workspace import SINGULAR_CONDITION
from hexadyn.linalg_kernels import chol_solve6 as _chol_solve
from hexadyn.linalg_kernels import chol_substitute6
from hexadyn.rotations import cross_kernel as _cross
from hexadyn.rotations import matrix_from_quat_wxyz_kernel as _rot_from_quat

__all__ = [
    "BAD_INPUT",
    "BAD_SHAPE",
    "BAD_STATE",
    "N_DATA",
    "N_PRM",
    "N_WS",
    "NOT_PD",
    "OK",
    "SINGULAR_CONDITION",
    "SINGULAR_HADAMARD",
    "SINGULAR_KL",
    "SPIN",
    "ZERO_LEG",
    "ZERO_QUAT",
]

#: complex-step size of :func:`jacobian`
H_CS = 1e-30
#: the rhs reports K^L singular where |det K^L| / Π_i |K^L_i| falls below this
SINGULAR_HADAMARD = 1e-12
#: size of the real work vector ``ws`` (ws[0] returns the bad index, the Hadamard ratio or
#: the condition number)
N_WS = 2


@_ijit
def _hadamard(KL):
    """|det K^L| / Π_i |K^L_i| of a real (6, 6) matrix (LU with partial pivoting)."""
    A = KL.copy()
    prod = 1.0
    for i in range(6):
        r = 0.0
        for j in range(6):
            r += KL[i, j] * KL[i, j]
        prod *= math.sqrt(r)
    det = 1.0
    for k in range(6):
        piv = k
        big = abs(A[k, k])
        for i in range(k + 1, 6):
            if abs(A[i, k]) > big:
                big = abs(A[i, k])
                piv = i
        if big == 0.0:
            return 0.0
        if piv != k:
            for j in range(6):
                tmp = A[k, j]
                A[k, j] = A[piv, j]
                A[piv, j] = tmp
        det *= A[k, k]
        for i in range(k + 1, 6):
            f = A[i, k] / A[k, k]
            for j in range(k + 1, 6):
                A[i, j] -= f * A[k, j]
    return abs(det) / prod


@_ijit
def kl_status(KL, ws):
    """The model's singularity test of K^L (6, 6): OK, or SINGULAR_KL where the Hadamard
    ratio |det K^L| / Π|K^L_i| is below :data:`SINGULAR_HADAMARD`; the ratio into ws[0]."""
    h = _hadamard(KL)
    ws[0] = h
    if not h >= SINGULAR_HADAMARD:
        return SINGULAR_KL
    return OK


@_ijit
def _unpack(data):
    """(b (6, 3), p (6, 3), prm) views of a packed data vector."""
    return (
        data[0:DATA_PLATFORM].reshape((6, 3)),
        data[DATA_PLATFORM:DATA_PRM].reshape((6, 3)),
        data[DATA_PRM:],
    )


@_ijit
def _strided(a, b):
    """True unless the vectors a and b are C-contiguous float64 (the compiled entry points
    take any array of 8-byte items: the layout is checked here, the dtype by the caller)."""
    return a.strides[0] != 8 or b.strides[0] != 8


@_ijit
def _row_times_inertia(R, prm, r):
    """Row r of R I_P (I_P row-major in prm from slot I_P)."""
    r0, r1, r2 = R[r, 0], R[r, 1], R[r, 2]
    return (
        r0 * prm[I_P] + r1 * prm[I_P + 3] + r2 * prm[I_P + 6],
        r0 * prm[I_P + 1] + r1 * prm[I_P + 4] + r2 * prm[I_P + 7],
        r0 * prm[I_P + 2] + r1 * prm[I_P + 5] + r2 * prm[I_P + 8],
    )


@_ijit
def _terms(t, R, v, b, p, prm, KL, M, Q, Ld):
    """Ĩ into M (6, 6, symmetric), Q_free into Q (6,), K^L into KL, L̇ into Ld at the pose
    (t (3,), R (3, 3)) and twist v = [ω, ṫ] (6,) (module docstring). Returns a status."""
    gx, gy, gz = prm[GRAVITY], prm[GRAVITY + 1], prm[GRAVITY + 2]
    fr_L, fr_th, m_p = prm[R_L], prm[R_THETA], prm[M_P]
    for r in range(6):
        Q[r] = 0.0
        for c in range(6):
            M[r, c] = 0.0
    wx, wy, wz = v[0], v[1], v[2]
    for i in range(6):
        px, py, pz = p[i, 0], p[i, 1], p[i, 2]
        qx = R[0, 0] * px + R[0, 1] * py + R[0, 2] * pz
        qy = R[1, 0] * px + R[1, 1] * py + R[1, 2] * pz
        qz = R[2, 0] * px + R[2, 1] * py + R[2, 2] * pz
        Sx = qx + t[0] - b[i, 0]
        Sy = qy + t[1] - b[i, 1]
        Sz = qz + t[2] - b[i, 2]
        L2 = Sx * Sx + Sy * Sy + Sz * Sz
        if L2.real == 0.0:
            return ZERO_LEG
        L = np.sqrt(L2)
        iL = 1.0 / L
        ux, uy, uz = Sx * iL, Sy * iL, Sz * iL
        # K^L_i = [q × u, u] (the row of hexadyn.kinematics.ik_kernels.jacobian_row)
        KL[i, 0], KL[i, 1], KL[i, 2] = _cross(qx, qy, qz, ux, uy, uz)
        KL[i, 3], KL[i, 4], KL[i, 5] = ux, uy, uz
        Vx = wy * qz - wz * qy + v[3]
        Vy = wz * qx - wx * qz + v[4]
        Vz = wx * qy - wy * qx + v[5]
        ld, ok = leg_terms(
            prm, i, gx, gy, gz, fr_L, fr_th, qx, qy, qz, ux, uy, uz, L, iL, Vx, Vy, Vz, wx, wy,
            wz, M, Q,
        )  # fmt: skip
        if not ok:
            return SPIN
        Ld[i] = ld
    # platform: A = R I_P; Iw = A Rᵀ (upper triangle); the mass m_p at the COM r = R c as
    # Aᵀ m_p E₃ A (A = [−[r]×, E₃], the leg-joint map); gyroscopic −ω × (A Rᵀ ω); the weight
    # and the centripetal force at the COM, f = m_p (α − γ), α = ω × (ω × r), as [r × f; f]
    cx, cy, cz = prm[COM], prm[COM + 1], prm[COM + 2]
    rx = R[0, 0] * cx + R[0, 1] * cy + R[0, 2] * cz
    ry = R[1, 0] * cx + R[1, 1] * cy + R[1, 2] * cz
    rz = R[2, 0] * cx + R[2, 1] * cy + R[2, 2] * cz
    a00, a01, a02 = _row_times_inertia(R, prm, 0)
    a10, a11, a12 = _row_times_inertia(R, prm, 1)
    a20, a21, a22 = _row_times_inertia(R, prm, 2)
    M[0, 0] += a00 * R[0, 0] + a01 * R[0, 1] + a02 * R[0, 2]
    M[0, 1] += a00 * R[1, 0] + a01 * R[1, 1] + a02 * R[1, 2]
    M[0, 2] += a00 * R[2, 0] + a01 * R[2, 1] + a02 * R[2, 2]
    M[1, 1] += a10 * R[1, 0] + a11 * R[1, 1] + a12 * R[1, 2]
    M[1, 2] += a10 * R[2, 0] + a11 * R[2, 1] + a12 * R[2, 2]
    M[2, 2] += a20 * R[2, 0] + a21 * R[2, 1] + a22 * R[2, 2]
    add_leg_inertia(M, rx, ry, rz, m_p, 0.0, 0.0, m_p, 0.0, m_p)
    # Rᵀ ω, then h = A (Rᵀ ω) = I_P,world ω
    b0 = R[0, 0] * wx + R[1, 0] * wy + R[2, 0] * wz
    b1 = R[0, 1] * wx + R[1, 1] * wy + R[2, 1] * wz
    b2 = R[0, 2] * wx + R[1, 2] * wy + R[2, 2] * wz
    h0 = a00 * b0 + a01 * b1 + a02 * b2
    h1 = a10 * b0 + a11 * b1 + a12 * b2
    h2 = a20 * b0 + a21 * b1 + a22 * b2
    Q[0] -= wy * h2 - wz * h1
    Q[1] -= wz * h0 - wx * h2
    Q[2] -= wx * h1 - wy * h0
    wr = wx * rx + wy * ry + wz * rz
    w2 = wx * wx + wy * wy + wz * wz
    fx = m_p * (wx * wr - rx * w2 - gx)
    fy = m_p * (wy * wr - ry * w2 - gy)
    fz = m_p * (wz * wr - rz * w2 - gz)
    Q[0] -= ry * fz - rz * fy
    Q[1] -= rz * fx - rx * fz
    Q[2] -= rx * fy - ry * fx
    Q[3] -= fx
    Q[4] -= fy
    Q[5] -= fz
    for r in range(6):
        for c in range(r):
            M[r, c] = M[c, r]
    return OK


@_ijit
def _accel(t, R, v, F, b, p, prm, acc, Ld, KL, M, rhs):
    """v̇ (6,) into ``acc`` and L̇ (6,) into ``Ld`` for motor forces F (6,), N, at (t, R, v):
    Ĩ v̇ = K^Lᵀ F + Q_free. ``KL`` (holds K^L on return), ``M`` (holds the Cholesky factor C
    of Ĩ = C Cᵀ in its lower triangle on return) and ``rhs`` (6,) are scratch. Returns a
    status."""
    st = _terms(t, R, v, b, p, prm, KL, M, rhs, Ld)
    if st != OK:
        return st
    for i in range(6):
        for r in range(6):
            rhs[r] += KL[i, r] * F[i]
    if not _chol_solve(M, rhs, acc):
        return NOT_PD
    return OK


@_ijit
def _state_rates(x, u, prm, mode, acc, Ld, dx):
    """dx/dt (19,) from v̇ (acc) and L̇ (Ld): ṫ, q̇ = ½ [0; ω] ⊗ q, v̇, and the motor
    equation di/dt = (V − Ra i − Kt L̇)/La (mode 0) or 0 (mode 1, leg forces)."""
    w, qx, qy, qz = x[3], x[4], x[5], x[6]
    ox, oy, oz = x[7], x[8], x[9]
    dx[0] = x[10]
    dx[1] = x[11]
    dx[2] = x[12]
    dx[3] = -0.5 * (ox * qx + oy * qy + oz * qz)
    dx[4] = 0.5 * (w * ox + (oy * qz - oz * qy))
    dx[5] = 0.5 * (w * oy + (oz * qx - ox * qz))
    dx[6] = 0.5 * (w * oz + (ox * qy - oy * qx))
    for k in range(6):
        dx[7 + k] = acc[k]
    Kt, La, Ra = prm[KT], prm[LA], prm[RA]
    for k in range(6):
        dx[13 + k] = 0.0 * acc[0] if mode == 1 else (u[k] - Ra * x[13 + k] - Kt * Ld[k]) / La


@_ijit
def _rhs_core(x, u, b, p, prm, mode, dx, R, Ld, F, KL, M, rhs, acc):
    """dx/dt (19,) into ``dx`` (generic dtype); mode 0 voltages, 1 leg forces (di/dt = 0)."""
    _rot_from_quat(x[3:7], R)
    Kt = prm[KT]
    for k in range(6):
        F[k] = u[k] if mode == 1 else Kt * x[13 + k]
    st = _accel(x[0:3], R, x[7:13], F, b, p, prm, acc, Ld, KL, M, rhs)
    if st != OK:
        return st
    _state_rates(x, u, prm, mode, acc, Ld, dx)
    return OK


@_ijit
def _check_inputs(x, u):
    """(status, bad index) of a state (19,) and an input (6,): finite, non-zero quaternion."""
    for k in range(19):
        if not math.isfinite(x[k]):
            return BAD_STATE, k
    for k in range(6):
        if not math.isfinite(u[k]):
            return BAD_INPUT, k
    n2 = x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]
    if n2 < 1e-24:
        return ZERO_QUAT, 0
    return OK, 0


@_ijit
def _rhs_checked(x, u, b, p, prm, mode, dx, ws, Ld):
    """The checked real rhs (finite input, K^L not singular); L̇ into Ld. Returns a status;
    ``ws[0]`` the bad index or the Hadamard ratio."""
    st, k = _check_inputs(x, u)
    if st != OK:
        ws[0] = k
        return st
    w = np.empty(108)  # one scratch block: R (9), F, rhs, acc (6 each), K^L, M (36 each)
    R = w[0:9].reshape((3, 3))
    KL = w[27:63].reshape((6, 6))
    st = _rhs_core(
        x, u, b, p, prm, mode, dx, R, Ld, w[9:15], KL, w[63:99].reshape((6, 6)), w[15:21],
        w[21:27],
    )  # fmt: skip
    if st != OK:
        return st
    return kl_status(KL, ws)


@_jit
def rhs(x, u, b, p, prm, mode, dx, ws):
    """Checked real rhs dx/dt (19,) into dx: status; ``ws[0]`` the bad index or the Hadamard
    ratio of K^L."""
    return _rhs_checked(x, u, b, p, prm, mode, dx, ws, np.empty(6))


@_jit
def rhs_entry(x, u, data, mode, dx, ws):
    """Python entry of :func:`rhs` with packed data (shape-checked)."""
    if x.shape[0] != 19 or u.shape[0] != 6 or dx.shape[0] < 19:
        return BAD_SHAPE
    if _strided(x, u):
        return BAD_LAYOUT
    b, p, prm = _unpack(data)
    return _rhs_checked(x, u, b, p, prm, mode, dx, ws, np.empty(6))


@_ijit
def _leg_rates(x, R, b, p, Ld, th2):
    """L̇_i (m/s) into Ld and |θ̇_i|² = |u̇_i|² (1/s²) into th2 (generic dtype)."""
    for i in range(6):
        qx = R[0, 0] * p[i, 0] + R[0, 1] * p[i, 1] + R[0, 2] * p[i, 2]
        qy = R[1, 0] * p[i, 0] + R[1, 1] * p[i, 1] + R[1, 2] * p[i, 2]
        qz = R[2, 0] * p[i, 0] + R[2, 1] * p[i, 1] + R[2, 2] * p[i, 2]
        Sx = qx + x[0] - b[i, 0]
        Sy = qy + x[1] - b[i, 1]
        Sz = qz + x[2] - b[i, 2]
        L2 = Sx * Sx + Sy * Sy + Sz * Sz
        Vx = x[8] * qz - x[9] * qy + x[10]
        Vy = x[9] * qx - x[7] * qz + x[11]
        Vz = x[7] * qy - x[8] * qx + x[12]
        sv = Sx * Vx + Sy * Vy + Sz * Vz
        Ld[i] = sv / np.sqrt(L2)
        th2[i] = (Vx * Vx + Vy * Vy + Vz * Vz - sv * sv / L2) / L2


@_ijit
def _friction_power(x, b, p, prm, R, Ld, th2):
    """R_L Σ L̇² + R_θ Σ |θ̇|² (W) at x (generic dtype; R (3, 3), Ld, th2 (6,) work)."""
    _rot_from_quat(x[3:7], R)
    _leg_rates(x, R, b, p, Ld, th2)
    out = 0.0
    for i in range(6):
        out += prm[R_L] * Ld[i] * Ld[i] + prm[R_THETA] * th2[i]
    return out


@_ijit
def _energy_rates(x, u, b, p, prm, mode, Ld, dx, R, Lw, th2):
    """dx[19] = P_in, dx[20] = P_diss (W) as :func:`hexadyn.simulate` books them: voltage
    mode Σ V i and Ra Σ i² + friction; force mode Σ F L̇ and the friction power (generic
    dtype; R (3, 3), Lw, th2 (6,) work arrays)."""
    fr = _friction_power(x, b, p, prm, R, Lw, th2)
    pin = 0.0
    if mode == 1:
        for i in range(6):
            pin += u[i] * Ld[i]
        dx[19] = pin
        dx[20] = fr
    else:
        res = 0.0
        for k in range(6):
            pin += u[k] * x[13 + k]
            res += x[13 + k] * x[13 + k]
        dx[19] = pin
        dx[20] = prm[RA] * res + fr


@_jit
def rhs_aug(x, u, b, p, prm, mode, dx, ws):
    """rhs plus the two energy rates: dx (21,) = [dx/dt (19), P_in, P_diss] (W)."""
    Ld = np.empty(6)
    st = _rhs_checked(x, u, b, p, prm, mode, dx, ws, Ld)
    if st != OK:
        return st
    _energy_rates(x, u, b, p, prm, mode, Ld, dx, np.empty((3, 3)), np.empty(6), np.empty(6))
    return OK


@_jit
def rhs_aug_entry(x, u, data, mode, dx, ws):
    """Python entry of :func:`rhs_aug` (packed data, shape-checked)."""
    if x.shape[0] != 19 or u.shape[0] != 6 or dx.shape[0] != 21:
        return BAD_SHAPE
    if _strided(x, u):
        return BAD_LAYOUT
    b, p, prm = _unpack(data)
    return rhs_aug(x, u, b, p, prm, mode, dx, ws)


@_jit
def energy(x, b, p, prm, out):
    """[kinetic, potential, magnetic] (J) into out (3,) at a real state: ½ωᵀ(R I_P Rᵀ)ω +
    ½m_p|ṫ|² + Σ ½ȧᵀM_aȧ, m_p g t_z + Σ V_a (zero at z = 0), ½La Σi²."""
    R = np.empty((3, 3))
    _rot_from_quat(x[3:7], R)
    m_p = prm[M_P]
    gx, gy, gz = prm[GRAVITY], prm[GRAVITY + 1], prm[GRAVITY + 2]
    arm = np.empty(3)  # the COM arm R c
    for k in range(3):
        arm[k] = R[k, 0] * prm[COM] + R[k, 1] * prm[COM + 1] + R[k, 2] * prm[COM + 2]
    # platform: ωᵀ R I_P Rᵀ ω = (Rᵀω)ᵀ I_P (Rᵀω)
    wb = np.empty(3)
    for k in range(3):
        wb[k] = R[0, k] * x[7] + R[1, k] * x[8] + R[2, k] * x[9]
    T = 0.0
    for r in range(3):
        for c in range(3):
            T += wb[r] * prm[I_P + 3 * r + c] * wb[c]
    # the COM velocity ṫ + ω × r; the potential −m_p γ·(t + r)
    vx = x[10] + x[8] * arm[2] - x[9] * arm[1]
    vy = x[11] + x[9] * arm[0] - x[7] * arm[2]
    vz = x[12] + x[7] * arm[1] - x[8] * arm[0]
    T = 0.5 * T + 0.5 * m_p * (vx * vx + vy * vy + vz * vz)
    U = -m_p * (gx * (x[0] + arm[0]) + gy * (x[1] + arm[1]) + gz * (x[2] + arm[2]))
    for i in range(6):
        qx = R[0, 0] * p[i, 0] + R[0, 1] * p[i, 1] + R[0, 2] * p[i, 2]
        qy = R[1, 0] * p[i, 0] + R[1, 1] * p[i, 1] + R[1, 2] * p[i, 2]
        qz = R[2, 0] * p[i, 0] + R[2, 1] * p[i, 1] + R[2, 2] * p[i, 2]
        Sx = qx + x[0] - b[i, 0]
        Sy = qy + x[1] - b[i, 1]
        Sz = qz + x[2] - b[i, 2]
        L = math.sqrt(Sx * Sx + Sy * Sy + Sz * Sz)
        ux, uy, uz = Sx / L, Sy / L, Sz / L
        Vx = x[8] * qz - x[9] * qy + x[10]
        Vy = x[9] * qx - x[7] * qz + x[11]
        Vz = x[7] * qy - x[8] * qx + x[12]
        ld = ux * Vx + uy * Vy + uz * Vz
        Ti, Ui, _ = leg_energy(
            prm, i, gx, gy, gz, b[i, 0], b[i, 1], b[i, 2], Sx, Sy, Sz, L, Vx, Vy, Vz, ld, ux, uy,
            uz,
        )  # fmt: skip
        T += Ti
        U += Ui
    mag = 0.0
    for k in range(6):
        mag += x[13 + k] * x[13 + k]
    out[0] = T
    out[1] = U
    out[2] = 0.5 * prm[LA] * mag


@_jit
def power(x, u, b, p, prm, out):
    """[input Σ V i, resistive Ra Σ i², friction] (W) into out (3,) (voltage mode)."""
    pin = 0.0
    res = 0.0
    for k in range(6):
        pin += u[k] * x[13 + k]
        res += x[13 + k] * x[13 + k]
    out[0] = pin
    out[1] = prm[RA] * res
    out[2] = _friction_power(x, b, p, prm, np.empty((3, 3)), np.empty(6), np.empty(6))


@_ijit
def _checked_entry(x, u, ws):
    """The layout and value checks of the Python entries: BAD_LAYOUT for strided x or u, the
    status of :func:`_check_inputs` (bad index into ws[0]), else OK."""
    if _strided(x, u):
        return BAD_LAYOUT
    st, k = _check_inputs(x, u)
    if st != OK:
        ws[0] = k
    return st


@_jit
def energy_power_entry(x, u, data, mode, E, P, ws):
    """Energies E (3,), J, and powers P (3,), W, of one real state (shape- and
    value-checked, the bad index in ws[0]): :func:`energy`, and :func:`power` (mode 0) or
    [Σ F L̇, 0, friction] (mode 1)."""
    if x.shape[0] != 19 or u.shape[0] != 6:
        return BAD_SHAPE
    st = _checked_entry(x, u, ws)
    if st != OK:
        return st
    b, p, prm = _unpack(data)
    energy(x, b, p, prm, E)
    if mode == 0:
        power(x, u, b, p, prm, P)
    else:
        R = np.empty((3, 3))
        _rot_from_quat(x[3:7], R)
        Ld = np.empty(6)
        th2 = np.empty(6)
        _leg_rates(x, R, b, p, Ld, th2)
        pin = 0.0
        fr = 0.0
        for i in range(6):
            pin += u[i] * Ld[i]
            fr += prm[R_L] * Ld[i] * Ld[i] + prm[R_THETA] * th2[i]
        P[0] = pin
        P[1] = 0.0
        P[2] = fr
    return OK


@_jit
def jacobian(x, u, b, p, prm, mode, J, ws):
    """Exact ∂rhs/∂x (19, 19) into J by the complex step over the 13 pose/twist directions;
    the 6 current columns analytically (the rhs is affine in i: ∂v̇/∂i = Kt Ĩ⁻¹ K^Lᵀ,
    ∂(di/dt)/∂i = −(Ra/La) E). Returns the status of the real evaluation."""
    dx = np.empty(19)
    st = rhs(x, u, b, p, prm, mode, dx, ws)
    if st != OK:
        return st
    X = np.empty(19, dtype=np.complex128)
    U = np.empty(6, dtype=np.complex128)
    for k in range(19):
        X[k] = x[k]
    for k in range(6):
        U[k] = u[k]
    D = np.empty(19, dtype=np.complex128)
    R = np.empty((3, 3), dtype=np.complex128)
    Ld = np.empty(6, dtype=np.complex128)
    F = np.empty(6, dtype=np.complex128)
    KL = np.empty((6, 6), dtype=np.complex128)
    M = np.empty((6, 6), dtype=np.complex128)
    r = np.empty(6, dtype=np.complex128)
    acc = np.empty(6, dtype=np.complex128)
    for j in range(13):
        X[j] = x[j] + 1j * H_CS
        _rhs_core(X, U, b, p, prm, mode, D, R, Ld, F, KL, M, r, acc)
        X[j] = x[j]
        for i in range(19):
            J[i, j] = D[i].imag / H_CS
    # current columns: the real Ĩ (its Cholesky factor) and K^L at x
    Rr = np.empty((3, 3))
    _rot_from_quat(x[3:7], Rr)
    Kr = np.empty((6, 6))
    Mr = np.empty((6, 6))
    _accel(x[0:3], Rr, x[7:13], np.zeros(6), b, p, prm, np.empty(6), np.empty(6), Kr, Mr,
           np.empty(6))  # fmt: skip
    Kt, La, Ra = prm[KT], prm[LA], prm[RA]
    col = np.empty(6)
    for j in range(6):
        for i in range(6):
            col[i] = Kt * Kr[j, i] if mode == 0 else 0.0
        chol_substitute6(Mr, col)
        for i in range(7):
            J[i, 13 + j] = 0.0
        for i in range(6):
            J[7 + i, 13 + j] = col[i]
            J[13 + i, 13 + j] = -Ra / La if (i == j and mode == 0) else 0.0
    return OK


@_jit
def energy_rate_jacobian(x, u, b, p, prm, mode, J):
    """∂(P_in, P_diss)/∂x (2, 19) into rows 19, 20 of J (21, ≥ 19), the energy rates of
    :func:`rhs_aug`, by the complex step (exact). The simplified Newton of an implicit step
    needs them: with zero rows the energy states lag one iteration behind the motion."""
    X = x[:19].astype(np.complex128)
    U = u.astype(np.complex128)
    D = np.empty(21, dtype=np.complex128)
    R = np.empty((3, 3), dtype=np.complex128)
    Ld, th2, Lw = U.copy(), U.copy(), U.copy()  # (6,) complex work
    for j in range(19):
        X[j] = x[j] + 1j * H_CS
        _rot_from_quat(X[3:7], R)
        _leg_rates(X, R, b, p, Ld, th2)
        _energy_rates(X, U, b, p, prm, mode, Ld, D, R, Lw, th2)
        X[j] = x[j]
        J[19, j] = D[19].imag / H_CS
        J[20, j] = D[20].imag / H_CS


@_jit
def jacobian_entry(x, u, data, mode, J, ws):
    """Python entry of :func:`jacobian` (packed data, shape-checked)."""
    if x.shape[0] != 19 or u.shape[0] != 6 or J.shape[0] != 19 or J.shape[1] != 19:
        return BAD_SHAPE
    st = _checked_entry(x, u, ws)
    if st != OK:
        return st
    b, p, prm = _unpack(data)
    return jacobian(x, u, b, p, prm, mode, J, ws)
