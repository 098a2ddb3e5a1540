"""Leg actuators as bond-graph sub-models attached at a leg's 1-junction 1(L̇_i)
(docs/actuators.md).

Each actuator is plain data: its parameters (SI, validated) and its sub-graph, written as
element and bond specifications (:class:`Part`) that :mod:`hexadyn.bondgraph.stewart` adds
to the mechanism graph; :func:`hexadyn.bondgraph.derive` turns the whole graph into state
equations, so the state layout follows from the sub-models.

* :class:`LinearDCMotor` — the papers' linear motor (Se: V, I: La, R: Ra, GY: Kt);
* :class:`BallScrew` — a rotary DC motor, gearbox and screw (GY: Km, I: J, R: viscous,
  TF: 2π·ratio/lead);
* :class:`Hydraulic` — a double-acting cylinder with a servo valve (MSf: orifice flows,
  C: oil compliance of each chamber, TF: the piston areas);
* :class:`SeriesCompliance` — a spring–damper between any of them and the leg;
* :class:`IdealForce` — a force source (the model's force mode).
"""

from hexadyn.actuators.library import (
    Actuator,
    BallScrew,
    Hydraulic,
    IdealForce,
    LinearDCMotor,
    Part,
    SeriesCompliance,
    Valve,
)
from hexadyn.actuators.tables import from_table

__all__ = [
    "Actuator",
    "BallScrew",
    "Hydraulic",
    "IdealForce",
    "LinearDCMotor",
    "Part",
    "SeriesCompliance",
    "Valve",
    "from_table",
]
