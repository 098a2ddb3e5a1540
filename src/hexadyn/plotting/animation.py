"""Animations of a run: :func:`animate` writes a GIF (Pillow), an MP4 (ffmpeg) or an
interactive HTML page (:mod:`hexadyn.plotting.animation_html`).

The frame shows the platform moving (:func:`~hexadyn.plotting.platform_view.draw_scene`),
its legs coloured by stroke use (mid-stroke blue, red at a limit) or by actuator force, a
time readout, and beside it the run's time plots with a cursor at the frame's time. Frames
are at most ``max_frames`` samples evenly spaced in time (:meth:`Motion.frame_indices`);
a GIF or MP4 plays at ``fps`` (default: real time, clipped to 5–25 frames per second).
docs/visualisation.md has the measured sizes and times.
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hexadyn.errors import ConfigError
from hexadyn.geometry.platform import Platform
from hexadyn.output_files import atomic_path
from hexadyn.plotting.animation_frames import animation_frames
from hexadyn.plotting.animation_html import write_animation_html
from hexadyn.plotting.motion import motion_from
from hexadyn.plotting.platform_view import draw_scene

#: default frame budgets: GIF / MP4 (matplotlib draws every frame), HTML (the browser does)
MAX_FRAMES_VIDEO = 60
MAX_FRAMES_HTML = 120
#: frame rate bounds of a GIF / MP4, frames per second
FPS_RANGE = (5.0, 25.0)
#: resolution of GIF / MP4 frames, dots per inch (on an 11 × 5.4 in figure)
VIDEO_DPI = 72
SUFFIXES = (".gif", ".mp4", ".html")


def _check_out(out: Path, overwrite: bool) -> str:
    suffix = out.suffix.lower()
    if suffix not in SUFFIXES:
        raise ConfigError(f"animation file {str(out)!r} must end in {', '.join(SUFFIXES)}")
    if out.is_dir():
        raise ConfigError(f"output {str(out)!r} is a folder; give a file name")
    if out.exists() and not overwrite:
        raise ConfigError(f"output {str(out)!r} exists; pass overwrite=True (--force)")
    if not out.parent.is_dir():
        raise ConfigError(f"folder {str(out.parent)!r} of {str(out)!r} does not exist")
    if suffix == ".mp4" and shutil.which("ffmpeg") is None:
        raise ConfigError(
            "MP4 needs ffmpeg, which is not on PATH (apt-get install ffmpeg); write .gif or .html"
        )
    return suffix


def animate(
    result: Any,
    out: str | Path,
    *,
    platform: Platform | None = None,
    color_by: str = "auto",
    max_frames: int | None = None,
    fps: float | None = None,
    panels: Sequence[int] | None = None,
    overwrite: bool = False,
) -> Path:
    """Write an animation of a run.

    Parameters
    ----------
    result : SimulationResult, TrackingResult, Motion, or a CSV path
        The run (:func:`~hexadyn.plotting.motion.motion_from`).
    out : path ending in .gif, .mp4 or .html
        GIF through Pillow; MP4 through ffmpeg (refused where ffmpeg is not found); HTML an
        interactive page (time slider, rotate and zoom) with plotly.js inlined: it works
        offline (:func:`~hexadyn.plotting.animation_html.animation_figure`).
    platform : Platform, optional
        Needed for tracking results and CSV files; default the result's model's platform.
    color_by : {"auto", "stroke", "force", "none"}
        Leg colours (:func:`leg_colour_values`).
    max_frames : int, optional
        Frame budget (default 60 for GIF / MP4, 120 for HTML); frames are evenly spaced in
        time.
    fps : float, optional
        GIF / MP4 frame rate (default real time, clipped to 5–25 frames/s).
    panels : sequence of int, optional
        Which time plots (indices into ``Motion.panels``), default the first three.
    overwrite : bool
        Replace an existing ``out``.

    Returns
    -------
    Path of the file written (atomically: whole, or not at all).

    Raises
    ------
    ConfigError
        A bad suffix, an existing file without ``overwrite``, no ffmpeg for MP4, or a run
        that cannot be animated (:func:`motion_from`).
    """
    out = Path(out)
    suffix = _check_out(out, overwrite)
    motion = motion_from(result, platform)
    if max_frames is None:
        max_frames = MAX_FRAMES_HTML if suffix == ".html" else MAX_FRAMES_VIDEO
    if max_frames < 2:
        raise ConfigError(f"max_frames must be at least 2, got {max_frames}")
    chosen = list(range(min(3, len(motion.panels)))) if panels is None else list(panels)
    bad = [k for k in chosen if not 0 <= k < len(motion.panels)]
    if bad:
        raise ConfigError(
            f"panels {bad} out of range: the run has {len(motion.panels)} time plots "
            f"({', '.join(p.title for p in motion.panels)})"
        )
    if suffix == ".html":
        return write_animation_html(
            motion, out, color_by=color_by, max_frames=max_frames, panels=chosen
        )
    return _write_video(motion, out, suffix, color_by, max_frames, fps, chosen)


def _rgb_image(fig):
    """The figure drawn by Agg as a PIL RGB image (pixels at the figure's dpi)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return Image.fromarray(np.asarray(canvas.buffer_rgba())[:, :, :3].copy())


def _panel_figure(motion, chosen, height_in):
    """The time plots, drawn once: (figure, axes list)."""
    from matplotlib.figure import Figure

    n = max(len(chosen), 1)
    fig = Figure(figsize=(4.9, height_in), dpi=VIDEO_DPI)
    fig.subplots_adjust(left=0.14, right=0.97, bottom=0.1, top=0.9, hspace=0.55)
    axes = []
    t = motion.t
    for r, k in enumerate(chosen):
        pnl = motion.panels[k]
        ax = fig.add_subplot(n, 1, r + 1)
        for name, y in pnl.curves.items():
            ax.plot(t, y, lw=1.0, ls="--" if name in pnl.dashed else "-", label=name)
        ax.set_title(f"{pnl.title} ({pnl.unit})", fontsize=9, loc="left")
        ax.tick_params(labelsize=7)
        ax.set_xlim(t[0], t[-1])
        ax.legend(fontsize=6, ncol=min(6, len(pnl.curves)), loc="upper right", framealpha=0.75,
                  handlelength=1.2, columnspacing=0.8, borderpad=0.3)  # fmt: skip
        values = np.concatenate([np.asarray(y, dtype=float) for y in pnl.curves.values()])
        lo, hi = float(np.nanmin(values)), float(np.nanmax(values))
        if hi - lo <= 1e-9 * max(1.0, abs(hi), abs(lo)):  # constant: no span of round-off
            ax.set_ylim(lo - max(1.0, 0.1 * abs(lo)), hi + max(1.0, 0.1 * abs(hi)))
        else:  # room above the curves for the legend
            ax.set_ylim(lo - 0.05 * (hi - lo), hi + 0.45 * (hi - lo))
        if r == n - 1:
            ax.set_xlabel("t (s)", fontsize=8)
        axes.append(ax)
    return fig, axes


def _write_video(motion, out, suffix, color_by, max_frames, fps, chosen) -> Path:
    """GIF / MP4: the time plots are drawn once and the cursor is painted on a copy per
    frame; only the 3-D view and the clock are redrawn by matplotlib each frame."""
    from matplotlib.cm import ScalarMappable
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator
    from PIL import Image, ImageDraw

    idx, scene, mode, rgba, cm, norm, label = animation_frames(motion, max_frames, color_by)
    height = 5.4
    W3 = 5.8
    # the static parts (title, colour bar, time plots) are drawn once; per frame only the
    # 3-D view and the clock, cut out of their own figure and pasted on a copy
    fig0 = Figure(figsize=(W3, height), dpi=VIDEO_DPI)
    fig0.text(0.02, 0.97, motion.title, fontsize=10, va="top")
    if cm is not None:
        cax = fig0.add_axes((0.2, 0.07, 0.6, 0.025))
        cb = fig0.colorbar(ScalarMappable(norm=norm, cmap=cm), cax=cax, orientation="horizontal")
        cb.set_label(label, fontsize=8)
        cb.ax.tick_params(labelsize=7)
    static_left = _rgb_image(fig0)
    fig3 = Figure(figsize=(W3, height), dpi=VIDEO_DPI)
    box3 = (0.0, 0.1, 1.0, 0.82)  # the 3-D view's part of the figure (fractions)
    ax3 = fig3.add_axes(box3, projection="3d")
    art = draw_scene(ax3, scene, 0, leg_colours=None if rgba is None else rgba[0], labels=False)
    for axis in (ax3.xaxis, ax3.yaxis, ax3.zaxis):
        axis.set_major_locator(MaxNLocator(4))  # fewer tick labels to draw per frame
    clock = fig3.text(0.02, 0.91, "", fontsize=11, family="monospace", va="top")
    w3, h3 = static_left.size
    crop = (0, int(round(h3 * (1 - box3[1] - box3[3]))), w3, int(round(h3 * (1 - box3[1]))))
    figp, axes = _panel_figure(motion, chosen, height)
    panel_img = _rgb_image(figp)
    H = panel_img.height
    boxes = [ax.get_window_extent() for ax in axes]
    t = motion.t
    frames = []
    for m, k in enumerate(idx):
        art.update(scene, m, None if rgba is None else rgba[m])
        clock.set_text(f"t = {t[k]:6.3f} s")
        img = Image.new("RGB", (w3 + panel_img.width, max(h3, H)), "white")
        img.paste(static_left, (0, 0))
        img.paste(_rgb_image(fig3).crop(crop), crop[:2])
        right = panel_img.copy()
        draw = ImageDraw.Draw(right)
        for ax, bb in zip(axes, boxes, strict=True):
            x = float(ax.transData.transform((t[k], 0.0))[0])
            draw.line([(x, H - bb.y1), (x, H - bb.y0)], fill=(0, 0, 0), width=1)
        img.paste(right, (w3, 0))
        frames.append(img)
    span = float(t[idx[-1]] - t[idx[0]])
    if fps is None:
        fps = (len(idx) - 1) / span if span > 0 else FPS_RANGE[1]
        fps = float(np.clip(fps, *FPS_RANGE))
    with atomic_path(out) as tmp:
        if suffix == ".gif":
            pal = frames[0].quantize(colors=255, method=Image.Quantize.MEDIANCUT)
            q = [f.quantize(palette=pal, dither=Image.Dither.NONE) for f in frames]
            q[0].save(
                tmp, save_all=True, append_images=q[1:], duration=int(round(1000 / fps)), loop=0
            )
        else:
            _ffmpeg(frames, tmp, fps)
    return out


def _ffmpeg(frames, path: Path, fps: float) -> None:
    """Encode RGB frames to H.264 MP4 with the ffmpeg program (even frame size)."""
    w, h = frames[0].width // 2 * 2, frames[0].height // 2 * 2
    cmd = [
        shutil.which("ffmpeg") or "ffmpeg",
        "-y",
        "-loglevel",
        "error",
        "-f",
        "rawvideo",
        "-pix_fmt",
        "rgb24",
        "-s",
        f"{w}x{h}",
        "-r",
        f"{fps:g}",
        "-i",
        "-",
        "-an",
        "-vcodec",
        "libx264",
        "-pix_fmt",
        "yuv420p",
        "-f",
        "mp4",
        str(path),
    ]
    proc = subprocess.run(
        cmd,
        input=b"".join(f.crop((0, 0, w, h)).tobytes() for f in frames),
        capture_output=True,
        check=False,
    )
    if proc.returncode != 0:
        msg = proc.stderr.decode(errors="replace").strip().splitlines()
        raise ConfigError(f"ffmpeg failed (exit {proc.returncode}): {msg[-1] if msg else ''}")


__all__ = ["animate"]
