"""numba kernels of one UPS leg: the inertia, bias, gravity and friction terms both leg models
share (docs/model.md §4, docs/two-body-leg.md).

Every leg velocity is linear in the platform-joint velocity ȧ = Ṡ = ω × q + ṫ, so each leg is
a 3-DOF system in its platform joint a with kinetic energy ½ ȧᵀ M_a ȧ and potential V_a::

    M_a = m_a u uᵀ + φ (E − u uᵀ) + I_ax r rᵀ,     φ = J(L)/L²,  J(L) = J₀ + m_J (L − d_J)²,
    r   = k (e₁ × u)/L,  k = c/(1 − c²),  c = u·e₁        (the leg spin σ = r·ȧ),
    V_a = −γ·(m b + m_S S + w u)      (γ the gravity vector; −g e_z: g (m b_z + m_S S_z + w u_z)).

The papers' leg ([Y12] eqs. 13–18: ½ m_u L̇² + ½ I_b |θ̇|², V = m_g g (b_z + c_g S_z)) is
m_a = m_u, J₀ = I_b, m_J = d_J = I_ax = 0, m = m_g, m_S = c_g m_g, w = 0; the two-body leg
is m_a = m_J = m_p, d_J = d_p, J₀ = m_c d_c² + I⊥,c + I⊥,p, m = m_c + m_p, m_S = m_p,
w = m_c d_c − m_p d_p. The leg's share of the equation of motion is the force at its joint

    f_a = −(M_a α + C_a ȧ) − ∇_a V_a − R_L L̇ u − (R_θ/L) u̇,     α = ω × (ω × q),

(C_a the Christoffel matrix of M_a, so that C_a + C_aᵀ = Ṁ_a), mapped on the twist as
[q × f_a; f_a], and its inertia Aᵀ M_a A, A = [−[q]×, E₃].

Every kernel is generic over float64 / complex128 and complex-analytic (comparisons only on
real parts), so the complex step through it is exact.
"""

from __future__ import annotations

from hexadyn._jit import ijit as _ijit
from hexadyn.dynamics.params import (
    C_G,
    I_B,
    LEG_AXIAL_MASS,
    LEG_E1,
    LEG_J0,
    LEG_J_MASS,
    LEG_J_OFFSET,
    LEG_JOINT_MASS,
    LEG_MASS,
    LEG_MOMENT,
    LEG_SPIN_INERTIA,
    LEG_SPIN_TOL,
    M_G,
    M_U,
    N_LEG,
    N_PRM,
)


@_ijit
def leg_constants(prm, i):
    """(m_a, J₀, m_J, d_J, I_ax, m, m_S, w, e₁x, e₁y, e₁z, spin tolerance) of leg i: from the
    leg table after ``prm[N_PRM]`` (two-body legs) or from the papers' scalars."""
    if prm.shape[0] > N_PRM:
        o = N_PRM + N_LEG * i
        return (
            prm[o + LEG_AXIAL_MASS],
            prm[o + LEG_J0],
            prm[o + LEG_J_MASS],
            prm[o + LEG_J_OFFSET],
            prm[o + LEG_SPIN_INERTIA],
            prm[o + LEG_MASS],
            prm[o + LEG_JOINT_MASS],
            prm[o + LEG_MOMENT],
            prm[o + LEG_E1],
            prm[o + LEG_E1 + 1],
            prm[o + LEG_E1 + 2],
            prm[o + LEG_SPIN_TOL],
        )
    m_g = prm[M_G]
    return (prm[M_U], prm[I_B], 0.0, 0.0, 0.0, m_g, prm[C_G] * m_g, 0.0, 0.0, 0.0, 0.0, -1.0)


@_ijit
def spin_factor(prm, i, ux, uy, uz):
    """(c, 1 − c², ok) of leg i at unit leg vector u: ok False where the leg is (nearly)
    parallel to its first universal-joint axis (1 − c² below the tolerance)."""
    c = 0.0 * ux
    den = 1.0 + c
    if prm.shape[0] > N_PRM:
        o = N_PRM + N_LEG * i
        c = ux * prm[o + LEG_E1] + uy * prm[o + LEG_E1 + 1] + uz * prm[o + LEG_E1 + 2]
        den = 1.0 - c * c
        if den.real < prm[o + LEG_SPIN_TOL]:
            return c, den, False
    return c, den, True


