"""The simulation figure (hexadyn.simulation.result_plot): a run that holds its pose shows
its signals at a readable span, not zoomed into round-off."""

from __future__ import annotations

import numpy as np

import hexadyn as hd
from hexadyn.simulation.result_plot import plot_result


def test_a_held_pose_is_not_zoomed_into_round_off():
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    home = model.platform.home
    res = hd.simulate(model, model.state(home), model.holding_voltages(home), 0.2, n_points=21)
    assert np.ptp(res.position, axis=0).max() < 1e-12  # it holds: only round-off moves
    fig = plot_result(res)
    axes = {ax.get_ylabel(): ax for ax in fig.axes}
    spans = {k: np.diff(ax.get_ylim())[0] for k, ax in axes.items()}
    assert spans["displacement (mm)"] >= 1e-3 * (1 - 1e-12)
    assert spans["angle (rad, xyz convention)"] >= 1e-6 * (1 - 1e-12)
    assert spans["current (A)"] >= 1e-3 * res.currents.max() * (1 - 1e-9)
    for ax in fig.axes:
        assert ax.yaxis.get_major_formatter().get_offset() == ""
    # a moving run keeps its own autoscaled span
    moving = hd.simulate(model, model.state(home), hd.scenario(1).voltages, 0.2, n_points=21)
    ax = {a.get_ylabel(): a for a in plot_result(moving).axes}["displacement (mm)"]
    assert np.diff(ax.get_ylim())[0] > 1.0
