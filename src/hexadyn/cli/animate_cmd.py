"""``hexadyn animate``: an animation of a run from the CSV file a command wrote.

::

    hexadyn animate run/simulation.csv --platform PRESET|FILE --out run.gif|run.mp4|run.html
                    [--color-by auto|stroke|force|none] [--frames N] [--fps F] [--force]

The CSV is ``simulation.csv`` of ``hexadyn simulate --out DIR`` or ``tracking.csv`` of
``hexadyn track --out DIR``. GIF through Pillow, MP4 through ffmpeg (refused with a one-line
message where ffmpeg is missing), HTML an interactive page that works offline
(:func:`hexadyn.animate`, docs/visualisation.md).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from hexadyn.cli.common import add_force_argument, check_outputs, load_platform_arg
from hexadyn.errors import ConfigError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "animate",
        help="animate a run's CSV (GIF, MP4 or interactive HTML)",
        description="The platform moving, legs coloured by stroke use or force, a time "
        "readout and the time plots with a cursor.",
    )
    p.add_argument("csv", help="simulation.csv (hexadyn simulate) or tracking.csv (hexadyn track)")
    p.add_argument("--platform", required=True, help="preset name or TOML file of the run")
    p.add_argument("--out", required=True, help="output: .gif, .mp4 or .html")
    p.add_argument(
        "--color-by",
        default="auto",
        choices=["auto", "stroke", "force", "none"],
        help="leg colours (auto: stroke use where the platform has a stroke, else force)",
    )
    p.add_argument(
        "--frames",
        type=int,
        default=None,
        help="at most this many frames, evenly spaced in time (default 60 GIF/MP4, 120 HTML)",
    )
    p.add_argument("--fps", type=float, default=None, help="GIF/MP4 frames per second")
    add_force_argument(p)
    p.set_defaults(func=_animate)


def _animate(args) -> int:
    import numpy as np

    from hexadyn.plotting.animation import animate

    out = Path(args.out)
    check_outputs([out], force=args.force, inputs=[args.csv])
    if args.fps is not None and not (np.isfinite(args.fps) and 0.1 <= args.fps <= 100):
        raise ConfigError(f"--fps must be between 0.1 and 100 frames/s, got {args.fps:g}")
    if args.frames is not None and not 2 <= args.frames <= 5000:
        raise ConfigError(f"--frames must be between 2 and 5000, got {args.frames}")
    plat = load_platform_arg(args.platform)
    t0 = time.perf_counter()
    animate(
        args.csv,
        out,
        platform=plat,
        color_by=args.color_by,
        max_frames=args.frames,
        fps=args.fps,
        overwrite=True,  # checked above, before any work
    )
    size = out.stat().st_size
    print(f"wrote {out} ({size / 1e6:.2f} MB, {time.perf_counter() - t0:.1f} s)")
    return 0
