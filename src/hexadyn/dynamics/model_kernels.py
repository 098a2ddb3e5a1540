"""numba kernels of the papers' model (imported only when numba is installed).

The formulas are those of :mod:`hexadyn.dynamics` (spec yildiz-model.md §2.1, §4.1), written
leg by leg in scalar loops and using the structure the issue names:

* K^θ_i = (1/L_i) [s_i]× J_i with J_i = [−[q_i]×, E₃] (3 × 6), so that, with s_i a unit
  vector, K^θ_iᵀ K^θ_i = (J_iᵀ J_i − K^L_iᵀ K^L_i) / L_i² and

      Ĩ = Σ_i [(m_u − I_b/L_i²) K^L_iᵀ K^L_i + (I_b/L_i²) J_iᵀ J_i] + blockdiag(R I_P Rᵀ, m_p E₃)

  ([Y12] eq. 17 without forming the 30 × 30 product; J_iᵀ J_i = [[|q|²E − q qᵀ, [q]×],
  [−[q]×, E]]);
* K^θ_iᵀ y = (1/L_i) [q_i × w; w], w = y × s_i (no K^θ matrix is formed);
* G·v = Σ_i m_u K^L_iᵀ (K̇^L_i v) + I_b K^θ_iᵀ (K̇^θ_i v) + [ω × (I_P,world ω); 0] with
  K̇^L_i v = (|Ṡ_i|² − L̇_i²)/L_i + s_i·(ω × (ω × q_i)) and
  K̇^θ_i v = (s_i × (ω × (ω × q_i)) − 2 L̇_i θ̇_i)/L_i (the numpy twin's formulas);
* the 6 × 6 solve by Cholesky.

Every kernel that the Jacobian uses is generic over float64 / complex128 and uses only
complex-analytic operations (no abs, no conjugation), so the complex step
f'(x) = Im f(x + i h)/h (h = 1e-30) gives the exact 19 × 19 Jacobian, as in
:func:`hexadyn.dynamics.linearize.jacobian`.

Parameter vector ``prm`` (float64, :data:`N_PRM`)::

    [m_p, m_u, I_b, m_g, c_g, R_L, R_theta, La, Ra, Kt, g, I_P (9, row-major)]

Status codes returned by the kernels (the Python wrappers turn them into hexadyn errors):
0 ok, 1 non-finite state, 2 non-finite input, 3 zero quaternion, 4 K^L singular,
5 Ĩ not positive definite, 6 zero leg length.
"""

from __future__ import annotations

import math

import numpy as np

from hexadyn._jit import ijit as _ijit
from hexadyn._jit import jit as _jit
from hexadyn._jit import pjit as _pjit
from hexadyn._jit import prange
from hexadyn.linalg_kernels import chol_solve6 as _chol_solve

N_PRM = 20
H_CS = 1e-30
SINGULAR_HADAMARD = 1e-12

OK, BAD_STATE, BAD_INPUT, ZERO_QUAT, SINGULAR_KL, NOT_PD, ZERO_LEG = range(7)


