"""Open a local HTML page in headless Chromium with the network cut off, and report what a
reader would see: console errors, requests that tried to leave the machine, images that did
not load, whether the 3-D canvas shows something (pixel spread of a screenshot) and whether
the time slider moves the platform (two screenshots differ).

Used by tests/plotting/test_animation_html.py and tests/report/test_html.py. Needs the
``playwright`` package (``pip install playwright``; no browser download: it drives the
system's Chromium, ``apt-get install chromium``)."""

from __future__ import annotations

import io
import os
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

#: the Chromium flags of the check: headless, no sandbox (root in CI), software WebGL, no
#: background traffic (updates, sync, component downloads)
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
]
#: the slider's readout ("t = 0.000 s"): the first label of plotly's slider
_CURRENT_VALUE = (
    "() => (document.querySelector('.slider-container text.slider-label') || {}).textContent"
)
INSTALL_HINT = "apt-get install chromium && pip install playwright"


def find_chromium() -> str | None:
    """The Chromium executable: $HEXADYN_CHROMIUM, else chromium / chromium-browser /
    google-chrome on PATH; None if there is none."""
    env = os.environ.get("HEXADYN_CHROMIUM")
    if env and Path(env).is_file():
        return env
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def skip_reason() -> str | None:
    """Why the browser check cannot run here, or None."""
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return f"the playwright package is not installed ({INSTALL_HINT})"
    if find_chromium() is None:
        return f"no Chromium found on PATH or in $HEXADYN_CHROMIUM ({INSTALL_HINT})"
    return None


@dataclass
class PageCheck:
    """What the page showed (see the module docstring)."""

    console_errors: list[str] = field(default_factory=list)
    blocked_requests: list[str] = field(default_factory=list)
    broken_images: list[str] = field(default_factory=list)
    n_images: int = 0
    canvas_std: float = 0.0
    slider_change: float = 0.0
    slider_labels: tuple[str, str] = ("", "")


def _png_array(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float)


def _canvas_shooter(page, frame, in_iframe: bool):
    """A function that screenshots the 3-D canvas as an (H, W, 3) array. In an iframe the
    canvas is cut out of a viewport screenshot (an element screenshot inside a file://
    frame waits for a stability that the frame never reports)."""
    canvas = frame.locator(".gl-container canvas").first
    if not in_iframe:
        return lambda: _png_array(canvas.screenshot())
    el = frame.frame_element()
    el.scroll_into_view_if_needed()
    page.wait_for_timeout(300)

    def shoot():
        fb = el.bounding_box()
        cb = frame.evaluate(
            "() => { const r = document.querySelector('.gl-container canvas')"
            ".getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; }"
        )
        clip = {"x": fb["x"] + cb[0], "y": fb["y"] + cb[1], "width": cb[2], "height": cb[3]}
        return _png_array(page.screenshot(clip=clip))

    return shoot


def check_page(path: str | Path, *, animation_frame: str | None = None) -> PageCheck:
    """Open ``path`` offline and run the checks.

    Parameters
    ----------
    path : the HTML file
    animation_frame : for a page that shows the animation in an iframe, the iframe's
        ``src`` ending (e.g. ".html"); None: the animation is in the page itself
    """
    from playwright.sync_api import sync_playwright

    url = Path(path).resolve().as_uri()
    out = PageCheck()
    with tempfile.TemporaryDirectory() as profile, sync_playwright() as pw:
        ctx = pw.chromium.launch_persistent_context(
            profile,
            executable_path=find_chromium(),
            headless=True,
            args=CHROMIUM_ARGS,
            offline=True,
            viewport={"width": 1400, "height": 900},
        )
        try:
            page = ctx.new_page()

            def on_route(route):
                if route.request.url.startswith("file:"):
                    route.continue_()
                else:
                    out.blocked_requests.append(route.request.url)
                    route.abort()

            ctx.route("**/*", on_route)
            page.on(
                "console",
                lambda m: out.console_errors.append(m.text) if m.type == "error" else None,
            )
            page.on("pageerror", lambda e: out.console_errors.append(str(e)))
            page.goto(url, wait_until="load")
            imgs = page.evaluate(
                "() => Array.from(document.images).map(i => [i.src, i.complete && i.naturalWidth > 0])"
            )
            out.n_images = len(imgs)
            out.broken_images = [src for src, ok in imgs if not ok]
            frame = page.main_frame
            if animation_frame is not None:
                frame = next(f for f in page.frames if f.url.endswith(animation_frame))
            frame.wait_for_selector(".gl-container canvas", timeout=30000)
            frame.wait_for_selector(".slider-rail-rect", timeout=30000)
            page.wait_for_timeout(1500)
            shoot = _canvas_shooter(page, frame, animation_frame is not None)
            before = shoot()
            out.canvas_std = float(before.std())
            label0 = frame.evaluate(_CURRENT_VALUE)
            rail = frame.locator(".slider-rail-touch-rect").first
            rb = rail.bounding_box()
            rail.click(position={"x": 0.85 * rb["width"], "y": rb["height"] / 2})
            page.wait_for_timeout(1500)
            after = shoot()
            out.slider_change = float(np.abs(after - before).mean())
            label1 = frame.evaluate(_CURRENT_VALUE)
            out.slider_labels = (label0, label1)
        finally:
            ctx.close()
    return out
