"""Numbers on an actuator's bonds (docs/actuators.md) at a state of its model.

A model whose actuator is not the papers' linear DC motor (a ball screw, a cylinder, a
series compliance) runs the equations derived from its bond graph
(:func:`hexadyn.bondgraph.derive`). :func:`actuator_state` runs them once at (x, u) and
keeps what the compiled interpreter computes for every bond: its flow f_b and its rate
ḟ_b = T_b ḟ + c_b (:mod:`hexadyn.bondgraph.derive_kernels`). :func:`actuator_bond_values`
gives the efforts of the actuator's bonds from the element laws — I: e = I ḟ, R: e = R f,
C: e = its effort state (the chamber pressure p, the spring force F_s), Se: the input,
GY: e₁ = r f₂, e₂ = r f₁ — and carries them through the actuator's junctions in causal
order (a 1-junction's last effort from Σ±e = 0, a 0-junction's common effort, a TF's
e_in = r e_out), which gives the force each actuator applies at its port 1(L̇_i).

The rest of the graph gets its numbers from :mod:`hexadyn.bondgraph.bond_values` (the
mechanism's kinematics and the model's Ĩ, G); the laws at 1(L̇_i), 1(ω), 1(ṫ) and the
actuator's own junctions then check the derived accelerations against the model.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hexadyn.bondgraph.derive_kernels as DK
from hexadyn._jit import jit
from hexadyn.bondgraph.derivation import DerivedModel, derive
from hexadyn.bondgraph.graph import BondGraph, BondGraphError
from hexadyn.bondgraph.stewart import mechanism_graph
from hexadyn.dynamics.params import OK
from hexadyn.errors import StateError

#: actuators the compiled model describes itself (the 19-entry state)
NATIVE = ("linear-dc", "force")

_DERIVED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


@jit
def bond_flows(x, u, prog, fpar, hdr, data, dx, Tb, cb, fb, Mm, Q, acc, scr):
    """:func:`hexadyn.bondgraph.derive_kernels.run` callable from Python: dx/dt and every
    bond's flow ``fb``, rate map ``Tb`` and velocity-product rate ``cb``; returns a status."""
    return DK.run(x, u, prog, fpar, hdr, data, dx, Tb, cb, fb, Mm, Q, acc, scr)


def has_foreign_actuator(model: Any) -> bool:
    """True for a model whose actuator runs on its derived equations (ball screw, cylinder,
    compliance)."""
    act = getattr(model, "actuator", None)
    return getattr(act, "kind", "linear-dc") not in NATIVE


def _derived(model: Any) -> DerivedModel:
    try:
        return _DERIVED[model]
    except (KeyError, TypeError):
        pass
    d = derive(mechanism_graph(model, name="derived"))
    try:
        _DERIVED[model] = d
    except TypeError:
        pass
    return d


@dataclass
class ActuatorState:
    """The derived equations evaluated at one state.

    Attributes
    ----------
    derived : DerivedModel
    x : (n,) state in ``model.state_names`` order; u : (6,) inputs; dx : (n,) dx/dt
    flow, rate : dict
        Bond name of the whole graph → (dim,) flow (m/s, rad/s, A, m³/s) and its rate.
    """

    derived: DerivedModel
    x: NDArray
    u: NDArray
    dx: NDArray
    flow: dict[str, NDArray]
    rate: dict[str, NDArray]

    def state(self, name: str) -> float:
        """The state entry ``name`` (e.g. ``"p_a_1"``, Pa)."""
        return float(self.x[self.derived.state_names.index(name)])


