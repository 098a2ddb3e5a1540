"""Compiled kernels of the linear models at rest (docs/model.md §11).

* The papers' state matrix Φ (12, 12) over [ω, ṫ, i] at rest with the pose frozen
  ([Y08] eq. (47), [Y12] eqs. (48)–(52), motor equation as in docs/model.md §13 item 7)::

      Φ = [[A, B], [C, D]],   A = −Ĩ⁻¹ (R_L K^LᵀK^L + R_θ Σ_i K^θ_iᵀK^θ_i),
                              B = Kt Ĩ⁻¹ K^Lᵀ,   C = −(Kt/La) K^L,   D = −(Ra/La) E₆.

  :func:`state_matrix_data` (one pose) takes Ĩ from the model kernel at rest
  (:func:`hexadyn.dynamics.model_kernels._terms`, both leg models) and assembles Φ
  (:func:`_phi_from_inertia`, Cholesky); :func:`state_matrix_batch` is its loop over a
  leading axis of poses. The leg geometry comes from the inverse-kinematics kernels of
  :mod:`hexadyn.kinematics.ik_kernels`; with s_i a unit vector,
  K^θ_iᵀK^θ_i = (J_iᵀJ_i − K^L_iᵀK^L_i)/L_i², J_i = [−[q_i]×, E₃], so no K^θ is formed.
* :func:`minimal_state_matrix`: the 18-state A over z = [δt, δφ, ω, ṫ, i],
  R = exp([δφ]×) R₀ (δφ a base-frame rotation vector), from the 19-state Jacobian
  ∂rhs/∂x by the chain rule: ∂q/∂δφ = ½ [0; δφ] ⊗ q₀ and δφ̇ = J_l(δφ)⁻¹ ω, whose
  derivative at δφ = 0 is ½ [ω]× along δφ and E₃ along ω (docs/model.md §11.2).
  :func:`holding_state_matrix` is that A at the holding equilibrium of a pose (rest, the
  holding currents of the model's inverse-dynamics kernel, the holding voltages Ra·i), with
  the 19-state Jacobian of the model kernel; :func:`holding_state_matrix_batch` its loop.

Status codes are those of :mod:`hexadyn.dynamics.params` (OK, NOT_PD: Ĩ not positive
definite, ZERO_LEG: a leg of zero length, and those of the model kernel).
"""

from __future__ import annotations

import math

import numpy as np

from hexadyn._jit import ijit, jit
from hexadyn.dynamics.model_kernels import N_WS, _terms, _unpack, jacobian
from hexadyn.dynamics.model_pose_kernels import inverse_dynamics_entry
from hexadyn.dynamics.params import KT as PRM_KT
from hexadyn.dynamics.params import LA as PRM_LA
from hexadyn.dynamics.params import NOT_PD, OK, ZERO_LEG
from hexadyn.dynamics.params import R_L as PRM_R_L
from hexadyn.dynamics.params import R_THETA as PRM_R_THETA
from hexadyn.dynamics.params import RA as PRM_RA
from hexadyn.kinematics.ik_kernels import UPS, jacobian_kernel, legs_kernel
from hexadyn.linalg_kernels import chol_solve6, chol_substitute6

#: the leg kernel's drive axes and rod lengths (PSS legs only; unused for UPS legs)
_NO_AXES = np.zeros((6, 3))
_NO_RODS = np.zeros(6)

__all__ = [
    "NOT_PD",
    "OK",
    "ZERO_LEG",
    "minimal_state_matrix",
    "holding_state_matrix",
    "holding_state_matrix_batch",
    "state_matrix_batch",
    "state_matrix_data",
]


