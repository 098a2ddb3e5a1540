"""The ``[actuator]`` table of a geometry file or preset (docs/actuators.md)::

[actuator]
type = "ballscrew"            # "linear-dc" | "ballscrew" | "hydraulic" | "force"
lead = 0.005                  # the type's parameters, SI (below)
rotor_inertia = 1.0e-6
...
[actuator.compliance]         # optional: a SeriesCompliance behind the actuator
k = 2.0e5
c = 20.0
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from hexadyn.actuators.library import (
    Actuator,
    BallScrew,
    Hydraulic,
    IdealForce,
    LinearDCMotor,
    SeriesCompliance,
    Valve,
)
from hexadyn.errors import ParameterError

#: the keys of each type (the valve's flow gain is ``valve_flow_gain``)
TYPE_KEYS: dict[str, tuple[str, ...]] = {
    "linear-dc": ("La", "Ra", "Kt"),
    "ballscrew": (
        "lead",
        "rotor_inertia",
        "Km",
        "Ra",
        "La",
        "gear_ratio",
        "efficiency",
        "viscous",
    ),  # fmt: skip
    "hydraulic": (
        "piston_area_a",
        "piston_area_b",
        "chamber_volumes",
        "bulk_modulus",
        "supply_pressure",
        "return_pressure",
        "valve_flow_gain",
    ),  # fmt: skip
    "force": (),
}
_OPTIONAL = {"gear_ratio", "efficiency", "viscous"}
#: the design analyses' limits that share the table (hexadyn.geometry.rig_tables)
LIMIT_KEYS = ("force_max", "speed_max", "current_max", "voltage_max", "power_max")
#: the kinds the geometry reader checks (hexadyn.geometry.files.EXTRA_SECTIONS)
TOML_KINDS: dict[str, str] = {
    "type": "str",
    "compliance": "table",
    **{k: ("2" if k == "chamber_volumes" else "scalar") for v in TYPE_KEYS.values() for k in v},
}


def from_table(table: Mapping[str, Any]) -> Actuator:
    """The actuator of an ``[actuator]`` table (module docstring).

    Raises
    ------
    ParameterError
        An unknown type, a key the type does not take, a missing key, a bad value.
    """
    kind = table.get("type")
    if kind not in TYPE_KEYS:
        raise ParameterError(f"[actuator] type = {kind!r}; known: {', '.join(TYPE_KEYS)}")
    keys = TYPE_KEYS[kind]
    skip = ("type", "compliance", *LIMIT_KEYS)
    given = {k: v for k, v in table.items() if k not in skip}
    extra = sorted(set(given) - set(keys))
    if extra:
        raise ParameterError(f"[actuator] type {kind!r} takes no key(s) {extra}")
    missing = [k for k in keys if k not in given and k not in _OPTIONAL]
    if missing:
        raise ParameterError(f"[actuator] type {kind!r} is missing key(s) {missing}")
    if kind == "linear-dc":
        act: Actuator = LinearDCMotor(**given)
    elif kind == "ballscrew":
        act = BallScrew(**given)
    elif kind == "hydraulic":
        gain = given.pop("valve_flow_gain")
        given["chamber_volumes"] = tuple(given["chamber_volumes"])
        act = Hydraulic(**given, valve=Valve(gain))
    else:
        act = IdealForce()
    comp = table.get("compliance")
    if comp is not None:
        bad = sorted(set(comp) - {"k", "c"})
        if bad or "k" not in comp:
            raise ParameterError(
                f"[actuator.compliance] takes k (required) and c, got {sorted(comp)}"
            )
        act = SeriesCompliance(comp["k"], comp.get("c", 0.0), act)
    return act
