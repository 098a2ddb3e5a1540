"""The compiled interpreter of derived bond-graph equations (docs/bondgraph.md, "Equations
from the graph").

:func:`hexadyn.bondgraph.derive` turns a causal bond graph into a **program**: an integer
table ``prog`` (one row per operation, columns :data:`OP` … :data:`SIGN_B`), constants
``fpar`` and a header ``hdr``. This module runs it, one state at a time, generic over
float64 / complex128 (so the complex step gives the exact Jacobian).

Each bond b carries its flow as a linear map of the independent flows f (the flows of the
storage elements in integral causality) plus its velocity-product rate::

    flow_b = T_b f,      d(flow_b)/dt = T_b ḟ + c_b,      c_b = Ṫ_b f.

The **flow operations** build (T_b, c_b, flow_b) in causal order: a state selector at an
integral storage, copies across 1-junctions, signed sums at 0-junctions, M·(…) at (modulated)
transformers with c_out = M c_in + Ṁ flow_in. The **effort operations** then add every
element's effort to the balance of the independent flows by the transpose of its map
(the junction structure is power conserving):

    M ḟ = Q,   M = Σ_storage T_sᵀ I_s T_s,
               Q = −Σ_storage T_sᵀ (I_s c_s + β_s) − Σ_other s_p T_pᵀ e_p,

with s_p = +1 where the bond points into the element. For the papers' graph this is the
reduction Ĩ = T_Iᵀ I T_I, G v = T_Iᵀ I Ṫ_I v + EJS ([Y08] eqs. 19–20). C elements add
their displacement states (q̇ = s f_b). The platform's configuration (t, quaternion)
integrates the flows of its two velocity junctions.

Element laws are kernels: the leg Jacobian blocks K^L_i, K^θ_i and their rates
(:func:`hexadyn.dynamics.leg_jacobian_kernels.leg_jacobians`, docs/model.md §3; the
solve M ḟ = Q is :func:`hexadyn.linalg_kernels.chol_solve`), the leg inertia field,
gravity and Christoffel terms of :func:`hexadyn.dynamics.leg_kernels.leg_terms`, the
rotated platform inertia R I_P Rᵀ.
"""

from __future__ import annotations

import numpy as np

from hexadyn._jit import ijit as _ijit
from hexadyn._jit import jit as _jit
from hexadyn.dynamics.leg_jacobian_kernels import leg_jacobians
from hexadyn.dynamics.leg_kernels import leg_energy, leg_terms
from hexadyn.dynamics.params import (
    BAD_INPUT,
    BAD_STATE,
    COM,
    DATA_PLATFORM,
    DATA_PRM,
    GRAVITY,
    I_P,
    M_P,
    NOT_PD,
    OK,
    SPIN,
    ZERO_LEG,
    ZERO_QUAT,
)
from hexadyn.linalg_kernels import chol_solve
from hexadyn.rotations import matrix_from_quat_wxyz_kernel as _rot_from_quat
from hexadyn.rotations import quat_multiply_wxyz_kernel as _quat_mul

#: columns of a program row
#: (A_LO, A_HI), (B_LO, B_HI): the columns of T_a, T_b that can be non-zero
OP, A_OFF, A_DIM, B_OFF, B_DIM, LAW, LEG, K, SIGN_A, SIGN_B, A_LO, A_HI, B_LO, B_HI = range(14)
N_COL = 14
#: header entries
H_NF, H_NC, H_NROWS, H_COLW, H_COLT, H_NU, H_NX, H_NCFG = range(8)
N_HDR = 8

# flow operations
F_STATE, F_COPY, F_ZERO, F_ADD, F_MTF, F_TF, F_VALVE = range(7)
# effort operations
E_I, E_SE, E_R, E_GY, E_EJS, E_C, E_TFC, E_COM = range(10, 18)

