"""numba rhs of a BondGraphModel with two-body legs (imported only when numba is installed).

The forward dynamics is issue 8's compiled kernel
(:func:`hexadyn.dynamics.two_body_kernels.forward_dynamics`, tested there against the numpy
two-body legs); this module adds the rest of the 19-state rhs exactly as the papers'-legs
kernel does (quaternion rate, motor equation with L̇ = K^L v) and the energy rates.
Status codes: those of :mod:`hexadyn.dynamics.model_kernels` (1–3, 7), or 100 + the two-body
kernel's status.
"""

from __future__ import annotations

import numpy as np

from hexadyn._jit import HAVE_NUMBA
from hexadyn._jit import jit as _jit
from hexadyn.dynamics import model_kernels as K

if HAVE_NUMBA:
    from hexadyn.dynamics import two_body_kernels as TB
else:  # importable without numba (doctest collection); never called then
    TB = None


@_jit
def rhs_aug(x, u, data, tbprm, lp, spin_tol, had_tol, mode, dx, info):
    """[dx/dt (19), P_in, P_diss] into dx (19 or 21 entries: the energy rates only if 21)."""
    if x.shape[0] != 19 or u.shape[0] != 6:
        return K.BAD_SHAPE
    st, k = K._check_inputs(x, u)
    if st != K.OK:
        info[0] = k
        return st
    b, p, prm = K._unpack(data)
    R = np.empty((3, 3))
    K._rot_from_quat(x[3:7], R)
    Kt, La, Ra = prm[9], prm[7], prm[8]
    F = np.empty(6)
    for j in range(6):
        F[j] = u[j] if mode == 1 else Kt * x[13 + j]
    acc = np.empty(6)
    inf2 = np.zeros(2)
    st = TB.forward_dynamics(x[0:3], R, x[7:13], F, b, p, tbprm, lp, spin_tol, had_tol, acc, inf2)
    if st != 0:
        info[0] = inf2[0]
        return 100 + st
    ox, oy, oz = x[7], x[8], x[9]
    dx[0] = x[10]
    dx[1] = x[11]
    dx[2] = x[12]
    dx[3] = -0.5 * (ox * x[4] + oy * x[5] + oz * x[6])
    dx[4] = 0.5 * (x[3] * ox + (oy * x[6] - oz * x[5]))
    dx[5] = 0.5 * (x[3] * oy + (oz * x[4] - ox * x[6]))
    dx[6] = 0.5 * (x[3] * oz + (ox * x[5] - oy * x[4]))
    for j in range(6):
        dx[7 + j] = acc[j]
    pin = 0.0
    for j in range(6):
        ld = K._leg_rate(x, R, b, p, j)
        if mode == 1:
            dx[13 + j] = 0.0
            pin += u[j] * ld
        else:
            dx[13 + j] = (u[j] - Ra * x[13 + j] - Kt * ld) / La
    if dx.shape[0] == 21:
        fr = K._friction_power(x, b, p, prm)
        if mode == 1:
            dx[19] = pin
            dx[20] = fr
        else:
            res = 0.0
            for j in range(6):
                pin += u[j] * x[13 + j]
                res += x[13 + j] * x[13 + j]
            dx[19] = pin
            dx[20] = Ra * res + fr
    return K.OK
