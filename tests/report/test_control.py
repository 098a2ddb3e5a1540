"""The closed-loop section of hexadyn reproduce (hexadyn.report.control)."""

from hexadyn.report.control import report_section
from hexadyn.report.document import REPORT_SECTIONS


def test_closed_loop_section(tmp_path):
    assert "hexadyn.report.control:report_section" in REPORT_SECTIONS
    md = report_section(tmp_path, duration=1.2)
    assert md.startswith("## Closed loop")
    assert "open-loop unstable" in md and "an assumption" in md
    for name in ("control_tracking.png", "control_errors.png", "control_voltages.png"):
        assert f"({name})" in md
        assert (tmp_path / name).stat().st_size > 1000
