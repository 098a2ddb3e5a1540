"""The figure of a simulation result (matplotlib), after the papers' Figs. 14–17::

    ┌──────────────────────┬──────────────────────┐
    │                      │ X, Y, Z (mm)          │
    │ leg lengths L1–L6    ├──────────────────────┤
    │ (mm, stroke dashed)  │ A_x, A_y, A_z (rad)   │
    ├──────────────────────┼──────────────────────┤
    │ currents i1–i6 (A)   │ voltages V1–V6 (V)    │
    └──────────────────────┴──────────────────────┘

:func:`plot_result` draws it (``SimulationResult.plot``); the panel functions take ``ax=``
and return their lines. Positions are drawn as displacements from the first sample in mm;
angles in radians in a labelled convention (default ``"xyz"``; ``"paper"`` compares with
the papers' figures). Nothing here calls ``plt.show()`` or picks a backend: new figures are
:class:`matplotlib.figure.Figure` objects not registered with pyplot (headless-safe).
:mod:`hexadyn.plotting.simulation` re-exports these functions beside its other figures.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "plot_angles",
    "plot_currents",
    "plot_inputs",
    "plot_leg_lengths",
    "plot_position",
    "plot_result",
]

_LEG_COLORS = ["C0", "C1", "C2", "C3", "C4", "C5"]


def axes_or_new(ax):
    """``ax``, or the axes of a new 6 × 4 in Figure (not registered with pyplot)."""
    if ax is not None:
        return ax
    from matplotlib.figure import Figure

    return Figure(figsize=(6, 4), layout="constrained").add_subplot()


def floor_span(ax, values, absolute: float, relative: float = 0.0) -> None:
    """Keep the y axis from zooming into round-off: where the data span less than
    max(``absolute``, ``relative`` × max |values|) (the panel's units), show that span about
    their centre, without an offset in the tick labels."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return
    lo, hi = float(v.min()), float(v.max())
    span = max(absolute, relative * float(np.abs(v).max()))
    if hi - lo < span:
        mid = 0.5 * (lo + hi)
        ax.set_ylim(mid - 0.5 * span, mid + 0.5 * span)
    ax.ticklabel_format(axis="y", useOffset=False)


def mark_stop(ax, result) -> None:
    """A dotted vertical line at the result's terminal event, if any."""
    ev = result.stop_event
    if ev is not None:
        ax.axvline(ev.time, color="0.5", lw=0.8, ls=":")


def plot_leg_lengths(result, *, ax=None, stroke: bool = True) -> list:
    """Leg lengths L1–L6 (mm) against time (s); the stroke limits dashed. Returns the lines."""
    ax = axes_or_new(ax)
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
    mark_stop(ax, result)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("leg length (mm)")
    ax.legend(ncols=3, fontsize="small")
    ax.grid(True, alpha=0.3)
    return lines


def plot_position(result, *, ax=None, relative: bool = True) -> list:
    """Platform position X, Y, Z (mm) against time; with ``relative`` the displacement from
    the first sample. Returns the lines."""
    ax = axes_or_new(ax)
    p = 1e3 * (result.position - result.position[0] if relative else result.position)
    pre = "Δ" if relative else ""
    lines = [
        ax.plot(result.t, p[:, k], color=f"C{k}", label=f"{pre}{n}")[0] for k, n in enumerate("XYZ")
    ]
    floor_span(ax, p, 1e-3)  # 1 µm
    mark_stop(ax, result)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("displacement (mm)" if relative else "position (mm)")
    ax.legend(fontsize="small")
    ax.grid(True, alpha=0.3)
    return lines


def plot_angles(result, *, ax=None, convention: str = "xyz") -> list:
    """Angles A_x, A_y, A_z (rad) in the named convention against time. Returns the lines."""
    ax = axes_or_new(ax)
    a = result.angles(convention)
    lines = [
        ax.plot(result.t, a[:, k], color=f"C{k}", label=n)[0]
        for k, n in enumerate(["A_x", "A_y", "A_z"])
    ]
    floor_span(ax, a, 1e-6)  # 1 µrad
    mark_stop(ax, result)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(f"angle (rad, {convention} convention)")
    ax.legend(fontsize="small")
    ax.grid(True, alpha=0.3)
    return lines


def plot_currents(result, *, ax=None) -> list:
    """Armature currents i1–i6 (A) against time. Returns the lines."""
    ax = axes_or_new(ax)
    lines = [
        ax.plot(result.t, result.currents[:, i], color=_LEG_COLORS[i], label=f"i{i + 1}")[0]
        for i in range(6)
    ]
    floor_span(ax, result.currents, 1e-6, 1e-3)
    mark_stop(ax, result)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("current (A)")
    ax.legend(ncols=3, fontsize="small")
    ax.grid(True, alpha=0.3)
    return lines


def plot_inputs(result, *, ax=None) -> list:
    """The inputs against time: voltages V1–V6 (V) or, in force mode, forces F1–F6 (N)."""
    ax = axes_or_new(ax)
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
    floor_span(ax, result.inputs, 1e-6, 1e-3)
    mark_stop(ax, result)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(f"{'voltage' if sym == 'V' else 'leg force'} ({unit})")
    ax.legend(ncols=3, fontsize="small")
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
