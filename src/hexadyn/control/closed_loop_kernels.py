"""numba kernels of the sampled (zero-order-hold) closed loop of the papers' model (issue 7,
issue 10 "closed-loop runs at a fixed control rate in compiled code").

One call runs the whole loop: at each sample t_j = j·T_s the controller (computed torque,
joint PD or LQR, :mod:`hexadyn.control.stewart`) computes six voltages from the state and the
pre-sampled reference, they are clipped at ±v_limit and held while the plant is advanced by
``substeps`` classical RK4 steps of the compiled rhs (:func:`hexadyn.dynamics.model_kernels.rhs`) —
the same scheme, step for step, as :func:`hexadyn.control.tracking.simulate_closed_loop`.

Inverse dynamics (spec yildiz-model.md §4.1, F = K^L⁻ᵀ(Ĩ a + G v − Q_fric − Q_grav)) reuses
the forward-dynamics kernel: with F = 0, :func:`~hexadyn.dynamics.model_kernels._accel` returns
a₀ = Ĩ⁻¹ b₀ (b₀ = −G v + Q_fric + Q_grav) and leaves the Cholesky factor C (Ĩ = C Cᵀ) in
the lower triangle of its scratch matrix, so K^Lᵀ F = Ĩ a − b₀ = C Cᵀ (a − a₀), and F comes
from an LU solve (partial pivoting) with K^Lᵀ.

Controller kinds: :data:`CTC` 0, :data:`PD` 1, :data:`LQR` 2. Run status (returned):
:data:`DONE` 0, :data:`STOPPED` 1 (a leg left its stroke at a sample), :data:`CTL_FAILED` 2
(controller's inverse dynamics failed), :data:`PLANT_FAILED` 3 (plant rhs failed); ``info``
= [rows written, kernel status, kernel info, sample index].
"""

from __future__ import annotations

import math

import numpy as np

from hexadyn._jit import ijit as _ijit
from hexadyn._jit import jit as _jit
from hexadyn.dynamics.model_kernels import (
    OK,
    SINGULAR_HADAMARD,
    SINGULAR_KL,
    _accel,
    _check_inputs,
    _hadamard,
    _rhs_core,
    _rot_from_quat,
)
from hexadyn.linalg_kernels import lu_solve6

CTC, PD, LQR = 0, 1, 2
DONE, STOPPED, CTL_FAILED, PLANT_FAILED = 0, 1, 2, 3


@_ijit
def _rotvec(A, out, off):
    """Rotation vector of a rotation matrix A (3, 3) into out[off:off+3] (scipy's
    ``Rotation.from_matrix(A).as_rotvec()``: Shepperd's quaternion, w ≥ 0, angle/sin(angle/2)
    with its series below 1e-3 rad)."""
    tr = A[0, 0] + A[1, 1] + A[2, 2]
    q = np.empty(4)  # x, y, z, w
    c = 3
    big = tr
    for i in range(3):
        if A[i, i] > big:
            big = A[i, i]
            c = i
    if c != 3:
        i = c
        j = (i + 1) % 3
        k = (j + 1) % 3
        q[i] = 1.0 - tr + 2.0 * A[i, i]
        q[j] = A[j, i] + A[i, j]
        q[k] = A[k, i] + A[i, k]
        q[3] = A[k, j] - A[j, k]
    else:
        q[0] = A[2, 1] - A[1, 2]
        q[1] = A[0, 2] - A[2, 0]
        q[2] = A[1, 0] - A[0, 1]
        q[3] = 1.0 + tr
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    sgn = 1.0 if q[3] >= 0.0 else -1.0
    for m in range(4):
        q[m] = sgn * q[m] / n
    s = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2])
    angle = 2.0 * math.atan2(s, q[3])
    if angle <= 1e-3:
        a2 = angle * angle
        scale = 2.0 + a2 / 12.0 + 7.0 * a2 * a2 / 2880.0
    else:
        scale = angle / math.sin(angle / 2.0)
    for m in range(3):
        out[off + m] = scale * q[m]


