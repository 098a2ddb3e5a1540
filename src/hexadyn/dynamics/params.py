"""Physical parameters of the papers' dynamic model, frozen and validated (spec §3.5–§3.6).

The parameters live apart from the state (style.md "parameters apart from state"). A
:class:`ModelParams` is built from the ``[model]`` table of a preset or geometry file
(:data:`hexadyn.geometry.files.MODEL_KEYS`) and checked against the valid ranges of errata.md
("The papers' dynamic model"):

* m_p, La, Ra, Kt > 0;
* I_P symmetric positive definite;
* m_u, I_b, m_g, R_L, R_theta ≥ 0 (zero masses are legal: the massless-leg limit);
* 0 ≤ c_g ≤ 1; g ≥ 0.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.errors import ParameterError

#: the field names of :class:`ModelParams`, in the order of spec §3.6
PARAM_NAMES: tuple[str, ...] = (
    "m_p",
    "I_P",
    "m_u",
    "I_b",
    "m_g",
    "c_g",
    "R_L",
    "R_theta",
    "La",
    "Ra",
    "Kt",
    "g",
)

_UNITS = {
    "m_p": "kg",
    "I_P": "kg m^2",
    "m_u": "kg",
    "I_b": "kg m^2",
    "m_g": "kg",
    "c_g": "",
    "R_L": "N s/m",
    "R_theta": "N m s/rad",
    "La": "H",
    "Ra": "ohm",
    "Kt": "N/A",
    "g": "m/s^2",
}

_POSITIVE = ("m_p", "La", "Ra", "Kt")
_NONNEGATIVE = ("m_u", "I_b", "m_g", "R_L", "R_theta", "g")


def _scalar(name: str, value: Any) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"model parameter {name} = {value!r} is not a number") from exc
    if not np.isfinite(v):
        raise ParameterError(f"model parameter {name} = {v} is not finite")
    return v


def _inertia(value: Any) -> NDArray[np.float64]:
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"model parameter I_P = {value!r} is not numeric") from exc
    if a.shape == (3,):
        a = np.diag(a)
    if a.shape != (3, 3):
        raise ParameterError(
            f"model parameter I_P must be 3 principal values or a 3×3 matrix (kg m^2), "
            f"got shape {a.shape}"
        )
    if not np.all(np.isfinite(a)):
        raise ParameterError(f"model parameter I_P = {a.tolist()} is not finite")
    asym = float(np.abs(a - a.T).max())
    if asym > 1e-12 * max(1.0, float(np.abs(a).max())):
        raise ParameterError(
            f"model parameter I_P = {a.tolist()} is not symmetric (|I − Iᵀ| = {asym:.3g})"
        )
    a = 0.5 * (a + a.T)
    lam_min = float(np.linalg.eigvalsh(a)[0])
    if lam_min <= 0.0:
        raise ParameterError(
            f"model parameter I_P = {a.tolist()} kg m^2 is not positive definite "
            f"(smallest eigenvalue {lam_min:.6g} <= 0)"
        )
    a.setflags(write=False)
    return a


def _validated(name: str, value: Any) -> Any:
    """One parameter checked against its range (errata "Zero masses are legal"): a float, or
    I_P as a read-only symmetric positive definite (3, 3) array; else ParameterError."""
    if name == "I_P":
        return _inertia(value)
    v = _scalar(name, value)
    unit = _UNITS[name]
    if name in _POSITIVE and not v > 0.0:
        raise ParameterError(f"model parameter {name} = {v:g} {unit} must be > 0")
    if name in _NONNEGATIVE and not v >= 0.0:
        raise ParameterError(f"model parameter {name} = {v:g} {unit} must be >= 0")
    if name == "c_g" and not 0.0 <= v <= 1.0:
        raise ParameterError(f"model parameter c_g = {v:g} must lie in [0, 1]")
    return v


def check_values(values: Mapping[str, Any]) -> None:
    """Range-check the parameters present in a (possibly partial) ``[model]`` table.

    Parameters
    ----------
    values : mapping of name -> value (SI, spec §3.6 symbols)
        Any subset of :data:`PARAM_NAMES`; missing names are not an error here (they are
        when a model is built, :meth:`ModelParams.from_mapping`).

    Raises
    ------
    ParameterError
        An unknown name, or a value out of its range (m_p, La, Ra, Kt > 0; m_u, I_b, m_g,
        R_L, R_theta, g ≥ 0; 0 ≤ c_g ≤ 1; I_P symmetric positive definite).
    """
    unknown = sorted(set(values) - set(PARAM_NAMES))
    if unknown:
        raise ParameterError(
            f"unknown model parameter(s) {unknown}; valid names: {list(PARAM_NAMES)}"
        )
    for name, value in values.items():
        _validated(name, value)


@dataclass(frozen=True, eq=False)
class ModelParams:
    """The papers' model parameters (SI), spec §3.6 symbols.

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
    La, Ra, Kt : float
        Armature inductance (H), resistance (Ω) and force / back-EMF constant (N/A = V·s/m),
        all > 0.
    g : float
        Gravitational acceleration, m/s² (≥ 0), acting along −e_z of the base frame.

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
    m_u: float
    I_b: float
    m_g: float
    c_g: float
    R_L: float
    R_theta: float
    La: float
    Ra: float
    Kt: float
    g: float

    def __post_init__(self) -> None:
        for name in PARAM_NAMES:
            object.__setattr__(self, name, _validated(name, getattr(self, name)))

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any], **overrides: Any) -> ModelParams:
        """Parameters from a ``[model]`` table plus keyword overrides.

        Raises
        ------
        ParameterError
            An unknown key, a missing key (naming all missing), or a value out of range.
        """
        merged = dict(values)
        merged.update(overrides)
        unknown = sorted(set(merged) - set(PARAM_NAMES))
        if unknown:
            raise ParameterError(
                f"unknown model parameter(s) {unknown}; valid names: {list(PARAM_NAMES)}"
            )
        missing = [k for k in PARAM_NAMES if k not in merged]
        if missing:
            raise ParameterError(
                f"model parameter(s) {missing} missing: give them in the [model] table of the "
                "platform's file/preset or as keyword arguments"
            )
        return cls(**{k: merged[k] for k in PARAM_NAMES})

    def replace(self, **changes: Any) -> ModelParams:
        """A changed, re-validated copy."""
        unknown = sorted(set(changes) - set(PARAM_NAMES))
        if unknown:
            raise ParameterError(
                f"unknown model parameter(s) {unknown}; valid names: {list(PARAM_NAMES)}"
            )
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict[str, Any]:
        """The parameters as a plain dict (I_P as a (3, 3) array copy)."""
        return {
            k: (np.array(getattr(self, k)) if k == "I_P" else getattr(self, k)) for k in PARAM_NAMES
        }

    def __repr__(self) -> str:
        body = ", ".join(
            f"{k}={self.I_P.tolist() if k == 'I_P' else getattr(self, k)!r}" for k in PARAM_NAMES
        )
        return f"ModelParams({body})"
