"""The actuator sub-models (docs/actuators.md): parameters and bond-graph parts.

Every actuator of leg i attaches at a **port**, a 1-junction whose flow is the actuator's
output velocity (1(L̇_i), or 1(ẋ_a,i) behind a :class:`SeriesCompliance`); power flows from
the actuator into the port. :meth:`Actuator.parts` returns the sub-graph as
:class:`Part` (elements) and bond tuples ``(tail, head, effort, flow)``; the element laws
(``law``, ``value``) are those :func:`hexadyn.bondgraph.derive` evaluates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from hexadyn.errors import ParameterError

Bond = tuple[str, str, str, str]


@dataclass(frozen=True)
class Part:
    """One element of an actuator sub-graph (kind as in :mod:`hexadyn.bondgraph.graph`)."""

    kind: str
    name: str
    label: str
    law: str = ""
    value: Any = None
    dim: int | None = 1
    states: tuple[str, ...] = ()
    input: int | None = None
    input_name: str = ""
    flow_in: str = ""
    flow_out: str = ""
    extra: dict[str, Any] = field(default_factory=dict)


def _positive(name: str, v: float, *, zero: bool = False) -> float:
    v = float(v)
    if not math.isfinite(v) or v < 0.0 or (v == 0.0 and not zero):
        raise ParameterError(f"actuator parameter {name} = {v} must be finite and > 0")
    return v


class Actuator:
    """Base of the actuator sub-models."""

    #: the kind name of the TOML ``[actuator] type``
    kind = ""
    #: True where the port needs a moving mass of its own behind a compliance
    massless = True

    def parts(self, i: int, port: str) -> tuple[list[Part], list[Bond]]:
        """Elements and bonds of leg i's actuator (1-based) attached at junction ``port``."""
        raise NotImplementedError

    def flow_states(self, i: int) -> tuple[str, ...]:
        """Names of leg i's velocity-like states (flows of independent storages)."""
        return ()

    def effort_states(self, i: int) -> tuple[str, ...]:
        """Names of leg i's effort-like states (C elements: spring force, pressures)."""
        return ()

    def inputs(self, i: int) -> tuple[str, ...]:
        return ()

    def state_names(self, legs=range(1, 7)) -> tuple[str, ...]:
        """The actuators' part of the model state: every leg's flow states, then every
        leg's effort states (the order :func:`hexadyn.bondgraph.derive` gives them)."""
        flows = tuple(n for i in legs for n in self.flow_states(i))
        return flows + tuple(n for i in legs for n in self.effort_states(i))


@dataclass(frozen=True)
class IdealForce(Actuator):
    """A force source F_i (N) on the leg: the model's force mode."""

    kind = "force"

    def parts(self, i, port):
        return [Part("Se", f"F_{i}", f"Se: F_{i}", "input", input=i - 1, input_name=f"F_{i}")], [
            (f"F_{i}", port, f"F_{i}", f"L̇_{i}")
        ]

    def inputs(self, i):
        return (f"F_{i}",)


@dataclass(frozen=True)
class LinearDCMotor(Actuator):
    """The papers' linear DC motor ([Y12] Fig. 8): La di/dt = V − Ra i − Kt L̇, F = Kt i.

    Parameters
    ----------
    La : float  armature inductance, H (> 0)
    Ra : float  armature resistance, Ω (> 0)
    Kt : float  force / back-EMF constant, N/A = V·s/m (> 0)
    """

    La: float
    Ra: float
    Kt: float
    kind = "linear-dc"

    def __post_init__(self):
        for n in ("La", "Ra", "Kt"):
            object.__setattr__(self, n, _positive(n, getattr(self, n)))

    def parts(self, i, port):
        return _armature(i, self.La, self.Ra) + [
            Part("GY", f"GY_{i}", f"GY: Kt = {self.Kt:.4g} N/A", "const", self.Kt, dim=None)
        ], _armature_bonds(i) + [
            (f"1_i_{i}", f"GY_{i}", f"Kt L̇_{i}", f"i_{i}"),
            (f"GY_{i}", port, f"Kt i_{i}", f"L̇_{i}"),
        ]

    def flow_states(self, i):
        return (f"i_{i}",)

    def inputs(self, i):
        return (f"V_{i}",)

    def as_params(self) -> dict[str, float]:
        """La, Ra, Kt as :class:`hexadyn.dynamics.params.ModelParams` fields."""
        return {"La": self.La, "Ra": self.Ra, "Kt": self.Kt}


