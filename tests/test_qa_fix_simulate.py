"""QA-audit fixes in hexadyn.simulation.driver and ``hexadyn simulate`` (one test per finding)."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.dynamics import model as dyn_model

sim = importlib.import_module(
    "hexadyn.simulation.driver"
)  # the module (hd.simulate is the function)


def test_state_slices_come_from_the_dynamics_model():
    for name in ("POS", "QUAT", "OMEGA", "VEL", "TWIST", "CURRENT", "N_STATE"):
        assert getattr(sim, name) is getattr(dyn_model, name), name


def _cli_error(argv, tmp_path, capsys, monkeypatch) -> str:
    from hexadyn.cli import main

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


def test_huge_n_points_t_eval_and_fixed_steps_are_refused(model):
    x0 = model.state(model.platform.home)
    u = [3.662] * 6
    with pytest.raises(hd.SimulationError, match=r"n_points = 2e\+11 .* limit of 1e\+07"):
        hd.simulate(model, x0, u, 1e9, n_points=2 * 10**11)
    with pytest.raises(hd.SimulationError, match=r"t_eval has 10000001 output times"):
        hd.simulate(model, x0, u, 1.0, t_eval=np.linspace(0, 1, sim.MAX_OUTPUT_SAMPLES + 1))
    with pytest.raises(hd.SimulationError, match=r"records every step: 1e\+06 s / h = 0\.0001 s"):
        hd.simulate(model, x0, u, 1e6, fixed_step=1e-4)


@pytest.mark.parametrize(
    ("kw", "needle"),
    [
        ({"rtol": 1e-20}, "rtol = 1e-20 is below the smallest relative tolerance"),
        ({"rtol": 0.0}, "rtol must be a positive number, got 0.0"),
        ({"atol": 0.0}, "atol must be a positive number, got 0.0"),
        ({"atol": -1e-9}, "atol must be a positive number, got -1e-09"),
    ],
)
def test_tolerances_validated_as_parameter_errors(model, kw, needle):
    x0 = model.state(model.platform.home)
    with pytest.raises(hd.ParameterError, match=needle):
        hd.simulate(model, x0, [3.662] * 6, 0.01, **kw)


def test_tiny_rtol_at_the_cli_no_scipy_warning(tmp_path, capsys, monkeypatch):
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
