"""numba kernels of the two-body leg (imported only when numba is installed).

The formulas are those of :mod:`hexadyn.dynamics.two_body` (the numpy path, the reference:
tests/test_two_body_fast.py holds the two together to ≤ 1e-13), written leg by leg in scalar
loops for one real state:

* M_a = m_p u uᵀ + φ P + I_ax r rᵀ, φ = J/L², r = k (e₁ × u)/L, k = c/(1 − c²), c = u·e₁;
  Ĩ_legs = Σ Aᵀ M_a A, A = [−[q]×, I₃];
* f = M_a ω×(ω×q) + C_a ȧ (the Christoffel term in closed form), bias = Σ [q × f; f];
* ∇_a V = g [(m_p + w) e_z − w u_z u], w = (m_c d_c − m_p d_p)/L; Q_grav = −Σ [q × ∇V; ∇V].

Leg parameter table ``lp`` (6, 8) per leg: [m_p, d_p, m_c d_c² + I⊥,c + I⊥,p, I_ax,
m_c d_c − m_p d_p, e₁ (3)] (I_ax = 0 when the spin is off).

Platform parameter vector ``prm`` (13,): [m_p, R_L, R_theta, g, I_P (9, row-major)].

Status codes: 0 ok, 1 spin singular (the leg index + 1 goes to ``info[1]``), 2 zero leg,
3 K^L singular (Hadamard ratio in ``info[0]``), 4 Ĩ not positive definite.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from hexadyn.linalg_kernels import chol_solve6

OK, SPIN_SINGULAR_ST, ZERO_LEG, SINGULAR_KL, NOT_PD = range(5)

_jit = nb.njit(cache=True, fastmath=False, nogil=True)


@_jit
def _leg_terms(q, S, Sd, w, lp, spin_tol, M, h, Qg, KL, Ld, thd, info, with_twist):
    """Accumulate the six legs' Ĩ (M), bias (h) and unit-g gravity (Qg); K^L, L̇, θ̇ out."""
    for i in range(6):
        mp, dp, J0, Iax, wg = lp[i, 0], lp[i, 1], lp[i, 2], lp[i, 3], lp[i, 4]
        e1x, e1y, e1z = lp[i, 5], lp[i, 6], lp[i, 7]
        qx, qy, qz = q[i, 0], q[i, 1], q[i, 2]
        L2 = S[i, 0] * S[i, 0] + S[i, 1] * S[i, 1] + S[i, 2] * S[i, 2]
        if L2 == 0.0:
            return ZERO_LEG
        L = np.sqrt(L2)
        ux, uy, uz = S[i, 0] / L, S[i, 1] / L, S[i, 2] / L
        KL[i, 0] = qy * uz - qz * uy
        KL[i, 1] = qz * ux - qx * uz
        KL[i, 2] = qx * uy - qy * ux
        KL[i, 3], KL[i, 4], KL[i, 5] = ux, uy, uz
        dLp = L - dp
        J = J0 + mp * dLp * dLp
        phi = J / L2
        phip = 2.0 * mp * dLp / L2 - 2.0 * J / (L2 * L)
        # r = k (e₁ × u) / L
        c = ux * e1x + uy * e1y + uz * e1z
        den = 1.0 - c * c
        rx = ry = rz = 0.0
        k = 0.0
        exx = e1y * uz - e1z * uy
        exy = e1z * ux - e1x * uz
        exz = e1x * uy - e1y * ux
        if den < spin_tol:  # spin_tol < 0 where no leg has axial inertia (numpy path too)
            info[1] = i + 1
            return SPIN_SINGULAR_ST
        if Iax != 0.0:
            k = c / den
            rx, ry, rz = k * exx / L, k * exy / L, k * exz / L
        # M_a (symmetric 3×3)
        Ma = np.empty((3, 3))
        uu = (ux, uy, uz)
        rr = (rx, ry, rz)
        for a in range(3):
            for b in range(3):
                Ma[a, b] = (mp - phi) * uu[a] * uu[b] + Iax * rr[a] * rr[b]
            Ma[a, a] += phi
        # B = M_a A, A = [−[q]×, I]: B[:, 0:3] = −M_a [q]×  (col j of [q]× is q × e_j)
        B = np.empty((3, 6))
        for a in range(3):
            m0, m1, m2 = Ma[a, 0], Ma[a, 1], Ma[a, 2]
            # row a of M_a [q]×: [m1 qz − m2 qy, m2 qx − m0 qz, m0 qy − m1 qx]
            B[a, 0] = -(m1 * qz - m2 * qy)
            B[a, 1] = -(m2 * qx - m0 * qz)
            B[a, 2] = -(m0 * qy - m1 * qx)
            B[a, 3], B[a, 4], B[a, 5] = m0, m1, m2
        # M += Aᵀ B: rows 0:3 = [q]× B, rows 3:6 = B
        for j in range(6):
            b0, b1, b2 = B[0, j], B[1, j], B[2, j]
            M[0, j] += qy * b2 - qz * b1
            M[1, j] += qz * b0 - qx * b2
            M[2, j] += qx * b1 - qy * b0
            M[3, j] += b0
            M[4, j] += b1
            M[5, j] += b2
        # gravity (unit g): f = (m_p + w) e_z − w u_z u
        wgl = wg / L
        fx = -wgl * uz * ux
        fy = -wgl * uz * uy
        fz = mp + wgl - wgl * uz * uz
        Qg[0] -= qy * fz - qz * fy
        Qg[1] -= qz * fx - qx * fz
        Qg[2] -= qx * fy - qy * fx
        Qg[3] -= fx
        Qg[4] -= fy
        Qg[5] -= fz
        if not with_twist:
            continue
        wx, wy, wz = w[0], w[1], w[2]
        adx, ady, adz = Sd[i, 0], Sd[i, 1], Sd[i, 2]
        ld = ux * adx + uy * ady + uz * adz
        Ld[i] = ld
        udx, udy, udz = (adx - ld * ux) / L, (ady - ld * uy) / L, (adz - ld * uz) / L
        thd[i, 0] = uy * udz - uz * udy
        thd[i, 1] = uz * udx - ux * udz
        thd[i, 2] = ux * udy - uy * udx
        wq = wx * qx + wy * qy + wz * qz
        w2 = wx * wx + wy * wy + wz * wz
        alx, aly, alz = wx * wq - qx * w2, wy * wq - qy * w2, wz * wq - qz * w2
        ud2 = udx * udx + udy * udy + udz * udz
        ua = ux * alx + uy * aly + uz * alz
        cu = mp * ua + (mp - phi) * L * ud2 - 0.5 * phip * L2 * ud2
        cd = phip * L * ld
        fx = cu * ux + phi * (alx - ua * ux) + cd * udx
        fy = cu * uy + phi * (aly - ua * uy) + cd * udy
        fz = cu * uz + phi * (alz - ua * uz) + cd * udz
        if Iax != 0.0:
            kp = (1.0 + c * c) / (den * den)
            wsp = (exx * adx + exy * ady + exz * adz) / L
            sig = k * wsp
            cdot = udx * e1x + udy * e1y + udz * e1z
            # ṙ = (k' ċ ex + k e₁ × u̇)/L − r L̇/L
            e1ux = e1y * udz - e1z * udy
            e1uy = e1z * udx - e1x * udz
            e1uz = e1x * udy - e1y * udx
            rdx = (kp * cdot * exx + k * e1ux) / L - rx * ld / L
            rdy = (kp * cdot * exy + k * e1uy) / L - ry * ld / L
            rdz = (kp * cdot * exz + k * e1uz) / L - rz * ld / L
            # Jrᵀ ȧ = (k' w P e₁ + (k/L) P(ȧ × e₁) − k w u) / L
            ue1 = c
            pex, pey, pez = e1x - ue1 * ux, e1y - ue1 * uy, e1z - ue1 * uz
            axx = ady * e1z - adz * e1y
            axy = adz * e1x - adx * e1z
            axz = adx * e1y - ady * e1x
            uax = ux * axx + uy * axy + uz * axz
            pax, pay, paz = axx - uax * ux, axy - uax * uy, axz - uax * uz
            jx = (kp * wsp * pex + k / L * pax - k * wsp * ux) / L
            jy = (kp * wsp * pey + k / L * pay - k * wsp * uy) / L
            jz = (kp * wsp * pez + k / L * paz - k * wsp * uz) / L
            ra = rx * alx + ry * aly + rz * alz
            rda = rdx * adx + rdy * ady + rdz * adz
            fx += Iax * (ra * rx + sig * rdx + rda * rx - sig * jx)
            fy += Iax * (ra * ry + sig * rdy + rda * ry - sig * jy)
            fz += Iax * (ra * rz + sig * rdz + rda * rz - sig * jz)
        h[0] += qy * fz - qz * fy
        h[1] += qz * fx - qx * fz
        h[2] += qx * fy - qy * fx
        h[3] += fx
        h[4] += fy
        h[5] += fz
    return OK