def _armature(i: int, La: float, Ra: float) -> list[Part]:
    return [
        Part("Se", f"V_{i}", f"Se: V_{i}", "input", input=i - 1, input_name=f"V_{i}"),
        Part("1", f"1_i_{i}", f"1 (i_{i})", dim=1),
        Part("I", f"La_{i}", f"I: La = {La:.4g} H", "const", La, states=(f"i_{i}",)),
        Part("R", f"Ra_{i}", f"R: Ra = {Ra:.4g} Ω", "const", Ra),
    ]


def _armature_bonds(i: int) -> list[Bond]:
    return [
        (f"V_{i}", f"1_i_{i}", f"V_{i}", f"i_{i}"),
        (f"1_i_{i}", f"La_{i}", f"La di_{i}/dt", f"i_{i}"),
        (f"1_i_{i}", f"Ra_{i}", f"Ra i_{i}", f"i_{i}"),
    ]


@dataclass(frozen=True)
class BallScrew(Actuator):
    """A rotary DC motor driving the leg through a gearbox and a ball screw.

    Armature La di/dt = V − Ra i − Km ω_m; motor shaft J ω̇_m = Km i − b ω_m − τ_screw;
    screw and gearbox a transformer ω_m = n L̇, F = n τ_screw, n = 2π·gear_ratio/lead.

    Parameters
    ----------
    lead : float  screw lead, m per screw revolution (> 0)
    rotor_inertia : float  J of rotor (and gear) on the motor shaft, kg·m² (≥ 0)
    Km : float  torque / back-EMF constant, N·m/A = V·s/rad (> 0)
    Ra, La : float  armature resistance Ω and inductance H (> 0)
    gear_ratio : float  motor revolutions per screw revolution (> 0), default 1
    efficiency : float  only 1 (a lossless screw) is modelled
    viscous : float  viscous friction b on the motor shaft, N·m·s/rad (≥ 0)
    """

    lead: float
    rotor_inertia: float
    Km: float
    Ra: float
    La: float
    gear_ratio: float = 1.0
    efficiency: float = 1.0
    viscous: float = 0.0
    kind = "ballscrew"
    massless = False

    def __post_init__(self):
        for n in ("lead", "Km", "Ra", "La", "gear_ratio"):
            object.__setattr__(self, n, _positive(n, getattr(self, n)))
        for n in ("rotor_inertia", "viscous"):
            object.__setattr__(self, n, _positive(n, getattr(self, n), zero=True))
        if float(self.efficiency) != 1.0:
            raise ParameterError(
                f"BallScrew efficiency = {self.efficiency}: only a lossless screw "
                "(efficiency = 1) is modelled; put the losses into viscous"
            )

    @property
    def ratio(self) -> float:
        """n = 2π·gear_ratio/lead, rad/m: ω_m = n L̇."""
        return 2.0 * math.pi * self.gear_ratio / self.lead

    def parts(self, i, port):
        n = self.ratio
        tf = f"TFs_{i}"
        parts = _armature(i, self.La, self.Ra) + [
            Part("GY", f"GYm_{i}", f"GY: Km = {self.Km:.4g} N m/A", "const", self.Km, dim=None),
            Part("1", f"1_m_{i}", f"1 (ω_m{i})", dim=1),
            Part(
                "I",
                f"Jm_{i}",
                f"I: J = {self.rotor_inertia:.4g} kg m²",
                "const",
                self.rotor_inertia,
                states=(f"omega_m_{i}",),
            ),  # fmt: skip
            Part("R", f"Rm_{i}", f"R: b = {self.viscous:.4g} N m s/rad", "const", self.viscous),
            Part(
                "TF",
                tf,
                f"TF: 2π/p = {n:.4g} rad/m",
                "const",
                n,
                dim=None,
                flow_in=f"{tf}->{port}",
                flow_out=f"1_m_{i}->{tf}",
            ),  # fmt: skip
        ]
        bonds = _armature_bonds(i) + [
            (f"1_i_{i}", f"GYm_{i}", f"Km ω_m{i}", f"i_{i}"),
            (f"GYm_{i}", f"1_m_{i}", f"Km i_{i}", f"ω_m{i}"),
            (f"1_m_{i}", f"Jm_{i}", f"J ω̇_m{i}", f"ω_m{i}"),
            (f"1_m_{i}", f"Rm_{i}", f"b ω_m{i}", f"ω_m{i}"),
            (f"1_m_{i}", tf, f"τ_{i}", f"ω_m{i}"),
            (tf, port, f"F_{i}", f"L̇_{i}"),
        ]
        return parts, bonds

    def flow_states(self, i):
        return (f"i_{i}",)

    def inputs(self, i):
        return (f"V_{i}",)


