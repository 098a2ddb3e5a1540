"""Figures of tracking runs (matplotlib): reference and actual per coordinate, errors,
inputs, and the Stewart platform's voltages with their limit.

matplotlib is imported on the first plot (the command line stays quick to start)."""

from __future__ import annotations

import numpy as np

from hexadyn.control.metrics import StewartTracking, TrackingResult
from hexadyn.errors import ParameterError


def plot_tracking(result: TrackingResult, *, axes=None, title: str | None = None):
    """Reference and actual trajectory per coordinate (the paper's Fig. 5 style).

    ``axes``: a sequence of n matplotlib axes (default: a new figure with one row per
    coordinate). Returns the figure.
    """
    fig, axes = _axes(result, axes)
    for ax, j in zip(axes, range(len(result.labels)), strict=False):
        ax.plot(result.t, result.q_des[:, j], "k--", lw=1.0, label="reference")
        ax.plot(result.t, result.q[:, j], lw=1.2, label="actual")
        ax.set_ylabel(f"{result.labels[j]} [{result.units[j]}]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("t [s]")
    if title:
        fig.suptitle(title)
    return fig


def plot_errors(result: TrackingResult, *, axes=None, title: str | None = None, log=False):
    """Tracking error per coordinate (the paper's Fig. 6 style); ``log`` for |e| on a log
    scale. Returns the figure."""
    fig, axes = _axes(result, axes)
    e = result.error
    for ax, j in zip(axes, range(len(result.labels)), strict=False):
        if log:
            ax.semilogy(result.t, np.maximum(np.abs(e[:, j]), 1e-18), lw=1.0)
        else:
            ax.plot(result.t, e[:, j], lw=1.0)
        ax.set_ylabel(f"e_{result.labels[j]} [{result.units[j]}]")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    if title:
        fig.suptitle(title)
    return fig


def plot_inputs(result: TrackingResult, *, ax=None, title: str | None = None):
    """The inputs (drive forces, pair sums, ...) against time on one axes; returns the figure."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 3))
    else:
        fig = ax.figure
    for j, name in enumerate(result.input_labels):
        ax.plot(result.t, result.u[:, j], lw=1.0, label=name)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"input [{result.input_unit}]")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8, ncol=min(len(result.input_labels), 6))
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig


def _axes(result: TrackingResult, axes):
    import matplotlib.pyplot as plt

    n = len(result.labels)
    if axes is None:
        fig, axes = plt.subplots(n, 1, sharex=True, figsize=(7, 1.6 * n + 0.8))
        axes = np.atleast_1d(axes)
    else:
        axes = list(np.ravel(axes))
        if len(axes) < n:
            raise ParameterError(f"need {n} axes, got {len(axes)}")
        fig = axes[0].figure
    return fig, list(axes)


def plot_voltages(result: StewartTracking, *, ax=None):
    """Applied voltages V1…V6 over time with the limit drawn; returns the figure."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 3))
    else:
        fig = ax.figure
    for j in range(result.u.shape[1]):
        ax.plot(result.t, result.u[:, j], lw=1.0, label=f"V{j + 1}")
    if result.v_limit is not None:
        for sgn in (-1, 1):
            ax.axhline(sgn * result.v_limit, color="k", ls=":", lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("armature voltage [V]")
    ax.legend(ncol=6, fontsize=7, loc="upper right")
    ax.grid(alpha=0.3)
    return fig


__all__ = ["plot_errors", "plot_inputs", "plot_tracking", "plot_voltages"]
