"""Statics and configuration-dependent terms of :class:`hexadyn.BondGraphModel`
(docs/model.md §8, §10): the holding forces, currents and voltages of a pose, Q_grav, the
virtual inertia Ĩ = T_Iᵀ I T_I ([Y12] eq. 17) and the identification regressor, from the
kernels of :mod:`hexadyn.dynamics.model_batch_kernels` and the inverse dynamics."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hexadyn.dynamics.model_batch as batch
import hexadyn.dynamics.regressor as _regressor
from hexadyn.dynamics.model_entries import ZERO6
from hexadyn.pose import Pose

__all__ = ["StaticsMixin"]


class StaticsMixin:
    """Statics and pose-dependent terms of the model (mixed into BondGraphModel, which
    provides ``inverse_dynamics``, ``_check_native`` and ``_params``)."""

    def regressor(self, pose: Pose, twist: ArrayLike, accel: ArrayLike) -> NDArray[np.float64]:
        """Y (6, n_θ) or (N, 6, n_θ) with inverse_dynamics = Y θ, θ the inertial, gravity and
        friction constants (:mod:`hexadyn.dynamics.regressor`, docs/identification.md)."""
        return _regressor.regressor(self, pose, twist, accel)

    def holding_forces(self, pose: Pose) -> NDArray[np.float64]:
        """Leg forces (6,), N, that hold ``pose`` at rest: K^Lᵀ F = −Q_grav."""
        return self.inverse_dynamics(pose, ZERO6, ZERO6)

    def holding_currents(self, pose: Pose) -> NDArray[np.float64]:
        """Currents (6,), A, that hold ``pose`` at rest: F/Kt."""
        self._check_native("holding_currents")
        self._params.require_motor("holding_currents")
        return self.holding_forces(pose) / self._params.Kt

    def holding_voltages(self, pose: Pose) -> NDArray[np.float64]:
        """Static-equilibrium armature voltages (6,), V: Ra·i_hold (docs/model.md §10)."""
        self._params.require_motor("holding_voltages")
        return self._params.Ra * self.holding_currents(pose)

    def _terms(self, pose: Pose, twist: NDArray | None = None):
        """(Ĩ, Q_free, K^L, L̇) at a pose, single ((6, 6), (6,), ...) or batched ((N, ...))."""
        return batch.terms(self, pose, twist)

    def generalized_gravity(self, pose: Pose) -> NDArray[np.float64]:
        """Q_grav (6,) or (N, 6) = −∇V on the twist, N·m | N (platform + legs)."""
        return self._terms(pose)[1]

    def virtual_inertia(self, pose: Pose) -> NDArray[np.float64]:
        """Ĩ = T_Iᵀ I T_I (6, 6) or (N, 6, 6) for a batched pose, [Y12] eq. (17) (blockwise),
        exactly symmetric.

        Over v = [ω, ṫ]: kg·m² (ω–ω), kg·m (cross), kg (ṫ–ṫ).
        """
        return self._terms(pose)[0]
