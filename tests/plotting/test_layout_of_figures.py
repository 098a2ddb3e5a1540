"""Every figure the report writes, rendered from small runs and checked for its layout: no
text outside the figure, no overlapping text boxes, no axis autoscaled to round-off
(tests/reference/figure_layout.py), and the content each fix promised (fixed spans, stroke
shading, path view, log errors without a floor, one angle scheme)."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.patches import Polygon, Rectangle

import hexadyn as hd
from hexadyn.analysis.table1 import table1_comparison
from hexadyn.control.closed_loop import default_circle, track
from hexadyn.control.plots import plot_errors, plot_inputs, plot_tracking, plot_voltages
from hexadyn.plotting.simulation import plot_compare, plot_energy, plot_result
from hexadyn.plotting.stability import plot_roots, plot_table1_ranks, plot_workspace_maps
from hexadyn.report.scenarios import PAPER
from hexadyn.simulation.scenarios import run_scenario
from reference.figure_layout import layout_problems


def assert_clean(fig):
    problems = layout_problems(fig)
    assert not problems, "\n".join(problems)


# ---------------------------------------------------------------------- the checker
def test_checker_finds_what_it_should():
    fig = Figure(figsize=(4, 3), layout="constrained")
    ax = fig.add_subplot()
    ax.plot([0, 1], [0, 1e-15])
    ax.text(0.5, 0.5, "one", transform=ax.transAxes)
    ax.text(0.51, 0.5, "two", transform=ax.transAxes)
    fig.text(0.98, 0.5, "a long label past the right edge")
    found = "\n".join(layout_problems(fig))
    assert "outside the figure" in found
    assert "'one'" in found and "'two'" in found and "overlap" in found
    assert "round-off" in found
    ok = Figure(figsize=(4, 3), layout="constrained")
    ok.add_subplot().plot([0, 1], [0, 1])
    assert layout_problems(ok) == []


# ---------------------------------------------------------------------- scenarios
@pytest.fixture(scope="module")
def runs():
    """Scenario 1 on yildiz2012 (tilts are round-off) and scenario 4 on the damped preset
    past its stroke (legs 4, 5 leave 450 mm at 2.32 s)."""
    m1 = hd.BondGraphModel(hd.preset("yildiz2012"))
    md = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    s1 = run_scenario(m1, 1, 0.4, n_points=41)
    s4 = run_scenario(md, 4, 2.6, n_points=53, stop_at_stroke=False)
    s4_plain = run_scenario(m1, 4, 0.4, n_points=41)
    return s1, s4, s4_plain


def _axes_named(fig, ylabel_start):
    return next(a for a in fig.get_axes() if a.get_ylabel().startswith(ylabel_start))


def test_result_figure_round_off_tilts(runs):
    s1, _, _ = runs
    fig = plot_result(s1, convention="paper", title="scenario 1, yildiz2012\n" + s1.message)
    assert_clean(fig)
    ang = _axes_named(fig, "angle")
    lo, hi = ang.get_ylim()
    assert hi - lo >= 2e-3  # a fixed minimum span, not 1e-15
    assert all("= 0 (≤ 1e-12)" in ln.get_label() for ln in ang.get_lines()[:3])


def test_result_figure_past_the_stroke(runs):
    _, s4, _ = runs
    assert s4.leg_lengths.max() > 0.450  # the run went past the stroke
    fig = plot_result(s4, convention="paper", title="scenario 4 " * 20 + "\n" + s4.message)
    assert_clean(fig)  # the long title is wrapped, not cut
    legs = fig.get_axes()[0]
    shaded = [p for p in legs.patches if isinstance(p, (Rectangle, Polygon))]
    assert shaded, "the region outside the stroke is shaded"
    labels = legs.get_legend_handles_labels()[1]
    assert any("the rig cannot go there" in s for s in labels)


def test_compare_figure(runs):
    s1, s4, s4_plain = runs
    for n, rs in ((1, [s1, s1]), (4, [s4_plain, s4])):
        fig = plot_compare(rs, ["a", "b"], convention="paper", reference=PAPER[n])
        fig.suptitle(f"scenario {n}")
        assert_clean(fig)
        for ax in fig.get_axes()[1:]:
            lo, hi = ax.get_ylim()
            assert hi - lo >= 2e-3
    labels = fig.get_axes()[0].get_legend_handles_labels()[1]
    assert any("could not go there" in s for s in labels)


def test_energy_figure(runs):
    fig = Figure(figsize=(6, 4), layout="constrained")
    plot_energy(runs[0], ax=fig.add_subplot())
    assert_clean(fig)


# ---------------------------------------------------------------------- closed loop
@pytest.fixture(scope="module")
def tracking():
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    return track(model, default_circle(model), "ctc", duration=0.4)


def test_tracking_figures(tracking):
    fig = plot_tracking(tracking, title="computed torque, 20 mm 0.5 Hz circle")
    assert_clean(fig)
    path = next(a for a in fig.get_axes() if a.get_title() == "path")
    assert (path.get_xlabel(), path.get_ylabel()) == ("x (mm)", "y (mm)")
    names = [a.get_ylabel() for a in fig.get_axes() if a is not path]
    assert names[3:] == ["A_x (rad)", "A_y (rad)", "A_z (rad)"]
    assert all("[" not in s for s in names)
    fig = plot_errors(tracking, title="tracking error", log=True)
    assert_clean(fig)
    for ax in fig.get_axes():
        lo, hi = ax.get_ylim()
        assert lo >= 1e-10 * hi  # no 1e-18 floor from the exact zero at t = 0
    fig = plot_voltages(tracking)
    assert_clean(fig)  # "t (s)" inside the figure
    assert fig.get_axes()[0].get_xlabel() == "t (s)"
    fig = plot_inputs(tracking, title="inputs")
    assert_clean(fig)
    assert fig.get_axes()[0].get_ylabel() == "input (V)"


# ---------------------------------------------------------------------- stability
@pytest.fixture(scope="module")
def table1():
    return table1_comparison(hd.BondGraphModel(hd.preset("yildiz2012")))


def test_roots_figure(table1):
    fig, art = plot_roots(table1, labels=[r.name for r in table1.rows], paper=True, full=True)
    assert_clean(fig)
    mech = fig.get_axes()[0]
    assert [t.get_text() for t in mech.get_yticklabels()][:2] == ["P1", "P2"]  # rows, not Im λ
    assert art["colorbar"] is None  # one colour for the model: nothing to tell apart


def test_table1_ranks_figure(table1):
    fig, ax = plot_table1_ranks(table1)
    assert_clean(fig)
    assert ax.get_xscale() == ax.get_yscale() == "log"
    labels = ax.get_legend_handles_labels()[1]
    assert "1:1" in labels and "±5 %" in labels and "rank 6" in labels


def test_scan_figures():
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    ax5 = np.linspace(-0.08, 0.08, 5)
    scan = hd.stability_grid(model, x=ax5, y=ax5, full=True)
    fig, art = plot_roots(
        scan,
        full=True,
        color_by=scan.full_max_real_part,
        color_label="largest Re λ of the full linearisation (1/s)",
    )
    assert_clean(fig)
    assert art["colorbar"].ax.get_ylabel().startswith("largest Re λ")
    fig, _ = plot_workspace_maps(scan)
    assert_clean(fig)
    scan2 = hd.stability_grid(model, x=ax5, gamma=np.radians([-2, 0, 2]), full=True)
    fig, (m1, _) = plot_workspace_maps(scan2)
    assert_clean(fig)
    assert m1.axes.get_ylabel() == "A_x (rad)"
    assert "gamma" not in m1.axes.get_title() and "upsilon" not in m1.axes.get_title()


# ---------------------------------------------------------------------- bond graphs
@pytest.fixture(scope="module")
def bond_values():
    from hexadyn.bondgraph.bond_values import evaluate
    from hexadyn.bondgraph.causality import assign_causality
    from hexadyn.bondgraph.stewart import stewart_graph

    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    home = model.platform.home
    x = model.state(home, twist=[0.05, -0.03, 0.02, 0.01, -0.02, 0.015])
    u = model.holding_voltages(home) + 0.1 * np.arange(6)

    def graph(view):
        g = stewart_graph(model, view)
        assign_causality(g)
        return g, evaluate(g, model, x, u)

    return graph


@pytest.mark.parametrize(
    "view", ["leg-motor", "full", pytest.param("reduced", marks=pytest.mark.slow), "mgy"]
)
def test_bond_graph_drawings(bond_values, view):
    """The report's views laid out by dot: no overlapping or clipped labels; text at 9 pt
    on a drawing of its own size (points), so readable without zooming."""
    from hexadyn.bondgraph.drawing import render
    from hexadyn.bondgraph.layout import have_dot

    if not have_dot():
        pytest.skip("Graphviz 'dot' is not installed (apt-get install graphviz)")
    g, values = bond_values(view)
    fig = render(g, values=values)
    assert_clean(fig)
    texts = [t for t in fig.findobj(lambda a: hasattr(a, "get_fontsize")) if t.get_text()]
    assert min(t.get_fontsize() for t in texts) >= 7.0
    labels = {t.get_gid(): t.get_text() for t in texts if t.get_gid()}
    if "element:G" in labels:
        assert r"$\dot{T}$" in labels["element:G"]  # Ṫ_I keeps its dot


@pytest.mark.parametrize(
    ("preset", "view"),
    [
        ("yildiz2012_ballscrew", "motor"),
        ("yildiz2012_ballscrew", "leg-motor"),
        ("hydraulic66", "motor"),
        ("hydraulic66", "leg-motor"),
    ],
)
def test_actuator_bond_graph_drawings(preset, view):
    """The actuators' sub-graphs with numbers at a moving state: no overlapping or
    clipped labels (docs/bondgraph.md, "Actuators in the views")."""
    from hexadyn.bondgraph.bond_values import evaluate
    from hexadyn.bondgraph.causality import assign_causality
    from hexadyn.bondgraph.drawing import render
    from hexadyn.bondgraph.layout import have_dot
    from hexadyn.bondgraph.stewart import stewart_graph

    if not have_dot():
        pytest.skip("Graphviz 'dot' is not installed (apt-get install graphviz)")
    model = hd.BondGraphModel(hd.preset(preset))
    hold = hd.hold_state(model)
    x = hold.x.copy()
    x[7:13] = [0.05, -0.03, 0.02, 0.01, -0.02, 0.015]
    g = stewart_graph(model, view)
    assign_causality(g)
    assert_clean(render(g, values=evaluate(g, model, x, hold.u)))


def test_bond_graph_without_dot_falls_back(bond_values, monkeypatch):
    import hexadyn.bondgraph.drawing as drawing
    from hexadyn.bondgraph.graph import BondGraphError
    from hexadyn.bondgraph.layout import dot_layout

    g, values = bond_values("mgy")
    monkeypatch.setattr(drawing, "have_dot", lambda: False)
    with pytest.warns(UserWarning, match="apt-get install graphviz"):
        fig = drawing.render(g, values=values)
    assert fig.get_axes()
    monkeypatch.setenv("PATH", "/nonexistent")
    with pytest.raises(BondGraphError, match="needs Graphviz's 'dot'"):
        dot_layout(g, lambda s, f: (10.0, 10.0), node_text={}, bond_text={}, xlabel_text={})