# laws of modulated elements
L_CONST, L_PLATFORM, L_LEGFIELD = 0, 1, 2  # I
L_INPUT, L_VECTOR, L_GRAV_L, L_GRAV_TH, L_GRAV_A = 10, 11, 12, 13, 14  # Se
L_KLW, L_KLT, L_KTW, L_KTT, L_AW, L_AT = 20, 21, 22, 23, 24, 25  # MTF

#: complex-step size of the Jacobian
H_CS = 1e-30


@_ijit
def _legs(x, f, colw, colt, R, b, p, lg):
    """Leg kinematics at the state into the leg block ``lg`` of :func:`_scratch`: q_i, S_i,
    L_i, u_i, ȧ_i = ω × q_i + ṫ, L̇_i, u̇_i, q̇_i and K^L, K^θ with their rates (ω = f[colw:],
    ṫ = f[colt:]; :func:`hexadyn.dynamics.leg_jacobian_kernels.leg_jacobians`). Returns
    False at a zero-length leg."""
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
def _mtf(law, i, v, out, lg):
    """out = M v for the modulus M of a leg transformer (law, leg i); v (3,) the flow in."""
    _apply(law, i, v, out, lg[0], lg[8], lg[9])


@_ijit
def _mtf_rate(law, i, v, out, lg):
    """out = Ṁ v, the rate of the modulus along the motion applied to the flow in v (3,)."""
    if law == L_AT:
        out[0], out[1], out[2] = 0.0 * v[0], 0.0 * v[0], 0.0 * v[0]
    else:
        _apply(law, i, v, out, lg[7], lg[10], lg[11])


@_ijit
def _leg_field(prm, i, gs, ku, kl, vel, Ma, fa, M6, Q6):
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
def _platform_inertia(R, prm, Ma):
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
def _com_terms(R, prm, prog_row, Tb, cb, fb, Mm, Q, weight):
    """The platform's COM off its frame origin (bond a: the ω port of I: I_P, bond b: the ṫ
    port of I: m_p; docs/bondgraph.md): the inertia coupling M_ωṫ = m_p [r]× = −M_ṫωᵀ into
    Mm (with its Tᵀ I c terms), the centripetal force m_p ω × (ω × r) on ṫ and, with
    ``weight``, the weight's moment r × m_p γ on ω, into Q."""
    ao, blo_a, bhi_a = prog_row[A_OFF], prog_row[A_LO], prog_row[A_HI]
    bo, blo_b, bhi_b = prog_row[B_OFF], prog_row[B_LO], prog_row[B_HI]
    m = prm[M_P]
    cx, cy, cz = prm[COM], prm[COM + 1], prm[COM + 2]
    rx = R[0, 0] * cx + R[0, 1] * cy + R[0, 2] * cz
    ry = R[1, 0] * cx + R[1, 1] * cy + R[1, 2] * cz
    rz = R[2, 0] * cx + R[2, 1] * cy + R[2, 2] * cz
    # X = T_aᵀ K T_b with K = m [r]×: M += X + Xᵀ
    for j in range(blo_b, bhi_b):
        t0, t1, t2 = Tb[bo, j], Tb[bo + 1, j], Tb[bo + 2, j]
        k0 = m * (ry * t2 - rz * t1)
        k1 = m * (rz * t0 - rx * t2)
        k2 = m * (rx * t1 - ry * t0)
        for i in range(blo_a, bhi_a):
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
    for j in range(blo_a, bhi_a):
        Q[j] -= Tb[ao, j] * ea0 + Tb[ao + 1, j] * ea1 + Tb[ao + 2, j] * ea2
    for j in range(blo_b, bhi_b):
        Q[j] -= Tb[bo, j] * eb0 + Tb[bo + 1, j] * eb1 + Tb[bo + 2, j] * eb2
    return rx, ry, rz


@_ijit
def _sqrt_signed(d):
    """sign(Δp) √|Δp| (real-part comparison; complex-analytic away from 0)."""
    if d.real >= 0.0:
        return np.sqrt(d)
    return -np.sqrt(-d)