@_jit
def leg_terms(q, S, Sd, w, lp, spin_tol, with_twist, M, h, Qg, info):
    """The legs' Ĩ (6, 6), bias (6,) and unit-g gravity (6,) at one state (numpy-facing)."""
    for r in range(6):
        h[r] = 0.0
        Qg[r] = 0.0
        for c in range(6):
            M[r, c] = 0.0
    KL = np.empty((6, 6))
    Ld = np.empty(6)
    thd = np.empty((6, 3))
    return _leg_terms(q, S, Sd, w, lp, spin_tol, M, h, Qg, KL, Ld, thd, info, with_twist)


@_jit
def _det6(A):
    """det of a 6 × 6 matrix by LU with partial pivoting (A copied)."""
    U = A.copy()
    d = 1.0
    for k in range(6):
        p = k
        for r in range(k + 1, 6):
            if abs(U[r, k]) > abs(U[p, k]):
                p = r
        if U[p, k] == 0.0:
            return 0.0
        if p != k:
            for c in range(6):
                U[k, c], U[p, c] = U[p, c], U[k, c]
            d = -d
        d *= U[k, k]
        for r in range(k + 1, 6):
            f = U[r, k] / U[k, k]
            for c in range(k, 6):
                U[r, c] -= f * U[k, c]
    return d