@_ijit
def _rot_from_quat(q, R):
    """R (3, 3) from a scalar-first quaternion using q/|q| (2/(q·q), analytic)."""
    w, x, y, z = q[0], q[1], q[2], q[3]
    s = 2.0 / (w * w + x * x + y * y + z * z)
    R[0, 0] = 1 - s * (y * y + z * z)
    R[0, 1] = s * (x * y - w * z)
    R[0, 2] = s * (x * z + w * y)
    R[1, 0] = s * (x * y + w * z)
    R[1, 1] = 1 - s * (x * x + z * z)
    R[1, 2] = s * (y * z - w * x)
    R[2, 0] = s * (x * z - w * y)
    R[2, 1] = s * (y * z + w * x)
    R[2, 2] = 1 - s * (x * x + y * y)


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
def _accel(t, R, v, F, b, p, prm, acc, Ld, KL, M, rhs):
    """v̇ (6,) into ``acc`` and L̇ (6,) into ``Ld`` for motor forces F (6,) at (t, R, v).

    Ĩ v̇ = K^Lᵀ F − R_L K^LᵀL̇ − R_θ ΣK^θᵀθ̇ + Q_grav − G_full v (spec §4.1). ``KL`` (6, 6),
    ``M`` (6, 6) and ``rhs`` (6,) are scratch (KL holds K^L on return). Returns a status.
    """
    m_p, m_u, I_b, m_g, c_g = prm[0], prm[1], prm[2], prm[3], prm[4]
    R_L, R_th, g = prm[5], prm[6], prm[10]
    wx, wy, wz = v[0], v[1], v[2]
    w2 = wx * wx + wy * wy + wz * wz
    for r in range(6):
        rhs[r] = 0.0
        for c in range(6):
            M[r, c] = 0.0
    wg = c_g * m_g * g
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
        sx, sy, sz = Sx / L, Sy / L, Sz / L
        # K^L_i = [q × s, s]
        k0 = qy * sz - qz * sy
        k1 = qz * sx - qx * sz
        k2 = qx * sy - qy * sx
        KL[i, 0], KL[i, 1], KL[i, 2] = k0, k1, k2
        KL[i, 3], KL[i, 4], KL[i, 5] = sx, sy, sz
        # Ĩ legs: c1 K^LᵀK^L + c2 JᵀJ
        c2 = I_b / L2
        c1 = m_u - c2
        for r in range(6):
            kr = KL[i, r] * c1
            for c in range(r, 6):
                M[r, c] += kr * KL[i, c]
        q2 = qx * qx + qy * qy + qz * qz
        M[0, 0] += c2 * (q2 - qx * qx)
        M[0, 1] -= c2 * qx * qy
        M[0, 2] -= c2 * qx * qz
        M[1, 1] += c2 * (q2 - qy * qy)
        M[1, 2] -= c2 * qy * qz
        M[2, 2] += c2 * (q2 - qz * qz)
        # top-right block [q]×
        M[0, 4] -= c2 * qz
        M[0, 5] += c2 * qy
        M[1, 3] += c2 * qz
        M[1, 5] -= c2 * qx
        M[2, 3] -= c2 * qy
        M[2, 4] += c2 * qx
        M[3, 3] += c2
        M[4, 4] += c2
        M[5, 5] += c2
        # velocities: Ṡ = ω × q + ṫ, L̇ = s·Ṡ, θ̇ = s × Ṡ / L
        Vx = wy * qz - wz * qy + v[3]
        Vy = wz * qx - wx * qz + v[4]
        Vz = wx * qy - wy * qx + v[5]
        ld = sx * Vx + sy * Vy + sz * Vz
        Ld[i] = ld
        thx = (sy * Vz - sz * Vy) / L
        thy = (sz * Vx - sx * Vz) / L
        thz = (sx * Vy - sy * Vx) / L
        # centripetal ω × (ω × q) = ω (ω·q) − q |ω|²
        wq = wx * qx + wy * qy + wz * qz
        cx = wx * wq - qx * w2
        cy = wy * wq - qy * w2
        cz = wz * wq - qz * w2
        aL = (Vx * Vx + Vy * Vy + Vz * Vz - ld * ld) / L + (sx * cx + sy * cy + sz * cz)
        # axial generalised force on K^L_i: motor, friction, bias, gravity share
        fL = F[i] - R_L * ld - m_u * aL
        for r in range(6):
            rhs[r] += KL[i, r] * fL
        # transverse: y = I_b K̇^θ v + R_θ θ̇; rhs −= K^θᵀ y = (1/L)[q × w; w], w = y × s
        ax = (sy * cz - sz * cy - 2.0 * ld * thx) / L
        ay = (sz * cx - sx * cz - 2.0 * ld * thy) / L
        az = (sx * cy - sy * cx - 2.0 * ld * thz) / L
        yx = I_b * ax + R_th * thx
        yy = I_b * ay + R_th * thy
        yz = I_b * az + R_th * thz
        ux = (yy * sz - yz * sy) / L
        uy = (yz * sx - yx * sz) / L
        uz = (yx * sy - yy * sx) / L
        rhs[0] -= qy * uz - qz * uy
        rhs[1] -= qz * ux - qx * uz
        rhs[2] -= qx * uy - qy * ux
        rhs[3] -= ux
        rhs[4] -= uy
        rhs[5] -= uz
        # leg gravity −c_g m_g g [q × e_z; e_z]
        rhs[0] -= wg * qy
        rhs[1] += wg * qx
        rhs[5] -= wg
    # platform: R I_P Rᵀ, m_p E, gyroscopic ω × (I_w ω), weight
    for r in range(3):
        for c in range(r, 3):
            a = 0.0
            for k in range(3):
                rk = 0.0
                for j in range(3):
                    rk += R[r, j] * prm[11 + 3 * j + k]
                a += rk * R[c, k]
            M[r, c] += a
    for r in range(3, 6):
        M[r, r] += m_p
    hx = M[0, 0] * 0.0
    hy = hx
    hz = hx
    # I_w ω from the upper triangle of the platform block (recomputed: M also holds legs)
    for r in range(3):
        a = 0.0
        for k in range(3):
            rk = 0.0
            for j in range(3):
                rk += R[r, j] * prm[11 + 3 * j + k]
            ak = 0.0
            for j in range(3):
                ak += R[j, k] * v[j]
            a += rk * ak
        if r == 0:
            hx = a
        elif r == 1:
            hy = a
        else:
            hz = a
    rhs[0] -= wy * hz - wz * hy
    rhs[1] -= wz * hx - wx * hz
    rhs[2] -= wx * hy - wy * hx
    rhs[5] -= m_p * g
    for r in range(6):
        for c in range(r):
            M[r, c] = M[c, r]
    if not _chol_solve(M, rhs, acc):
        return NOT_PD
    return OK


