"""Analyses of study results: Sobol indices against analytic values (Ishigami, a linear
model), the failure probability against the binomial distribution, the summary table."""

import numpy as np
import pandas as pd
import pytest
from SALib.sample import sobol as salib_sobol
from SALib.test_functions import Ishigami

import hexadyn as hd
from hexadyn.errors import ConfigError
from hexadyn.studies.analysis import failure_probability, sobol_indices, summary_table


def _ishigami_analytic(a=7.0, b=0.1):
    """First- and total-order indices of Y = sin x1 + a sin² x2 + b x3⁴ sin x1, x ~ U(-π, π)
    (Ishigami & Homma 1990; Saltelli et al. 2008, §4.7)."""
    v1 = 0.5 * (1 + b * np.pi**4 / 5) ** 2
    v2 = a**2 / 8
    v13 = b**2 * np.pi**8 * (1 / 18 - 1 / 50)
    var = v1 + v2 + v13
    return np.array([v1, v2, 0.0]) / var, np.array([v1 + v13, v2, v13]) / var


def test_ishigami_indices_at_n_2_14():
    problem = {"num_vars": 3, "names": ["x1", "x2", "x3"], "bounds": [[-np.pi, np.pi]] * 3}
    x = salib_sobol.sample(problem, 2**14, seed=1)
    df = pd.DataFrame({"y": Ishigami.evaluate(x)})
    s = sobol_indices(df, "y", problem=problem)
    s1, st = _ishigami_analytic()
    assert np.max(np.abs(s["S1"].to_numpy() - s1)) < 0.02
    assert np.max(np.abs(s["ST"].to_numpy() - st)) < 0.02


def test_linear_model_indices():
    """Y = 1 x1 + 2 x2 + 0 x3, x ~ U(0, 1): S_i = a_i² / Σ a² (no interactions, S1 = ST)."""
    problem = {"num_vars": 3, "names": ["a", "b", "c"], "bounds": [[0.0, 1.0]] * 3}
    x = salib_sobol.sample(problem, 2**11, seed=2)
    df = pd.DataFrame({"y": x @ np.array([1.0, 2.0, 0.0])})
    s = sobol_indices(df, "y", problem=problem)
    np.testing.assert_allclose(s["S1"], [0.2, 0.8, 0.0], atol=0.02)
    np.testing.assert_allclose(s["ST"], [0.2, 0.8, 0.0], atol=0.02)


def test_saltelli_study_end_to_end(tmp_path):
    """A Saltelli stability study: N (2D + 2) samples, the SALib problem read back from the
    results folder's record, indices for both inputs."""
    study = hd.Study(
        rig="yildiz2012", task={"kind": "stability"}, method="saltelli", samples=64,
        vary=[hd.studies.Vary("z", low=0.38, high=0.42), hd.studies.Vary("x", low=-0.02, high=0.02)],
        metrics=("max_real_part",),
    )  # fmt: skip
    df = hd.run_study(study, out=tmp_path / "s", workers=1, progress=False, log=lambda t: None)
    assert len(df) == 64 * 6
    s = sobol_indices(df, "max_real_part")
    assert list(s.index) == ["z", "x"] and np.all(np.isfinite(s.to_numpy()))
    with pytest.raises(ConfigError, match="method = 'saltelli'"):
        sobol_indices(pd.DataFrame({"y": [1.0]}), "y")


def test_failure_probability_interval():
    failed = np.r_[np.ones(30, bool), np.zeros(970, bool)]
    fp = failure_probability(pd.DataFrame({"passed": ~failed}))
    assert fp.failures == 30 and fp.samples == 1000 and fp.probability == 0.03
    from scipy.stats import beta  # Clopper-Pearson from the beta distribution

    assert fp.low == pytest.approx(beta.ppf(0.025, 30, 971), rel=1e-9)
    assert fp.high == pytest.approx(beta.ppf(0.975, 31, 970), rel=1e-9)
    with pytest.raises(ConfigError, match="no \\[limits\\]"):
        failure_probability(pd.DataFrame({"x": [1.0]}))


def test_summary_table_lists_values_and_status():
    df = pd.DataFrame({"m_p": [1.0, 2.0, 3.0], "max_error": [1e-3, 2e-3, np.nan],
                       "passed": [True, False, False], "status": ["ok", "ok", "error"],
                       "message": ["", "", "boom"]})  # fmt: skip
    text = summary_table(df)
    assert "m_p" in text and "max_error" in text and "status: ok 2, error 1" in text
    assert "failure probability 0.6667 (2 of 3)" in text
