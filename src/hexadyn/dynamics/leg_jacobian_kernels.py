"""numba kernels of the UPS legs' velocity bookkeeping: the leg vectors and rates at a pose
and twist, the time rates of the leg Jacobians K̇^L, K̇^θ, the 30-row map T_I and its rate
Ṫ_I, and the papers' gyristor matrix G_full (docs/model.md §3–§4, [Y12] eqs. (9)–(21)).

K^L_i and K^θ_i themselves are the kinematics kernels
(:func:`hexadyn.kinematics.ik_kernels.jacobian_kernel`,
:func:`~hexadyn.kinematics.ik_kernels.angular_jacobian_kernel`); here their rates along the
motion, with q̇_i = ω × q_i, Ṡ_i = q̇_i + ṫ, L̇_i = s_i·Ṡ_i, ṡ_i = (Ṡ_i − L̇_i s_i)/L_i::

    K̇^L_i = [(q̇_i × s_i + q_i × ṡ_i)ᵀ, ṡ_iᵀ]
    K̇^θ_i = (Ṁ_i − L̇_i K^θ_i)/L_i,  Ṁ_i = [(ṡ_i·q_i + s_i·q̇_i)E − q̇_i s_iᵀ − q_i ṡ_iᵀ, [ṡ_i]×]

    T_I = [K^L_1; K^θ_1; …; K^L_6; K^θ_6; E₃, 0; −[r]×, E₃]    (30, 6), r = R c
    G_full = Σ_i (m_u K^L_iᵀ K̇^L_i + I_b K^θ_iᵀ K̇^θ_i) + blockdiag([ω]× R I_P Rᵀ, 0)
             − m_p [[r]× [ṙ]×, 0; [ṙ]×, 0],   ṙ = ω × r                    ([Y12] eq. 18–21)

They serve the bond-graph views of :class:`hexadyn.BondGraphModel` (T_I, Ṫ_I, G_full), the
leg bundle :func:`hexadyn.dynamics.leg_motion.leg_kinematics` and the derived equations of
:mod:`hexadyn.bondgraph.derive_kernels` (the leg transformers' moduli and rates). Every
kernel is generic over float64 / complex128 and complex-analytic (complex step).
"""

from __future__ import annotations

import numpy as np

from hexadyn._jit import ijit as _ijit
from hexadyn._jit import jit as _jit
from hexadyn.kinematics.ik_kernels import angular_jacobian_kernel, jacobian_kernel