@ijit
def _phi_from_inertia(t, R, b, p, M, R_L, R_th, Kt, La, Ra, PHI):
    """Φ (12, 12) into PHI at the pose (t (3,) m, R (3, 3)) from Ĩ (6, 6) in M (overwritten
    by its Cholesky factor). Friction R_L (N·s/m), R_θ (N·m·s/rad); motor Kt (N/A), La (H),
    Ra (Ω). Returns OK, NOT_PD or ZERO_LEG."""
    KL = np.empty((6, 6))
    q = np.empty((6, 3))
    s = np.empty((6, 3))
    L = np.empty(6)
    ok = np.empty(6, dtype=np.bool_)
    # inverse kinematics (arms q_i, unit leg vectors s_i, lengths L_i), K^L_i = [q × s, s]
    if not legs_kernel(UPS, b, p, _NO_AXES, _NO_RODS, t, R, q, np.empty((6, 3)), L, s, s, ok):
        return ZERO_LEG
    jacobian_kernel(q, s, KL)
    Fr = np.zeros((6, 6))
    for i in range(6):
        qx, qy, qz = q[i, 0], q[i, 1], q[i, 2]
        L2 = L[i] * L[i]
        # Fr += (R_L − R_θ/L²) K^L_iᵀK^L_i + (R_θ/L²) J_iᵀJ_i
        c2 = R_th / L2
        c1 = R_L - c2
        for a in range(6):
            for c in range(6):
                Fr[a, c] += c1 * KL[i, a] * KL[i, c]
        if R_th != 0.0:
            # J_iᵀJ_i = [[|q|²E − q qᵀ, [q]×], [−[q]×, E]]
            q2 = qx * qx + qy * qy + qz * qz
            Fr[0, 0] += c2 * (q2 - qx * qx)
            Fr[1, 1] += c2 * (q2 - qy * qy)
            Fr[2, 2] += c2 * (q2 - qz * qz)
            Fr[0, 1] -= c2 * qx * qy
            Fr[1, 0] -= c2 * qx * qy
            Fr[0, 2] -= c2 * qx * qz
            Fr[2, 0] -= c2 * qx * qz
            Fr[1, 2] -= c2 * qy * qz
            Fr[2, 1] -= c2 * qy * qz
            Fr[0, 4] -= c2 * qz
            Fr[4, 0] -= c2 * qz
            Fr[0, 5] += c2 * qy
            Fr[5, 0] += c2 * qy
            Fr[1, 3] += c2 * qz
            Fr[3, 1] += c2 * qz
            Fr[1, 5] -= c2 * qx
            Fr[5, 1] -= c2 * qx
            Fr[2, 3] -= c2 * qy
            Fr[3, 2] -= c2 * qy
            Fr[2, 4] += c2 * qx
            Fr[4, 2] += c2 * qx
            Fr[3, 3] += c2
            Fr[4, 4] += c2
            Fr[5, 5] += c2
    col = np.empty(6)
    # the first column factorises M (C Cᵀ = Ĩ in its lower triangle), the rest reuse C
    for i in range(6):
        col[i] = Fr[i, 0]
    if not chol_solve6(M, col.copy(), col):
        return NOT_PD
    for i in range(6):
        PHI[i, 0] = -col[i]
    for j in range(1, 12):
        # columns of Ĩ⁻¹ [Fr, K^Lᵀ]
        for i in range(6):
            col[i] = Fr[i, j] if j < 6 else KL[j - 6, i]
        chol_substitute6(M, col)
        for i in range(6):
            PHI[i, j] = -col[i] if j < 6 else Kt * col[i]
    for i in range(6):
        for j in range(6):
            PHI[6 + i, j] = -(Kt / La) * KL[i, j]
            PHI[6 + i, 6 + j] = -(Ra / La) if i == j else 0.0
    return OK


@jit
def state_matrix_data(t, R, b, p, prm, PHI):
    """Φ (12, 12) into PHI at one pose of a model given by its kernel data (b, p, prm of
    :func:`hexadyn.dynamics.params.pack`): Ĩ from the model kernel at rest
    (:func:`hexadyn.dynamics.model_kernels._terms`). Returns a status."""
    M = np.empty((6, 6))
    st = _terms(t, R, np.zeros(6), b, p, prm, np.empty((6, 6)), M, np.empty(6), np.empty(6))
    if st != OK:
        return st
    return _phi_from_inertia(
        t, R, b, p, M, prm[PRM_R_L], prm[PRM_R_THETA], prm[PRM_KT], prm[PRM_LA], prm[PRM_RA], PHI
    )