@dataclass(frozen=True)
class Valve:
    """A critically centred servo valve: Q = flow_gain · x_v · √Δp (orifice law), x_v the
    command in [−1, 1]; flow_gain in m³/(s·√Pa) at full opening (> 0)."""

    flow_gain: float

    def __post_init__(self):
        object.__setattr__(self, "flow_gain", _positive("flow_gain", self.flow_gain))


@dataclass(frozen=True)
class Hydraulic(Actuator):
    """A double-acting cylinder (chamber a extends the leg) with a servo valve.

    Chambers: C = V/β (constant, at the given chamber volumes), ṗ_a = (β/V_a)(Q_a − A_a L̇),
    ṗ_b = (β/V_b)(Q_b + A_b L̇); force F = A_a p_a − A_b p_b; valve flows
    Q_a = k x_v √(p_s − p_a), Q_b = −k x_v √(p_b − p_r) for x_v ≥ 0 (and with supply and
    return exchanged for x_v < 0; a negative Δp reverses the flow).

    Parameters
    ----------
    piston_area_a, piston_area_b : float  m² (> 0)
    chamber_volumes : (float, float)  V_a, V_b, m³ (> 0) (at mid-stroke)
    bulk_modulus : float  β, Pa (> 0)
    supply_pressure, return_pressure : float  p_s > p_r ≥ 0, Pa
    valve : Valve
    """

    piston_area_a: float
    piston_area_b: float
    chamber_volumes: tuple[float, float]
    bulk_modulus: float
    supply_pressure: float
    return_pressure: float
    valve: Valve
    kind = "hydraulic"

    def __post_init__(self):
        for n in ("piston_area_a", "piston_area_b", "bulk_modulus", "supply_pressure"):
            object.__setattr__(self, n, _positive(n, getattr(self, n)))
        pr = _positive("return_pressure", self.return_pressure, zero=True)
        object.__setattr__(self, "return_pressure", pr)
        if not pr < self.supply_pressure:
            raise ParameterError(
                f"return_pressure = {pr} Pa must be below supply_pressure = "
                f"{self.supply_pressure} Pa"
            )
        vols = tuple(float(v) for v in self.chamber_volumes)
        if len(vols) != 2:
            raise ParameterError(f"chamber_volumes needs 2 values (V_a, V_b), got {len(vols)}")
        object.__setattr__(
            self, "chamber_volumes", tuple(_positive("chamber volume", v) for v in vols)
        )
        if not isinstance(self.valve, Valve):
            raise ParameterError(f"valve must be a hexadyn.actuators.Valve, got {self.valve!r}")

    def parts(self, i, port):
        beta = self.bulk_modulus
        Va, Vb = self.chamber_volumes
        k, ps, pr = self.valve.flow_gain, self.supply_pressure, self.return_pressure
        parts, bonds = [], []
        for side, area, V, sgn in (("a", self.piston_area_a, Va, 1.0), ("b", self.piston_area_b,
                                                                          Vb, -1.0)):  # fmt: skip
            q, j, c, tf = f"Q{side}_{i}", f"0_p{side}_{i}", f"C{side}_{i}", f"TF{side}_{i}"
            parts += [
                Part(
                    "Sf",
                    q,
                    f"MSf: valve Q_{side}(x_v, p_{side})",
                    "valve",
                    (k, ps, pr, sgn),
                    input=i - 1,
                    input_name=f"x_v_{i}",
                    extra={"chamber": c},
                ),  # fmt: skip
                Part("0", j, f"0 (p_{side}{i})", dim=1),
                Part(
                    "C",
                    c,
                    f"C: V_{side}/β = {V / beta:.3g} m³/Pa",
                    "const",
                    beta / V,
                    states=(f"p_{side}_{i}",),
                ),  # fmt: skip
                Part(
                    "TF",
                    tf,
                    f"TF: {'A_a' if sgn > 0 else '−A_b'} = {sgn * area:.4g} m²",
                    "const",
                    sgn * area,
                    dim=None,
                    flow_in=f"{tf}->{port}",
                    flow_out=f"{j}->{tf}",
                ),  # fmt: skip
            ]
            bonds += [
                (q, j, f"p_{side}{i}", f"Q_{side}{i}"),
                (j, c, f"p_{side}{i}", f"ṗ_{side}{i} V/β"),
                (j, tf, f"p_{side}{i}", f"A_{side} L̇_{i}"),
                (tf, port, f"F_{side}{i}", f"L̇_{i}"),
            ]
        return parts, bonds

    def effort_states(self, i):
        return (f"p_a_{i}", f"p_b_{i}")

    def inputs(self, i):
        return (f"x_v_{i}",)

    def natural_frequency(self, mass: float) -> float:
        """ω_h = sqrt(β (A_a²/V_a + A_b²/V_b)/m), rad/s, of the cylinder carrying ``mass``
        (kg) with the valve closed (the textbook hydraulic spring)."""
        Va, Vb = self.chamber_volumes
        kh = self.bulk_modulus * (self.piston_area_a**2 / Va + self.piston_area_b**2 / Vb)
        return math.sqrt(kh / float(mass))


