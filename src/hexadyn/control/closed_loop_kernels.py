"""numba kernels of the Stewart platform's controllers and of its sampled closed loop.

The control laws of :mod:`hexadyn.control.controllers` are written here once, as scalar
kernels; the controllers' Python ``__call__`` and the compiled loop :func:`sampled_loop` both
run them:

* pose error e = [rotvec(R_d Rᵀ), t_d − t] (:func:`_pose_error`; e_φ by
  :func:`hexadyn.rotations.rotvec_from_matrix_kernel`);
* computed-torque outer loop a = a_d + K_D (v_d − v) + K_P e (:func:`_ctc_accel`);
* joint PD with gravity compensation F = F_hold + K_P (L_d − L) + K_D (L̇_d − L̇)
  (:func:`_pd_forces`);
* LQR u = V_ff − K [t − t_d, rotvec(R R_dᵀ), v − v_d, i − i_d] (:func:`_lqr_voltages`);
* motor inversion V = Ra i_d + Kt L̇ + k_i (i_d − i), i_d = F/Kt (:func:`_motor_voltages`;
  the motor equation of docs/model.md with La di_d/dt neglected).

Inverse dynamics of the model ([Y12] eq. (17), docs/model.md: K^Lᵀ F = Ĩ a − Q_free, both
leg models) reuses the forward-dynamics kernel: with F = 0,
:func:`hexadyn.dynamics.model_kernels._accel` returns a₀ = Ĩ⁻¹ Q_free and leaves the Cholesky
factor C (Ĩ = C Cᵀ) in the lower triangle of its scratch matrix, so K^Lᵀ F = C Cᵀ (a − a₀),
and F comes from an LU solve (partial pivoting) with K^Lᵀ.

:func:`sampled_loop` runs the whole zero-order-hold loop in one call: at each sample
t_j = j·T_s the state is checked, the optional leg-length measurement noise is applied
(measured pose = forward kinematics of the noisy lengths, from the true pose), the controller
— any compiled function of :data:`CONTROLLER_SIG`, passed as a numba first-class function —
computes six voltages from the measured state and the pre-sampled reference, they are
clipped at ±v_limit and held while the plant is advanced by ``substeps`` classical RK4 steps
of the model's rhs kernel (:func:`hexadyn.dynamics.model_kernels._rhs_core`), and the run
stops at the first sample where a leg is outside its stroke. The built-in controllers are
one such function, :func:`builtin_step`; users write their own
(:class:`hexadyn.control.compiled.CompiledController`), with :func:`leg_lengths` and
:func:`reference_leg_lengths` for joint-space laws.

Controller kinds: :data:`CTC` 0, :data:`PD` 1, :data:`LQR` 2. Run status (returned):
:data:`DONE` 0, :data:`STOPPED` 1 (a leg left its stroke at a sample), :data:`CTL_FAILED` 2
(the controller returned a non-zero status), :data:`PLANT_FAILED` 3 (the plant's rhs failed),
:data:`MEASURE_FAILED` 4 (forward kinematics of the noisy leg lengths failed); ``info`` =
[rows written, kernel status, kernel info, sample index].
"""

from __future__ import annotations

import math

import numpy as np

from hexadyn._jit import ijit as _ijit
from hexadyn._jit import jit as _jit
from hexadyn._jit import jit_sig as _jit_sig
from hexadyn._jit import nb
from hexadyn.dynamics.model_kernels import (
    _check_inputs,
    _rhs_core,
    _rot_from_quat,
    _unpack,
    kl_status,
)
from hexadyn.dynamics.model_pose_kernels import inverse_dynamics_core
from hexadyn.dynamics.params import GRAVITY, KT, OK, RA, SINGULAR_KL
from hexadyn.kinematics.fk_kernels import FK_OK, ups_newton_fk
from hexadyn.kinematics.ik_kernels import UPS, jacobian_kernel, legs_kernel
from hexadyn.rotations import (
    matrix_from_angles_xyz_kernel,
    quat_wxyz_from_matrix_kernel,
    rotvec_from_matrix_kernel,
)

