"""hd.animate to GIF and MP4: the frames are the run's poses, the cursor and clock move, the
leg at a stroke limit is red; refusals (existing file, bad suffix, no ffmpeg) are one line."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from PIL import Image

import hexadyn as hd
from hexadyn.errors import ConfigError
from hexadyn.plotting.animation_frames import animation_frames, leg_colour_values
from hexadyn.plotting.motion import Motion


def test_gif_frames_follow_the_run(tmp_path, rising):
    m = rising()
    out = hd.animate(m, tmp_path / "run.gif", max_frames=8, fps=10)
    im = Image.open(out)
    assert im.n_frames == 8 and im.info["duration"] == 100
    frames = []
    for k in (0, 7):
        im.seek(k)
        frames.append(np.asarray(im.convert("RGB"), dtype=float))
    assert np.abs(frames[0] - frames[1]).mean() > 1.0  # the platform, clock, cursor moved
    with pytest.raises(ConfigError, match="exists; pass overwrite=True"):
        hd.animate(m, out)
    hd.animate(m, out, max_frames=4, overwrite=True)
    assert Image.open(out).n_frames == 4


def test_leg_colours_red_at_the_stroke_limit(rising):
    m = rising()
    idx, scene, mode, rgba, cm, norm, label = animation_frames(m, 31)
    assert mode == "stroke" and "stroke use" in label
    L = scene.coordinates
    s = np.abs(2 * (L - 0.35) / 0.10 - 1)
    np.testing.assert_allclose(scene.stroke_use, s, rtol=1e-12)
    last = rgba[-1, 0]  # at 0.449 m of 0.45: red
    assert last[0] > 0.75 and last[1] < 0.3 and last[2] < 0.3
    mid = rgba[np.argmin(np.abs(L[:, 0] - 0.40)), 0]  # at mid-stroke: blue
    assert mid[2] > mid[0]
    mode, *_ = leg_colour_values(m, scene, "force")
    assert mode == "force"
    _, _, _, rgba_f, _, norm_f, _ = animation_frames(m, 31, "force")
    assert norm_f.vmax == pytest.approx(np.abs(m.leg_forces).max())


def test_colour_choice_errors(rising):
    m = rising()
    m_nf = Motion(m.t, m.pose, hd.preset("liu2012"), None, m.panels)
    m_nf.pose = np.zeros_like(m.pose)
    _, scene, *_ = animation_frames(m_nf, 4, "none")
    with pytest.raises(ConfigError, match="has no stroke"):
        leg_colour_values(m_nf, scene, "stroke")
    with pytest.raises(ConfigError, match="no leg forces"):
        leg_colour_values(m_nf, scene, "force")
    with pytest.raises(ConfigError, match="color_by must be"):
        leg_colour_values(m_nf, scene, "rainbow")
    assert leg_colour_values(m_nf, scene, "auto")[0] == "none"


def test_bad_outputs(tmp_path, monkeypatch, rising):
    m = rising()
    with pytest.raises(ConfigError, match=r"must end in \.gif, \.mp4, \.html"):
        hd.animate(m, tmp_path / "run.avi")
    with pytest.raises(ConfigError, match="does not exist"):
        hd.animate(m, tmp_path / "nowhere" / "run.gif")
    with pytest.raises(ConfigError, match=r"panels \[5\] out of range: the run has 1 time plots"):
        hd.animate(m, tmp_path / "run.gif", panels=[5])
    with pytest.raises(ConfigError, match="at least 2"):
        hd.animate(m, tmp_path / "run.gif", max_frames=1)
    monkeypatch.setattr(shutil, "which", lambda name: None)
    with pytest.raises(ConfigError, match="MP4 needs ffmpeg, which is not on PATH"):
        hd.animate(m, tmp_path / "run.mp4")
    assert not list(tmp_path.iterdir())  # nothing written, not even a partial file


@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="ffmpeg not installed")
def test_mp4_through_ffmpeg(tmp_path, rising):
    out = hd.animate(rising(), tmp_path / "run.mp4", max_frames=6)
    head = out.read_bytes()[:12]
    assert head[4:8] == b"ftyp"  # an ISO media file
    probe = shutil.which("ffprobe")
    if probe:
        import subprocess

        n = subprocess.run(
            [
                probe,
                "-v",
                "error",
                "-count_frames",
                "-select_streams",
                "v:0",
                "-show_entries",
                "stream=nb_read_frames",
                "-of",
                "csv=p=0",
                str(out),
            ],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        assert int(n) == 6


def test_time_plot_panels_pass_the_layout_check(rising):
    """The GIF/MP4 time plots: no text outside the figure, no overlapping text, no axis
    autoscaled to round-off (tests/reference/figure_layout.py), for a simulation-like run
    and a tracking run with a constant input."""
    from hexadyn.control.metrics import TrackingResult
    from hexadyn.plotting.animation import _panel_figure
    from hexadyn.plotting.motion import motion_from
    from reference.figure_layout import layout_problems

    fig, _ = _panel_figure(rising(), [0], 5.4)
    assert layout_problems(fig) == []
    t = np.linspace(0.0, 1.0, 11)
    q = np.c_[[0.01 * np.sin(t + k) for k in range(6)]].T
    res = TrackingResult(t=t, q=q, q_des=q + 1e-3, u=np.ones((11, 6)),
                         labels=("x", "y", "z", "gamma", "beta", "alpha"), units=("m",) * 6,
                         input_labels=tuple(f"V{i}" for i in range(1, 7)), input_unit="V")  # fmt: skip
    fig, _ = _panel_figure(motion_from(res, hd.preset("yildiz2012")), [0, 1, 2], 5.4)
    assert layout_problems(fig) == []
