"""Figures of tracking runs (matplotlib): reference and actual per coordinate with the path in
its plane, errors, inputs, and the Stewart platform's voltages with their limit.

Names and units follow the simulation figures (:mod:`hexadyn.simulation.result_plot`):
angles are A_x, A_y, A_z (rad; the tracking CSV keeps its columns gamma, beta, alpha = A_x,
A_y, A_z of the "xyz" convention), units in parentheses, "t (s)". New figures are
:class:`matplotlib.figure.Figure` objects with constrained layout, not registered with pyplot.
"""

from __future__ import annotations

import numpy as np

from hexadyn.control.metrics import StewartTracking, TrackingResult
from hexadyn.errors import ParameterError

#: plot names of the tracking coordinates (the CSV columns keep the labels on the left)
DISPLAY_NAMES = {"gamma": "A_x", "beta": "A_y", "alpha": "A_z"}
#: the lower end of a log error axis, relative to its largest error (exact zeros, e.g. at
#: t = 0 where the run starts on the reference, are left out rather than floored)
LOG_DECADES = 1e-9


def display_name(label: str) -> str:
    """The plot name of a tracking coordinate: A_x, A_y, A_z for gamma, beta, alpha."""
    return DISPLAY_NAMES.get(label, label)


def _new_figure(figsize):
    from matplotlib.figure import Figure

    return Figure(figsize=figsize, layout="constrained")


def _position_pair(result: TrackingResult) -> tuple[int, int] | None:
    """The two position coordinates (unit m) with the widest reference, in label order."""
    pos = [j for j, u in enumerate(result.units) if u == "m"]
    if len(pos) < 2:
        return None
    span = np.ptp(result.q_des[:, pos], axis=0) + np.ptp(result.q[:, pos], axis=0)
    best = sorted(np.argsort(span)[::-1][:2])
    return pos[best[0]], pos[best[1]]


def plot_path(result: TrackingResult, *, ax=None):
    """The path in the plane of its two widest position coordinates (x–y for the circle,
    Y–Z for the 3-2-1 platform's planar runs), actual against reference, equal axes, mm.
    Returns the axes (None when the result has fewer than two position coordinates)."""
    pair = _position_pair(result)
    if pair is None:
        return None
    if ax is None:
        ax = _new_figure((4.5, 4.5)).add_subplot()
    i, j = pair
    ax.plot(1e3 * result.q_des[:, i], 1e3 * result.q_des[:, j], "k--", lw=1.0, label="reference")
    ax.plot(1e3 * result.q[:, i], 1e3 * result.q[:, j], lw=1.2, label="actual")
    ax.plot(1e3 * result.q[0, i], 1e3 * result.q[0, j], "o", color="C0", ms=4, label="start")
    ax.set_xlabel(f"{display_name(result.labels[i])} (mm)")
    ax.set_ylabel(f"{display_name(result.labels[j])} (mm)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    ax.set_title("path", fontsize=10)
    return ax


def plot_tracking(result: TrackingResult, *, axes=None, title: str | None = None):
    """Reference and actual trajectory per coordinate (the paper's Fig. 5 style) and, in a
    new figure, the path in its plane beside them (:func:`plot_path`).

    ``axes``: a sequence of n matplotlib axes (default: a new figure with one row per
    coordinate and the path panel). Returns the figure.
    """
    n = len(result.labels)
    path_ax = None
    if axes is None:
        fig = _new_figure((11, 1.45 * n + 1.0))
        gs = fig.add_gridspec(n, 2, width_ratios=[1.6, 1])
        first = fig.add_subplot(gs[0, 0])
        axes = [first] + [fig.add_subplot(gs[k, 0], sharex=first) for k in range(1, n)]
        path_ax = fig.add_subplot(gs[:, 1])
    else:
        fig, axes = _given_axes(result, axes)
    for ax, j in zip(axes, range(n), strict=False):
        ax.plot(result.t, result.q_des[:, j], "k--", lw=1.0, label="reference")
        ax.plot(result.t, result.q[:, j], lw=1.2, label="actual")
        ax.set_ylabel(f"{display_name(result.labels[j])} ({result.units[j]})")
        ax.grid(alpha=0.3)
        if ax is not axes[-1]:
            ax.tick_params(labelbottom=False)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("t (s)")
    if path_ax is not None:
        if plot_path(result, ax=path_ax) is None:
            path_ax.set_axis_off()
    if title:
        fig.suptitle(title)
    return fig


def plot_errors(result: TrackingResult, *, axes=None, title: str | None = None, log=False):
    """Tracking error per coordinate (the paper's Fig. 6 style); ``log`` for |e| on a log
    scale, exact zeros left out and the axis kept within :data:`LOG_DECADES` of the largest
    error (no floor at round-off). Returns the figure."""
    fig, axes = _axes(result, axes)
    e = result.error
    for ax, j in zip(axes, range(len(result.labels)), strict=False):
        name, unit = display_name(result.labels[j]), result.units[j]
        if log:
            a = np.abs(e[:, j])
            top = float(a.max()) if a.size else 0.0
            ax.semilogy(result.t, np.where(a > 0.0, a, np.nan), lw=1.0)
            if top > 0.0:
                bottom = max(float(a[a > 0].min()), LOG_DECADES * top)
                ax.set_ylim(bottom / 2.0, 2.0 * top)
            ax.set_ylabel(f"|e {name}| ({unit})")
        else:
            ax.plot(result.t, e[:, j], lw=1.0)
            ax.set_ylabel(f"e {name} ({unit})")
        ax.grid(alpha=0.3)
        if ax is not axes[-1]:
            ax.tick_params(labelbottom=False)
    axes[-1].set_xlabel("t (s)")
    if title:
        fig.suptitle(title)
    return fig


def plot_inputs(result: TrackingResult, *, ax=None, title: str | None = None):
    """The inputs (drive forces, pair sums, ...) against time on one axes; returns the figure."""
    if ax is None:
        ax = _new_figure((7.6, 3.2)).add_subplot()
    fig = ax.figure
    for j, name in enumerate(result.input_labels):
        ax.plot(result.t, result.u[:, j], lw=1.0, label=name)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(f"input ({result.input_unit})")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)  # beside the data
    if title:
        ax.set_title(title)
    return fig


