"""The bond graph as data: structure counts, SCAP causality, rendering, CLI and bad input.

Numbers on the bonds (junction laws, power balances) are in test_bondgraph_numbers.py.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.bondgraph import BondGraph, BondGraphError, assign_causality
from hexadyn.bondgraph.drawing import render, render_all_views, save, spring_layout
from hexadyn.bondgraph.stewart import VIEWS, all_views, mechanism_graph, stewart_graph
from hexadyn.cli import main


@pytest.fixture(scope="module")
def plat():
    return hd.preset("yildiz2012")


@pytest.fixture(scope="module")
def model(plat):
    return hd.BondGraphModel(plat)


# ---------------------------------------------------------------------- structure counts
# Counts that follow from the graph's definition (errata "The bond graph"): per leg
# [Y08] Fig. 2 gives 4 MTFs (K^L_i[1..3], K^L_i[4..6], K^θ_i[1..3], K^θ_i[4..6]), two
# 0-junctions and two 1-junctions (L̇_i, θ̇_i); Fig. 6 adds I: m_u, I: I_b, R: R_L, R: R_θ;
# Fig. 9 adds two gravity Se; [Y12] Fig. 8 the motor: Se: V, 1 (i), I: La, R: Ra, GY: Kt.
# Platform: 1 (ω), 1 (ṫ), MGY: EJS, and I: I_P, I: m_p (unreduced) or I: Ĩ, MGY: G
# (reduced, Fig. 7), Se: m_p g.
#
# view: (elements, junctions, bonds, scalar bonds, {kind: count}, figure)
EXPECTED = {
    "leg-kinematic": (5, 6, 11, 27, {"MTF": 4, "MGY": 1, "0": 2, "1": 4}, "Fig. 2"),
    "leg": (11, 6, 17, 41, {"I": 4, "R": 2, "MTF": 4, "MGY": 1, "0": 2, "1": 4}, "Fig. 6"),
    "leg-motor": (
        16,
        7,
        25,
        55,
        {"Se": 4, "I": 2, "R": 3, "MTF": 4, "GY": 1, "MGY": 2, "0": 2, "1": 5},
        "Fig. 9",
    ),
    # 6 legs × (10 leg elements + 4 motor elements) + 4 platform elements
    "full": (
        88,
        32,
        130,
        258,
        {"Se": 19, "I": 20, "R": 18, "MTF": 24, "GY": 6, "MGY": 1, "0": 12, "1": 20},
        "Fig. 5",
    ),
    "reduced": (
        76,
        32,
        120,
        240,
        {"Se": 19, "I": 7, "R": 18, "MTF": 24, "GY": 6, "MGY": 2, "0": 12, "1": 20},
        "Fig. 7",
    ),
    "mgy": (9, 3, 12, 12, {"Se": 3, "I": 3, "MGY": 3, "1": 3}, "Fig. 8"),
    "motor": (4, 2, 5, 5, {"Se": 1, "I": 1, "R": 1, "GY": 1, "1": 2}, "[Y12] Fig. 8"),
}


@pytest.mark.parametrize("view", list(EXPECTED))
def test_view_counts_match_definition(plat, view):
    n_el, n_j, n_b, n_s, kinds, fig = EXPECTED[view]
    g = stewart_graph(plat, view)
    c = g.counts()
    assert (c["elements"], c["junctions"], c["bonds"], c["scalar_bonds"]) == (n_el, n_j, n_b, n_s)
    assert {k: v for k, v in c.items() if k in kinds or len(k) <= 3} == kinds
    assert fig in g.figure
    g.validate()


def test_per_leg_counts(plat):
    g = stewart_graph(plat, "full")
    for i in range(1, 7):
        leg = g.counts(f"leg {i}")
        assert {k: leg[k] for k in ("MTF", "I", "R", "Se", "0", "1")} == {
            "MTF": 4, "I": 2, "R": 2, "Se": 2, "0": 2, "1": 2,
        }  # fmt: skip
        assert (leg["elements"], leg["junctions"]) == (10, 4)
        # bonds touching the leg: 2 (1→0) + 4 (0→MTF) + 4 (MTF→platform) + 6 (I, R, Se)
        # + 1 (GY→1_L from its motor)
        assert leg["bonds"] == 17
        mot = g.counts(f"motor {i}")
        assert {k: mot[k] for k in ("Se", "I", "R", "GY", "1")} == {
            "Se": 1, "I": 1, "R": 1, "GY": 1, "1": 1,
        }  # fmt: skip
        assert mot["bonds"] == 5
        # leg i's MTF moduli are its Jacobian blocks
        mods = {e.name: e.modulation.description for e in g.of_kind("MTF") if e.group == f"leg {i}"}
        assert mods[f"KLw_{i}"].startswith(f"K^L_{i}[1..3]")
        assert mods[f"Ktht_{i}"].startswith(f"K^θ_{i}[4..6]")
    assert g.groups()[0] == "platform"


def test_modulation_functions_give_the_model_jacobians(model):
    from hexadyn.bondgraph.bond_values import context

    pose = hd.Pose.from_angles([0.01, -0.01, 0.41], [0.05, 0.02, -0.04])
    x = model.state(pose, [0.1, -0.2, 0.05, 0.01, 0.02, -0.03])
    c = context(model, x)
    g = stewart_graph(model, "full")
    KL = model.platform.jacobian(pose)
    Kth = model.platform.leg_angular_jacobian(pose)
    for k in range(6):
        i = k + 1
        w = g.elements[f"KLw_{i}"].modulation.func(c)
        t = g.elements[f"KLt_{i}"].modulation.func(c)
        np.testing.assert_allclose(np.hstack([w, t]), KL[k : k + 1], atol=1e-14)
        w = g.elements[f"Kthw_{i}"].modulation.func(c)
        t = g.elements[f"Ktht_{i}"].modulation.func(c)
        np.testing.assert_allclose(np.hstack([w, t]), Kth[k], atol=1e-14)


# ---------------------------------------------------------------------- causality (SCAP)
def test_scap_unreduced_has_derivative_causality_on_leg_inertias(plat):
    """[Y08] §IV.1: rigidly coupled leg inertias are dependent (derivative causality)."""
    g = stewart_graph(plat, "full")
    r = assign_causality(g)
    assert not r.conflicts
    assert sorted(r.derivative) == sorted([f"mu_{i}" for i in range(1, 7)] + [
        f"Ib_{i}" for i in range(1, 7)
    ])  # fmt: skip
    assert sorted(r.integral) == sorted(["I_P", "m_p"] + [f"La_{i}" for i in range(1, 7)])
    # 24 scalar leg storages are dependent; 6 independent mechanical ones remain (the twist)
    dims = {e.name: e.dim for e in g.storage()}
    assert sum(dims[n] for n in r.derivative) == 24
    assert dims["I_P"] + dims["m_p"] == 6
    # strokes written into the bonds: m_u_i receives its flow from the junction
    assert g.bonds["1_L_1->mu_1"].stroke == "1_L_1"
    assert g.bonds["1_w->I_P"].stroke == "I_P"
    assert all(b.stroke is not None for b in g.bonds.values())


def test_scap_result_does_not_depend_on_the_storage_order(plat):
    g = stewart_graph(plat, "full")
    names = [e.name for e in g.storage()]
    base = sorted(assign_causality(g).derivative)
    for order in (names[::-1], sorted(names), names[5:] + names[:5]):
        g.clear_causality()
        assert sorted(assign_causality(g, storage_order=order).derivative) == base
    with pytest.raises(BondGraphError, match="not storage elements"):
        assign_causality(g, storage_order=["RL_1"])


def test_scap_reduced_is_all_integral(plat):
    g = stewart_graph(plat, "reduced")
    r = assign_causality(g)
    assert r.all_integral and not r.derivative and not r.conflicts
    assert sorted(r.integral) == sorted(["I~"] + [f"La_{i}" for i in range(1, 7)])
    assert g.bonds["1_w->I~"].stroke == "I~" and g.bonds["1_t->I~"].stroke == "I~"


def test_scap_one_leg_views(plat):
    assert assign_causality(stewart_graph(plat, "leg")).derivative == ["mu_1", "Ib_1"]
    assert assign_causality(stewart_graph(plat, "leg-motor")).all_integral
    assert assign_causality(stewart_graph(plat, "mgy")).all_integral
    assert assign_causality(stewart_graph(plat, "motor")).all_integral
    assert assign_causality(stewart_graph(plat, "reduced", drive="force")).all_integral


def _chain(kinds_and_names, junction="1"):
    g = BondGraph("test")
    g.add(junction, "j", dim=1)
    for kind, name in kinds_and_names:
        g.add(kind, name, dim=1)
        if kind in ("Se", "Sf"):
            g.connect(name, "j")
        else:
            g.connect("j", name)
    return g


def test_scap_textbook_cases():
    # mass-spring-damper on one 1-junction: all integral
    r = assign_causality(_chain([("Se", "F"), ("I", "m"), ("C", "k"), ("R", "b")]))
    assert r.all_integral and sorted(r.integral) == ["k", "m"]
    assert r.strokes["F->j"] == "j"  # the source imposes the effort on the junction
    # two masses on one 1-junction: the second is dependent
    r = assign_causality(_chain([("Se", "F"), ("I", "m1"), ("I", "m2")]))
    assert r.derivative == ["m2"] and r.integral == ["m1"]
    # a flow source fixes the mass's velocity
    r = assign_causality(_chain([("Sf", "v"), ("I", "m")]))
    assert r.derivative == ["m"]
    # two capacitors on a 0-junction: one dependent
    r = assign_causality(_chain([("Sf", "q"), ("C", "c1"), ("C", "c2")], junction="0"))
    assert r.derivative == ["c2"]
    # two effort sources on one 0-junction: a causal conflict, reported
    r = assign_causality(_chain([("Se", "e1"), ("Se", "e2"), ("R", "r")], junction="0"))
    assert r.conflicts and not r.all_integral


def test_scap_through_transformer_and_gyrator():
    # Se → 1 (m1) → TF → 1 (m2): the TF couples the two velocities rigidly
    g = BondGraph("tf")
    for n in ("j1", "j2"):
        g.add("1", n, dim=1)
    g.add("Se", "F", dim=1)
    g.add("I", "m1", dim=1)
    g.add("I", "m2", dim=1)
    g.add("TF", "tf", flow_in="j1->tf", flow_out="tf->j2")
    g.connect("F", "j1")
    g.connect("j1", "m1")
    g.connect("j1", "tf")
    g.connect("tf", "j2")
    g.connect("j2", "m2")
    r = assign_causality(g)
    assert r.derivative == ["m2"]
    # the same with a gyrator: m2's velocity now follows m1's *effort*, both independent
    g.elements["tf"].kind = "GY"
    g.elements["tf"].flow_in = g.elements["tf"].flow_out = ""
    g.clear_causality()
    r = assign_causality(g)
    assert r.all_integral and sorted(r.integral) == ["m1", "m2"]
    assert r.strokes["j1->tf"] == "j1" and r.strokes["tf->j2"] == "j2"  # both away from GY


# ---------------------------------------------------------------------- data-structure checks
def test_structure_errors():
    g = BondGraph()
    g.add("1", "j", dim=3)
    g.add("I", "m", dim=1)
    with pytest.raises(BondGraphError, match="dimension"):
        g.connect("j", "m")
    with pytest.raises(BondGraphError, match="duplicate element"):
        g.add("I", "m", dim=1)
    with pytest.raises(BondGraphError, match="unknown element kind"):
        g.add("Q", "q")
    with pytest.raises(BondGraphError, match="no element named"):
        g.connect("j", "nothing")
    with pytest.raises(BondGraphError, match="not in"):
        g.add("I", "m4", dim=4)
    g.add("I", "m3", dim=3)
    g.add("R", "r3", dim=3)
    g.connect("j", "m3")
    g.connect("j", "r3")
    with pytest.raises(BondGraphError, match="has no bond"):
        g.validate()  # m has no bond
    h = BondGraph()
    h.add("1", "a", dim=1)
    h.add("1", "b", dim=1)
    h.add("MTF", "t", flow_in="x", flow_out="y")
    h.connect("a", "t")
    h.connect("t", "b")
    for n in ("a", "b"):
        h.add("R", f"r_{n}", dim=1)
        h.connect(n, f"r_{n}")
    with pytest.raises(BondGraphError, match="flow_in/flow_out"):
        h.validate()


def test_subgraph_marks_cut_junctions_partial(plat):
    g = stewart_graph(plat, "full")
    sub = g.subgraph(["1_L_1", "mu_1", "RL_1"])
    assert sub.elements["1_L_1"].partial and len(sub.bonds) == 2
    with pytest.raises(BondGraphError, match="unknown elements"):
        g.subgraph(["nope"])


# ---------------------------------------------------------------------- views: bad input
def test_views_a_mechanism_lacks(plat, model):
    with pytest.raises(BondGraphError, match="force-driven"):
        stewart_graph(plat, "motor", drive="force")
    with pytest.raises(BondGraphError, match="force-driven"):
        stewart_graph(model, "leg-motor", drive="force")
    with pytest.raises(BondGraphError, match="UPS legs.*'pss'"):
        stewart_graph(hd.preset("liu2012"), "full")
    with pytest.raises(BondGraphError, match="unknown view 'side'"):
        stewart_graph(plat, "side")
    with pytest.raises(BondGraphError, match="leg must be 1…6, got 7"):
        stewart_graph(plat, "leg", leg=7)
    with pytest.raises(BondGraphError, match="drive must be"):
        mechanism_graph(plat, drive="hydraulic")
    with pytest.raises(BondGraphError, match="expected a hexadyn.Platform"):
        stewart_graph(42, "full")
    assert "motor" not in all_views(plat, drive="force")
    f = stewart_graph(plat, "full", drive="force")
    assert "F_3" in f.elements and "GY_3" not in f.elements


# ---------------------------------------------------------------------- rendering
def _svg_ids(path):
    root = ET.parse(path).getroot()
    assert root.tag.endswith("svg")
    return [e.get("id") for e in root.iter() if e.get("id")]


def test_render_every_view_to_valid_svg_and_png(model, tmp_path):
    x = model.state(model.platform.home, [0.05, -0.02, 0.01, 0.01, 0.0, 0.02])
    paths = render_all_views(model, tmp_path, x=x)
    assert len(paths) == 2 * len(VIEWS)
    for view in VIEWS:
        svg = tmp_path / f"bondgraph_{view}.svg"
        ids = _svg_ids(svg)
        assert len(ids) == len(set(ids)), "SVG ids must be unique"
        g = stewart_graph(model, view)
        assert {f"element:{n}" for n in g.elements} <= set(ids)
        assert {f"bond:{n}" for n in g.bonds} <= set(ids)
        texts = [e.text for e in ET.parse(svg).getroot().iter() if e.text]
        assert any(t.startswith("e ") for t in texts)  # effort annotations are text
        png = (tmp_path / f"bondgraph_{view}.png").read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n"


def test_render_on_given_axes_and_spring_layout(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    g = _chain([("Se", "F"), ("I", "m"), ("R", "b")])
    spring_layout(g)
    assert all(e.pos is not None for e in g.elements.values())
    assign_causality(g)
    fig, ax = plt.subplots()
    try:
        out = render(g, ax=ax)
        assert out is fig
        p = save(fig, tmp_path / "chain.svg")
        assert {"element:m", "bond:j->m"} <= set(_svg_ids(p))
        with pytest.raises(BondGraphError, match=r"\.svg, \.png or \.pdf"):
            save(fig, tmp_path / "chain.gif")
    finally:
        plt.close(fig)


# ---------------------------------------------------------------------- CLI
def test_cli_bondgraph(tmp_path, capsys):
    out = tmp_path / "full.svg"
    rc = main(["bondgraph", "yildiz2012", "--view", "leg-motor", "--state", "random:4",
               "--out", str(out), "--png"])  # fmt: skip
    text = capsys.readouterr().out
    assert rc == 0, text
    assert "16 elements, 7 junctions, 25 bonds" in text
    assert "integral: 2; derivative: 0" in text
    assert out.exists() and out.with_suffix(".png").exists()
    ET.parse(out)
    rc = main(["bondgraph", "yildiz2012", "--view", "full", "--out", str(tmp_path / "f.svg")])
    assert rc == 0
    assert "derivative: 12" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--view", "motor", "--drive", "force"], "force-driven"),
        (["--state", "1,2,3"], "expected 19 numbers, got 3"),
        (["--state", ",".join(["nan"] * 19)], "non-finite"),
        (["--state", "rest", "--input", "1,2"], "expected 6 numbers"),
        (["--state", "random:x"], "seed must be an integer"),
        (["--out", "g.gif"], ".svg, .png or .pdf"),
    ],
)
def test_cli_bad_input_one_line(tmp_path, capsys, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    rc = main(["bondgraph", "yildiz2012", *args])
    err = capsys.readouterr().err
    assert rc == 2
    assert message in err and err.count("\n") == 1


def test_cli_state_file_and_structure_only_views(model, tmp_path, capsys):
    x = model.state(model.platform.home, [0.02, 0.0, -0.01, 0.0, 0.01, 0.0])
    np.save(tmp_path / "x.npy", x)
    np.savetxt(tmp_path / "x.txt", x)
    for f in ("x.npy", "x.txt"):
        out = tmp_path / f"{f}.svg"
        assert main(["bondgraph", "yildiz2012", "--view", "reduced", "--state",
                     str(tmp_path / f), "--out", str(out)]) == 0  # fmt: skip
        assert "worst junction/two-port/power residual" in capsys.readouterr().out
    np.savetxt(tmp_path / "short.txt", x[:10])
    assert main(["bondgraph", "yildiz2012", "--state", str(tmp_path / "short.txt")]) == 2
    assert "expected 19 finite numbers, got 10" in capsys.readouterr().err
    # a Platform alone (no model) draws the structure
    paths = render_all_views(model.platform, tmp_path / "s", formats=("svg",), views=["mgy"])
    assert [p.name for p in paths] == ["bondgraph_mgy.svg"]


def test_cli_pss_platform_and_unknown_view(capsys):
    assert main(["bondgraph", "liu2012", "--view", "leg"]) == 2
    assert "UPS legs" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:  # argparse's own one-line error
        main(["bondgraph", "yildiz2012", "--view", "side"])
    assert exc.value.code == 2
    assert "invalid choice: 'side'" in capsys.readouterr().err


def test_docs_table_matches_code(plat):
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "bondgraph.md").read_text("utf-8")
    rows = {}
    for line in text.splitlines():
        if line.startswith("| `"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            if len(cells) == 8:
                rows[cells[0].strip("`")] = cells
    assert set(rows) == set(VIEWS)
    for view, cells in rows.items():
        g = stewart_graph(plat, view)
        c = g.counts()
        r = assign_causality(g)
        assert cells[1] == VIEWS[view].figure
        assert [int(v) for v in cells[2:6]] == [
            c["elements"], c["junctions"], c["bonds"], c["scalar_bonds"],
        ]  # fmt: skip
        kinds = ", ".join(
            f"{k} {c[k]}"
            for k in ("Se", "Sf", "I", "C", "R", "TF", "MTF", "GY", "MGY", "0", "1")
            if k in c
        )
        assert cells[6] == kinds
        assert cells[7] == f"{len(r.integral)} / {len(r.derivative)}"


def test_docs_example_runs(tmp_path, monkeypatch):
    """The python block of docs/bondgraph.md runs as written."""
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "bondgraph.md").read_text("utf-8")
    code = text.split("```python\n", 1)[1].split("```", 1)[0]
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "docs/bondgraph.md", "exec"), {})
    assert (tmp_path / "full.svg").exists()
