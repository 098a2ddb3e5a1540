"""Batched output kernels of :func:`hexadyn.simulation.driver` (numba): the stored energies and the
power flows at every output sample of a run in one compiled call (spec yildiz-model.md §4.1;
the same per-state formulas as :func:`hexadyn.dynamics.model_kernels.energy` / ``power``, which they
call row by row).
"""

from __future__ import annotations

from hexadyn._jit import jit as _jit
from hexadyn.dynamics import model_kernels as K


@_jit
def energy_power_batch(X, U, b, p, prm, mode, E, P):
    """Energies and powers of N states.

    Parameters
    ----------
    X : (N, 19) states (unit quaternions), C-contiguous
    U : (N, 6) inputs, V (mode 0) or N (mode 1; not read: the caller forms Σ F L̇)
    b, p, prm : the kernels' base points (6, 3) m, platform points (6, 3) m, parameters (20,)
    mode : 0 voltage, 1 force
    E : (N, 3) out: kinetic, potential, magnetic, J
    P : (N, 3) out: input Σ V i (0 in force mode), resistive Ra Σ i² (0 in force mode),
        friction R_L Σ L̇² + R_θ Σ |θ̇|², W
    """
    for n in range(X.shape[0]):
        x = X[n]
        K.energy(x, b, p, prm, E[n])
        if mode == 0:
            K.power(x, U[n], b, p, prm, P[n])
        else:
            P[n, 0] = 0.0
            P[n, 1] = 0.0
            P[n, 2] = K._friction_power(x, b, p, prm)
