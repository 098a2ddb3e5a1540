"""``hexadyn animate`` on the CSV files ``hexadyn simulate`` and ``hexadyn track`` write."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from PIL import Image

import hexadyn as hd
from hexadyn.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def sim_csv(tmp_path_factory):
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    res = hd.simulate(model, model.state(model.platform.home), hd.scenario(2).voltages, 0.3,
                      n_points=31)  # fmt: skip
    return res.to_csv(tmp_path_factory.mktemp("run") / "simulation.csv")


def test_gif_and_html_from_a_simulation_csv(capsys, sim_csv, tmp_path):
    gif = tmp_path / "run.gif"
    code, text, _ = run(capsys, "animate", str(sim_csv), "--platform", "yildiz2012",
                        "--out", str(gif), "--frames", "6", "--fps", "10")  # fmt: skip
    assert code == 0 and f"wrote {gif}" in text
    im = Image.open(gif)
    assert im.n_frames == 6 and im.info["duration"] == 100
    html = tmp_path / "run.html"
    code, text, _ = run(capsys, "animate", str(sim_csv), "--platform", "yildiz2012",
                        "--out", str(html), "--frames", "6")  # fmt: skip
    assert code == 0 and "Plotly.newPlot" in html.read_text()
    code, _, err = run(capsys, "animate", str(sim_csv), "--platform", "yildiz2012",
                       "--out", str(html))  # fmt: skip
    assert code == 2 and "exists; pass --force" in err


def test_tracking_csv_of_the_321_platform(capsys, tmp_path):
    from hexadyn.control.metrics import TrackingResult

    t = np.linspace(0.0, 0.5, 11)
    q = np.c_[0.01 * t, 0.02 * t, 0.0 * t, 0.05 * t, 0 * t, 0 * t]
    res = TrackingResult(t=t, q=q, q_des=q, u=np.ones((11, 6)),
                         labels=("X", "Y", "Z", "gamma", "beta", "alpha"), units=("m",) * 6,
                         input_labels=tuple(f"F{i}" for i in range(1, 7)))  # fmt: skip
    res.to_csv(tmp_path / "tracking.csv")
    out = tmp_path / "trk.gif"
    code, _, err = run(capsys, "animate", str(tmp_path / "tracking.csv"), "--platform",
                       "liu2012", "--out", str(out), "--frames", "3")  # fmt: skip
    assert code == 0, err
    assert Image.open(out).n_frames == 3
    code, _, err = run(capsys, "animate", str(tmp_path / "tracking.csv"), "--platform",
                       "liu2012", "--out", str(tmp_path / "b.gif"), "--color-by", "stroke")  # fmt: skip
    assert code == 2 and "liu2012 has no stroke" in err


def test_animate_errors(capsys, sim_csv, tmp_path, monkeypatch):
    base = ["animate", str(sim_csv), "--platform", "yildiz2012"]
    code, _, err = run(capsys, *base, "--out", str(tmp_path / "a.avi"))
    assert code == 2 and "must end in .gif, .mp4, .html" in err
    code, _, err = run(capsys, *base, "--out", str(sim_csv))
    assert code == 2 and "is the input file" in err
    code, _, err = run(capsys, *base, "--out", str(tmp_path / "a.gif"), "--frames", "1")
    assert code == 2 and "--frames must be between 2 and 5000" in err
    code, _, err = run(capsys, *base, "--out", str(tmp_path / "a.gif"), "--fps", "0")
    assert code == 2 and "--fps must be between" in err
    monkeypatch.setattr(shutil, "which", lambda name: None)
    code, _, err = run(capsys, *base, "--out", str(tmp_path / "a.mp4"))
    assert code == 2 and "MP4 needs ffmpeg" in err and err.count("\n") == 1
    assert not list(tmp_path.iterdir())