CTC, PD, LQR = 0, 1, 2
#: the sensor configuration vector of :func:`sampled_loop`: encoder resolution (m, 0: none),
#: delay (samples), force sensors (0/1), IMU (0/1), extended measurement (0/1), twist by
#: backward differences of the measured poses (0/1)
S_RES, S_DELAY, S_FORCE, S_IMU, S_EXT, S_VEL, N_SENS = 0, 1, 2, 3, 4, 5, 6
#: the measured vector a controller step receives with sensors: the measured state (19),
#: then the encoder leg lengths (6, m), the leg forces (6, N), the IMU's angular rate (3,
#: rad/s) and specific force (3, m/s², both in the platform frame)
M_LENGTHS, M_FORCES, M_GYRO, M_ACCEL, N_MEAS = 19, 25, 31, 34, 37
DONE, STOPPED, CTL_FAILED, PLANT_FAILED, MEASURE_FAILED = 0, 1, 2, 3, 4
#: forward kinematics of the noisy leg lengths: tolerance (m) and iteration limit
FK_TOL, FK_MAX_ITER = 1e-12, 50
_V = nb.types.float64[::1]


# --------------------------------------------------------------------------- pieces
@_ijit
def _relative_rotvec(A, B, out, off):
    """rotvec(A Bᵀ) into out[off:off+3] for rotations A, B (3, 3)."""
    E = np.empty((3, 3))
    for r in range(3):
        for c in range(3):
            E[r, c] = A[r, 0] * B[c, 0] + A[r, 1] * B[c, 1] + A[r, 2] * B[c, 2]
    phi = np.empty(3)
    rotvec_from_matrix_kernel(E, phi)
    for m in range(3):
        out[off + m] = phi[m]


@_ijit
def _pose_error(tr, Rr, t, R, e):
    """Task-space error e (6,) = [rotvec(R_d Rᵀ), t_d − t], ordered like the twist [ω, ṫ]."""
    _relative_rotvec(Rr, R, e, 0)
    for k in range(3):
        e[3 + k] = tr[k] - t[k]


@_ijit
def _ctc_accel(e, v, vr, ar, kp, kd, a):
    """Computed-torque outer loop a (6,) = a_d + K_D (v_d − v) + K_P e."""
    for k in range(6):
        a[k] = ar[k] + kd[k] * (vr[k] - v[k]) + kp[k] * e[k]


@_ijit
def _pd_forces(hold, kp, kd, Lr, L, Ldr, Ld, F):
    """Joint PD with gravity compensation F (6,) = F_hold + K_P (L_d − L) + K_D (L̇_d − L̇)."""
    for k in range(6):
        F[k] = hold[k] + kp[k] * (Lr[k] - L[k]) + kd[k] * (Ldr[k] - Ld[k])


@_ijit
def _motor_voltages(F, Ld, cur, Ra, Kt, kc, u):
    """Voltages u (6,) that make the motors produce forces F at leg rates L̇:
    V = Ra i_d + Kt L̇ + k_i (i_d − i), i_d = F/Kt (La di_d/dt neglected)."""
    for k in range(6):
        i_d = F[k] / Kt
        u[k] = Ra * i_d + Kt * Ld[k] + kc * (i_d - cur[k])


@_ijit
def _lqr_voltages(t, R, v, cur, tr, Rr, vr, uff, iff, K, u):
    """LQR about the reference: u (6,) = V_ff − K dx (K (6, 18)), dx = [t − t_d,
    rotvec(R R_dᵀ), v − v_d, i − i_ff]; V_ff, i_ff the feed-forward voltages and currents.
    Any actuator (docs/actuators.md): ``cur``, ``iff`` its m states and their reference,
    K (6, 12 + m), u its inputs."""
    na = cur.shape[0]
    dx = np.empty(12 + na)
    for k in range(3):
        dx[k] = t[k] - tr[k]
    _relative_rotvec(R, Rr, dx, 3)
    for k in range(6):
        dx[6 + k] = v[k] - vr[k]
    for k in range(na):
        dx[12 + k] = cur[k] - iff[k]
    for k in range(6):
        s = 0.0
        for m in range(12 + na):
            s += K[k, m] * dx[m]
        u[k] = uff[k] - s


