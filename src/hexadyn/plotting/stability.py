"""Figures of the stability analysis: roots in the complex plane ([Y12] Fig. 11) and
workspace maps. Plot functions take ``ax=`` and return figures/artists; none calls
``plt.show()``.

The two root clusters sit three orders of magnitude apart (mechanical −2 … −31 s⁻¹,
electrical near −Ra/La ≈ −6 640 s⁻¹), so :func:`plot_roots` draws them in two panels with
their own real axes (a broken axis), like the papers' figure but readable; real roots are
drawn one row per pose. :func:`plot_table1_ranks` sets the model against Table 1 rank by
rank. Grid axes gamma, theta, upsilon are labelled A_x, A_y, A_z (their convention's angles).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.analysis.eigen import electrical_mask
from hexadyn.analysis.scan import StabilityScan
from hexadyn.errors import ParameterError, StateError

__all__ = ["plot_roots", "plot_stability_map", "plot_table1_ranks", "plot_workspace_maps"]


def _is_comparison(obj: Any) -> bool:
    return hasattr(obj, "paper_mechanical") and hasattr(obj, "scan")


def _roots_of(results: Any) -> tuple[NDArray, NDArray | None, NDArray]:
    """(Φ eigenvalues (N, 12), full eigenvalues (N, 18) or None, electrical mask (N, 12)).

    Duck-typed (an EigenAnalysis has 1-D ``phi_eigenvalues``, a StabilityScan 2-D ones), so
    results from a re-imported module copy still plot."""
    if _is_comparison(results):
        results = results.scan
    if hasattr(results, "phi_eigenvalues") and hasattr(results, "electrical"):
        phi = np.asarray(results.phi_eigenvalues)
        fev = results.full_eigenvalues
        if phi.ndim == 1:
            return (
                phi[None],
                None if fev is None else np.asarray(fev)[None],
                results.electrical[None],
            )
        return phi, None if fev is None else np.asarray(fev), np.asarray(results.electrical)
    if (
        isinstance(results, Sequence)
        and results
        and all(hasattr(r, "phi_eigenvalues") for r in results)
    ):
        return (
            np.stack([r.phi_eigenvalues for r in results]),
            np.stack([r.full_eigenvalues for r in results]),
            np.stack([r.electrical for r in results]),
        )
    ev = np.atleast_2d(np.asarray(results, dtype=complex))
    if ev.ndim != 2 or ev.shape[-1] != 12:
        raise StateError(
            f"plot_roots takes eigen-analysis results or Φ eigenvalues (N, 12), got {ev.shape}"
        )
    return ev, None, electrical_mask(ev)


def _cluster_name(results: Any) -> str:
    """The fast cluster's title: the motor's electrical cluster, or another actuator's."""
    kind = getattr(results, "actuator", None)
    if kind is None:  # a scan (or a comparison): its model's actuator
        model = getattr(results, "model", None)
        kind = getattr(getattr(model, "actuator", None), "kind", "linear-dc")
    motor = kind in ("linear-dc", "ballscrew")
    return "electrical cluster (≈ −Ra/La)" if motor else f"actuator cluster ({kind})"


def _real_only(phi: NDArray, fev: NDArray | None) -> bool:
    scale = max(float(np.abs(phi).max()), 1.0) if phi.size else 1.0
    ok = float(np.abs(phi.imag).max(initial=0.0)) <= 1e-9 * scale
    return ok and (fev is None or float(np.abs(fev.imag).max(initial=0.0)) <= 1e-9 * scale)


