"""numba kernels of the closed loop of a model with any actuator (docs/actuators.md,
"Control"): the joint PID with actuator inversion, the LQR on the derived linearisation and
the sampled loop whose plant is the derived bond-graph program.

* :func:`actuator_pid_step` — per leg i, e_i = L_d,i − L_i, a leg force
  F_i = F_g,i + k_P e_i + k_I z_i + k_D (L̇_d,i − L̇_i) (N/m, N/(m·s), N·s/m; F_g the holding
  forces of the model's inverse dynamics at the reference pose, z_i ← clip(z_i + T_s e_i))
  turned into the actuator's input by :func:`_actuator_inputs`.
* :func:`_actuator_inputs` — the inversion of the actuator at rest-like (quasi-static)
  conditions: a motor (linear, ball screw, behind a compliance) i_d = F/K_F,
  V = Ra i_d + K_e s + k_i (i_d − i) with K_F the force per ampere (Kt, or n Km), s the
  back-EMF speed state (L̇, ω_m or ẋ_a) and K_e its constant (La di_d/dt neglected, the
  same law as :func:`hexadyn.control.closed_loop_kernels._motor_voltages`); a cylinder the
  force loop x_v = k_F (F − (A_a p_a − A_b p_b)) on the measured chamber pressures plus
  the flow feed-forward A_a L̇ / (k √Δp_a) that chamber a needs at the leg rate L̇
  (Δp_a = p_s − p_a extending, p_a − p_r retracting: the valve law of docs/actuators.md
  solved for x_v); a force source u = F.
* :func:`actuator_lqr_step` — u = u_eq − K [t − t_d, rotvec(R R_dᵀ), v − v_d, a − a_eq]
  (:func:`hexadyn.control.closed_loop_kernels._lqr_voltages` with the actuator states a).
* :func:`actuated_loop` — the zero-order-hold loop: at each sample the controller step
  (a numba first-class function of :data:`CONTROLLER_SIG`) computes the inputs from the
  state and the pre-sampled reference, they are clipped at ±u_limit and held while the
  plant, the derived program (:func:`hexadyn.bondgraph.derive_kernels.rhs`), is advanced
  by ``substeps`` classical RK4 steps; the run stops at the first sample where a leg is
  outside its stroke. Statuses as :mod:`hexadyn.control.closed_loop_kernels`.
"""

from __future__ import annotations

import numpy as np

import hexadyn.bondgraph.derive_kernels as DK
from hexadyn._jit import ijit as _ijit
from hexadyn._jit import jit_sig as _jit_sig
from hexadyn._jit import nb
from hexadyn.control.closed_loop_kernels import (
    CONTROLLER_SIG,
    CTL_FAILED,
    DONE,
    PLANT_FAILED,
    STOPPED,
    _lqr_voltages,
    _stroke_margin,
)
from hexadyn.control.joint_kernels import joint_pid_terms
from hexadyn.dynamics.model_kernels import _rot_from_quat, _unpack
from hexadyn.dynamics.params import OK
from hexadyn.rotations import matrix_from_angles_xyz_kernel

#: actuator kinds of the inversion
A_MOTOR, A_CYLINDER, A_FORCE = 0, 1, 2
#: the inversion's parameters: kind, six gains (motor: Ra Ω, K_F N/A, K_e V per unit of
#: the speed state, k_i V/A; cylinder: k_F 1/N, A_a m², A_b m², valve k m³/(s·√Pa), p_s,
#: p_r Pa), two index rows (6 each: motor the currents and the speed states (−1: K_F L̇);
#: cylinder p_a and p_b)
A_KIND, A_G1, A_G2, A_G3, A_G4, A_G5, A_G6, A_IDX, A_IDY, N_ACT = 0, 1, 2, 3, 4, 5, 6, 7, 13, 19
#: :func:`actuator_pid_step`'s parameters: k_P, k_I, k_D, the integral force bound (N),
#: T_s (s), the inversion (N_ACT), then the model's kernel data
P_KP, P_KI, P_KD, P_FI, P_TS, P_ACT, P_DATA = 0, 1, 2, 3, 4, 5, 5 + N_ACT


@_ijit
def _actuator_inputs(act, F, Ld, x, u):
    """The inputs u (6,) that make the actuators produce leg forces F (6,) N at leg rates
    L̇ (6,) m/s and state x (module doc)."""
    kind = int(act[A_KIND])
    for k in range(6):
        if kind == A_MOTOR:
            Ra, KF, Ke, kc = act[A_G1], act[A_G2], act[A_G3], act[A_G4]
            i_d = F[k] / KF
            iy = int(act[A_IDY + k])
            emf = Ke * x[iy] if iy >= 0 else KF * Ld[k]
            u[k] = Ra * i_d + emf + kc * (i_d - x[int(act[A_IDX + k])])
        elif kind == A_CYLINDER:
            pa = x[int(act[A_IDX + k])]
            Fm = act[A_G2] * pa - act[A_G3] * x[int(act[A_IDY + k])]
            dp = act[A_G5] - pa if Ld[k] >= 0.0 else pa - act[A_G6]
            ff = act[A_G2] * Ld[k] / (act[A_G4] * np.sqrt(max(dp, 1e-3 * act[A_G5])))
            u[k] = act[A_G1] * (F[k] - Fm) + ff
        else:
            u[k] = F[k]


