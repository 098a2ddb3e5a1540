"""hexadyn simulate at the command line (hexadyn.cli.simulate_cmd): files, summary, the
default compiled path, one-line errors."""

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


def test_simulate_from_minimum_length(tmp_path, capsys):
    rc = main(
        [
            "simulate",
            "yildiz2012_damped",
            "--scenario",
            "1",
            "--start",
            "minimum",
            "--duration",
            "0.1",
            "--out",
            str(tmp_path),
        ]
    )
    out = capsys.readouterr().out
    assert rc == 0 and "z = 0.35" in out
    assert "compiled Radau IIA (rtol 1e-08, atol 1e-10)" in out  # the default path


def test_simulate_method_names_a_scipy_solver(tmp_path, capsys):
    argv = ["simulate", "yildiz2012", "--scenario", "2", "--duration", "0.05"]
    rc = main([*argv, "--method", "LSODA", "--out", str(tmp_path)])
    assert rc == 0 and "LSODA (rtol 1e-08" in capsys.readouterr().out


def _cli_error(argv, tmp_path, capsys, monkeypatch) -> str:
    monkeypatch.chdir(tmp_path)
    rc = main(["simulate", "yildiz2012", *argv, "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 2 and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
    return err


def test_huge_duration_is_refused_up_front(tmp_path, capsys, monkeypatch):
    err = _cli_error(["--scenario", "1", "--duration", "1e9"], tmp_path, capsys, monkeypatch)
    assert "--duration 1e+09 s at --dt 0.005 s" in err
    assert "2e+11 output samples" in err and "limit of 1e+07" in err


def test_tiny_rtol_is_refused_without_a_scipy_warning(tmp_path, capsys, monkeypatch):
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        err = _cli_error(
            ["--scenario", "1", "--duration", "0.01", "--rtol", "1e-20"],
            tmp_path,
            capsys,
            monkeypatch,
        )
    assert "rtol = 1e-20 is below" in err and "2.22e-14" in err


def test_fixed_step_longer_than_the_run_is_refused(tmp_path, capsys, monkeypatch):
    err = _cli_error(
        ["--scenario", "1", "--duration", "0.01", "--fixed-step", "1"],
        tmp_path,
        capsys,
        monkeypatch,
    )
    assert "fixed_step h = 1 s is longer than the run (0.01 s)" in err


def test_backend_option_is_gone(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "yildiz2012", "--scenario", "1", "--backend", "numpy"])
    assert exc.value.code == 2 and "unrecognized arguments: --backend" in capsys.readouterr().err


def test_unstable_rk4_step_is_refused_naming_h_the_pole_and_the_limit(tmp_path, capsys):
    argv = ["simulate", "yildiz2012", "--voltages", *["3.357"] * 6, "--duration", "0.2"]
    rc = main([*argv, "--fixed-step", "1e-3", "--fixed-method", "rk4", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1
    assert "h = 0.001 s is unstable for rk4" in err and "6666.67 1/s" in err and "2.785" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("times", "start", "end"),
    [((-1.0, 0.5, 2.0), -1.0, 2.0), ((5.0, 5.1, 5.2), 5.0, 5.2), ((-1.0, -0.5, 0.0), -1.0, 0.0)],
)
def test_inputs_default_duration_is_the_series_span(tmp_path, capsys, times, start, end):
    csv = tmp_path / "in.csv"
    rows = "".join(f"{t},3.357,3.357,3.357,3.357,3.357,3.357\n" for t in times)
    csv.write_text("t,V1,V2,V3,V4,V5,V6\n" + rows)
    argv = ["simulate", "yildiz2012", "--inputs", str(csv), "--dt", "0.05", "--no-progress"]
    rc = main([*argv, "--out", str(tmp_path / "o")])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert f"reached the end of the run at t = {end:.6f} s" in out
    t = np.loadtxt(tmp_path / "o" / "simulation.csv", delimiter=",", skiprows=1)[:, 0]
    assert t[0] == pytest.approx(start) and t[-1] == pytest.approx(end)


def test_inputs_duration_past_the_series_end_names_the_span(tmp_path, capsys):
    csv = tmp_path / "in.csv"
    csv.write_text("t,V1,V2,V3,V4,V5,V6\n5,3,3,3,3,3,3\n5.2,3,3,3,3,3,3\n")
    rc = main(["simulate", "yildiz2012", "--inputs", str(csv), "--duration", "1",
               "--out", str(tmp_path / "o")])  # fmt: skip
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "hold=True" not in err
    assert "--duration 1 s runs past the end of" in err and "t = 5 … 5.2 s (0.2 s" in err


def test_fixed_step_count_is_refused_up_front(tmp_path, capsys, monkeypatch):
    """--fixed-step 1e-9 over 2 s is 2e9 steps (the output is thinned to --dt, which does
    not bound the work): refused at once; --max-steps raises the bound."""
    err = _cli_error(["--scenario", "1", "--fixed-step", "1e-9"], tmp_path, capsys, monkeypatch)
    assert "2e+09 steps of work, more than the limit of 1e+08" in err and "--max-steps" in err
    argv = ["--scenario", "1", "--duration", "2e-6", "--fixed-step", "1e-9", "--dt", "1e-6"]
    err = _cli_error([*argv, "--max-steps", "1000"], tmp_path, capsys, monkeypatch)
    assert "2e+03 steps" in err
    rc = main(["simulate", "yildiz2012", *argv, "--max-steps", "1e4", "--out", str(tmp_path)])
    assert rc == 0 and "status 0" in capsys.readouterr().out


def test_output_memory_is_refused_up_front(tmp_path, capsys, monkeypatch):
    argv = ["--scenario", "1", "--duration", "0.1", "--max-memory", "1e-6"]
    err = _cli_error(argv, tmp_path, capsys, monkeypatch)
    assert "GiB of result arrays, more than the limit of 1e-06 GiB" in err
    assert "--max-memory" in err


def test_no_stop_run_names_its_stroke_excursion(tmp_path, capsys):
    argv = ["simulate", "yildiz2012", "--voltages", *["0"] * 6, "--duration", "1", "--no-stop"]
    assert main([*argv, "--out", str(tmp_path)]) == 0
    status = next(ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("status"))
    assert status.startswith("status 0: reached the end of the run at t = 1.000000 s; legs")
    assert "stroke minimum 0.35 m" in status and "went on outside the stroke" in status


def test_convention_applies_to_the_printed_angles(tmp_path, capsys):
    """The summary's final angles follow --convention, as the plot does."""
    from hexadyn.cli.simulate_cmd import summary_in_convention
    from hexadyn.simulation.driver import simulate
    from hexadyn.simulation.scenarios import initial_state, scenario

    argv = ["simulate", "yildiz2012", "--scenario", "2", "--duration", "0.3"]
    for conv in ("paper", "zyx"):
        assert main([*argv, "--convention", conv, "--out", str(tmp_path), "--force"]) == 0
        out = capsys.readouterr().out
        line = next(ln for ln in out.splitlines() if ln.startswith("final angles"))
        assert line.startswith(f"final angles (rad, {conv}): A_x = ")
    model = __import__("hexadyn").BondGraphModel(__import__("hexadyn").preset("yildiz2012"))
    res = simulate(model, initial_state(model), scenario(2).inputs, 0.3, n_points=61)
    a = res.angles("zyx")[-1]
    text = summary_in_convention(res, "zyx")
    assert f"A_x = {a[0]:+.6f}, A_y = {a[1]:+.6f}, A_z = {a[2]:+.6f}" in text
    assert summary_in_convention(res, "xyz") == res.summary()
    assert not np.allclose(res.angles("zyx")[-1], res.angles("xyz")[-1])


def _header(path):
    return path.read_text().splitlines()[0].split(",")


def test_simulate_ballscrew_preset_holds_with_its_own_voltages(tmp_path, capsys):
    rc = main(["simulate", "yildiz2012_ballscrew", "--duration", "0.05", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "holding inputs (ballscrew)" in out and "final currents (A):    0.3357" in out
    header = _header(tmp_path / "simulation.csv")
    assert "i1" in header and "V1" in header and "E_stored" in header


def test_simulate_hydraulic_preset_with_valve_commands(tmp_path, capsys):
    rc = main(
        ["simulate", "hydraulic66", "--valve", "0.01", "0.01", "0.01", "0.01", "0.01", "0.01",
         "--duration", "0.05", "--dt", "0.01", "--out", str(tmp_path)]
    )  # fmt: skip
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "constant valve commands on hydraulic66" in out
    header = _header(tmp_path / "simulation.csv")
    assert {"p_a_1", "p_b_6", "x_v_1", "x_v_6"} <= set(header)
    data = np.loadtxt(tmp_path / "simulation.csv", delimiter=",", skiprows=1)
    assert data.shape[0] == 6
    assert np.all(np.diff(data[:, header.index("L1")]) > 0)  # the valve opens: legs extend


def test_simulate_rig_file_with_a_hydraulic_actuator_table(tmp_path, capsys):
    from importlib.resources import files

    text = (files("hexadyn.geometry.presets") / "hydraulic66.toml").read_text()
    rig = tmp_path / "rig.toml"
    rig.write_text(text)
    rc = main(["simulate", str(rig), "--duration", "0.02", "--out", str(tmp_path / "o")])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "holding inputs (hydraulic)" in out and "p_a_1 =" in out


@pytest.mark.parametrize(
    "args, message",
    [
        (["hydraulic66", "--voltages", *["1"] * 6], "--voltages gives motor voltages, but this"),
        (["hydraulic66", "--scenario", "1"], "--scenario gives motor voltages"),
        (["yildiz2012_ballscrew", "--valve", *["0.1"] * 6], "--valve gives valve commands"),
        (["hydraulic66", "--valve", "0", "2", "0", "0", "0", "0"], "x_v_2 = 2 at t = 0"),
    ],
)
def test_simulate_refuses_inputs_the_actuator_does_not_take(tmp_path, capsys, args, message):
    rc = main(["simulate", *args, "--duration", "0.01", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 2
    assert message in err


def test_simulate_hydraulic_csv_output_drives_a_run_again(tmp_path, capsys):
    first = tmp_path / "a"
    argv = ["simulate", "hydraulic66", "--valve", *["0.01"] * 6, "--duration", "0.02"]
    assert main([*argv, "--dt", "0.01", "--out", str(first)]) == 0
    rc = main(["simulate", "hydraulic66", "--inputs", str(first / "simulation.csv"),
               "--out", str(tmp_path / "b")])  # fmt: skip
    out = capsys.readouterr().out
    assert rc == 0, out
    a = np.loadtxt(first / "simulation.csv", delimiter=",", skiprows=1)
    b = np.loadtxt(tmp_path / "b" / "simulation.csv", delimiter=",", skiprows=1)
    header = _header(first / "simulation.csv")
    k = header.index("L1")
    assert abs(a[-1, k] - b[-1, k]) < 1e-9