@_ijit
def _rhs_core(x, u, b, p, prm, mode, dx, R, Ld, F, KL, M, rhs, acc):
    """dx/dt (19,) into ``dx`` (generic dtype); mode 0 voltages, 1 leg forces (di/dt = 0)."""
    w, qx_, qy_, qz_ = x[3], x[4], x[5], x[6]
    _rot_from_quat(x[3:7], R)
    Kt, La, Ra = prm[9], prm[7], prm[8]
    for k in range(6):
        F[k] = u[k] if mode == 1 else Kt * x[13 + k]
    st = _accel(x[0:3], R, x[7:13], F, b, p, prm, acc, Ld, KL, M, rhs)
    if st != OK:
        return st
    ox, oy, oz = x[7], x[8], x[9]
    dx[0] = x[10]
    dx[1] = x[11]
    dx[2] = x[12]
    dx[3] = -0.5 * (ox * qx_ + oy * qy_ + oz * qz_)
    dx[4] = 0.5 * (w * ox + (oy * qz_ - oz * qy_))
    dx[5] = 0.5 * (w * oy + (oz * qx_ - ox * qz_))
    dx[6] = 0.5 * (w * oz + (ox * qy_ - oy * qx_))
    for k in range(6):
        dx[7 + k] = acc[k]
    if mode == 1:
        for k in range(6):
            dx[13 + k] = 0.0
    else:
        for k in range(6):
            dx[13 + k] = (u[k] - Ra * x[13 + k] - Kt * Ld[k]) / La
    return OK


@_ijit
def _check_inputs(x, u):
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


#: size of the real info vector ``ws`` of :func:`rhs` (ws[0] returns the info value)
N_WS = 2
#: size of the packed data vector of the Python entry points: b (18), p (18), prm (20)
N_DATA = 56
BAD_SHAPE = 7


@_jit
def rhs(x, u, b, p, prm, mode, dx, ws):
    """Checked real rhs: status; ``ws[0]`` the bad index or the Hadamard ratio."""
    st, k = _check_inputs(x, u)
    if st != OK:
        ws[0] = k
        return st
    # fresh scratch: cheaper than views into ws (LLVM then knows nothing aliases dx)
    R = np.empty((3, 3))
    KL = np.empty((6, 6))
    M = np.empty((6, 6))
    st = _rhs_core(
        x, u, b, p, prm, mode, dx, R, np.empty(6), np.empty(6), KL, M, np.empty(6), np.empty(6)
    )
    if st != OK:
        return st
    h = _hadamard(KL)
    ws[0] = h
    if not h >= SINGULAR_HADAMARD:
        return SINGULAR_KL
    return OK


@_ijit
def _unpack(data):
    return data[0:18].reshape((6, 3)), data[18:36].reshape((6, 3)), data[36:56]