@_ijit
def _legs(t, R, v, b, p, L, Ld):
    """Leg lengths L (6,) and rates L̇ = K^L v (6,) at pose (t, R) and twist v."""
    for i in range(6):
        qx = R[0, 0] * p[i, 0] + R[0, 1] * p[i, 1] + R[0, 2] * p[i, 2]
        qy = R[1, 0] * p[i, 0] + R[1, 1] * p[i, 1] + R[1, 2] * p[i, 2]
        qz = R[2, 0] * p[i, 0] + R[2, 1] * p[i, 1] + R[2, 2] * p[i, 2]
        Sx = qx + t[0] - b[i, 0]
        Sy = qy + t[1] - b[i, 1]
        Sz = qz + t[2] - b[i, 2]
        li = math.sqrt(Sx * Sx + Sy * Sy + Sz * Sz)
        L[i] = li
        if li == 0.0:
            Ld[i] = 0.0
            continue
        sx, sy, sz = Sx / li, Sy / li, Sz / li
        Ld[i] = (
            (qy * sz - qz * sy) * v[0]
            + (qz * sx - qx * sz) * v[1]
            + (qx * sy - qy * sx) * v[2]
            + sx * v[3]
            + sy * v[4]
            + sz * v[5]
        )


@_ijit
def _inverse_dynamics(t, R, v, a, b, p, prm, F, ws):
    """Motor forces F (6,) that give v̇ = a at (t, R, v): K^Lᵀ F = Ĩ a − b₀ (module doc).

    Returns a status of :mod:`hexadyn.dynamics.model_kernels`; ws[0] the Hadamard ratio of K^L.
    """
    zero = np.zeros(6)
    acc0 = np.empty(6)
    Ld = np.empty(6)
    KL = np.empty((6, 6))
    M = np.empty((6, 6))
    r = np.empty(6)
    st = _accel(t, R, v, zero, b, p, prm, acc0, Ld, KL, M, r)
    if st != OK:
        return st
    h = _hadamard(KL)
    ws[0] = h
    if not h >= SINGULAR_HADAMARD:
        return SINGULAR_KL
    # y = Cᵀ (a − a₀), z = C y  (C lower, in M)
    d = np.empty(6)
    for k in range(6):
        d[k] = a[k] - acc0[k]
    y = np.empty(6)
    for i in range(6):
        s = 0.0
        for k in range(i, 6):
            s += M[k, i] * d[k]
        y[i] = s
    z = np.empty(6)
    for i in range(6):
        s = 0.0
        for k in range(i + 1):
            s += M[i, k] * y[k]
        z[i] = s
    # solve K^Lᵀ F = z (LU with partial pivoting)
    A = np.empty((6, 6))
    for i in range(6):
        for j in range(6):
            A[i, j] = KL[j, i]
    if not lu_solve6(A, z, F):
        return SINGULAR_KL
    return OK