@_ijit
def _valve(xv, p, k, ps, pr, side):
    """Orifice flow (m³/s) into a chamber at pressure p (Pa) for the valve command xv:
    side +1 (chamber a) Q = k xv √(p_s − p) for xv ≥ 0, k xv √(p − p_r) else; side −1
    (chamber b) Q = −k xv √(p − p_r) for xv ≥ 0, −k xv √(p_s − p) else."""
    if (side > 0) == (xv.real >= 0.0):
        return side * k * xv * _sqrt_signed(ps - p)
    return side * k * xv * _sqrt_signed(p - pr)


@_ijit
def _add_effort(Tb, off, dim, lo, hi, sign, e, Q):
    """Q −= sign · T_bᵀ e for the rows off … off+dim and columns lo … hi−1 of T_b."""
    for j in range(lo, hi):
        a = 0.0 * e[0]
        for r in range(dim):
            a += Tb[off + r, j] * e[r]
        Q[j] -= sign * a


@_ijit
def _scratch(scr):
    """The views of the scratch vector ``scr`` (length :data:`N_SCR`) that :func:`run`
    fills and :func:`stored_and_powers` reads back: R (3, 3), 3-vectors v3, o3, e3, Ma
    (3, 3), M6 (6, 6), Q6 (6,), the leg block of :func:`_legs` (kq, kS (6, 3), kl (6,), ku,
    kad (6, 3), kld (6,), kud, kqd (6, 3), K^L (6, 6), K^θ (6, 3, 6), K̇^L, K̇^θ) and the
    4-vectors v4, o4 of the quaternion rate."""
    legs = (
        scr[69:87].reshape((6, 3)),
        scr[87:105].reshape((6, 3)),
        scr[105:111],
        scr[111:129].reshape((6, 3)),
        scr[129:147].reshape((6, 3)),
        scr[147:153],
        scr[153:171].reshape((6, 3)),
        scr[171:189].reshape((6, 3)),
        scr[189:225].reshape((6, 6)),
        scr[225:333].reshape((6, 3, 6)),
        scr[333:369].reshape((6, 6)),
        scr[369:477].reshape((6, 3, 6)),
    )
    return (
        scr[0:9].reshape((3, 3)),
        scr[9:12],
        scr[12:15],
        scr[15:18],
        scr[18:27].reshape((3, 3)),
        scr[27:63].reshape((6, 6)),
        scr[63:69],
        legs,
        scr[477:481],
        scr[481:485],
    )