@_jit
def rhs_entry(x, u, data, mode, dx, ws):
    """Python entry of :func:`rhs` with packed data (fewer arguments, shape-checked)."""
    if x.shape[0] != 19 or u.shape[0] != 6:
        return BAD_SHAPE
    b, p, prm = _unpack(data)
    return rhs(x, u, b, p, prm, mode, dx, ws)


@_jit
def rhs_aug(x, u, b, p, prm, mode, dx, ws):
    """rhs plus the two energy rates: dx (21,) = [dx/dt (19), P_in, P_diss] (W).

    Voltage mode: P_in = Σ V i, P_diss = Ra Σ i² + R_L Σ L̇² + R_θ Σ |θ̇|²; force mode:
    P_in = Σ F L̇, P_diss = the friction power (as :func:`hexadyn.simulation.driver` books them).
    """
    st = rhs(x, u, b, p, prm, mode, dx, ws)
    if st != OK:
        return st
    fr = _friction_power(x, b, p, prm)
    if mode == 1:
        R = np.empty((3, 3))
        _rot_from_quat(x[3:7], R)
        pin = 0.0
        for i in range(6):
            pin += u[i] * _leg_rate(x, R, b, p, i)
        dx[19] = pin
        dx[20] = fr
    else:
        pin = 0.0
        res = 0.0
        for k in range(6):
            pin += u[k] * x[13 + k]
            res += x[13 + k] * x[13 + k]
        dx[19] = pin
        dx[20] = prm[8] * res + fr
    return OK


@_ijit
def _leg_rate(x, R, b, p, i):
    qx = R[0, 0] * p[i, 0] + R[0, 1] * p[i, 1] + R[0, 2] * p[i, 2]
    qy = R[1, 0] * p[i, 0] + R[1, 1] * p[i, 1] + R[1, 2] * p[i, 2]
    qz = R[2, 0] * p[i, 0] + R[2, 1] * p[i, 1] + R[2, 2] * p[i, 2]
    Sx = qx + x[0] - b[i, 0]
    Sy = qy + x[1] - b[i, 1]
    Sz = qz + x[2] - b[i, 2]
    L = math.sqrt(Sx * Sx + Sy * Sy + Sz * Sz)
    Vx = x[8] * qz - x[9] * qy + x[10]
    Vy = x[9] * qx - x[7] * qz + x[11]
    Vz = x[7] * qy - x[8] * qx + x[12]
    return (Sx * Vx + Sy * Vy + Sz * Vz) / L


@_ijit
def _friction_power(x, b, p, prm):
    """R_L Σ L̇² + R_θ Σ |θ̇|² (W) at a real state."""
    R = np.empty((3, 3))
    _rot_from_quat(x[3:7], R)
    out = 0.0
    for i in range(6):
        qx = R[0, 0] * p[i, 0] + R[0, 1] * p[i, 1] + R[0, 2] * p[i, 2]
        qy = R[1, 0] * p[i, 0] + R[1, 1] * p[i, 1] + R[1, 2] * p[i, 2]
        qz = R[2, 0] * p[i, 0] + R[2, 1] * p[i, 1] + R[2, 2] * p[i, 2]
        Sx = qx + x[0] - b[i, 0]
        Sy = qy + x[1] - b[i, 1]
        Sz = qz + x[2] - b[i, 2]
        L = math.sqrt(Sx * Sx + Sy * Sy + Sz * Sz)
        sx, sy, sz = Sx / L, Sy / L, Sz / L
        Vx = x[8] * qz - x[9] * qy + x[10]
        Vy = x[9] * qx - x[7] * qz + x[11]
        Vz = x[7] * qy - x[8] * qx + x[12]
        ld = sx * Vx + sy * Vy + sz * Vz
        thx = (sy * Vz - sz * Vy) / L
        thy = (sz * Vx - sx * Vz) / L
        thz = (sx * Vy - sy * Vx) / L
        out += prm[5] * ld * ld + prm[6] * (thx * thx + thy * thy + thz * thz)
    return out


