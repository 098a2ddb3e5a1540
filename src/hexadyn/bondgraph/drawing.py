"""Drawings of bond graphs with matplotlib: SVG, PNG, PDF.

Layout (``render(..., layout=)``): ``"dot"`` — Graphviz's ``dot`` places the elements, routes
the bonds and places every label in boxes measured from the drawn text
(:mod:`hexadyn.bondgraph.layout`; power flows left to right, one frame per leg), so labels
do not overlap and stay readable at the drawing's own size (text 9 pt); ``"builder"`` — the
builders' hand placement (:mod:`hexadyn.bondgraph.stewart`: the platform ports on top, one
column per leg, as in [Y08] Fig. 9; graphs without positions get :func:`spring_layout`);
``"auto"`` (default) — ``dot`` where it is installed, else the builder's placement with a
warning that says how to install Graphviz.

Conventions drawn::

    A ═══════⇀| B     vector bond (double line, its dimension written beside it),
                      half arrow at the power head, causal stroke at the element that
                      receives the effort (here B)

In the SVG every element is a group with id ``element:<name>`` and every bond
``bond:<name>`` (their other parts ``element:<name>:<part>``, ``bond:<name>:<k>``; ids are
unique); text stays text (``svg.fonttype = none``), so a parser can find both.
"""

from __future__ import annotations

import textwrap
import warnings
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hexadyn.bondgraph.graph import BondGraph, BondGraphError
from hexadyn.bondgraph.layout import dot_layout, have_dot

_FACE = {
    "Se": "#dff0d8",
    "Sf": "#dff0d8",
    "I": "#d9e8f5",
    "C": "#d9e8f5",
    "R": "#fbe5d0",
    "TF": "#eeeeee",
    "MTF": "#eeeeee",
    "GY": "#e8e0f0",
    "MGY": "#e8e0f0",
}
_CHAR = 0.058  # data units per character at the default font size
_LINE = 0.17  # data units per text line (half height of one line ≈ 0.5 _LINE... see _box)


#: characters with a dot above that the drawing font lacks or misplaces, as mathtext
_DOTTED = {"Ṫ": r"$\dot{T}$", "ṫ": r"$\dot{t}$", "ẋ": r"$\dot{x}$"}


def _math(text: str) -> str:
    """``text`` with dotted letters written as mathtext (Ṫ_I keeps its dot; θ̇ = θ + U+0307)."""
    for ch, tex in _DOTTED.items():
        text = text.replace(ch, tex)
    out, k = [], 0
    while k < len(text):
        if k + 1 < len(text) and text[k + 1] == "\u0307":
            c = {"θ": r"\theta", "ω": r"\omega", "φ": r"\phi"}.get(text[k], text[k])
            out.append(rf"$\dot{{{c}}}$")
            k += 2
        else:
            out.append(text[k])
            k += 1
    return "".join(out).replace("$$", "")


def _label_lines(text: str) -> list[str]:
    return text.replace(" = ", "\n= ").split("\n")


def _box(el) -> tuple[float, float]:
    """Half width and half height (data units) of an element's label box."""
    if el.is_junction:
        return 0.16, 0.15
    lines = _label_lines(el.label)
    return 0.5 * _CHAR * max(len(s) for s in lines) + 0.08, 0.5 * _LINE * len(lines) + 0.06


def _clip(p: np.ndarray, q: np.ndarray, half: tuple[float, float]) -> np.ndarray:
    """Point where the segment p → q leaves the box of half sizes ``half`` around p."""
    d = q - p
    tx = half[0] / abs(d[0]) if d[0] else np.inf
    ty = half[1] / abs(d[1]) if d[1] else np.inf
    t = min(tx, ty, 0.45)
    return p + t * d


