"""The linear DC motor of each leg (the papers' GY element; docs/model.md §7).

    La di_i/dt = V_i − Ra i_i − Kt L̇_i        (the corrected [Y12] eq. 22 / [Y08] eq. 24)
    F_i        = Kt i_i                        axial force, positive extends the leg

Kt is both the force constant (N/A) and the back-EMF constant (V·s/m). The motor equation
itself is evaluated by the model kernels (:mod:`hexadyn.dynamics.model_kernels`); this
module inverts it for the inverse dynamics.
"""

from __future__ import annotations

from numpy.typing import ArrayLike, NDArray


def steady_voltage(
    i: ArrayLike, Ldot: ArrayLike, Ra: float, Kt: float, La: float = 0.0, di_dt=None
) -> NDArray:
    """V = Ra i + Kt L̇ (+ La di/dt) (..., 6), V: the voltage that gives di/dt (default 0).

    Parameters
    ----------
    i : (..., 6) currents, A
    Ldot : (..., 6) leg rates, m/s
    Ra, Kt, La : Ω, N/A, H
    di_dt : (..., 6) current rates, A/s, or None (steady currents)
    """
    V = Ra * i + Kt * Ldot
    if di_dt is not None:
        V = V + La * di_dt
    return V
