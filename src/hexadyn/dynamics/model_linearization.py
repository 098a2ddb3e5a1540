"""Jacobians and linearisations of :class:`hexadyn.BondGraphModel` (docs/model.md §11):
∂rhs/∂x by complex step through the kernel, the papers' Φ over [ω, ṫ, i] at rest and the
full (A, B) over [δt, δφ, ω, ṫ, i] (:mod:`hexadyn.dynamics.linearize`)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hexadyn.dynamics.linearize as _lin
from hexadyn.dynamics.model_entries import FORCE_ARGS, VOLTAGE_ARGS
from hexadyn.dynamics.state import N_STATE
from hexadyn.pose import Pose

__all__ = ["LinearizationMixin"]


class LinearizationMixin:
    """Jacobians and linearisations of the model (mixed into BondGraphModel, which provides
    ``_state_call`` and ``_params``)."""

    def jacobian(self, t: float, x: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
        """∂rhs/∂x (19, 19) at (x, u), exact (complex step through the kernel, the current
        columns analytic); for stiff integrators."""
        self._params.require_motor("jacobian (voltage mode)")
        J = np.empty((N_STATE, N_STATE))
        return self._state_call("jacobian", x, u, 0, J, VOLTAGE_ARGS)

    def jacobian_force(self, t: float, x: ArrayLike, F: ArrayLike) -> NDArray[np.float64]:
        """∂rhs_force/∂x (19, 19) in force mode, exact."""
        J = np.empty((N_STATE, N_STATE))
        return self._state_call("jacobian", x, F, 1, J, FORCE_ARGS)

    def state_matrix(self, pose: Pose) -> NDArray[np.float64]:
        """The papers' Φ (12, 12) over [ω, ṫ, i] at rest at ``pose`` ([Y12] eq. 52,
        docs/model.md §11)."""
        self._params.require_motor("state_matrix")
        self._check_native("state_matrix")
        return _lin.state_matrix(self, pose)

    def input_matrix(self, pose: Pose | None = None) -> NDArray[np.float64]:
        """The voltage input matrix (12, 6) = [0; E₆/La] of Φ (docs/model.md §11)."""
        self._params.require_motor("input_matrix")
        return _lin.input_matrix(self, pose)

    def linearize(self, x: ArrayLike, u: ArrayLike) -> tuple[NDArray, NDArray]:
        """Full linearisation (A (18, 18), B (18, 6)) over [δt, δφ, ω, ṫ, i]
        (docs/model.md §11)."""
        self._params.require_motor("linearize (voltage mode)")
        return _lin.linearize(self, x, u)
