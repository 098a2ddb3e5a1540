"""Element laws on the Stewart graph: what :func:`hexadyn.bondgraph.derive` evaluates.

A graph built from a model (not from a bare Platform) carries, on every element, the law
of its constitutive relation in ``element.meta``:

* ``law`` — ``"const"`` (a constant modulus ``value``), ``"platform"`` (I: R I_P Rᵀ),
  ``"leg field"`` (I: a leg's inertia field M_a at its platform joint, with its Christoffel
  force), ``"ejs"`` (MGY: ω × R I_P Rᵀ ω), ``"input"`` (Se: input number ``input``),
  ``"vector"`` (Se: constant effort ``value``), ``"grav L"``, ``"grav th"``, ``"grav a"``
  (Se: a leg's weight on L̇_i, θ̇_i or ȧ_i), the leg transformers ``"KLw"``, ``"KLt"``,
  ``"Kthw"``, ``"Ktht"`` (blocks of K^L_i, K^θ_i, docs/model.md §3), ``"Aw"``, ``"At"``
  (ȧ_i = −[q_i]× ω + ṫ);
* ``com``, ``coupled``, ``weight`` — on I: I_P of a platform whose centre of mass c lies off
  its frame origin: c (m, platform frame), the I element on 1(ṫ) (m_p) its inertia couples
  to (M_ωṫ = m_p [r]×, r = R c, and the law "platform" is then the inertia about the
  origin, R I_P Rᵀ + m_p (|r|² E − r rᵀ)) and the platform weight's Se, whose moment
  r × m_p γ acts on 1(ω) (docs/bondgraph.md);
* ``leg`` — the leg (0-based) of a leg law; ``states`` — names of the state variables of a
  storage element in integral causality; ``integrates`` — on the platform's velocity
  junctions, the configuration their flow integrates (``"attitude"``, ``"position"``).

The graph's ``meta["data"]`` is the model's packed kernel data
(:func:`hexadyn.dynamics.params.pack`). Two-body legs (docs/two-body-leg.md) are drawn with
one more junction per leg, 1(ȧ_i) at the platform joint, holding the leg's inertia field and
weight (:func:`add_two_body_legs`); the L̇_i and θ̇_i ports keep the friction and the motor.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

from hexadyn.bondgraph.graph import BondGraph, BondGraphError, Modulation
from hexadyn.dynamics.two_body import TwoBodyLegs

_MTF = re.compile(r"^K(L|th)(w|t)_(\d)$")
_LEG = re.compile(r"^(mu|Ib|RL|Rth|SeL|Seth|La|Ra|GY|V|F)_(\d)$")


def is_two_body(source: Any) -> bool:
    """True for a model with two-body legs."""
    return isinstance(getattr(source, "legs", None), TwoBodyLegs)


def add_two_body_legs(g: BondGraph, legs: tuple[int, ...], gravity: bool, inertia: bool) -> None:
    """Replace the papers' leg storages (I: m_u, I: I_b) and weights by the two-body legs'
    platform-joint port: 1(ȧ_i) fed by MTF −[q_i]× from 1(ω) and E₃ from 1(ṫ) through a
    0-junction, with I: M_a,i (the leg's inertia field) and Se: −∇V_a,i."""
    drop = [n for n in g.elements if re.match(r"^(mu|Ib|SeL|Seth)_\d$", n)]
    for n in drop:
        for b in g.bonds_of(n):
            del g.bonds[b.name]
        del g.elements[n]
    for i in legs:
        grp = f"leg {i}"
        x0 = g.elements[f"0_L_{i}"].pos or (0.0, 0.0)
        at = (x0[0] - 1.3, x0[1])
        g.add("0", f"0_a_{i}", dim=3, label="0", group=grp, pos=(at[0], -1.9))
        g.add("1", f"1_a_{i}", dim=3, label=f"1 (ȧ_{i})", group=grp, pos=(at[0], -2.8))
        g.connect(f"1_a_{i}", f"0_a_{i}", effort=f"f_a{i}", flow=f"ȧ_{i}")
        for part, junction, mod in (("w", "1_w", "−[q_i]×"), ("t", "1_t", "E₃")):
            nm = f"A{part}_{i}"
            g.add(
                "MTF",
                nm,
                label=f"MTF: {mod.replace('i', str(i))}",
                group=grp,
                fixed_causality=True,
                flow_in=f"{nm}->{junction}",
                flow_out=f"0_a_{i}->{nm}",
                modulation=Modulation(f"platform-joint velocity block {mod}", ("pose",)),
                pos=(at[0] + (-0.5 if part == "w" else 0.5), -1.0),
            )
            g.connect(f"0_a_{i}", nm, dim=3, effort=f"f_a{i}", flow=f"ȧ_{i}|{part}")
            g.connect(nm, junction, dim=3, effort=f"Aᵀ f_a{i}", flow="ω" if part == "w" else "ṫ")
        if inertia:
            g.add(
                "I",
                f"Ma_{i}",
                dim=3,
                label="I: M_a (two-body leg)",
                parameter="two_body_legs",
                group=grp,
                role="leg field",
                modulation=Modulation(
                    "M_a(u_i, L_i), Christoffel force C_a ȧ (docs/two-body-leg.md)", ("pose",)
                ),
                pos=(at[0] - 0.9, -3.3),
            )
            g.connect(f"1_a_{i}", f"Ma_{i}", effort=f"M_a ä_{i} + C_a ȧ_{i}", flow=f"ȧ_{i}")
        if gravity:
            g.add(
                "Se",
                f"Sea_{i}",
                dim=3,
                label="Se: −∇V_a",
                role="gravity",
                group=grp,
                modulation=Modulation(f"−∇_a V_a,{i}(pose)", ("pose",)),
                pos=(at[0] + 0.2, -3.6),
            )
            g.connect(f"Sea_{i}", f"1_a_{i}", effort="−∇V_a", flow=f"ȧ_{i}")


def annotate(g: BondGraph, source: Any) -> None:
    """Write every element's law and constants into its ``meta`` (module docstring); a no-op
    for a graph built from a bare Platform (no numbers)."""
    data = getattr(source, "kernel_data", None)
    params = getattr(source, "params", None)
    body = getattr(source, "rigid_body", None)
    if data is None or params is None or body is None:
        return
    m_p, com, _ = body
    offset = bool(np.any(np.asarray(com) != 0.0))
    g.meta["data"] = np.array(data, dtype=float)
    g.meta["leg_model"] = "two-body" if is_two_body(source) else "papers"
    legs = getattr(source, "legs", None)
    leg_values = {
        "mu": getattr(legs, "m_u", params.m_u),
        "Ib": getattr(legs, "I_b", params.I_b),
        "RL": params.R_L,
        "Rth": params.R_theta,
        "La": params.La,
        "Ra": params.Ra,
        "GY": params.Kt,
    }
    for el in g.elements.values():
        n = el.name
        m = el.meta
        if "law" in m:  # an actuator part: its own law and value
            continue
        if n == "1_w":
            m["integrates"] = "attitude"
        elif n == "1_t":
            m["integrates"] = "position"
        elif n == "I_P":
            m.update(law="platform", states=("omega_x", "omega_y", "omega_z"))
            if offset:  # the COM off the frame origin couples 1(ω) and 1(ṫ)
                m.update(com=tuple(float(c) for c in com), coupled="m_p", weight="Se_gp")
        elif n == "m_p":
            m.update(law="const", value=m_p, states=("v_x", "v_y", "v_z"))
        elif n == "EJS":
            m["law"] = "ejs"
        elif n == "Se_gp":
            m.update(law="vector", value=tuple(m_p * np.asarray(params.gravity, dtype=float)))
        elif (mt := _MTF.match(n)) is not None:
            m.update(law=f"K{mt[1]}{mt[2]}", leg=int(mt[3]) - 1)
        elif (mt := re.match(r"^A(w|t)_(\d)$", n)) is not None:
            m.update(law=f"A{mt[1]}", leg=int(mt[2]) - 1)
        elif (mt := re.match(r"^(Ma|Sea)_(\d)$", n)) is not None:
            m.update(law="leg field" if mt[1] == "Ma" else "grav a", leg=int(mt[2]) - 1)
        elif (mt := _LEG.match(n)) is not None:
            kind, k = mt[1], int(mt[2]) - 1
            m["leg"] = k
            if kind in ("SeL", "Seth"):
                m["law"] = "grav L" if kind == "SeL" else "grav th"
            elif kind in ("V", "F"):
                m.update(law="input", input=k, input_name=f"{kind}_{k + 1}")
            elif leg_values[kind] is not None:  # (a rig without motor constants: no law)
                m.update(law="const", value=leg_values[kind])
                if kind == "La":
                    m["states"] = (f"i_{k + 1}",)


def attach_actuator(g: BondGraph, actuator: Any, i: int, x0: float) -> None:
    """Add leg i's actuator sub-graph (:meth:`hexadyn.actuators.Actuator.parts`) at its
    1-junction 1(L̇_i); behind a massless :class:`~hexadyn.actuators.SeriesCompliance` the
    leg's axial mass I: m_u moves to the actuator's junction 1(ẋ_a,i)."""
    port = f"1_L_{i}"
    parts, bonds = actuator.parts(i, port)
    grp = f"motor {i}"  # the group of the papers' motor: the drawings frame it with its leg
    for k, pt in enumerate(parts):
        meta: dict[str, Any] = dict(pt.extra)
        if pt.law:
            meta["law"] = pt.law
        if pt.value is not None:
            meta["value"] = pt.value
        if pt.states:
            meta["states"] = pt.states
        if pt.input is not None:
            meta.update(input=pt.input, input_name=pt.input_name)
        g.add(
            pt.kind,
            pt.name,
            label=pt.label,
            dim=pt.dim,
            group=grp,
            flow_in=pt.flow_in,
            flow_out=pt.flow_out,
            pos=(x0 + 1.3 + 1.1 * (k % 3) - 1.1, -4.7 - 0.8 * (k // 3)),
            meta=meta,
        )
    for tail, head, effort, flow in bonds:
        g.connect(tail, head, effort=effort, flow=flow)
    if getattr(actuator, "kind", "") == "compliance" and actuator.massless:
        mu = f"mu_{i}"
        if mu not in g.elements and g.meta.get("reduced"):
            raise BondGraphError(
                f"leg {i}: behind a massless actuator the compliance carries the leg's axial "
                "mass m_u, which the reduced views gather into Ĩ; draw the 'full' view"
            )
        if mu not in g.elements:
            raise BondGraphError(
                f"leg {i}: a compliance behind a massless actuator takes the leg's axial mass "
                "I: m_u onto the actuator side; this leg model has none (two-body legs)"
            )
        b = g.bonds[f"1_L_{i}->{mu}"]
        del g.bonds[b.name]
        g.connect(f"1_x_{i}", mu, effort=b.effort, flow=f"ẋ_a{i}")
        g.elements[mu].meta["states"] = (f"xdot_a_{i}",)