@_ijit
def _legs(t, R, v, b, p, L, Ld):
    """Leg lengths L (6,) and rates L̇ = K^L v (6,) at pose (t, R) and twist v
    (:func:`hexadyn.kinematics.ik_kernels.legs_kernel`, :func:`~hexadyn.kinematics.ik_kernels.
    jacobian_kernel`)."""
    q = np.empty((6, 3))
    P = np.empty((6, 3))
    unit = np.empty((6, 3))
    grad = np.empty((6, 3))
    ok = np.empty(6, dtype=np.bool_)
    KL = np.empty((6, 6))
    legs_kernel(UPS, b, p, unit, L, t, R, q, P, L, unit, grad, ok)  # (e, c: unused for UPS)
    jacobian_kernel(q, grad, KL)
    for i in range(6):
        s = 0.0
        for k in range(6):
            s += KL[i, k] * v[k]
        Ld[i] = s


@_ijit
def _stroke_margin(t, R, v, b, p, stroke, L, Ld):
    """Smallest distance (m) of the six leg lengths to their stroke ends at pose (t, R),
    twist v; negative once a leg is outside ``stroke`` (6, 2) [L_min, L_max] (m). Fills
    L, L̇ (6,) as :func:`_legs` does."""
    _legs(t, R, v, b, p, L, Ld)
    m = np.inf
    for k in range(6):
        m = min(m, L[k] - stroke[k, 0], stroke[k, 1] - L[k])
    return m


@_ijit
def _inverse_dynamics(t, R, v, a, b, p, prm, F, Ld, ws):
    """Motor forces F (6,) that give v̇ = a at (t, R, v) (the model's inverse dynamics,
    :func:`hexadyn.dynamics.model_pose_kernels.inverse_dynamics_core`); the leg rates L̇ (6,)
    into Ld. Returns a status of :mod:`hexadyn.dynamics.params`; ws[0] the Hadamard ratio of
    K^L (the per-sample singularity check, cheaper than the condition number)."""
    KL = np.empty((6, 6))
    st = inverse_dynamics_core(t, R, v, a, b, p, prm, F, Ld, KL)
    if st != OK and st != SINGULAR_KL:
        return st
    kst = kl_status(KL, ws)
    return kst if kst != OK else st


@_ijit
def _control(kind, t, R, v, cur, tr, Rr, vr, ar, kp, kd, kc, K, b, p, prm, u, ws):
    """Raw controller voltages u (6,) at the measured pose (t, R), twist v, currents ``cur``
    and the reference (tr, Rr, vr, ar), with the controller model's data (b, p, prm).

    kp, kd (6,) outer-loop gains (CTC 1/s², 1/s; PD N/m, N·s/m); kc current gain, V/A;
    K (6, 18) LQR gain. Returns a kernel status (ws[0] its info).
    """
    Kt, Ra = prm[KT], prm[RA]
    F = np.empty(6)
    Ld = np.empty(6)
    if kind == LQR:  # feed-forward from the inverse dynamics along the reference
        st = _inverse_dynamics(tr, Rr, vr, ar, b, p, prm, F, Ld, ws)
        if st != OK:
            return st
        uff = np.empty(6)
        iff = np.empty(6)
        _motor_voltages(F, Ld, cur, Ra, Kt, 0.0, uff)
        for k in range(6):
            iff[k] = F[k] / Kt
        _lqr_voltages(t, R, v, cur, tr, Rr, vr, uff, iff, K, u)
        return OK
    if kind == CTC:
        e = np.empty(6)
        a = np.empty(6)
        _pose_error(tr, Rr, t, R, e)
        _ctc_accel(e, v, vr, ar, kp, kd, a)
        st = _inverse_dynamics(t, R, v, a, b, p, prm, F, Ld, ws)
        if st != OK:
            return st
    else:  # PD with gravity compensation
        zero = np.zeros(6)
        hold = np.empty(6)
        st = _inverse_dynamics(t, R, zero, zero, b, p, prm, hold, Ld, ws)
        if st != OK:
            return st
        L = np.empty(6)
        Lr = np.empty(6)
        Ldr = np.empty(6)
        _legs(t, R, v, b, p, L, Ld)
        _legs(tr, Rr, vr, b, p, Lr, Ldr)
        _pd_forces(hold, kp, kd, Lr, L, Ldr, Ld, F)
    _motor_voltages(F, Ld, cur, Ra, Kt, kc, u)
    return OK


