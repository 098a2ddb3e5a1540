"""Stability figures (hexadyn.plotting.stability): roots like [Y12] Fig. 11, workspace maps."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest

import hexadyn as hd
from hexadyn.analysis import table1 as t1
from hexadyn.errors import HexadynError, ParameterError, StateError
from hexadyn.plotting import stability as sp


@pytest.fixture(scope="module")
def grid(model):
    return hd.stability_grid(
        model, x=np.linspace(-0.1, 0.1, 11), y=np.linspace(-0.1, 0.1, 9), full=True
    )


def test_plot_roots_two_clusters(model):
    comp = t1.table1_comparison(model)
    fig, art = sp.plot_roots(comp, labels=list(t1.TABLE1_NAMES), paper=True, full=True)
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


def test_stability_plots_raise_specific_error_classes(model):
    with pytest.raises(StateError, match=r"plot_roots takes .* got \(1, 5\)"):
        sp.plot_roots(np.zeros(5, dtype=complex))
    scan = hd.stability_scan(model, model.platform.home)
    with pytest.raises(ParameterError, match="plot_stability_map needs a grid scan"):
        sp.plot_stability_map(scan, "slowest_mechanical")
