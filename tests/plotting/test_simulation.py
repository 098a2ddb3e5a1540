"""Plotting: the papers' Fig. 14–17 layout; ax= in, artists/figures out; no pyplot state."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure

import hexadyn as hd
from hexadyn.plotting import simulation as plotting
from hexadyn.simulation.driver import simulate
from hexadyn.simulation.scenarios import initial_state, scenario


@pytest.fixture(scope="module")
def result():
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    return simulate(model, initial_state(model), scenario(2).inputs, 0.3, n_points=31)


def test_plot_result_layout(result):
    before = plt.get_fignums()
    fig = result.plot()
    assert isinstance(fig, Figure)
    assert plt.get_fignums() == before  # not registered with pyplot
    axes = fig.get_axes()
    assert len(axes) == 5
    labels = [ax.get_ylabel() for ax in axes]
    assert labels[0] == "leg length (mm)"
    assert labels[1] == "displacement (mm)"
    assert labels[2].startswith("angle (rad, xyz")
    assert labels[3] == "current (A)" and labels[4] == "voltage (V)"
    legs = axes[0].get_lines()[:6]
    np.testing.assert_allclose(legs[0].get_ydata(), 1e3 * result.leg_lengths[:, 0])
    assert [ln.get_label() for ln in legs] == [f"L{i}" for i in range(1, 7)]
    # paper convention on request
    fig2 = plotting.plot_result(result, convention="paper")
    ang = fig2.get_axes()[2].get_lines()[0].get_ydata()
    np.testing.assert_allclose(ang, result.angles("paper")[:, 0])


def test_functions_draw_into_given_axes(result):
    fig = Figure()
    ax = fig.add_subplot()
    for fn, n in (
        (plotting.plot_leg_lengths, 6),
        (plotting.plot_position, 3),
        (plotting.plot_angles, 3),
        (plotting.plot_currents, 6),
        (plotting.plot_inputs, 6),
        (plotting.plot_energy, 4),
    ):
        ax.clear()
        lines = fn(result, ax=ax)
        assert len(lines) == n and all(ln.axes is ax for ln in lines)
    fig3 = plotting.plot_compare([result, result], ["a", "b"], reference={"dz": 0.027, "A_x": None})
    assert len(fig3.get_axes()) == 3


def test_png_written(result, tmp_path):
    fig = result.plot()
    fig.savefig(tmp_path / "r.png", dpi=50)
    assert (tmp_path / "r.png").stat().st_size > 1000