def plot_roots(
    results: Any,
    *,
    ax: Sequence[Any] | None = None,
    labels: Sequence[str] | None = None,
    paper: Any = None,
    full: bool = False,
    title: str | None = None,
    color_by: Any = None,
    color_label: str | None = None,
):
    """Roots of Φ, mechanical and electrical clusters side by side (a broken real axis).

    When every root is real (the papers' Table 1 points) the vertical axis is the pose — one
    row per pose, P1 at the top — instead of an empty imaginary axis; otherwise it is Im λ
    (the complex plane, [Y12] Fig. 11).

    Parameters
    ----------
    results : EigenAnalysis, list of them, StabilityScan, Table1Comparison, or (N, 12) array
        Eigenvalues in s⁻¹.
    ax : pair of matplotlib Axes, optional
        (mechanical panel, electrical panel); default: a new figure with two panels.
    labels : sequence of str, optional
        One name per pose (e.g. "P1" … "P14"), the row labels of the real-roots layout.
    paper : Table1Comparison or True, optional
        Overlay the papers' Table 1 roots (open black markers). ``True`` works when
        ``results`` is a :class:`~hexadyn.analysis.table1.Table1Comparison`.
    full : bool
        Also draw the pose modes of the full linearisation (the six roots of the full 18×18
        system nearest zero, red crosses), including the unstable ones on the right.
    color_by : (N,) array, optional
        Colour each pose's roots by this value, with a colourbar titled ``color_label``
        (default in the complex plane with several poses: the pose's index).

    Returns
    -------
    fig : matplotlib Figure
    artists : dict
        "mechanical", "electrical" (lists of PathCollections), "paper", "full",
        "colorbar" (or None).
    """
    from matplotlib.figure import Figure

    if paper is True:
        paper = results if _is_comparison(results) else None
        if paper is None:
            raise ParameterError("paper=True needs a Table1Comparison as results")
    phi, fev, elec = _roots_of(results)
    n = phi.shape[0]
    real = _real_only(phi, fev if full else None)
    if color_by is None and not real and n > 1:
        color_by, color_label = np.arange(n, dtype=float), color_label or "pose index"
    if color_by is not None:
        color_by = np.asarray(color_by, dtype=float).ravel()
        if color_by.shape != (n,):
            raise ParameterError(f"color_by has {color_by.size} values for {n} poses")
    if ax is None:
        height = (2.9 if n == 1 else float(np.clip(1.6 + 0.22 * n, 3.6, 7.5))) if real else 4.2
        fig = Figure(figsize=(10, height), layout="constrained")
        axes = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.6, 1]})
    else:
        axes = list(ax)
        if len(axes) != 2:
            raise ParameterError("ax must be a pair of Axes (mechanical, electrical)")
        fig = axes[0].figure
    am, ae = axes
    art: dict[str, Any] = {"mechanical": [], "electrical": [], "paper": [], "full": []}
    norm = None
    if color_by is not None:
        from matplotlib.colors import Normalize

        lo, hi = float(np.nanmin(color_by)), float(np.nanmax(color_by))
        norm = Normalize(lo, hi if hi > lo else lo + 1.0)

    def y_of(k: int, values: NDArray) -> NDArray:
        return np.full(values.shape, float(k)) if real else values.imag

    def style(k: int, size: int) -> dict:
        if color_by is None:
            return {"s": 22, "color": "C0"}
        return {"s": 22, "c": np.full(size, color_by[k]), "cmap": "viridis", "norm": norm}

    for k in range(n):
        m = ~elec[k]
        mech, el = phi[k, m], phi[k, ~m]
        art["mechanical"].append(
            am.scatter(mech.real, y_of(k, mech), zorder=3, label="model" if k == 0 else None,
                       **style(k, mech.size))
        )  # fmt: skip
        art["electrical"].append(ae.scatter(el.real, y_of(k, el), zorder=3, **style(k, el.size)))
        if full and fev is not None:
            pose_modes = fev[k][np.argsort(np.abs(fev[k].real))[:6]]
            art["full"].append(
                am.scatter(pose_modes.real, y_of(k, pose_modes), marker="x", s=30, color="C3",
                           label="full linearisation (pose modes)" if k == 0 else None,
                           zorder=4)
            )  # fmt: skip
    if paper is not None:
        pm = np.asarray(paper.paper_mechanical)
        rows = np.repeat(np.arange(pm.shape[0], dtype=float), pm.shape[1])
        art["paper"].append(
            am.scatter(pm.ravel(), rows if real else np.zeros(pm.size), s=60, facecolors="none",
                       edgecolors="k", linewidths=0.8, label="paper (Table 1)", zorder=2)
        )  # fmt: skip
        pe = [(k, v) for k, v in enumerate(paper.paper_electrical) if v is not None]
        if pe:
            vals = np.concatenate([v for _, v in pe])
            ys = np.concatenate([np.full(len(v), float(k)) for k, v in pe])
            art["paper"].append(
                ae.scatter(vals, ys if real else np.zeros_like(vals), s=60, facecolors="none",
                           edgecolors="k", linewidths=0.8, zorder=2)
            )  # fmt: skip
    for a, name in ((am, "mechanical cluster"), (ae, _cluster_name(results))):
        a.set_xlabel("Re λ (1/s)")
        a.set_title(name, fontsize=10)
        a.grid(alpha=0.3)
        if real:
            a.set_ylim(n - 0.5, -0.5)  # first pose on top
            if labels is not None and n <= 40:
                a.set_yticks(range(n), [str(s) for s in labels[:n]])
            elif n == 1:
                a.set_yticks([])
            elif n <= 40:
                a.set_yticks(range(n))
        else:
            a.axhline(0.0, color="0.6", lw=0.6, zorder=1)
    am.axvline(0.0, color="k", lw=0.8, zorder=1)
    mech_all = phi[~elec]
    if mech_all.size and not np.any(mech_all):  # every slow root is exactly 0 (marginal)
        am.set_xlim(-1.0, 1.0)
        if not real:
            am.set_ylim(-1.0, 1.0)
        am.text(0.5, 0.9, "all zero: conserved quantities", transform=am.transAxes,
                ha="center", fontsize=9)  # fmt: skip
    if real:
        if n > 1 or labels is not None:
            am.set_ylabel("pose (every root is real)" if labels is not None else "pose (index)")
        ae.tick_params(labelleft=labels is None)
    else:
        am.set_ylabel("Im λ (1/s)")
    # broken-axis marks between the panels
    d = 0.015
    kw = dict(transform=am.transAxes, color="k", clip_on=False, lw=0.8)
    am.plot((1 - d, 1 + d), (-d, +d), **kw)
    am.plot((1 - d, 1 + d), (1 - d, 1 + d), **kw)
    kw["transform"] = ae.transAxes
    ae.plot((-d, +d), (-d, +d), **kw)
    ae.plot((-d, +d), (1 - d, 1 + d), **kw)
    if paper is not None or full:  # below the panels, clear of the roots
        fig.legend(*am.get_legend_handles_labels(), fontsize=8, ncols=3, loc="outside lower center")
    art["colorbar"] = None
    if color_by is not None:
        from matplotlib.cm import ScalarMappable

        sm = ScalarMappable(norm=norm, cmap="viridis")
        art["colorbar"] = fig.colorbar(sm, ax=list(axes), label=color_label or "value")
    if title is None:
        where = "per pose" if real else "in the complex plane"
        title = f"Roots of Φ (pose frozen) {where}, cf. [Y12] Fig. 11"
    fig.suptitle(title, fontsize=11)
    return fig, art