@_ijit
def add_leg_inertia(M, qx, qy, qz, m00, m01, m02, m11, m12, m22):
    """M (6, 6) += Aᵀ M_a A, A = [−[q]×, E₃], for the symmetric M_a (upper entries given);
    only the upper triangle of M is written. With B = M_a A = [−M_a [q]×, M_a]:
    rows 0:3 of Aᵀ B are q × B (column by column), rows 3:6 are B."""
    # columns 0..2 of B: −M_a (q × e_j)
    b10, b20 = m12 * qy - m11 * qz, m22 * qy - m12 * qz
    b01, b11, b21 = m00 * qz - m02 * qx, m01 * qz - m12 * qx, m02 * qz - m22 * qx
    b02, b12, b22 = m01 * qx - m00 * qy, m11 * qx - m01 * qy, m12 * qx - m02 * qy
    M[0, 0] += qy * b20 - qz * b10
    M[0, 1] += qy * b21 - qz * b11
    M[0, 2] += qy * b22 - qz * b12
    M[0, 3] += qy * m02 - qz * m01
    M[0, 4] += qy * m12 - qz * m11
    M[0, 5] += qy * m22 - qz * m12
    M[1, 1] += qz * b01 - qx * b21
    M[1, 2] += qz * b02 - qx * b22
    M[1, 3] += qz * m00 - qx * m02
    M[1, 4] += qz * m01 - qx * m12
    M[1, 5] += qz * m02 - qx * m22
    M[2, 2] += qx * b12 - qy * b02
    M[2, 3] += qx * m01 - qy * m00
    M[2, 4] += qx * m11 - qy * m01
    M[2, 5] += qx * m12 - qy * m02
    M[3, 3] += m00
    M[3, 4] += m01
    M[3, 5] += m02
    M[4, 4] += m11
    M[4, 5] += m12
    M[5, 5] += m22