@_jit
def forward_dynamics(t, R, v, F, b, p, prm, lp, spin_tol, had_tol, out, info):
    """[ω̇, ẗ] (6,) into ``out`` for motor forces F (6,), N, at (t, R, v): the whole
    BondGraphModel.forward_dynamics with two-body legs (friction, gravity, Cholesky solve)."""
    m_p, R_L, R_th, g = prm[0], prm[1], prm[2], prm[3]
    q = np.empty((6, 3))
    S = np.empty((6, 3))
    Sd = np.empty((6, 3))
    for i in range(6):
        for a in range(3):
            q[i, a] = R[a, 0] * p[i, 0] + R[a, 1] * p[i, 1] + R[a, 2] * p[i, 2]
            S[i, a] = q[i, a] + t[a] - b[i, a]
        Sd[i, 0] = v[1] * q[i, 2] - v[2] * q[i, 1] + v[3]
        Sd[i, 1] = v[2] * q[i, 0] - v[0] * q[i, 2] + v[4]
        Sd[i, 2] = v[0] * q[i, 1] - v[1] * q[i, 0] + v[5]
    M = np.zeros((6, 6))
    h = np.zeros(6)
    Qg = np.zeros(6)
    KL = np.empty((6, 6))
    Ld = np.empty(6)
    thd = np.empty((6, 3))
    st = _leg_terms(q, S, Sd, v, lp, spin_tol, M, h, Qg, KL, Ld, thd, info, True)
    if st != OK:
        return st
    # K^L singularity (Hadamard ratio, as BondGraphModel)
    prod = 1.0
    for i in range(6):
        n2 = 0.0
        for c in range(6):
            n2 += KL[i, c] * KL[i, c]
        prod *= np.sqrt(n2)
    hr = abs(_det6(KL)) / prod
    info[0] = hr
    if not hr >= had_tol:
        return SINGULAR_KL
    rhs = np.empty(6)
    for r in range(6):
        rhs[r] = g * Qg[r] - h[r]
    for i in range(6):
        fL = F[i] - R_L * Ld[i]
        for r in range(6):
            rhs[r] += KL[i, r] * fL
        if R_th != 0.0:
            # − R_θ K^θᵀ θ̇ = −(R_θ/L)[q × w; w], w = θ̇ × u
            L = np.sqrt(S[i, 0] ** 2 + S[i, 1] ** 2 + S[i, 2] ** 2)
            ux, uy, uz = KL[i, 3], KL[i, 4], KL[i, 5]
            tx, ty, tz = thd[i, 0], thd[i, 1], thd[i, 2]
            wx = (ty * uz - tz * uy) * R_th / L
            wy = (tz * ux - tx * uz) * R_th / L
            wz = (tx * uy - ty * ux) * R_th / L
            qx, qy, qz = q[i, 0], q[i, 1], q[i, 2]
            rhs[0] -= qy * wz - qz * wy
            rhs[1] -= qz * wx - qx * wz
            rhs[2] -= qx * wy - qy * wx
            rhs[3] -= wx
            rhs[4] -= wy
            rhs[5] -= wz
    # platform: R I_P Rᵀ, m_p, gyroscopic ω × (I_w ω), weight
    Iw = np.empty((3, 3))
    for r in range(3):
        for c in range(3):
            a = 0.0
            for k in range(3):
                rk = 0.0
                for j in range(3):
                    rk += R[r, j] * prm[4 + 3 * j + k]
                a += rk * R[c, k]
            Iw[r, c] = a
    for r in range(3):
        for c in range(3):
            M[r, c] += 0.5 * (Iw[r, c] + Iw[c, r])
        M[3 + r, 3 + r] += m_p
    hx = Iw[0, 0] * v[0] + Iw[0, 1] * v[1] + Iw[0, 2] * v[2]
    hy = Iw[1, 0] * v[0] + Iw[1, 1] * v[1] + Iw[1, 2] * v[2]
    hz = Iw[2, 0] * v[0] + Iw[2, 1] * v[1] + Iw[2, 2] * v[2]
    rhs[0] -= v[1] * hz - v[2] * hy
    rhs[1] -= v[2] * hx - v[0] * hz
    rhs[2] -= v[0] * hy - v[1] * hx
    rhs[5] -= m_p * g
    # Cholesky solve of M out = rhs (M symmetric: use the lower triangle of 0.5 (M + Mᵀ))
    Lc = np.zeros((6, 6))
    for r in range(6):
        for c in range(r + 1):
            Lc[r, c] = 0.5 * (M[r, c] + M[c, r])
    if not chol_solve6(Lc, rhs, out):
        return NOT_PD
    return OK