def spring_layout(graph: BondGraph, *, seed: int = 0, iterations: int = 300) -> None:
    """Fruchterman–Reingold positions for elements without ``pos`` (deterministic)."""
    names = list(graph.elements)
    n = len(names)
    if n == 0:
        return
    idx = {m: k for k, m in enumerate(names)}
    rng = np.random.default_rng(seed)
    P = rng.uniform(-1, 1, size=(n, 2)) * np.sqrt(n)
    fixed = np.zeros(n, bool)
    for m, el in graph.elements.items():
        if el.pos is not None:
            P[idx[m]] = el.pos
            fixed[idx[m]] = True
    if fixed.all():
        return
    edges = np.array([(idx[b.tail], idx[b.head]) for b in graph.bonds.values()], int).reshape(-1, 2)
    k = 1.6
    temp = np.sqrt(n)
    for _ in range(iterations):
        D = P[:, None, :] - P[None, :, :]
        dist = np.sqrt((D**2).sum(-1)) + 1e-9
        F = (D / dist[..., None] * (k**2 / dist)[..., None]).sum(1)
        for a, b in edges:
            d = P[a] - P[b]
            dd = np.sqrt(d @ d) + 1e-9
            f = d / dd * dd**2 / k
            F[a] -= f
            F[b] += f
        step = (
            F
            / (np.sqrt((F**2).sum(-1))[:, None] + 1e-9)
            * np.minimum(np.sqrt((F**2).sum(-1)), temp)[:, None]
        )
        P[~fixed] += step[~fixed]
        temp *= 0.985
    for m, el in graph.elements.items():
        if el.pos is None:
            el.pos = (float(P[idx[m], 0]), float(P[idx[m], 1]))


def _fmt_value(a: np.ndarray) -> str:
    a = np.atleast_1d(a)
    if a.size == 1:
        return f"{a[0] + 0.0:.3g}"  # (+ 0.0: no "-0")
    return "‖·‖ " + f"{float(np.linalg.norm(a)):.3g}"


def render(
    graph: BondGraph,
    *,
    ax: Any = None,
    values: Any = None,
    causality: bool = True,
    compact: bool = True,
    title: str | None = None,
    fontsize: float | None = None,
    layout: str = "auto",
):
    """Draw ``graph`` on ``ax`` (a new Figure when None); returns the Figure.

    Parameters
    ----------
    graph : BondGraph
    ax : matplotlib Axes, optional (builder layout only; the dot layout sizes its own figure)
    values : BondValues, optional
        Annotate every bond with its effort e and flow f (the norm for vector bonds).
    causality : bool
        Draw the causal strokes (bonds without one are drawn without).
    compact : bool
        Frame each leg's 0–1 junction pair as the papers' "1.0" port ([Y08] Figs. 3–5).
    fontsize : float, optional
        Element labels, pt (default 9 with dot, 7 with the builder layout).
    layout : {"auto", "dot", "builder"}
        See the module docstring.
    """
    if layout not in ("auto", "dot", "builder"):
        raise BondGraphError(f"layout {layout!r}: use 'auto', 'dot' or 'builder'")
    if layout == "auto":
        layout = "dot" if have_dot() and ax is None else "builder"
        if layout == "builder" and ax is None:
            warnings.warn(
                "Graphviz 'dot' not found: the bond graph is drawn with the builder's "
                "placement (labels may crowd); apt-get install graphviz for the dot layout",
                stacklevel=2,
            )
    if layout == "dot":
        if ax is not None:
            raise BondGraphError("the dot layout sizes its own figure: pass ax=None")
        return _render_dot(graph, values=values, causality=causality, compact=compact,
                           title=title, fontsize=9.0 if fontsize is None else fontsize)  # fmt: skip
    return _render_builder(graph, ax=ax, values=values, causality=causality, compact=compact,
                           title=title, fontsize=7.0 if fontsize is None else fontsize)  # fmt: skip


#: the key under every drawing
_KEY = (
    "half arrow: power direction · red stroke: causality (the element at the stroke "
    "receives the effort) · double line: vector bond, dimension in [ ]"
)
_KEY_VALUES = " · blue: effort e and flow f (SI; ‖·‖ for vectors)"


def _ports(graph: BondGraph, compact: bool) -> dict[str, tuple[str, str]]:
    if not (compact and graph.meta.get("kind") == "mechanism"):
        return {}
    out = {}
    for n, el in graph.elements.items():
        if el.kind == "0" and n.startswith(("0_L_", "0_th_")) and "1_" + n[2:] in graph.elements:
            out["port_" + n[2:]] = (n, "1_" + n[2:])
    return out


