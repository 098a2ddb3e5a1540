"""Names, units and valid ranges of every dynamic parameter: the one dependency-free home.

Two tables of a geometry file or preset carry dynamic parameters (docs/model.md, the
``[model]`` keys; docs/two-body-leg.md, the ``[two_body_legs]`` keys). Both the objects that
use them (:class:`hexadyn.dynamics.params.ModelParams`, :class:`hexadyn.TwoBodyLegs`) and the
TOML reader (:mod:`hexadyn.geometry.files`, which must not import the dynamics) read the
names and ranges from here.

``[model]`` (SI; [Y12] §2 symbols) — the sign each parameter needs, and its physical range
(:data:`PARAM_RANGES`, closed intervals):

* m_p > 0, in [1e-6, 1e5] kg;
* I_P symmetric positive definite (3 principal values or a 3 × 3 matrix), its principal
  moments in [1e-12, 1e6] kg m²;
* m_u, m_g ≥ 0, in [0, 1e5] kg; I_b ≥ 0, in [0, 1e6] kg m² (zero masses are legal: the
  massless-leg limit);
* R_L in [0, 1e7] N s/m; R_theta in [0, 1e5] N m s/rad;
* La in [1e-7, 10] H; Ra in [1e-4, 1e4] Ω; Kt in [1e-4, 1e5] N/A;
* g in [0, 100] m/s² (0: no gravity, e.g. in orbit); 0 ≤ c_g ≤ 1;
* gravity: a vector γ (m/s², base frame), |γ| in [0, 100] m/s²; g is its magnitude
  (a scalar g alone means γ = (0, 0, −g));
* I_P (and a payload's inertia) realisable: principal moments obeying the triangle
  inequality λ_i ≤ λ_j + λ_k (:func:`check_realisable`).

``[two_body_legs]`` (:data:`TWO_BODY_RANGES`): masses in [0, 1e5] kg, inertias in [0, 1e6]
kg m², COM distances in [−100, 100] m (a COM may lie beyond its joint), body lengths > 0, in
[1e-6, 100] m; each a scalar or six values (one per leg).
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
    "gravity",
)

#: parameters that enter only some models and modes, None where not given: the papers'
#: legs' m_u, I_b, m_g, c_g (not with two-body legs) and the motor's La, Ra, Kt (not in
#: force mode); the others enter every model
LEG_PARAMS: tuple[str, ...] = ("m_u", "I_b", "m_g", "c_g")
MOTOR_PARAMS: tuple[str, ...] = ("La", "Ra", "Kt")
OPTIONAL: tuple[str, ...] = (*LEG_PARAMS, *MOTOR_PARAMS)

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
    "gravity": "m/s^2",
}

#: a typical value or range of each ``[model]`` parameter, for the messages that name a
#: missing one (small lab rigs to motion simulators)
PARAM_TYPICAL: dict[str, str] = {
    "m_p": "0.5 ... 2000 kg (a lab rig ~1 kg, a flight simulator ~1500 kg)",
    "I_P": "m_p r^2 / 4 ... m_p r^2 / 2 kg m^2 for a disc of radius r",
    "m_u": "0.05 ... 50 kg (the moving rod / motor shaft of one leg)",
    "I_b": "m_leg L^2 / 12 ... m_leg L^2 / 3 kg m^2",
    "m_g": "0.1 ... 100 kg (the mass of one leg)",
    "c_g": "0.3 ... 0.7 (0.5: a uniform leg)",
    "R_L": "0 ... 1e3 N s/m",
    "R_theta": "0 ... 1 N m s/rad",
    "La": "1e-4 ... 1e-2 H",
    "Ra": "0.1 ... 20 ohm",
    "Kt": "1 ... 1e4 N/A (motor torque constant times the screw and gear ratio)",
    "g": "9.81 m/s^2; or the vector gravity = [gx, gy, gz]",
    "gravity": "[0, 0, -9.81] m/s^2",
}

#: ``[model]`` parameters that must be > 0, and those that must be ≥ 0
POSITIVE: tuple[str, ...] = ("m_p", "La", "Ra", "Kt")
NONNEGATIVE: tuple[str, ...] = ("m_u", "I_b", "m_g", "R_L", "R_theta", "g")
#: the closed interval of the COM fraction c_g
UNIT_INTERVAL: tuple[str, ...] = ("c_g",)

# Physical ranges. They exist to reject garbage (a 1e300 kg platform, a 1e-300 H armature
# gives 300-digit eigenvalues and no error), not to judge a design, so each one is wide
# enough for every real Stewart platform, from micro-positioners with a platform of a few
# grams and voice-coil legs to 15-tonne flight and ship-motion simulators, with one to three
# decades of margin either side:
# * masses: a 1 mg platform is below any micro-positioner, 1e5 kg (100 t) above the
#   heaviest motion systems (15 t flight simulators, 50 t heavy-duty hexapods); a leg mass
#   may be 0 (the massless-leg limit) but never above the largest platform;
# * inertias: 1e5 kg at a 3 m radius is ~1e6 kg m^2; a gram-scale platform a few mm across
#   is ~1e-8 kg m^2 (the 1e-12 floor: 1 mg at 1 mm);
# * viscous friction: critical damping 2 sqrt(k m) of a 15 t hydraulic leg (k ~ 1e8 N/m)
#   is ~2e6 N s/m, so R_L <= 1e7 N s/m; R_theta <= 1e5 N m s/rad likewise for the joints;
# * armature: La from 0.1 uH (small voice coils) to 10 H (large wound motors, typically
#   1e-3 ... 0.1 H); Ra from 0.1 mOhm (big servo motors ~10 mOhm) to 10 kOhm; the force
#   constant Kt (motor torque constant x screw and gear ratio) from 1e-4 N/A (micro voice
#   coils ~1 N/A) to 1e5 N/A (geared ball-screw legs ~1e4 N/A);
# * g from 0 (no gravity, in orbit) to 100 m/s^2 (ten Earth gravities; the Moon's 1.62 and
#   Jupiter's 24.8 are inside).
#: ``[model]`` scalar -> its physical range (low, high), closed, SI units of
#: :data:`PARAM_UNITS`; for I_P the range of its principal moments
PARAM_RANGES: dict[str, tuple[float, float]] = {
    "m_p": (1e-6, 1e5),
    "I_P": (1e-12, 1e6),
    "m_u": (0.0, 1e5),
    "I_b": (0.0, 1e6),
    "m_g": (0.0, 1e5),
    "c_g": (0.0, 1.0),
    "R_L": (0.0, 1e7),
    "R_theta": (0.0, 1e5),
    "La": (1e-7, 10.0),
    "Ra": (1e-4, 1e4),
    "Kt": (1e-4, 1e5),
    "g": (0.0, 100.0),
    "gravity": (0.0, 100.0),
}


def missing_text(names: Any) -> str:
    """The missing parameters named with their units and typical values, e.g.
    ``Kt (N/A; typical 1 ... 1e4 N/A ...)``, joined by "; "."""
    parts = []
    for k in names:
        unit = PARAM_UNITS[k] or "dimensionless"
        parts.append(f"{k} ({unit}; typical {PARAM_TYPICAL[k]})")
    return "; ".join(parts)


def range_text(lo: float, hi: float, unit: str) -> str:
    """A range as the error messages print it, e.g. ``[0.0001, 100000] N/A``."""
    return f"[{lo:g}, {hi:g}]" + (f" {unit}" if unit else "")


def _outside(kind: str, name: str, value: str, lo: float, hi: float, unit: str) -> str:
    u = f" {unit}" if unit else ""
    return f"{kind} {name} = {value}{u} is outside its physical range {range_text(lo, hi, unit)}"


def _scalar(name: str, value: Any) -> float:
    try:
        v = float(value)
    except OverflowError as exc:
        raise ParameterError(
            f"model parameter {name} = {str(value)[:12]}… ({len(str(value))} digits) is too "
            "large for a float"
        ) from exc
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"model parameter {name} = {value!r} is not a number") from exc
    if not np.isfinite(v):
        raise ParameterError(f"model parameter {name} = {v} is not finite")
    return v


def _inertia(value: Any) -> NDArray[np.float64]:
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError, OverflowError) as exc:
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
    lam = np.linalg.eigvalsh(a)
    lam_min = float(lam[0])
    if lam_min <= 0.0:
        raise ParameterError(
            f"model parameter I_P = {a.tolist()} kg m^2 is not positive definite "
            f"(smallest eigenvalue {lam_min:.6g} <= 0)"
        )
    lo, hi = PARAM_RANGES["I_P"]
    if not (lam[0] >= lo and lam[-1] <= hi):
        bad = float(lam[0] if lam[0] < lo else lam[-1])
        raise ParameterError(
            _outside("model parameter", "I_P principal moment", f"{bad:g}", lo, hi, "kg m^2")
            + f" (I_P = {a.tolist()})"
        )
    return check_realisable("model parameter I_P", a)


def check_realisable(name: str, inertia: Any, *, semidefinite: bool = False) -> NDArray:
    """A symmetric (3, 3) inertia checked for realisability: positive definite (positive
    semi-definite with ``semidefinite``, e.g. a point mass) and principal moments obeying
    the triangle inequality λ_i ≤ λ_j + λ_k (to 1e-9 λ_max): every rigid body's do. Returns
    a read-only symmetrised copy.

    Raises
    ------
    ParameterError
        Naming the inertia, its principal moments and the limit broken.
    """
    a = np.array(inertia, dtype=float)
    asym = float(np.abs(a - a.T).max())
    if asym > 1e-12 * max(1.0, float(np.abs(a).max())):
        raise ParameterError(f"{name} = {a.tolist()} is not symmetric (|I − Iᵀ| = {asym:.3g})")
    a = 0.5 * (a + a.T)
    lam = np.linalg.eigvalsh(a)
    tol = 1e-9 * max(float(abs(lam[-1])), 1e-300)
    if (lam[0] < -tol) if semidefinite else (lam[0] <= 0.0):
        kind = "positive semi-definite" if semidefinite else "positive definite"
        raise ParameterError(
            f"{name} = {a.tolist()} kg m^2 is not {kind} (smallest eigenvalue {lam[0]:.6g})"
        )
    if lam[2] > lam[0] + lam[1] + tol:
        raise ParameterError(
            f"{name} principal moments {np.round(lam, 12).tolist()} kg m^2 are not realisable: "
            f"the largest {lam[2]:.6g} exceeds the sum of the other two {lam[0] + lam[1]:.6g} "
            "(triangle inequality of a rigid body)"
        )
    a.setflags(write=False)
    return a


def _gravity(value: Any) -> NDArray[np.float64]:
    try:
        a = np.array(value, dtype=float).reshape(-1)
    except (TypeError, ValueError, OverflowError) as exc:
        raise ParameterError(f"model parameter gravity = {value!r} is not numeric") from exc
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ParameterError(
            f"model parameter gravity must be three finite numbers [gx, gy, gz] (m/s^2), "
            f"got {np.asarray(value).tolist()}"
        )
    lo, hi = PARAM_RANGES["gravity"]
    n = float(np.linalg.norm(a))
    if n > hi:
        raise ParameterError(
            f"model parameter gravity = {a.tolist()} m/s^2: "
            + _outside("its magnitude", "|gravity|", f"{n:g}", lo, hi, "m/s^2")
        )
    a.setflags(write=False)
    return a


def validated(name: str, value: Any) -> Any:
    """One ``[model]`` parameter checked against its range: a float, or I_P as a read-only
    symmetric positive definite (3, 3) array, kg m².

    Raises
    ------
    ParameterError
        A non-numeric or non-finite value, one of the wrong sign, or one outside its
        physical range (:data:`PARAM_RANGES`).
    """
    if value is None and name in OPTIONAL:
        return None
    if name == "I_P":
        return _inertia(value)
    if name == "gravity":
        return _gravity(value)
    v = _scalar(name, value)
    unit = PARAM_UNITS[name]
    lo, hi = PARAM_RANGES[name]
    within = f" (physical range {range_text(lo, hi, unit)})"
    if name in POSITIVE and not v > 0.0:
        raise ParameterError(f"model parameter {name} = {v:g} {unit} must be > 0" + within)
    if name in NONNEGATIVE and not v >= 0.0:
        raise ParameterError(f"model parameter {name} = {v:g} {unit} must be >= 0" + within)
    if name in UNIT_INTERVAL and not 0.0 <= v <= 1.0:
        raise ParameterError(f"model parameter {name} = {v:g} must lie in [0, 1]")
    if not lo <= v <= hi:
        raise ParameterError(_outside("model parameter", name, f"{v:g}", lo, hi, unit))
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
        An unknown name, or a value of the wrong sign (m_p, La, Ra, Kt > 0; m_u, I_b, m_g,
        R_L, R_theta, g ≥ 0; 0 ≤ c_g ≤ 1; I_P symmetric positive definite) or outside its
        physical range (:data:`PARAM_RANGES`).

    Examples
    --------
    >>> check_values({"m_p": 1.4, "c_g": 0.5})
    >>> check_values({"c_g": 2.0})
    Traceback (most recent call last):
    ...
    hexadyn.errors.ParameterError: model parameter c_g = 2 must lie in [0, 1]
    >>> try:
    ...     check_values({"Kt": 1e300})
    ... except ParameterError as exc:
    ...     print(exc)
    model parameter Kt = 1e+300 N/A is outside its physical range [0.0001, 100000] N/A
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

#: two-body leg parameter -> its physical range (low, high), closed, SI units of
#: :data:`TWO_BODY_UNITS`: the masses and inertias as for ``[model]`` (:data:`PARAM_RANGES`:
#: a leg body is never heavier than the heaviest platform), the COM distances within 100 m
#: of their joint either way and the body lengths from 1 um to 100 m (the legs of the
#: largest motion simulators are a few metres long)
TWO_BODY_RANGES: dict[str, tuple[float, float]] = {
    "cyl_mass": (0.0, 1e5),
    "pis_mass": (0.0, 1e5),
    "cyl_com": (-100.0, 100.0),
    "pis_com": (-100.0, 100.0),
    "cyl_length": (1e-6, 100.0),
    "pis_length": (1e-6, 100.0),
    "cyl_inertia_perp": (0.0, 1e6),
    "cyl_inertia_axial": (0.0, 1e6),
    "pis_inertia_perp": (0.0, 1e6),
    "pis_inertia_axial": (0.0, 1e6),
}


def check_two_body_range(name: str, values: NDArray[np.float64]) -> None:
    """Raise :class:`ParameterError` naming the first leg whose ``name`` value (a finite (6,)
    array, SI) lies outside :data:`TWO_BODY_RANGES`."""
    lo, hi = TWO_BODY_RANGES[name]
    bad = (values < lo) | (values > hi)
    if np.any(bad):
        k = int(np.flatnonzero(bad)[0])
        raise ParameterError(
            _outside(
                "leg parameter",
                f"{name}[{k}] (leg {k + 1})",
                f"{values[k]:g}",
                lo,
                hi,
                TWO_BODY_UNITS[name],
            )
        )


#: every [two_body_legs] key -> its TOML kind (see hexadyn.geometry.files.EXTRA_SECTIONS)
TOML_KINDS: dict[str, str] = {
    **{k: "scalar6" for k in (*PARAMETER_NAMES, *LENGTH_NAMES)},
    "spin": "bool",
    "ujoint_axis": "points6",
}
