"""Animations of the acceptance run (``hexadyn simulate yildiz2012_damped --scenario 2
--duration 2``, 401 samples): creation time and file size of the GIF (60 frames) and the
HTML page (120 frames, plotly.js inlined), the report's pages that share one local
plotly.js, and for comparison matplotlib's ``to_jshtml`` (60 frames of the same 3-D view as
base64 PNGs; a slider but no rotate / zoom). The choice of plotly is argued from these
numbers in docs/visualisation.md.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import hexadyn as hd
from hexadyn.plotting.animation_frames import animation_frames
from hexadyn.plotting.animation_html import write_animation_html
from hexadyn.plotting.motion import motion_from
from hexadyn.plotting.platform_view import draw_scene

#: the acceptance bound for each of ``hexadyn animate`` GIF and HTML, s
TARGET_S = 20.0


def _run():
    model = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    return hd.simulate(model, model.state(model.platform.home), hd.scenario(2).voltages, 2.0,
                       n_points=401)  # fmt: skip


def _jshtml(motion, path: Path) -> None:
    from matplotlib.animation import FuncAnimation
    from matplotlib.figure import Figure

    idx, scene, _, rgba, *_ = animation_frames(motion, 60)
    fig = Figure(figsize=(5.8, 5.4), dpi=72)
    ax = fig.add_subplot(projection="3d")
    art = draw_scene(ax, scene, 0, leg_colours=rgba[0], labels=False)
    anim = FuncAnimation(fig, lambda m: art.update(scene, m, rgba[m]), frames=len(idx))
    path.write_text(anim.to_jshtml(fps=25))


def run() -> list[tuple]:
    motion = motion_from(_run())
    rows = []
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        for name, fn in (
            ("GIF, 60 frames", lambda p: hd.animate(motion, p)),
            ("HTML plotly inline, 120 frames", lambda p: hd.animate(motion, p)),
        ):
            p = d / ("run.gif" if "GIF" in name else "run.html")
            t0 = time.perf_counter()
            fn(p)
            dt = time.perf_counter() - t0
            rows.append((f"animate {name}", f"{dt:.2f} s", f"< {TARGET_S:g} s", dt < TARGET_S))
            rows.append((f"  file size ({p.suffix})", f"{p.stat().st_size / 1e6:.2f} MB", "", None))
        p = d / "shared.html"
        t0 = time.perf_counter()
        write_animation_html(motion, p, plotlyjs="assets/plotly.min.js")
        dt = time.perf_counter() - t0
        rows.append(("HTML plotly, shared local plotly.js", f"{p.stat().st_size / 1e6:.3f} MB "
                     f"in {dt:.2f} s", "", None))  # fmt: skip
        p = d / "jshtml.html"
        t0 = time.perf_counter()
        _jshtml(motion, p)
        dt = time.perf_counter() - t0
        rows.append(("matplotlib to_jshtml, 60 frames (no rotate)",
                     f"{p.stat().st_size / 1e6:.2f} MB in {dt:.2f} s", "", None))  # fmt: skip
    return rows


if __name__ == "__main__":
    for r in run():
        print(r)
