"""Graph layout of a bond graph by Graphviz ``dot`` (https://graphviz.org): :func:`dot_layout`.

The drawing (:mod:`hexadyn.bondgraph.drawing`) measures every label with matplotlib and
passes the sizes to ``dot`` as fixed node and label boxes (points), so the layout reserves
exactly the room the drawn text needs: labels cannot overlap elements, bonds' effort/flow
labels or each other. Power flows left to right (``rankdir=LR``: sources and motors left,
the platform right); each leg (with its motor) is a cluster, each leg's 0–1 pair (the
papers' "1.0" port, [Y08] Figs. 3–5) a cluster inside it. ``dot`` returns the positions,
the bonds' spline paths and the label positions (``-Tjson``), in points, y up.

``dot`` is a system program (Debian/Ubuntu: ``apt-get install graphviz``; macOS:
``brew install graphviz``); :func:`have_dot` says whether it is on the PATH.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from hexadyn.bondgraph.graph import BondGraph, BondGraphError

__all__ = ["DotLayout", "dot_layout", "have_dot"]

#: seconds ``dot`` may take for one graph (the full mechanism takes ~0.3 s)
DOT_TIMEOUT = 60.0


def have_dot() -> bool:
    """Whether Graphviz's ``dot`` program is on the PATH."""
    return shutil.which("dot") is not None


@dataclass
class DotLayout:
    """Positions from ``dot`` (points, y up).

    Attributes
    ----------
    size : (W, H) of the drawing
    nodes : name -> (x, y) centre of each element
    bonds : name -> (P, 2) Bézier control points (cubic segments: P[0], then triples)
    labels : bond name -> (x, y) centre of its label box
    xlabels : element name -> (x, y) centre of its outside label (junction names)
    clusters : cluster key -> (x0, y0, x1, y1, label, (lx, ly))
    """

    size: tuple[float, float]
    nodes: dict[str, tuple[float, float]] = field(default_factory=dict)
    bonds: dict[str, np.ndarray] = field(default_factory=dict)
    labels: dict[str, tuple[float, float]] = field(default_factory=dict)
    xlabels: dict[str, tuple[float, float]] = field(default_factory=dict)
    clusters: dict[str, tuple] = field(default_factory=dict)


