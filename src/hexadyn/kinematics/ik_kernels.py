"""numba kernels of the inverse kinematics and the leg Jacobians, one pose at a time and
looped over a batch of poses ([Y08] eqs. 4–12 = [Y12] eqs. 4–10; docs/model.md §3).

A pose (t (3,), R (3, 3)) gives the arms q_i = R p_i, the platform joints P_i = t + q_i and,
through the leg kernel of the leg type (:func:`hexadyn.legs.ups.ups_leg_kernel`,
:func:`hexadyn.legs.pss.pss_leg_kernel`; ``kind`` = :data:`UPS` or :data:`PSS`), the
actuator coordinates ρ_i, the leg/rod unit vectors and the gradient vectors a_i
(ρ̇_i = a_i·Ṗ_i). The actuator Jacobian rows are K_i = [(q_i × a_i)ᵀ, a_iᵀ]; for UPS legs
this is K^L of [Y08] eq. (11) and K^θ_i = (1/L_i)[(s_i·q_i)E − q_i s_iᵀ, [s_i]×] is the leg
angular-velocity Jacobian of [Y08] eq. (12).

Arguments of every kernel: b (6, 3) base joints (PSS: slider hinges at zero stroke), p (6, 3)
platform joints in the platform frame, e (6, 3) drive axes and c (6,) rod lengths (PSS legs;
any (6, 3) and (6,) arrays for UPS legs), all in metres. The Python wrappers are in
:mod:`hexadyn.kinematics.ik`; the forward kinematics kernel
(:mod:`hexadyn.kinematics.fk_kernels`) calls :func:`legs_kernel` and :func:`jacobian_kernel`.
"""

from __future__ import annotations

import numpy as np

from hexadyn._jit import ijit, jit
from hexadyn.legs.pss import pss_leg_kernel
from hexadyn.legs.ups import ups_leg_kernel
from hexadyn.rotations import cross_kernel

#: leg-type codes of the kernels
UPS, PSS = 0, 1


@ijit
def legs_kernel(kind, b, p, e, c, t, R, q, P, coords, unit, grad, ok):
    """Inverse kinematics of one pose: q (6, 3) = R p_i, P (6, 3) = t + q_i, coords (6,) the
    actuator coordinates, unit (6, 3) the leg/rod unit vectors, grad (6, 3) the gradient
    vectors, ok (6,) bool whether leg i reaches its joint. Returns True if every leg does."""
    all_ok = True
    for i in range(6):
        for k in range(3):
            q[i, k] = R[k, 0] * p[i, 0] + R[k, 1] * p[i, 1] + R[k, 2] * p[i, 2]
            P[i, k] = q[i, k] + t[k]
        if kind == UPS:
            coords[i], ok[i] = ups_leg_kernel(b, P, unit, i)
            for k in range(3):
                grad[i, k] = unit[i, k]
        else:
            coords[i], ok[i] = pss_leg_kernel(b, e, c, P, unit, grad, i)
        all_ok = all_ok and ok[i]
    return all_ok


@ijit
def jacobian_row(q, grad, i, K):
    """K[i] (6,) ← [(q_i × a_i)ᵀ, a_iᵀ], row i of the actuator Jacobian from the arms q
    (6, 3) and gradients grad (6, 3) (UPS legs: a_i = s_i, K^L of [Y08] eq. 11)."""
    ax, ay, az = grad[i, 0], grad[i, 1], grad[i, 2]
    K[i, 0], K[i, 1], K[i, 2] = cross_kernel(q[i, 0], q[i, 1], q[i, 2], ax, ay, az)
    K[i, 3], K[i, 4], K[i, 5] = ax, ay, az


@ijit
def jacobian_kernel(q, grad, K):
    """K (6, 6) ← rows [(q_i × a_i)ᵀ, a_iᵀ] from the arms q (6, 3) and gradients grad (6, 3)."""
    for i in range(6):
        jacobian_row(q, grad, i, K)