def _bond_text(b, values) -> str:
    dim = f"[{b.dim}] " if b.dim > 1 else ""
    if values is not None and b.name in values.effort:
        e, f = _fmt_value(values.effort[b.name]), _fmt_value(values.flow[b.name])
        return f"{dim}e {e}\nf {f}"
    return dim.strip()


def _end(P: np.ndarray, first: bool):
    """(end point, unit tangent out of the curve, unit normal) at an end of a Bézier path."""
    p, q = (P[0], P[1]) if first else (P[-1], P[-2])
    d = p - q
    if not np.hypot(*d):
        d = p - (P[3] if first else P[-4])
    t = d / (np.hypot(*d) or 1.0)
    return p, t, np.array([-t[1], t[0]])


def _render_dot(graph, *, values, causality, compact, title, fontsize):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import FancyBboxPatch, PathPatch
    from matplotlib.path import Path as MPath

    scratch = Figure(dpi=72)
    renderer = FigureCanvasAgg(scratch).get_renderer()

    sizes: dict[tuple[str, float], tuple[float, float]] = {}

    def measure(text: str, size: float) -> tuple[float, float]:
        if (text, size) not in sizes:
            t = scratch.text(0, 0, text, fontsize=size, linespacing=1.3)
            bb = t.get_window_extent(renderer)
            t.remove()
            sizes[text, size] = (bb.width, bb.height)
        return sizes[text, size]

    fs, fs_bond, fs_sub = fontsize, 0.8 * fontsize, 0.85 * fontsize
    node_text, xlabel_text = {}, {}
    for n, el in graph.elements.items():
        if el.is_junction:
            node_text[n] = (el.kind, 1.2 * fs)
            sub = el.label[1:].strip()
            if sub:
                xlabel_text[n] = (_math(sub), fs_sub)
        else:
            node_text[n] = ("\n".join(_math(s) for s in _label_lines(el.label)), fs)
    bond_text = {}
    for b in graph.bonds.values():
        txt = _bond_text(b, values)
        if txt:
            bond_text[b.name] = (txt, fs_bond)
    ports = _ports(graph, compact)
    lay = dot_layout(graph, measure, node_text=node_text, bond_text=bond_text,
                     xlabel_text=xlabel_text, ports=ports)  # fmt: skip

    head = title if title is not None else graph.name
    if graph.figure:
        head += f"  ({graph.figure})"
    key = _KEY + (_KEY_VALUES if values is not None else "")
    pad = 12.0
    W = max(lay.size[0] + 2 * pad, 360.0)
    per_char = measure("x" * 40, 0.85 * fs)[0] / 40
    key = textwrap.fill(key, max(int((W - 2 * pad) / per_char), 20))
    key_h = measure(key, 0.85 * fs)[1] + 8.0
    top = measure(head, 1.4 * fs)[1] + 14.0
    H = lay.size[1] + top + key_h + 2 * pad
    fig = Figure(figsize=(W / 72, H / 72), dpi=72)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, W)
    ax.set_ylim(0, H)
    ax.axis("off")
    ox, oy = pad + 0.5 * (W - 2 * pad - lay.size[0]), pad + key_h

    def at(p):
        return (p[0] + ox, p[1] + oy)

    for ck, (x0, y0, x1, y1, label, lp) in lay.clusters.items():
        port = ck.startswith("port_")
        patch = FancyBboxPatch(at((x0, y0)), x1 - x0, y1 - y0,
                               boxstyle="round,pad=0,rounding_size=4", fill=not port,
                               fc="#f6f6f6", ec="#999" if port else "#ccc",
                               ls=(0, (3, 2)) if port else "-", lw=0.6, zorder=0)  # fmt: skip
        ax.add_artist(patch)
        patch.set_gid(f"cluster:{ck}")
        ax.text(*at(lp), label, fontsize=0.8 * fs if port else 0.95 * fs, color="#777",
                ha="center", va="center", zorder=1)  # fmt: skip
    for b in graph.bonds.values():
        P = lay.bonds[b.name] + [ox, oy]
        codes = [MPath.MOVETO] + [MPath.CURVE4] * (len(P) - 1)
        path = MPath(P, codes)
        gid = f"bond:{b.name}"
        arts = []
        if b.dim > 1:  # a double line: a wide black stroke with a white core
            arts.append(ax.add_artist(PathPatch(path, fill=False, lw=2.6, ec="k", zorder=2)))
            arts.append(ax.add_artist(PathPatch(path, fill=False, lw=0.9, ec="w", zorder=2.1)))
        else:
            arts.append(ax.add_artist(PathPatch(path, fill=False, lw=0.9, ec="k", zorder=2)))

        z, t, nrm = _end(P, False)
        barb = z - 8.0 * t + 5.0 * nrm
        arts.append(ax.plot([z[0], barb[0]], [z[1], barb[1]], color="k", lw=0.9, zorder=3)[0])
        if causality and b.stroke is not None:
            e, _, en = _end(P, b.stroke == b.tail)
            s0, s1 = e - 6.0 * en, e + 6.0 * en
            arts.append(ax.plot([s0[0], s1[0]], [s0[1], s1[1]], color="#b00000", lw=1.5,
                                zorder=3)[0])  # fmt: skip
        if b.name in lay.labels:
            arts.append(ax.text(*at(lay.labels[b.name]), bond_text[b.name][0], fontsize=fs_bond,
                                color="#1f4e9e" if values is not None else "#555",
                                ha="center", va="center", linespacing=1.3, zorder=4))  # fmt: skip
        for k, art in enumerate(arts):
            art.set_gid(gid if k == 0 else f"{gid}:{k}")
    for n, el in graph.elements.items():
        x, y = at(lay.nodes[n])
        gid = f"element:{n}"
        txt, size = node_text[n]
        w, h = measure(txt, size)
        if el.is_junction:
            d = max(w, h) + 6.0
            circ = FancyBboxPatch((x - d / 2, y - d / 2), d, d, boxstyle="circle,pad=0",
                                  fc="white", ec="k", lw=0.7, zorder=5)  # fmt: skip
            ax.add_artist(circ)
            t = ax.text(x, y, txt, fontsize=size, fontweight="bold", ha="center", va="center",
                        zorder=6)  # fmt: skip
            circ.set_gid(gid + ":node")
            if n in lay.xlabels:
                t2 = ax.text(*at(lay.xlabels[n]), xlabel_text[n][0], fontsize=fs_sub,
                             ha="center", va="center", color="#333", zorder=6)  # fmt: skip
                t2.set_gid(gid + ":label")
        else:
            bw, bh = w + 12.0, h + 8.0
            box = FancyBboxPatch((x - bw / 2, y - bh / 2), bw, bh,
                                 boxstyle="round,pad=0,rounding_size=3",
                                 fc=_FACE.get(el.kind, "white"), ec="#444", lw=0.6,
                                 zorder=5)  # fmt: skip
            ax.add_artist(box)
            box.set_gid(gid + ":box")
            t = ax.text(x, y, txt, fontsize=size, ha="center", va="center", linespacing=1.3,
                        zorder=6)  # fmt: skip
        t.set_gid(gid)
    ax.text(pad, H - pad, head, fontsize=1.4 * fs, ha="left", va="top")
    ax.text(pad, pad, key, fontsize=0.85 * fs, color="#555", ha="left", va="bottom",
            linespacing=1.3)  # fmt: skip
    return fig


