"""hexadyn simulate / hexadyn reproduce at the command line: files, summary, one-line errors."""

from __future__ import annotations

import numpy as np
import pytest

from hexadyn.cli import main


def test_simulate_scenario_writes_csv_and_png(tmp_path, capsys):
    rc = main(
        [
            "simulate",
            "yildiz2012",
            "--scenario",
            "1",
            "--duration",
            "0.2",
            "--out",
            str(tmp_path),
            "--dt",
            "0.01",
        ]
    )
    out = capsys.readouterr().out
    assert rc == 0
    assert "status 0: reached the end of the run at t = 0.200000 s" in out
    assert "final leg lengths (m)" in out and "final position" in out
    data = np.loadtxt(tmp_path / "simulation.csv", delimiter=",", skiprows=1)
    assert data.shape[0] == 21
    assert (tmp_path / "simulation.png").stat().st_size > 1000


def test_simulate_stroke_stop_and_csv_inputs(tmp_path, capsys):
    csv = tmp_path / "in.csv"
    csv.write_text("t,V1,V2,V3,V4,V5,V6\n0,2,2,2,2,2,2\n2,2,2,2,2,2,2\n")
    rc = main(
        [
            "simulate",
            "yildiz2012",
            "--inputs",
            str(csv),
            "--out",
            str(tmp_path / "o"),
            "--no-progress",
        ]
    )
    out = capsys.readouterr().out
    assert rc == 0
    assert "stroke minimum 0.35 m" in out


def test_simulate_force_mode(tmp_path, capsys):
    rc = main(
        [
            "simulate",
            "yildiz2012",
            "--forces",
            "3.8",
            "3.8",
            "3.8",
            "3.8",
            "3.8",
            "3.8",
            "--duration",
            "0.1",
            "--out",
            str(tmp_path),
        ]
    )
    assert rc == 0
    assert "force mode" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--voltages", "1", "2", "3"], "expected 6 arguments"),
        (["--scenario", "7"], "invalid choice"),
    ],
)
def test_simulate_usage_errors_exit_2(argv, needle, tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "yildiz2012", *argv, "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and needle in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--scenario", "1", "--duration", "-1"], "--duration must be a positive time"),
        (["--inputs", "missing.csv"], "cannot read input file"),
        (["--scenario", "1", "--method", "Euler"], "unknown method 'Euler'"),
        (["--voltages", "1", "1", "1", "1", "1", "nan", "--duration", "0.1"], "is nan, not finite"),
        (["--scenario", "1", "--duration", "0.1", "--rtol", "0"], "rtol must be a positive"),
    ],
)
def test_simulate_bad_input_one_line_exit_2(argv, needle, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    rc = main(["simulate", "yildiz2012", *argv, "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 2 and needle in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_simulate_csv_missing_column(tmp_path, capsys):
    csv = tmp_path / "bad.csv"
    csv.write_text("t,V1,V2\n0,1,1\n1,1,1\n")
    rc = main(["simulate", "yildiz2012", "--inputs", str(csv), "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 2 and "missing column(s) V3, V4, V5, V6" in err
    assert len(err.strip().splitlines()) == 1


def test_simulate_from_minimum_length_numpy_backend(tmp_path, capsys):
    rc = main(
        [
            "simulate",
            "yildiz2012_damped",
            "--scenario",
            "1",
            "--start",
            "minimum",
            "--backend",
            "numpy",
            "--duration",
            "0.1",
            "--out",
            str(tmp_path),
        ]
    )
    out = capsys.readouterr().out
    assert rc == 0 and "z = 0.35" in out
