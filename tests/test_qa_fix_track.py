"""QA-audit fixes in ``hexadyn track`` and hexadyn.control.liu321 (one test per finding)."""

from __future__ import annotations

import pytest

import hexadyn as hd
from hexadyn.cli import main
from hexadyn.control import liu321


def _err(argv, capsys) -> str:
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    return err


def test_negative_noise_is_a_clear_parameter_error(capsys):
    err = _err(["track", "liu2012", "--noise", "-1", "--rate", "100", "--duration", "0.1"], capsys)
    assert "measurement noise σ = -1.0 (m, rad) must be finite and >= 0" in err
    with pytest.raises(hd.ParameterError, match="std_position σ = -1 must be finite and >= 0"):
        liu321.pose_noise(-1, 0.0)
    with pytest.raises(hd.ParameterError, match="std_rotation σ = nan must be finite"):
        liu321.planar_noise(0.0, float("nan"))


@pytest.mark.parametrize("platform", ["liu2012", "yildiz2012"])
@pytest.mark.parametrize("value", ["0", "-1", "nan"])
def test_duration_zero_or_negative_is_refused_in_both_branches(platform, value, capsys):
    err = _err(["track", platform, "--duration", value], capsys)
    assert f"duration must be > 0 s, got {float(value):g} s (--duration)" in err


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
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
