"""Figures of study results: one axis per column, labels with units, failed samples apart."""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from hexadyn.errors import ConfigError
from hexadyn.plotting.studies import plot_histograms, plot_pairs, plot_scatter


@pytest.fixture
def results():
    rng = np.random.default_rng(0)
    m_p = rng.normal(1.387, 0.1, 500)
    kt = rng.uniform(10, 12, 500)
    err = 1e-3 * np.abs(m_p - 1.387) * 10 + 1e-4 * np.abs(kt - 11)
    return pd.DataFrame({"m_p": m_p, "Kt": kt, "max_error": err, "peak_voltage": 9 + kt / 12,
                         "passed": err < 1e-3, "status": "ok", "message": ""})  # fmt: skip


def test_histograms_scatter_pairs(results, tmp_path):
    fig = plot_histograms(results)
    assert [a.get_xlabel() for a in fig.axes if a.get_visible()] == [
        "max_error [m]", "peak_voltage [V]"]  # fmt: skip
    fig.savefig(tmp_path / "hist.png")
    fig2 = plot_scatter(results, "max_error")
    assert [a.get_xlabel() for a in fig2.axes] == ["m_p", "Kt"]
    assert all(len(a.collections) == 2 for a in fig2.axes)  # passed and failed apart
    fig2.savefig(tmp_path / "scatter.png")
    fig3 = plot_pairs(results, ["m_p", "Kt", "max_error"])
    assert sum(a.get_visible() for a in fig3.axes) == 6
    fig3.savefig(tmp_path / "pairs.png")
    plt.close("all")
    with pytest.raises(ConfigError, match="no column 'nope'"):
        plot_scatter(results, "nope")