@_ijit
def leg_jacobians(t, R, w, td, b, p, q, S, L, s, Sd, Ld, sd, qd, KL, Kt, KLd, Ktd):
    """Every leg's vectors and rates at the pose (t (3,), R (3, 3)) and twist (ω = w (3,),
    ṫ = td (3,)): q_i = R p_i, S_i = q_i + t − b_i, L_i = √(S_i·S_i), s_i = S_i/L_i,
    q̇_i = ω × q_i, Ṡ_i = q̇_i + ṫ, L̇_i = s_i·Ṡ_i, ṡ_i = (Ṡ_i − L̇_i s_i)/L_i into q, S, s,
    Sd, sd, qd (6, 3) and L, Ld (6,); K^L (6, 6) and K^θ (6, 3, 6) (the kernels of
    :mod:`hexadyn.kinematics.ik_kernels`) and their rates K̇^L, K̇^θ (module docstring) into
    KL, Kt, KLd, Ktd. Returns False at a zero-length leg (real part)."""
    for i in range(6):
        for k in range(3):
            q[i, k] = R[k, 0] * p[i, 0] + R[k, 1] * p[i, 1] + R[k, 2] * p[i, 2]
            S[i, k] = q[i, k] + t[k] - b[i, k]
        L2 = S[i, 0] * S[i, 0] + S[i, 1] * S[i, 1] + S[i, 2] * S[i, 2]
        if L2.real == 0.0:
            return False
        Li = np.sqrt(L2)
        L[i] = Li
        for k in range(3):
            s[i, k] = S[i, k] / Li
        qx, qy, qz = q[i, 0], q[i, 1], q[i, 2]
        qd[i, 0] = w[1] * qz - w[2] * qy
        qd[i, 1] = w[2] * qx - w[0] * qz
        qd[i, 2] = w[0] * qy - w[1] * qx
        for k in range(3):
            Sd[i, k] = qd[i, k] + td[k]
        ld = s[i, 0] * Sd[i, 0] + s[i, 1] * Sd[i, 1] + s[i, 2] * Sd[i, 2]
        Ld[i] = ld
        for k in range(3):
            sd[i, k] = (Sd[i, k] - ld * s[i, k]) / Li
    jacobian_kernel(q, s, KL)
    angular_jacobian_kernel(q, s, L, Kt)
    for i in range(6):
        qx, qy, qz = q[i, 0], q[i, 1], q[i, 2]
        ux, uy, uz = s[i, 0], s[i, 1], s[i, 2]
        px, py, pz = qd[i, 0], qd[i, 1], qd[i, 2]
        dx, dy, dz = sd[i, 0], sd[i, 1], sd[i, 2]
        # K̇^L_i = [(q̇ × s + q × ṡ)ᵀ, ṡᵀ]
        KLd[i, 0] = py * uz - pz * uy + qy * dz - qz * dy
        KLd[i, 1] = pz * ux - px * uz + qz * dx - qx * dz
        KLd[i, 2] = px * uy - py * ux + qx * dy - qy * dx
        KLd[i, 3], KLd[i, 4], KLd[i, 5] = dx, dy, dz
        # K̇^θ_i = (Ṁ − L̇ K^θ)/L, Ṁ = [(ṡ·q + s·q̇)E − q̇ sᵀ − q ṡᵀ, [ṡ]×]
        inv = 1.0 / L[i]
        ld = Ld[i]
        c = dx * qx + dy * qy + dz * qz + ux * px + uy * py + uz * pz
        for r in range(3):
            for k in range(3):
                Ktd[i, r, k] = -qd[i, r] * s[i, k] - q[i, r] * sd[i, k]
            Ktd[i, r, r] += c
        Ktd[i, 0, 3], Ktd[i, 0, 4], Ktd[i, 0, 5] = 0.0, -dz, dy
        Ktd[i, 1, 3], Ktd[i, 1, 4], Ktd[i, 1, 5] = dz, 0.0, -dx
        Ktd[i, 2, 3], Ktd[i, 2, 4], Ktd[i, 2, 5] = -dy, dx, 0.0
        for r in range(3):
            for k in range(6):
                Ktd[i, r, k] = (Ktd[i, r, k] - ld * Kt[i, r, k]) * inv
    return True


@_jit
def leg_kinematics_batch(T, Rs, V, b, p, q, S, L, s, Sd, Ld, sd, qd, KL, Kt, KLd, Ktd, thd):
    """:func:`leg_jacobians` over N poses T (N, 3), Rs (N, 3, 3) and twists V (N, 6), and
    the leg angular velocities θ̇_i = K^θ_i v into thd (N, 6, 3). Returns the index of the
    first pose with a zero-length leg, or −1."""
    for n in range(T.shape[0]):
        v = V[n]
        if not leg_jacobians(
            T[n], Rs[n], v[0:3], v[3:6], b, p, q[n], S[n], L[n], s[n], Sd[n], Ld[n], sd[n],
            qd[n], KL[n], Kt[n], KLd[n], Ktd[n],
        ):  # fmt: skip
            return n
        for i in range(6):
            for r in range(3):
                a = 0.0 * v[0]
                for k in range(6):
                    a += Kt[n, i, r, k] * v[k]
                thd[n, i, r] = a
    return -1


@_ijit
def inertial_velocity_matrix_kernel(KL, Kt, r, T):
    """T (30, 6) ← T_I: rows 4i…4i+3 = [K^L_i; K^θ_i], rows 24…29 = [E₃, 0; −[r]×, E₃]
    ([Y12] eqs. 13–16) from K^L (6, 6), K^θ (6, 3, 6) and the COM arm r (3,), m, without
    the identity blocks (:func:`inertial_velocity_matrix_batch` adds them). With the rates
    K̇^L, K̇^θ and ṙ = ω × r it is Ṫ_I."""
    for i in range(6):
        for k in range(6):
            T[4 * i, k] = KL[i, k]
            for j in range(3):
                T[4 * i + 1 + j, k] = Kt[i, j, k]
    for j in range(6):
        for k in range(6):
            T[24 + j, k] = 0.0
    T[27, 1], T[27, 2] = r[2], -r[1]
    T[28, 0], T[28, 2] = -r[2], r[0]
    T[29, 0], T[29, 1] = r[1], -r[0]


