"""The interactive HTML animation (plotly): a 3-D scene to rotate and zoom, a time slider
with play / pause, and the run's time plots with a cursor that follows the slider.

plotly.js is inlined in the page (``include_plotlyjs=True``, about 4.7 MB) or referenced
from a local file (``plotlyjs="assets/plotly.min.js"``, the report's pages, which share one
copy written by :func:`write_plotlyjs`): nothing is fetched from the network when the page
is viewed. Why plotly and not three.js or matplotlib's ``to_jshtml``: docs/visualisation.md
(measured file sizes and creation times).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from hexadyn.output_files import atomic_path, write_text
from hexadyn.plotting.animation_frames import animation_frames
from hexadyn.plotting.motion import Motion
from hexadyn.plotting.platform_view import AXIS_COLOURS, VIEW_AZIMUTH_DEG, VIEW_ELEVATION_DEG
from hexadyn.plotting.scene import Scene

#: decimals kept in the page's coordinates (m: 10 µm) and time-plot values
DECIMALS = 5
#: at most this many samples per time-plot curve (evenly strided)
MAX_CURVE_POINTS = 2000
#: plotly colours of the drawing (the matplotlib view's greys and blues)
_BASE = "rgb(115,115,115)"
_CYL = "rgb(64,64,64)"
_PIS = "rgb(153,153,153)"
_RAIL = "rgb(140,140,140)"
_PLATE = "rgb(31,119,180)"
_AXES = {"tab:red": "rgb(214,39,40)", "tab:green": "rgb(44,160,44)", "tab:blue": "rgb(31,119,180)"}


def _r(a) -> list:
    return np.round(np.asarray(a, dtype=float), DECIMALS).tolist()


def _rgb(rgba) -> str:
    r, g, b = (int(round(255 * float(c))) for c in rgba[:3])
    return f"rgb({r},{g},{b})"


def _colorscale(cm, n: int = 11) -> list:
    return [[k / (n - 1), _rgb(cm(k / (n - 1)))] for k in range(n)]


def _segments(seg) -> tuple[list, list, list]:
    """(K, 2, 3) segments as one polyline with None breaks."""
    xs, ys, zs = [], [], []
    for a, b in seg:
        xs += [a[0], b[0], None]
        ys += [a[1], b[1], None]
        zs += [a[2], b[2], None]
    r = lambda v: [None if q is None else round(float(q), DECIMALS) for q in v]  # noqa: E731
    return r(xs), r(ys), r(zs)


def _line(points, line: dict, name: str, **extra) -> dict:
    """A 3-D polyline through ``points`` (K, 3), m, as a plain plotly trace dict."""
    p = np.asarray(points, dtype=float)
    return dict(
        type="scatter3d",
        x=_r(p[:, 0]),
        y=_r(p[:, 1]),
        z=_r(p[:, 2]),
        mode="lines",
        line=line,
        name=name,
        **extra,
    )


def _frame(origin, axes) -> list[dict]:
    """The x, y, z axis traces of a frame at ``origin`` (3,) whose axes are the columns of
    ``axes`` (3, 3), m."""
    o, A = np.asarray(origin, dtype=float), np.asarray(axes, dtype=float)
    return [
        _line(
            np.stack([o, o + A[:, k]]),
            dict(color=_AXES[AXIS_COLOURS[k]], width=4),
            "xyz"[k],
            hoverinfo="skip",
        )
        for k in range(3)
    ]


def _dynamic(scene: Scene, m: int, rgba) -> list[dict]:
    """The moving traces of frame m, in a fixed order, as plain plotly trace dicts (the
    frames are not validated one by one: :func:`write_animation_html`)."""
    ol = scene.platform_outline[m]
    K = ol.shape[0] - 1
    out = [
        dict(
            type="mesh3d",
            x=_r(ol[:-1, 0]),
            y=_r(ol[:-1, 1]),
            z=_r(ol[:-1, 2]),
            i=[0] * (K - 2),
            j=list(range(1, K - 1)),
            k=list(range(2, K)),
            color=_PLATE,
            opacity=0.3,
            hoverinfo="skip",
            name="platform",
        ),
        _line(ol, dict(color=_PLATE, width=5), "platform", hoverinfo="skip"),
    ]
    pss = scene.kind == "pss"
    for i in range(6):
        c, p = scene.cylinder[m, i], scene.piston[m, i]
        cyl_col = _CYL if (pss or rgba is None) else _rgb(rgba[m, i])
        pis_col = (_rgb(rgba[m, i]) if rgba is not None else _CYL) if pss else _PIS
        name = f"leg {i + 1}"
        out.append(
            _line(
                p,
                dict(color=pis_col, width=4 if pss else 5),
                name,
                hovertemplate=f"{name}<extra></extra>",
            )
        )
        out.append(
            _line(
                c,
                dict(color=cyl_col, width=12),
                name,
                hovertemplate=f"{name}: {scene.coordinates[m, i]:.4f} m<extra></extra>",
            )
        )
    joints = np.concatenate([scene.base_joints[m], scene.platform_joints[m]])
    out.append(
        dict(
            type="scatter3d",
            x=_r(joints[:, 0]),
            y=_r(joints[:, 1]),
            z=_r(joints[:, 2]),
            mode="markers",
            marker=dict(size=4, color="white", line=dict(color="black", width=2)),
            name="joints",
            hoverinfo="skip",
        )
    )
    out += _frame(scene.frame_origin[m], scene.frame_axes[m])
    return out


def _static(scene: Scene) -> list[dict]:
    """The traces that do not move: base outline, drive rails, base frame."""
    out = []
    if scene.base_outline is not None:
        bo = scene.base_outline
        out.append(_line(bo, dict(color=_BASE, width=3, dash="dash"), "base", hoverinfo="skip"))
    if scene.rails is not None:
        x, y, z = _segments(scene.rails)
        out.append(
            dict(
                type="scatter3d",
                x=x,
                y=y,
                z=z,
                mode="lines",
                line=dict(color=_RAIL, width=6),
                name="drive rails",
                hoverinfo="skip",
            )
        )
    out += _frame(np.zeros(3), scene.frame_length * np.eye(3))
    return out


def animation_figure(
    motion: Motion,
    *,
    color_by: str = "auto",
    max_frames: int = 120,
    panels: Sequence[int] | None = None,
):
    """The plotly figure of a run: 3-D scene, slider, play / pause, time plots.

    Returns
    -------
    dict
        The plotly figure as a dict (``data``, ``layout``, ``frames``); frames named by
        their index, the slider's labels the frames' times, s.
    """
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    idx, scene, mode, rgba, cm, norm, label = animation_frames(motion, max_frames, color_by)
    chosen = list(range(min(3, len(motion.panels)))) if panels is None else list(panels)
    n = max(len(chosen), 1)
    specs = [[{"type": "scene", "rowspan": n}, {"type": "xy"}]] + [
        [None, {"type": "xy"}] for _ in range(n - 1)
    ]
    titles = [f"{motion.panels[k].title} ({motion.panels[k].unit})" for k in chosen]
    fig = make_subplots(
        rows=n,
        cols=2,
        specs=specs,
        column_widths=[0.56, 0.44],
        horizontal_spacing=0.06,
        vertical_spacing=0.1,
        subplot_titles=[""] + titles if titles else None,
    )
    static = _static(scene)
    for tr in static:
        fig.add_trace(tr, row=1, col=1)
    if cm is not None:
        fig.add_trace(
            go.Scatter3d(
                x=[0.0],
                y=[0.0],
                z=[0.0],
                mode="markers",
                hoverinfo="skip",
                showlegend=False,
                marker=dict(
                    size=0.1,
                    opacity=0.0,
                    color=[norm.vmin],
                    cmin=norm.vmin,
                    cmax=norm.vmax,
                    colorscale=_colorscale(cm),
                    showscale=True,
                    colorbar=dict(
                        title=dict(text=label, side="top"),
                        orientation="h",
                        x=0.27,
                        y=-0.01,
                        yanchor="top",
                        len=0.45,
                        thickness=12,
                    ),
                ),
            ),
            row=1,
            col=1,
        )
    first_dynamic = len(fig.data)
    for tr in _dynamic(scene, 0, rgba):
        fig.add_trace(tr, row=1, col=1)  # validated once, here
    n_dyn = len(fig.data) - first_dynamic
    t = motion.t
    stride = max(1, int(np.ceil(t.size / MAX_CURVE_POINTS)))
    cursor_ids, cursor_spans = [], []
    for r, k in enumerate(chosen):
        pnl = motion.panels[k]
        lo, hi = np.inf, -np.inf
        for name, y in pnl.curves.items():
            y = np.asarray(y, dtype=float)
            lo, hi = min(lo, np.nanmin(y)), max(hi, np.nanmax(y))
            fig.add_trace(
                go.Scatter(
                    x=_r(t[::stride]),
                    y=_r(y[::stride]),
                    mode="lines",
                    name=name,
                    line=dict(width=1.3, dash="dash" if name in pnl.dashed else "solid"),
                    legend=f"legend{r + 1}" if r else "legend",
                ),
                row=r + 1,
                col=2,
            )
        span = (hi - lo) or 1.0
        cursor_spans.append((lo - 0.05 * span, hi + 0.05 * span))
    for r, (lo, hi) in enumerate(cursor_spans):
        fig.add_trace(
            go.Scatter(
                x=[t[idx[0]], t[idx[0]]],
                y=[lo, hi],
                mode="lines",
                showlegend=False,
                line=dict(color="black", width=1),
                hoverinfo="skip",
            ),
            row=r + 1,
            col=2,
        )
        cursor_ids.append(len(fig.data) - 1)
    for tr in fig.data[: first_dynamic + n_dyn]:
        tr.showlegend = False
    frames = []
    dyn_ids = list(range(first_dynamic, first_dynamic + n_dyn))
    for m, k in enumerate(idx):
        data = _dynamic(scene, m, rgba)
        tk = round(float(t[k]), DECIMALS)
        data += [dict(type="scatter", x=[tk, tk], y=list(s)) for s in cursor_spans]
        frames.append(dict(data=data, traces=dyn_ids + cursor_ids, name=str(m)))
    steps = [
        dict(
            method="animate",
            label=f"{t[k]:.3f}",
            args=[
                [str(m)],
                dict(
                    mode="immediate",
                    frame=dict(duration=0, redraw=True),
                    transition=dict(duration=0),
                ),
            ],
        )
        for m, k in enumerate(idx)
    ]
    lim = scene.cube()
    el, az = np.deg2rad(VIEW_ELEVATION_DEG), np.deg2rad(VIEW_AZIMUTH_DEG)
    eye = 1.9 * np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    fig.update_layout(
        title=dict(text=motion.title, x=0.01, font=dict(size=14)),
        height=720,
        margin=dict(l=10, r=10, t=60, b=150),
        template="plotly_white",
        scene=dict(
            xaxis=dict(range=_r(lim[0]), title="x (m)"),
            yaxis=dict(range=_r(lim[1]), title="y (m)"),
            zaxis=dict(range=_r(lim[2]), title="z (m)"),
            aspectmode="cube",
            camera=dict(eye=dict(x=eye[0], y=eye[1], z=eye[2])),
            uirevision="keep",
        ),
        updatemenus=[
            dict(
                type="buttons",
                direction="left",
                x=0.0,
                y=-0.13,
                yanchor="top",
                xanchor="left",
                pad=dict(t=40, r=10),
                showactive=False,
                buttons=[
                    dict(
                        label="▶",
                        method="animate",
                        args=[
                            None,
                            dict(
                                frame=dict(duration=60, redraw=True),
                                fromcurrent=True,
                                transition=dict(duration=0),
                                mode="immediate",
                            ),
                        ],
                    ),
                    dict(
                        label="❚❚",
                        method="animate",
                        args=[
                            [None],
                            dict(
                                frame=dict(duration=0, redraw=False),
                                mode="immediate",
                                transition=dict(duration=0),
                            ),
                        ],
                    ),
                ],
            )
        ],
    )
    for r in range(len(chosen)):
        dom = fig.get_subplot(r + 1, 2).yaxis.domain
        key = "legend" if r == 0 else f"legend{r + 1}"
        fig.update_layout(
            {
                key: dict(  # inside the panel, top right: clear of the panel's title
                    x=1.0,
                    xanchor="right",
                    y=dom[1],
                    yanchor="top",
                    orientation="h",
                    font=dict(size=9),
                    bgcolor="rgba(255,255,255,0.75)",
                )
            }
        )
    for ann in fig.layout.annotations:  # the subplot titles, left-aligned on their panels
        ann.update(x=ann.x - 0.5 * 0.44 + 0.005, xanchor="left", font=dict(size=12))
    fig.update_xaxes(title_text="t (s)", row=n, col=2)
    out = fig.to_dict()
    out["frames"] = frames
    # the slider (one step per frame) as a plain dict too: validating it costs ~0.4 s
    out["layout"]["sliders"] = [
        dict(
            active=0,
            steps=steps,
            x=0.06,
            len=0.9,
            y=-0.13,
            yanchor="top",
            pad=dict(t=10),
            font=dict(color="rgba(0,0,0,0)"),  # no label under each of the many steps
            currentvalue=dict(prefix="t = ", suffix=" s", font=dict(size=14, color="black")),
        )
    ]
    return out


def write_plotlyjs(path: str | Path) -> Path:
    """Write plotly.js (the offline bundle of the installed plotly) to ``path``."""
    from plotly.offline import get_plotlyjs

    return write_text(path, get_plotlyjs())


def write_animation_html(
    motion: Motion,
    out: str | Path,
    *,
    color_by: str = "auto",
    max_frames: int = 120,
    panels: Sequence[int] | None = None,
    plotlyjs: str | None = None,
) -> Path:
    """Write the page of :func:`animation_figure` to ``out`` (atomically).

    ``plotlyjs`` None inlines plotly.js (a page that works alone, offline); a relative path
    such as ``"../assets/plotly.min.js"`` references a local copy instead
    (:func:`write_plotlyjs`)."""
    fig = animation_figure(motion, color_by=color_by, max_frames=max_frames, panels=panels)
    import plotly.io as pio

    html = pio.to_html(
        fig,
        validate=False,  # the frames are plain dicts; the traces were validated once
        include_plotlyjs=True if plotlyjs is None else plotlyjs,
        full_html=True,
        auto_play=False,
        div_id="animation",
        config={"displaylogo": False, "responsive": True},
    )
    out = Path(out)
    with atomic_path(out) as tmp:
        tmp.write_text(html, encoding="utf-8")
    return out


__all__ = ["animation_figure", "write_animation_html", "write_plotlyjs"]
