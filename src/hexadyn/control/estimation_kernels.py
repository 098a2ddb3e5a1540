"""numba kernels of the extended Kalman filter on the model (docs/guide.md §6.2).

The filter's state is the model state x (19,) = [t | q_wxyz | ω | ṫ | i]; its covariance P
(18, 18) is over the minimal coordinates z = [δt, δφ, ω, ṫ, i] of
:func:`hexadyn.dynamics.linearize_kernels.minimal_state_matrix` (R = exp([δφ]×) R̂). Per
sample period T_s, with the held voltages u:

* prediction: x̂ advanced by the loop's RK4 sub-steps of the model's rhs kernel
  (:func:`hexadyn.control.closed_loop_kernels._plant`), P ← Φ P Φᵀ + Q T_s with
  Φ = M^s, M = Σ_{k≤4} (A h)^k / k! (the RK4 transition matrix of ż = A z, h = T_s/s),
  A from the model's exact Jacobian (:func:`hexadyn.dynamics.model_kernels.jacobian`) mapped
  by :func:`~hexadyn.dynamics.linearize_kernels.minimal_state_matrix`;
* update with the encoder lengths L̃ (6,) (the currents, if measured; the IMU's angular rate
  R̂ᵀω̂ with ∂/∂δφ = R̂ᵀ[ω̂]×, ∂/∂ω = R̂ᵀ, if it has gyro noise): h(x) = L(t, R)
  (:func:`hexadyn.control.closed_loop_kernels._legs`), H = [K^L_ṫ, K^L_ω, 0] (δL = K^L
  [δφ; δt]), S = H P Hᵀ + R_m, K = P Hᵀ S⁻¹, δz = K (y − h(x̂)), t̂ += δt, R̂ ← exp([δφ]×) R̂,
  the rest added; P ← (E − K H) P (E − K H)ᵀ + K R_m Kᵀ (Joseph form).
"""

from __future__ import annotations

import numpy as np

from hexadyn._jit import ijit, jit
from hexadyn.control.closed_loop_kernels import M_GYRO, M_LENGTHS, _legs, _plant
from hexadyn.dynamics.linearize_kernels import minimal_state_matrix
from hexadyn.dynamics.model_kernels import _rot_from_quat, _unpack, jacobian
from hexadyn.dynamics.params import OK
from hexadyn.rotations import exp_so3_kernel, quat_wxyz_from_matrix_kernel

#: the filter's parameter vector: T_s (s), RK4 sub-steps, v_limit (V, ≤ 0 none), delay
#: (0 or 1 samples), encoder variance (m²), current variance (A², ≤ 0: currents not
#: measured), process noise intensities of v̇ (angular, linear: (rad/s²)²·s, (m/s²)²·s) and
#: of di/dt (A²/s), the initial σ of the twist (m/s, rad/s) and of the currents (A), the
#: length of the model data, then the model's kernel data, then the inner controller's p
E_TS, E_SUB, E_VLIM, E_DELAY, E_RL, E_RI, E_QW, E_QV, E_QI, E_P0V, E_P0I, E_NDATA = range(12)
#: the gyro's variance ((rad/s)², ≤ 0: the IMU's angular rate not used)
E_RG = 12
E_HDR = 13
#: the filter's state: [started flag, x̂ (19), P (18×18 row-major), held u (6), the
#: estimate the controller was given at the last sample (19)]
Z_FLAG, Z_X, Z_P, Z_U, Z_XC, N_Z = 0, 1, 20, 344, 350, 369