@_ijit
def _plant(first, x, u, b, p, prm, dx, ws, R, Ld, F, KL, M, r, acc):
    """The model's rhs (:func:`hexadyn.dynamics.model_kernels.rhs`, voltage mode) on
    preallocated scratch: status; ws[0] the bad index or the Hadamard ratio. The checks of x,
    u (finite, non-zero quaternion) and of K^L (Hadamard ratio) run only when ``first`` (the
    first RK4 stage of a sub-step: a stage state that went non-finite is caught at the next
    sub-step, at the same sample time), which saves a third of the cost of a stage."""
    if first:
        st, k = _check_inputs(x, u)
        if st != OK:
            ws[0] = k
            return st
    st = _rhs_core(x, u, b, p, prm, 0, dx, R, Ld, F, KL, M, r, acc)
    if st != OK:
        return st
    if first:
        return kl_status(KL, ws)
    return OK


# --------------------------------------------------------------------------- entry points
@_jit
def pose_error(tr, Rr, t, R, e):
    """Python entry of :func:`_pose_error`: e (6,) from the reference (tr (3,), Rr (3, 3))
    and the actual pose (t (3,), R (3, 3))."""
    _pose_error(tr, Rr, t, R, e)


@_jit
def ctc_acceleration(t, R, v, tr, Rr, vr, ar, kp, kd, a):
    """Commanded acceleration a (6,) of computed torque at pose (t, R), twist v (6,) and the
    reference (tr, Rr, vr, ar); gains kp, kd (6,), 1/s², 1/s."""
    e = np.empty(6)
    _pose_error(tr, Rr, t, R, e)
    _ctc_accel(e, v, vr, ar, kp, kd, a)


@_jit
def pd_forces(hold, kp, kd, Lr, L, Ldr, Ld, F):
    """Python entry of :func:`_pd_forces` (all (6,): N, N/m, N·s/m, m, m, m/s, m/s)."""
    _pd_forces(hold, kp, kd, Lr, L, Ldr, Ld, F)


@_jit
def motor_voltages(F, Ld, cur, Ra, Kt, kc, u):
    """Python entry of :func:`_motor_voltages` (F N, L̇ m/s, i A; Ra Ω, Kt N/A, kc V/A)."""
    _motor_voltages(F, Ld, cur, Ra, Kt, kc, u)


@_jit
def lqr_voltages(t, R, v, cur, tr, Rr, vr, uff, iff, K, u):
    """Python entry of :func:`_lqr_voltages`."""
    _lqr_voltages(t, R, v, cur, tr, Rr, vr, uff, iff, K, u)


@_jit
def rotations_xyz(A, R):
    """R (n, 3, 3) ← Rx(γ) Ry(β) Rz(α) for the angles A (n, 3) [γ, β, α], rad."""
    for k in range(A.shape[0]):
        matrix_from_angles_xyz_kernel(A[k, 0], A[k, 1], A[k, 2], R[k])


