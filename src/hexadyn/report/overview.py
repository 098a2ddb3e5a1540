"""Report section: the rig and the holding voltage ([Y12] Table 2, Fig. 2, §3.1)."""

from __future__ import annotations

from pathlib import Path

from hexadyn.dynamics.model import BondGraphModel
from hexadyn.geometry.presets import preset
from hexadyn.report.markdown import table

#: presets of the holding-voltage table (docs/model.md, "Where every preset number comes from")
SCENARIO_PRESETS = ("yildiz2012", "yildiz2012_damped")


def overview_section(out_dir: Path) -> str:
    """Set-up and the holding voltage ([Y12] §3.1: 3.357 V holds the platform)."""
    rows = []
    for name in SCENARIO_PRESETS:
        m = BondGraphModel(preset(name))
        home = m.platform.home
        vh = m.holding_voltages(home)
        rows.append(
            [
                f"`{name}`",
                "3.357",
                f"{vh.mean():.4f}",
                f"{vh.min():.4f}–{vh.max():.4f}",
                f"{100 * (vh.mean() / 3.357 - 1):+.2f} %",
            ]
        )
    p = BondGraphModel(preset("yildiz2012")).params
    text = [
        "## Set-up and holding voltage",
        "",
        "The 3×3 (6-3) rig of [Y12] Table 2 and Fig. 2 (docs/model.md). Home pose "
        "t = (0, 0, 0.400) m, R = E, all legs 396.6 mm; strokes [350, 450] mm (inclusive). "
        f"Ra = {p.Ra:g} Ω, Kt = {p.Kt:g} N/A, La = {1e3 * p.La:g} mH.",
        "",
        table(
            [
                "preset",
                "paper V_hold (V)",
                "hexadyn V_hold at home (V)",
                "range over legs",
                "difference",
            ],
            rows,
        ),
        "",
        "The leg-gravity mass m_g is calibrated so that 3.357 V holds home (docs/model.md); the "
        "agreement is by construction, not a prediction.",
    ]
    return "\n".join(text)
