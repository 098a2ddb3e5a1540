"""The frame data shared by the GIF / MP4 writer (:mod:`hexadyn.plotting.animation`) and the
HTML writer (:mod:`hexadyn.plotting.animation_html`): which samples become frames, the scene
at each, and the leg colours (stroke use or actuator force)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.errors import ConfigError
from hexadyn.plotting.motion import Motion
from hexadyn.plotting.scene import Scene, platform_scene
from hexadyn.pose import Pose

#: stroke-use colours: mid-stroke (0) → 0.6 light blue → 0.8 yellow → at a limit (1, red)
STROKE_COLOURS = [(0.0, "#3b6fb6"), (0.6, "#7fa7d6"), (0.8, "#f2b701"), (1.0, "#d62728")]


def leg_colour_values(
    motion: Motion, scene: Scene, color_by: str = "auto"
) -> tuple[str, NDArray[np.float64] | None, Any, Any, str]:
    """What the leg colours show at each frame.

    Returns (mode, values (M, 6) or None, colormap, norm, colourbar label); ``mode`` is
    "stroke" (|2 s − 1|, 0 mid-stroke, 1 at a limit; :class:`Scene`), "force" (|actuator
    force|, N, 0 to the run's largest) or "none". ``color_by="auto"`` picks stroke where
    the platform has a stroke, else force where the run has forces.

    Raises
    ------
    ConfigError
        ``color_by`` is not one of auto, stroke, force, none, or asks for what the run or
        platform lacks.
    """
    from matplotlib.colors import LinearSegmentedColormap, Normalize

    if color_by not in ("auto", "stroke", "force", "none"):
        raise ConfigError(f"color_by must be auto, stroke, force or none, got {color_by!r}")
    mode = color_by
    if mode == "auto":
        mode = (
            "stroke"
            if scene.stroke_use is not None
            else ("force" if motion.leg_forces is not None else "none")
        )
    if mode == "stroke":
        if scene.stroke_use is None:
            raise ConfigError(f"{motion.platform.name} has no stroke; color_by='force' or 'none'")
        return (
            mode,
            scene.stroke_use,
            LinearSegmentedColormap.from_list("stroke_use", STROKE_COLOURS),
            Normalize(0.0, 1.0),
            "stroke use |2s − 1| (0 mid, 1 at a limit)",
        )
    if mode == "force":
        if motion.leg_forces is None:
            raise ConfigError("the run has no leg forces; color_by='stroke' or 'none'")
        return (
            mode,
            None,
            LinearSegmentedColormap.from_list("force", STROKE_COLOURS),
            None,
            "|leg force| (N; red: the run's largest)",
        )
    return mode, None, None, None, ""


def _scene_frames(motion: Motion, idx: NDArray) -> Scene:
    p = motion.pose[idx]
    return platform_scene(motion.platform, Pose.from_angles(p[:, :3], p[:, 3:]))


def _colours(motion: Motion, scene: Scene, idx: NDArray, color_by: str):
    mode, vals, cmap, norm, label = leg_colour_values(motion, scene, color_by)
    if mode == "force":
        F = np.abs(motion.leg_forces[idx])
        fmax = float(np.max(F)) or 1.0
        norm = _normalize(0.0, fmax)
        vals = F
    if mode == "none":
        return mode, None, None, None, label
    import matplotlib as mpl

    cm = mpl.colormaps[cmap] if isinstance(cmap, str) else cmap
    rgba = cm(norm(np.clip(vals, norm.vmin, norm.vmax)))
    return mode, rgba, cm, norm, label


def _normalize(lo: float, hi: float):
    from matplotlib.colors import Normalize

    return Normalize(lo, hi)


def animation_frames(motion: Motion, max_frames: int, color_by: str = "auto"):
    """(frame sample indices, Scene of the frames, colour mode, RGBA (M, 6, 4) or None,
    colormap, norm, label): the shared frame data of the GIF / MP4 and HTML writers."""
    idx = motion.frame_indices(max_frames)
    scene = _scene_frames(motion, idx)
    mode, rgba, cm, norm, label = _colours(motion, scene, idx, color_by)
    return idx, scene, mode, rgba, cm, norm, label


__all__ = ["STROKE_COLOURS", "animation_frames", "leg_colour_values"]