# --------------------------------------------------------------------------- controller steps
#: ``status = step(t, x (19,), ref (18,), z (n_state,), p (k,), u (6,))``: a controller of the
#: sampled loop (module doc); C-contiguous float64 arrays, status 0 for success
CONTROLLER_SIG = nb.types.int64(nb.types.float64, _V, _V, _V, _V, _V)
#: the parameter vector of :func:`builtin_step`: [kind, k_i, K_P (6), K_D (6), K (6×18 row
#: major), the controller model's kernel data]
P_KIND, P_KC, P_KP, P_KD, P_K, P_DATA = 0, 1, 2, 8, 14, 122


@_jit
def leg_lengths(x, data):
    """Leg lengths L (6,) m and rates L̇ (6,) m/s at the model state x (19,) = [t | q_wxyz | ω |
    ṫ | i] of the platform in ``data`` (``BondGraphModel.kernel_data``)."""
    b, p, _ = _unpack(data)
    R = np.empty((3, 3))
    _rot_from_quat(x[3:7], R)
    L = np.empty(6)
    Ld = np.empty(6)
    _legs(x[0:3], R, x[7:13], b, p, L, Ld)
    return L, Ld


@_jit
def reference_leg_lengths(ref, data):
    """Leg lengths L (6,) m and rates L̇ (6,) m/s of the reference ref (18,) = [position (3),
    xyz angles (3), twist [ω; ṫ] (6), acceleration (6)] on the platform in ``data``."""
    b, p, _ = _unpack(data)
    R = np.empty((3, 3))
    matrix_from_angles_xyz_kernel(ref[3], ref[4], ref[5], R)
    L = np.empty(6)
    Ld = np.empty(6)
    _legs(ref[0:3], R, ref[6:12], b, p, L, Ld)
    return L, Ld


@_jit_sig(CONTROLLER_SIG)
def builtin_step(t, x, ref, z, p, u):
    """The built-in controllers as a controller step: kind p[P_KIND] (:data:`CTC`, :data:`PD`,
    :data:`LQR`), gains and the controller model's data packed as :data:`P_KIND` … :data:`P_DATA`
    say (:func:`_control`). z (1,) receives the kernel info of a failure (the Hadamard ratio of
    K^L). Returns a status of :mod:`hexadyn.dynamics.params`."""
    kind = int(p[P_KIND])
    K = p[P_K:P_DATA].reshape((6, 18))
    cb, cp, cprm = _unpack(p[P_DATA:])
    R = np.empty((3, 3))
    Rr = np.empty((3, 3))
    _rot_from_quat(x[3:7], R)
    matrix_from_angles_xyz_kernel(ref[3], ref[4], ref[5], Rr)
    ws = np.zeros(2)
    st = _control(
        kind, x[0:3], R, x[7:13], x[13:19], ref[0:3], Rr, ref[6:12], ref[12:18],
        p[P_KP:P_KD], p[P_KD:P_K], p[P_KC], K, cb, cp, cprm, u, ws,
    )  # fmt: skip
    if st != OK and z.shape[0] > 0:
        z[0] = ws[0]
    return st


# --------------------------------------------------------------------------- the loop
_M = nb.types.float64[:, ::1]
#: the argument types of :func:`sampled_loop`
LOOP_ARGS = (
    nb.types.FunctionType(CONTROLLER_SIG), _V, _M, _V, _V, _V, _V, nb.types.float64,
    nb.types.int64, nb.types.int64, nb.types.float64, _M, nb.types.boolean, _M,
    nb.types.boolean, _V, _M, _M, _M, _M, _V,
)  # fmt: skip