@ijit
def _predict(xh, P, u, Ts, sub, b, p, prm, qd):
    """One period of the prediction (module doc); qd (18,) the process-noise intensities.
    Returns a status."""
    J = np.empty((19, 19))
    ws = np.zeros(2)
    st = jacobian(xh, u, b, p, prm, 0, J, ws)
    if st != OK:
        return st
    A = np.empty((18, 18))
    minimal_state_matrix(J, xh, A)
    h = Ts / sub
    Ah = A * h
    M = np.eye(18)
    T = np.eye(18)
    for k in range(1, 5):
        T = T @ Ah / k
        M += T
    Phi = np.eye(18)
    for _ in range(sub):
        Phi = M @ Phi
    Pn = Phi @ P @ Phi.T
    for k in range(18):
        Pn[k, k] += qd[k] * Ts
    P[:, :] = 0.5 * (Pn + Pn.T)
    k1 = np.empty(19)
    k2 = np.empty(19)
    k3 = np.empty(19)
    k4 = np.empty(19)
    xt = np.empty(19)
    sR = np.empty((3, 3))
    s6 = np.empty((4, 6))
    sKL = np.empty((6, 6))
    sM = np.empty((6, 6))
    for _ in range(sub):
        st = _plant(True, xh, u, b, p, prm, k1, ws, sR, s6[0], s6[1], sKL, sM, s6[2], s6[3])
        if st != OK:
            return st
        for k in range(19):
            xt[k] = xh[k] + h / 2 * k1[k]
        _plant(False, xt, u, b, p, prm, k2, ws, sR, s6[0], s6[1], sKL, sM, s6[2], s6[3])
        for k in range(19):
            xt[k] = xh[k] + h / 2 * k2[k]
        _plant(False, xt, u, b, p, prm, k3, ws, sR, s6[0], s6[1], sKL, sM, s6[2], s6[3])
        for k in range(19):
            xt[k] = xh[k] + h * k3[k]
        _plant(False, xt, u, b, p, prm, k4, ws, sR, s6[0], s6[1], sKL, sM, s6[2], s6[3])
        for k in range(19):
            xh[k] += h / 6 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k])
    nq = np.sqrt(xh[3] ** 2 + xh[4] ** 2 + xh[5] ** 2 + xh[6] ** 2)
    for k in range(4):
        xh[3 + k] /= nq
    return OK


@ijit
def _update(xh, P, y, cur, gyro, b, p, rl, ri, rg):
    """The measurement update (module doc) with the encoder lengths y (6,) m, for ri > 0 the
    measured currents cur (6,) A, for rg > 0 the IMU's angular rate gyro (3,) rad/s
    (h = R̂ᵀω̂, ∂h/∂δφ = R̂ᵀ[ω̂]×, ∂h/∂ω = R̂ᵀ)."""
    nc = 6 if ri > 0.0 else 0
    m = 6 + nc + (3 if rg > 0.0 else 0)
    R = np.empty((3, 3))
    _rot_from_quat(xh[3:7], R)
    L = np.empty(6)
    Ld = np.empty(6)
    _legs(xh[0:3], R, xh[7:13], b, p, L, Ld)
    KL = np.zeros((6, 6))  # K^L: the columns of the unit twists
    e = np.zeros(6)
    Lu = np.empty(6)
    for c in range(6):
        e[c] = 1.0
        _legs(xh[0:3], R, e, b, p, Lu, Ld)
        for r in range(6):
            KL[r, c] = Ld[r]
        e[c] = 0.0
    H = np.zeros((m, 18))
    innov = np.empty(m)
    Rm = np.zeros((m, m))
    for r in range(6):
        for c in range(3):
            H[r, c] = KL[r, 3 + c]  # δt
            H[r, 3 + c] = KL[r, c]  # δφ
        innov[r] = y[r] - L[r]
        Rm[r, r] = rl
    if nc > 0:
        for r in range(6):
            H[6 + r, 12 + r] = 1.0
            innov[6 + r] = cur[r] - xh[13 + r]
            Rm[6 + r, 6 + r] = ri
    if rg > 0.0:
        w = xh[7:10]
        W = np.zeros((3, 3))  # [ω̂]×
        W[0, 1], W[0, 2], W[1, 2] = -w[2], w[1], -w[0]
        W[1, 0], W[2, 0], W[2, 1] = w[2], -w[1], w[0]
        RtW = R.T @ W
        for r in range(3):
            g = 6 + nc + r
            hw = 0.0
            for c in range(3):
                hw += R[c, r] * w[c]
                H[g, 3 + c] = RtW[r, c]
                H[g, 6 + c] = R[c, r]
            innov[g] = gyro[r] - hw
            Rm[g, g] = rg
    S = H @ P @ H.T + Rm
    K = np.linalg.solve(S, H @ P).T  # P Hᵀ S⁻¹ (S, P symmetric)
    d = K @ innov
    for k in range(3):
        xh[k] += d[k]
    E = np.empty((3, 3))
    exp_so3_kernel(d[3], d[4], d[5], E)
    q = np.empty(4)
    quat_wxyz_from_matrix_kernel(E @ R, q)
    for k in range(4):
        xh[3 + k] = q[k]
    for k in range(12):
        xh[7 + k] += d[6 + k]
    IKH = np.eye(18) - K @ H
    Pn = IKH @ P @ IKH.T + K @ Rm @ K.T
    P[:, :] = 0.5 * (Pn + Pn.T)


