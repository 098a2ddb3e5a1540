"""numba steps of the decentralised joint controllers (docs/guide.md §6.3).

* :func:`joint_pid_step` — per leg i, with e_i = L_d,i − L_i:
  u_i = V_g,i + k_P e_i + k_I z_i + k_D (L̇_d,i − L̇_i), z_i ← clip(z_i + T_s e_i, ±V_I/k_I),
  V_g = Ra F_g/Kt the gravity feed-forward: the holding forces F_g of the model's inverse
  dynamics at the reference pose ([Y12] eq. (17) at rest,
  :func:`hexadyn.control.closed_loop_kernels._inverse_dynamics`).
* :func:`iff_filter` — integral force feedback (active damping with leg force sensors):
  u_i ← u_i − g w_i, w = ΔF/(s + ω_i) of the measured leg force less its first reading
  (ΔF = F̃ − F̃(0): load cells tared at the start, so the static load does not wind the
  integrator up), discretised per sample as w ← w + T_s (ΔF − ω_i w) (the pseudo-integrator
  of the IFF literature; ω_i = 0: the pure integrator g/s).
"""

from __future__ import annotations

import numpy as np

from hexadyn._jit import jit, jit_sig
from hexadyn.control.closed_loop_kernels import (
    CONTROLLER_SIG,
    M_FORCES,
    _inverse_dynamics,
    _legs,
)
from hexadyn.dynamics.model_kernels import _rot_from_quat, _unpack
from hexadyn.dynamics.params import KT, OK, RA
from hexadyn.rotations import matrix_from_angles_xyz_kernel

#: :func:`joint_pid_step`'s parameters: k_P (V/m), k_I (V/(m·s)), k_D (V·s/m), V_I (V), T_s
#: (s), then the model's kernel data
J_KP, J_KI, J_KD, J_VI, J_TS, J_DATA = 0, 1, 2, 3, 4, 5
#: :func:`iff_filter`'s parameters: g (V/(N·s)), ω_i (rad/s), T_s (s); its state: w (6),
#: the tare F̃(0) (6), a started flag
I_GAIN, I_CORNER, I_TS, N_IFF = 0, 1, 2, 3
N_IFF_STATE = 13


@jit
def joint_pid_terms(x, ref, z, b, pp, prm, kp, ki, kd, zmax, Ts, Fg, pid, Ld):
    """The joint PID of one sample, shared by the voltage law (:func:`joint_pid_step`) and
    the leg-force law of other actuators (:mod:`hexadyn.control.actuated_kernels`): Fg (6,)
    the holding leg forces at the reference pose (N), pid (6,) = k_P e + k_I z + k_D ė in
    the gains' units, Ld (6,) the measured leg rates (m/s); z (6,) the integrals ∫e dt
    (m·s), advanced by T_s e and clipped at ±zmax. Returns the inverse dynamics' status."""
    R = np.empty((3, 3))
    Rr = np.empty((3, 3))
    _rot_from_quat(x[3:7], R)
    matrix_from_angles_xyz_kernel(ref[3], ref[4], ref[5], Rr)
    zero = np.zeros(6)
    ws = np.zeros(2)
    st = _inverse_dynamics(ref[0:3], Rr, zero, zero, b, pp, prm, Fg, Ld, ws)
    if st != OK:
        return st
    L = np.empty(6)
    Lr = np.empty(6)
    Ldr = np.empty(6)
    _legs(x[0:3], R, x[7:13], b, pp, L, Ld)
    _legs(ref[0:3], Rr, ref[6:12], b, pp, Lr, Ldr)
    for k in range(6):
        e = Lr[k] - L[k]
        z[k] = min(max(z[k] + Ts * e, -zmax), zmax)
        pid[k] = kp * e + ki * z[k] + kd * (Ldr[k] - Ld[k])
    return OK


@jit_sig(CONTROLLER_SIG)
def joint_pid_step(t, x, ref, z, p, u):
    """The joint PID with gravity feed-forward (module doc); z (6,) the integrals, m·s.
    Returns a status of :mod:`hexadyn.dynamics.params` (the inverse dynamics')."""
    b, pp, prm = _unpack(p[J_DATA:])
    kp, ki, kd, vi, Ts = p[J_KP], p[J_KI], p[J_KD], p[J_VI], p[J_TS]
    zmax = vi / ki if ki > 0.0 else 0.0
    F = np.empty(6)
    pid = np.empty(6)
    Ld = np.empty(6)
    st = joint_pid_terms(x, ref, z, b, pp, prm, kp, ki, kd, zmax, Ts, F, pid, Ld)
    if st != OK:
        return st
    for k in range(6):
        u[k] = prm[RA] * F[k] / prm[KT] + pid[k]
    return OK


@jit
def iff_filter(x, w, p, u):
    """Integral force feedback (module doc): u (6,) V reduced by g·w, then the filter state
    w (:data:`N_IFF_STATE`,) advanced with the measured leg forces x[M_FORCES:M_FORCES+6], N,
    less the tare."""
    g, wi, Ts = p[I_GAIN], p[I_CORNER], p[I_TS]
    if w[12] == 0.0:
        w[12] = 1.0
        for k in range(6):
            w[6 + k] = x[M_FORCES + k]
    for k in range(6):
        u[k] -= g * w[k]
        w[k] += Ts * (x[M_FORCES + k] - w[6 + k] - wi * w[k])


__all__ = [
    "I_CORNER",
    "I_GAIN",
    "I_TS",
    "J_DATA",
    "N_IFF",
    "N_IFF_STATE",
    "iff_filter",
    "joint_pid_step",
]
