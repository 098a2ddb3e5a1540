"""Figures of the stability analysis: roots in the complex plane ([Y12] Fig. 11) and
workspace maps. Plot functions take ``ax=`` and return figures/artists; none calls
``plt.show()``.

The two root clusters sit three orders of magnitude apart (mechanical −2 … −31 s⁻¹,
electrical near −Ra/La ≈ −6 640 s⁻¹), so :func:`plot_roots` draws them in two panels with
their own real axes (a broken axis), like the papers' figure but readable.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.analysis.eigen import electrical_mask
from hexadyn.analysis.scan import StabilityScan
from hexadyn.errors import ParameterError, StateError

__all__ = ["plot_roots", "plot_stability_map", "plot_workspace_maps"]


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


def plot_roots(
    results: Any,
    *,
    ax: Sequence[Any] | None = None,
    labels: Sequence[str] | None = None,
    paper: Any = None,
    full: bool = False,
    title: str | None = None,
):
    """Roots of Φ in the complex plane, mechanical and electrical clusters side by side.

    Parameters
    ----------
    results : EigenAnalysis, list of them, StabilityScan, Table1Comparison, or (N, 12) array
        Eigenvalues in s⁻¹.
    ax : pair of matplotlib Axes, optional
        (mechanical panel, electrical panel); default: a new figure with two panels.
    labels : sequence of str, optional
        One legend label per pose (e.g. "P1" … "P14"); default none (one colour per pose).
    paper : Table1Comparison or True, optional
        Overlay the papers' Table 1 roots (open black markers). ``True`` works when
        ``results`` is a :class:`~hexadyn.analysis.table1.Table1Comparison`.
    full : bool
        Also draw the pose modes of the full linearisation (the six roots of the full 18×18
        system nearest zero, crosses), including the unstable ones on the right half-plane.

    Returns
    -------
    fig : matplotlib Figure
    artists : dict
        "mechanical", "electrical" (lists of PathCollections), "paper", "full".
    """
    import matplotlib.pyplot as plt

    if paper is True:
        paper = results if _is_comparison(results) else None
        if paper is None:
            raise ParameterError("paper=True needs a Table1Comparison as results")
    phi, fev, elec = _roots_of(results)
    if ax is None:
        fig, axes = plt.subplots(
            1, 2, figsize=(10, 4.2), gridspec_kw={"width_ratios": [1.6, 1]}, layout="constrained"
        )
    else:
        axes = list(ax)
        if len(axes) != 2:
            raise ParameterError("ax must be a pair of Axes (mechanical, electrical)")
        fig = axes[0].figure
    am, ae = axes
    n = phi.shape[0]
    cmap = plt.get_cmap("viridis" if n > 10 else "tab10")
    colours = [cmap(k / max(n - 1, 1)) if n > 10 else cmap(k % 10) for k in range(n)]
    art: dict[str, list] = {"mechanical": [], "electrical": [], "paper": [], "full": []}
    for k in range(n):
        lab = labels[k] if labels is not None and k < len(labels) else None
        m = ~elec[k]
        art["mechanical"].append(
            am.scatter(phi[k, m].real, phi[k, m].imag, s=22, color=colours[k], label=lab, zorder=3)
        )
        art["electrical"].append(
            ae.scatter(phi[k, ~m].real, phi[k, ~m].imag, s=22, color=colours[k], zorder=3)
        )
        if full and fev is not None:
            pose_modes = fev[k][np.argsort(np.abs(fev[k].real))[:6]]
            art["full"].append(
                am.scatter(
                    pose_modes.real,
                    pose_modes.imag,
                    marker="x",
                    s=28,
                    color=colours[k],
                    label="full linearisation (pose modes)" if k == 0 else None,
                    zorder=3,
                )
            )
    if paper is not None:
        pm = np.asarray(paper.paper_mechanical).ravel()
        art["paper"].append(
            am.scatter(pm, np.zeros_like(pm), s=60, facecolors="none", edgecolors="k",
                       linewidths=0.8, label="paper (Table 1)", zorder=2)
        )  # fmt: skip
        pe = [v for v in paper.paper_electrical if v is not None]
        if pe:
            pe = np.concatenate(pe)
            art["paper"].append(
                ae.scatter(pe, np.zeros_like(pe), s=60, facecolors="none", edgecolors="k",
                           linewidths=0.8, zorder=2)
            )  # fmt: skip
    for a, name in ((am, "mechanical cluster"), (ae, "electrical cluster (≈ −Ra/La)")):
        a.axhline(0.0, color="0.6", lw=0.6, zorder=1)
        a.set_xlabel("Re λ (1/s)")
        a.set_title(name, fontsize=10)
        a.grid(alpha=0.3)
    am.axvline(0.0, color="k", lw=0.8, zorder=1)
    am.set_ylabel("Im λ (1/s)")
    imax = float(np.abs(phi.imag).max()) if phi.size else 0.0
    for a in (am, ae):
        if imax == 0.0:
            a.set_ylim(-1.0, 1.0)
    # broken-axis marks between the panels
    d = 0.015
    kw = dict(transform=am.transAxes, color="k", clip_on=False, lw=0.8)
    am.plot((1 - d, 1 + d), (-d, +d), **kw)
    am.plot((1 - d, 1 + d), (1 - d, 1 + d), **kw)
    kw["transform"] = ae.transAxes
    ae.plot((-d, +d), (-d, +d), **kw)
    ae.plot((-d, +d), (1 - d, 1 + d), **kw)
    if labels is not None or paper is not None or full:
        am.legend(fontsize=7, ncol=2, loc="best")
    if title is None:
        title = "Roots of Φ (pose frozen) in the complex plane, cf. [Y12] Fig. 11"
    fig.suptitle(title, fontsize=11)
    return fig, art


_AX_INDEX = {"x": 0, "y": 1, "z": 2, "gamma": 3, "theta": 4, "upsilon": 5}
_AX_UNIT = {"x": "m", "y": "m", "z": "m", "gamma": "rad", "theta": "rad", "upsilon": "rad"}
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
    ax.set_xlabel(f"{axes[0]} ({_AX_UNIT[axes[0]]})")
    ax.set_ylabel(f"{axes[1]} ({_AX_UNIT[axes[1]]})")
    ax.set_aspect("auto")
    fixed = ", ".join(
        f"{k} = {scan.grid[k][i] + 0.0:.4g}"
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
    fig.suptitle(
        "Stability over the workspace: Φ (pose frozen, left) vs full linearisation at constant "
        "holding voltages (right; > 0: open-loop unstable)",
        fontsize=9,
    )
    return fig, (m1, m2)