@ijit
def angular_jacobian_leg(q, s, L, i, Kti):
    """Kti (3, 6) ← K^θ_i = (1/L_i)[(s_i·q_i)E − q_i s_iᵀ, [s_i]×] ([Y08] eq. 12) from the
    arms q (6, 3), unit leg vectors s (6, 3) and leg lengths L (6,) (L_i > 0)."""
    inv = 1.0 / L[i]
    sq = s[i, 0] * q[i, 0] + s[i, 1] * q[i, 1] + s[i, 2] * q[i, 2]
    for r in range(3):
        for k in range(3):
            Kti[r, k] = -q[i, r] * s[i, k]
        Kti[r, r] += sq
    sx, sy, sz = s[i, 0], s[i, 1], s[i, 2]
    Kti[0, 3], Kti[0, 4], Kti[0, 5] = 0.0, -sz, sy
    Kti[1, 3], Kti[1, 4], Kti[1, 5] = sz, 0.0, -sx
    Kti[2, 3], Kti[2, 4], Kti[2, 5] = -sy, sx, 0.0
    for r in range(3):
        for k in range(6):
            Kti[r, k] *= inv


@ijit
def angular_jacobian_kernel(q, s, L, Kt):
    """Kt (6, 3, 6) ← K^θ_i of every leg (:func:`angular_jacobian_leg`)."""
    for i in range(6):
        angular_jacobian_leg(q, s, L, i, Kt[i])


@jit
def leg_state_batch(kind, b, p, e, c, T, R, q, P, base, S, coords, unit, grad, ok):
    """:func:`legs_kernel` over N poses T (N, 3), R (N, 3, 3), and the leg vectors S (N, 6, 3)
    from the base-side joint to the platform joint. PSS legs: base (N, 6, 3) ← the slider
    hinges C_i = C_i⁰ + Δl_i e_i, S_i = P_i − C_i; UPS legs: S_i = P_i − b_i and ``base`` is
    not written (the base joints are b; any array will do, and ``grad`` may be ``unit``)."""
    for n in range(T.shape[0]):
        legs_kernel(kind, b, p, e, c, T[n], R[n], q[n], P[n], coords[n], unit[n], grad[n], ok[n])
        Pn, Sn = P[n], S[n]
        if kind == UPS:
            for i in range(6):
                for k in range(3):
                    Sn[i, k] = Pn[i, k] - b[i, k]
        else:
            bn, cn = base[n], coords[n]
            for i in range(6):
                for k in range(3):
                    bn[i, k] = b[i, k] + cn[i] * e[i, k]
                    Sn[i, k] = Pn[i, k] - bn[i, k]


@jit
def jacobian_batch(q, grad, K):
    """:func:`jacobian_kernel` over N poses: q, grad (N, 6, 3) → K (N, 6, 6)."""
    for n in range(q.shape[0]):
        jacobian_kernel(q[n], grad[n], K[n])


@jit
def angular_jacobian_batch(q, s, L, Kt):
    """:func:`angular_jacobian_kernel` over N poses: q, s (N, 6, 3), L (N, 6) → Kt (N, 6, 3, 6)."""
    for n in range(q.shape[0]):
        angular_jacobian_kernel(q[n], s[n], L[n], Kt[n])


@jit
def coordinates_jacobian_batch(kind, b, p, e, c, T, R, coords, K, ok):
    """Actuator coordinates coords (N, 6), Jacobians K (N, 6, 6) and reach ok (N, 6) of N
    poses T (N, 3), R (N, 3, 3), without keeping the rest of the leg state."""
    q = np.empty((6, 3))
    P = np.empty((6, 3))
    unit = np.empty((6, 3))
    grad = np.empty((6, 3))
    for n in range(T.shape[0]):
        legs_kernel(kind, b, p, e, c, T[n], R[n], q, P, coords[n], unit, grad, ok[n])
        jacobian_kernel(q, grad, K[n])
