"""numba kernels of the element laws of derived bond-graph equations
(:mod:`hexadyn.bondgraph.derive_kernels`, docs/bondgraph.md): the moduli of the leg
transformers and their rates (from :mod:`hexadyn.dynamics.leg_jacobian_kernels`), the legs'
inertia fields and weights (:func:`hexadyn.dynamics.leg_kernels.leg_terms`), the platform's
inertia about its frame origin and the terms of a centre of mass off it, the valve orifice.
Generic over float64 / complex128 and complex-analytic (complex step).
"""

from __future__ import annotations

import numpy as np

from hexadyn._jit import ijit as _ijit
from hexadyn.dynamics.leg_jacobian_kernels import leg_jacobians
from hexadyn.dynamics.leg_kernels import leg_terms
from hexadyn.dynamics.params import COM, GRAVITY, I_P, M_P

#: the law codes of modulated elements
L_CONST, L_PLATFORM, L_LEGFIELD = 0, 1, 2  # I
L_INPUT, L_VECTOR, L_GRAV_L, L_GRAV_TH, L_GRAV_A = 10, 11, 12, 13, 14  # Se
L_KLW, L_KLT, L_KTW, L_KTT, L_AW, L_AT = 20, 21, 22, 23, 24, 25  # MTF


@_ijit
def legs(x, f, colw, colt, R, b, p, lg):
    """Leg kinematics at the state into the leg block ``lg`` of the interpreter's scratch
    (:mod:`hexadyn.bondgraph.derive_kernels`): q_i, S_i, L_i, u_i, ȧ_i = ω × q_i + ṫ, L̇_i,
    u̇_i, q̇_i and K^L, K^θ with their rates (ω = f[colw:], ṫ = f[colt:];
    :func:`hexadyn.dynamics.leg_jacobian_kernels.leg_jacobians`). Returns False at a
    zero-length leg."""
    kq, kS, kl, ku, kad, kld, kud, kqd, KL, Kt, KLd, Ktd = lg
    return leg_jacobians(
        x[0:3], R, f[colw : colw + 3], f[colt : colt + 3], b, p, kq, kS, kl, ku, kad, kld,
        kud, kqd, KL, Kt, KLd, Ktd,
    )  # fmt: skip


@_ijit
def _apply(law, i, v, out, kq, KL, Kt):
    """out = M v for the modulus M of a leg transformer (law, leg i) from the leg Jacobian
    blocks KL (6, 6), Kt (6, 3, 6) (or their rates, for Ṁ v); v (3,) the flow in, kq the
    arm q_i (L_AW: −[q_i]×, or its rate −[q̇_i]× with q̇ in kq)."""
    if law == L_KLW or law == L_KLT:  # (q × u)ᵀ v, uᵀ v: the blocks of K^L_i
        o = 0 if law == L_KLW else 3
        out[0] = KL[i, o] * v[0] + KL[i, o + 1] * v[1] + KL[i, o + 2] * v[2]
    elif law == L_KTW or law == L_KTT:  # the blocks of K^θ_i
        o = 0 if law == L_KTW else 3
        for r in range(3):
            out[r] = Kt[i, r, o] * v[0] + Kt[i, r, o + 1] * v[1] + Kt[i, r, o + 2] * v[2]
    elif law == L_AW:  # −q × v = v × q
        qx, qy, qz = kq[i, 0], kq[i, 1], kq[i, 2]
        out[0] = v[1] * qz - v[2] * qy
        out[1] = v[2] * qx - v[0] * qz
        out[2] = v[0] * qy - v[1] * qx
    else:  # L_AT: identity
        out[0], out[1], out[2] = v[0], v[1], v[2]


@_ijit
def mtf(law, i, v, out, kq, KL, Kt):
    """out = M v for the modulus M of a leg transformer (law, leg i) from the arms kq
    (6, 3) and K^L (6, 6), K^θ (6, 3, 6); v (3,) the flow in."""
    _apply(law, i, v, out, kq, KL, Kt)


@_ijit
def mtf_rate(law, i, v, out, kqd, KLd, Ktd):
    """out = Ṁ v, the rate of the modulus along the motion applied to the flow in v (3,),
    from q̇ (6, 3) and K̇^L (6, 6), K̇^θ (6, 3, 6)."""
    if law == L_AT:
        out[0], out[1], out[2] = 0.0 * v[0], 0.0 * v[0], 0.0 * v[0]
    else:
        _apply(law, i, v, out, kqd, KLd, Ktd)


@_ijit
def leg_field(prm, i, gs, ku, kl, vel, Ma, fa, M6, Q6):
    """The leg kernel at the platform joint of leg i with the joint at the origin (q = 0) and
    ω = 0, i.e. without the transformer's velocity-product term: its inertia field M_a
    (3, 3) into Ma and its joint force f_a (3,) into fa for the joint velocity ``vel``,
    with the gravity vector times gs (0 or 1) (:func:`hexadyn.dynamics.leg_kernels.leg_terms`).
    Returns ok (spin)."""
    for r in range(6):
        Q6[r] = 0.0
        for c in range(6):
            M6[r, c] = 0.0
    z = 0.0 * kl[i]
    L = kl[i]
    _, ok = leg_terms(
        prm, i, gs * prm[GRAVITY], gs * prm[GRAVITY + 1], gs * prm[GRAVITY + 2], 0.0, 0.0,
        z, z, z, ku[i, 0], ku[i, 1], ku[i, 2], L, 1.0 / L,
        vel[0], vel[1], vel[2], z, z, z, M6, Q6,
    )  # fmt: skip
    for r in range(3):
        fa[r] = -Q6[3 + r]
        for c in range(3):
            Ma[r, c] = M6[3 + min(r, c), 3 + max(r, c)]
    return ok


