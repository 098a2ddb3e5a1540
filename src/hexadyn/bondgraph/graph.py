"""A small vector bond-graph data structure: elements, junctions and bonds as plain data.

Vocabulary (Karnopp, Margolis & Rosenberg; the papers' Figs. 2–9 of [Y08]):

==========  ===============================================================================
kind        meaning (ports)
==========  ===============================================================================
``Se``      effort source (1 port): gravity, armature voltage
``Sf``      flow source (1 port)
``I``       inertia, kinetic storage (1 port, or a multiport such as the virtual inertia Ĩ)
``C``       capacitance, potential storage (1 port)
``R``       resistance (1 port): friction R_L, R_θ, armature resistance Ra
``TF``      transformer (2 ports), constant matrix modulus
``MTF``     modulated transformer (2 ports): the leg Jacobian blocks K^L_i, K^θ_i of the pose
``GY``      gyrator (2 ports): the DC motor's Kt
``MGY``     modulated gyrator/gyristor (1 or more ports): the platform's Euler junction
            structure ("EJS: MJR", [Y08] Fig. 8) and the gyristor G ([Y08] eq. 20)
``0``       common-effort junction (flows sum to zero)
``1``       common-flow junction (efforts sum to zero)
==========  ===============================================================================

A **bond** joins two elements; it has a dimension (1, 3 or 6: a vector bond carries that
many scalar effort/flow pairs), a power direction (the half arrow points at ``head``: power
e·f > 0 flows from ``tail`` to ``head``) and, once causality is assigned, a **causal
stroke** at one end: the element at the stroke end receives the effort as its input and
returns the flow. ::

    tail ──────────────⇀| head        power tail → head; head receives e, tail receives f

Two-port conventions (what :mod:`hexadyn.bondgraph.bond_values` checks):

* TF/MTF: ``f[flow_out] = M f[flow_in]`` and ``e[flow_in] = Mᵀ e[flow_out]`` (power
  conserving, eᵀf equal on both bonds). ``M`` may be non-square (K^L_i is 1×3 per block):
  then only this causality exists (``fixed_causality``).
* GY (scalar modulus r): ``e_a = r f_b`` and ``e_b = r f_a``.
* MGY with one port (EJS) or several (gyristor G): effort out = modulus × flow in.

Modulated elements carry a :class:`Modulation`: what the modulus depends on and a function
that evaluates it (e.g. K^L_i[1..3](pose)).
"""

from __future__ import annotations

import copy
from collections import Counter
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from hexadyn.errors import HexadynError

#: element kinds the structure knows
KINDS: tuple[str, ...] = ("Se", "Sf", "I", "C", "R", "TF", "MTF", "GY", "MGY", "0", "1")
#: storage kinds (SCAP assigns them integral causality when it can)
STORAGE: tuple[str, ...] = ("I", "C")
JUNCTIONS: tuple[str, ...] = ("0", "1")
SOURCES: tuple[str, ...] = ("Se", "Sf")
TWO_PORTS: tuple[str, ...] = ("TF", "MTF", "GY")
#: allowed bond dimensions (scalar, spatial 3-vector, twist/wrench 6-vector)
DIMS: tuple[int, ...] = (1, 3, 6)


class BondGraphError(HexadynError, ValueError):
    """A malformed bond graph, a view the mechanism lacks, or values that break the laws."""


@dataclass(frozen=True)
class Modulation:
    """What a modulated element's modulus depends on, and how to evaluate it.

    Attributes
    ----------
    description : str
        The modulus in the papers' notation, e.g. ``"K^L_1[1..3](pose)"``.
    depends_on : tuple of str
        ``("pose",)`` or ``("pose", "twist")``.
    func : callable or None
        ``func(ctx) -> ndarray`` with ``ctx`` an evaluation context carrying ``pose``,
        ``twist`` and the model's quantities (:class:`hexadyn.bondgraph.bond_values.Context`).
    """

    description: str
    depends_on: tuple[str, ...] = ("pose",)
    func: Callable[[Any], Any] | None = None


@dataclass
class Element:
    """One node of a bond graph.

    Attributes
    ----------
    name : str
        Unique identifier (``"I_mu_1"``, ``"1_w"``, ...).
    kind : str
        One of :data:`KINDS`.
    label : str
        What a drawing shows (``"I: m_u"``).
    dim : int or None
        Dimension of a junction or a one-port element (every bond at it has this dimension).
    parameter : str
        The docs/model.md symbol of the element's constant (``"m_u"``, ``"R_L"``) or "".
    modulation : Modulation or None
        For modulated elements (MTF, MGY, modulated sources and inertias).
    group : str
        ``"platform"``, ``"leg 3"``, ``"motor 3"``, ... (used by counts and layout).
    role : str
        Finer meaning (``"gravity"``, ``"voltage"``, ``"ejs"``, ``"gyristor"``, ...).
    fixed_causality : bool
        True for elements with only one computable causality (non-square MTF, gyristor).
    flow_in, flow_out : str
        For TF/MTF: the bond whose flow is mapped, and the bond that receives M·flow.
    pos : (float, float) or None
        Layout position (drawing units).
    meta : dict
        Anything else (``partial=True`` marks a junction cut off by a view).
    """

    name: str
    kind: str
    label: str = ""
    dim: int | None = None
    parameter: str = ""
    modulation: Modulation | None = None
    group: str = ""
    role: str = ""
    fixed_causality: bool = False
    flow_in: str = ""
    flow_out: str = ""
    pos: tuple[float, float] | None = None
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def is_junction(self) -> bool:
        return self.kind in JUNCTIONS

    @property
    def is_storage(self) -> bool:
        return self.kind in STORAGE

    @property
    def partial(self) -> bool:
        """True when a view shows only some of this junction's bonds."""
        return bool(self.meta.get("partial", False))


