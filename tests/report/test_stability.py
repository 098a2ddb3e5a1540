"""The stability section of ``hexadyn reproduce`` (hexadyn.report.stability)."""

from __future__ import annotations

import matplotlib.pyplot as plt

from hexadyn.report.document import REPORT_SECTIONS
from hexadyn.report.stability import report_section


def test_report_section(tmp_path):
    assert "hexadyn.report.stability:report_section" in REPORT_SECTIONS
    text = report_section(tmp_path)
    assert text.startswith("## Stability")
    assert "pose is frozen" in text and "saddle" in text and "P14" in text
    for f in ("stability_roots.png", "stability_map_xy.png", "stability_map_xz.png",
              "stability_table1.csv"):  # fmt: skip
        assert (tmp_path / f).stat().st_size > 0
        assert f in text
    plt.close("all")