@_ijit
def _control(kind, x, tr, Rr, vr, ar, kp, kd, kc, K, b, p, prm, Rscr, u, ws):
    """Raw controller voltages u (6,) at state x (19,) and reference (tr, Rr, vr, ar).

    kp, kd (6,) outer-loop gains (CTC 1/s², 1/s; PD N/m, N·s/m); kc current gain, V/A;
    K (6, 18) LQR gain. Returns a kernel status (ws[0] its info).
    """
    Kt, Ra = prm[9], prm[8]
    _rot_from_quat(x[3:7], Rscr)
    t = x[0:3]
    v = x[7:13]
    F = np.empty(6)
    L = np.empty(6)
    Ld = np.empty(6)
    E = np.empty((3, 3))
    if kind == LQR:
        # feed-forward from the inverse dynamics along the reference
        st = _inverse_dynamics(tr, Rr, vr, ar, b, p, prm, F, ws)
        if st != OK:
            return st
        _legs(tr, Rr, vr, b, p, L, Ld)
        dx = np.empty(18)
        for k in range(3):
            dx[k] = t[k] - tr[k]
        for r in range(3):  # R R_dᵀ
            for c in range(3):
                E[r, c] = Rscr[r, 0] * Rr[c, 0] + Rscr[r, 1] * Rr[c, 1] + Rscr[r, 2] * Rr[c, 2]
        _rotvec(E, dx, 3)
        for k in range(6):
            dx[6 + k] = v[k] - vr[k]
        for k in range(6):
            dx[12 + k] = x[13 + k] - F[k] / Kt
        for k in range(6):
            s = 0.0
            for m in range(18):
                s += K[k, m] * dx[m]
            u[k] = (Ra * (F[k] / Kt) + Kt * Ld[k]) - s
        return OK
    _legs(t, Rscr, v, b, p, L, Ld)
    if kind == CTC:
        e = np.empty(6)
        for r in range(3):  # R_d Rᵀ
            for c in range(3):
                E[r, c] = Rr[r, 0] * Rscr[c, 0] + Rr[r, 1] * Rscr[c, 1] + Rr[r, 2] * Rscr[c, 2]
        _rotvec(E, e, 0)
        for k in range(3):
            e[3 + k] = tr[k] - t[k]
        a = np.empty(6)
        for k in range(6):
            a[k] = ar[k] + kd[k] * (vr[k] - v[k]) + kp[k] * e[k]
        st = _inverse_dynamics(t, Rscr, v, a, b, p, prm, F, ws)
        if st != OK:
            return st
    else:  # PD with gravity compensation
        zero = np.zeros(6)
        st = _inverse_dynamics(t, Rscr, zero, zero, b, p, prm, F, ws)
        if st != OK:
            return st
        Lr = np.empty(6)
        Ldr = np.empty(6)
        _legs(tr, Rr, vr, b, p, Lr, Ldr)
        for k in range(6):
            F[k] = F[k] + kp[k] * (Lr[k] - L[k]) + kd[k] * (Ldr[k] - Ld[k])
    for k in range(6):
        i_d = F[k] / Kt
        u[k] = Ra * i_d + Kt * Ld[k] + kc * (i_d - x[13 + k])
    return OK


@_ijit
def _plant(first, x, u, b, p, prm, dx, ws, R, Ld, F, KL, M, r, acc):
    """The rhs of :func:`hexadyn.dynamics.model_kernels.rhs` (voltage mode) on preallocated scratch:
    status; ws[0] the bad index or the Hadamard ratio. The checks of x, u (finite, non-zero
    quaternion) and of K^L (Hadamard ratio) run only when ``first`` (the first RK4 stage of a
    sub-step: a stage state that went non-finite is caught at the next sub-step, at the same
    sample time), which saves a third of the cost of a stage."""
    if first:
        st, k = _check_inputs(x, u)
        if st != OK:
            ws[0] = k
            return st
    st = _rhs_core(x, u, b, p, prm, 0, dx, R, Ld, F, KL, M, r, acc)
    if st != OK:
        return st
    if first:
        h = _hadamard(KL)
        ws[0] = h
        if not h >= SINGULAR_HADAMARD:
            return SINGULAR_KL
    return OK


