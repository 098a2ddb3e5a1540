"""State equations derived from a bond graph: :func:`derive` (docs/bondgraph.md, "Equations
from the graph").

The procedure is the papers' ([Y08] §IV, [Y12] §2.3), run by the program on the graph's
structure instead of by hand:

1. **Causality** (:func:`hexadyn.bondgraph.assign_causality`): the storage elements in
   integral causality are the independent ones; their flows f are the velocity states (ω,
   ṫ and the currents in the papers' graph), C elements in integral causality add their
   displacements. Storage elements in derivative causality (the legs' m_u, I_b) are
   dependent.
2. **Flow propagation**: from the independent flows through the junction structure in
   causal order — 1-junctions copy, 0-junctions sum with the power-direction signs,
   (modulated) transformers multiply — every bond's flow becomes T_b f with its rate
   c_b = Ṫ_b f (the moduli and their rates are the element laws).
3. **Reduction**: the dependent inertias are gathered onto the independent flows,
   M = Σ T_sᵀ I_s T_s (the virtual inertia Ĩ = T_Iᵀ I T_I of [Y08] eq. 19, with the
   electrical inductances on their own rows) and −Σ T_sᵀ I_s c_s (the gyristor term
   T_Iᵀ I Ṫ_I v of eq. 20); every other element's effort enters by the transpose of its
   flow map (the junction structure conserves power).
4. **State equations**: M ḟ = Q; the platform's configuration integrates the flows of
   the velocity junctions marked ``integrates`` (ṫ, q̇ = ½ [0; ω] ⊗ q); q̇_C = flow into C.

The result is a program (integer table + constants) for the compiled interpreter
:mod:`hexadyn.bondgraph.derive_kernels`, which evaluates the right-hand side and, by the
complex step through the same kernel, its exact Jacobian.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hexadyn.bondgraph.derive_kernels as DK
from hexadyn.bondgraph.causality import assign_causality
from hexadyn.bondgraph.graph import Bond, BondGraph, BondGraphError, Element
from hexadyn.dynamics.params import OK, SPIN, ZERO_LEG, ZERO_QUAT
from hexadyn.errors import SingularityError, StateError

_I_LAWS = {"const": DK.L_CONST, "platform": DK.L_PLATFORM, "leg field": DK.L_LEGFIELD}
_SE_LAWS = {
    "input": DK.L_INPUT,
    "vector": DK.L_VECTOR,
    "grav L": DK.L_GRAV_L,
    "grav th": DK.L_GRAV_TH,
    "grav a": DK.L_GRAV_A,
}
_MTF_LAWS = {
    "KLw": DK.L_KLW,
    "KLt": DK.L_KLT,
    "Kthw": DK.L_KTW,
    "Ktht": DK.L_KTT,
    "Aw": DK.L_AW,
    "At": DK.L_AT,
}
CONFIG_NAMES = ("t_x", "t_y", "t_z", "q_w", "q_x", "q_y", "q_z")


@dataclass
class _Program:
    rows: dict[str, int] = field(default_factory=dict)
    #: the columns [lo, hi) of a bond's T that can be non-zero
    cols: dict[str, tuple[int, int]] = field(default_factory=dict)
    ops: list[list[int]] = field(default_factory=list)
    fpar: list[float] = field(default_factory=list)

    def const(self, *values: float) -> int:
        k = len(self.fpar)
        self.fpar.extend(float(v) for v in values)
        return k

    def op(self, code: int, a: Bond, b: Bond | None = None, **kw: int) -> None:
        row = [0] * DK.N_COL
        row[DK.OP] = code
        row[DK.A_OFF], row[DK.A_DIM] = self.rows[a.name], a.dim
        row[DK.A_LO], row[DK.A_HI] = self.cols.get(a.name, (0, 0))
        if b is not None:
            row[DK.B_OFF], row[DK.B_DIM] = self.rows[b.name], b.dim
            row[DK.B_LO], row[DK.B_HI] = self.cols.get(b.name, (0, 0))
        for key, val in kw.items():
            row[getattr(DK, key.upper())] = int(val)
        self.ops.append(row)


class DerivedModel:
    """The state equations of a bond graph, compiled (:func:`derive`).

    Attributes
    ----------
    state_names : tuple of str
        The state: the platform configuration (t, quaternion w, x, y, z), the flows of the
        storage elements in integral causality, the displacements of integral C elements.
    input_names : tuple of str
        The graph's input sources (Se with law ``input``), in input order.
    independent, dependent : tuple of str
        Storage elements in integral / derivative causality.
    bond_rows : dict
        Bond name → its first row in the kernels' per-bond arrays (flow ``fb``, rate map
        ``Tb``, ``cb``; the bond's ``dim`` rows from there).
    """

    def __init__(self, graph: BondGraph, prog: _Program, hdr: NDArray, names, inputs, causality):
        self.graph = graph
        self._prog = np.array(prog.ops, dtype=np.int64).reshape(-1, DK.N_COL)
        self._fpar = np.array(prog.fpar + [0.0], dtype=float)
        self._hdr = hdr
        self._data = np.ascontiguousarray(graph.meta["data"], dtype=float)
        self.state_names: tuple[str, ...] = tuple(names)
        self.input_names: tuple[str, ...] = tuple(inputs)
        self.independent = tuple(causality.integral)
        self.dependent = tuple(causality.derivative)
        self.bond_rows: dict[str, int] = dict(prog.rows)

    @property
    def n_state(self) -> int:
        return len(self.state_names)

    @property
    def n_input(self) -> int:
        return len(self.input_names)

    @property
    def kernel_args(self) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """(prog (n_ops, N_COL) int64, fpar (k,), hdr (N_HDR,) int64, data (m,)): the
        program the kernels of :mod:`hexadyn.bondgraph.derive_kernels` run (read-only use)."""
        return self._prog, self._fpar, self._hdr, self._data

    def __repr__(self) -> str:
        return (
            f"DerivedModel({self.graph.name!r}: {self.n_state} states, {self.n_input} inputs, "
            f"{len(self._prog)} operations)"
        )

    def _args(self, x: ArrayLike, u: ArrayLike) -> tuple[NDArray, NDArray]:
        x = np.ascontiguousarray(x, dtype=float)
        u = np.ascontiguousarray(u, dtype=float)
        if x.shape != (self.n_state,):
            raise StateError(f"state x has shape {x.shape}; this model needs ({self.n_state},)")
        if u.shape != (max(self.n_input, 0),):
            raise StateError(f"input u has shape {u.shape}; this model needs ({self.n_input},)")
        return x, u

    def _raise(self, st: int) -> None:
        if st == ZERO_QUAT:
            raise StateError("state quaternion is zero")
        if st in (ZERO_LEG, SPIN):
            raise SingularityError("a leg of zero length or a singular leg spin at this state")
        if st == DK.NOT_PD:
            raise SingularityError("the reduced inertia M is not positive definite here")
        raise StateError("state or input not finite")

    def rhs(self, t: float, x: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
        """dx/dt (n_state,) at state x (n_state,) and inputs u (n_input,); t unused, s."""
        x, u = self._args(x, u)
        dx = np.zeros(self.n_state)
        st = DK.rhs(x, u, self._prog, self._fpar, self._hdr, self._data, dx)
        if st != OK:
            self._raise(st)
        return dx

    def linearize(self, x: ArrayLike, u: ArrayLike) -> tuple[NDArray, NDArray]:
        """(A, B) = (∂f/∂x (n_state, n_state), ∂f/∂u (n_state, n_input)) at (x, u), exact
        (complex step), over the raw state (the quaternion's four entries included, so A
        has the quaternion-norm direction as an extra zero eigenvalue)."""
        A = self.jacobian(0.0, x, u)
        x, u = self._args(x, u)
        B = np.zeros((self.n_state, self.n_input))
        st = DK.input_jacobian(x, u, self._prog, self._fpar, self._hdr, self._data, B)
        if st != OK:
            self._raise(st)
        return A, B

    def energy_rate(self, x: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
        """[E (J), P_sources (W), P_dissipated (W), dE/dt (W)] at (x, u): E the stored
        energy (every I and C, gravity potential), dE/dt exact along dx/dt, so that the
        power balance reads dE/dt = P_sources − P_dissipated."""
        x, u = self._args(x, u)
        out = np.zeros(4)
        st = DK.energy_rate(x, u, self._prog, self._fpar, self._hdr, self._data, out)
        if st != OK:
            self._raise(st)
        return out

    def jacobian(self, t: float, x: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
        """∂(dx/dt)/∂x (n_state, n_state), exact (complex step through the compiled
        equations)."""
        x, u = self._args(x, u)
        J = np.zeros((self.n_state, self.n_state))
        st = DK.jacobian(x, u, self._prog, self._fpar, self._hdr, self._data, J)
        if st != OK:
            self._raise(st)
        return J


def _law(el: Element, table: dict[str, int]) -> int:
    law = el.meta.get("law")
    if law not in table:
        raise BondGraphError(
            f"element {el.name!r} ({el.kind}) has no element law derive can evaluate "
            f"(law {law!r}; known: {', '.join(table)})"
        )
    return table[law]


def derive(graph: BondGraph) -> DerivedModel:
    """The state equations of an unreduced bond graph built from a model (module docstring).

    Parameters
    ----------
    graph : BondGraph
        E.g. ``stewart_graph(model, view="full")``: every element carries its law
        (:mod:`hexadyn.bondgraph.laws`) and ``meta["data"]`` the model's numbers.

    Returns
    -------
    DerivedModel
        ``rhs(t, x, u)``, ``jacobian(t, x, u)``, ``state_names``, ``input_names``.

    Raises
    ------
    BondGraphError
        A graph without numbers (built from a bare Platform), a reduced graph, a causal
        conflict, a flow the independent flows do not determine, or an element without a law.
    """
    if "data" not in graph.meta:
        raise BondGraphError(
            "derive needs a graph built from a model (stewart_graph(model, 'full')): this one "
            "carries no parameter values"
        )
    if graph.meta.get("reduced"):
        raise BondGraphError("derive takes the unreduced graph (view 'full'); it reduces itself")
    g = graph.copy()
    res = assign_causality(g)
    if res.conflicts:
        raise BondGraphError(f"causal conflict(s): {'; '.join(res.conflicts)}")
    prog = _Program()
    off = 0
    for b in g.bonds.values():
        prog.rows[b.name] = off
        off += b.dim
    known: set[str] = set()
    sel: dict[str, int] = {}
    names: list[str] = list(CONFIG_NAMES)
    nf = 0
    for el in g.storage():
        if res.storage[el.name] != "integral" or el.kind != "I":
            continue
        (b,) = g.bonds_of(el.name)
        if b.head != el.name:
            raise BondGraphError(f"storage bond {b.name!r} must point into {el.name!r}")
        prog.cols[b.name] = (nf, nf + b.dim)
        prog.op(DK.F_STATE, b, k=nf)
        known.add(b.name)
        sel[b.name] = nf
        states = el.meta.get("states") or tuple(f"{el.name}[{r}]" for r in range(b.dim))
        names.extend(states)
        nf += b.dim
    cstate: dict[str, int] = {}
    cnames: list[str] = []
    for el in g.storage():
        if el.kind == "C" and res.storage[el.name] == "integral":
            cstate[el.name] = len(cnames)
            cnames.extend(el.meta.get("states") or (el.name,))
    inputs: dict[int, str] = {}
    for el in g.of_kind("Sf"):
        (b,) = g.bonds_of(el.name)
        m = el.meta
        if m.get("law") != "valve" or m.get("chamber") not in cstate:
            raise BondGraphError(f"flow source {el.name!r}: derive knows valve sources only")
        inputs[int(m["input"])] = m["input_name"]
        prog.cols[b.name] = (0, 0)
        prog.op(
            DK.F_VALVE, b, law=int(m["input"]), leg=cstate[m["chamber"]], k=prog.const(*m["value"])
        )
        known.add(b.name)
    _propagate(g, prog, known, sel)
    _efforts(g, prog, known, inputs, cstate)
    if sorted(inputs) != list(range(len(inputs))):
        raise BondGraphError(f"input numbers {sorted(inputs)} are not 0…n−1")
    inputs = [inputs[k] for k in range(len(inputs))]
    names.extend(cnames)
    cols = {}
    for el in g.elements.values():
        what = el.meta.get("integrates")
        if what:
            c = [sel[b.name] for b in g.bonds_of(el.name) if b.name in sel]
            if not c:
                raise BondGraphError(f"junction {el.name!r} ({what}) has no state flow")
            cols[what] = c[0]
    hdr = np.zeros(DK.N_HDR, dtype=np.int64)
    if cols:
        if set(cols) != {"attitude", "position"}:
            raise BondGraphError("the graph names one platform velocity junction, not both")
        hdr[DK.H_NCFG] = len(CONFIG_NAMES)
        hdr[DK.H_COLW], hdr[DK.H_COLT] = cols["attitude"], cols["position"]
    else:  # no configuration: no modulated element may need one
        names = names[len(CONFIG_NAMES) :]
        if any("leg" in el.meta and el.kind != "1" for el in g.elements.values()):
            raise BondGraphError("leg elements need the platform's velocity junctions")
    hdr[DK.H_NF], hdr[DK.H_NC], hdr[DK.H_NROWS] = nf, len(cnames), off
    hdr[DK.H_NU], hdr[DK.H_NX] = len(inputs), len(names)
    return DerivedModel(graph, prog, hdr, names, inputs, res)


def _propagate(g: BondGraph, prog: _Program, known: set[str], sel: dict[str, int]) -> None:
    """Flow operations in causal order until no bond's flow can be added."""
    changed = True
    while changed:
        changed = False
        for el in g.elements.values():
            bs = g.bonds_of(el.name)
            new = [b for b in bs if b.name not in known]
            if not new:
                continue
            have = [b for b in bs if b.name in known]
            if el.kind == "1" and have:
                src = have[0]
                for b in new:
                    prog.cols[b.name] = prog.cols[src.name]
                    prog.op(DK.F_COPY, b, src)
                    if src.name in sel:
                        sel[b.name] = sel[src.name]
            elif el.kind == "0" and len(new) == 1:
                (b,) = new
                su = b.sign_at(el.name)
                spans = [prog.cols[o.name] for o in have if prog.cols[o.name][1] > 0]
                lo = min((c[0] for c in spans), default=0)
                prog.cols[b.name] = (lo, max((c[1] for c in spans), default=lo))
                prog.op(DK.F_ZERO, b)
                for o in have:
                    prog.op(DK.F_ADD, b, o, k=prog.const(-o.sign_at(el.name) / su))
            elif el.kind == "MTF" and el.flow_in in known:
                law = _law(el, _MTF_LAWS)
                prog.cols[el.flow_out] = prog.cols[el.flow_in]
                prog.op(
                    DK.F_MTF, g.bonds[el.flow_out], g.bonds[el.flow_in], law=law,
                    leg=el.meta.get("leg", 0),
                )  # fmt: skip
            elif el.kind == "TF" and have:
                r = float(el.meta["value"])
                src = have[0]
                scale = r if src.name == el.flow_in else 1.0 / r
                prog.cols[new[0].name] = prog.cols[src.name]
                prog.op(DK.F_TF, new[0], src, k=prog.const(scale))
            else:
                continue
            known.update(b.name for b in new)
            changed = True


