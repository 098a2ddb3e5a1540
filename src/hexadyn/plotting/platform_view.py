"""A 3-D view of a platform at a pose (matplotlib): :func:`plot_platform`.

Draws the :class:`~hexadyn.plotting.scene.Scene` of the pose: the base outline (grey), the
platform plate (translucent blue), each leg as a thick cylinder and a thin piston (UPS) or
a drive rail, a slider block and a rod (PSS, the 3-2-1 platform), the joints (dots), the
base frame at the origin and the platform frame at its centre of mass (x red, y green,
z blue), with equal axis spans so that the mechanism is not distorted. The animations
(:mod:`hexadyn.plotting.animation`) reuse :class:`PlatformArtists` and move it frame by frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.geometry.platform import Platform
from hexadyn.plotting.scene import Scene, platform_scene
from hexadyn.pose import Pose

#: colours of the drawing
BASE_COLOUR = "0.45"
PLATFORM_COLOUR = "tab:blue"
CYLINDER_COLOUR = "0.25"
PISTON_COLOUR = "0.6"
RAIL_COLOUR = "0.55"
AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")
#: default view: elevation and azimuth, degrees (the papers' figures look from above, from
#: the front left)
VIEW_ELEVATION_DEG = 22.0
VIEW_AZIMUTH_DEG = -58.0


@dataclass
class PlatformArtists:
    """The matplotlib artists of one drawn pose (so that an animation can move them).

    Attributes
    ----------
    base : Line3D or None  closed base outline (None for PSS legs)
    platform_edge : Line3D  closed platform outline
    platform_face : Poly3DCollection  the platform plate
    cylinders, pistons : list of six Line3D  (PSS: slider blocks and rods)
    rails : list of Line3D  PSS drive axes (empty for UPS)
    base_joints, platform_joints : Line3D  joint markers
    frames : list of six Line3D  base frame x, y, z, then platform frame x, y, z
    labels : list of Text  leg numbers (empty when not drawn)
    """

    base: object
    platform_edge: object
    platform_face: object
    cylinders: list
    pistons: list
    rails: list
    base_joints: object
    platform_joints: object
    frames: list
    labels: list

    @property
    def axes(self):
        """The 3-D axes drawn on."""
        return self.platform_edge.axes

    def all(self) -> list:
        """Every artist, flat."""
        out = [self.platform_edge, self.platform_face, self.base_joints]
        out += [] if self.base is None else [self.base]
        out += [self.platform_joints, *self.cylinders, *self.pistons, *self.rails]
        return out + [*self.frames, *self.labels]

    def update(self, scene: Scene, m: int = 0, leg_colours: ArrayLike | None = None) -> None:
        """Move the artists to pose ``m`` of ``scene``; ``leg_colours`` (6,) colours the
        cylinders (UPS) or rods (PSS)."""
        ol = scene.platform_outline[m]
        self.platform_edge.set_data_3d(ol[:, 0], ol[:, 1], ol[:, 2])
        self.platform_face.set_verts([ol[:-1]])
        for i in range(6):
            c, p = scene.cylinder[m, i], scene.piston[m, i]
            self.cylinders[i].set_data_3d(c[:, 0], c[:, 1], c[:, 2])
            self.pistons[i].set_data_3d(p[:, 0], p[:, 1], p[:, 2])
            if leg_colours is not None:
                target = self.pistons[i] if scene.kind == "pss" else self.cylinders[i]
                target.set_color(leg_colours[i])
        bj, pj = scene.base_joints[m], scene.platform_joints[m]
        self.base_joints.set_data_3d(bj[:, 0], bj[:, 1], bj[:, 2])
        self.platform_joints.set_data_3d(pj[:, 0], pj[:, 1], pj[:, 2])
        o, A = scene.frame_origin[m], scene.frame_axes[m]
        for k in range(3):
            e = np.stack([o, o + A[:, k]])
            self.frames[3 + k].set_data_3d(e[:, 0], e[:, 1], e[:, 2])
        for i, txt in enumerate(self.labels):
            q = _label_point(scene, m, i)
            txt.set_position_3d(q)


def _label_point(scene: Scene, m: int, i: int) -> NDArray:
    seg = scene.piston[m, i] if scene.kind == "pss" else scene.cylinder[m, i]
    return 0.5 * (seg[0] + seg[1])


def draw_scene(
    ax,
    scene: Scene,
    m: int = 0,
    *,
    leg_colours: ArrayLike | None = None,
    labels: bool = True,
    limits: NDArray | None = None,
) -> PlatformArtists:
    """Draw pose ``m`` of ``scene`` on a 3-D axes; returns the artists.

    ``limits`` (3, 2) fixes the axis ranges (m; default :meth:`Scene.cube` of the scene, so
    that all its poses fit at equal aspect)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    base = None
    if scene.base_outline is not None:
        bo = scene.base_outline
        (base,) = ax.plot(bo[:, 0], bo[:, 1], bo[:, 2], color=BASE_COLOUR, lw=1.5, ls="--")
    rails = []
    if scene.rails is not None:
        for r in scene.rails:
            (ln,) = ax.plot(r[:, 0], r[:, 1], r[:, 2], color=RAIL_COLOUR, lw=2.5, alpha=0.8)
            rails.append(ln)
    ol = scene.platform_outline[m]
    face = Poly3DCollection([ol[:-1]], facecolor=PLATFORM_COLOUR, alpha=0.25, edgecolor="none")
    ax.add_collection3d(face)
    (edge,) = ax.plot(ol[:, 0], ol[:, 1], ol[:, 2], color=PLATFORM_COLOUR, lw=2.0)
    cyl_w, pis_w = (7.0, 3.0) if scene.kind == "ups" else (9.0, 3.5)
    cyl_c = CYLINDER_COLOUR if scene.kind == "ups" else "0.3"
    pis_c = PISTON_COLOUR if scene.kind == "ups" else CYLINDER_COLOUR
    cylinders, pistons = [], []
    for i in range(6):
        c, p = scene.cylinder[m, i], scene.piston[m, i]
        (lp,) = ax.plot(p[:, 0], p[:, 1], p[:, 2], color=pis_c, lw=pis_w, solid_capstyle="butt")
        (lc,) = ax.plot(c[:, 0], c[:, 1], c[:, 2], color=cyl_c, lw=cyl_w, solid_capstyle="butt")
        cylinders.append(lc)
        pistons.append(lp)
    bj, pj = scene.base_joints[m], scene.platform_joints[m]
    ms = 5.0
    (bjl,) = ax.plot(bj[:, 0], bj[:, 1], bj[:, 2], "o", color="k", ms=ms, mfc="w", mew=1.2)
    (pjl,) = ax.plot(pj[:, 0], pj[:, 1], pj[:, 2], "o", color="k", ms=ms, mfc="w", mew=1.2)
    frames = []
    L = scene.frame_length
    for k in range(3):
        e = np.zeros((2, 3))
        e[1, k] = L
        (ln,) = ax.plot(e[:, 0], e[:, 1], e[:, 2], color=AXIS_COLOURS[k], lw=1.6)
        frames.append(ln)
    o, A = scene.frame_origin[m], scene.frame_axes[m]
    for k in range(3):
        e = np.stack([o, o + A[:, k]])
        (ln,) = ax.plot(e[:, 0], e[:, 1], e[:, 2], color=AXIS_COLOURS[k], lw=1.6)
        frames.append(ln)
    texts = []
    if labels:
        for i in range(6):
            q = _label_point(scene, m, i)
            texts.append(ax.text(q[0], q[1], q[2], f" {i + 1}", fontsize=8, color="k", zorder=10))
    lim = scene.cube() if limits is None else np.asarray(limits, dtype=float)
    ax.set_xlim(*lim[0])
    ax.set_ylim(*lim[1])
    ax.set_zlim(*lim[2])
    ax.set_box_aspect((1.0, 1.0, 1.0))
    ax.set_xlabel("x (m)", labelpad=2)
    ax.set_ylabel("y (m)", labelpad=2)
    ax.set_zlabel("z (m)", labelpad=2)
    ax.tick_params(labelsize=7, pad=0)
    ax.view_init(elev=VIEW_ELEVATION_DEG, azim=VIEW_AZIMUTH_DEG)
    art = PlatformArtists(base, edge, face, cylinders, pistons, rails, bjl, pjl, frames, texts)
    if leg_colours is not None:
        art.update(scene, m, leg_colours)
    return art