@_ijit
def _measure(j, x, u, noise, has_noise, sens, cb, cp, pb, pp, pprm, xm, ws, prev, Ts):
    """The measurement xm (19, or :data:`N_MEAS` with ``sens[S_EXT]``) of the true state x at
    sample j (held voltages u): encoder leg lengths L + noise[j, 0:6], rounded to the
    resolution sens[S_RES] (> 0), their forward kinematics from the true pose as the measured
    pose; twist and currents as they are. Extended: the currents + noise[j, 18:24], the
    encoder lengths, the leg forces
    Kt·i + noise[j, 6:12] (sens[S_FORCE]), the IMU's Rᵀω + noise[j, 12:15] and Rᵀ(ẗ − g) +
    noise[j, 15:18] (sens[S_IMU]; ẗ from the plant's rhs). With sens[S_VEL] the measured
    twist is the backward difference of the measured poses, ṫ = (t_j − t_{j−1})/T_s,
    ω = rotvec(R_j R_{j−1}ᵀ)/T_s (``prev`` the measurement of sample j − 1; zero at j = 0).
    Returns an FK status (FK_OK)."""
    R = np.empty((3, 3))
    _rot_from_quat(x[3:7], R)
    for k in range(19):
        xm[k] = x[k]
    res = sens[S_RES]
    L = np.empty(6)
    Ld = np.empty(6)
    _legs(x[0:3], R, x[7:13], cb, cp, L, Ld)
    for k in range(6):
        if has_noise:
            L[k] += noise[j, k]
        if res > 0.0:
            L[k] = res * math.floor(L[k] / res + 0.5)
    if has_noise or res > 0.0:  # measured pose: FK of the encoder lengths, from the true pose
        fk, _, _, tm, Rm = ups_newton_fk(cb, cp, L, x[0:3], R, FK_TOL, FK_MAX_ITER, True)
        if fk != FK_OK:
            return fk
        qm = np.empty(4)
        quat_wxyz_from_matrix_kernel(Rm, qm)
        for k in range(3):
            xm[k] = tm[k]
        for k in range(4):
            xm[3 + k] = qm[k]
    if sens[S_VEL] != 0.0:
        for k in range(6):
            xm[7 + k] = 0.0
        if j > 0:
            Rj = np.empty((3, 3))
            Rp = np.empty((3, 3))
            _rot_from_quat(xm[3:7], Rj)
            _rot_from_quat(prev[3:7], Rp)
            _relative_rotvec(Rj, Rp, xm, 7)
            for k in range(3):
                xm[7 + k] /= Ts
                xm[10 + k] = (xm[k] - prev[k]) / Ts
    if sens[S_EXT] == 0.0:
        return FK_OK
    if has_noise:  # the drives' current measurement
        for k in range(6):
            xm[13 + k] += noise[j, 18 + k]
    for k in range(N_MEAS - 19):
        xm[19 + k] = 0.0
    for k in range(6):
        xm[M_LENGTHS + k] = L[k]
    if sens[S_FORCE] != 0.0:
        for k in range(6):
            xm[M_FORCES + k] = pprm[KT] * x[13 + k] + (noise[j, 6 + k] if has_noise else 0.0)
    if sens[S_IMU] != 0.0:
        dx = np.empty(19)
        e6, e66 = np.empty(6), np.empty((6, 6))
        st = _plant(False, x, u, pb, pp, pprm, dx, ws, np.empty((3, 3)), e6, np.empty(6),
                    e66, np.empty((6, 6)), np.empty(6), np.empty(6))  # fmt: skip
        if st != OK:
            return FK_OK  # the plant's failure is reported by the integration that follows
        for m in range(3):
            w = 0.0
            f = 0.0
            for k in range(3):
                w += R[k, m] * x[7 + k]
                f += R[k, m] * (dx[10 + k] - pprm[GRAVITY + k])
            xm[M_GYRO + m] = w + (noise[j, 12 + m] if has_noise else 0.0)
            xm[M_ACCEL + m] = f + (noise[j, 15 + m] if has_noise else 0.0)
    return FK_OK