@_ijit
def run(x, u, prog, fpar, hdr, data, dx, Tb, cb, fb, Mm, Q, acc, scr):
    """dx/dt (n_x,) of the derived equations at (x, u) into dx (generic dtype). ``Tb``
    (n_rows, n_f), ``cb``, ``fb`` (n_rows,), ``Mm`` (n_f, n_f), ``Q``, ``acc`` (n_f,) and
    ``scr`` (:data:`N_SCR`,) are scratch of x's dtype. Returns a status
    (hexadyn.dynamics.params)."""
    nf, colw, colt = hdr[H_NF], hdr[H_COLW], hdr[H_COLT]
    b = data[0:DATA_PLATFORM].reshape((6, 3))
    p = data[DATA_PLATFORM:DATA_PRM].reshape((6, 3))
    prm = data[DATA_PRM:]
    R, v3, o3, e3, Ma, M6, Q6, lg, v4, o4 = _scratch(scr)
    ku, kl = lg[3], lg[2]
    o = hdr[H_NCFG]
    f = x[o : o + nf]
    zero = 0.0 * x[0]  # a zero of x's dtype (x is finite)
    if o > 0:
        _rot_from_quat(x[3:7], R)
        if not _legs(x, f, colw, colt, R, b, p, lg):
            return ZERO_LEG
    for j in range(nf):
        Q[j] = 0.0
        for k in range(nf):
            Mm[j, k] = 0.0
    for n in range(prog.shape[0]):
        op, ao, ad, bo, bd = (
            prog[n, OP],
            prog[n, A_OFF],
            prog[n, A_DIM],
            prog[n, B_OFF],
            prog[n, B_DIM],
        )
        law, leg, k, sa, sb = (
            prog[n, LAW],
            prog[n, LEG],
            prog[n, K],
            prog[n, SIGN_A],
            prog[n, SIGN_B],
        )
        alo, ahi, blo, bhi = prog[n, A_LO], prog[n, A_HI], prog[n, B_LO], prog[n, B_HI]
        if op == F_STATE:
            for r in range(ad):
                for j in range(alo, ahi):
                    Tb[ao + r, j] = 0.0
                Tb[ao + r, k + r] = 1.0
                cb[ao + r] = 0.0
                fb[ao + r] = f[k + r]
        elif op == F_COPY:
            for r in range(ad):
                for j in range(blo, bhi):
                    Tb[ao + r, j] = Tb[bo + r, j]
                cb[ao + r] = cb[bo + r]
                fb[ao + r] = fb[bo + r]
        elif op == F_ZERO:
            for r in range(ad):
                for j in range(alo, ahi):
                    Tb[ao + r, j] = 0.0
                cb[ao + r] = 0.0
                fb[ao + r] = 0.0
        elif op == F_ADD:
            s = fpar[k]
            for r in range(ad):
                for j in range(blo, bhi):
                    Tb[ao + r, j] += s * Tb[bo + r, j]
                cb[ao + r] += s * cb[bo + r]
                fb[ao + r] += s * fb[bo + r]
        elif op == F_MTF:
            for r in range(3):
                v3[r] = fb[bo + r] if r < bd else 0.0
            _mtf(law, leg, v3, o3, lg)
            for r in range(ad):
                fb[ao + r] = o3[r]
            _mtf_rate(law, leg, v3, e3, lg)
            for r in range(3):
                v3[r] = cb[bo + r] if r < bd else 0.0
            _mtf(law, leg, v3, o3, lg)
            for r in range(ad):
                cb[ao + r] = o3[r] + e3[r]
            for j in range(blo, bhi):
                for r in range(3):
                    v3[r] = Tb[bo + r, j] if r < bd else 0.0
                _mtf(law, leg, v3, o3, lg)
                for r in range(ad):
                    Tb[ao + r, j] = o3[r]
        elif op == F_TF:
            s = fpar[k]
            for r in range(ad):
                for j in range(blo, bhi):
                    Tb[ao + r, j] = s * Tb[bo + r, j]
                cb[ao + r] = s * cb[bo + r]
                fb[ao + r] = s * fb[bo + r]
        elif op == E_I:
            # inertia I (ad × ad) and bias β on bond a: M += Tᵀ I T, Q −= Tᵀ (I c + β)
            for r in range(3):
                e3[r] = 0.0
                for c in range(3):
                    Ma[r, c] = 0.0
            if law == L_CONST:
                for r in range(ad):
                    Ma[r, r] = fpar[k]
            elif law == L_PLATFORM:  # R I_P Rᵀ (+ the COM's parallel-axis term)
                _platform_inertia(R, prm, Ma)
            else:  # L_LEGFIELD: M_a and the Christoffel force C_a ȧ (gravity off)
                for r in range(3):
                    v3[r] = fb[ao + r]
                if not _leg_field(prm, leg, 0.0, ku, kl, v3, Ma, e3, M6, Q6):
                    return SPIN
            for r in range(ad):
                a = e3[r]
                for c in range(ad):
                    a += Ma[r, c] * cb[ao + c]
                o3[r] = a
            _add_effort(Tb, ao, ad, alo, ahi, 1.0, o3, Q)
            for j in range(alo, ahi):
                for r in range(ad):
                    a = zero
                    for c in range(ad):
                        a += Ma[r, c] * Tb[ao + c, j]
                    if a != 0.0:
                        for i in range(alo, ahi):
                            Mm[i, j] += Tb[ao + r, i] * a
        elif op == E_SE:
            if law == L_INPUT:
                e3[0] = u[k]
            elif law == L_VECTOR:
                for r in range(ad):
                    e3[r] = fpar[k + r]
            else:  # gravity of leg `leg` from the leg kernel: g_a = −∇_a V_a at rest
                for r in range(3):
                    v3[r] = 0.0
                if not _leg_field(prm, leg, 1.0, ku, kl, v3, Ma, o3, M6, Q6):
                    return SPIN
                ux, uy, uz = ku[leg, 0], ku[leg, 1], ku[leg, 2]
                gx, gy, gz = -o3[0], -o3[1], -o3[2]
                if law == L_GRAV_L:  # on L̇: u·g_a
                    e3[0] = ux * gx + uy * gy + uz * gz
                elif law == L_GRAV_TH:  # on θ̇: L u × g_a
                    L = kl[leg]
                    e3[0] = L * (uy * gz - uz * gy)
                    e3[1] = L * (uz * gx - ux * gz)
                    e3[2] = L * (ux * gy - uy * gx)
                else:  # L_GRAV_A: on ȧ
                    e3[0], e3[1], e3[2] = gx, gy, gz
            _add_effort(Tb, ao, ad, alo, ahi, sa, e3, Q)
        elif op == E_R:
            for r in range(ad):
                e3[r] = fpar[k] * fb[ao + r]
            _add_effort(Tb, ao, ad, alo, ahi, sa, e3, Q)
        elif op == E_GY:  # e_a = r f_b, e_b = r f_a
            e3[0] = fpar[k] * fb[bo]
            _add_effort(Tb, ao, 1, alo, ahi, sa, e3, Q)
            e3[0] = fpar[k] * fb[ao]
            _add_effort(Tb, bo, 1, blo, bhi, sb, e3, Q)
        elif op == E_EJS:  # ω × (I_O ω), I_O the inertia about the frame origin
            wx, wy, wz = fb[ao], fb[ao + 1], fb[ao + 2]
            _platform_inertia(R, prm, Ma)
            for r in range(3):
                o3[r] = Ma[r, 0] * wx + Ma[r, 1] * wy + Ma[r, 2] * wz
            e3[0] = wy * o3[2] - wz * o3[1]
            e3[1] = wz * o3[0] - wx * o3[2]
            e3[2] = wx * o3[1] - wy * o3[0]
            _add_effort(Tb, ao, 3, alo, ahi, sa, e3, Q)
        elif op == E_COM:  # the COM off the frame origin; leg = 1: with the weight
            _com_terms(R, prm, prog[n], Tb, cb, fb, Mm, Q, leg == 1)
        elif op == E_C:  # effort state e = x[o + nf + leg]; ė = (1/C) s f, fpar[k] = 1/C
            e3[0] = x[o + nf + leg]
            _add_effort(Tb, ao, 1, alo, ahi, sa, e3, Q)
            dx[o + nf + leg] = fpar[k] * sa * fb[ao]
        elif op == F_VALVE:  # orifice flow into a chamber, command u[law], pressure x[.]
            cb[ao] = 0.0  # (T = 0: no columns)
            fb[ao] = _valve(u[law], x[o + nf + leg], fpar[k], fpar[k + 1], fpar[k + 2], fpar[k + 3])
    if not chol_solve(Mm, Q, acc, nf):
        return NOT_PD
    for j in range(nf):
        dx[o + j] = acc[j]
    if o == 0:
        return OK
    # configuration: ṫ and q̇ = ½ [0; ω] ⊗ q
    for r in range(3):
        dx[r] = f[colt + r]
    v4[0] = 0.0
    for r in range(3):
        v4[1 + r] = 0.5 * f[colw + r]
    _quat_mul(v4, x[3:7], o4)
    for r in range(4):
        dx[3 + r] = o4[r]
    return OK


