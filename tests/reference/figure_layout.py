"""Layout checks of a rendered matplotlib figure, from the renderer's own text extents.

:func:`layout_problems` draws the figure with Agg and lists, in words:

* text outside the figure (any visible, non-empty text whose window extent leaves the
  canvas by more than ``tol`` pixels);
* overlapping text boxes (two texts whose extents intersect by more than ``tol`` pixels in
  both directions; the text of a box drawn around its label counts with its box);
* an axis autoscaled to round-off (an offset or scale text such as "1e−14" on an axis).

Only what the renderer drew counts: tick labels outside the view, invisible artists and
empty strings are skipped.
"""

from __future__ import annotations

import re

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.text import Text
from matplotlib.transforms import Bbox

_ROUND_OFF = re.compile(r"1e\s*[−-]\s*(\d+)")


def _drawn_texts(fig, renderer) -> list[tuple[str, Bbox]]:
    out: list[tuple[str, Bbox]] = []
    ticklabels = set()
    for ax in fig.get_axes():
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            span = hi - lo
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                for lab in (tick.label1, tick.label2):
                    ticklabels.add(id(lab))
                    loc = tick.get_loc()
                    if loc is None or not (lo - 1e-9 * span <= loc <= hi + 1e-9 * span):
                        continue
                    if lab.get_visible() and tick.get_visible() and lab.get_text().strip():
                        out.append((f"tick {lab.get_text()!r}", lab.get_window_extent(renderer)))
    for t in fig.findobj(Text):
        if id(t) in ticklabels or not t.get_visible() or not t.get_text().strip():
            continue
        if t.axes is not None and not t.axes.get_visible():
            continue
        bb = t.get_window_extent(renderer)
        patch = t.get_bbox_patch()
        if patch is not None:
            bb = Bbox.union([bb, patch.get_window_extent(renderer)])
        out.append((repr(t.get_text()[:40]), bb))
    return out


def layout_problems(fig, *, tol: float = 1.0, check_overlap: bool = True) -> list[str]:
    """What is wrong with the layout of ``fig`` (an empty list when nothing is)."""
    canvas = FigureCanvasAgg(fig) if not isinstance(fig.canvas, FigureCanvasAgg) else fig.canvas
    canvas.draw()
    renderer = canvas.get_renderer()
    W, H = fig.bbox.width, fig.bbox.height
    texts = _drawn_texts(fig, renderer)
    problems = []
    for name, bb in texts:
        if bb.x0 < -tol or bb.y0 < -tol or bb.x1 > W + tol or bb.y1 > H + tol:
            problems.append(
                f"text {name} outside the figure: [{bb.x0:.0f}, {bb.x1:.0f}] x "
                f"[{bb.y0:.0f}, {bb.y1:.0f}] px in {W:.0f} x {H:.0f}"
            )
    if check_overlap:
        boxes = np.array([[b.x0, b.y0, b.x1, b.y1] for _, b in texts]).reshape(-1, 4)
        for i in range(len(texts)):
            ox = np.minimum(boxes[i, 2], boxes[i + 1 :, 2]) - np.maximum(
                boxes[i, 0], boxes[i + 1 :, 0]
            )
            oy = np.minimum(boxes[i, 3], boxes[i + 1 :, 3]) - np.maximum(
                boxes[i, 1], boxes[i + 1 :, 1]
            )
            for j in np.flatnonzero((ox > tol) & (oy > tol)):
                problems.append(f"texts {texts[i][0]} and {texts[i + 1 + j][0]} overlap")
    for ax in fig.get_axes():
        for axis in (ax.xaxis, ax.yaxis):
            off = axis.get_offset_text()
            m = _ROUND_OFF.search(off.get_text().replace("$", "").replace("\\mathdefault", ""))
            if off.get_visible() and m and int(m.group(1)) >= 6:
                problems.append(f"axis autoscaled to round-off (offset {off.get_text()!r})")
    return problems