@dataclass
class Bond:
    """A (vector) power bond from ``tail`` to ``head`` (half arrow at ``head``).

    Attributes
    ----------
    name : str
        Unique identifier, by default ``"tail->head"``.
    tail, head : str
        Element names; power e·f > 0 flows tail → head.
    dim : int
        1, 3 or 6 scalar effort/flow pairs.
    stroke : str or None
        The element at whose end the causal stroke sits (it receives the effort); None
        before causality assignment.
    effort, flow : str
        Symbols for drawings (``"F_L1"``, ``"L̇_1"``).
    """

    name: str
    tail: str
    head: str
    dim: int
    stroke: str | None = None
    effort: str = ""
    flow: str = ""

    def other(self, element: str) -> str:
        """The element at the other end."""
        if element == self.tail:
            return self.head
        if element == self.head:
            return self.tail
        raise BondGraphError(f"bond {self.name!r} does not touch element {element!r}")

    def sign_at(self, element: str) -> int:
        """+1 if power flows into ``element`` along this bond, −1 if out of it."""
        if element == self.head:
            return 1
        if element == self.tail:
            return -1
        raise BondGraphError(f"bond {self.name!r} does not touch element {element!r}")


class BondGraph:
    """A bond graph: named elements and bonds, with structure checks and counts.

    Examples
    --------
    A mass on a damper pushed by a force (1-junction with Se, I, R):

    >>> g = BondGraph("mass-damper")
    >>> _ = g.add("Se", "F", label="Se: F", dim=1)
    >>> _ = g.add("1", "1_v", dim=1)
    >>> _ = g.add("I", "m", label="I: m", dim=1)
    >>> _ = g.add("R", "b", label="R: b", dim=1)
    >>> _ = g.connect("F", "1_v"); _ = g.connect("1_v", "m"); _ = g.connect("1_v", "b")
    >>> g.validate()
    >>> g.counts()["bonds"], g.counts()["junctions"]
    (3, 1)
    """

    def __init__(self, name: str = "bond graph", *, view: str = "", figure: str = "") -> None:
        self.name = name
        self.view = view
        self.figure = figure
        self.elements: dict[str, Element] = {}
        self.bonds: dict[str, Bond] = {}
        self.notes: list[str] = []
        #: builder facts (``drive``, ``reduced``, ``legs``) that evaluation reads
        self.meta: dict[str, Any] = {}

    # ------------------------------------------------------------------ building
    def add(self, kind: str, name: str, **attrs: Any) -> Element:
        """Add an element of ``kind`` (one of :data:`KINDS`) named ``name``; returns it."""
        if kind not in KINDS:
            raise BondGraphError(f"unknown element kind {kind!r}; known: {', '.join(KINDS)}")
        if name in self.elements:
            raise BondGraphError(f"duplicate element name {name!r}")
        dim = attrs.get("dim")
        if dim is not None and dim not in DIMS:
            raise BondGraphError(f"element {name!r}: dimension {dim} not in {DIMS}")
        attrs.setdefault("label", kind if kind in JUNCTIONS else f"{kind}: {name}")
        el = Element(name=name, kind=kind, **attrs)
        self.elements[name] = el
        return el

    def connect(
        self,
        tail: str,
        head: str,
        *,
        dim: int | None = None,
        name: str | None = None,
        effort: str = "",
        flow: str = "",
    ) -> Bond:
        """Add a bond tail → head (power direction). ``dim`` defaults to the ends' dimension."""
        for end in (tail, head):
            if end not in self.elements:
                raise BondGraphError(f"bond {tail!r} -> {head!r}: no element named {end!r}")
        if tail == head:
            raise BondGraphError(f"bond from {tail!r} to itself")
        dims = {d for d in (self.elements[tail].dim, self.elements[head].dim) if d is not None}
        if dim is None:
            if len(dims) != 1:
                raise BondGraphError(
                    f"bond {tail!r} -> {head!r}: give dim (ends have dimensions {sorted(dims)})"
                )
            dim = dims.pop()
        if dim not in DIMS:
            raise BondGraphError(f"bond {tail!r} -> {head!r}: dimension {dim} not in {DIMS}")
        for end in (tail, head):
            d = self.elements[end].dim
            if d is not None and d != dim:
                raise BondGraphError(
                    f"bond {tail!r} -> {head!r} of dimension {dim} meets {end!r} of dimension {d}"
                )
        name = name or f"{tail}->{head}"
        if name in self.bonds:
            raise BondGraphError(f"duplicate bond name {name!r}")
        b = Bond(name=name, tail=tail, head=head, dim=dim, effort=effort, flow=flow)
        self.bonds[name] = b
        return b

    # ------------------------------------------------------------------ queries
    def bonds_of(self, element: str) -> list[Bond]:
        """Bonds touching ``element``, in insertion order."""
        if element not in self.elements:
            raise BondGraphError(f"no element named {element!r}")
        return [b for b in self.bonds.values() if element in (b.tail, b.head)]

    def of_kind(self, *kinds: str) -> list[Element]:
        return [e for e in self.elements.values() if e.kind in kinds]

    def storage(self) -> list[Element]:
        return self.of_kind(*STORAGE)

    def junctions(self) -> list[Element]:
        return self.of_kind(*JUNCTIONS)

    def scalar_size(self) -> int:
        """Σ of the bond dimensions: how many scalar bonds the vector graph stands for."""
        return sum(b.dim for b in self.bonds.values())

    def counts(self, group: str | None = None) -> dict[str, int]:
        """Structure counts: elements by kind, and totals.

        Returns a dict with one entry per kind present, plus ``elements`` (non-junction
        elements), ``junctions``, ``bonds`` (vector bonds) and ``scalar_bonds``
        (Σ dimensions). With ``group`` (e.g. ``"leg 1"``) only the elements of that group
        and the bonds with at least one end in it.
        """
        els = [e for e in self.elements.values() if group is None or e.group == group]
        names = {e.name for e in els}
        bonds = [b for b in self.bonds.values() if b.tail in names or b.head in names]
        c = Counter(e.kind for e in els)
        out: dict[str, int] = {k: c[k] for k in KINDS if c[k]}
        out["elements"] = sum(1 for e in els if not e.is_junction)
        out["junctions"] = sum(1 for e in els if e.is_junction)
        out["bonds"] = len(bonds)
        out["scalar_bonds"] = sum(b.dim for b in bonds)
        return out

    def groups(self) -> list[str]:
        seen: dict[str, None] = {}
        for e in self.elements.values():
            seen.setdefault(e.group, None)
        return list(seen)

    # ------------------------------------------------------------------ checks
    def validate(self) -> None:
        """Raise :class:`BondGraphError` on a structural defect.

        Checks: every element has at least one bond; one-port kinds (Se, Sf, C, R) exactly
        one; TF/MTF/GY exactly two, and TF/MTF name their ``flow_in``/``flow_out`` bonds
        among them; junctions at least two bonds of the junction's dimension.
        """
        for el in self.elements.values():
            bs = self.bonds_of(el.name)
            n = len(bs)
            if n == 0:
                raise BondGraphError(f"element {el.name!r} ({el.kind}) has no bond")
            if el.kind in ("Se", "Sf", "C", "R") and n != 1:
                raise BondGraphError(f"{el.kind} element {el.name!r} needs 1 bond, has {n}")
            if el.kind in TWO_PORTS and n != 2:
                raise BondGraphError(f"{el.kind} element {el.name!r} needs 2 bonds, has {n}")
            if el.kind in ("TF", "MTF"):
                names = {b.name for b in bs}
                if {el.flow_in, el.flow_out} != names:
                    raise BondGraphError(
                        f"{el.kind} {el.name!r}: flow_in/flow_out ({el.flow_in!r}, "
                        f"{el.flow_out!r}) must name its two bonds {sorted(names)}"
                    )
            if el.is_junction and n < 2 and not el.partial:
                raise BondGraphError(f"junction {el.name!r} has {n} bond(s), needs at least 2")

    # ------------------------------------------------------------------ derived graphs
    def copy(self) -> BondGraph:
        return copy.deepcopy(self)

    def subgraph(
        self, names: Iterable[str], *, name: str | None = None, view: str = "", figure: str = ""
    ) -> BondGraph:
        """The graph restricted to ``names`` and the bonds between them.

        Junctions that lose bonds are marked ``partial`` (their laws are not checked).
        """
        keep = set(names)
        missing = keep - set(self.elements)
        if missing:
            raise BondGraphError(f"subgraph: unknown elements {sorted(missing)}")
        g = BondGraph(name or self.name, view=view or self.view, figure=figure or self.figure)
        g.meta = copy.deepcopy(self.meta)
        for n, el in self.elements.items():
            if n in keep:
                g.elements[n] = copy.deepcopy(el)
        for bn, b in self.bonds.items():
            if b.tail in keep and b.head in keep:
                g.bonds[bn] = copy.deepcopy(b)
        for n, el in g.elements.items():
            if el.is_junction and len(g.bonds_of(n)) < len(self.bonds_of(n)):
                el.meta["partial"] = True
        return g

    def clear_causality(self) -> None:
        for b in self.bonds.values():
            b.stroke = None

    def __repr__(self) -> str:
        c = self.counts()
        return (
            f"BondGraph({self.name!r}, view={self.view!r}: {c['elements']} elements, "
            f"{c['junctions']} junctions, {c['bonds']} bonds)"
        )