#: length of the scratch vector ``scr`` of :func:`run` (:func:`_scratch`)
N_SCR = 485


@_ijit
def _checked(x, u):
    for k in range(x.shape[0]):
        if not np.isfinite(x[k]):
            return BAD_STATE
    for k in range(u.shape[0]):
        if not np.isfinite(u[k]):
            return BAD_INPUT
    if x.shape[0] > 6 and x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6] < 1e-24:
        return ZERO_QUAT
    return OK


@_jit
def rhs(x, u, prog, fpar, hdr, data, dx):
    """Checked real dx/dt of the derived equations; returns a status."""
    st = _checked(x, u)
    if st != OK:
        return st
    nf, nr = hdr[H_NF], hdr[H_NROWS]
    return run(
        x, u, prog, fpar, hdr, data, dx, np.empty((nr, nf)), np.empty(nr), np.empty(nr),
        np.empty((nf, nf)), np.empty(nf), np.empty(nf), np.empty(N_SCR),
    )  # fmt: skip


@_jit
def _complex_step(x, u, prog, fpar, hdr, data, out, wrt_input):
    """Exact ∂(dx/dt)/∂x (wrt_input False, out (n_x, n_x)) or ∂(dx/dt)/∂u (True, out
    (n_x, n_u)) by the complex step through :func:`run`, column by column; returns the
    status of the real evaluation."""
    n = x.shape[0]
    dx = np.empty(n)
    st = rhs(x, u, prog, fpar, hdr, data, dx)
    if st != OK:
        return st
    nf, nr = hdr[H_NF], hdr[H_NROWS]
    c = np.complex128
    X = x.astype(c)
    U = u.astype(c)
    D = np.empty(n, dtype=c)
    Tb, cb, fb = np.empty((nr, nf), dtype=c), np.empty(nr, dtype=c), np.empty(nr, dtype=c)
    Mm, Q, acc = np.empty((nf, nf), dtype=c), np.empty(nf, dtype=c), np.empty(nf, dtype=c)
    scr = np.empty(N_SCR, dtype=c)
    for j in range(out.shape[1]):
        if wrt_input:
            U[j] = u[j] + 1j * H_CS
        else:
            X[j] = x[j] + 1j * H_CS
        run(X, U, prog, fpar, hdr, data, D, Tb, cb, fb, Mm, Q, acc, scr)
        if wrt_input:
            U[j] = u[j]
        else:
            X[j] = x[j]
        for i in range(n):
            out[i, j] = D[i].imag / H_CS
    return OK


