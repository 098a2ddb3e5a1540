"""hexadyn new-rig and the derived part of hexadyn info (hexadyn.cli.new_rig_cmd,
hexadyn.cli.geometry_cmds)."""

from __future__ import annotations

import numpy as np
import pytest

from hexadyn.cli import main

ARGS = [
    "--base-radius", "0.5", "--platform-radius", "0.3", "--height", "0.6", "--stroke", "0.2",
    "--platform-mass", "20",
]  # fmt: skip


def test_new_rig_then_simulate_with_no_edits(tmp_path, capsys):
    rig = tmp_path / "rig.toml"
    argv = ["new-rig", "--layout", "6-3", *ARGS, "--base-separation", "0.1", "--out", str(rig)]
    assert main(argv) == 0
    assert "check the lines marked '# estimate'" in capsys.readouterr().out
    out = tmp_path / "sim"
    assert main(["simulate", str(rig), "--duration", "1", "--out", str(out), "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "holding voltages on new-rig" in text and "reached the end of the run" in text
    data = np.loadtxt(out / "simulation.csv", delimiter=",", skiprows=1)
    assert data.shape[0] == 201 and np.ptp(data[:, 3]) < 1e-6  # it holds (z, m)
    # info summarises the derived quantities
    assert main(["info", str(rig)]) == 0
    text = capsys.readouterr().out
    for key in ("home leg lengths", "cond(K^L) at home", "holding forces", "holding currents",
                "holding voltages", "natural frequency"):  # fmt: skip
        assert key in text
    # an existing file is not overwritten without --force
    assert main(argv) == 2
    assert "--force" in capsys.readouterr().err
    assert main([*argv, "--force"]) == 0


@pytest.mark.parametrize(
    ("extra", "text"),
    [
        (["--layout", "6-6", "--base-separation", "0.1"], "needs --platform-separation"),
        (["--layout", "3-3", "--platform-separation", "0.05"], "shares its platform joints"),
    ],
)
def test_new_rig_errors_one_line(tmp_path, capsys, extra, text):
    assert main(["new-rig", *extra, *ARGS, "--out", str(tmp_path / "r.toml")]) == 2
    err = capsys.readouterr().err
    assert text in err and err.count("\n") == 1
    assert not (tmp_path / "r.toml").exists()


def test_info_names_what_the_dynamics_lack(tmp_path, capsys):
    rig = tmp_path / "g.toml"
    rig.write_text(
        "version = 2\n[geometry]\nbase_radius = 0.175\nplatform_radius = 0.15\n"
        "base_pair_centres_deg = [0, 120, 240]\nbase_pair_chord = 0.04\n"
        "platform_angles_deg = [300, 60, 60, 180, 180, 300]\n"
        "shared_platform_joints = [[1, 6], [2, 3], [4, 5]]\n"
        "[home]\nposition = [0, 0, 0.4]\n[model]\nm_p = 1.0\n"
    )
    assert main(["info", str(rig)]) == 0
    out = capsys.readouterr().out
    assert "dynamics: not available:" in out and "I_P (kg m^2; typical" in out


@pytest.mark.parametrize("name", ['rig "A"', "C:\\rigs\\b", "Gough–Stewart ½"])
def test_any_printable_name_reads_back(tmp_path, capsys, name):
    """Quotes and backslashes in --name are escaped in the TOML (they broke the file)."""
    import hexadyn as hd

    rig = tmp_path / "r.toml"
    assert main(["new-rig", "--layout", "3-3", *ARGS, "--name", name, "--out", str(rig)]) == 0
    assert hd.Platform.from_toml(rig).name == name


@pytest.mark.parametrize("name", ["two\nlines", "", "  ", "tab\there"])
def test_a_name_that_is_not_one_printable_line_is_refused(tmp_path, capsys, name):
    rig = tmp_path / "r.toml"
    assert main(["new-rig", "--layout", "3-3", *ARGS, "--name", name, "--out", str(rig)]) == 2
    err = capsys.readouterr().err
    assert "must be one line of printable text" in err and err.count("\n") == 1
    assert not rig.exists()
