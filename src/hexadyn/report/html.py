"""``report/index.html``: the report's sections as one HTML page, with an interactive
animation of each run the sections asked for (:mod:`hexadyn.report.runs`).

Layout of the report folder::

    index.md, index.html, *.png          the sections' text and figures
    assets/plotly.min.js                  one local copy of plotly.js (no CDN)
    animations/<run>.html                 one page per run; it loads ../assets/plotly.min.js

Each section's Markdown is converted by the ``markdown`` package (tables, fenced code) and
followed by a viewer of its runs: a list to pick a run and a frame that shows the run's
animation page (time slider, play, rotate and zoom). Nothing is fetched from the network
when the page is viewed.
"""

from __future__ import annotations

import html as html_escape
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from hexadyn.output_files import write_text
from hexadyn.plotting.animation_html import write_animation_html, write_plotlyjs
from hexadyn.plotting.motion import motion_from
from hexadyn.report.runs import ReportRun

#: frames per report animation (evenly spaced in time)
REPORT_ANIMATION_FRAMES = 80
ASSETS = "assets"
ANIMATIONS = "animations"
_NAME = re.compile(r"^[A-Za-z0-9_]+$")

_STYLE = """
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; margin: 0 auto;
       max-width: 1280px; padding: 0 1.5em 3em; line-height: 1.45; color: #222; }
h1 { font-size: 1.7em; } h2 { margin-top: 2em; border-bottom: 1px solid #ddd; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; }
th { background: #f3f3f3; }
img { max-width: 100%; height: auto; display: block; margin: 0.8em 0; }
code { background: #f4f4f4; padding: 0 0.2em; }
.viewer { border: 1px solid #ccc; border-radius: 4px; padding: 0.6em; margin: 1em 0; }
.viewer iframe { width: 100%; height: 760px; border: 0; }
.viewer select { font-size: 1em; margin: 0 0.5em; }
"""

_VIEWER_JS = """
function hexadynShow(sel) {
  var frame = document.getElementById(sel.dataset.frame);
  frame.src = sel.value;
  document.getElementById(sel.dataset.link).href = sel.value;
}
"""


@dataclass(frozen=True)
class HtmlSection:
    """One section: its Markdown and the runs to animate after it."""

    markdown: str
    runs: Sequence[ReportRun] = ()


def markdown_to_html(text: str) -> str:
    """Markdown → HTML (the ``markdown`` package: tables, fenced code blocks)."""
    import markdown

    return markdown.markdown(text, extensions=["tables", "fenced_code"])


def _viewer(k: int, runs: Sequence[ReportRun]) -> str:
    esc = html_escape.escape
    options = "\n".join(
        f'<option value="{ANIMATIONS}/{r.name}.html">{esc(r.title)}</option>' for r in runs
    )
    first = f"{ANIMATIONS}/{runs[0].name}.html"
    return (
        f'<div class="viewer"><label>Animation: <select id="run{k}" data-frame="frame{k}" '
        f'data-link="link{k}" onchange="hexadynShow(this)">{options}</select></label> '
        f'<a id="link{k}" href="{first}">open on its own</a>'
        f'<iframe id="frame{k}" src="{first}" title="animation"></iframe></div>'
    )


def write_html_report(
    out_dir: str | Path,
    title: str,
    sections: Sequence[HtmlSection],
    *,
    preamble: str = "",
    footer: str = "",
    max_frames: int = REPORT_ANIMATION_FRAMES,
) -> Path:
    """Write ``out_dir/index.html``, ``out_dir/assets/plotly.min.js`` and one
    ``out_dir/animations/<run>.html`` per run.

    Parameters
    ----------
    out_dir : the report folder (exists; the figures the sections link are in it)
    title : page title (plain text)
    sections : the sections in order
    preamble, footer : Markdown before the first and after the last section
    max_frames : frames per animation

    Returns
    -------
    Path of index.html

    Raises
    ------
    ConfigError
        A run name that is not letters, digits and ``_``, or two runs of the same name;
        a run that cannot be animated (:func:`~hexadyn.plotting.motion.motion_from`).
    """
    from hexadyn.errors import ConfigError

    out = Path(out_dir)
    names = [r.name for s in sections for r in s.runs]
    for n in names:
        if not _NAME.match(n):
            raise ConfigError(f"report run name {n!r} must be letters, digits and _")
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise ConfigError(f"report run names must be unique; repeated: {', '.join(sorted(dup))}")
    body = [markdown_to_html(preamble)] if preamble else []
    if names:
        (out / ASSETS).mkdir(exist_ok=True)
        (out / ANIMATIONS).mkdir(exist_ok=True)
        write_plotlyjs(out / ASSETS / "plotly.min.js")
    k = 0
    for sec in sections:
        body.append(markdown_to_html(sec.markdown))
        if not sec.runs:
            continue
        for r in sec.runs:
            motion = motion_from(r.result, r.platform)
            motion.title = r.title
            write_animation_html(
                motion,
                out / ANIMATIONS / f"{r.name}.html",
                max_frames=max_frames,
                plotlyjs=f"../{ASSETS}/plotly.min.js",
            )
        body.append(_viewer(k, sec.runs))
        k += 1
    if footer:
        body.append(markdown_to_html(footer))
    page = (
        '<!doctype html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{html_escape.escape(title)}</title>\n"
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<style>{_STYLE}</style>\n<script>{_VIEWER_JS}</script>\n</head>\n<body>\n"
        + "\n".join(body)
        + "\n</body>\n</html>\n"
    )
    return write_text(out / "index.html", page)


__all__ = ["HtmlSection", "markdown_to_html", "write_html_report"]