def _com_coupling(g: BondGraph, prog: _Program, el: Element, b: Bond) -> None:
    """The op of a platform whose COM lies off its frame origin: the coupling of its ω
    port (bond b into I: I_P) with the ṫ port of ``meta["coupled"]`` and, where the graph
    has the platform's weight (``meta["weight"]``), the weight's moment on ω."""
    other = el.meta["coupled"]
    if other not in g.elements:
        raise BondGraphError(f"{el.name!r}: its COM couples it to {other!r}, which is missing")
    (tb,) = g.bonds_of(other)
    weight = el.meta.get("weight") in g.elements
    prog.op(DK.E_COM, b, tb, leg=int(weight))


def _efforts(
    g: BondGraph, prog: _Program, known: set[str], inputs: dict[int, str], cstate: dict[str, int]
) -> None:
    """Effort operations of every element; the input names into ``inputs``."""
    for el in g.elements.values():
        if el.is_junction or el.kind in ("TF", "MTF"):
            continue
        bs = g.bonds_of(el.name)
        missing = [b.name for b in bs if b.name not in known]
        if missing:
            raise BondGraphError(
                f"the flow on {missing} at {el.name!r} is not determined by the independent "
                "flows (an algebraic loop or a storage without integral causality)"
            )
        m = el.meta
        if el.kind == "I":
            (b,) = bs
            if b.head != el.name:
                raise BondGraphError(f"storage bond {b.name!r} must point into {el.name!r}")
            k = prog.const(m["value"]) if m.get("law") == "const" else 0
            prog.op(DK.E_I, b, law=_law(el, _I_LAWS), leg=m.get("leg", 0), k=k)
            if "coupled" in m:  # the COM off the platform's frame origin
                _com_coupling(g, prog, el, b)
        elif el.kind == "Se":
            (b,) = bs
            law = _law(el, _SE_LAWS)
            if m["law"] == "input":
                k = int(m["input"])
                inputs[k] = m.get("input_name", el.name)
            elif m["law"] == "vector":
                k = prog.const(*m["value"])
            else:
                k = 0
            prog.op(DK.E_SE, b, law=law, leg=m.get("leg", 0), k=k, sign_a=b.sign_at(el.name))
        elif el.kind == "R":
            (b,) = bs
            prog.op(DK.E_R, b, k=prog.const(m["value"]), sign_a=b.sign_at(el.name))
        elif el.kind == "GY":
            a, b = bs
            prog.op(
                DK.E_GY, a, b, k=prog.const(m["value"]), sign_a=a.sign_at(el.name),
                sign_b=b.sign_at(el.name),
            )  # fmt: skip
        elif el.kind == "MGY" and m.get("law") == "ejs":
            (b,) = bs
            prog.op(DK.E_EJS, b, sign_a=b.sign_at(el.name))
        elif el.kind == "C" and el.name in cstate:
            (b,) = bs
            prog.op(
                DK.E_C, b, k=prog.const(m["value"]), leg=cstate[el.name], sign_a=b.sign_at(el.name)
            )
        elif el.kind == "Sf":
            continue
        else:
            raise BondGraphError(f"element {el.name!r} ({el.kind}) has no law derive knows")