def _given_axes(result: TrackingResult, axes):
    n = len(result.labels)
    axes = list(np.ravel(axes))
    if len(axes) < n:
        raise ParameterError(f"need {n} axes, got {len(axes)}")
    return axes[0].figure, axes


def _axes(result: TrackingResult, axes):
    n = len(result.labels)
    if axes is None:
        fig = _new_figure((7, 1.45 * n + 1.0))
        first = fig.add_subplot(n, 1, 1)
        return fig, [first] + [fig.add_subplot(n, 1, k + 1, sharex=first) for k in range(1, n)]
    return _given_axes(result, axes)


def plot_voltages(result: StewartTracking, *, ax=None):
    """Applied voltages V1…V6 over time with the limit drawn; returns the figure. Another
    actuator's inputs (valve commands x_v_1…, leg forces F_1…: docs/actuators.md) are drawn
    under their own names and unit."""
    if ax is None:
        ax = _new_figure((7.6, 3.2)).add_subplot()
    fig = ax.figure
    unit = "" if result.input_unit == "1" else f" {result.input_unit}"
    for j in range(result.u.shape[1]):
        label = f"V{j + 1}" if result.input_unit == "V" else result.input_labels[j]
        ax.plot(result.t, result.u[:, j], lw=1.0, label=label)
    if result.v_limit is not None:
        for sgn in (-1, 1):
            ax.axhline(
                sgn * result.v_limit,
                color="k",
                ls=":",
                lw=0.8,
                label=f"limit ±{result.v_limit:g}{unit}" if sgn > 0 else None,
            )
        ax.set_ylim(-1.2 * result.v_limit, 1.2 * result.v_limit)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(
        {"V": "armature voltage (V)", "1": "valve command (1)"}.get(
            result.input_unit, f"input ({result.input_unit})"
        )
    )
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # beside the data
    ax.grid(alpha=0.3)
    return fig


__all__ = [
    "DISPLAY_NAMES",
    "display_name",
    "plot_errors",
    "plot_inputs",
    "plot_path",
    "plot_tracking",
    "plot_voltages",
]