def actuator_state(model: Any, x: ArrayLike, u: ArrayLike | None) -> ActuatorState:
    """Run the model's derived equations at state x (n,) and inputs u (6,) (module docstring).

    Raises
    ------
    StateError
        A state or input of the wrong shape, not finite, or without u (an actuator's
        inputs have no default here: ``hexadyn.hold_state(model).u`` holds the rig at rest).
    """
    d = _derived(model)
    if u is None:
        raise StateError(
            f"give the {d.n_input} inputs {', '.join(d.input_names[:2])}, … of this "
            f"{model.actuator.kind!r} actuator (e.g. hexadyn.hold_state(model).u)"
        )
    x = np.ascontiguousarray(x, dtype=float)
    u = np.ascontiguousarray(u, dtype=float)
    if x.shape != (d.n_state,):
        raise StateError(
            f"state x has shape {x.shape}; this model needs ({d.n_state},) "
            f"({', '.join(d.state_names[:2])}, … {d.state_names[-1]})"
        )
    if u.shape != (d.n_input,):
        raise StateError(f"input u has shape {u.shape}; this model needs ({d.n_input},)")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(u))):
        raise StateError("state or input not finite")
    prog, fpar, hdr, data = d.kernel_args
    nf, nr = int(hdr[DK.H_NF]), int(hdr[DK.H_NROWS])
    dx = np.zeros(d.n_state)
    Tb, cb, fb = np.zeros((nr, nf)), np.zeros(nr), np.zeros(nr)
    Mm, Q, acc = np.zeros((nf, nf)), np.zeros(nf), np.zeros(nf)
    st = bond_flows(x, u, prog, fpar, hdr, data, dx, Tb, cb, fb, Mm, Q, acc, np.zeros(DK.N_SCR))
    if st != OK:
        d._raise(st)
    fdot = Tb @ acc + cb
    flow, rate = {}, {}
    for name, r in d.bond_rows.items():
        dim = d.graph.bonds[name].dim
        flow[name] = fb[r : r + dim].copy()
        rate[name] = fdot[r : r + dim].copy()
    return ActuatorState(d, x, u, dx, flow, rate)


def _actuator_elements(g: BondGraph) -> set[str]:
    """The actuators' elements (groups ``motor i``) and the storages on their junctions
    (the leg mass m_u behind a massless compliance)."""
    own = {n for n, el in g.elements.items() if el.group.startswith("motor ")}
    near = {
        b.head if b.tail in own else b.tail
        for n in own
        if g.elements[n].is_junction
        for b in g.bonds_of(n)
    }
    return own | {n for n in near if not g.elements[n].is_junction}


def actuator_bond_values(
    st: ActuatorState,
) -> tuple[dict[str, tuple[NDArray, NDArray]], NDArray, set[int]]:
    """(bond → (effort, flow) of every actuator bond, (6,) force on each 1(L̇_i) (N), the
    0-based legs whose axial mass m_u sits on the actuator side)."""
    g = st.derived.graph
    els = _actuator_elements(g)
    bonds = {b.name: b for n in els for b in g.bonds_of(n)}
    e: dict[str, NDArray] = {}
    names = st.derived.state_names
    for n in els:
        el = g.elements[n]
        m = el.meta
        bs = g.bonds_of(n)
        if el.kind == "I":
            e[bs[0].name] = float(m["value"]) * st.rate[bs[0].name]
        elif el.kind == "R":
            e[bs[0].name] = float(m["value"]) * st.flow[bs[0].name]
        elif el.kind == "C":
            e[bs[0].name] = np.array([st.x[names.index(m["states"][0])]])
        elif el.kind == "Se" and m.get("law") == "input":
            e[bs[0].name] = np.array([st.u[int(m["input"])]])
        elif el.kind == "GY":
            a, b = bs
            e[a.name] = float(m["value"]) * st.flow[b.name]
            e[b.name] = float(m["value"]) * st.flow[a.name]
        elif el.kind not in ("0", "1", "TF", "Sf"):
            raise BondGraphError(f"actuator element {n!r} ({el.kind}) has no law here")
    changed = True
    while changed:
        changed = False
        for n in els:
            el = g.elements[n]
            bs = g.bonds_of(n)
            todo = [b for b in bs if b.name not in e]
            if not todo:
                continue
            done = [b for b in bs if b.name in e]
            if el.kind == "1" and len(todo) == 1:
                (b,) = todo
                e[b.name] = -b.sign_at(n) * sum(o.sign_at(n) * e[o.name] for o in done)
            elif el.kind == "0" and done:
                for b in todo:
                    e[b.name] = e[done[0].name].copy()
            elif el.kind == "TF" and done:  # f_out = r f_in, e_in = r e_out
                r = float(el.meta["value"])
                (b,) = todo
                e[b.name] = r * e[done[0].name] if b.name == el.flow_in else e[done[0].name] / r
            else:
                continue
            changed = True
    left = sorted(set(bonds) - set(e))
    if left:
        raise BondGraphError(f"the efforts on {left[:4]} follow from no actuator law")
    force = np.zeros(6)
    moved: set[int] = set()
    for b in bonds.values():
        for k in range(6):
            port = f"1_L_{k + 1}"
            if port in (b.head, b.tail):
                force[k] += b.sign_at(port) * float(e[b.name][0])
        if b.head.startswith("mu_"):
            moved.add(int(b.head[3:]) - 1)
    return {n: (e[n], st.flow[n]) for n in bonds}, force, moved