@_jit_sig(CONTROLLER_SIG)
def actuator_pid_step(t, x, ref, z, p, u):
    """The joint PID in leg forces with the actuator inversion (module doc); z (6,) the
    integrals ∫e dt, m·s. Returns a status of :mod:`hexadyn.dynamics.params`."""
    b, pp, prm = _unpack(p[P_DATA:])
    kp, ki, kd, fi, Ts = p[P_KP], p[P_KI], p[P_KD], p[P_FI], p[P_TS]
    zmax = fi / ki if ki > 0.0 else 0.0
    F = np.empty(6)
    pid = np.empty(6)
    Ld = np.empty(6)
    st = joint_pid_terms(x, ref, z, b, pp, prm, kp, ki, kd, zmax, Ts, F, pid, Ld)
    if st != OK:
        return st
    for k in range(6):
        F[k] += pid[k]
    _actuator_inputs(p[P_ACT:P_DATA], F, Ld, x, u)
    return OK


@_jit_sig(CONTROLLER_SIG)
def actuator_lqr_step(t, x, ref, z, p, u):
    """LQR on the derived linearisation (module doc): p = [m, u_eq (6), a_eq (m),
    K (6 × (12 + m), row major)], m = n_state − 13 actuator states."""
    na = int(p[0])
    K = p[7 + na :].reshape((6, 12 + na))
    R = np.empty((3, 3))
    Rr = np.empty((3, 3))
    _rot_from_quat(x[3:7], R)
    matrix_from_angles_xyz_kernel(ref[3], ref[4], ref[5], Rr)
    _lqr_voltages(x[0:3], R, x[7:13], x[13:], ref[0:3], Rr, ref[6:12], p[1:7], p[7 : 7 + na], K, u)
    return OK


_V = nb.types.float64[::1]
_M = nb.types.float64[:, ::1]
_I = nb.types.int64[:, ::1]
_IV = nb.types.int64[::1]
LOOP_ARGS = (
    nb.types.FunctionType(CONTROLLER_SIG), _V, _M, _V, _V, _I, _V, _IV, _V, _V,
    nb.types.float64, nb.types.int64, nb.types.int64, nb.types.float64, _M, nb.types.boolean,
    _M, _M, _M, _M, _V,
)  # fmt: skip


@_ijit
def _rk4(x, u, h, prog, fpar, hdr, data, k1, k2, k3, k4, xt):
    """One classical RK4 step of the derived program, x in place; its status."""
    n = x.shape[0]
    st = DK.rhs(x, u, prog, fpar, hdr, data, k1)
    if st == OK:
        for k in range(n):
            xt[k] = x[k] + h / 2 * k1[k]
        st = DK.rhs(xt, u, prog, fpar, hdr, data, k2)
    if st == OK:
        for k in range(n):
            xt[k] = x[k] + h / 2 * k2[k]
        st = DK.rhs(xt, u, prog, fpar, hdr, data, k3)
    if st == OK:
        for k in range(n):
            xt[k] = x[k] + h * k3[k]
        st = DK.rhs(xt, u, prog, fpar, hdr, data, k4)
    if st != OK:
        return st
    for k in range(n):
        x[k] = x[k] + h / 6 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k])
    return OK


@_jit_sig(nb.types.int64(*LOOP_ARGS))
def actuated_loop(
    step, x0, REF, z, p, prog, fpar, hdr, data, cdata, Ts, nsteps, substeps, ulim, stroke,
    has_stroke, X, U, UR, Z, info,
):  # fmt: skip
    """The zero-order-hold loop (module doc) in one call: ``step`` with its state z and
    parameters p; x0 (n,); REF (nsteps + 1, 18) the reference per sample; (prog, fpar, hdr,
    data) the plant's derived program (:class:`hexadyn.bondgraph.DerivedModel`); cdata the
    model's kernel data (leg lengths for the stroke check (6, 2) m when has_stroke);
    ``substeps`` RK4 steps per period Ts s; inputs clipped at ±ulim (≤ 0: no limit). Writes
    X (n_rows, n), applied U and raw UR (n_rows, 6), Z, info = [rows, status, 0, sample]."""
    cb, cp, _ = _unpack(cdata)
    n = x0.shape[0]
    x = x0.copy()
    u = np.zeros(6)
    ur = np.empty(6)
    k1, k2, k3, k4, xt = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    R = np.empty((3, 3))
    L = np.empty(6)
    Ld = np.empty(6)
    h = Ts / substeps
    nz = z.shape[0]
    for j in range(nsteps + 1):
        for k in range(nz):
            Z[j, k] = z[k]
        st = step(j * Ts, x, REF[j], z, p, ur)
        if st != OK:
            info[0], info[1], info[3] = j, st, j
            return CTL_FAILED
        for k in range(6):
            uk = ur[k]
            if ulim > 0.0:
                uk = min(max(uk, -ulim), ulim)
            u[k] = uk
            U[j, k] = uk
            UR[j, k] = ur[k]
        for k in range(n):
            X[j, k] = x[k]
        info[0] = j + 1
        if has_stroke:
            _rot_from_quat(x[3:7], R)
            if _stroke_margin(x[0:3], R, x[7:13], cb, cp, stroke, L, Ld) < 0.0:
                return STOPPED
        if j == nsteps:
            break
        for _ in range(substeps):
            st = _rk4(x, u, h, prog, fpar, hdr, data, k1, k2, k3, k4, xt)
            if st != OK:
                info[1], info[3] = st, j
                return PLANT_FAILED
    return DONE


__all__ = [
    "A_CYLINDER",
    "A_FORCE",
    "A_MOTOR",
    "N_ACT",
    "actuated_loop",
    "actuator_lqr_step",
    "actuator_pid_step",
]