@_jit
def jacobian(x, u, prog, fpar, hdr, data, J):
    """Exact ∂(dx/dt)/∂x (n_x, n_x) into J by the complex step; returns the status of the
    real evaluation."""
    return _complex_step(x, u, prog, fpar, hdr, data, J, False)


@_ijit
def stored_and_powers(x, u, prog, fpar, hdr, data, dx, Tb, cb, fb, Mm, Q, acc, scr, out):
    """out[0] = stored energy (J: kinetic of every I, ½ C e² of every C, gravity
    potential), out[1] = power of the sources (W: inputs and valves), out[2] = dissipated
    power (W: every R) at (x, u) (generic dtype). Returns the status of :func:`run`."""
    st = run(x, u, prog, fpar, hdr, data, dx, Tb, cb, fb, Mm, Q, acc, scr)
    if st != OK:
        return st
    nf, o = hdr[H_NF], hdr[H_NCFG]
    b = data[0:DATA_PLATFORM].reshape((6, 3))
    prm = data[DATA_PRM:]
    R, v3, _, e3, Ma, M6, Q6, lg, _, _ = _scratch(scr)
    kl, ku, kad, kld = lg[2], lg[3], lg[4], lg[5]
    zero = 0.0 * x[0]
    E = zero
    Pin = zero
    Pd = 0.0 * x[0]
    for n in range(prog.shape[0]):
        op, ao, ad = prog[n, OP], prog[n, A_OFF], prog[n, A_DIM]
        law, leg, k, sa = prog[n, LAW], prog[n, LEG], prog[n, K], prog[n, SIGN_A]
        if op == E_I:
            if law == L_CONST:
                for r in range(ad):
                    E += 0.5 * fpar[k] * fb[ao + r] * fb[ao + r]
            else:
                if law == L_PLATFORM:
                    _platform_inertia(R, prm, Ma)
                else:
                    for r in range(3):
                        v3[r] = fb[ao + r]
                    _leg_field(prm, leg, 0.0, ku, kl, v3, Ma, e3, M6, Q6)
                for r in range(3):
                    for c in range(3):
                        E += 0.5 * fb[ao + r] * Ma[r, c] * fb[ao + c]
        elif op == E_COM:  # m_p ṫ·(ω × r) and the weight's potential −m_p γ·r
            bo = prog[n, B_OFF]
            m = prm[M_P]
            r0, r1, r2 = _platform_inertia(R, prm, Ma)
            wx, wy, wz = fb[ao], fb[ao + 1], fb[ao + 2]
            E += m * (
                fb[bo] * (wy * r2 - wz * r1)
                + fb[bo + 1] * (wz * r0 - wx * r2)
                + fb[bo + 2] * (wx * r1 - wy * r0)
            )
            if leg == 1:
                E -= m * (prm[GRAVITY] * r0 + prm[GRAVITY + 1] * r1 + prm[GRAVITY + 2] * r2)
        elif op == E_C:
            e = x[o + nf + leg]
            E += 0.5 * e * e / fpar[k]
        elif op == E_R:
            for r in range(ad):
                Pd += fpar[k] * fb[ao + r] * fb[ao + r]
        elif op == F_VALVE:
            Pin += x[o + nf + leg] * fb[ao]
        elif op == E_SE:
            if law == L_INPUT:
                Pin -= sa * u[k] * fb[ao]
            elif law == L_VECTOR:  # a constant effort on the position junction: U = −e·t
                for r in range(ad):
                    E -= fpar[k + r] * x[r]
            elif law != L_GRAV_TH:  # one potential per leg (on its L̇ or ȧ source)
                L = kl[leg]
                _, U, _ = leg_energy(
                    prm, leg, prm[GRAVITY], prm[GRAVITY + 1], prm[GRAVITY + 2], b[leg, 0],
                    b[leg, 1], b[leg, 2], L * ku[leg, 0], L * ku[leg, 1], L * ku[leg, 2], L,
                    kad[leg, 0], kad[leg, 1], kad[leg, 2], kld[leg], ku[leg, 0], ku[leg, 1],
                    ku[leg, 2],
                )  # fmt: skip
                E += U
    out[0] = E
    out[1] = Pin
    out[2] = Pd
    return OK