@dataclass(frozen=True)
class SeriesCompliance(Actuator):
    """A spring k (N/m) and damper c (N·s/m) in parallel between an actuator and the leg:
    F = k δ + c δ̇, δ̇ = ẋ_a − L̇. Behind it the actuator drives its own junction 1(ẋ_a,i);
    an actuator without moving inertia of its own (linear motor, cylinder, force) takes
    the leg's axial mass m_u there.

    Parameters
    ----------
    k : float  stiffness, N/m (> 0)
    c : float  damping, N·s/m (≥ 0), default 0
    actuator : Actuator  the actuator behind the compliance
    """

    k: float
    c: float = 0.0
    actuator: Actuator | None = None
    kind = "compliance"

    def __post_init__(self):
        object.__setattr__(self, "k", _positive("k", self.k))
        object.__setattr__(self, "c", _positive("c", self.c, zero=True))
        if self.actuator is not None and (
            not isinstance(self.actuator, Actuator) or isinstance(self.actuator, SeriesCompliance)
        ):
            raise ParameterError(
                f"SeriesCompliance wraps one actuator (not a compliance), got {self.actuator!r}"
            )

    def with_actuator(self, actuator: Actuator) -> SeriesCompliance:
        return SeriesCompliance(self.k, self.c, actuator)

    @property
    def massless(self) -> bool:  # type: ignore[override]
        return self.actuator is None or self.actuator.massless

    def parts(self, i, port):
        if self.actuator is None:
            raise ParameterError("SeriesCompliance needs an actuator behind it")
        xa = f"1_x_{i}"
        parts, bonds = self.actuator.parts(i, xa)
        parts = [Part("1", xa, f"1 (ẋ_a{i})", dim=1), *parts]
        parts += [
            Part("0", f"0_s_{i}", "0 (F_s)", dim=1),
            Part("1", f"1_d_{i}", f"1 (δ̇_{i})", dim=1),
            Part(
                "C",
                f"k_{i}",
                f"C: 1/k, k = {self.k:.4g} N/m",
                "const",
                self.k,
                states=(f"F_s_{i}",),
            ),  # fmt: skip
            Part("R", f"c_{i}", f"R: c = {self.c:.4g} N s/m", "const", self.c),
        ]
        bonds += [
            (xa, f"0_s_{i}", f"F_s{i}", f"ẋ_a{i}"),
            (f"0_s_{i}", port, f"F_s{i}", f"L̇_{i}"),
            (f"0_s_{i}", f"1_d_{i}", f"F_s{i}", f"δ̇_{i}"),
            (f"1_d_{i}", f"k_{i}", f"k δ_{i}", f"δ̇_{i}"),
            (f"1_d_{i}", f"c_{i}", f"c δ̇_{i}", f"δ̇_{i}"),
        ]
        return parts, bonds

    def flow_states(self, i):
        inner = self.actuator.flow_states(i) if self.actuator else ()
        if self.massless:  # the leg's m_u, inserted before the actuator's elements
            return (f"xdot_a_{i}", *inner)
        return (*inner, f"omega_m_{i}")

    def effort_states(self, i):
        inner = self.actuator.effort_states(i) if self.actuator else ()
        return inner + (f"F_s_{i}",)

    def inputs(self, i):
        return self.actuator.inputs(i) if self.actuator else ()