@_ijit
def leg_terms(
    prm, i, gx, gy, gz, R_L, R_th, qx, qy, qz, ux, uy, uz, L, iL, Vx, Vy, Vz, wx, wy, wz, M, Q
):
    """Leg i's inertia (M += Aᵀ M_a A, upper triangle) and free generalised force
    (Q += [q × f_a; f_a], module docstring) at the joint vector q = R p_i, unit leg vector u,
    leg length L (iL = 1/L), joint velocity V = ω × q + ṫ, platform rate ω, gravity vector
    γ = (gx, gy, gz) (m/s², base frame). Returns
    (L̇_i, ok), ok False where the spin is singular (nothing is added then)."""
    ma, J0, mJ, dJ, Iax, _, mS, w, e1x, e1y, e1z, _ = leg_constants(prm, i)
    c, den, ok = spin_factor(prm, i, ux, uy, uz)
    if not ok:
        return 0.0 * L, ok
    L2 = L * L
    iL2 = iL * iL
    dL = L - dJ
    J = J0 + mJ * dL * dL
    phi = J * iL2
    phip = 2.0 * iL2 * (mJ * dL - J * iL)
    d = ma - phi
    # M_a = m_a u uᵀ + φ (E − u uᵀ) (+ I_ax r rᵀ below)
    m00, m01, m02 = d * ux * ux + phi, d * ux * uy, d * ux * uz
    m11, m12, m22 = d * uy * uy + phi, d * uy * uz, d * uz * uz + phi
    # velocities: L̇ = u·ȧ, u̇ = (ȧ − L̇ u)/L; centripetal α = ω × (ω × q)
    ld = ux * Vx + uy * Vy + uz * Vz
    udx, udy, udz = (Vx - ld * ux) * iL, (Vy - ld * uy) * iL, (Vz - ld * uz) * iL
    wq = wx * qx + wy * qy + wz * qz
    w2 = wx * wx + wy * wy + wz * wz
    alx, aly, alz = wx * wq - qx * w2, wy * wq - qy * w2, wz * wq - qz * w2
    ud2 = udx * udx + udy * udy + udz * udz
    ua = ux * alx + uy * aly + uz * alz
    # bias f = M_a α + C_a ȧ (closed form of the Christoffel term), plus gravity
    # ∇_a V = −m_S γ − w (γ − (u·γ) u)/L and friction −R_L L̇ u − (R_θ/L) u̇ (all at a)
    wl = w * iL
    cu = ma * ua + d * L * ud2 - 0.5 * phip * L2 * ud2 + wl * (ux * gx + uy * gy + uz * gz)
    cu = cu + R_L * ld - phi * ua
    cd = phip * L * ld + R_th * iL
    gs = mS + wl
    fx = cu * ux + phi * alx + cd * udx - gs * gx
    fy = cu * uy + phi * aly + cd * udy - gs * gy
    fz = cu * uz + phi * alz + cd * udz - gs * gz
    if Iax != 0.0:  # the leg spin σ = r·ȧ, r = k (e₁ × u)/L
        exx = e1y * uz - e1z * uy
        exy = e1z * ux - e1x * uz
        exz = e1x * uy - e1y * ux
        k = c / den
        kl = k * iL
        rx, ry, rz = kl * exx, kl * exy, kl * exz
        m00 += Iax * rx * rx
        m01 += Iax * rx * ry
        m02 += Iax * rx * rz
        m11 += Iax * ry * ry
        m12 += Iax * ry * rz
        m22 += Iax * rz * rz
        kp = (1.0 + c * c) / (den * den)
        wsp = (exx * Vx + exy * Vy + exz * Vz) * iL
        sig = k * wsp
        cdot = udx * e1x + udy * e1y + udz * e1z
        # ṙ = (k' ċ (e₁ × u) + k e₁ × u̇)/L − r L̇/L
        kc = kp * cdot
        ldl = ld * iL
        rdx = (kc * exx + k * (e1y * udz - e1z * udy)) * iL - rx * ldl
        rdy = (kc * exy + k * (e1z * udx - e1x * udz)) * iL - ry * ldl
        rdz = (kc * exz + k * (e1x * udy - e1y * udx)) * iL - rz * ldl
        # (∂r/∂a)ᵀ ȧ = (k' σ_e P e₁ + (k/L) P(ȧ × e₁) − k σ_e u)/L, σ_e = (e₁ × u)·ȧ/L
        pex, pey, pez = e1x - c * ux, e1y - c * uy, e1z - c * uz
        axx = Vy * e1z - Vz * e1y
        axy = Vz * e1x - Vx * e1z
        axz = Vx * e1y - Vy * e1x
        uax = ux * axx + uy * axy + uz * axz
        pax, pay, paz = axx - uax * ux, axy - uax * uy, axz - uax * uz
        a1, a2, a3 = kp * wsp * iL, kl * iL, k * wsp * iL
        jx = a1 * pex + a2 * pax - a3 * ux
        jy = a1 * pey + a2 * pay - a3 * uy
        jz = a1 * pez + a2 * paz - a3 * uz
        ra = rx * alx + ry * aly + rz * alz
        rda = rdx * Vx + rdy * Vy + rdz * Vz
        fx += Iax * ((ra + rda) * rx + sig * (rdx - jx))
        fy += Iax * ((ra + rda) * ry + sig * (rdy - jy))
        fz += Iax * ((ra + rda) * rz + sig * (rdz - jz))
    add_leg_inertia(M, qx, qy, qz, m00, m01, m02, m11, m12, m22)
    Q[0] -= qy * fz - qz * fy
    Q[1] -= qz * fx - qx * fz
    Q[2] -= qx * fy - qy * fx
    Q[3] -= fx
    Q[4] -= fy
    Q[5] -= fz
    return ld, ok


@_ijit
def leg_energy(prm, i, gx, gy, gz, bx, by, bz, Sx, Sy, Sz, L, Vx, Vy, Vz, ld, ux, uy, uz):
    """(kinetic ½ ȧᵀ M_a ȧ, potential −γ·(m b + m_S S + w u), friction power weight |u̇|²)
    of leg i (J, J, 1/s²) at a real state; γ = (gx, gy, gz) the gravity vector, m/s²."""
    ma, J0, mJ, dJ, Iax, m, mS, w, e1x, e1y, e1z, _ = leg_constants(prm, i)
    dL = L - dJ
    phi = (J0 + mJ * dL * dL) / (L * L)
    perp = Vx * Vx + Vy * Vy + Vz * Vz - ld * ld  # |P ȧ|² = L² |u̇|²
    T = 0.5 * (ma * ld * ld + phi * perp)
    if Iax != 0.0:
        c = ux * e1x + uy * e1y + uz * e1z
        k = c / (1.0 - c * c)
        sig = (
            k
            * ((e1y * uz - e1z * uy) * Vx + (e1z * ux - e1x * uz) * Vy + (e1x * uy - e1y * ux) * Vz)
            / L
        )
        T += 0.5 * Iax * sig * sig
    U = -(gx * (m * bx + mS * Sx + w * ux) + gy * (m * by + mS * Sy + w * uy))
    U = U - gz * (m * bz + mS * Sz + w * uz)
    return T, U, perp / (L * L)
