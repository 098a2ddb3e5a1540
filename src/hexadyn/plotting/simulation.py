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

_LEG_COLORS = ["C0", "C1", "C2", "C3", "C4", "C5"]


def _axes(ax):
    if ax is not None:
        return ax
    from matplotlib.figure import Figure

    return Figure(figsize=(6, 4), layout="constrained").add_subplot()


def _mark_stop(ax, result) -> None:
    ev = result.stop_event
    if ev is not None:
        ax.axvline(ev.time, color="0.5", lw=0.8, ls=":")


def plot_leg_lengths(result, *, ax=None, stroke: bool = True) -> list:
    """Leg lengths L1–L6 (mm) against time (s); the stroke limits dashed. Returns the lines."""
    ax = _axes(ax)
    lines = [
        ax.plot(result.t, 1e3 * result.leg_lengths[:, i], color=_LEG_COLORS[i], label=f"L{i + 1}")[
            0
        ]
        for i in range(6)
    ]
    plat = getattr(result.model, "platform", None)
    if stroke and plat is not None and plat.stroke is not None:
        for lim in np.unique(plat.stroke):
            ax.axhline(1e3 * lim, color="k", lw=0.8, ls="--")
    _mark_stop(ax, result)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("leg length (mm)")
    ax.legend(ncols=3, fontsize="small")
    ax.grid(True, alpha=0.3)
    return lines


def plot_position(result, *, ax=None, relative: bool = True) -> list:
    """Platform position X, Y, Z (mm) against time; with ``relative`` the displacement from
    the first sample. Returns the lines."""
    ax = _axes(ax)
    p = 1e3 * (result.position - result.position[0] if relative else result.position)
    pre = "Δ" if relative else ""
    lines = [
        ax.plot(result.t, p[:, k], color=f"C{k}", label=f"{pre}{n}")[0] for k, n in enumerate("XYZ")
    ]
    _mark_stop(ax, result)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("displacement (mm)" if relative else "position (mm)")
    ax.legend(fontsize="small")
    ax.grid(True, alpha=0.3)
    return lines


def plot_angles(result, *, ax=None, convention: str = "xyz") -> list:
    """Angles A_x, A_y, A_z (rad) in the named convention against time. Returns the lines."""
    ax = _axes(ax)
    a = result.angles(convention)
    lines = [
        ax.plot(result.t, a[:, k], color=f"C{k}", label=n)[0]
        for k, n in enumerate(["A_x", "A_y", "A_z"])
    ]
    _mark_stop(ax, result)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(f"angle (rad, {convention} convention)")
    ax.legend(fontsize="small")
    ax.grid(True, alpha=0.3)
    return lines


def plot_currents(result, *, ax=None) -> list:
    """Armature currents i1–i6 (A) against time. Returns the lines."""
    ax = _axes(ax)
    lines = [
        ax.plot(result.t, result.currents[:, i], color=_LEG_COLORS[i], label=f"i{i + 1}")[0]
        for i in range(6)
    ]
    _mark_stop(ax, result)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("current (A)")
    ax.legend(ncols=3, fontsize="small")
    ax.grid(True, alpha=0.3)
    return lines


def plot_inputs(result, *, ax=None) -> list:
    """The inputs against time: voltages V1–V6 (V) or, in force mode, forces F1–F6 (N)."""
    ax = _axes(ax)
    sym, unit = ("V", "V") if result.mode == "voltage" else ("F", "N")
    lines = [
        ax.plot(
            result.t,
            result.inputs[:, i],
            color=_LEG_COLORS[i],
            label=f"{sym}{i + 1}",
            ls="-" if i < 3 else "--",
        )[0]
        for i in range(6)
    ]
    _mark_stop(ax, result)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(f"{'voltage' if sym == 'V' else 'leg force'} ({unit})")
    ax.legend(ncols=3, fontsize="small")
    ax.grid(True, alpha=0.3)
    return lines


def plot_energy(result, *, ax=None) -> list:
    """Energy balance (J): input, dissipated, stored change and the residual ×1e6."""
    ax = _axes(ax)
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


def plot_result(result, *, fig=None, convention: str = "xyz", title: str | None = None):
    """The papers' Fig. 14–17 layout plus currents and inputs (see the module docstring).

    Parameters
    ----------
    result : SimulationResult
    fig : matplotlib Figure, optional; drawn into (cleared) if given, else a new Figure
    convention : angle convention of the angle panel ("xyz", "paper" or "zyx")
    title : optional suptitle (default: the result's description and stop message)

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import hexadyn as hd
    >>> model = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> res = hd.run_scenario(model, 2, 0.1, n_points=11)
    >>> fig = plot_result(res, convention="paper")
    >>> [ax.get_ylabel() for ax in fig.get_axes()][:3]
    ['leg length (mm)', 'displacement (mm)', 'angle (rad, paper convention)']
    """
    from matplotlib.figure import Figure

    if fig is None:
        fig = Figure(figsize=(11, 8), layout="constrained")
    else:
        fig.clear()
    gs = fig.add_gridspec(3, 2)
    ax_legs = fig.add_subplot(gs[0:2, 0])
    ax_pos = fig.add_subplot(gs[0, 1], sharex=ax_legs)
    ax_ang = fig.add_subplot(gs[1, 1], sharex=ax_legs)
    ax_cur = fig.add_subplot(gs[2, 0], sharex=ax_legs)
    ax_in = fig.add_subplot(gs[2, 1], sharex=ax_legs)
    plot_leg_lengths(result, ax=ax_legs)
    plot_position(result, ax=ax_pos)
    plot_angles(result, ax=ax_ang, convention=convention)
    plot_currents(result, ax=ax_cur)
    plot_inputs(result, ax=ax_in)
    if title is None:
        title = f"{result.description or 'simulation'}\n{result.message}"
    fig.suptitle(title, fontsize="medium")
    return fig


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