@_jit
def energy(x, b, p, prm, out):
    """[kinetic, potential, magnetic] (J) into out (3,) at a real state (spec §4.1):
    ½ωᵀ(R I_P Rᵀ)ω + ½m_p|ṫ|² + Σ(½m_u L̇² + ½I_b|θ̇|²), m_p g t_z + Σ m_g g (b_iz + c_g S_iz),
    ½La Σi²."""
    R = np.empty((3, 3))
    _rot_from_quat(x[3:7], R)
    m_p, m_u, I_b, m_g, c_g, g = prm[0], prm[1], prm[2], prm[3], prm[4], prm[10]
    # platform: ωᵀ R I_P Rᵀ ω = (Rᵀω)ᵀ I_P (Rᵀω)
    wb = np.empty(3)
    for k in range(3):
        wb[k] = R[0, k] * x[7] + R[1, k] * x[8] + R[2, k] * x[9]
    T = 0.0
    for r in range(3):
        for c in range(3):
            T += wb[r] * prm[11 + 3 * r + c] * wb[c]
    T = 0.5 * T + 0.5 * m_p * (x[10] * x[10] + x[11] * x[11] + x[12] * x[12])
    U = m_p * g * x[2]
    for i in range(6):
        qx = R[0, 0] * p[i, 0] + R[0, 1] * p[i, 1] + R[0, 2] * p[i, 2]
        qy = R[1, 0] * p[i, 0] + R[1, 1] * p[i, 1] + R[1, 2] * p[i, 2]
        qz = R[2, 0] * p[i, 0] + R[2, 1] * p[i, 1] + R[2, 2] * p[i, 2]
        Sx = qx + x[0] - b[i, 0]
        Sy = qy + x[1] - b[i, 1]
        Sz = qz + x[2] - b[i, 2]
        L = math.sqrt(Sx * Sx + Sy * Sy + Sz * Sz)
        sx, sy, sz = Sx / L, Sy / L, Sz / L
        Vx = x[8] * qz - x[9] * qy + x[10]
        Vy = x[9] * qx - x[7] * qz + x[11]
        Vz = x[7] * qy - x[8] * qx + x[12]
        ld = sx * Vx + sy * Vy + sz * Vz
        thx = (sy * Vz - sz * Vy) / L
        thy = (sz * Vx - sx * Vz) / L
        thz = (sx * Vy - sy * Vx) / L
        T += 0.5 * m_u * ld * ld + 0.5 * I_b * (thx * thx + thy * thy + thz * thz)
        U += m_g * g * (b[i, 2] + c_g * Sz)
    mag = 0.0
    for k in range(6):
        mag += x[13 + k] * x[13 + k]
    out[0] = T
    out[1] = U
    out[2] = 0.5 * prm[7] * mag


@_jit
def jacobian_entry(x, u, data, mode, J, ws):
    """Python entry of :func:`jacobian` (packed data, shape-checked)."""
    if x.shape[0] != 19 or u.shape[0] != 6:
        return BAD_SHAPE
    b, p, prm = _unpack(data)
    return jacobian(x, u, b, p, prm, mode, J, ws)


@_jit
def rhs_aug_entry(x, u, data, mode, dx, ws):
    """Python entry of :func:`rhs_aug` (packed data, shape-checked)."""
    if x.shape[0] != 19 or u.shape[0] != 6:
        return BAD_SHAPE
    b, p, prm = _unpack(data)
    return rhs_aug(x, u, b, p, prm, mode, dx, ws)


