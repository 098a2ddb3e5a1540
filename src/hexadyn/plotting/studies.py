"""Figures of a study's results (:func:`hexadyn.load_study`): histograms of metrics, a metric
against each varied quantity, and a pair plot. Each function returns a matplotlib figure
(none calls ``plt.show()``); samples that failed a limit or did not end "ok" are drawn in red.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from hexadyn.errors import ConfigError
from hexadyn.studies.analysis import metric_columns, varied_columns
from hexadyn.studies.metrics import METRICS

__all__ = ["plot_histograms", "plot_pairs", "plot_scatter"]


def _label(name: str) -> str:
    unit = METRICS.get(name, ("",))[0]
    return f"{name} [{unit}]" if unit else name


def _good(df: Any) -> np.ndarray:
    ok = (df["status"] == "ok").to_numpy() if "status" in df else np.ones(len(df), bool)
    if "passed" in df:
        ok = ok & df["passed"].to_numpy(dtype=bool)
    return ok


def _check(df: Any, names: Sequence[str]) -> None:
    for n in names:
        if n not in df:
            raise ConfigError(f"no column {n!r}; columns: {', '.join(map(str, df.columns))}")


def _grid(n: int, ncols: int = 3):
    import matplotlib.pyplot as plt

    ncols = min(ncols, n)
    nrows = int(np.ceil(n / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 3.2 * nrows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, axes.flat


def plot_histograms(df: Any, columns: Sequence[str] | None = None, bins: int = 40):
    """One histogram per metric (default: every metric column) over the "ok" samples."""
    columns = list(columns) if columns is not None else metric_columns(df)
    if not columns:
        raise ConfigError("no metric columns to plot")
    _check(df, columns)
    ok = df[df["status"] == "ok"] if "status" in df else df
    fig, axes = _grid(len(columns))
    for ax, name in zip(axes, columns, strict=False):
        v = ok[name].to_numpy(dtype=float)
        v = v[np.isfinite(v)]
        ax.hist(v, bins=bins, color="tab:blue", alpha=0.8)
        ax.set_xlabel(_label(name))
        ax.set_ylabel("samples")
        ax.ticklabel_format(axis="x", style="sci", scilimits=(-3, 4), useOffset=False)
    fig.suptitle(f"{len(ok)} samples with status ok")
    fig.tight_layout()
    return fig


def plot_scatter(df: Any, metric: str, parameters: Sequence[str] | None = None):
    """``metric`` against each varied quantity (default: all), failed samples in red."""
    parameters = list(parameters) if parameters is not None else varied_columns(df)
    if not parameters:
        raise ConfigError("the study varies nothing to plot against")
    _check(df, [metric, *parameters])
    good = _good(df)
    fig, axes = _grid(len(parameters))
    y = df[metric].to_numpy(dtype=float)
    for ax, p in zip(axes, parameters, strict=False):
        x = df[p].to_numpy(dtype=float)
        ax.scatter(x[good], y[good], s=4, alpha=0.5, color="tab:blue", label="passed")
        if (~good).any():
            ax.scatter(x[~good], y[~good], s=6, alpha=0.7, color="tab:red", label="failed")
            ax.legend(fontsize=8, loc="best")
        ax.set_xlabel(_label(p))
        ax.set_ylabel(_label(metric))
        ax.ticklabel_format(style="sci", scilimits=(-3, 4), useOffset=False)
    fig.tight_layout()
    return fig


def plot_pairs(df: Any, columns: Sequence[str], max_points: int = 5000):
    """A pair plot of ``columns`` (varied values and metrics): histograms on the diagonal,
    scatter below it; at most ``max_points`` samples (the first ones) drawn."""
    import matplotlib.pyplot as plt

    columns = list(columns)
    if len(columns) < 2:
        raise ConfigError("a pair plot needs at least two columns")
    _check(df, columns)
    d = df.iloc[:max_points]
    good = _good(d)
    n = len(columns)
    fig, axes = plt.subplots(n, n, figsize=(2.6 * n, 2.6 * n), squeeze=False)
    for i, yi in enumerate(columns):
        for j, xj in enumerate(columns):
            ax = axes[i, j]
            x = d[xj].to_numpy(dtype=float)
            if j > i:
                ax.set_visible(False)
                continue
            if i == j:
                ax.hist(x[np.isfinite(x)], bins=30, color="tab:blue", alpha=0.8)
            else:
                y = d[yi].to_numpy(dtype=float)
                ax.scatter(x[good], y[good], s=3, alpha=0.4, color="tab:blue")
                ax.scatter(x[~good], y[~good], s=4, alpha=0.6, color="tab:red")
            if i == n - 1:
                ax.set_xlabel(_label(xj), fontsize=8)
            else:
                ax.set_xticklabels([])
            if j == 0 and i > 0:
                ax.set_ylabel(_label(yi), fontsize=8)
            ax.tick_params(labelsize=7)
    fig.suptitle("diagonal: histograms (sample counts); below: pairs, failed samples red")
    fig.tight_layout()
    return fig
