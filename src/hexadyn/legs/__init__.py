"""Leg types behind one kinematic interface.

Each leg type maps the platform joint positions P_i (base frame) to the actuator
coordinates ρ_i and to the *velocity-gradient vector* a_i with ρ̇_i = a_i · Ṗ_i. With
Ṗ_i = ω × q_i + ṫ that gives every leg type's Jacobian row in the twist [ω, ṫ]:

    ∂ρ_i/∂[ω, ṫ] = [(q_i × a_i)ᵀ, a_iᵀ]

* :class:`~hexadyn.legs.ups.UPSLegs` — extensible legs ([Y08] eqs. 4–11): ρ_i = L_i, a_i = s_i.
* :class:`~hexadyn.legs.pss.PSSLegs` — a slider on a fixed axis e_i pushing a rod of fixed
  length c ([L12]; docs/orthogonal.md): ρ_i = Δl_i, a_i = u_i / (u_i · e_i).
"""

from hexadyn.legs.pss import PSSLegs
from hexadyn.legs.ups import UPSLegs

LegSet = UPSLegs | PSSLegs

__all__ = ["LegSet", "PSSLegs", "UPSLegs"]
