"""Names, units and valid ranges of every dynamic parameter: the one dependency-free home.

Two tables of a geometry file or preset carry dynamic parameters (docs/model.md, the
``[model]`` keys; docs/two-body-leg.md, the ``[two_body_legs]`` keys). Both the objects that
use them (:class:`hexadyn.dynamics.params.ModelParams`, :class:`hexadyn.TwoBodyLegs`) and the
TOML reader (:mod:`hexadyn.geometry.files`, which must not import the dynamics) read the
names and ranges from here.

``[model]`` (SI; [Y12] §2 symbols):

* m_p, La, Ra, Kt > 0;
* I_P symmetric positive definite (3 principal values or a 3 × 3 matrix);
* m_u, I_b, m_g, R_L, R_theta, g ≥ 0 (zero masses are legal: the massless-leg limit);
* 0 ≤ c_g ≤ 1.

``[two_body_legs]``: masses and inertias ≥ 0, COM distances any real value (a COM may lie
beyond its joint), body lengths > 0; each a scalar or six values (one per leg).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.errors import ParameterError

# ---------------------------------------------------------------------- [model]
#: the ``[model]`` parameter names, in the order of the :class:`ModelParams` fields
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

#: the SI unit of each ``[model]`` parameter ("" for the dimensionless c_g)
PARAM_UNITS: dict[str, str] = {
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

#: ``[model]`` parameters that must be > 0, and those that must be ≥ 0
POSITIVE: tuple[str, ...] = ("m_p", "La", "Ra", "Kt")
NONNEGATIVE: tuple[str, ...] = ("m_u", "I_b", "m_g", "R_L", "R_theta", "g")
#: the closed interval of the COM fraction c_g
UNIT_INTERVAL: tuple[str, ...] = ("c_g",)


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


def validated(name: str, value: Any) -> Any:
    """One ``[model]`` parameter checked against its range: a float, or I_P as a read-only
    symmetric positive definite (3, 3) array, kg m².

    Raises
    ------
    ParameterError
        A non-numeric or non-finite value, or one out of its range (module docstring).
    """
    if name == "I_P":
        return _inertia(value)
    v = _scalar(name, value)
    unit = PARAM_UNITS[name]
    if name in POSITIVE and not v > 0.0:
        raise ParameterError(f"model parameter {name} = {v:g} {unit} must be > 0")
    if name in NONNEGATIVE and not v >= 0.0:
        raise ParameterError(f"model parameter {name} = {v:g} {unit} must be >= 0")
    if name in UNIT_INTERVAL and not 0.0 <= v <= 1.0:
        raise ParameterError(f"model parameter {name} = {v:g} must lie in [0, 1]")
    return v


def check_unknown(values: Mapping[str, Any]) -> None:
    """Raise :class:`ParameterError` naming the keys of ``values`` that are not
    :data:`PARAM_NAMES`."""
    unknown = sorted(set(values) - set(PARAM_NAMES))
    if unknown:
        raise ParameterError(
            f"unknown model parameter(s) {unknown}; valid names: {list(PARAM_NAMES)}"
        )


def check_values(values: Mapping[str, Any]) -> None:
    """Range-check the parameters present in a (possibly partial) ``[model]`` table.

    Parameters
    ----------
    values : mapping of name -> value (SI, [Y12] symbols)
        Any subset of :data:`PARAM_NAMES`; missing names are not an error here (they are
        when a model is built, :meth:`hexadyn.ModelParams.from_mapping`).

    Raises
    ------
    ParameterError
        An unknown name, or a value out of its range (m_p, La, Ra, Kt > 0; m_u, I_b, m_g,
        R_L, R_theta, g ≥ 0; 0 ≤ c_g ≤ 1; I_P symmetric positive definite).

    Examples
    --------
    >>> check_values({"m_p": 1.4, "c_g": 0.5})
    >>> check_values({"c_g": 2.0})
    Traceback (most recent call last):
    ...
    hexadyn.errors.ParameterError: model parameter c_g = 2 must lie in [0, 1]
    """
    check_unknown(values)
    for name, value in values.items():
        validated(name, value)


# ---------------------------------------------------------------------- [two_body_legs]
#: the keyword names of :class:`hexadyn.TwoBodyLegs` that take a scalar or six values (SI):
#: masses (kg), COM distances (m) and inertias (kg m²) of the cylinder and the piston
PARAMETER_NAMES: tuple[str, ...] = (
    "cyl_mass",
    "cyl_com",
    "cyl_inertia_perp",
    "cyl_inertia_axial",
    "pis_mass",
    "pis_com",
    "pis_inertia_perp",
    "pis_inertia_axial",
)

#: optional body lengths (m; drawing and MJCF only), scalar or six values
LENGTH_NAMES: tuple[str, ...] = ("cyl_length", "pis_length")

#: the SI unit of each two-body leg parameter
TWO_BODY_UNITS: dict[str, str] = {
    "cyl_mass": "kg",
    "pis_mass": "kg",
    "cyl_com": "m",
    "pis_com": "m",
    "cyl_length": "m",
    "pis_length": "m",
    "cyl_inertia_perp": "kg m^2",
    "cyl_inertia_axial": "kg m^2",
    "pis_inertia_perp": "kg m^2",
    "pis_inertia_axial": "kg m^2",
}

#: two-body leg parameters that must be ≥ 0 (the COM distances are free, lengths > 0)
TWO_BODY_NONNEGATIVE: tuple[str, ...] = tuple(
    k for k in PARAMETER_NAMES if k not in ("cyl_com", "pis_com")
)

#: every [two_body_legs] key -> its TOML kind (see hexadyn.geometry.files.EXTRA_SECTIONS)
TOML_KINDS: dict[str, str] = {
    **{k: "scalar6" for k in (*PARAMETER_NAMES, *LENGTH_NAMES)},
    "spin": "bool",
    "ujoint_axis": "points6",
}
