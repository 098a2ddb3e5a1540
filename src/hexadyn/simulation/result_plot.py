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
angles A_x, A_y, A_z in radians in a labelled convention (default ``"xyz"``; ``"paper"``
compares with the papers' figures). Units are written in parentheses, "t (s)".

A model with another actuator (docs/actuators.md) shows its own states instead of the
currents, one panel per quantity (:data:`QUANTITIES`: motor speed, chamber pressures in MPa,
spring force, ...; extra quantities add rows below), each line labelled by its state name,
and its inputs by their names (valve commands x_v_1 … in [−1, 1]).

Figures a reader can trust: a panel whose values are round-off keeps a fixed minimum span
(:func:`keep_min_span`: :data:`ANGLE_MIN_SPAN` rad, :data:`LENGTH_MIN_SPAN_MM` mm) and says
"= 0 (≤ 1e-12)" instead of magnifying 1e-15 to full height; the leg panel shades the region
outside the stroke, where the rig cannot go. Nothing here calls ``plt.show()`` or picks a
backend: new figures are :class:`matplotlib.figure.Figure` objects not registered with
pyplot (headless-safe).
:mod:`hexadyn.plotting.simulation` re-exports these functions beside its other figures.
"""

from __future__ import annotations

import textwrap

import numpy as np

__all__ = [
    "ANGLE_MIN_SPAN",
    "LENGTH_MIN_SPAN_MM",
    "ROUND_OFF",
    "keep_min_span",
    "outside_stroke",
    "QUANTITIES",
    "plot_actuator_states",
    "plot_angles",
    "plot_currents",
    "plot_inputs",
    "plot_leg_lengths",
    "plot_position",
    "plot_result",
]

_LEG_COLORS = ["C0", "C1", "C2", "C3", "C4", "C5"]

#: the smallest vertical span of an angle panel, rad (round-off is drawn flat at 0)
ANGLE_MIN_SPAN = 2e-3
#: the smallest vertical span of a displacement panel, mm
LENGTH_MIN_SPAN_MM = 2.0
#: values at or below this magnitude (in the panel's SI unit) are printed as zero
ROUND_OFF = 1e-12
#: what a state or input is, by its name without the leg number: (quantity, unit, factor
#: from SI); names sharing (quantity, unit) share a panel
QUANTITIES = {
    "i": ("current", "A", 1.0),
    "omega_m": ("motor speed", "rad/s", 1.0),
    "F_s": ("spring force", "N", 1.0),
    "xdot_a": ("actuator velocity", "m/s", 1.0),
    "p_a": ("chamber pressure", "MPa", 1e-6),
    "p_b": ("chamber pressure", "MPa", 1e-6),
    "V": ("voltage", "V", 1.0),
    "x_v": ("valve command", "1", 1.0),
    "F": ("leg force", "N", 1.0),
}
#: the legend text of the region outside the stroke
STROKE_LABEL = "outside the stroke: the rig cannot go there"


def keep_min_span(
    ax, values, min_span: float, *, relative: float = 0.0, zero_below: float | None = None
) -> bool:
    """Give ``ax`` a y-range of at least max(``min_span``, ``relative`` × max |values|) about
    the data, without an offset in the tick labels (never autoscale to round-off); returns
    whether every finite value is ≤ ``zero_below`` in magnitude (the caller then says "0").
    ``values``: array of what the panel draws, in its unit."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return False
    if ax.get_yscale() == "linear":
        ax.ticklabel_format(axis="y", useOffset=False)
    lo, hi = float(v.min()), float(v.max())
    min_span = max(min_span, relative * float(np.abs(v).max()))
    if hi - lo < min_span:
        mid = 0.5 * (lo + hi)
        if abs(mid) < min_span:  # keep 0 in view: the reference of a round-off panel
            mid = 0.0 if max(abs(lo), abs(hi)) < 0.5 * min_span else mid
        ax.set_ylim(mid - 0.5 * min_span, mid + 0.5 * min_span)
    return zero_below is not None and float(np.abs(v).max()) <= zero_below


def outside_stroke(result) -> int | None:
    """Index of the first sample with a leg outside the platform's stroke, or None."""
    plat = getattr(result.model, "platform", None)
    if plat is None or plat.stroke is None:
        return None
    st = np.asarray(plat.stroke, dtype=float)
    lo, hi = (st[..., 0], st[..., 1]) if st.ndim == 2 else (st[0], st[1])
    L = result.leg_lengths
    bad = np.any((L < lo - 1e-9) | (L > hi + 1e-9), axis=1)
    return int(np.argmax(bad)) if bad.any() else None


def axes_or_new(ax):
    """``ax``, or the axes of a new 6 × 4 in Figure (not registered with pyplot)."""
    if ax is not None:
        return ax
    from matplotlib.figure import Figure

    return Figure(figsize=(6, 4), layout="constrained").add_subplot()


def mark_stop(ax, result) -> None:
    """A dotted vertical line at the result's terminal event, if any."""
    ev = result.stop_event
    if ev is not None:
        ax.axvline(ev.time, color="0.5", lw=0.8, ls=":")


def plot_leg_lengths(result, *, ax=None, stroke: bool = True) -> list:
    """Leg lengths L1–L6 (mm) against time (s); the stroke limits dashed and the region
    outside the stroke shaded (named in the legend when the run goes there). Returns the
    lines."""
    ax = axes_or_new(ax)
    Lmm = 1e3 * result.leg_lengths
    lines = [
        ax.plot(result.t, Lmm[:, i], color=_LEG_COLORS[i], label=f"L{i + 1}")[0] for i in range(6)
    ]
    plat = getattr(result.model, "platform", None)
    if stroke and plat is not None and plat.stroke is not None:
        st = 1e3 * np.asarray(plat.stroke, dtype=float).reshape(-1, 2)
        lo, hi = float(st[:, 0].min()), float(st[:, 1].max())
        for lim in np.unique(st):
            ax.axhline(lim, color="k", lw=0.8, ls="--")
        y0, y1 = min(lo, float(Lmm.min())), max(hi, float(Lmm.max()))
        pad = 0.06 * (y1 - y0)
        ax.set_ylim(y0 - pad, y1 + pad)
        gone = outside_stroke(result) is not None
        for a, b in ((y0 - 2 * pad, lo), (hi, y1 + 2 * pad)):
            ax.axhspan(a, b, color="0.75", alpha=0.35, lw=0, zorder=0,
                       label=STROKE_LABEL if gone and a < lo else None)  # fmt: skip
    mark_stop(ax, result)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("leg length (mm)")
    ax.legend(ncols=3, fontsize="small", loc="best")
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
    mark_stop(ax, result)
    zero = keep_min_span(ax, p, LENGTH_MIN_SPAN_MM, zero_below=1e3 * ROUND_OFF)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("displacement (mm)" if relative else "position (mm)")
    ax.legend(fontsize="small", title="all = 0 (≤ 1e-12 m)" if zero else None)
    ax.grid(True, alpha=0.3)
    return lines


def plot_angles(result, *, ax=None, convention: str = "xyz") -> list:
    """Angles A_x, A_y, A_z (rad) in the named convention against time. Returns the lines."""
    ax = axes_or_new(ax)
    a = result.angles(convention)
    lines = []
    for k, n in enumerate(["A_x", "A_y", "A_z"]):
        small = float(np.nanmax(np.abs(a[:, k]))) <= ROUND_OFF
        lab = f"{n} = 0 (≤ 1e-12)" if small else n
        lines.append(ax.plot(result.t, a[:, k], color=f"C{k}", label=lab)[0])
    mark_stop(ax, result)
    keep_min_span(ax, a, ANGLE_MIN_SPAN)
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
    keep_min_span(ax, result.currents, 1e-6, relative=1e-3)
    mark_stop(ax, result)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("current (A)")
    ax.legend(ncols=3, fontsize="small")
    ax.grid(True, alpha=0.3)
    return lines


def _base(name: str) -> str:
    """A state or input name without its leg number ("p_a_3" → "p_a")."""
    return name.rpartition("_")[0] or name


def column_name(name: str) -> str:
    """The CSV column and legend label of a state: the state name, except the motors'
    currents, ``i1`` … ``i6`` in every layout (as the linear motor's files always had)."""
    return f"i{name[2:]}" if name.startswith("i_") and name[2:].isdigit() else name


def _quantity(base: str) -> tuple[str, str, float]:
    return QUANTITIES.get(base, (base, "SI", 1.0))


def actuator_groups(result) -> list[list[str]]:
    """The actuator's state names grouped by quantity (one panel each), in state order."""
    groups: dict[tuple[str, str], list[str]] = {}
    for n in result.state_names[13:]:
        groups.setdefault(_quantity(_base(n))[:2], []).append(n)
    return list(groups.values())


def plot_actuator_states(result, names: list[str], *, ax=None) -> list:
    """The actuator states ``names`` (one quantity, e.g. every p_a_i and p_b_i) against time
    in the unit of :data:`QUANTITIES`, labelled by their state names; the second name kind
    of a panel (p_b after p_a) dashed. Returns the lines."""
    ax = axes_or_new(ax)
    label, unit, factor = _quantity(_base(names[0]))
    kinds = list(dict.fromkeys(_base(n) for n in names))
    lines, values = [], []
    for n in names:
        v = factor * result.state(n)
        values.append(v)
        leg = int(n.rpartition("_")[2]) - 1
        ls = "-" if kinds.index(_base(n)) == 0 else "--"
        lines.append(
            ax.plot(result.t, v, color=_LEG_COLORS[leg % 6], ls=ls, label=column_name(n))[0]
        )
    keep_min_span(ax, np.array(values), 1e-6, relative=1e-3)
    mark_stop(ax, result)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(f"{label} ({unit})")
    if len(names) > 6:  # two rows of legend above the data: headroom for them
        lo, hi = ax.get_ylim()
        ax.set_ylim(lo, hi + 0.45 * (hi - lo))
        ax.legend(ncols=6, fontsize="x-small", loc="upper center")
    else:
        ax.legend(ncols=3, fontsize="small")
    ax.grid(True, alpha=0.3)
    return lines


def plot_inputs(result, *, ax=None) -> list:
    """The inputs against time: voltages V1–V6 (V), a cylinder's valve commands x_v_1 …
    x_v_6 (1) or, in force mode, forces F1–F6 (N)."""
    ax = axes_or_new(ax)
    if result.voltages is None and result.mode == "voltage":  # the actuator's own inputs
        label, unit, _ = _quantity(_base(result.input_names[0]))
        lines = [
            ax.plot(result.t, result.inputs[:, i], color=_LEG_COLORS[i], label=n,
                    ls="-" if i < 3 else "--")[0]
            for i, n in enumerate(result.input_names)
        ]  # fmt: skip
        keep_min_span(ax, result.inputs, 1e-6, relative=1e-3)
        mark_stop(ax, result)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"{label} ({unit})")
        ax.legend(ncols=3, fontsize="small")
        ax.grid(True, alpha=0.3)
        return lines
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
    keep_min_span(ax, result.inputs, 1e-6, relative=1e-3)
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

    groups = (
        []
        if result.state_names[13:] == tuple(f"i_{i}" for i in range(1, 7))
        else (actuator_groups(result))
    )
    extra = max(len(groups) - 1, 0)  # quantities beyond the first: a full-width row each
    if fig is None:
        fig = Figure(figsize=(11, 8 + 2.4 * extra), layout="constrained")
    else:
        fig.clear()
        if fig.get_layout_engine() is None:
            fig.set_layout_engine("constrained")
    gs = fig.add_gridspec(3 + extra, 2)
    ax_legs = fig.add_subplot(gs[0:2, 0])
    ax_pos = fig.add_subplot(gs[0, 1], sharex=ax_legs)
    ax_ang = fig.add_subplot(gs[1, 1], sharex=ax_legs)
    ax_cur = fig.add_subplot(gs[2, 0], sharex=ax_legs)
    ax_in = fig.add_subplot(gs[2, 1], sharex=ax_legs)
    plot_leg_lengths(result, ax=ax_legs)
    plot_position(result, ax=ax_pos)
    plot_angles(result, ax=ax_ang, convention=convention)
    if groups:
        plot_actuator_states(result, groups[0], ax=ax_cur)
        for k, names in enumerate(groups[1:]):
            plot_actuator_states(result, names, ax=fig.add_subplot(gs[3 + k, :], sharex=ax_legs))
    else:
        plot_currents(result, ax=ax_cur)
    plot_inputs(result, ax=ax_in)
    if title is None:
        title = f"{result.description or 'simulation'}\n{result.message}"
    width = int(12 * fig.get_figwidth())  # characters of a medium-size title line
    title = "\n".join(textwrap.fill(line, width) for line in title.split("\n"))
    fig.suptitle(title, fontsize="medium")
    return fig