@jit
def ekf_estimate(x, z, p, xc):
    """The filter's part before the controller at a sample: the estimate xc (19,) of the
    present state from the measurement x (≥ 25,: the measured state, then the encoder
    lengths) (module doc); z (:data:`N_Z`,) the filter's state, p its parameters. Delay 0:
    update, xc the posterior; delay 1 (the measurement of the previous sample): update,
    predict one period with the held voltages, xc the prior. Returns a status."""
    nd = int(p[E_NDATA])
    b, pp, prm = _unpack(p[E_HDR : E_HDR + nd])
    xh = z[Z_X : Z_X + 19]
    P = z[Z_P:Z_U].reshape((18, 18))
    if z[Z_FLAG] == 0.0:  # the first sample: start at the measured state
        z[Z_FLAG] = 2.0 if p[E_DELAY] > 0.0 else 1.0
        for k in range(19):
            xh[k] = x[k]
        for k in range(18):
            for m in range(18):
                P[k, m] = 0.0
        for k in range(6):
            P[k, k] = p[E_RL]
            P[6 + k, 6 + k] = p[E_P0V] ** 2
            P[12 + k, 12 + k] = p[E_P0I] ** 2
    else:
        if z[Z_FLAG] == 1.0:  # (with delay 1 the second sample holds the first measurement)
            y, gy = x[M_LENGTHS : M_LENGTHS + 6], x[M_GYRO : M_GYRO + 3]
            _update(xh, P, y, x[13:19], gy, b, pp, p[E_RL], p[E_RI], p[E_RG])
        z[Z_FLAG] = 1.0
        if p[E_DELAY] > 0.0:
            st = _predict(xh, P, z[Z_U:N_Z], p[E_TS], int(p[E_SUB]), b, pp, prm, _qd(p))
            if st != OK:
                return st
    for k in range(19):
        xc[k] = xh[k]
        z[Z_XC + k] = xh[k]
    return OK


@ijit
def _qd(p):
    qd = np.zeros(18)
    for k in range(3):
        qd[6 + k] = p[E_QW]
        qd[9 + k] = p[E_QV]
    for k in range(6):
        qd[12 + k] = p[E_QI]
    return qd


@jit
def ekf_after(z, p, u):
    """The filter's part after the controller: the voltages u (6,) clipped at ±v_limit are
    held (z[Z_U:]); with delay 0 the estimate is predicted to the next sample. Returns a
    status."""
    vl = p[E_VLIM]
    for k in range(6):
        uk = u[k]
        if vl > 0.0:
            uk = min(max(uk, -vl), vl)
        z[Z_U + k] = uk
    if p[E_DELAY] > 0.0:
        return OK
    nd = int(p[E_NDATA])
    b, pp, prm = _unpack(p[E_HDR : E_HDR + nd])
    xh = z[Z_X : Z_X + 19]
    P = z[Z_P:Z_U].reshape((18, 18))
    return _predict(xh, P, z[Z_U:N_Z], p[E_TS], int(p[E_SUB]), b, pp, prm, _qd(p))


__all__ = ["E_HDR", "N_Z", "Z_P", "Z_X", "Z_XC", "ekf_after", "ekf_estimate"]
