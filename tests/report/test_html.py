"""report/index.html: the same sections as index.md, the figures, an animation per run, all
local; in headless Chromium (offline) no errors, every image loads, the animation's 3-D
canvas shows the platform and its slider moves it."""

from __future__ import annotations

import functools
import re

import pytest

import hexadyn as hd
from headless_browser import check_page, skip_reason
from hexadyn.errors import ConfigError
from hexadyn.report import control
from hexadyn.report.document import reproduce
from hexadyn.report.html import HtmlSection, markdown_to_html, write_html_report
from hexadyn.report.runs import ReportRun


@pytest.fixture(scope="module")
def small_report(tmp_path_factory):
    """The overview and a 1.2 s closed-loop section (one animation)."""
    out = tmp_path_factory.mktemp("report")
    mp = pytest.MonkeyPatch()
    mp.setattr(control, "report_section", functools.partial(control.report_section, duration=1.2))
    try:
        reproduce(
            out,
            sections=[
                "hexadyn.report.overview:overview_section",
                "hexadyn.report.control:report_section",
            ],
            echo=None,
        )
    finally:
        mp.undo()
    return out


def test_index_html_mirrors_index_md(small_report):
    md = (small_report / "index.md").read_text(encoding="utf-8")
    page = (small_report / "index.html").read_text(encoding="utf-8")
    heads_md = re.findall(r"^## (.+)$", md, flags=re.M)
    heads_html = re.findall(r"<h2>(.+?)</h2>", page)
    assert heads_md == heads_html and len(heads_md) == 2
    assert page.count("<table>") == len(re.findall(r"^\|---", md, flags=re.M)) == 1
    imgs = re.findall(r'<img[^>]+src="([^"]+)"', page)
    assert imgs == re.findall(r"!\[[^]]*\]\(([^)]+)\)", md) and len(imgs) == 3
    assert all((small_report / i).is_file() for i in imgs)
    assert re.search(r'<iframe id="frame0" src="animations/closed_loop.html"', page)
    anim = (small_report / "animations" / "closed_loop.html").read_text(encoding="utf-8")
    assert re.search(r'<script[^>]+src="../assets/plotly.min.js"', anim)
    assert (small_report / "assets" / "plotly.min.js").stat().st_size > 1e6
    assert not re.search(r"(src|href)=\"https?:", page + anim)  # nothing from the network


@pytest.mark.skipif(skip_reason() is not None, reason=str(skip_reason()))
def test_index_html_in_chromium_offline(small_report):
    r = check_page(small_report / "index.html", animation_frame="closed_loop.html")
    assert r.console_errors == [] and r.blocked_requests == []
    assert r.n_images == 3 and r.broken_images == []
    assert r.canvas_std > 5.0, "3-D canvas is blank"
    assert r.slider_change > 0.2, "the slider did not move the platform"


def test_bad_run_names_are_refused(tmp_path):
    with pytest.raises(ConfigError, match="letters, digits and _"):
        write_html_report(tmp_path, "t", [HtmlSection("## s", [ReportRun("a b", "x", None)])])
    twice = [ReportRun("a", "x", None), ReportRun("a", "y", None)]
    with pytest.raises(ConfigError, match="repeated: a"):
        write_html_report(tmp_path, "t", [HtmlSection("## s", twice)])
    assert not list(tmp_path.iterdir())


def test_markdown_tables_and_code():
    html = markdown_to_html("| a | b |\n|---|---|\n| 1 | 2 |\n\n```\nx = 1\n```\n")
    assert "<table>" in html and "<td>1</td>" in html and "<code>x = 1" in html
    assert hd.__version__  # the package imports with the report modules loaded
