"""Figures from simulation results (matplotlib; ``ax=`` in, artists or figures out).

The library never calls ``plt.show()`` and never picks a backend; the functions draw into the
axes they are given (or a new :class:`matplotlib.figure.Figure`, not registered with pyplot,
so they work headless). Layout of :func:`plot_result`, after the papers' Figs. 14–17::

    ┌──────────────────────┬──────────────────────┐
    │                      │ X, Y, Z (mm)          │
    │ leg lengths L1–L6    ├──────────────────────┤
    │ (mm, stroke dashed)  │ A_x, A_y, A_z (rad)   │
    ├──────────────────────┼──────────────────────┤
    │ currents i1–i6 (A)   │ voltages V1–V6 (V)    │
    └──────────────────────┴──────────────────────┘

Positions are drawn as displacements from the first sample in mm (X, Y) and as z in mm;
angles in radians in a labelled convention (default ``"xyz"``; ``"paper"`` compares with the
papers' figures).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from hexadyn.simulation.result_plot import (
    ANGLE_MIN_SPAN,
    LENGTH_MIN_SPAN_MM,
    ROUND_OFF,
    axes_or_new,
    keep_min_span,
    outside_stroke,
    plot_actuator_states,
    plot_angles,
    plot_currents,
    plot_inputs,
    plot_leg_lengths,
    plot_position,
    plot_result,
)

__all__ = [
    "plot_actuator_states",
    "plot_angles",
    "plot_compare",
    "plot_currents",
    "plot_energy",
    "plot_inputs",
    "plot_leg_lengths",
    "plot_position",
    "plot_result",
]


def plot_energy(result, *, ax=None) -> list:
    """Energy balance (J): input, dissipated, stored change and the residual ×1e6."""
    ax = axes_or_new(ax)
    e = result.energy
    lines = [
        ax.plot(result.t, e["input"], label="E_in")[0],
        ax.plot(result.t, e["dissipated"], label="E_diss")[0],
        ax.plot(result.t, e["stored"] - e["stored"][0], label="ΔE_stored")[0],
        ax.plot(result.t, 1e6 * result.energy_residual(), label="residual × 1e6")[0],
    ]
    ax.set_xlabel("t (s)")
    ax.set_ylabel("energy (J)")
    ax.legend(fontsize="small")
    ax.grid(True, alpha=0.3)
    return lines


def plot_compare(
    results: Sequence,
    labels: Sequence[str],
    *,
    fig=None,
    convention: str = "paper",
    reference: dict | None = None,
):
    """Overlay several runs: z rise (mm), A_x and A_y (rad, ``convention``) against time.

    The part of a run after a leg leaves the stroke is dotted (the rig could not go there;
    the legend says so); a tilt panel of round-off keeps a fixed span and says "= 0".

    ``reference`` (optional) draws reported values as dashed black lines, e.g. the paper's
    ``{"dz": 0.027, "A_x": 0.3, "A_y": 0.2}`` (m, rad; None entries are skipped).

    Returns the Figure (three panels side by side).
    """
    from matplotlib.figure import Figure

    if fig is None:
        fig = Figure(figsize=(12, 3.5), layout="constrained")
    elif fig.get_layout_engine() is None:
        fig.set_layout_engine("constrained")
    axs = fig.subplots(1, 3, sharex=True)
    beyond = False
    drawn: list[list] = [[], [], []]
    for k, (res, lab) in enumerate(zip(results, labels, strict=True)):
        a = res.angles(convention)
        cols = [1e3 * (res.position[:, 2] - res.position[0, 2]), a[:, 0], a[:, 1]]
        cut = outside_stroke(res)
        n = len(res.t) if cut is None else cut + 1
        for j, (ax, y) in enumerate(zip(axs, cols, strict=True)):
            ax.plot(res.t[:n], y[:n], color=f"C{k}", label=lab)
            drawn[j].append(y)
            if cut is not None:  # past the stroke: dotted, the rig could not go there
                ax.plot(res.t[cut:], y[cut:], color=f"C{k}", ls=":", lw=1.2)
                beyond = True
    names = ["dz (mm)", f"A_x (rad, {convention})", f"A_y (rad, {convention})"]
    for j, (ax, yl) in enumerate(zip(axs, names, strict=True)):
        ax.set_xlabel("t (s)")
        ax.set_ylabel(yl)
        ax.grid(True, alpha=0.3)
        vals = np.concatenate(drawn[j]) if drawn[j] else np.zeros(1)
        if reference and reference.get(("dz", "A_x", "A_y")[j]) is not None:
            ref = reference[("dz", "A_x", "A_y")[j]] * (1e3 if j == 0 else 1.0)
            ax.axhline(ref, color="k", ls="--", lw=0.8, label="paper")
            vals = np.r_[vals, ref]
        if j == 0:
            keep_min_span(ax, vals, LENGTH_MIN_SPAN_MM)
        elif keep_min_span(ax, vals, ANGLE_MIN_SPAN, zero_below=ROUND_OFF):
            ax.text(0.5, 0.85, f"{yl.split()[0]} = 0 (≤ 1e-12 rad) in every run",
                    transform=ax.transAxes, ha="center", fontsize="small")  # fmt: skip
    if beyond:
        note = "dotted: past the stroke,\nthe rig could not go there"
        axs[0].plot([], [], color="0.3", ls=":", label=note)
    axs[0].legend(fontsize="small")
    return fig