def plot_table1_ranks(comparison: Any, *, ax=None, band: float = 0.05):
    """The model's mechanical roots against the papers' Table 1, rank by rank.

    Log axes of |λ| (s⁻¹): one point per pose and rank (roots sorted by magnitude), the 1:1
    line and a ±``band`` (default 5 %) band about it; ranks told apart by marker and colour.
    Returns (figure, axes).
    """
    from matplotlib.figure import Figure

    if not _is_comparison(comparison):
        raise ParameterError("plot_table1_ranks needs a Table1Comparison (hd.table1_points)")
    if ax is None:
        ax = Figure(figsize=(5.8, 5.2), layout="constrained").add_subplot()
    fig = ax.figure
    model = np.abs(np.asarray(comparison.mechanical, dtype=float))
    paper = np.abs(np.asarray(comparison.paper_mechanical, dtype=float))
    lo, hi = 0.8 * min(model.min(), paper.min()), 1.25 * max(model.max(), paper.max())
    x = np.geomspace(lo, hi, 50)
    ax.fill_between(x, (1 - band) * x, (1 + band) * x, color="0.85", lw=0,
                    label=f"±{100 * band:g} %")  # fmt: skip
    ax.plot(x, x, color="k", lw=0.8, label="1:1")
    markers = "osD^vP"
    for r in range(model.shape[1]):
        ax.scatter(paper[:, r], model[:, r], s=26, marker=markers[r % 6], color=f"C{r}",
                   edgecolors="k", linewidths=0.3, zorder=3, label=f"rank {r + 1}")  # fmt: skip
    from matplotlib.ticker import FixedLocator, NullFormatter, ScalarFormatter

    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(lo, hi)
    ax.set_ylim(lo, hi)
    ticks = [t for t in (1, 2, 3, 5, 10, 20, 30, 50, 100, 200, 500) if lo <= t <= hi]
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(FixedLocator(ticks))
        axis.set_major_formatter(ScalarFormatter())
        axis.set_minor_formatter(NullFormatter())
    ax.set_aspect("equal")
    ax.set_xlabel("|λ| paper, Table 1 (1/s)")
    ax.set_ylabel("|λ| model (1/s)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="upper left", ncols=2)
    ax.set_title(
        f"mechanical roots, rank by rank ({model.shape[0]} poses): "
        f"rms log ratio {comparison.rms_log_ratio:.3f}",
        fontsize=9,
    )
    return fig, ax


_AX_INDEX = {"x": 0, "y": 1, "z": 2, "gamma": 3, "theta": 4, "upsilon": 5}
_AX_UNIT = {"x": "m", "y": "m", "z": "m", "gamma": "rad", "theta": "rad", "upsilon": "rad"}
#: plot names of the grid axes (the keyword names gamma, theta, upsilon are A_x, A_y, A_z)
_AX_NAME = {"x": "x", "y": "y", "z": "z", "gamma": "A_x", "theta": "A_y", "upsilon": "A_z"}
_QTY_LABEL = {
    "slowest_mechanical": "slowest mechanical pole of Φ, max Re λ (1/s)",
    "full_max_real_part": "largest Re λ of the full linearisation (1/s)",
    "max_real_part": "largest Re λ of Φ (1/s)",
    "fastest_mechanical": "fastest mechanical pole of Φ (1/s)",
    "electrical_max": "slowest electrical pole of Φ (1/s)",
}


def plot_stability_map(
    scan: StabilityScan,
    quantity: str = "slowest_mechanical",
    *,
    axes: tuple[str, str] | None = None,
    at: dict[str, float] | None = None,
    ax: Any = None,
    cmap: str | None = None,
    colorbar: bool = True,
):
    """A workspace slice coloured by a per-pose stability quantity (grid scans only).

    Parameters
    ----------
    scan : StabilityScan from :func:`hexadyn.stability_grid`
    quantity : str
        "slowest_mechanical" (Φ's slowest mechanical pole), "full_max_real_part" (largest real
        part of the full linearisation; needs ``full=True``), or another
        :meth:`StabilityScan.quantity` name.
    axes : (str, str), optional
        The two grid axes of the slice, from x, y, z, gamma, theta, upsilon; default the two
        with more than one value.
    at : dict, optional
        For grids with more than two non-trivial axes: the value of each other axis (the
        nearest grid value is used); default the middle of each.
    ax : matplotlib Axes, optional

    Returns
    -------
    QuadMesh
        The coloured mesh (``.figure`` is the figure; ``.colorbar`` set if drawn).
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import TwoSlopeNorm

    if scan.grid is None:
        raise ParameterError("plot_stability_map needs a grid scan (hexadyn.stability_grid)")
    names = list(scan.grid)
    if axes is None:
        axes_ = tuple(k for k in names if len(scan.grid[k]) > 1)
        if len(axes_) != 2:
            raise ParameterError(
                f"the grid varies along {list(axes_)}; pass axes=(a, b) to choose a slice"
            )
        axes = axes_  # type: ignore[assignment]
    for a in axes:
        if a not in _AX_INDEX:
            raise ParameterError(f"unknown grid axis {a!r}; expected one of {names}")
    values = scan.grid_values(quantity)
    index: list[Any] = []
    for k in names:
        if k in axes:
            index.append(slice(None))
        else:
            g = scan.grid[k]
            target = (at or {}).get(k, g[len(g) // 2])
            index.append(int(np.argmin(np.abs(g - target))))
    sl = values[tuple(index)]
    if names.index(axes[0]) > names.index(axes[1]):
        sl = sl.T
    # sl has shape (len(axis0), len(axis1)); pcolormesh wants (rows = axis1, cols = axis0)
    X, Y = scan.grid[axes[0]], scan.grid[axes[1]]
    if ax is None:
        fig, ax = plt.subplots(figsize=(5.2, 4.2), layout="constrained")
    data = np.ma.masked_invalid(sl.T)
    norm = None
    auto = cmap is None
    if auto:
        cmap = "viridis"
    if data.count():
        lo, hi = float(data.min()), float(data.max())
        if auto and lo < 0.0 < hi:  # both signs: diverging map centred on 0
            norm = TwoSlopeNorm(vcenter=0.0, vmin=lo, vmax=hi)
            cmap = "RdBu_r"
        elif auto and lo > 0.0:  # all unstable: a warm map
            cmap = "Reds"
    mesh = ax.pcolormesh(X, Y, data, shading="nearest", cmap=cmap, norm=norm)
    ax.set_xlabel(f"{_AX_NAME[axes[0]]} ({_AX_UNIT[axes[0]]})")
    ax.set_ylabel(f"{_AX_NAME[axes[1]]} ({_AX_UNIT[axes[1]]})")
    ax.set_aspect("auto")
    fixed = ", ".join(
        f"{_AX_NAME[k]} = {scan.grid[k][i] + 0.0:.4g} {_AX_UNIT[k]}"
        for k, i in zip(names, index, strict=True)
        if k not in axes
    )
    ax.set_title(f"{_QTY_LABEL.get(quantity, quantity)}\n{fixed}", fontsize=8)
    if colorbar:
        mesh.colorbar = ax.figure.colorbar(mesh, ax=ax, label="1/s")
    return mesh


def plot_workspace_maps(scan: StabilityScan, *, axes: tuple[str, str] | None = None, at=None):
    """Two maps of a grid scan side by side: Φ's slowest mechanical pole and the largest real
    part of the full linearisation (needs ``full=True``). Returns (figure, (mesh, mesh))."""
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2), layout="constrained")
    m1 = plot_stability_map(scan, "slowest_mechanical", axes=axes, at=at, ax=a1)
    m2 = plot_stability_map(scan, "full_max_real_part", axes=axes, at=at, ax=a2)
    motor = _cluster_name(scan).startswith("electrical")
    fig.suptitle(
        "Stability over the workspace: Φ (pose frozen, left) vs full linearisation at constant "
        f"holding {'voltages' if motor else 'inputs'} (right; > 0: open-loop unstable)",
        fontsize=9,
    )
    return fig, (m1, m2)
