"""``hexadyn bondgraph`` input handling: --input without --state, --state files (missing, non-numeric)."""

from __future__ import annotations

import numpy as np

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
