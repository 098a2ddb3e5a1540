"""Analyses of a study's results (the DataFrame of :func:`~hexadyn.studies.store.load_study`).

* :func:`summary_table` — count, mean, std, quantiles of every metric over the "ok" samples,
  and the status counts;
* :func:`failure_probability` — the Monte Carlo estimate P(fail) = k/n with its exact
  (Clopper–Pearson) confidence interval (``scipy.stats.binomtest``);
* :func:`sobol_indices` — first- and total-order Sobol indices of a metric from a Saltelli
  study (``method = "saltelli"``), by SALib's estimator (Saltelli 2002, Jansen 1999;
  ``SALib.analyze.sobol``), with bootstrap confidence intervals.

The figures (histograms, metric-against-parameter scatter and pair plots) are in
:mod:`hexadyn.plotting.studies`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from hexadyn.errors import ConfigError
from hexadyn.studies.metrics import METRICS

__all__ = [
    "FailureProbability",
    "failure_probability",
    "metric_columns",
    "sobol_indices",
    "summary_table",
]

#: the bookkeeping columns of a results frame (everything else: varied values, metrics)
STATUS_COLUMNS = ("passed", "status", "message")


def metric_columns(df: Any) -> list[str]:
    """The metric columns of a results frame (in :data:`~hexadyn.studies.metrics.METRICS`)."""
    return [c for c in df.columns if c in METRICS]


def varied_columns(df: Any) -> list[str]:
    """The varied-value columns of a results frame."""
    return [c for c in df.columns if c not in METRICS and c not in STATUS_COLUMNS]


def summary_table(df: Any) -> str:
    """A plain-text table: per varied value and metric over the samples with status "ok",
    count, mean, std, min, 5 %, median, 95 %, max (SI units, :data:`METRICS`); then the
    status counts and, with limits, the pass rate."""
    ok = df[df["status"] == "ok"] if "status" in df else df
    cols = varied_columns(df) + metric_columns(df)
    head = f"{'column':>24} {'unit':>5} {'n':>6} {'mean':>11} {'std':>10} {'min':>11} "
    head += f"{'5%':>11} {'median':>11} {'95%':>11} {'max':>11}"
    lines = [head]
    for c in cols:
        v = ok[c].to_numpy(dtype=float)
        v = v[np.isfinite(v)]
        unit = METRICS.get(c, ("",))[0]
        if v.size == 0:
            lines.append(f"{c:>24} {unit:>5} {0:>6d}  (no finite values)")
            continue
        q = np.quantile(v, [0.0, 0.05, 0.5, 0.95, 1.0])
        std = float(np.std(v, ddof=1)) if v.size > 1 else 0.0
        lines.append(
            f"{c:>24} {unit:>5} {v.size:>6d} {v.mean():>11.4g} {std:>10.3g} "
            + " ".join(f"{x:>11.4g}" for x in q)
        )
    if "status" in df:
        counts = df["status"].value_counts()
        lines.append("status: " + ", ".join(f"{k} {int(n)}" for k, n in counts.items()))
    if "passed" in df:
        fp = failure_probability(df)
        lines.append(fp.summary())
    return "\n".join(lines)


@dataclass(frozen=True)
class FailureProbability:
    """P(fail) = failures / samples with its confidence interval [low, high] at ``level``."""

    failures: int
    samples: int
    probability: float
    low: float
    high: float
    level: float

    def summary(self) -> str:
        return (
            f"failure probability {self.probability:.4g} ({self.failures} of {self.samples}); "
            f"{100 * self.level:g} % interval [{self.low:.4g}, {self.high:.4g}] (Clopper-Pearson)"
        )


def failure_probability(df: Any, failed: Any = None, level: float = 0.95) -> FailureProbability:
    """Monte Carlo failure probability with its exact binomial confidence interval.

    Parameters
    ----------
    df : DataFrame of a study
    failed : (n,) bool array-like, optional
        Which samples failed; default ``~df["passed"]`` (a sample fails when a metric breaks
        its limit or the run did not end "ok").
    level : float
        Confidence level of the Clopper–Pearson interval (``scipy.stats.binomtest``).
    """
    from scipy.stats import binomtest

    if not 0 < level < 1:
        raise ConfigError(f"confidence level {level} must be in (0, 1)")
    if failed is None:
        if "passed" not in df:
            raise ConfigError(
                "the study has no [limits], so no sample passes or fails; give failed="
            )
        failed = ~df["passed"].to_numpy(dtype=bool)
    failed = np.asarray(failed, dtype=bool)
    n, k = int(failed.size), int(failed.sum())
    if n == 0:
        raise ConfigError("no samples to estimate a failure probability from")
    ci = binomtest(k, n).proportion_ci(confidence_level=level, method="exact")
    return FailureProbability(k, n, k / n, float(ci.low), float(ci.high), level)


def sobol_indices(
    df: Any, metric: str, *, problem: dict | None = None, level: float = 0.95, seed: int = 0
):
    """First- and total-order Sobol indices of ``metric`` from a Saltelli study.

    Parameters
    ----------
    df : DataFrame of a study with ``method = "saltelli"`` (complete, in sample order), or
        any frame whose rows follow SALib's ``sobol.sample`` order when ``problem`` is given
    metric : str
        The column to decompose (a non-finite value refuses the analysis: first drop or
        replace failed samples).
    problem : dict, optional
        The SALib problem (default: from the study record in ``df.attrs``).

    Returns
    -------
    pandas.DataFrame
        Index: the varied names; columns S1, S1_conf, ST, ST_conf (``conf``: half-width of
        the bootstrap interval at ``level``).
    """
    import pandas as pd
    from SALib.analyze import sobol

    if problem is None:
        from hexadyn.studies.description import Study

        rec = df.attrs.get("study")
        if not rec or rec.get("method") != "saltelli":
            raise ConfigError("Sobol indices need a study with method = 'saltelli'")
        study = Study.from_dict({k: v for k, v in rec.items() if k in _STUDY_KEYS})
        problem = study.salib_problem()
        if len(df) != study.size or not df.attrs.get("complete", True):
            raise ConfigError(f"the Saltelli study has {len(df)} of {study.size} samples")
    if metric not in df:
        raise ConfigError(f"no column {metric!r}; columns: {', '.join(map(str, df.columns))}")
    y = df.sort_index()[metric].to_numpy(dtype=float)
    if not np.all(np.isfinite(y)):
        bad = int(np.flatnonzero(~np.isfinite(y))[0])
        raise ConfigError(f"{metric} is not finite at sample {bad}; Sobol indices need all")
    res = sobol.analyze(problem, y, calc_second_order=True, conf_level=level, seed=seed)
    return pd.DataFrame(
        {k: res[k] for k in ("S1", "S1_conf", "ST", "ST_conf")}, index=problem["names"]
    )


_STUDY_KEYS = ("version", "name", "rig", "samples", "seed", "method", "task", "vary",
               "metrics", "limits")  # fmt: skip
