"""``hexadyn track``: the 3-2-1 and the Stewart platform from one command, outputs, and the
one-line refusals of options that do not apply."""

from __future__ import annotations

import pytest

import hexadyn as hd
from hexadyn.cli import main, track_cmd


def _err(argv, capsys) -> str:
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    return err


def test_track_liu_writes_the_table_and_figures(tmp_path, capsys):
    rc = main(["track", "liu2012", "--duration", "1.0", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0
    assert "RMS error" in out and "gamma" in out and "peak |input|" in out
    for f in ("tracking.csv", "tracking.png", "errors.png", "forces.png"):
        assert (tmp_path / f).stat().st_size > 0
    header = (tmp_path / "tracking.csv").read_text().splitlines()[0]
    assert header.startswith("t,X,Y,Z,gamma,beta,alpha,X_des") and header.endswith("F6")


def test_track_dispatches_on_the_leg_kind_and_refuses_lqr_on_3_2_1(capsys):
    assert main(["track", "liu2012", "--scale", "1"]) == 2
    assert "outside the workspace at t = 0 s: drive 1" in capsys.readouterr().err
    assert set(track_cmd.TRACKERS) >= {"pss", "ups"}  # one command, dispatch on leg kind
    assert track_cmd.defaults_for(hd.preset("liu2012"))["trajectory"] == "ellipse"
    assert main(["track", "liu2012", "--controller", "lqr"]) == 2
    assert "lqr" in capsys.readouterr().err


def test_track_liu_planar_prints_the_instability(capsys):
    rc = main(["track", "liu2012", "--model", "planar", "--duration", "1.0"])
    out = capsys.readouterr().out
    assert rc == 0 and "UNSTABLE" in out and "5.745" in out


def test_track_stewart_writes_the_table_and_figures(tmp_path, capsys):
    rc = main(["track", "yildiz2012", "--duration", "0.6", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0
    assert "controller ctc" in out and "RMS error" in out and "saturated" in out
    for f in ("tracking.csv", "tracking.png", "errors.png", "voltages.png"):
        assert (tmp_path / f).stat().st_size > 0
    assert "3-2-1 platform only" in _err(["track", "yildiz2012", "--model", "planar"], capsys)


def test_track_stewart_sampled_with_noise(capsys):
    argv = ["track", "yildiz2012", "--duration", "0.1", "--rate", "1000", "--noise", "1e-5"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "zero-order hold at 1000 Hz, leg-length noise 1e-05 m" in out


@pytest.mark.slow  # 10-20 s: compiles and runs a whole loop (make test-slow)
def test_track_stewart_lqg_with_encoders(capsys):
    argv = ["track", "yildiz2012", "--trajectory", "step", "--controller", "lqr", "--rate",
            "1000", "--encoder-noise", "1e-5", "--encoder-resolution", "1e-6", "--ekf",
            "--duration", "0.2"]  # fmt: skip
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "controller lqr with the extended Kalman filter" in out
    assert "encoders 1e-06 m step, 1e-05 m noise, 1 sample(s) delay" in out


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["yildiz2012", "--ekf", "--rate", "1000"], "--ekf needs encoders"),
        (["yildiz2012", "--encoder-noise", "1e-5"], "need a sampled run: give --rate"),
        (
            ["yildiz2012", "--encoder-noise", "1e-5", "--rate", "1000", "--noise", "1e-5"],
            "exclude each other",
        ),
        (["liu2012", "--encoder-noise", "1e-5"], "are for the Stewart platform's compiled loop"),
        (
            ["liu2012", "--noise", "-1", "--rate", "100"],
            "measurement noise σ = -1.0 (m, rad) must be finite and >= 0",
        ),
        (["yildiz2012", "--rate", "100", "--noise", "-1"], "noise σ = -1.0 m must be finite"),
        (
            ["yildiz2012", "--plant-error", "0.2"],
            "--plant-error 0.2 is for the 3-2-1 platform only",
        ),
        (["yildiz2012", "--perturb", "1e-3"], "--perturb 0.001 is for the 3-2-1 platform only"),
        (["yildiz2012", "--pid", "--controller", "pd"], "it has no effect with --controller pd"),
        (["yildiz2012", "--pid", "--controller", "lqr"], "it has no effect with --controller lqr"),
        (["liu2012", "--pid", "--controller", "pd"], "it has no effect with --controller pd"),
        (["liu2012", "--perturb", "1e-3"], "it has no effect with --model full"),
        (["liu2012", "--perturb", "1e-3", "--model", "planar"], "no effect with --model planar"),
    ],
)
def test_options_that_do_not_apply_are_refused(argv, needle, capsys):
    assert needle in _err(["track", *argv, "--duration", "0.01"], capsys)


@pytest.mark.parametrize("platform", ["liu2012", "yildiz2012"])
@pytest.mark.parametrize("value", ["0", "-1", "nan"])
def test_duration_zero_or_negative_is_refused_in_both_branches(platform, value, capsys):
    err = _err(["track", platform, "--duration", value], capsys)
    assert f"duration must be > 0 s, got {float(value):g} s (--duration)" in err


def test_track_refuses_to_overwrite_without_force(tmp_path, capsys):
    """A second run into the same folder is refused before any work (the first run's files
    are untouched); --force writes them again, atomically (no temporary file is left)."""
    argv = ["track", "yildiz2012", "--duration", "0.2", "--out", str(tmp_path)]
    assert main(argv) == 0
    before = (tmp_path / "tracking.csv").read_bytes()
    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "tracking.csv" in err and "--force" in err
    assert (tmp_path / "tracking.csv").read_bytes() == before
    assert main([*argv, "--force"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "errors.png", "tracking.csv", "tracking.png", "voltages.png"
    ]  # fmt: skip


def test_stewart_header_prints_the_api_gains_and_the_band_of_the_summary(capsys):
    """The default ω_n is the API's 20 rad/s, printed; the settle column is computed with the
    0.1 mm / 0.1 mrad band that is printed, the same as report()."""
    from hexadyn.control.closed_loop import default_circle, track
    from hexadyn.dynamics.model import BondGraphModel

    argv = ["track", "yildiz2012", "--duration", "1", "--rate", "1000"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "gains: PD: K_P = 400.0 1/s², K_D = 40.0 1/s (omega_n = 20 rad/s, zeta = 1)" in out
    assert "last exit from a 0.1 mm / 0.1 mrad band" in out
    row = next(ln for ln in out.splitlines() if ln.split()[:2] == ["x", "m"])
    model = BondGraphModel(hd.preset("yildiz2012"))
    res = track(model, default_circle(model), duration=1.0, rate=1000)
    settle = res.report(0.5)["errors"]["x"]["settle"]
    assert float(row.split()[-1]) == pytest.approx(settle, abs=1e-3)
    assert main([*argv[:3], "0.1", "--controller", "pd"]) == 0
    assert "omega_n = 20 rad/s, zeta = 1" in capsys.readouterr().out
    assert main([*argv[:3], "0.1", "--omega-n", "15"]) == 0
    assert "omega_n = 15 rad/s" in capsys.readouterr().out
    err = _err([*argv[:3], "0.1", "--controller", "lqr", "--omega-n", "15"], capsys)
    assert "no effect with --controller lqr" in err


def test_oversized_track_runs_are_refused_at_once(capsys):
    err = _err(["track", "yildiz2012", "--duration", "0.2", "--rate", "1e9"], capsys)
    assert "2e+08 samples would need about 134 GiB" in err and "--max-memory" in err
    err = _err(["track", "yildiz2012", "--duration", "1e6"], capsys)
    assert "134 GiB" in err and "limit of 2 GiB" in err
    argv = ["track", "yildiz2012", "--duration", "0.2", "--rate", "1e9", "--max-memory", "200"]
    assert "2e+08 steps of work" in _err(argv, capsys)
    err = _err(["track", "yildiz2012", "--duration", "0.1", "--max-memory", "1e-6"], capsys)
    assert "limit of 1e-06 GiB" in err


def test_oversized_3_2_1_runs_are_refused_at_once(capsys):
    err = _err(["track", "liu2012", "--duration", "1e7"], capsys)
    assert "1e+09 samples would need about" in err and "limit of 2 GiB" in err
    err = _err(["track", "liu2012", "--duration", "1", "--rate", "1e9"], capsys)
    assert "1e+09 samples" in err


def test_track_stewart_minimum_time_move(capsys):
    argv = ["track", "yildiz2012", "--move", "0.02", "-0.01", "0.015", "2", "-1", "3", "--deg"]
    assert main(argv + ["--voltage-limit", "8", "--rate", "1000"]) == 0
    out = capsys.readouterr().out
    assert "minimum-time move of 0.27" in out and "voltage limit binds" in out
    assert "voltage limit: ±8 V" in out  # the run saturates at the planned limit ...
    saturated = float(out.split("saturated ")[1].split()[0])
    assert saturated < 5.0  # ... and touches it only near the planned peaks (% of the time)
    assert "stroke maximum" in _err(
        ["track", "yildiz2012", "--move", "0", "0", "0.1", "0", "0", "0", "--speed-limit", "1"],
        capsys,
    )
    assert "go with --move" in _err(["track", "yildiz2012", "--speed-limit", "1"], capsys)
    assert "replaces --trajectory" in _err(argv + ["--trajectory", "step"], capsys)
    assert "Stewart-platform" in _err(["track", "liu2012", "--move", *"000000"], capsys)
    assert "needs a leg-speed, voltage, current or force limit" in _err(argv, capsys)


def test_track_move_uses_the_rig_limits(capsys):
    """A rig with an [actuator] table: the move is planned to its limits and tracked with
    its voltage limit as the saturation (not the ±10 V default)."""
    from pathlib import Path

    rig = Path(__file__).resolve().parents[1] / "data" / "rigs" / "flight_simulator_6-6.toml"
    argv = ["track", str(rig), "--move", "0.15", "0", "0.1", "0", "0.05", "0", "--rate", "1000"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "leg speed limit binds" in out and "voltage limit: ±600 V; saturated 0.0 %" in out


@pytest.mark.parametrize(
    "preset, controller, unit",
    [("yildiz2012_ballscrew", "ctc", "voltage"), ("hydraulic66", "pd", "input")],
)
def test_track_runs_other_actuators_with_joint_laws(preset, controller, unit, tmp_path, capsys):
    """Ball screw and cylinder rigs: the derived equations at 1 kHz (docs/actuators.md)."""
    argv = ["track", preset, "--controller", controller, "--trajectory", "step"]
    rc = main([*argv, "--duration", "0.8", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "zero-order hold at 1000 Hz" in out and f"{unit} limit" in out
    header = (tmp_path / "tracking.csv").read_text().splitlines()[0].split(",")
    assert header[-1] == ("V_6" if preset == "yildiz2012_ballscrew" else "x_v_6")
    assert (tmp_path / "voltages.png").stat().st_size > 0


def test_track_refuses_unsupported_actuator_combinations(capsys):
    assert "computed torque (ctc)" in _err(["track", "hydraulic66", "--controller", "ctc"], capsys)
    assert "--move and --ekf" in _err(["track", "hydraulic66", "--move", "0", "0", "0.01",
                                        "0", "0", "0"], capsys)  # fmt: skip
