"""``hexadyn verify`` and :func:`hexadyn.analysis.verify.verify` (docs/two-body-leg.md §6)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.analysis import verify as V
from hexadyn.cli import main

NAMES = [
    "power balance (run)",
    "energy drift (free)",
    "paper vs two-body, m = 0",
    "two-body vs MuJoCo (rigid)",
    "two-body vs mj_forward",
    "loop closure (position)",
    "loop closure (velocity)",
]


def test_verify_twobody_preset_passes():
    pytest.importorskip("mujoco")
    rep = V.verify(hd.preset("yildiz2012_twobody"), n_states=8, duration=0.05)
    assert [r.name for r in rep.rows] == NAMES
    assert rep.passed and all(r.value is not None for r in rep.rows)
    by = {r.name: r for r in rep.rows}
    assert by["two-body vs MuJoCo (rigid)"].value <= 1e-12
    assert 1e-7 < by["two-body vs mj_forward"].value < 1e-3
    assert by["power balance (run)"].value <= 1e-9
    text = rep.table()
    assert "all residuals within bounds" in text and "mj_fullM" in text


def test_verify_without_mujoco_rows_skip():
    rep = V.verify(hd.preset("yildiz2012"), n_states=3, duration=0.02, use_mujoco=False)
    skipped = [r for r in rep.rows if r.value is None]
    assert len(skipped) == 5 and all(r.passed for r in skipped)
    assert rep.rows[-1].name == "papers' legs vs MuJoCo (rigid)"
    assert "skipped" in rep.table() and "--no-mujoco" in rep.table()


def test_verify_papers_legs_row():
    pytest.importorskip("mujoco")
    rep = V.verify(hd.preset("yildiz2012"), n_states=6, duration=0.02)
    row = rep.rows[-1]
    assert row.name == "papers' legs vs MuJoCo (rigid)"
    assert row.value is not None and row.value <= 1e-9 and rep.passed


def test_residual_bound_logic():
    assert V.Residual("a", "b", 1e-3, 1e-2).passed
    assert not V.Residual("a", "b", 1e-1, 1e-2).passed
    assert not V.Residual("a", "b", float("nan"), 1e-2).passed
    rep = V.VerifyReport("h", [V.Residual("a", "b", 1.0, 0.5)])
    assert not rep.passed and "FAIL" in rep.table() and "SOME RESIDUALS FAIL" in rep.table()


def test_random_states_in_workspace():
    plat = hd.preset("yildiz2012")
    st = V.random_states(plat, 20, seed=3)
    assert len(st) == 20
    assert all(bool(plat.in_workspace(p)) for p, _, _ in st)
    assert np.std([tw for _, tw, _ in st]) > 0


def test_cli_verify_exit_codes(capsys, monkeypatch):
    pytest.importorskip("mujoco")
    rc = main(["verify", "yildiz2012_twobody", "--states", "3", "--duration", "0.02"])
    out = capsys.readouterr().out
    assert rc == 0 and "two-body vs MuJoCo (rigid)" in out and "all residuals" in out
    # a residual over its bound: exit 1
    real = V.compare_with_mujoco

    def broken(model, states, bar=None):
        res = real(model, states, bar)
        res["rigid"] = 1.0
        return res

    monkeypatch.setattr(V, "compare_with_mujoco", broken)
    rc = main(["verify", "yildiz2012_twobody", "--states", "3", "--duration", "0.02"])
    out = capsys.readouterr().out
    assert rc == 1 and "FAIL" in out


def test_cli_verify_bad_input(capsys):
    assert main(["verify", "nosuchpreset"]) == 2
    assert "unknown preset or file" in capsys.readouterr().err
    assert main(["verify", "yildiz2012", "--states", "0"]) == 2
    assert "--states 0 must be >= 1" in capsys.readouterr().err


def test_cli_verify_file_and_unexportable_legs(tmp_path, capsys):
    pytest.importorskip("mujoco")
    from hexadyn.geometry.presets import preset_path

    src = preset_path("yildiz2012_twobody").read_text(encoding="utf-8")
    f = tmp_path / "rig.toml"
    f.write_text(src.replace("cyl_mass = 0.44", "cyl_mass = [0.40, 0.41, 0.42, 0.43, 0.44, 0.45]"))
    assert main(["verify", str(f), "--states", "3", "--duration", "0.02"]) == 0
    out = capsys.readouterr().out
    assert "cyl_mass=[0.4, 0.41" in out and "all residuals within bounds" in out
    # massless pistons cannot go to MuJoCo: those rows are skipped, with the reason
    f.write_text(src.replace("pis_mass = 0.135", "pis_mass = 0.0"))
    assert main(["verify", str(f), "--states", "3", "--duration", "0.02"]) == 0
    out = capsys.readouterr().out
    assert "not exportable to MuJoCo" in out and "skipped" in out


def test_cli_verify_no_mujoco(capsys):
    assert main(["verify", "yildiz2012", "--states", "2", "--duration", "0.02", "--no-mujoco"]) == 0
    out = capsys.readouterr().out
    assert out.count("skipped") == 5 and "power balance (run)" in out


def test_state_count_is_bounded_with_an_estimate():
    """More random states than max_states (default 1e5) are refused before any work, naming
    the estimated time and memory; max_states raises or lifts the bound."""
    with pytest.raises(hd.ParameterError) as exc:
        V.verify(hd.preset("yildiz2012"), n_states=100_000_000)
    msg = str(exc.value)
    assert "n_states = 1e+08 random states would take about 1e+05 s and 140 GiB" in msg
    assert "limit of 1e+05 states" in msg
    with pytest.raises(hd.ParameterError, match="limit of 3 states"):
        V.check_states(4, 3)
    V.check_states(100_000_000, None)
    with pytest.raises(hd.ParameterError, match="integer >= 1"):
        V.check_states(0)


def test_cli_refuses_too_many_states_at_once(capsys):
    assert main(["verify", "yildiz2012", "--states", "100000000"]) == 2
    err = capsys.readouterr().err
    assert "1e+08 random states" in err and "--max-states" in err
    assert main(["verify", "yildiz2012", "--states", "5", "--max-states", "4"]) == 2
    assert "limit of 4 states" in capsys.readouterr().err


@pytest.mark.parametrize("duration", ["inf", "nan", "0", "-1", "11"])
def test_verify_duration_outside_its_range_is_one_line(capsys, duration):
    rc = main(["verify", "yildiz2012", "--duration", duration])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1
    assert "of the power-balance run must be in (0, 10] s" in err and "K^L" not in err


def test_a_power_balance_run_that_leaves_the_workspace_says_so():
    model = hd.BondGraphModel(hd.preset("yildiz2012"))

    class Leaving:  # the model, whose right-hand side fails after 5 ms as a singular K^L does
        def __getattr__(self, name):
            return getattr(model, name)

        def rhs(self, t, x, u):
            if t > 5e-3:
                raise hd.SingularityError("K^L is singular")
            return model.rhs(t, x, u)

    with pytest.raises(
        hd.SimulationError,
        match=r"left the workspace after t = 0.00\d+ s of 0.3 s \(K\^L is singular\); ask for a shorter duration",
    ):
        V.power_balance_run(Leaving(), duration=0.3)


def test_verify_progress_bar_over_the_states(capsys):
    V.verify(hd.preset("yildiz2012"), n_states=3, duration=0.02, use_mujoco=False, progress=True)
    assert "verify (random states)" in capsys.readouterr().err