def plot_platform(
    plat: Platform,
    pose: Pose | None = None,
    ax=None,
    *,
    labels: bool = True,
    title: str | None = None,
) -> PlatformArtists:
    """Draw ``plat`` at ``pose`` on a matplotlib 3-D axes.

    Parameters
    ----------
    plat : Platform
        UPS (extensible legs: cylinder and piston) or PSS legs (the 3-2-1 platform:
        drive rail, slider, rod).
    pose : Pose, optional
        A single pose; default ``plat.home`` (the identity pose if the platform has none).
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        Drawn into; default a new figure (``ax.figure``) of 6.4 × 5.6 in.
    labels : bool
        Write the leg numbers 1–6 beside the legs.
    title : str, optional
        Axes title; default the platform name, its leg type and the pose.

    Returns
    -------
    PlatformArtists
        The artists (``.all()``); the axes is ``artists.axes``.

    Raises
    ------
    WorkspaceError
        A leg cannot reach its platform joint at ``pose``.

    Examples
    --------
    >>> import hexadyn as hd
    >>> art = hd.plot_platform(hd.preset("yildiz2012"))
    >>> len(art.cylinders), art.axes.name
    (6, '3d')
    """
    if pose is None:
        pose = plat.home if plat.home is not None else Pose.identity([0.0, 0.0, 0.0])
    if pose.is_batch:
        raise ValueError("plot_platform draws one pose; got a batch (use hd.animate)")
    if ax is None:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(6.4, 5.6))
        ax = fig.add_subplot(projection="3d")
        fig.subplots_adjust(left=0.0, right=0.95, bottom=0.03, top=0.9)
    scene = platform_scene(plat, pose)
    art = draw_scene(ax, scene, labels=labels)
    if title is None:
        x = pose.position
        a = np.round(np.rad2deg(pose.angles()), 1) + 0.0  # + 0.0: no "-0.0"
        title = (
            f"{plat.name}: {scene.kind.upper()} legs\n"
            f"t = ({x[0]:.3f}, {x[1]:.3f}, {x[2]:.3f}) m, "
            f"(A_x, A_y, A_z) = ({a[0]:.1f}, {a[1]:.1f}, {a[2]:.1f})°"
        )
    ax.set_title(title, fontsize=9)
    return art


__all__ = ["PlatformArtists", "draw_scene", "plot_platform"]