def _render_builder(
    graph: BondGraph,
    *,
    ax: Any = None,
    values: Any = None,
    causality: bool = True,
    compact: bool = True,
    title: str | None = None,
    fontsize: float = 7.0,
):
    """The builders' hand placement (the drawing before the dot layout)."""
    from matplotlib.figure import Figure
    from matplotlib.patches import FancyBboxPatch

    if any(el.pos is None for el in graph.elements.values()):
        spring_layout(graph)
    pos = {n: np.array(el.pos, dtype=float) for n, el in graph.elements.items()}
    xy = np.array(list(pos.values()))
    lo, hi = xy.min(0) - 1.4, xy.max(0) + 1.0
    if ax is None:
        size = np.clip((hi - lo) * 0.9, 3.0, 40.0)
        fig = Figure(figsize=(float(size[0]), float(size[1]) + 0.6))
        ax = fig.add_axes((0.01, 0.01, 0.98, 0.92))
    fig = ax.figure
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.axis("off")
    boxes = {n: _box(el) for n, el in graph.elements.items()}

    # ---------------------------------------------------------------- bonds
    for b in graph.bonds.values():
        p0, p1 = pos[b.tail], pos[b.head]
        a = _clip(p0, p1, boxes[b.tail])
        z = _clip(p1, p0, boxes[b.head])
        d = z - a
        L = float(np.hypot(*d)) or 1.0
        t = d / L
        nrm = np.array([-t[1], t[0]])
        gid = f"bond:{b.name}"
        arts = []
        offs = (0.0,) if b.dim == 1 else (-0.03, 0.03)
        for o in offs:
            (ln,) = ax.plot(*np.c_[a + o * nrm, z + o * nrm], color="k", lw=0.8)
            arts.append(ln)
        # half arrow at the head: one barb on the normal's side
        barb = z - 0.16 * t + 0.1 * nrm
        (ln,) = ax.plot([z[0], barb[0]], [z[1], barb[1]], color="k", lw=0.8)
        arts.append(ln)
        if causality and b.stroke is not None:
            e = z if b.stroke == b.head else a
            s0, s1 = e - 0.11 * nrm, e + 0.11 * nrm
            (ln,) = ax.plot([s0[0], s1[0]], [s0[1], s1[1]], color="#b00000", lw=1.4)
            arts.append(ln)
        mid = 0.5 * (a + z)
        if b.dim > 1:
            arts.append(
                ax.text(
                    *(mid - 0.12 * nrm),
                    str(b.dim),
                    fontsize=fontsize * 0.7,
                    color="#555",
                    ha="center",
                    va="center",
                )
            )
        if values is not None and b.name in values.effort:
            txt = f"e {_fmt_value(values.effort[b.name])}\nf {_fmt_value(values.flow[b.name])}"
            arts.append(
                ax.text(
                    *(mid + 0.2 * nrm),
                    txt,
                    fontsize=fontsize * 0.62,
                    color="#1f4e9e",
                    ha="center",
                    va="center",
                    linespacing=0.9,
                )
            )
        # one id per bond (its first line); the rest "bond:<name>:<part>" (ids stay unique)
        for k, art in enumerate(arts):
            art.set_gid(gid if k == 0 else f"{gid}:{k}")

    # ---------------------------------------------------------------- "1.0" ports
    if compact and graph.meta.get("kind") == "mechanism":
        for n, el in graph.elements.items():
            if el.kind == "0" and n.startswith(("0_L_", "0_th_")):
                partner = "1_" + n[2:]
                if partner in pos:
                    p, q = pos[n], pos[partner]
                    x0, y0 = min(p[0], q[0]) - 0.3, min(p[1], q[1]) - 0.28
                    w, h = abs(p[0] - q[0]) + 0.6, abs(p[1] - q[1]) + 0.56
                    patch = FancyBboxPatch(
                        (x0, y0),
                        w,
                        h,
                        boxstyle="round,pad=0.02",
                        fill=False,
                        ls=(0, (3, 2)),
                        lw=0.6,
                        ec="#888",
                    )
                    ax.add_patch(patch)
                    patch.set_gid(f"port:{n}")
                    ax.text(
                        x0 + w + 0.05,
                        y0 + h / 2,
                        "1.0",
                        fontsize=fontsize * 0.7,
                        color="#888",
                        va="center",
                    )

    # ---------------------------------------------------------------- elements
    for n, el in graph.elements.items():
        x, y = pos[n]
        gid = f"element:{n}"
        if el.is_junction:
            txt = ax.text(
                x,
                y,
                el.kind,
                fontsize=fontsize * 1.25,
                fontweight="bold",
                ha="center",
                va="center",
                bbox=dict(boxstyle="circle,pad=0.18", fc="white", ec="k", lw=0.6),
            )
            txt.set_gid(gid)
            sub = el.label[1:].strip()
            if sub:
                t2 = ax.text(
                    x + 0.2,
                    y + 0.2,
                    sub,
                    fontsize=fontsize * 0.75,
                    ha="left",
                    va="bottom",
                    color="#333",
                )
                t2.set_gid(gid + ":label")
            continue
        txt = ax.text(
            x,
            y,
            "\n".join(_label_lines(el.label)),
            fontsize=fontsize,
            ha="center",
            va="center",
            linespacing=1.0,
            bbox=dict(boxstyle="round,pad=0.25", fc=_FACE.get(el.kind, "white"), ec="#444", lw=0.5),
        )
        txt.set_gid(gid)

    # ---------------------------------------------------------------- groups, title, key
    groups: dict[str, list[np.ndarray]] = {}
    for n, el in graph.elements.items():
        if el.group.startswith("leg "):
            groups.setdefault(el.group, []).append(pos[n])
    for gname, pts in groups.items():
        P = np.array(pts)
        ax.text(
            P[:, 0].mean(), lo[1] + 0.3, gname, fontsize=fontsize * 1.1, ha="center", color="#444"
        )
    head = title if title is not None else graph.name
    if graph.figure:
        head += f"  ({graph.figure})"
    ax.set_title(head, fontsize=fontsize * 1.5, loc="left")
    key = _KEY.replace("dimension in [ ]", "dimension beside it")
    key += _KEY_VALUES if values is not None else ""
    width = max(int((hi[0] - lo[0]) / (_CHAR * 0.8)), 20)
    ax.text(lo[0] + 0.1, lo[1] + 0.05, textwrap.fill(key, width), fontsize=fontsize * 0.8,
            color="#555")  # fmt: skip
    return fig


