"""The papers' leg inertia model, :class:`PaperLegs` (docs/model.md §4).

The platform's own inertia, the motors, the friction (R_L on L̇, R_θ on θ̇) and the platform
weight belong to :class:`hexadyn.BondGraphModel`; a leg model contributes the legs' share of
the kinetic and potential energy:

    Ĩ = Ĩ_platform + Ĩ_legs,   G_full = G_platform + G_legs,   Q_grav = Q_platform + Q_legs.

The model supports two leg models, both evaluated by the one leg formula of
:mod:`hexadyn.dynamics.leg_kernels`: the papers' leg (this module) and the two-body leg
(:class:`hexadyn.TwoBodyLegs`, docs/two-body-leg.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexadyn.dynamics.leg_motion import LegKinematics, papers_gyristor
from hexadyn.errors import ParameterError
from hexadyn.parameters import LEG_PARAMS, missing_text

Array = NDArray


_NO_PLATFORM = np.zeros((3, 3))  # the legs' share alone: a platform without inertia


def _nonneg(name: str, v: float) -> float:
    v = float(v)
    if not (np.isfinite(v) and v >= 0.0):
        raise ParameterError(f"leg parameter {name} = {v} must be finite and >= 0")
    return v


@dataclass(frozen=True)
class PaperLegs:
    """The papers' leg: sliding mass m_u on L̇, isotropic transverse inertia I_b on θ̇, a
    gravitating mass m_g with its COM at c_g·L from the base joint ([Y12] eqs. 13–18,
    docs/model.md §4–§5).

    Kinetic energy per leg ½ m_u L̇² + ½ I_b |θ̇|² (the papers' diagonal I, no cross terms,
    no axial spin); potential m_g g (b_z + c_g L s_z), i.e. a vertical load c_g m_g g at the
    upper joint.

    Parameters
    ----------
    m_u : float  kg (≥ 0)
    I_b : float  kg·m² (≥ 0)
    m_g : float  kg (≥ 0)
    c_g : float  in [0, 1]

    Examples
    --------
    >>> PaperLegs(0.1, 0.005, 0.2, 0.5).m_g
    0.2
    """

    m_u: float
    I_b: float
    m_g: float
    c_g: float

    def __post_init__(self) -> None:
        for k in ("m_u", "I_b", "m_g"):
            object.__setattr__(self, k, _nonneg(k, getattr(self, k)))
        c = float(self.c_g)
        if not 0.0 <= c <= 1.0:
            raise ParameterError(f"leg parameter c_g = {c} must lie in [0, 1]")
        object.__setattr__(self, "c_g", c)

    @classmethod
    def from_params(cls, params) -> PaperLegs:
        """From a :class:`~hexadyn.dynamics.params.ModelParams` (m_u, I_b, m_g, c_g);
        :class:`ParameterError` naming the missing ones (unit, typical range)."""
        missing = [k for k in LEG_PARAMS if getattr(params, k) is None]
        if missing:
            raise ParameterError(
                f"model parameter(s) {missing_text(missing)} missing: the papers' legs need "
                "them (or give two-body legs, a [two_body_legs] table)"
            )
        return cls(params.m_u, params.I_b, params.m_g, params.c_g)

    def gyristor(self, kin: LegKinematics) -> Array:
        """G_legs = Σ_i m_u K^L_iᵀ K̇^L_i + I_b K^θ_iᵀ K̇^θ_i (..., 6, 6), the legs' part of
        [Y12] eq. (18) (``kin`` carries a twist;
        :func:`hexadyn.dynamics.leg_jacobian_kernels.papers_gyristor` without the
        platform); G_legs v is the legs' velocity-product force of the equation of motion."""
        return papers_gyristor(kin, _NO_PLATFORM, m_u=self.m_u, I_b=self.I_b)
