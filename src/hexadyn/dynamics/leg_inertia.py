"""Leg inertia models behind one small interface (spec yildiz-model.md §4.2).

The platform's own inertia, the motors, the friction (R_L on L̇, R_θ on θ̇) and the platform
weight stay in :class:`hexadyn.BondGraphModel`; a leg model supplies only the legs' share of
the kinetic and potential energy, as the terms the equation of motion needs:

    Ĩ = Ĩ_platform + Ĩ_legs,   G_full = G_platform + G_legs,   Q_grav = Q_platform + Q_legs

with the invariants every implementation must keep (checked by the tests for the papers'
leg; a new model should run the same checks):

* ``virtual_inertia`` is symmetric positive semi-definite and its derivative along a motion
  equals ``gyristor + gyristorᵀ`` (so that power balances);
* ``bias`` equals ``gyristor @ v``;
* ``gravity`` is −∂V/∂(pose) mapped on the twist, V = ``potential_energy`` (one potential);
* ``kinetic_energy`` equals ½ vᵀ Ĩ_legs v.

Every method receives one :class:`~hexadyn.dynamics.leg_motion.LegKinematics` bundle (poses,
K^L, K^θ and, where a twist is needed, Ṡ, L̇, θ̇), may get leading batch axes and complex
arrays (complex-step linearisation: write methods with analytic operations only).

The papers' leg is :class:`PaperLegs`; the two-body leg (cylinder + piston, issue 8) plugs
in as ``hd.BondGraphModel(plat, legs=TwoBodyLegs(...))``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from hexadyn.dynamics.leg_motion import LegKinematics, transpose_times
from hexadyn.errors import ParameterError

Array = NDArray


def _T(a: Array) -> Array:
    return np.swapaxes(a, -1, -2)


def _flat(Kth: Array) -> Array:
    """K^θ (..., 6, 3, 6) stacked as (..., 18, 6)."""
    return Kth.reshape(Kth.shape[:-3] + (18, 6))


@runtime_checkable
class LegInertiaModel(Protocol):
    """What a leg model gives the bond-graph model (all in the twist coordinates v = [ω, ṫ]).

    Shapes below omit an optional leading batch axis ``...``.
    """

    def virtual_inertia(self, kin: LegKinematics) -> Array:
        """The legs' contribution to Ĩ, (6, 6), kg / kg·m / kg·m²."""
        ...

    def gyristor(self, kin: LegKinematics) -> Array:
        """The legs' contribution to the gyristor G (6, 6) (``kin`` carries a twist)."""
        ...

    def bias(self, kin: LegKinematics) -> Array:
        """The legs' G·v (6,), N·m | N (``kin`` carries a twist); cheaper than gyristor()@v."""
        ...

    def gravity(self, kin: LegKinematics, g: float) -> Array:
        """The legs' generalised gravity force (6,) = −∂V_legs/∂pose on the twist, N·m | N."""
        ...

    def potential_energy(self, kin: LegKinematics, g: float) -> Array:
        """Gravitational potential energy of the legs (scalar), J, zero at z = 0."""
        ...

    def kinetic_energy(self, kin: LegKinematics) -> Array:
        """Kinetic energy of the legs (scalar), J (``kin`` carries a twist)."""
        ...


def _nonneg(name: str, v: float) -> float:
    v = float(v)
    if not (np.isfinite(v) and v >= 0.0):
        raise ParameterError(f"leg parameter {name} = {v} must be finite and >= 0")
    return v


@dataclass(frozen=True)
class PaperLegs:
    """The papers' leg: sliding mass m_u on L̇, isotropic transverse inertia I_b on θ̇, a
    gravitating mass m_g with its COM at c_g·L from the base joint (spec §3.5, §4.1).

    Kinetic energy per leg ½ m_u L̇² + ½ I_b |θ̇|² (the seed's diagonal I, no cross terms,
    no axial spin); potential m_g g (b_z + c_g L s_z), i.e. a vertical load c_g m_g g at the
    upper joint.

    Parameters
    ----------
    m_u : float  kg (≥ 0)
    I_b : float  kg·m² (≥ 0)
    m_g : float  kg (≥ 0)
    c_g : float  in [0, 1]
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
        """From a :class:`~hexadyn.dynamics.params.ModelParams` (m_u, I_b, m_g, c_g)."""
        return cls(params.m_u, params.I_b, params.m_g, params.c_g)

    # ------------------------------------------------------------------ inertia
    def virtual_inertia(self, kin: LegKinematics) -> Array:
        """Σ_i m_u K^L_iᵀ K^L_i + I_b K^θ_iᵀ K^θ_i (..., 6, 6), the legs' part of [Y12] eq. (17)."""
        KL, Kt = kin.KL, _flat(kin.Ktheta)
        return self.m_u * (_T(KL) @ KL) + self.I_b * (_T(Kt) @ Kt)

    def gyristor(self, kin: LegKinematics) -> Array:
        """Σ_i m_u K^L_iᵀ K̇^L_i + I_b K^θ_iᵀ K̇^θ_i (..., 6, 6), the legs' part of [Y12] eq. (18)."""
        return self.m_u * (_T(kin.KL) @ kin.KL_dot()) + self.I_b * (
            _T(_flat(kin.Ktheta)) @ _flat(kin.Ktheta_dot())
        )

    def bias(self, kin: LegKinematics) -> Array:
        """G_legs v = Σ_i m_u K^L_iᵀ (K̇^L_i v) + I_b K^θ_iᵀ (K̇^θ_i v) (..., 6)."""
        aL = kin.KL_dot_v()
        ath = kin.Ktheta_dot_v()
        return self.m_u * transpose_times(kin.KL, aL) + self.I_b * transpose_times(
            _flat(kin.Ktheta), ath.reshape(ath.shape[:-2] + (18,))
        )

    # ------------------------------------------------------------------ gravity, energy
    def gravity(self, kin: LegKinematics, g: float) -> Array:
        """−∂V_legs/∂pose on the twist (..., 6): Σ_i −c_g m_g g [q_i × e_z; e_z].

        Equals K^L_iᵀ F_i + K^θ_iᵀ M_i with F_i = −m_g g c_g s_iz and
        M_i = −m_g g c_g L_i (s_i × e_z) (spec §4.1; replaces [Y12] eqs. 34–35, errata 3).
        """
        w = self.c_g * self.m_g * g
        q = kin.q
        out = np.zeros(q.shape[:-2] + (6,), dtype=q.dtype)
        # q × e_z = (q_y, −q_x, 0)
        out[..., 0] = -w * np.sum(q[..., 1], axis=-1)
        out[..., 1] = w * np.sum(q[..., 0], axis=-1)
        out[..., 5] = -6.0 * w
        return out

    def potential_energy(self, kin: LegKinematics, g: float) -> Array:
        """Σ_i m_g g (b_iz + c_g S_iz) (...), J."""
        bz = kin.base_points[:, 2]
        return self.m_g * g * np.sum(bz + self.c_g * kin.S[..., 2], axis=-1)

    def kinetic_energy(self, kin: LegKinematics) -> Array:
        """Σ_i ½ m_u L̇_i² + ½ I_b |θ̇_i|² (...), J."""
        kin.require_twist()
        return 0.5 * self.m_u * np.sum(kin.Ldot**2, axis=-1) + 0.5 * self.I_b * np.sum(
            kin.thetadot**2, axis=(-1, -2)
        )