@_jit
def power(x, u, b, p, prm, out):
    """[input Σ V i, resistive Ra Σ i², friction] (W) into out (3,) (voltage mode)."""
    pin = 0.0
    res = 0.0
    for k in range(6):
        pin += u[k] * x[13 + k]
        res += x[13 + k] * x[13 + k]
    out[0] = pin
    out[1] = prm[8] * res
    out[2] = _friction_power(x, b, p, prm)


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
    # current columns: the real Ĩ and K^L at x
    Rr = np.empty((3, 3))
    _rot_from_quat(x[3:7], Rr)
    Kr = np.empty((6, 6))
    Mr = np.empty((6, 6))
    rr = np.empty(6)
    Ldr = np.empty(6)
    acc_r = np.empty(6)
    zero = np.zeros(6)
    _accel(x[0:3], Rr, x[7:13], zero, b, p, prm, acc_r, Ldr, Kr, Mr, rr)
    # Mr now holds the Cholesky factor (lower triangle); solve for Kt K^Lᵀ columns
    Kt, La, Ra = prm[9], prm[7], prm[8]
    col = np.empty(6)
    for j in range(6):
        for i in range(6):
            col[i] = Kt * Kr[j, i] if mode == 0 else 0.0
        for i in range(6):
            a = col[i]
            for k in range(i):
                a -= Mr[i, k] * col[k]
            col[i] = a / Mr[i, i]
        for i in range(5, -1, -1):
            a = col[i]
            for k in range(i + 1, 6):
                a -= Mr[k, i] * col[k]
            col[i] = a / Mr[i, i]
        for i in range(7):
            J[i, 13 + j] = 0.0
        for i in range(6):
            J[7 + i, 13 + j] = col[i]
            J[13 + i, 13 + j] = -Ra / La if (i == j and mode == 0) else 0.0
    return OK


@_jit
def forward_dynamics(t, R, v, F, b, p, prm, out, info):
    """[ω̇, ẗ] (6,) into out under motor forces F (6,), N (checked)."""
    Ld = np.empty(6)
    KL = np.empty((6, 6))
    M = np.empty((6, 6))
    r = np.empty(6)
    st = _accel(t, R, v, F, b, p, prm, out, Ld, KL, M, r)
    if st != OK:
        return st
    h = _hadamard(KL)
    info[0] = h
    if not h >= SINGULAR_HADAMARD:
        return SINGULAR_KL
    return OK


