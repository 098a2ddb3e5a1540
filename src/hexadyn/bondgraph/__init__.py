"""The model's vector bond graph as an inspectable object ([Y08] Figs. 2–9, [Y12] Figs. 3–9).

* :mod:`.graph` — the data structure: :class:`BondGraph`, :class:`Element`, :class:`Bond`;
* :mod:`.causality` — sequential causality assignment (SCAP), :func:`assign_causality`;
* :mod:`.derivation` — state equations from the graph, :func:`derive` (compiled:
  :mod:`.derive_kernels`; element laws: :mod:`.laws`);
* :mod:`.stewart` — the Stewart platform's graphs (views) built from a Platform's structure;
* :mod:`.evaluate` — efforts and flows on every bond from the dynamic model, junction laws
  and the power balance;
* :mod:`.render` — pure-matplotlib drawings (SVG/PNG), :func:`render_all_views`.
"""

from hexadyn.bondgraph.bond_values import BondValues, evaluate
from hexadyn.bondgraph.causality import CausalConflict, CausalityResult, assign_causality
from hexadyn.bondgraph.derivation import DerivedModel, derive
from hexadyn.bondgraph.drawing import render, render_all_views, render_view, save
from hexadyn.bondgraph.graph import Bond, BondGraph, BondGraphError, Element, Modulation
from hexadyn.bondgraph.stewart import VIEWS, all_views, mechanism_graph, mgy_graph, stewart_graph

__all__ = [
    "VIEWS",
    "Bond",
    "BondGraph",
    "BondGraphError",
    "BondValues",
    "CausalConflict",
    "CausalityResult",
    "DerivedModel",
    "Element",
    "Modulation",
    "all_views",
    "assign_causality",
    "derive",
    "evaluate",
    "mechanism_graph",
    "mgy_graph",
    "render",
    "render_all_views",
    "render_view",
    "save",
    "stewart_graph",
]
