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

from hexadyn.simulation.result_plot import (
    axes_or_new,
    plot_angles,
    plot_currents,
    plot_inputs,
    plot_leg_lengths,
    plot_position,
    plot_result,
)

__all__ = [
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

    ``reference`` (optional) draws reported values as dashed black lines, e.g. the paper's
    ``{"dz": 0.027, "A_x": 0.3, "A_y": 0.2}`` (m, rad; None entries are skipped).

    Returns the Figure (three panels side by side).
    """
    from matplotlib.figure import Figure

    if fig is None:
        fig = Figure(figsize=(12, 3.5), layout="constrained")
    axs = fig.subplots(1, 3, sharex=True)
    for k, (res, lab) in enumerate(zip(results, labels, strict=True)):
        a = res.angles(convention)
        axs[0].plot(
            res.t, 1e3 * (res.position[:, 2] - res.position[0, 2]), color=f"C{k}", label=lab
        )
        axs[1].plot(res.t, a[:, 0], color=f"C{k}", label=lab)
        axs[2].plot(res.t, a[:, 1], color=f"C{k}", label=lab)
    for ax, yl in zip(
        axs, ["dz (mm)", f"A_x (rad, {convention})", f"A_y (rad, {convention})"], strict=True
    ):
        ax.set_xlabel("t (s)")
        ax.set_ylabel(yl)
        ax.grid(True, alpha=0.3)
    if reference:
        for ax, key, scale in zip(axs, ("dz", "A_x", "A_y"), (1e3, 1.0, 1.0), strict=True):
            if reference.get(key) is not None:
                ax.axhline(scale * reference[key], color="k", ls="--", lw=0.8, label="paper")
    axs[0].legend(fontsize="small")
    return fig