@_pjit
def rhs_batch(X, U, b, p, prm, mode, DX, status, info):
    """rhs over a leading axis (N, 19), (N, 6) → DX (N, 19); per-row status and info."""
    n = X.shape[0]
    nchunk = min(n, 64)
    for c in prange(nchunk):
        # scratch once per chunk (the single-state rhs allocates per call)
        R = np.empty((3, 3))
        KL = np.empty((6, 6))
        M = np.empty((6, 6))
        Ld = np.empty(6)
        F = np.empty(6)
        r = np.empty(6)
        acc = np.empty(6)
        for k in range(c * n // nchunk, (c + 1) * n // nchunk):
            st, j = _check_inputs(X[k], U[k])
            if st != OK:
                status[k] = st
                info[k] = j
                continue
            st = _rhs_core(X[k], U[k], b, p, prm, mode, DX[k], R, Ld, F, KL, M, r, acc)
            if st != OK:
                status[k] = st
                info[k] = 0.0
                continue
            h = _hadamard(KL)
            info[k] = h
            status[k] = OK if h >= SINGULAR_HADAMARD else SINGULAR_KL


@_jit  # serial: far above its target on one core, and a faster cold compile
def inverse_kinematics_batch(T, Rs, b, p, L, KL):
    """Leg lengths L (N, 6) and K^L (N, 6, 6) of N poses (T (N, 3), Rs (N, 3, 3))."""
    n = T.shape[0]
    for k in prange(n):
        R = Rs[k]
        for i in range(6):
            qx = R[0, 0] * p[i, 0] + R[0, 1] * p[i, 1] + R[0, 2] * p[i, 2]
            qy = R[1, 0] * p[i, 0] + R[1, 1] * p[i, 1] + R[1, 2] * p[i, 2]
            qz = R[2, 0] * p[i, 0] + R[2, 1] * p[i, 1] + R[2, 2] * p[i, 2]
            Sx = qx + T[k, 0] - b[i, 0]
            Sy = qy + T[k, 1] - b[i, 1]
            Sz = qz + T[k, 2] - b[i, 2]
            Li = math.sqrt(Sx * Sx + Sy * Sy + Sz * Sz)
            L[k, i] = Li
            sx, sy, sz = Sx / Li, Sy / Li, Sz / Li
            KL[k, i, 0] = qy * sz - qz * sy
            KL[k, i, 1] = qz * sx - qx * sz
            KL[k, i, 2] = qx * sy - qy * sx
            KL[k, i, 3] = sx
            KL[k, i, 4] = sy
            KL[k, i, 5] = sz


@_jit  # serial: far above its target on one core, and a faster cold compile
def phi_batch(T, Rs, b, p, prm, PHI, status):
    """The papers' Φ (N, 12, 12) at rest over [ω, ṫ, i] (spec §5) for N poses:
    A = −Ĩ⁻¹(R_L K^LᵀK^L + R_θ ΣK^θᵀK^θ), B = Kt Ĩ⁻¹K^Lᵀ, C = −(Kt/La)K^L, D = −(Ra/La)E."""
    n = T.shape[0]
    R_L, R_th, La, Ra, Kt, I_b = prm[5], prm[6], prm[7], prm[8], prm[9], prm[2]
    for k in prange(n):
        Ld = np.empty(6)
        KL = np.empty((6, 6))
        M = np.empty((6, 6))
        r = np.empty(6)
        acc = np.empty(6)
        v0 = np.zeros(6)
        F0 = np.zeros(6)
        status[k] = _accel(T[k], Rs[k], v0, F0, b, p, prm, acc, Ld, KL, M, r)
        if status[k] != OK:
            continue
        # friction matrix Fr = R_L K^LᵀK^L + R_θ Σ (JᵀJ − K^LᵀK^L)/L² (M holds chol(Ĩ))
        Fr = np.zeros((6, 6))
        R = Rs[k]
        for i in range(6):
            qx = R[0, 0] * p[i, 0] + R[0, 1] * p[i, 1] + R[0, 2] * p[i, 2]
            qy = R[1, 0] * p[i, 0] + R[1, 1] * p[i, 1] + R[1, 2] * p[i, 2]
            qz = R[2, 0] * p[i, 0] + R[2, 1] * p[i, 1] + R[2, 2] * p[i, 2]
            Sx = qx + T[k, 0] - b[i, 0]
            Sy = qy + T[k, 1] - b[i, 1]
            Sz = qz + T[k, 2] - b[i, 2]
            L2 = Sx * Sx + Sy * Sy + Sz * Sz
            c2 = R_th / L2
            c1 = R_L - c2
            for a in range(6):
                for c in range(6):
                    Fr[a, c] += c1 * KL[i, a] * KL[i, c]
            if R_th != 0.0:
                q2 = qx * qx + qy * qy + qz * qz
                Fr[0, 0] += c2 * (q2 - qx * qx)
                Fr[0, 1] -= c2 * qx * qy
                Fr[0, 2] -= c2 * qx * qz
                Fr[1, 1] += c2 * (q2 - qy * qy)
                Fr[1, 2] -= c2 * qy * qz
                Fr[2, 2] += c2 * (q2 - qz * qz)
                Fr[1, 0] -= c2 * qx * qy
                Fr[2, 0] -= c2 * qx * qz
                Fr[2, 1] -= c2 * qy * qz
                Fr[0, 4] -= c2 * qz
                Fr[0, 5] += c2 * qy
                Fr[1, 3] += c2 * qz
                Fr[1, 5] -= c2 * qx
                Fr[2, 3] -= c2 * qy
                Fr[2, 4] += c2 * qx
                Fr[4, 0] -= c2 * qz
                Fr[5, 0] += c2 * qy
                Fr[3, 1] += c2 * qz
                Fr[5, 1] -= c2 * qx
                Fr[3, 2] -= c2 * qy
                Fr[4, 2] += c2 * qx
                Fr[3, 3] += c2
                Fr[4, 4] += c2
                Fr[5, 5] += c2
        P = PHI[k]
        col = np.empty(6)
        for j in range(12):
            for i in range(6):
                col[i] = Fr[i, j] if j < 6 else KL[j - 6, i]
            for i in range(6):
                a = col[i]
                for m in range(i):
                    a -= M[i, m] * col[m]
                col[i] = a / M[i, i]
            for i in range(5, -1, -1):
                a = col[i]
                for m in range(i + 1, 6):
                    a -= M[m, i] * col[m]
                col[i] = a / M[i, i]
            for i in range(6):
                P[i, j] = -col[i] if j < 6 else Kt * col[i]
        for i in range(6):
            for j in range(6):
                P[6 + i, j] = -(Kt / La) * KL[i, j]
                P[6 + i, 6 + j] = -(Ra / La) if i == j else 0.0
    _ = I_b

