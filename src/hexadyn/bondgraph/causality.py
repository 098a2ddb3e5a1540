"""Sequential causality assignment (SCAP, Karnopp & Rosenberg) on a :class:`BondGraph`.

The causal stroke of a bond sits at the element that receives the effort. The rules, with
"at X" meaning the stroke is at element X's end:

==============  ==========================================================================
element         constraint on its bonds
==============  ==========================================================================
Se              stroke away from the source (it imposes the effort)
Sf              stroke at the source
I (integral)    stroke at the I on every port (effort in, flow = I⁻¹p out)
C (integral)    stroke away from the C
R               free
MGY             stroke away on every port (flow in, effort out: EJS and gyristor G)
0 junction      exactly one bond with the stroke at the junction
1 junction      exactly one bond with the stroke away from the junction
TF, MTF         exactly one of the two strokes at the element; a non-square MTF
                (``fixed_causality``) only flow_in → flow_out: stroke away on ``flow_in``
GY              both strokes at the element, or both away
==============  ==========================================================================

Procedure (SCAP):

1. every source and fixed-causality element, each followed by propagation;
2. every storage element not yet assigned: integral causality, then propagation; when
   that contradicts a constraint, the element is dependent and takes derivative causality
   (the papers' §IV.1 "derivative causality problem");
3. every R not yet assigned: resistance causality (flow in), then propagation;
4. any bond still free (an algebraic loop): an arbitrary stroke, then propagation.

Storage elements that end up with the stroke away from them (I) or at them (C) are in
**derivative causality**: their state is not independent. The papers' unreduced Stewart
graph has the leg inertias m_u, I_b there, because the leg MTFs fix the leg velocities from
the platform's; the reduced graph (Ĩ and G at the platform's velocity ports) has none.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from hexadyn.bondgraph.graph import STORAGE, Bond, BondGraph, BondGraphError, Element


class CausalConflict(BondGraphError):
    """A causal constraint that cannot be met during propagation."""


@dataclass
class CausalityResult:
    """The outcome of :func:`assign_causality`.

    Attributes
    ----------
    strokes : dict
        Bond name → element at whose end the stroke sits.
    storage : dict
        Storage element name → ``"integral"``, ``"derivative"`` or ``"mixed"``.
    conflicts : list of str
        Constraints no choice could meet (a causally ill-posed graph).
    steps : list of str
        The SCAP steps in order (what was chosen, what it forced).
    """

    strokes: dict[str, str] = field(default_factory=dict)
    storage: dict[str, str] = field(default_factory=dict)
    conflicts: list[str] = field(default_factory=list)
    steps: list[str] = field(default_factory=list)

    @property
    def integral(self) -> list[str]:
        return [n for n, c in self.storage.items() if c == "integral"]

    @property
    def derivative(self) -> list[str]:
        """Storage elements in derivative (or mixed) causality."""
        return [n for n, c in self.storage.items() if c != "integral"]

    @property
    def all_integral(self) -> bool:
        return not self.derivative and not self.conflicts

    def summary(self) -> str:
        lines = [
            f"storage elements: {len(self.storage)}; integral: {len(self.integral)}; "
            f"derivative: {len(self.derivative)}; conflicts: {len(self.conflicts)}"
        ]
        if self.derivative:
            lines.append("  derivative causality: " + ", ".join(self.derivative))
        lines.extend("  conflict: " + c for c in self.conflicts)
        return "\n".join(lines)


class _State:
    def __init__(self, graph: BondGraph) -> None:
        self.g = graph
        self.stroke: dict[str, str | None] = {n: None for n in graph.bonds}
        self.ports: dict[str, list[Bond]] = {n: graph.bonds_of(n) for n in graph.elements}

    def at(self, b: Bond, x: str) -> bool | None:
        s = self.stroke[b.name]
        return None if s is None else s == x

    def set(self, b: Bond, x: str, at: bool, queue: list[str]) -> None:
        want = x if at else b.other(x)
        cur = self.stroke[b.name]
        if cur is None:
            self.stroke[b.name] = want
            queue.extend((b.tail, b.head))
        elif cur != want:
            raise CausalConflict(
                f"bond {b.name!r} needs its stroke at {want!r} but it is already at {cur!r}"
            )

    def snapshot(self) -> dict[str, str | None]:
        return dict(self.stroke)

    # ------------------------------------------------------------------ one element's rule
    def apply_rule(self, el: Element, queue: list[str]) -> None:
        bs = self.ports[el.name]
        k = el.kind
        if k == "Se":
            for b in bs:
                self.set(b, el.name, False, queue)
        elif k == "Sf":
            for b in bs:
                self.set(b, el.name, True, queue)
        elif k == "MGY":
            for b in bs:
                self.set(b, el.name, False, queue)
        elif k in ("0", "1"):
            target = k == "0"  # 0: one stroke at the junction; 1: one stroke away
            # a junction cut off by a view: hidden bonds may be the one, so only the
            # "at most one" half of the rule applies
            self._exactly_one(el, bs, target, queue, partial=el.partial)
        elif k in ("TF", "MTF"):
            if el.fixed_causality:
                by = {b.name: b for b in bs}
                self.set(by[el.flow_in], el.name, False, queue)
                self.set(by[el.flow_out], el.name, True, queue)
            else:
                self._exactly_one(el, bs, True, queue)
        elif k == "GY":
            a, c = (self.at(b, el.name) for b in bs)
            if a is not None and c is None:
                self.set(bs[1], el.name, a, queue)
            elif c is not None and a is None:
                self.set(bs[0], el.name, c, queue)
            elif a is not None and c is not None and a != c:
                raise CausalConflict(f"gyrator {el.name!r}: strokes must be both at or both away")
        # I, C, R: no propagation rule (their causality is chosen, not forced, in SCAP)

    def _exactly_one(
        self, el: Element, bs: list[Bond], target: bool, queue: list[str], partial: bool = False
    ) -> None:
        vals = [self.at(b, el.name) for b in bs]
        hits = [b for b, v in zip(bs, vals, strict=True) if v is target]
        free = [b for b, v in zip(bs, vals, strict=True) if v is None]
        where = "at" if target else "away from"
        if len(hits) > 1:
            raise CausalConflict(
                f"{el.kind}-junction/element {el.name!r}: {len(hits)} strokes {where} it "
                f"({', '.join(b.name for b in hits)}), exactly one allowed"
            )
        if len(hits) == 1:
            for b in free:
                self.set(b, el.name, not target, queue)
        elif partial:
            return
        elif len(free) == 1:
            self.set(free[0], el.name, target, queue)
        elif not free:
            raise CausalConflict(f"{el.kind} {el.name!r}: no bond has its stroke {where} it")

    def propagate(self, queue: list[str]) -> None:
        while queue:
            name = queue.pop()
            self.apply_rule(self.g.elements[name], queue)

    def try_assign(self, assignments: list[tuple[Bond, str, bool]]) -> bool:
        """Set strokes and propagate; on a conflict restore and return False."""
        snap = self.snapshot()
        queue: list[str] = []
        try:
            for b, x, at in assignments:
                self.set(b, x, at, queue)
            self.propagate(queue)
        except CausalConflict:
            self.stroke = snap
            return False
        return True


def assign_causality(
    graph: BondGraph, *, apply: bool = True, storage_order: Sequence[str] | None = None
) -> CausalityResult:
    """Run SCAP on ``graph``; with ``apply`` write the strokes into its bonds.

    ``storage_order`` (names of storage elements) sets the order in which step 2 tries
    integral causality (default: insertion order); a structural result does not depend on it.

    Returns
    -------
    CausalityResult
        Strokes, each storage element's causality and any conflicts.

    Examples
    --------
    Two masses rigidly coupled on one 1-junction: one of them is dependent.

    >>> g = BondGraph("two masses")
    >>> for n in ("m1", "m2"):
    ...     _ = g.add("I", n, dim=1)
    >>> _ = g.add("Se", "F", dim=1); _ = g.add("1", "1_v", dim=1)
    >>> for n in ("F",):
    ...     _ = g.connect(n, "1_v")
    >>> _ = g.connect("1_v", "m1"); _ = g.connect("1_v", "m2")
    >>> assign_causality(g).derivative
    ['m2']
    """
    st = _State(graph)
    res = CausalityResult()

    def done(el: Element) -> bool:
        return all(st.stroke[b.name] is not None for b in st.ports[el.name])

    # 1. sources and fixed-causality elements
    for el in graph.elements.values():
        fixed = el.kind in ("Se", "Sf", "MGY") or (el.kind in ("TF", "MTF") and el.fixed_causality)
        if not fixed:
            continue
        queue = [el.name]
        try:
            st.propagate(queue)
            res.steps.append(f"fixed causality: {el.name}")
        except CausalConflict as exc:
            res.conflicts.append(f"{el.name}: {exc}")
    # 2. storage: integral causality first
    storage = graph.storage()
    if storage_order is not None:
        names = list(storage_order)
        unknown = set(names) - {e.name for e in storage}
        if unknown:
            raise BondGraphError(f"storage_order: not storage elements: {sorted(unknown)}")
        rank = {n: k for k, n in enumerate(names)}
        storage = sorted(storage, key=lambda e: rank.get(e.name, len(rank)))
    for el in storage:
        if done(el):
            res.steps.append(f"forced by propagation: {el.name}")
            continue
        integral = el.kind == "I"  # I: stroke at it; C: stroke away from it
        ports = [(b, el.name, integral) for b in st.ports[el.name]]
        if st.try_assign(ports):
            res.steps.append(f"integral causality: {el.name}")
        else:
            ports = [(b, el.name, not integral) for b in st.ports[el.name]]
            if st.try_assign(ports):
                res.steps.append(f"integral causality conflicts; derivative: {el.name}")
            else:
                res.conflicts.append(f"{el.name}: neither integral nor derivative causality fits")
    # 3. resistors
    for el in graph.of_kind("R"):
        if done(el):
            continue
        for at in (False, True):
            if st.try_assign([(b, el.name, at) for b in st.ports[el.name]]):
                res.steps.append(
                    f"{'resistance' if not at else 'conductance'} causality: {el.name}"
                )
                break
        else:
            res.conflicts.append(f"{el.name}: no causality fits")
    # 4. what is left (algebraic loops, partial views)
    for b in graph.bonds.values():
        if st.stroke[b.name] is None:
            if not st.try_assign([(b, b.head, True)]) and not st.try_assign([(b, b.head, False)]):
                res.conflicts.append(f"bond {b.name}: no stroke fits")
            else:
                res.steps.append(f"arbitrary stroke: {b.name}")
    res.strokes = {k: v for k, v in st.stroke.items() if v is not None}
    for el in graph.storage():
        ats = [st.at(b, el.name) for b in st.ports[el.name]]
        want = el.kind == "I"
        if all(a is want for a in ats):
            res.storage[el.name] = "integral"
        elif all(a is (not want) for a in ats):
            res.storage[el.name] = "derivative"
        else:
            res.storage[el.name] = "mixed"
    if apply:
        for n, b in graph.bonds.items():
            b.stroke = st.stroke[n]
    return res


__all__ = ["STORAGE", "CausalConflict", "CausalityResult", "assign_causality"]
