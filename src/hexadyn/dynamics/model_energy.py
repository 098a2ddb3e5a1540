"""Energy and power of :class:`hexadyn.BondGraphModel` (docs/model.md §9): the stored
energies (kinetic ½vᵀĨv, potential, magnetic ½La Σi²) and the power flows (input,
resistive, friction) of a state, one state at a time or a batch, from the kernels'
``energy_power`` entry (:mod:`hexadyn.dynamics.model_kernels`)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hexadyn.dynamics.model_batch as batch
from hexadyn.dynamics.model_entries import FORCE_ARGS, VOLTAGE_ARGS, ZERO6
from hexadyn.dynamics.state import Energy, Power

__all__ = ["EnergyPowerMixin"]


class EnergyPowerMixin:
    """Energies and powers of the model (mixed into BondGraphModel, which provides
    ``_state_call`` and ``_params``)."""

    def _energy_power(self, x, u, mode: int) -> tuple[NDArray, NDArray]:
        names = FORCE_ARGS if mode else VOLTAGE_ARGS
        return self._state_call("energy_power", x, u, mode, (np.empty(3), np.empty(3)), names)

    def energy(self, x: ArrayLike) -> Energy:
        """Kinetic ½vᵀĨv, potential (zero at z = 0) and magnetic ½La Σi² energy, J.

        ``x`` : state, shape (19,). The potential is V = m_p g t_z + Σ_i V_leg,i
        (docs/model.md §5, gravity from one potential); returns :class:`Energy` (floats, J).
        """
        E, _ = self._energy_power(x, ZERO6, 0)
        return Energy(float(E[0]), float(E[1]), float(E[2]))

    def power(self, x: ArrayLike, u: ArrayLike) -> Power:
        """Input Σ V·i, resistive Ra Σ i², friction R_L ΣL̇² + R_θ Σ|θ̇|², W.

        ``x`` : state, shape (19,); ``u`` : voltages, shape (6,), V. Along :meth:`rhs`,
        dE/dt = input − resistive − friction exactly (docs/model.md §9); returns
        :class:`Power` (floats, W).
        """
        self._params.require_motor("power (voltage mode)")
        _, P = self._energy_power(x, u, 0)
        return Power(float(P[0]), float(P[1]), float(P[2]))

    def power_force(self, x: ArrayLike, F: ArrayLike) -> Power:
        """Powers in force mode (:meth:`rhs_force`), W: input = Σ F_i L̇_i (mechanical),
        resistive = 0, friction as in :meth:`power`. Then d(kinetic + potential)/dt =
        input − dissipation (the currents, hence the magnetic energy, stay constant)."""
        _, P = self._energy_power(x, F, 1)
        return Power(float(P[0]), 0.0, float(P[2]))

    def energy_power_batch(
        self, X: ArrayLike, U: ArrayLike, *, mode: str = "voltage"
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(E, P), each (N, 3), of N states X (N, 19) under inputs U (N, 6) or (6,) (voltages,
        V, or leg forces, N, with ``mode="force"``) in one compiled call (what
        :func:`hexadyn.simulate` records at every output sample): E = kinetic, potential,
        magnetic (J, :meth:`energy` row by row), P = input, resistive, friction (W,
        :meth:`power` or :meth:`power_force`)."""
        if mode == "voltage":
            self._params.require_motor("energy_power_batch (voltage mode)")
        return batch.energy_power(self, X, U, mode)
