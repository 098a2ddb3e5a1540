"""hexadyn reproduce: report sections, the comparison rule, index.md (fast settings)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.report import document as report
from hexadyn.report import scenarios
from hexadyn.report.document import reproduce
from hexadyn.report.scenarios import compare_at_dz


class _Fake:
    """Just enough of a SimulationResult for compare_at_dz."""

    def __init__(self, t, z, ax, ay):
        self.t = t
        self.position = np.column_stack([0 * t, 0 * t, 0.4 + z])
        self._a = np.column_stack([ax, ay, 0 * t])

    def angles(self, convention="xyz"):
        assert convention == "paper"
        return self._a


def test_compare_at_first_crossing_else_largest_dz():
    t = np.linspace(0.0, 4.0, 401)
    z = 0.01 * t  # 10 mm/s: 27 mm at 2.7 s
    c = compare_at_dz(_Fake(t, z, 0.1 * t, -0.05 * t), 0.027)
    assert c.reached and c.when == "dz reached 27 mm"
    assert c.time == pytest.approx(2.7, abs=1e-12)
    assert c.A_x == pytest.approx(0.27, abs=1e-12) and c.A_y == pytest.approx(-0.135, abs=1e-12)
    bump = 0.02 * np.sin(np.pi * t / 4.0)  # never reaches 27 mm, max 20 mm at 2 s
    c = compare_at_dz(_Fake(t, bump, t, t), 0.027)
    assert not c.reached and c.when == "largest dz (20.0 mm)" and c.time == pytest.approx(2.0)


def test_sections_hook_and_index(tmp_path, monkeypatch):
    monkeypatch.setattr(scenarios, "SCENARIO_DURATION", 0.2)
    monkeypatch.setattr(scenarios, "SCENARIO_DT", 0.02)
    monkeypatch.setattr(scenarios, "FIGURE_DPI", 30)
    printed = []
    index = reproduce(
        tmp_path,
        sections=[
            "hexadyn.report.overview:overview_section",
            "hexadyn.no_such_module:report_section",
            "hexadyn.report.scenarios:scenarios_section",
        ],
        echo=printed.append,
    )
    text = index.read_text(encoding="utf-8")
    assert text.startswith("# hexadyn report")
    assert "| `yildiz2012` | 3.357 | 3.3570" in text
    assert "Section unavailable: ModuleNotFoundError" in text
    assert "| S2 (Fig. 15) | paper | 27 | +0.3 | +0.2 |" in text
    assert "largest dz" in text  # 0.2 s never reaches the paper's rises
    assert "| independent ref., yildiz2012_damped | 27 mm at 2.70 s: (+0.231, +0.131) |" in text
    for n in (1, 2, 3, 4):
        for p in (c.label for c in scenarios.SCENARIO_RUNS):
            assert f"](scenario{n}_{p}.png)" in text
            assert (tmp_path / f"scenario{n}_{p}.png").stat().st_size > 1000
        assert (tmp_path / f"scenario{n}_compare.png").exists()
    assert len(printed) == 4 and not any("![" in p for p in printed)
    assert printed[-1].startswith("index.html and 12 animations: ")


def test_default_sections_resolve():
    for name in report.REPORT_SECTIONS:
        assert callable(report.load_section(name)), name
    with pytest.raises(hd.ConfigError, match="module:function"):
        report.load_section("hexadyn.report.document")
