"""The bond-graph section of hexadyn reproduce."""

import xml.etree.ElementTree as ET

from hexadyn.report.bondgraph import REPORT_VIEWS, report_section
from hexadyn.report.document import REPORT_SECTIONS


def test_registered_in_reproduce():
    assert "hexadyn.report.bondgraph:report_section" in REPORT_SECTIONS


def test_section_states_the_causality_argument_and_links_figures(tmp_path):
    md = report_section(tmp_path)
    assert md.startswith("## The bond graph")
    assert "12 storage elements in derivative causality" in md
    assert "every storage element has integral causality" in md
    for view in REPORT_VIEWS:
        assert f"](bondgraph/bondgraph_{view}.svg)" in md  # the image the page shows
        svg = ET.parse(tmp_path / "bondgraph" / f"bondgraph_{view}.svg").getroot()
        assert len(list(svg.iter())) > 100  # a drawing, not an empty page
