"""Physical parameters of the papers' dynamic model and the kernels' packed data layout.

:class:`ModelParams` is the frozen, validated set of the ``[model]`` table of a preset or
geometry file; the names, units and valid ranges live in :mod:`hexadyn.parameters`
(docs/model.md, "Parameters"). The parameters live apart from the state.

The numba kernels (:mod:`hexadyn.dynamics.model_kernels`) read one float64 vector per model,
packed by :func:`pack` and laid out once here::

    data = [ b (6 × 3) | p (6 × 3) | prm (N_PRM) | leg table (6 × N_LEG), two-body legs only ]
             DATA_BASE   DATA_PLATFORM  DATA_PRM      DATA_LEGS

``prm`` slots are the module constants :data:`M_P` … :data:`COM` (the kernels read them by
name; M_P, I_P and COM hold the rigid body of the platform and its payload,
:func:`hexadyn.dynamics.payload.rigid_body`, GRAVITY the gravity vector); the leg table
holds the per-leg constants of the one leg formula both leg models share
(:mod:`hexadyn.dynamics.leg_kernels`). The papers' legs have no table: their leg
constants are the scalars m_u, I_b, m_g, c_g of ``prm``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.dynamics.payload import Payload, rigid_body
from hexadyn.errors import ParameterError
from hexadyn.parameters import (
    LEG_PARAMS,
    MOTOR_PARAMS,
    OPTIONAL,
    PARAM_NAMES,
    check_unknown,
    check_values,
    missing_text,
    validated,
)

__all__ = ["PARAM_NAMES", "ModelParams", "check_values", "pack"]

# ---------------------------------------------------------------------- kernel layout
#: slots of the parameter vector ``prm``: the rigid body's mass (kg; platform plus payload),
#: the papers' leg (m_u kg, I_b kg m², m_g kg, c_g), friction (R_L N s/m, R_theta
#: N m s/rad), motor (La H, Ra ohm, Kt N/A); the gravity vector γ (m/s², base frame) in the
#: 3 slots from :data:`GRAVITY`; the inertia about the body's COM (platform frame, kg m²)
#: row-major in the 9 slots from :data:`I_P`; the body's COM c (m, platform frame) in the
#: 3 slots from :data:`COM`
M_P, M_U, I_B, M_G, C_G, R_L, R_THETA, LA, RA, KT = range(10)
GRAVITY = 10
I_P = 13
COM = 22
#: length of ``prm`` (the papers' legs); a two-body ``prm`` has the leg table appended
N_PRM = 25
#: the ``prm`` slot of each :class:`ModelParams` field (I_P, gravity: the first of their 9
#: and 3 slots; g is |gravity| and has no slot of its own)
PRM_SLOTS: dict[str, int] = {
    "m_p": M_P,
    "m_u": M_U,
    "I_b": I_B,
    "m_g": M_G,
    "c_g": C_G,
    "R_L": R_L,
    "R_theta": R_THETA,
    "La": LA,
    "Ra": RA,
    "Kt": KT,
    "gravity": GRAVITY,
    "I_P": I_P,
}

#: columns of the leg table (6, N_LEG), one row per leg, for the one leg formula
#: T_i = ½ ȧᵀ M_a ȧ, M_a = m_a u uᵀ + (J(L)/L²)(E − u uᵀ) + I_ax r rᵀ,
#: J(L) = J₀ + m_J (L − d_J)², V_i = g (m b_z + m_S S_z + w u_z) (docs/two-body-leg.md):
#: axial mass m_a (kg), J₀ (kg m²), m_J (kg), d_J (m), spin inertia I_ax (kg m²), leg mass
#: m (kg), joint mass m_S (kg), first moment w (kg m), first universal-joint axis e₁ (3),
#: the spin tolerance (sin² below which the spin is singular; < 0: not checked)
(
    LEG_AXIAL_MASS,
    LEG_J0,
    LEG_J_MASS,
    LEG_J_OFFSET,
    LEG_SPIN_INERTIA,
    LEG_MASS,
    LEG_JOINT_MASS,
    LEG_MOMENT,
    LEG_E1,
) = range(9)
LEG_SPIN_TOL = LEG_E1 + 3
N_LEG = LEG_SPIN_TOL + 1

#: offsets of the packed data vector
DATA_BASE = 0
DATA_PLATFORM = 18
DATA_PRM = 36
DATA_LEGS = DATA_PRM + N_PRM
#: length of the data vector of the papers' legs (a two-body one adds 6 × N_LEG)
N_DATA = DATA_LEGS

#: status codes the kernels return (the model turns them into hexadyn errors; BAD_LAYOUT:
#: an argument is not a C-contiguous array, the caller converts it and calls again)
OK, BAD_STATE, BAD_INPUT, ZERO_QUAT, SINGULAR_KL, NOT_PD, ZERO_LEG, BAD_SHAPE, SPIN = range(9)
BAD_LAYOUT = 9


def pack(
    base_points: ArrayLike,
    platform_points: ArrayLike,
    params: ModelParams,
    papers_legs: Any = None,
    leg_table: ArrayLike | None = None,
    com: ArrayLike | None = None,
    payload: Payload | None = None,
) -> NDArray[np.float64]:
    """The kernels' data vector of one model (layout: module docstring).

    Parameters
    ----------
    base_points, platform_points : (6, 3), m
    params : ModelParams
    papers_legs : PaperLegs or None
        Where given, its m_u, I_b, m_g, c_g fill the leg slots of ``prm`` (else those of
        ``params``).
    leg_table : (6, N_LEG) or None
        The two-body leg constants (:meth:`hexadyn.TwoBodyLegs.leg_table`); None for the
        papers' legs.
    com : (3,) or None
        The platform's COM in the platform frame, m (default the frame origin).
    payload : Payload or None
        A payload fixed to the platform: the M_P, COM and I_P slots then hold the combined
        rigid body (:func:`hexadyn.dynamics.payload.rigid_body`).

    Returns
    -------
    ndarray, shape (N_DATA,) or (N_DATA + 6 N_LEG,), C-contiguous float64
    """
    legs = params if papers_legs is None else papers_legs
    n = N_DATA if leg_table is None else N_DATA + 6 * N_LEG
    data = np.zeros(n)
    data[DATA_BASE:DATA_PLATFORM] = np.asarray(base_points, dtype=float).reshape(18)
    data[DATA_PLATFORM:DATA_PRM] = np.asarray(platform_points, dtype=float).reshape(18)
    prm = data[DATA_PRM:DATA_LEGS]
    for name in ("R_L", "R_theta", "La", "Ra", "Kt"):
        value = getattr(params, name)  # motor constants not given (force mode only): 0
        prm[PRM_SLOTS[name]] = 0.0 if value is None else value
    m, c, inertia = rigid_body(params.m_p, np.zeros(3) if com is None else com, params.I_P, payload)
    prm[M_P] = m
    prm[COM : COM + 3] = c
    prm[GRAVITY : GRAVITY + 3] = params.gravity
    if leg_table is None:
        for name in ("m_u", "I_b", "m_g", "c_g"):
            value = getattr(legs, name)
            if value is None:
                raise ParameterError(
                    f"model parameter(s) {missing_text(LEG_PARAMS)} missing: the papers' legs "
                    "need all four (or give two-body legs, a [two_body_legs] table)"
                )
            prm[PRM_SLOTS[name]] = value
    else:
        data[DATA_LEGS:] = np.asarray(leg_table, dtype=float).reshape(6 * N_LEG)
    prm[I_P : I_P + 9] = inertia.reshape(9)
    return data


@dataclass(frozen=True, eq=False)
class ModelParams:
    """The papers' model parameters (SI, [Y12] symbols; ranges: :mod:`hexadyn.parameters`).

    Attributes
    ----------
    m_p : float
        Platform mass, kg (> 0).
    I_P : (3, 3) ndarray
        Platform inertia about its COM in the platform frame, kg·m² (SPD). Three principal
        values are accepted and made diagonal.
    m_u : float
        Sliding mass per leg on the L̇ port, kg (≥ 0).
    I_b : float
        Isotropic transverse leg inertia on θ̇, kg·m² (≥ 0).
    m_g : float
        Gravitating leg mass, kg (≥ 0); its COM sits at c_g·L from the base joint.
    c_g : float
        COM fraction along the leg from the base joint, 0 ≤ c_g ≤ 1.
    R_L : float
        Viscous friction on L̇, N·s/m (≥ 0).
    R_theta : float
        Viscous friction on θ̇ (relative to the base), N·m·s/rad (≥ 0).
    m_u, I_b, m_g, c_g
        None where not given: they enter only the papers' legs (not two-body legs).
    La, Ra, Kt : float or None
        Armature inductance (H), resistance (Ω) and force / back-EMF constant (N/A = V·s/m),
        None where not given (force mode only: :meth:`BondGraphModel.rhs_force`),
        all > 0.
    g : float
        Magnitude of the gravitational acceleration, m/s² (≥ 0): |gravity|.
    gravity : (3,) ndarray
        The gravitational acceleration γ in the base frame, m/s² (default (0, 0, −g); a
        tilted or wall-mounted base: any direction). Given alone, g becomes |γ|; given with
        g, |γ| must equal g; :meth:`replace` with g alone keeps γ's direction.

    Examples
    --------
    >>> p = ModelParams.from_mapping({"m_p": 1.0, "I_P": [0.01, 0.01, 0.02], "m_u": 0.1,
    ...     "I_b": 0.005, "m_g": 0.1, "c_g": 0.5, "R_L": 0.0, "R_theta": 0.0, "La": 1e-3,
    ...     "Ra": 10.0, "Kt": 11.0, "g": 9.81})
    >>> p.I_P.shape
    (3, 3)
    >>> p.replace(m_u=0.0).m_u
    0.0
    """

    m_p: float
    I_P: NDArray[np.float64]
    m_u: float | None
    I_b: float | None
    m_g: float | None
    c_g: float | None
    R_L: float
    R_theta: float
    La: float | None
    Ra: float | None
    Kt: float | None
    g: float
    gravity: NDArray[np.float64] | None = None

    def __post_init__(self) -> None:
        if self.gravity is None:
            object.__setattr__(self, "gravity", (0.0, 0.0, -float(validated("g", self.g))))
        for name in PARAM_NAMES:
            object.__setattr__(self, name, validated(name, getattr(self, name)))
        n = float(np.linalg.norm(self.gravity))
        if abs(n - self.g) > 1e-9 * max(self.g, 1.0):
            raise ParameterError(
                f"model parameters g = {self.g:g} m/s^2 and |gravity| = {n:g} m/s^2 "
                f"(gravity = {self.gravity.tolist()}) disagree: give one of them"
            )

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any], **overrides: Any) -> ModelParams:
        """Parameters from a ``[model]`` table plus keyword overrides.

        Raises
        ------
        ParameterError
            An unknown key, a missing key (naming all missing), or a value out of range.
        """
        merged = dict(values)
        # an override of g or of gravity replaces both of the table's
        if "g" in overrides and "gravity" not in overrides:
            merged.pop("gravity", None)
        if "gravity" in overrides and "g" not in overrides:
            merged.pop("g", None)
        merged.update(overrides)
        check_unknown(merged)
        if "gravity" in merged and "g" not in merged:
            merged["g"] = float(np.linalg.norm(validated("gravity", merged["gravity"])))
        merged.setdefault("gravity", None)
        for k in OPTIONAL:
            merged.setdefault(k, None)
        missing = [k for k in PARAM_NAMES if k not in merged]
        if missing:
            raise ParameterError(
                f"model parameter(s) {missing_text(missing)} missing: give them in the "
                "[model] table of the platform's file/preset or as keyword arguments"
            )
        return cls(**{k: merged[k] for k in PARAM_NAMES})

    @property
    def has_motor(self) -> bool:
        """True where La, Ra and Kt are all given (voltage mode possible)."""
        return all(getattr(self, k) is not None for k in MOTOR_PARAMS)

    def require_motor(self, what: str) -> None:
        """Raise :class:`ParameterError` naming the missing motor constants (unit, typical
        value) where ``what`` (e.g. "rhs (voltage mode)") needs them."""
        missing = [k for k in MOTOR_PARAMS if getattr(self, k) is None]
        if missing:
            raise ParameterError(
                f"model parameter(s) {missing_text(missing)} missing: {what} drives the DC "
                "motors; give them in the [model] table, or use force mode (leg forces)"
            )

    def replace(self, **changes: Any) -> ModelParams:
        """A changed, re-validated copy."""
        check_unknown(changes)
        changes = dict(changes)
        if "g" in changes and "gravity" not in changes:  # keep the direction of γ
            g = validated("g", changes["g"])
            n = float(np.linalg.norm(self.gravity))
            unit = self.gravity / n if n > 0.0 else np.array([0.0, 0.0, -1.0])
            changes["gravity"] = g * unit
        elif "gravity" in changes and "g" not in changes:
            changes["g"] = float(np.linalg.norm(validated("gravity", changes["gravity"])))
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict[str, Any]:
        """The parameters as a plain dict (I_P as a (3, 3) array copy)."""
        return {
            k: (np.array(getattr(self, k)) if k in ("I_P", "gravity") else getattr(self, k))
            for k in PARAM_NAMES
        }

    def __repr__(self) -> str:
        body = ", ".join(
            f"{k}={getattr(self, k).tolist() if k in ('I_P', 'gravity') else getattr(self, k)!r}"
            for k in PARAM_NAMES
        )
        return f"ModelParams({body})"