def _q(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _box_label(w: float, h: float) -> str:
    """An HTML-like label of a fixed size (points) that ``dot`` reserves as it is."""
    w, h = max(int(np.ceil(w)), 1), max(int(np.ceil(h)), 1)
    return (
        f'<<TABLE BORDER="0" CELLPADDING="0" CELLSPACING="0" FIXEDSIZE="TRUE" WIDTH="{w}" '
        f'HEIGHT="{h}"><TR><TD FIXEDSIZE="TRUE" WIDTH="{w}" HEIGHT="{h}"> </TD></TR></TABLE>>'
    )


def _leg_of(group: str) -> str | None:
    m = re.fullmatch(r"(?:leg|motor) (\d+)", group)
    return m.group(1) if m else None


def dot_source(
    graph: BondGraph,
    node_size: Mapping[str, tuple[float, float]],
    label_size: Mapping[str, tuple[float, float]],
    xlabel_size: Mapping[str, tuple[float, float]],
    *,
    ports: Mapping[str, tuple[str, str]] | None = None,
) -> str:
    """The DOT text of ``graph`` with fixed node sizes and label boxes (points).

    ``ports``: cluster key -> (element, element) pairs drawn as one framed port.
    """
    lines = [
        "digraph bondgraph {",
        "  graph [rankdir=LR, nodesep=0.12, ranksep=0.35, splines=true, forcelabels=true, "
        'outputorder=edgesfirst, pad=0.1, margin=0, fontsize=9, fontname="DejaVu Sans"];',
        '  node [fixedsize=true, label="", margin=0];',
        "  edge [arrowhead=none, arrowtail=none];",
    ]
    placed: set[str] = set()

    def node(n: str, indent: str) -> str:
        el = graph.elements[n]
        w, h = node_size[n]
        shape = "circle" if el.is_junction else "box"
        attrs = f"shape={shape}, width={w / 72:.4f}, height={h / 72:.4f}"
        if n in xlabel_size:
            attrs += f", xlabel={_box_label(*xlabel_size[n])}"
        placed.add(n)
        return f"{indent}{_q(n)} [{attrs}];"

    legs: dict[str, list[str]] = {}
    for n, el in graph.elements.items():
        k = _leg_of(el.group)
        if k is not None:
            legs.setdefault(k, []).append(n)
    port_of = {}
    for key, pair in (ports or {}).items():
        for n in pair:
            port_of[n] = key
    for k, members in sorted(legs.items(), key=lambda kv: int(kv[0])):
        lines.append(f"  subgraph {_q('cluster_leg_' + k)} {{")
        lines.append(f'    label="leg {k}"; labeljust=l; fontsize=9; margin=6;')
        done: set[str] = set()
        for n in members:
            key = port_of.get(n)
            if key is not None and key not in done:
                done.add(key)
                lines.append(f"    subgraph {_q('cluster_' + key)} {{")
                lines.append('      label="1.0"; labeljust=r; fontsize=8; margin=4; style=dashed;')
                lines += [node(m, "      ") for m in ports[key] if m in graph.elements]
                lines.append("    }")
            elif key is None:
                lines.append(node(n, "    "))
        lines.append("  }")
    lines += [node(n, "  ") for n in graph.elements if n not in placed]
    for b in graph.bonds.values():
        attrs = f"id={_q(b.name)}"
        if b.name in label_size:
            attrs += f", label={_box_label(*label_size[b.name])}"
        lines.append(f"  {_q(b.tail)} -> {_q(b.head)} [{attrs}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _point(s: str) -> tuple[float, float]:
    x, y = s.split(",")[:2]
    return float(x), float(y)


def _spline(pos: str) -> np.ndarray:
    pts = [_point(t) for t in pos.split() if not t.startswith(("s,", "e,"))]
    return np.array(pts, dtype=float)


def dot_layout(
    graph: BondGraph,
    measure: Callable[[str, float], tuple[float, float]],
    *,
    node_text: Mapping[str, tuple[str, float]],
    bond_text: Mapping[str, tuple[str, float]],
    xlabel_text: Mapping[str, tuple[str, float]],
    node_pad: tuple[float, float] = (8.0, 6.0),
    ports: Mapping[str, tuple[str, str]] | None = None,
) -> DotLayout:
    """Lay out ``graph`` with ``dot``.

    Parameters
    ----------
    measure : (text, fontsize pt) -> (width, height) pt of the text as it will be drawn
    node_text, bond_text, xlabel_text : name -> (text, fontsize) of each label
    node_pad : (x, y) points added around an element's text (its box)

    Raises
    ------
    BondGraphError
        ``dot`` is not installed, failed, or did not finish in :data:`DOT_TIMEOUT` s.
    """
    if not have_dot():
        raise BondGraphError(
            "the bond-graph layout needs Graphviz's 'dot' program: apt-get install graphviz "
            "(or brew install graphviz), or draw with layout='builder'"
        )
    node_size = {}
    for n, el in graph.elements.items():
        w, h = measure(*node_text[n])
        if el.is_junction:
            d = max(w, h) + 6.0
            node_size[n] = (d, d)
        else:
            node_size[n] = (w + 2 * node_pad[0], h + 2 * node_pad[1])
    label_size = {k: measure(*v) for k, v in bond_text.items()}
    label_size = {k: (w + 4.0, h + 2.0) for k, (w, h) in label_size.items()}
    xlabel_size = {k: measure(*v) for k, v in xlabel_text.items()}
    src = dot_source(graph, node_size, label_size, xlabel_size, ports=ports)
    try:
        run = subprocess.run(
            ["dot", "-Tjson"], input=src, capture_output=True, text=True, timeout=DOT_TIMEOUT
        )
    except subprocess.TimeoutExpired as exc:
        raise BondGraphError(f"dot did not finish within {DOT_TIMEOUT:g} s") from exc
    if run.returncode != 0:
        raise BondGraphError(f"dot failed: {run.stderr.strip().splitlines()[-1:]}")
    data = json.loads(run.stdout)
    x0, y0, x1, y1 = (float(v) for v in data["bb"].split(","))
    out = DotLayout(size=(x1 - x0, y1 - y0))
    gvid: dict[int, str] = {}
    for obj in data.get("objects", []):
        name = obj.get("name", "")
        if "bb" in obj:  # a cluster
            bx0, by0, bx1, by1 = (float(v) for v in obj["bb"].split(","))
            lp = _point(obj["lp"]) if "lp" in obj else (bx0, by1)
            out.clusters[name.removeprefix("cluster_")] = (
                bx0 - x0, by0 - y0, bx1 - x0, by1 - y0, obj.get("label", ""),
                (lp[0] - x0, lp[1] - y0),
            )  # fmt: skip
            continue
        if name in graph.elements and "pos" in obj:
            gvid[obj["_gvid"]] = name
            px, py = _point(obj["pos"])
            out.nodes[name] = (px - x0, py - y0)
            if "xlp" in obj:
                lx, ly = _point(obj["xlp"])
                out.xlabels[name] = (lx - x0, ly - y0)
    for edge in data.get("edges", []):
        b = graph.bonds.get(edge.get("id", ""))
        if b is None or gvid.get(edge["tail"]) != b.tail or gvid.get(edge["head"]) != b.head:
            raise BondGraphError(f"dot returned an edge {edge.get('id')!r} of no bond")
        P = _spline(edge["pos"])
        out.bonds[b.name] = P - [x0, y0]
        if "lp" in edge:
            lx, ly = _point(edge["lp"])
            out.labels[b.name] = (lx - x0, ly - y0)
    missing = set(graph.bonds) - set(out.bonds)
    if missing or set(graph.elements) - set(out.nodes):
        raise BondGraphError(f"dot left out bonds or elements: {sorted(missing)[:3]}")
    return out
