"""Three outside rigs written as rig files (tests/data/rigs): a 1500 kg flight simulator
(6-6), a 2.5 kg wall-mounted precision stage (6-3) and an irregular 6-6, each with a COM
offset and a tilted gravity vector; info, simulate, eig (at home, its default on a rig that
is not the papers') and verify run on each."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.cli import main

RIGS = sorted((Path(__file__).parent.parent / "data" / "rigs").glob("*.toml"))


def test_the_three_rigs_are_there():
    assert [p.stem for p in RIGS] == [
        "flight_simulator_6-6", "irregular_6-6", "precision_stage_6-3"
    ]  # fmt: skip
    for path in RIGS:
        plat = hd.Platform.from_toml(path)
        model = hd.BondGraphModel(plat)
        assert np.any(plat.com != 0.0)
        assert abs(model.params.gravity[2]) < model.params.g  # tilted
        assert plat.violations(plat.home) == []


@pytest.mark.parametrize("path", RIGS, ids=lambda p: p.stem)
def test_info_simulate_eig_verify(path, tmp_path, capsys):
    plat = hd.Platform.from_toml(path)
    assert main(["info", str(path)]) == 0
    assert "holding voltages" in capsys.readouterr().out
    out = tmp_path / "sim"
    argv = ["simulate", str(path), "--duration", "0.5", "--out", str(out), "--no-progress"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "reached the end of the run" in text
    data = np.loadtxt(out / "simulation.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(data[-1, 1:4], plat.home.position, atol=1e-6)  # held
    assert main(["eig", str(path)]) == 0  # not the papers' rig: its home pose by default
    text = capsys.readouterr().out
    assert "not the papers' rig, so its home pose" in text and "Φ (12×12" in text
    t = plat.home.position
    assert f"pose t = ({t[0]:.4f}, {t[1]:.4f}, {t[2]:.4f}) m" in text
    assert main(["verify", str(path), "--states", "8"]) == 0
    assert "all residuals within bounds" in capsys.readouterr().out