@jit
def state_matrix_batch(T, Rs, data, PHI, status):
    """:func:`state_matrix_data` over N poses: T (N, 3), Rs (N, 3, 3), the packed kernel data
    of the model → PHI (N, 12, 12), status (N,) (serial: Φ is far cheaper than its
    eigenvalues)."""
    b, p, prm = _unpack(data)
    for k in range(T.shape[0]):
        status[k] = state_matrix_data(T[k], Rs[k], b, p, prm, PHI[k])


@jit
def minimal_state_matrix(J, x, A):
    """A (n − 1, n − 1) over z = [δt, δφ, ω, ṫ, the rest] from J (n, n) = ∂rhs/∂x at the
    state x (n,) = [t, quaternion, ω, ṫ, the rest] (its quaternion of unit norm;
    R = exp([δφ]×) R₀): n = 19 for the papers' state (the rest: the currents), any n ≥ 13
    for a derived model's state (docs/actuators.md)."""
    n = J.shape[0]
    w, vx, vy, vz = x[3], x[4], x[5], x[6]
    # ∂q/∂δφ (4, 3) = ½ [[−vᵀ], [w E − [v]×]]
    G = np.empty((4, 3))
    G[0, 0], G[0, 1], G[0, 2] = -0.5 * vx, -0.5 * vy, -0.5 * vz
    G[1, 0], G[1, 1], G[1, 2] = 0.5 * w, 0.5 * vz, -0.5 * vy
    G[2, 0], G[2, 1], G[2, 2] = -0.5 * vz, 0.5 * w, 0.5 * vx
    G[3, 0], G[3, 1], G[3, 2] = 0.5 * vy, -0.5 * vx, 0.5 * w
    for i in range(n - 1):
        for j in range(n - 1):
            A[i, j] = 0.0
    for k in range(3):
        A[k, 9 + k] = 1.0  # d δt/dt = ṫ
        A[3 + k, 6 + k] = 1.0  # d δφ/dt = ω + ½ ω × δφ + O(δφ²)
    ox, oy, oz = x[7], x[8], x[9]
    A[3, 4], A[3, 5] = -0.5 * oz, 0.5 * oy
    A[4, 3], A[4, 5] = 0.5 * oz, -0.5 * ox
    A[5, 3], A[5, 4] = -0.5 * oy, 0.5 * ox
    for i in range(n - 7):
        r = 7 + i
        for j in range(3):
            A[6 + i, j] = J[r, j]
            a = 0.0
            for m in range(4):
                a += J[r, 3 + m] * G[m, j]
            A[6 + i, 3 + j] = a
        for j in range(n - 7):
            A[6 + i, 6 + j] = J[r, 7 + j]


@jit
def holding_state_matrix(t, R, q, data, A, i0, ws):
    """The full linearisation A (18, 18) at the holding equilibrium of one pose: t (3,) m,
    R (3, 3), q (4,) its scalar-first quaternion; the holding currents (6,), A, into i0;
    ``ws`` (N_WS,) the model kernels' work vector. Returns a status (the model kernels')."""
    F = np.empty(6)
    zero = np.zeros(6)
    st = inverse_dynamics_entry(t, R, zero, zero, data, F, np.empty(6), ws)
    if st != OK:
        return st
    b, p, prm = _unpack(data)
    x = np.zeros(19)
    nq = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    for k in range(3):
        x[k] = t[k]
    for k in range(4):
        x[3 + k] = q[k] / nq
    u = np.empty(6)
    for k in range(6):
        i0[k] = F[k] / prm[PRM_KT]
        x[13 + k] = i0[k]
        u[k] = prm[PRM_RA] * i0[k]
    J = np.empty((19, 19))
    st = jacobian(x, u, b, p, prm, 0, J, ws)
    if st != OK:
        return st
    minimal_state_matrix(J, x, A)
    return OK


@jit
def holding_state_matrix_batch(T, Rs, Qs, data, A, I0, status):
    """:func:`holding_state_matrix` over N poses: T (N, 3), Rs (N, 3, 3), Qs (N, 4) → A
    (N, 18, 18), I0 (N, 6), status (N,)."""
    ws = np.empty(N_WS)
    for k in range(T.shape[0]):
        status[k] = holding_state_matrix(T[k], Rs[k], Qs[k], data, A[k], I0[k], ws)
