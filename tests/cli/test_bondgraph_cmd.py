"""``hexadyn bondgraph`` input handling: --input without --state, --state files (missing, non-numeric)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from hexadyn.cli import main


def _err(argv, capsys) -> str:
    rc = main(["bondgraph", "yildiz2012", *argv])
    err = capsys.readouterr().err
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    return err


def test_input_without_state_is_refused(tmp_path, capsys):
    err = _err(["--input", "1,1,1,1,1,1", "--out", str(tmp_path / "g.svg")], capsys)
    assert "--input '1,1,1,1,1,1' sets the inputs at the annotated state: give --state" in err
    assert not (tmp_path / "g.svg").exists()


def test_missing_state_file_says_it_does_not_exist(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    err = _err(["--state", "missing.npy"], capsys)
    assert "--state file 'missing.npy' does not exist" in err
    assert "not a list of numbers" not in err


def test_non_numeric_npy_names_the_state_option(tmp_path, capsys):
    f = tmp_path / "s.npy"
    np.save(f, np.array(["a"] * 19))
    err = _err(["--state", str(f), "--out", str(tmp_path / "g.svg")], capsys)
    assert f"--state file {str(f)!r}: expected 19 numbers, the file holds <U1 data" in err


@pytest.mark.parametrize(
    ("preset", "view", "parts"),
    [
        ("yildiz2012_ballscrew", "leg-motor", "TF 1, MTF 4, GY 1"),
        ("yildiz2012_ballscrew", "motor", "Se 1, I 2, R 2, TF 1, GY 1"),
        ("hydraulic66", "leg-motor", "Sf 2, I 1, C 2"),
        ("hydraulic66", "motor", "Sf 2, C 2, TF 2"),
    ],
)
def test_actuator_views_with_values(preset, view, parts, tmp_path, capsys):
    out = tmp_path / "g.svg"
    rc = main(["bondgraph", preset, "--view", view, "--state", "random:1", "--out", str(out)])
    text = capsys.readouterr().out
    assert rc == 0 and out.stat().st_size > 0
    assert parts in text
    worst = float(re.search(r"worst junction/two-port/power residual (\S+)", text)[1])
    assert worst < 1e-12


def test_actuator_state_file_needs_the_models_state_size(tmp_path, capsys):
    f = tmp_path / "s.npy"
    np.save(f, np.zeros(19))
    rc = main(["bondgraph", "hydraulic66", "--state", str(f), "--out", str(tmp_path / "g.svg")])
    err = capsys.readouterr().err
    assert rc == 2 and f"--state file {str(f)!r}: expected 25 finite numbers, got 19" in err
