"""The linear DC motor of each leg (the seed's GY element; spec yildiz-model.md §4.1).

    La di_i/dt = V_i − Ra i_i − Kt L̇_i        (corrects [Y12] eq. 22 / [Y08] eq. 24, errata 2)
    F_i        = Kt i_i                        axial force, positive extends the leg

Kt is both the force constant (N/A) and the back-EMF constant (V·s/m). Complex-safe.
"""

from __future__ import annotations

from numpy.typing import NDArray

Array = NDArray


def motor_force(i: Array, Kt: float) -> Array:
    """Axial leg force F = Kt i (..., 6), N, from currents i (..., 6), A."""
    return Kt * i


def back_emf(Ldot: Array, Kt: float) -> Array:
    """Back-EMF Kt L̇ (..., 6), V, from leg rates L̇ (..., 6), m/s."""
    return Kt * Ldot


def current_rate(V: Array, i: Array, Ldot: Array, La: float, Ra: float, Kt: float) -> Array:
    """di/dt = (V − Ra i − Kt L̇)/La (..., 6), A/s.

    Parameters
    ----------
    V : (..., 6) armature voltages, V
    i : (..., 6) currents, A
    Ldot : (..., 6) leg rates, m/s
    La, Ra, Kt : H, Ω, N/A
    """
    return (V - Ra * i - Kt * Ldot) / La


def steady_voltage(i: Array, Ldot: Array, Ra: float, Kt: float, La: float = 0.0, di_dt=None):
    """V = Ra i + Kt L̇ (+ La di/dt) (..., 6), V: the voltage that gives di/dt (default 0)."""
    V = Ra * i + Kt * Ldot
    if di_dt is not None:
        V = V + La * di_dt
    return V
