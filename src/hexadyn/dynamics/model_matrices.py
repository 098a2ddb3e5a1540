"""The papers' bond-graph matrices of a :class:`~hexadyn.dynamics.model.BondGraphModel` at a
pose: the gyristor G_full, T_I and Ṫ_I and the 30 × 30 inertia I ([Y08] (15)–(20), [Y12]
(13)–(21); docs/model.md §3–§4). They are the views of the model the bond graph draws and
checks (hexadyn.bondgraph); the state equations use the kernels of
:mod:`hexadyn.dynamics.model_kernels`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hexadyn.dynamics.leg_motion as bg
from hexadyn.dynamics.leg_inertia import PaperLegs
from hexadyn.pose import Pose

__all__ = ["BondGraphMatricesMixin"]


class BondGraphMatricesMixin:
    """The bond-graph matrices of the model at a pose (mixed into BondGraphModel, which
    provides ``leg_kinematics``, ``_pose``, ``_legs``, ``_body`` and ``_params``)."""

    def gyristor(self, pose: Pose, twist: ArrayLike) -> NDArray[np.float64]:
        """G_full = T_Iᵀ I Ṫ_I + blockdiag([ω]× I_P,world, 0) (6, 6), [Y12] eqs. (18)–(21).

        So that Ĩ v̇ = Q − G_full v and dĨ/dt = G_full + G_fullᵀ (docs/model.md §4).
        """
        kin = self.leg_kinematics(pose, twist)
        m, c, inertia = self._body
        legs = self._legs
        if isinstance(legs, PaperLegs):  # one kernel: the platform and the papers' legs
            return bg.papers_gyristor(kin, inertia, m, c, legs.m_u, legs.I_b)
        return bg.papers_gyristor(kin, inertia, m, c) + legs.gyristor(kin)

    def inertial_velocity_matrix(self, pose: Pose) -> NDArray[np.float64]:
        """T_I (30, 6) at a pose ([Y12] eqs. 13–16)."""
        kin = self.leg_kinematics(pose)
        return bg.inertial_velocity_matrix(kin.KL, kin.Ktheta, kin.R @ self._body[1])

    def inertial_velocity_matrix_rate(self, pose: Pose, twist: ArrayLike) -> NDArray[np.float64]:
        """Ṫ_I (30, 6) along the twist, analytic."""
        kin = self.leg_kinematics(pose, twist)
        r_dot = np.cross(kin.omega, kin.R @ self._body[1])
        return bg.inertial_velocity_matrix_rate(kin.KL_dot(), kin.Ktheta_dot(), r_dot)

    def inertia_matrix(self, pose: Pose) -> NDArray[np.float64]:
        """The papers' 30 × 30 diagonal inertia I at a pose (PaperLegs parameters).

        I = diag(m_u, I_b E₃ (per leg), R I_P Rᵀ, m_p E₃), kg and kg m² ([Y08] (15)–(20),
        [Y12] (13)–(18)); returns ndarray, shape (30, 30).
        """
        _, R = self._pose(pose)
        p = self._params
        m, _, inertia = self._body
        return bg.inertia_matrix(R, inertia, m, p.m_u, p.I_b)