def save(fig: Any, path: str | Path, *, dpi: int = 110) -> Path:
    """Write a figure from :func:`render` (format from the suffix: .svg, .png, .pdf)."""
    import matplotlib

    path = Path(path)
    fmt = path.suffix.lower().lstrip(".")
    if fmt not in ("svg", "png", "pdf"):
        raise BondGraphError(f"output {str(path)!r}: use a .svg, .png or .pdf file name")
    path.parent.mkdir(parents=True, exist_ok=True)
    with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": "hexadyn"}):
        fig.savefig(path, format=fmt, dpi=dpi)
    return path


def render_view(
    model: Any,
    view: str,
    out: str | Path,
    *,
    x: Any = None,
    u: Any = None,
    leg: int = 1,
    drive: str = "voltage",
    causality: bool = True,
) -> Path:
    """Build, assign causality (SCAP), optionally evaluate at (x, u), draw and save one view.

    ``model`` is a BondGraphModel (needed for values) or a Platform (structure only).
    """
    from hexadyn.bondgraph.bond_values import evaluate
    from hexadyn.bondgraph.causality import assign_causality
    from hexadyn.bondgraph.stewart import stewart_graph

    g = stewart_graph(model, view, leg=leg, drive=drive)
    if causality:
        assign_causality(g)
    values = None
    if x is not None:
        if not hasattr(model, "rhs"):
            raise BondGraphError("values on the bonds need a BondGraphModel, not a Platform")
        values = evaluate(g, model, x, u)
    fig = render(g, values=values, causality=causality)
    return save(fig, out)


def render_all_views(
    model: Any,
    out_dir: str | Path,
    *,
    x: Any = None,
    u: Any = None,
    leg: int = 1,
    formats: Sequence[str] = ("svg", "png"),
    views: Iterable[str] | None = None,
) -> list[Path]:
    """Draw every view of the mechanism into ``out_dir``; returns the written paths.

    File names ``bondgraph_<view>.<fmt>``. With a state ``x`` (19,) (and input ``u``) the
    bonds carry their efforts and flows. Views a mechanism lacks are skipped (a
    force-driven model has no motor views).
    """
    from hexadyn.bondgraph.stewart import VIEWS

    out_dir = Path(out_dir)
    paths: list[Path] = []
    for view in views or VIEWS:
        for fmt in formats:
            paths.append(
                render_view(model, view, out_dir / f"bondgraph_{view}.{fmt}", x=x, u=u, leg=leg)
            )
    return paths
