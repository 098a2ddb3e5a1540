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

Element laws are the kernels of :mod:`hexadyn.bondgraph.element_law_kernels`: the leg
Jacobian blocks K^L_i, K^θ_i and their rates
(:func:`hexadyn.dynamics.leg_jacobian_kernels.leg_jacobians`, docs/model.md §3), the leg
inertia field, gravity and Christoffel terms of
:func:`hexadyn.dynamics.leg_kernels.leg_terms`, the platform inertia about its frame origin
and the terms of a centre of mass off it (op ``E_COM``). The solve M ḟ = Q is
:func:`hexadyn.linalg_kernels.chol_solve`.
"""

from __future__ import annotations

import numpy as np

from hexadyn._jit import ijit as _ijit
from hexadyn._jit import jit as _jit
from hexadyn.bondgraph.element_law_kernels import (  # noqa: F401 (the law codes, for derive)
    L_AT,
    L_AW,
    L_CONST,
    L_GRAV_A,
    L_GRAV_L,
    L_GRAV_TH,
    L_INPUT,
    L_KLT,
    L_KLW,
    L_KTT,
    L_KTW,
    L_LEGFIELD,
    L_PLATFORM,
    L_VECTOR,
    com_terms,
    leg_field,
    legs,
    mtf,
    mtf_rate,
    platform_inertia,
    valve,
)
from hexadyn.dynamics.leg_kernels import leg_energy
from hexadyn.dynamics.params import (
    BAD_INPUT,
    BAD_STATE,
    DATA_PLATFORM,
    DATA_PRM,
    GRAVITY,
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

#: complex-step size of the Jacobian
H_CS = 1e-30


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
    kq, _, kl, ku, _, _, _, kqd, KL, Kt, KLd, Ktd = lg
    o = hdr[H_NCFG]
    f = x[o : o + nf]
    zero = 0.0 * x[0]  # a zero of x's dtype (x is finite)
    if o > 0:
        _rot_from_quat(x[3:7], R)
        if not legs(x, f, colw, colt, R, b, p, lg):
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
            mtf(law, leg, v3, o3, kq, KL, Kt)
            for r in range(ad):
                fb[ao + r] = o3[r]
            mtf_rate(law, leg, v3, e3, kqd, KLd, Ktd)
            for r in range(3):
                v3[r] = cb[bo + r] if r < bd else 0.0
            mtf(law, leg, v3, o3, kq, KL, Kt)
            for r in range(ad):
                cb[ao + r] = o3[r] + e3[r]
            for j in range(blo, bhi):
                for r in range(3):
                    v3[r] = Tb[bo + r, j] if r < bd else 0.0
                mtf(law, leg, v3, o3, kq, KL, Kt)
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
                platform_inertia(R, prm, Ma)
            else:  # L_LEGFIELD: M_a and the Christoffel force C_a ȧ (gravity off)
                for r in range(3):
                    v3[r] = fb[ao + r]
                if not leg_field(prm, leg, 0.0, ku, kl, v3, Ma, e3, M6, Q6):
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
                if not leg_field(prm, leg, 1.0, ku, kl, v3, Ma, o3, M6, Q6):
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
            platform_inertia(R, prm, Ma)
            for r in range(3):
                o3[r] = Ma[r, 0] * wx + Ma[r, 1] * wy + Ma[r, 2] * wz
            e3[0] = wy * o3[2] - wz * o3[1]
            e3[1] = wz * o3[0] - wx * o3[2]
            e3[2] = wx * o3[1] - wy * o3[0]
            _add_effort(Tb, ao, 3, alo, ahi, sa, e3, Q)
        elif op == E_COM:  # the COM off the frame origin; leg = 1: with the weight
            com_terms(R, prm, ao, alo, ahi, bo, blo, bhi, Tb, cb, fb, Mm, Q, leg == 1)
        elif op == E_C:  # effort state e = x[o + nf + leg]; ė = (1/C) s f, fpar[k] = 1/C
            e3[0] = x[o + nf + leg]
            _add_effort(Tb, ao, 1, alo, ahi, sa, e3, Q)
            dx[o + nf + leg] = fpar[k] * sa * fb[ao]
        elif op == F_VALVE:  # orifice flow into a chamber, command u[law], pressure x[.]
            cb[ao] = 0.0  # (T = 0: no columns)
            fb[ao] = valve(u[law], x[o + nf + leg], fpar[k], fpar[k + 1], fpar[k + 2], fpar[k + 3])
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
    (n_x, n_u)) by the complex step through :func:`run`, column by column; with two more
    rows in ``out`` (n_x + 2, ·) through :func:`stored_and_powers`, whose source and
    dissipated powers fill rows n_x and n_x + 1. Returns the status of the real
    evaluation."""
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
    powers = out.shape[0] > n
    oc = np.empty(3, dtype=c)
    for j in range(out.shape[1]):
        if wrt_input:
            U[j] = u[j] + 1j * H_CS
        else:
            X[j] = x[j] + 1j * H_CS
        if powers:
            stored_and_powers(X, U, prog, fpar, hdr, data, D, Tb, cb, fb, Mm, Q, acc, scr, oc)
            out[n, j] = oc[1].imag / H_CS
            out[n + 1, j] = oc[2].imag / H_CS
        else:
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


@_jit
def jacobian_with_powers(x, u, prog, fpar, hdr, data, J):
    """Exact ∂(dx/dt, P_sources, P_dissipated)/∂x (n_x + 2, n_x) into J by the complex
    step (the Newton matrix of a run that integrates the energies); returns the status of
    the real evaluation."""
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
                    platform_inertia(R, prm, Ma)
                else:
                    for r in range(3):
                        v3[r] = fb[ao + r]
                    leg_field(prm, leg, 0.0, ku, kl, v3, Ma, e3, M6, Q6)
                for r in range(3):
                    for c in range(3):
                        E += 0.5 * fb[ao + r] * Ma[r, c] * fb[ao + c]
        elif op == E_COM:  # m_p ṫ·(ω × r) and the weight's potential −m_p γ·r
            bo = prog[n, B_OFF]
            m = prm[M_P]
            r0, r1, r2 = platform_inertia(R, prm, Ma)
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
