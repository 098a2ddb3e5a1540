"""The model's vector bond graph as an inspectable object ([Y08] Figs. 2–9, [Y12] Figs. 3–9).

* :mod:`.graph` — the data structure: :class:`BondGraph`, :class:`Element`, :class:`Bond`;
* :mod:`.causality` — sequential causality assignment (SCAP), :func:`assign_causality`;
* :mod:`.stewart` — the Stewart platform's graphs (views) built from a Platform's structure;
* :mod:`.evaluate` — efforts and flows on every bond from the dynamic model, junction laws
  and the power balance;
* :mod:`.render` — pure-matplotlib drawings (SVG/PNG), :func:`render_all_views`.
"""

from .causality import CausalConflict, CausalityResult, assign_causality
from .graph import Bond, BondGraph, BondGraphError, Element, Modulation

__all__ = [
    "Bond",
    "BondGraph",
    "BondGraphError",
    "CausalConflict",
    "CausalityResult",
    "Element",
    "Modulation",
    "assign_causality",
]