@_jit
def sampled_loop(
    kind, x0, TR, RR, VR, AR, kp, kd, kc, K, cdata, pdata, Ts, nsteps, substeps, vlim,
    stroke, has_stroke, X, U, UR, info,
):  # fmt: skip
    """The whole zero-order-hold loop (module doc) in one call.

    x0 (19,); reference per sample j = 0…nsteps: TR (n, 3) m, RR (n, 3, 3), VR (n, 6)
    [ω, ṫ], AR (n, 6) [ω̇, ẗ]; cdata / pdata (56,) packed [b, p, prm] of the controller's
    model and of the plant; Ts s; ``substeps`` RK4 steps per period; vlim V (≤ 0: no limit);
    stroke (6, 2) m checked at each sample if has_stroke. Writes X (n, 19), applied U (n, 6),
    raw UR (n, 6) per sample and info (4,); returns the run status.
    """
    cb = cdata[0:18].reshape((6, 3))
    cp = cdata[18:36].reshape((6, 3))
    cprm = cdata[36:56]
    pb = pdata[0:18].reshape((6, 3))
    pp = pdata[18:36].reshape((6, 3))
    pprm = pdata[36:56]
    x = x0.copy()
    u = np.empty(6)
    ur = np.empty(6)
    k1 = np.empty(19)
    k2 = np.empty(19)
    k3 = np.empty(19)
    k4 = np.empty(19)
    xt = np.empty(19)
    ws = np.zeros(2)
    Rs = np.empty((3, 3))
    L = np.empty(6)
    Ld = np.empty(6)
    h = Ts / substeps
    zero6 = np.zeros(6)
    sR = np.empty((3, 3))
    sLd = np.empty(6)
    sF = np.empty(6)
    sKL = np.empty((6, 6))
    sM = np.empty((6, 6))
    sr = np.empty(6)
    sacc = np.empty(6)
    for j in range(nsteps + 1):
        st, bad = _check_inputs(x, zero6)  # the state the controller sees (finite, |q| > 0)
        if st != OK:
            info[1] = st
            info[2] = bad
            info[3] = j
            return PLANT_FAILED
        st = _control(kind, x, TR[j], RR[j], VR[j], AR[j], kp, kd, kc, K, cb, cp, cprm, Rs, ur, ws)
        if st != OK:
            info[0] = j
            info[1] = st
            info[2] = ws[0]
            info[3] = j
            return CTL_FAILED
        for k in range(6):
            uk = ur[k]
            if vlim > 0.0:
                if uk > vlim:
                    uk = vlim
                elif uk < -vlim:
                    uk = -vlim
            u[k] = uk
            U[j, k] = uk
            UR[j, k] = ur[k]
        for k in range(19):
            X[j, k] = x[k]
        info[0] = j + 1
        if has_stroke:
            _rot_from_quat(x[3:7], Rs)
            _legs(x[0:3], Rs, x[7:13], cb, cp, L, Ld)
            m = np.inf
            for k in range(6):
                m = min(m, L[k] - stroke[k, 0], stroke[k, 1] - L[k])
            if m < 0.0:
                return STOPPED
        if j == nsteps:
            break
        for _ in range(substeps):
            st = _plant(True, x, u, pb, pp, pprm, k1, ws, sR, sLd, sF, sKL, sM, sr, sacc)
            if st == OK:
                for k in range(19):
                    xt[k] = x[k] + h / 2 * k1[k]
                st = _plant(False, xt, u, pb, pp, pprm, k2, ws, sR, sLd, sF, sKL, sM, sr, sacc)
            if st == OK:
                for k in range(19):
                    xt[k] = x[k] + h / 2 * k2[k]
                st = _plant(False, xt, u, pb, pp, pprm, k3, ws, sR, sLd, sF, sKL, sM, sr, sacc)
            if st == OK:
                for k in range(19):
                    xt[k] = x[k] + h * k3[k]
                st = _plant(False, xt, u, pb, pp, pprm, k4, ws, sR, sLd, sF, sKL, sM, sr, sacc)
            if st != OK:
                info[1] = st
                info[2] = ws[0]
                info[3] = j
                return PLANT_FAILED
            for k in range(19):
                x[k] = x[k] + h / 6 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k])
    return DONE


__all__ = ["CTC", "CTL_FAILED", "DONE", "LQR", "PD", "PLANT_FAILED", "STOPPED", "sampled_loop"]