@_ijit
def platform_inertia(R, prm, Ma):
    """Ma (3, 3) ← the platform's inertia about its frame origin in the base frame,
    R I_P Rᵀ + m_p (|r|² E − r rᵀ), r = R c (I_P about the COM c, prm slots I_P, M_P, COM;
    the parallel-axis term vanishes for c = 0)."""
    m = prm[M_P]
    r0 = R[0, 0] * prm[COM] + R[0, 1] * prm[COM + 1] + R[0, 2] * prm[COM + 2]
    r1 = R[1, 0] * prm[COM] + R[1, 1] * prm[COM + 1] + R[1, 2] * prm[COM + 2]
    r2 = R[2, 0] * prm[COM] + R[2, 1] * prm[COM + 1] + R[2, 2] * prm[COM + 2]
    rr = r0 * r0 + r1 * r1 + r2 * r2
    for r in range(3):
        rv_r = r0 if r == 0 else (r1 if r == 1 else r2)
        for c in range(3):
            a = 0.0 * R[0, 0]
            for m_ in range(3):
                for q in range(3):
                    a += R[r, m_] * prm[I_P + 3 * m_ + q] * R[c, q]
            rv_c = r0 if c == 0 else (r1 if c == 1 else r2)
            Ma[r, c] = a + m * ((rr if r == c else 0.0) - rv_r * rv_c)
    return r0, r1, r2


@_ijit
def com_terms(R, prm, ao, alo, ahi, bo, blo, bhi, Tb, cb, fb, Mm, Q, weight):
    """The platform's COM off its frame origin (bond a: the ω port of I: I_P, bond b: the ṫ
    port of I: m_p; docs/bondgraph.md): the inertia coupling M_ωṫ = m_p [r]× = −M_ṫωᵀ into
    Mm (with its Tᵀ I c terms), the centripetal force m_p ω × (ω × r) on ṫ and, with
    ``weight``, the weight's moment r × m_p γ on ω, into Q. Bond a: rows ao…ao+2 of T_b
    (``Tb``), columns alo…ahi−1; bond b alike. Returns r (3 floats)."""
    m = prm[M_P]
    cx, cy, cz = prm[COM], prm[COM + 1], prm[COM + 2]
    rx = R[0, 0] * cx + R[0, 1] * cy + R[0, 2] * cz
    ry = R[1, 0] * cx + R[1, 1] * cy + R[1, 2] * cz
    rz = R[2, 0] * cx + R[2, 1] * cy + R[2, 2] * cz
    # X = T_aᵀ K T_b with K = m [r]×: M += X + Xᵀ
    for j in range(blo, bhi):
        t0, t1, t2 = Tb[bo, j], Tb[bo + 1, j], Tb[bo + 2, j]
        k0 = m * (ry * t2 - rz * t1)
        k1 = m * (rz * t0 - rx * t2)
        k2 = m * (rx * t1 - ry * t0)
        for i in range(alo, ahi):
            a = Tb[ao, i] * k0 + Tb[ao + 1, i] * k1 + Tb[ao + 2, i] * k2
            Mm[i, j] += a
            Mm[j, i] += a
    # Q −= T_aᵀ (K c_b) + T_bᵀ (−K c_a + m ω × (ω × r)) − T_aᵀ (r × m γ)
    wx, wy, wz = fb[ao], fb[ao + 1], fb[ao + 2]
    c0, c1, c2 = cb[bo], cb[bo + 1], cb[bo + 2]
    ea0 = m * (ry * c2 - rz * c1)
    ea1 = m * (rz * c0 - rx * c2)
    ea2 = m * (rx * c1 - ry * c0)
    if weight:
        gx, gy, gz = prm[GRAVITY], prm[GRAVITY + 1], prm[GRAVITY + 2]
        ea0 -= m * (ry * gz - rz * gy)
        ea1 -= m * (rz * gx - rx * gz)
        ea2 -= m * (rx * gy - ry * gx)
    c0, c1, c2 = cb[ao], cb[ao + 1], cb[ao + 2]
    wr = wx * rx + wy * ry + wz * rz
    w2 = wx * wx + wy * wy + wz * wz
    eb0 = -m * (ry * c2 - rz * c1) + m * (wx * wr - rx * w2)
    eb1 = -m * (rz * c0 - rx * c2) + m * (wy * wr - ry * w2)
    eb2 = -m * (rx * c1 - ry * c0) + m * (wz * wr - rz * w2)
    for j in range(alo, ahi):
        Q[j] -= Tb[ao, j] * ea0 + Tb[ao + 1, j] * ea1 + Tb[ao + 2, j] * ea2
    for j in range(blo, bhi):
        Q[j] -= Tb[bo, j] * eb0 + Tb[bo + 1, j] * eb1 + Tb[bo + 2, j] * eb2
    return rx, ry, rz


@_ijit
def _sqrt_signed(d):
    """sign(Δp) √|Δp| (real-part comparison; complex-analytic away from 0)."""
    if d.real >= 0.0:
        return np.sqrt(d)
    return -np.sqrt(-d)


@_ijit
def valve(xv, p, k, ps, pr, side):
    """Orifice flow (m³/s) into a chamber at pressure p (Pa) for the valve command xv:
    side +1 (chamber a) Q = k xv √(p_s − p) for xv ≥ 0, k xv √(p − p_r) else; side −1
    (chamber b) Q = −k xv √(p − p_r) for xv ≥ 0, −k xv √(p_s − p) else."""
    if (side > 0) == (xv.real >= 0.0):
        return side * k * xv * _sqrt_signed(ps - p)
    return side * k * xv * _sqrt_signed(p - pr)