@_jit
def energy_rate(x, u, prog, fpar, hdr, data, out):
    """out (4,) = [stored energy E (J), source power, dissipated power, dE/dt along the
    motion (W, the complex step of E in the direction dx/dt)]; returns a status."""
    n = x.shape[0]
    dx = np.empty(n)
    st = rhs(x, u, prog, fpar, hdr, data, dx)
    if st != OK:
        return st
    nf, nr = hdr[H_NF], hdr[H_NROWS]
    c = np.complex128
    X = np.empty(n, dtype=c)
    for j in range(n):
        X[j] = x[j] + 1j * H_CS * dx[j]
    U = u.astype(c)
    oc = np.empty(3, dtype=c)
    stored_and_powers(
        X, U, prog, fpar, hdr, data, np.empty(n, dtype=c), np.empty((nr, nf), dtype=c),
        np.empty(nr, dtype=c), np.empty(nr, dtype=c), np.empty((nf, nf), dtype=c),
        np.empty(nf, dtype=c), np.empty(nf, dtype=c), np.empty(N_SCR, dtype=c), oc,
    )  # fmt: skip
    for r in range(3):
        out[r] = oc[r].real
    out[3] = oc[0].imag / H_CS
    return OK


@_jit
def input_jacobian(x, u, prog, fpar, hdr, data, B):
    """Exact ∂(dx/dt)/∂u (n_x, n_u) into B by the complex step over the inputs; returns the
    status of the real evaluation."""
    return _complex_step(x, u, prog, fpar, hdr, data, B, True)