@_jit
def inertial_velocity_matrix_batch(KL, Kt, r, identity, T):
    """:func:`inertial_velocity_matrix_kernel` over N poses: KL (N, 6, 6), Kt (N, 6, 3, 6),
    r (N, 3) → T (N, 30, 6); ``identity`` 1.0 adds the E₃ blocks (T_I), 0.0 leaves them
    out (Ṫ_I from the rates)."""
    for n in range(KL.shape[0]):
        inertial_velocity_matrix_kernel(KL[n], Kt[n], r[n], T[n])
        for j in range(6):
            T[n, 24 + j, j] = identity


@_ijit
def papers_gyristor(R, I_P, w, m_p, c, m_u, I_b, KL, Kt, KLd, Ktd, G):
    """G (6, 6) ← G_full of the papers' legs (module docstring; [Y12] eqs. 18–21): the legs'
    Σ m_u K^L_iᵀ K̇^L_i + I_b K^θ_iᵀ K̇^θ_i, the modulated gyrator [ω]× R I_P Rᵀ and the COM
    terms of a platform mass m_p at c (3,) (platform frame), R (3, 3), ω = w (3,)."""
    for j in range(6):
        for k in range(6):
            a = 0.0 * w[0]
            for i in range(6):
                a += m_u * KL[i, j] * KLd[i, k]
                for r in range(3):
                    a += I_b * Kt[i, r, j] * Ktd[i, r, k]
            G[j, k] = a
    # G[:3, :3] += [ω]× I_w, column by column: I_w e_k = R I_P (row k of R)
    for k in range(3):
        h0, h1, h2 = 0.0 * w[0], 0.0 * w[0], 0.0 * w[0]
        for m in range(3):
            a = 0.0 * w[0]
            for n in range(3):
                a += I_P[m, n] * R[k, n]
            h0 += R[0, m] * a
            h1 += R[1, m] * a
            h2 += R[2, m] * a
        G[0, k] += w[1] * h2 - w[2] * h1
        G[1, k] += w[2] * h0 - w[0] * h2
        G[2, k] += w[0] * h1 - w[1] * h0
    # the COM: m_p A_cᵀ Ȧ_c, A_c = [−[r]×, E₃], r = R c, ṙ = ω × r
    rx = R[0, 0] * c[0] + R[0, 1] * c[1] + R[0, 2] * c[2]
    ry = R[1, 0] * c[0] + R[1, 1] * c[1] + R[1, 2] * c[2]
    rz = R[2, 0] * c[0] + R[2, 1] * c[1] + R[2, 2] * c[2]
    dx, dy, dz = w[1] * rz - w[2] * ry, w[2] * rx - w[0] * rz, w[0] * ry - w[1] * rx
    # [r]× [ṙ]× = ṙ rᵀ − (r·ṙ) E
    rd = rx * dx + ry * dy + rz * dz
    rv = (rx, ry, rz)
    dv = (dx, dy, dz)
    for j in range(3):
        for k in range(3):
            G[j, k] -= m_p * (dv[j] * rv[k] - (rd if j == k else 0.0))
    G[3, 1] += m_p * dz
    G[3, 2] -= m_p * dy
    G[4, 0] -= m_p * dz
    G[4, 2] += m_p * dx
    G[5, 0] += m_p * dy
    G[5, 1] -= m_p * dx


@_jit
def papers_gyristor_batch(Rs, I_P, W, m_p, c, m_u, I_b, KL, Kt, KLd, Ktd, G):
    """:func:`papers_gyristor` over N poses: Rs (N, 3, 3), W (N, 3), KL, KLd (N, 6, 6),
    Kt, Ktd (N, 6, 3, 6) → G (N, 6, 6)."""
    for n in range(Rs.shape[0]):
        papers_gyristor(Rs[n], I_P, W[n], m_p, c, m_u, I_b, KL[n], Kt[n], KLd[n], Ktd[n], G[n])
