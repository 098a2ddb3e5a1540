"""Stability figures (roots like [Y12] Fig. 11, workspace maps) and ``hexadyn eig``."""

from __future__ import annotations

import csv

import matplotlib.pyplot as plt
import numpy as np
import pytest

import hexadyn as hd
from hexadyn.analysis import stability as st
from hexadyn.cli import main
from hexadyn.cli.eig_cmd import parse_grid
from hexadyn.errors import ConfigError, HexadynError
from hexadyn.plotting import stability as sp


@pytest.fixture(scope="module")
def grid(model):
    return hd.stability_grid(
        model, x=np.linspace(-0.1, 0.1, 11), y=np.linspace(-0.1, 0.1, 9), full=True
    )


def test_plot_roots_two_clusters(model):
    comp = st.table1_comparison(model)
    fig, art = sp.plot_roots(comp, labels=list(st.TABLE1_NAMES), paper=True, full=True)
    am, ae = fig.axes[:2]
    # each panel's x-range holds its own cluster
    assert am.get_xlim()[0] > -40 and am.get_xlim()[1] > 4.0  # unstable pose roots visible
    assert ae.get_xlim()[0] < -6660 and ae.get_xlim()[1] > -6640
    assert len(art["mechanical"]) == 14 and len(art["electrical"]) == 14
    assert len(art["paper"]) == 2 and len(art["full"]) == 14
    off = np.concatenate([c.get_offsets()[:, 0] for c in art["mechanical"]])
    np.testing.assert_allclose(np.sort(off), np.sort(comp.scan.mechanical_eigenvalues.real.ravel()))
    plt.close(fig)


def test_plot_roots_into_given_axes_and_arrays(model):
    fig, axes = plt.subplots(1, 2)
    res = hd.eigen_analysis(model, [0.0, 0.0, 0.45])
    f2, art = sp.plot_roots(res, ax=axes)
    assert f2 is fig and len(art["mechanical"]) == 1
    f3, _ = sp.plot_roots(np.stack([res.phi_eigenvalues] * 3))
    with pytest.raises(HexadynError):
        sp.plot_roots(np.zeros((2, 5)))
    with pytest.raises(HexadynError, match="pair"):
        sp.plot_roots(res, ax=[axes[0]])
    plt.close(fig)
    plt.close(f3)


def test_workspace_maps(grid):
    fig, (m1, m2) = sp.plot_workspace_maps(grid)
    a1 = m1.get_array()
    assert a1.shape == (9, 11) or a1.size == 99
    # the full map shows the open-loop instability everywhere in the slice
    assert float(np.ma.min(m2.get_array())) > 0
    assert float(np.ma.max(m1.get_array())) < 0
    assert np.ma.count_masked(m1.get_array()) > 0  # corners outside the workspace
    plt.close(fig)
    mesh = sp.plot_stability_map(grid, "slowest_mechanical", axes=("y", "x"))
    assert mesh.get_array().size == 99
    plt.close(mesh.figure)
    with pytest.raises(HexadynError, match="grid scan"):
        sp.plot_stability_map(hd.stability_scan(grid.model, hd.table1_points()))


def test_map_values_sit_at_the_right_grid_cells(grid):
    mesh = sp.plot_stability_map(grid, "slowest_mechanical", colorbar=False)
    vals = np.ma.masked_invalid(np.ma.filled(mesh.get_array().reshape(9, 11), np.nan))
    # pcolormesh rows are y, columns x: check one pose against its own analysis
    j, i = 4, 7  # y index, x index
    x, y = grid.grid["x"][i], grid.grid["y"][j]
    res = hd.eigen_analysis(grid.model, [x, y, 0.4])
    assert vals[j, i] == pytest.approx(res.slowest_mechanical, rel=1e-10)
    plt.close(mesh.figure)


def test_parse_grid():
    g = parse_grid("x=-0.1:0.1:5, z=0.4, gamma=-5:5:3")
    np.testing.assert_allclose(g["x"], np.linspace(-0.1, 0.1, 5))
    np.testing.assert_allclose(g["z"], [0.4])
    np.testing.assert_allclose(g["gamma"], [-5.0, 0.0, 5.0])
    for bad, match in [
        ("q=1", "expected one of"),
        ("x=1:2", "start:stop:count"),
        ("x=a", "not a number"),
        ("x=0:1:2.5", "integer"),
        ("x=1,x=2", "twice"),
        ("", "empty"),
    ]:
        with pytest.raises(ConfigError, match=match):
            parse_grid(bad)


def test_cli_eig_table1(capsys, tmp_path):
    assert main(["eig", "yildiz2012", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "P5" in out and "paper" in out and "log" in out and "saddle" in out
    assert "rms log(model/paper) = 0.03" in out
    for f in ("table1.csv", "table1_eigenvalues.csv", "roots.png"):
        assert (tmp_path / f).stat().st_size > 0
    rows = list(csv.DictReader((tmp_path / "table1.csv").open()))
    assert len(rows) == 168


def test_cli_eig_grid_and_pose(capsys, tmp_path):
    code = main(["eig", "yildiz2012", "--grid", "x=-0.1:0.1:7,z=0.34:0.46:6", "--out",
                 str(tmp_path), "--no-progress"])  # fmt: skip
    assert code == 0
    out = capsys.readouterr().out
    assert "grid poses lie in the workspace" in out and "saddle" in out
    for f in ("scan.csv", "roots.png", "map.png"):
        assert (tmp_path / f).stat().st_size > 0
    assert main(["eig", "yildiz2012", "--pose", "0.01,0,0.42,2,0,5"]) == 0
    out = capsys.readouterr().out
    assert "NOT stable" in out and "pose is frozen" in out


@pytest.mark.parametrize(
    "argv, match",
    [
        (["eig", "yildiz2012", "--grid", "x=1:2"], "start:stop:count"),
        (["eig", "yildiz2012", "--grid", "z=1.0", "--no-progress"], "no pose"),
        (["eig", "yildiz2012", "--pose", "0,0"], "3 or 6"),
        (["eig", "nonesuch"], "unknown preset"),
    ],
)
def test_cli_eig_errors(capsys, argv, match):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and match in err[0]


def test_report_section(tmp_path):
    text = st.report_section(tmp_path)
    assert text.startswith("## Stability")
    assert "pose is frozen" in text and "saddle" in text and "P14" in text
    for f in ("stability_roots.png", "stability_map_xy.png", "stability_map_xz.png",
              "stability_table1.csv"):  # fmt: skip
        assert (tmp_path / f).stat().st_size > 0
        assert f in text
    plt.close("all")
