"""``hexadyn design``: each analysis runs, prints the API's numbers, writes CSV and PNG,
refuses bad input in one line (hexadyn.cli.design_cmd)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import hexadyn as hd
from hexadyn.cli import main


def test_stiffness_prints_the_api_frequencies(tmp_path, capsys):
    csv, png = tmp_path / "k.csv", tmp_path / "k.png"
    assert (
        main(
            [
                "design",
                "stiffness",
                "yildiz2012",
                "--leg-stiffness",
                "1e6",
                "--payload",
                "5",
                "--csv",
                str(csv),
                "--plot",
                str(png),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    f = hd.stiffness(hd.BondGraphModel(hd.preset("yildiz2012")), None, 1e6, payload=5.0)
    assert ", ".join(f"{v:.5g}" for v in f.natural_frequencies) in out
    np.testing.assert_allclose(pd.read_csv(csv)["frequency_Hz"], f.natural_frequencies)
    assert png.stat().st_size > 0


@pytest.mark.parametrize(
    "args",
    [
        ["workspace", "yildiz2012", "--resolution", "11"],
        ["workspace", "yildiz2012", "--orientation-at", "0,0,0.4"],
        ["load", "yildiz2012", "--force-limit", "200", "--resolution", "5"],
        ["requirements", "yildiz2012", "--voltage-limit", "10", "--duration", "0.5"],
        ["requirements", "liu2012", "--circle", "0.01,1", "--force-limit", "50"],
        [
            "load",
            "liu2012",
            "--resolution",
            "5",
            "--force-limit",
            "200",
            "--bounds=-.01,.01,-.01,.01,-.01,.01",
        ],
        ["dexterity", "liu2012", "--resolution", "9"],
        ["dexterity", "liu2012", "--resolution", "9", "--bounds=-0.02,0.02,-0.02,0.02"],
        ["workspace", "liu2012", "--resolution", "9", "--bounds=-.02,.02,-.02,.02,-.02,.02"],
    ],
)
def test_analyses_run(args, tmp_path, capsys):
    if args == ["dexterity", "liu2012", "--resolution", "9"]:  # no strokes, no bounds
        assert main(["design", *args]) == 2
        assert "no stroke limits" in capsys.readouterr().err
        return
    csv = tmp_path / "out.csv"
    assert main(["design", *args, "--csv", str(csv)]) == 0
    assert len(pd.read_csv(csv)) > 0


def test_bad_input_one_line(tmp_path, capsys):
    assert main(["design", "stiffness", "yildiz2012", "--leg-stiffness", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--leg-stiffness 0 N/m must lie in (0, 1e+13]" in err
    assert (
        main(["design", "stiffness", "yildiz2012", "--leg-stiffness", "1e6", "--pose", "1,2"]) == 2
    )
    assert "expected 3 or 6" in capsys.readouterr().err
    out = tmp_path / "x.csv"
    out.write_text("keep")
    assert main(["design", "workspace", "yildiz2012", "--csv", str(out)]) == 2
    assert "--force" in capsys.readouterr().err and out.read_text() == "keep"


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["stiffness", "yildiz2012", "--leg-stiffness", "1e308"], "--leg-stiffness 1e+308 N/m"),
        (["stiffness", "yildiz2012", "--leg-stiffness", "1e6", "--pose", "0,0,0.4,0,0,1e300"],
         "beyond |position| ≤ 1e+06 m and |angle| ≤ 1e+06 rad"),
        (["requirements", "yildiz2012", "--circle", "0.01,1e-6"], "frequency 1e-06 Hz"),
        (["requirements", "yildiz2012", "--circle", "0.01,1e6"], "must lie in [0.001, 50] Hz"),
        (["load", "yildiz2012", "--circle", "0.01,0"], "frequency 0 Hz"),
        (["requirements", "yildiz2012", "--duration", "1e5"], "must lie in (0, 1000] s"),
        (["dexterity", "generic66", "--plane", "xz", "--resolution", "4"],
         "none of the 4 x 4 points of the xz plane"),
        (["dexterity", "yildiz2012", "--resolution", "5", "--bounds", "5,6,5,6"],
         "none of the 5 x 5 points of the xy plane"),
        (["load", "yildiz2012", "--resolution", "4", "--force-limit", "200"],
         "none of the 4^3 cells at the home orientation"),
    ],
)  # fmt: skip
def test_refused_before_any_work(args, words, capsys):
    """Values that gave an unnamed overflow, a silently wrapped angle, a run of 1e8
    samples (the process killed for memory), or a map with no point inside ("zero-size
    array to reduction operation") are refused in one line naming them."""
    assert main(["design", *args]) == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1


def test_outputs_both_or_neither(tmp_path, capsys):
    """A --plot that cannot be written leaves no --csv either; one file for both, or a
    --plot suffix matplotlib would not write as the file's type, is refused first."""
    csv = tmp_path / "k.csv"
    base = ["design", "stiffness", "yildiz2012", "--leg-stiffness", "1e6", "--csv", str(csv)]
    assert main([*base, "--plot", str(tmp_path / "missing" / "k.png")]) == 2
    assert "cannot write" in capsys.readouterr().err
    assert sorted(tmp_path.iterdir()) == []
    png = str(tmp_path / "k.png")
    assert main([*base[:-1], png, "--plot", png]) == 2  # --csv k.png --plot k.png
    assert "the same file" in capsys.readouterr().err
    assert main([*base, "--plot", str(tmp_path / "k.jpg")]) == 2
    assert "must end in .png, .pdf, .svg" in capsys.readouterr().err
    svg = tmp_path / "k.svg"
    assert main([*base, "--plot", str(svg)]) == 0
    assert svg.read_text().lstrip().startswith("<?xml") and len(pd.read_csv(csv)) > 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["k.csv", "k.svg"]


def test_pose_outside_the_workspace_is_noted(capsys):
    argv = ["design", "stiffness", "yildiz2012", "--leg-stiffness", "1e6", "--pose", "0,0,10"]
    assert main(argv) == 0
    assert "note: the pose is outside the workspace" in capsys.readouterr().out


RIGS = sorted((Path(__file__).resolve().parents[1] / "data" / "rigs").glob("*.toml"))


@pytest.mark.slow
@pytest.mark.skipif(not RIGS, reason="the outside rig files are not in this checkout")
@pytest.mark.parametrize("rig", RIGS, ids=[r.stem for r in RIGS])
def test_every_analysis_on_the_outside_rigs(rig, capsys):
    """The outside rigs (COM offsets, payloads, tilted gravity, two-body legs, per-leg limits
    from their [actuator] tables) run through every analysis."""
    home = hd.Platform.from_toml(rig).home.position
    at = ",".join(repr(float(v)) for v in home)
    for args in (
        ["stiffness", str(rig), "--leg-stiffness", "1e8"],
        ["workspace", str(rig), "--resolution", "15"],
        ["workspace", str(rig), "--orientation-at", at],
        ["load", str(rig), "--resolution", "5"],
        ["requirements", str(rig), "--circle", "0.0005,0.5"],
        ["dexterity", str(rig), "--resolution", "15"],
    ):
        assert main(["design", *args]) == 0, capsys.readouterr().err