@_jit_sig(nb.types.int64(*LOOP_ARGS))
def sampled_loop(
    step, x0, REF, z, p, cdata, pdata, Ts, nsteps, substeps, vlim, stroke, has_stroke,
    noise, has_noise, sens, X, U, UR, Z, info,
):  # fmt: skip
    """The whole zero-order-hold loop (module doc) in one call.

    ``step`` a controller of :data:`CONTROLLER_SIG` with its state z (n_state,), updated in
    place, and parameters p; x0 (19,); REF (n, 18) the reference per sample j = 0…nsteps
    [position m, xyz angles rad, twist [ω, ṫ], acceleration [ω̇, ẗ]]; cdata / pdata the packed
    kernel data of the controller's model (measurement and stroke) and of the plant
    (``BondGraphModel.kernel_data``); Ts s; ``substeps`` RK4 steps per period; vlim V (≤ 0: no
    limit); stroke (6, 2) m checked at each sample if has_stroke; noise (n, 6) m added to the
    measured leg lengths if has_noise ((n, 24) with the force, IMU and current noise of an
    extended measurement); ``sens`` (:data:`N_SENS`,) the sensors (:func:`_measure`): the step sees
    the measurement of sample j − sens[S_DELAY] (of sample 0 before). Writes X (n, 19),
    applied U (n, 6), raw UR (n, 6) and the controller state Z (n, n_state) per sample
    (before the step) and info (4,); returns the run status.
    """
    cb, cp, _ = _unpack(cdata)
    pb, pp, pprm = _unpack(pdata)
    x = x0.copy()
    delay = int(sens[S_DELAY])
    nbuf = delay + 2  # (one more: the previous measurement for the twist differences)
    nm = N_MEAS if sens[S_EXT] != 0.0 else 19
    measured = has_noise or sens[S_EXT] != 0.0
    B = np.zeros((nbuf, nm))  # the last delay + 2 measurements (sample-and-hold)
    xm = np.empty(nm)
    u = np.zeros(6)
    ur = np.empty(6)
    k1 = np.empty(19)
    k2 = np.empty(19)
    k3 = np.empty(19)
    k4 = np.empty(19)
    xt = np.empty(19)
    ws = np.zeros(2)
    Rs = np.empty((3, 3))
    ts = np.empty(3)
    L = np.empty(6)
    Ld = np.empty(6)
    h = Ts / substeps
    zero6 = np.zeros(6)
    nz = z.shape[0]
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
        _rot_from_quat(x[3:7], Rs)
        for k in range(3):
            ts[k] = x[k]
        if measured:
            slot = j % nbuf
            prev = B[(j - 1) % nbuf] if j > 0 else B[slot]
            fk = _measure(
                j, x, u, noise, has_noise, sens, cb, cp, pb, pp, pprm, B[slot], ws, prev, Ts
            )
            if fk != FK_OK:
                info[0] = j
                info[1] = fk
                info[3] = j
                return MEASURE_FAILED
            src = (j - delay) % nbuf if j >= delay else 0
            for k in range(nm):
                xm[k] = B[src, k]
        else:  # no sensors, no noise: the controller sees the state
            for k in range(19):
                xm[k] = x[k]
        for k in range(nz):
            Z[j, k] = z[k]
        st = step(j * Ts, xm, REF[j], z, p, ur)
        if st != OK:
            info[0] = j
            info[1] = st
            info[2] = z[0] if nz > 0 else 0.0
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
            if _stroke_margin(ts, Rs, x[7:13], cb, cp, stroke, L, Ld) < 0.0:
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


__all__ = [
    "CONTROLLER_SIG",
    "CTC",
    "CTL_FAILED",
    "DONE",
    "LQR",
    "MEASURE_FAILED",
    "M_ACCEL",
    "M_FORCES",
    "M_GYRO",
    "M_LENGTHS",
    "N_MEAS",
    "N_SENS",
    "PD",
    "PLANT_FAILED",
    "STOPPED",
    "S_DELAY",
    "S_EXT",
    "S_FORCE",
    "S_IMU",
    "S_RES",
    "S_VEL",
    "builtin_step",
    "ctc_acceleration",
    "leg_lengths",
    "lqr_voltages",
    "motor_voltages",
    "pd_forces",
    "pose_error",
    "reference_leg_lengths",
    "rotations_xyz",
    "sampled_loop",
]
