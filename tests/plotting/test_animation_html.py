"""The HTML animation: its frames hold the scene's geometry, the page loads nothing from the
network, and in headless Chromium (offline) it shows a 3-D scene that the slider moves."""

from __future__ import annotations

import re

import numpy as np
import pytest

import hexadyn as hd
from headless_browser import check_page, skip_reason
from hexadyn.plotting.animation_frames import animation_frames
from hexadyn.plotting.animation_html import animation_figure, write_animation_html


def test_frames_carry_the_scene(rising):
    m = rising()
    fig = animation_figure(m, max_frames=10)
    idx, scene, *_ = animation_frames(m, 10)
    assert len(fig["frames"]) == 10
    steps = fig["layout"]["sliders"][0]["steps"]
    assert [s["label"] for s in steps] == [f"{m.t[k]:.3f}" for k in idx]
    last = fig["frames"][-1]
    pj = [d for d in last["data"] if d.get("name") == "joints"][0]
    got = np.c_[pj["x"], pj["y"], pj["z"]][6:]
    np.testing.assert_allclose(got, scene.platform_joints[-1], atol=1e-5)  # 5 decimals, m
    # the cursor of the time plot sits at the frame's time
    cursor = last["data"][-1]
    assert cursor["x"][0] == pytest.approx(m.t[idx[-1]], abs=1e-5)
    # and each frame updates exactly the traces it names, of the types they have
    types = [fig["data"][i]["type"] for i in last["traces"]]
    assert types == [d["type"] for d in last["data"]]


def test_page_is_self_contained(tmp_path, rising):
    out = write_animation_html(rising(), tmp_path / "run.html", max_frames=5)
    html = out.read_text()
    assert not re.search(r"<script[^>]+src=", html)  # plotly.js inlined, no CDN
    assert "Plotly.newPlot" in html
    ref = write_animation_html(
        rising(), tmp_path / "ref.html", max_frames=5, plotlyjs="assets/plotly.min.js"
    )
    assert re.search(r'<script[^>]+src="assets/plotly.min.js"', ref.read_text())
    assert ref.stat().st_size < out.stat().st_size / 10


@pytest.mark.skipif(skip_reason() is not None, reason=str(skip_reason()))
def test_animation_works_offline_in_chromium(tmp_path, rising):
    out = hd.animate(rising(), tmp_path / "run.html", max_frames=20)
    r = check_page(out)
    assert r.console_errors == [] and r.blocked_requests == []
    assert r.canvas_std > 5.0, "3-D canvas is blank"
    assert r.slider_change > 0.2, "the slider did not move the platform"
    assert r.slider_labels[0] == "t = 0.000 s" and r.slider_labels[1] != r.slider_labels[0]
