"""The bond-graph section of ``hexadyn reproduce`` (registered in
:data:`hexadyn.report.document.REPORT_SECTIONS`).

It draws the views of [Y08] Figs. 2–9 / [Y12] Figs. 3–9 from the model's structure, runs
SCAP on the unreduced and the reduced graph (the papers' §IV.1 argument: derivative
causality on the rigidly coupled leg inertias, none after the reduction to Ĩ and G), and
evaluates every bond at a moving state to show the junction laws and the power balance.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

#: views drawn in the report (file names bondgraph_<view>.svg; vector drawings, ~4× faster
#: to write than PNG: 1.3 s against 5.2 s for the four views with both formats)
REPORT_VIEWS = ("leg-motor", "full", "reduced", "mgy")


def report_section(out_dir: Path, preset: str = "yildiz2012") -> str:
    """Write the diagrams into ``out_dir/bondgraph`` and return the Markdown section."""
    import hexadyn as hd
    from hexadyn.bondgraph.bond_values import evaluate
    from hexadyn.bondgraph.causality import assign_causality
    from hexadyn.bondgraph.drawing import render_all_views
    from hexadyn.bondgraph.stewart import stewart_graph

    model = hd.BondGraphModel(hd.preset(preset))
    home = model.platform.home
    x = model.state(home, twist=[0.05, -0.03, 0.02, 0.01, -0.02, 0.015])
    u = model.holding_voltages(home) + 0.1 * np.arange(6)
    sub = Path(out_dir) / "bondgraph"
    paths = render_all_views(model, sub, x=x, u=u, formats=("svg",), views=REPORT_VIEWS)

    unreduced = assign_causality(stewart_graph(model, "full"))
    reduced = assign_causality(stewart_graph(model, "reduced"))
    worst = {}
    for view in ("full", "reduced"):
        worst[view] = evaluate(stewart_graph(model, view), model, x, u).worst()

    lines = [
        "## The bond graph ([Y08] Figs. 2–9, [Y12] Figs. 3–9)",
        "",
        "Generated from the model's structure (`hexadyn.bondgraph`), not drawn by hand. "
        "Sequential causality assignment (SCAP) on the unreduced graph puts "
        f"**{len(unreduced.derivative)} storage elements in derivative causality** "
        f"({', '.join(unreduced.derivative)}): the leg inertias are rigidly coupled to the "
        "platform's (the papers' §IV.1). After reducing them to the virtual inertia Ĩ and "
        "the gyristor G at the independent velocity ports, "
        + (
            "**every storage element has integral causality**"
            if reduced.all_integral
            else f"derivative causality remains on {', '.join(reduced.derivative)}"
        )
        + f" ({', '.join(reduced.integral)}).",
        "",
        "Efforts and flows on every bond at a moving state (ω, ṫ ≠ 0, voltages off the "
        "holding values): worst relative residual of the junction laws and power balances "
        + ", ".join(f"{v}: {w:.1e}" for v, w in worst.items())
        + ".",
        "",
    ]
    for view in REPORT_VIEWS:
        svg = sub / f"bondgraph_{view}.svg"
        if svg in paths:
            lines += [f"![bond graph, view {view}](bondgraph/{svg.name})", ""]
    return "\n".join(lines)
