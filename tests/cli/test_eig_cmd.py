"""``hexadyn eig``: Table 1, grids, one pose, argument errors (hexadyn.cli.eig_cmd)."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from hexadyn.cli import main
from hexadyn.cli.eig_cmd import parse_grid
from hexadyn.errors import ConfigError
from hexadyn.geometry.presets import preset_path


def test_parse_grid():
    g = parse_grid("x=-0.1:0.1:5, z=0.4, gamma=-5:5:3")
    np.testing.assert_allclose(g["x"], np.linspace(-0.1, 0.1, 5))
    np.testing.assert_allclose(g["z"], [0.4])
    np.testing.assert_allclose(g["gamma"], [-5.0, 0.0, 5.0])
    for bad, match in [
        ("q=1", "expected one of"),
        ("x=1:2", "start:stop:count"),
        ("x=a", "not a number"),
        ("x=0:1:2.5", "integer"),
        ("x=1,x=2", "twice"),
        ("", "empty"),
    ]:
        with pytest.raises(ConfigError, match=match):
            parse_grid(bad)


def test_cli_eig_table1(capsys, tmp_path):
    assert main(["eig", "yildiz2012", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "P5" in out and "paper" in out and "log" in out and "saddle" in out
    assert "rms log(model/paper) = 0.03" in out
    for f in ("table1.csv", "table1_eigenvalues.csv", "roots.png", "table1_ranks.png"):
        assert (tmp_path / f).stat().st_size > 0
    rows = list(csv.DictReader((tmp_path / "table1.csv").open()))
    assert len(rows) == 168


def test_cli_eig_grid_and_pose(capsys, tmp_path):
    import matplotlib.pyplot as plt

    before = plt.get_fignums()  # figures another test of this process left open
    code = main(["eig", "yildiz2012", "--grid", "x=-0.1:0.1:7,z=0.34:0.46:6", "--out",
                 str(tmp_path), "--no-progress"])  # fmt: skip
    assert code == 0
    out = capsys.readouterr().out
    assert "grid poses lie in the workspace" in out and "saddle" in out
    for f in ("scan.csv", "scan_roots.png", "scan_map.png"):
        assert (tmp_path / f).stat().st_size > 0
    assert plt.get_fignums() == before  # every figure closed once saved
    assert main(["eig", "yildiz2012", "--pose", "0.01,0,0.42,2,0,5"]) == 0
    out = capsys.readouterr().out
    assert "NOT stable" in out and "pose is frozen" in out


@pytest.mark.parametrize(
    "argv, match",
    [
        (["eig", "yildiz2012", "--grid", "x=1:2"], "start:stop:count"),
        (["eig", "yildiz2012", "--grid", "z=1.0", "--no-progress"], "no pose"),
        (["eig", "yildiz2012", "--pose", "0,0"], "3 or 6"),
        (["eig", "nonesuch"], "unknown preset"),
    ],
)
def test_cli_eig_errors(capsys, argv, match):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and match in err[0]


def test_eig_pose_echo_in_degrees_without_negative_zero(capsys):
    assert main(["eig", "yildiz2012", "--pose", "0.01,0,0.42,0,0,0"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert (
        first == "pose t = (0.0100, 0.0000, 0.4200) m, angles (xyz) = (0.0000, 0.0000, 0.0000) deg"
    )
    assert main(["eig", "yildiz2012", "--pose", "0,0,0.42,5,-3,10", "--convention", "paper"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first.endswith("angles (paper) = (5.0000, -3.0000, 10.0000) deg")
    assert "-0.0000" not in first


def test_eig_pose_outside_the_workspace_warns_per_violation(capsys):
    assert main(["eig", "yildiz2012", "--pose", "0,0,5"]) == 0
    cap = capsys.readouterr()
    warn = [ln for ln in cap.err.splitlines() if ln.startswith("warning: --pose")]
    assert len(warn) == 6, cap.err
    assert "leg 1 coordinate 4.9702 m > stroke maximum 0.45 m" in warn[0]
    assert "pose t = (0.0000, 0.0000, 5.0000) m" in cap.out  # still analysed
    assert main(["eig", "yildiz2012", "--pose", "0,0,0.42"]) == 0
    assert "warning" not in capsys.readouterr().err


def test_huge_grid_is_refused(capsys):
    assert main(["eig", "yildiz2012", "--grid", "x=-0.1:0.1:100000,y=-0.1:0.1:100000"]) == 2
    assert "more than the limit of 1e+07" in capsys.readouterr().err


def test_eig_refuses_a_rig_file_with_an_unphysical_parameter(capsys, tmp_path):
    text = preset_path("yildiz2012").read_text()
    assert "\nKt = 11.0 " in text
    rig = tmp_path / "rig.toml"
    rig.write_text(text.replace("\nKt = 11.0 ", "\nKt = 1e300 ", 1))
    assert main(["eig", str(rig), "--out", str(tmp_path / "out")]) == 2
    cap = capsys.readouterr()
    err = cap.err.strip().splitlines()
    assert len(err) == 1, cap.err
    assert (
        "rig.toml [model]: model parameter Kt = 1e+300 N/A is outside its physical range" in err[0]
    )
    assert not (tmp_path / "out").exists()


def test_modes_write_different_files():
    """Table 1, --grid and --pose outputs never overwrite each other in one folder."""
    from argparse import Namespace

    from hexadyn.cli.eig_cmd import _planned_outputs

    table1 = set(_planned_outputs(Namespace(pose=None, grid=None)))
    grid = set(_planned_outputs(Namespace(pose=None, grid="x=-0.1:0.1:3,y=-0.1:0.1:3")))
    pose = set(_planned_outputs(Namespace(pose="0,0,0.4", grid=None)))
    assert not (table1 & grid) and not (table1 & pose) and not (grid & pose)


def test_eig_of_a_hydraulic_rig_reports_the_marginal_oil_columns(tmp_path, capsys):
    """A closed valve conserves the chambers' oil volumes: zero eigenvalues, said so
    (docs/actuators.md); the grid's CSV holds every one of the 24."""
    rc = main(["eig", "hydraulic66", "--grid", "z=1.55:1.65:2", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "marginal (zero eigenvalues: conserved quantities) at 2" in out
    assert "24×24" in out and "constant holding inputs" in out
    header = (tmp_path / "scan.csv").read_text().splitlines()[0].split(",")
    assert header[-1] == "full_im_24"
