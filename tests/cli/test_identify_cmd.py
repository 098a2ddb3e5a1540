"""hexadyn identify on a log written by hexadyn simulate: estimates, files, one-line errors."""

from __future__ import annotations

import numpy as np
import pytest
import tomlkit

import hexadyn as hd
from hexadyn.cli import main
from hexadyn.geometry.presets import preset_path
from reference.synthetic_runs import multisine


@pytest.fixture(scope="module")
def log(tmp_path_factory):
    """A rig file with m_p and R_L changed, simulated by the CLI under multisine voltages."""
    d = tmp_path_factory.mktemp("rig")
    data = tomlkit.parse(preset_path("yildiz2012_damped").read_text())
    data["model"]["m_p"], data["model"]["R_L"] = 1.52, 0.09
    rig = d / "true.toml"
    rig.write_text(tomlkit.dumps(data))
    model = hd.BondGraphModel(hd.Platform.from_toml(rig))
    t = np.arange(601) * 1e-3
    V = multisine(model, t)
    inputs = d / "inputs.csv"
    np.savetxt(inputs, np.column_stack([t, V]), delimiter=",", comments="",
               header="t,V1,V2,V3,V4,V5,V6")  # fmt: skip
    rc = main(["simulate", str(rig), "--inputs", str(inputs), "--dt", "0.001",
               "--fixed-step", "0.001", "--out", str(d / "sim"), "--no-progress"])  # fmt: skip
    assert rc == 0
    return d / "sim" / "simulation.csv"


def test_identify_writes_the_updated_rig(log, tmp_path, capsys):
    out = tmp_path / "id"
    rc = main(["identify", "yildiz2012_damped", str(log), "--params", "m_p", "R_L",
               "--out", str(out)])  # fmt: skip
    text = capsys.readouterr().out
    assert rc == 0
    assert "m_p" in text and "95 % interval" in text
    model = hd.BondGraphModel(hd.Platform.from_toml(out / "yildiz2012_damped_identified.toml"))
    assert model.params.m_p == pytest.approx(1.52, rel=1e-6)
    assert model.params.R_L == pytest.approx(0.09, rel=1e-5)
    assert (out / "estimates.csv").is_file() and (out / "identification.png").is_file()
    assert "simulation: inputs linear between samples" in text  # told from the currents
    written = (out / "yildiz2012_damped_identified.toml").read_text()
    assert "# kg, Table 2" in written and "# ohm" in written  # the preset's comments kept
    rc = main(["identify", "yildiz2012_damped", str(log), "--params", "m_p", "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2 and "--force" in err and len(err.strip().splitlines()) == 1


def test_bad_parameter_is_one_line(log, tmp_path, capsys):
    rc = main(["identify", "yildiz2012_damped", str(log), "--params", "gravity",
               "--out", str(tmp_path / "x")])  # fmt: skip
    err = capsys.readouterr().err
    assert rc == 2 and "unknown parameter 'gravity'" in err and len(err.strip().splitlines()) == 1
