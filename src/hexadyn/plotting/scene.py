"""What a 3-D view of a platform draws, as plain arrays: the geometry of one or many poses.

:func:`platform_scene` turns a :class:`~hexadyn.Platform` and a pose (single or a batch) into
a :class:`Scene`: the base outline, the platform outline, each leg's cylinder and piston (UPS
legs) or drive rail, slider and rod (PSS legs), the joints and the two frames. Every point
comes from the platform's own inverse kinematics (:meth:`Platform.inverse_kinematics`, one
kernel per leg type, :mod:`hexadyn.legs`); this module only decides how long the drawn
cylinder and piston are. The matplotlib view (:mod:`hexadyn.plotting.platform_view`) and the
animations (:mod:`hexadyn.plotting.animation`, :mod:`hexadyn.plotting.animation_html`) draw
the same scene.

Drawn actuator of a UPS leg (docs/visualisation.md)::

    b_i ●━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━─────────────● P_i = t + R p_i
        └──────── cylinder, length ℓ_c, from the base joint ─┘└ piston ┘

ℓ_c is the two-body leg's ``cyl_length`` where the preset gives one (docs/two-body-leg.md),
else 90 % of the shortest stroke length (a piston that shows 10 % of L_min when retracted),
else 55 % of the home leg length.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexadyn.geometry.platform import Platform
from hexadyn.legs import PSSLegs
from hexadyn.pose import Pose

#: drawn cylinder length as a fraction of the shortest stroke length (no two-body table)
CYLINDER_FRACTION_OF_MIN = 0.9
#: drawn cylinder length as a fraction of the home leg length (no stroke, no two-body table)
CYLINDER_FRACTION_OF_HOME = 0.55


@dataclass(frozen=True)
class Scene:
    """The drawable geometry of a platform at M poses (all points in the base frame, m).

    Attributes
    ----------
    kind : "ups" or "pss"
    base_outline : (K, 3) or None  closed polygon through the base joints (UPS), fixed;
        None for PSS legs (their fixed parts are the rails)
    rails : (6, 2, 3) or None  PSS: each drive axis, the segment the slider runs on, fixed
    platform_outline : (M, Kp, 3)  closed polygon: the hull of the platform joints (UPS) or
        the plate rectangle (PSS, :func:`_rectangle`)
    base_joints : (M, 6, 3)  base joints b_i (UPS) or slider hinges C_i (PSS)
    platform_joints : (M, 6, 3)  t + R p_i
    cylinder : (M, 6, 2, 3)  UPS: cylinder ends; PSS: the slider block (hinge to hinge + a
        short stub along the axis, drawn thick)
    piston : (M, 6, 2, 3)  UPS: piston ends; PSS: the rod C_i → B_i
    frame_origin : (M, 3)  platform frame origin t
    frame_axes : (M, 3, 3)  platform frame axes (columns of R) scaled to the frame length
    frame_length : float  drawn length of a frame axis, m
    coordinates : (M, 6)  actuator coordinates (UPS: L_i, PSS: Δl_i), m
    stroke_use : (M, 6) or None  |2 s − 1| with s = (ρ − ρ_min)/(ρ_max − ρ_min): 0 at
        mid-stroke, 1 at a limit, > 1 beyond it; None without a stroke
    size : float  a length that spans the mechanism (for markers and padding), m
    """

    kind: str
    base_outline: NDArray[np.float64]
    rails: NDArray[np.float64] | None
    platform_outline: NDArray[np.float64]
    base_joints: NDArray[np.float64]
    platform_joints: NDArray[np.float64]
    cylinder: NDArray[np.float64]
    piston: NDArray[np.float64]
    frame_origin: NDArray[np.float64]
    frame_axes: NDArray[np.float64]
    frame_length: float
    coordinates: NDArray[np.float64]
    stroke_use: NDArray[np.float64] | None
    size: float

    def bounds(self) -> NDArray[np.float64]:
        """(2, 3) lower and upper corner of everything drawn at every pose, m."""
        pts = [
            self.platform_outline.reshape(-1, 3),
            self.cylinder.reshape(-1, 3),
            self.piston.reshape(-1, 3),
            (self.frame_origin[:, None, :] + np.swapaxes(self.frame_axes, 1, 2)).reshape(-1, 3),
            np.zeros((1, 3)),
        ]
        if self.rails is not None:
            pts.append(self.rails.reshape(-1, 3))
        if self.base_outline is not None:
            pts.append(self.base_outline.reshape(-1, 3))
        allp = np.concatenate(pts)
        return np.stack([allp.min(axis=0), allp.max(axis=0)])

    def cube(self, pad: float = 0.05) -> NDArray[np.float64]:
        """(3, 2) axis limits of equal span that contain :meth:`bounds` with ``pad`` × span
        margin on each side, m (for an equal-aspect view)."""
        lo, hi = self.bounds()
        mid = 0.5 * (lo + hi)
        half = 0.5 * float(np.max(hi - lo)) * (1.0 + 2.0 * pad)
        return np.stack([mid - half, mid + half], axis=1)


def _ring(points: NDArray, normal_hint: NDArray | None = None) -> NDArray:
    """The convex hull of points (K, 3) lying near a plane, as a closed polygon (K'+1, 3),
    ordered by angle about the centroid in the plane of best fit."""
    c = points.mean(axis=0)
    d = points - c
    _, _, vt = np.linalg.svd(d)
    u, v = vt[0], vt[1]
    xy = np.c_[d @ u, d @ v]
    # convex hull in 2-D (monotone chain; few points)
    order = sorted(range(len(xy)), key=lambda k: (xy[k, 0], xy[k, 1]))

    def cross(o, a, b):
        return (xy[a, 0] - xy[o, 0]) * (xy[b, 1] - xy[o, 1]) - (xy[a, 1] - xy[o, 1]) * (
            xy[b, 0] - xy[o, 0]
        )

    lower: list[int] = []
    for k in order:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], k) <= 1e-12:
            lower.pop()
        lower.append(k)
    upper: list[int] = []
    for k in reversed(order):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], k) <= 1e-12:
            upper.pop()
        upper.append(k)
    hull = lower[:-1] + upper[:-1]
    return points[hull + hull[:1]]


def _cylinder_length(plat: Platform) -> NDArray[np.float64]:
    """Drawn cylinder length per UPS leg (6,), m (module docstring)."""
    table = plat.params.get("two_body_legs")
    if table is not None and table.get("cyl_length") is not None:
        return np.broadcast_to(np.asarray(table["cyl_length"], dtype=float), (6,)).copy()
    if plat.stroke is not None:
        return CYLINDER_FRACTION_OF_MIN * plat.stroke[:, 0]
    home = plat.home if plat.home is not None else Pose.identity([0.0, 0.0, 0.0])
    return CYLINDER_FRACTION_OF_HOME * plat.inverse_kinematics(home).lengths


def platform_scene(plat: Platform, pose: Pose) -> Scene:
    """The drawable geometry of ``plat`` at ``pose`` (single or a batch of M poses).

    Parameters
    ----------
    plat : Platform
        UPS (extensible legs) or PSS (slider and rod, the 3-2-1 platform) legs.
    pose : Pose
        Single or batched; positions m, rotations.

    Returns
    -------
    Scene
        Arrays with a leading axis of M poses (M = 1 for a single pose).

    Raises
    ------
    WorkspaceError
        A leg cannot reach its platform joint at one of the poses (PSS: rod shorter than
        the joint's distance from the drive axis); from :meth:`Platform.inverse_kinematics`,
        naming the leg and the pose.
    """
    if not pose.is_batch:
        pose = Pose(pose.position[None, :], pose.rotation[None, :, :])
    st = plat.inverse_kinematics(pose)
    M = pose.position.shape[0]
    b = np.asarray(st.base_joints, dtype=float).reshape(M, 6, 3)
    P = np.asarray(st.platform_joints, dtype=float).reshape(M, 6, 3)
    u = np.asarray(st.unit_vectors, dtype=float).reshape(M, 6, 3)
    rho = np.asarray(st.coordinates, dtype=float).reshape(M, 6)
    # platform outline in the platform frame, moved with the pose
    pp = np.asarray(plat.platform_points, dtype=float)
    ring_local = _rectangle(pp) if isinstance(plat.legs, PSSLegs) else _ring(pp)
    R, t = pose.rotation.reshape(M, 3, 3), pose.position.reshape(M, 3)
    outline = np.einsum("mij,kj->mki", R, ring_local) + t[:, None, :]
    allpts = np.concatenate([plat.base_points, P.reshape(-1, 3)])
    size = float(np.max(np.ptp(allpts, axis=0)))
    frame_len = 0.25 * size
    rails = None
    if isinstance(plat.legs, PSSLegs):
        e = np.asarray(plat.legs.axes, dtype=float)
        c0 = np.asarray(plat.base_points, dtype=float)
        half = 0.25 * np.asarray(plat.legs.rod_lengths, dtype=float)
        lo = (np.minimum(rho.min(axis=0), -half) - 0.1 * half)[:, None]
        hi = (np.maximum(rho.max(axis=0), half) + 0.1 * half)[:, None]
        rails = np.stack([c0 + lo * e, c0 + hi * e], axis=1)
        stub = 0.12 * np.asarray(plat.legs.rod_lengths, dtype=float)[None, :, None]
        cyl = np.stack([b - 0.5 * stub * e[None], b + 0.5 * stub * e[None]], axis=2)
        pis = np.stack([b, P], axis=2)
        base_outline = None
        kind = "pss"
    else:
        lc = _cylinder_length(plat)[None, :, None]
        L = np.asarray(st.lengths, dtype=float).reshape(M, 6)[:, :, None]
        cyl_end = b + np.minimum(lc, L) * u
        cyl = np.stack([b, cyl_end], axis=2)
        pis = np.stack([cyl_end, P], axis=2)
        base_outline = _ring(np.asarray(plat.base_points, dtype=float))
        kind = "ups"
    stroke_use = None
    if plat.stroke is not None:
        lo_s, hi_s = plat.stroke[:, 0], plat.stroke[:, 1]
        stroke_use = np.abs(2.0 * (rho - lo_s) / (hi_s - lo_s) - 1.0)
    return Scene(
        kind=kind,
        base_outline=base_outline,
        rails=rails,
        platform_outline=outline,
        base_joints=b,
        platform_joints=P,
        cylinder=cyl,
        piston=pis,
        frame_origin=t.copy(),
        frame_axes=frame_len * R,
        frame_length=frame_len,
        coordinates=rho,
        stroke_use=stroke_use,
        size=size,
    )


def _rectangle(points: NDArray) -> NDArray:
    """The plate of a 3-2-1 platform: the rectangle centred on the centre of mass that
    reaches the farthest joint along each platform axis x, y, in the plane z = 0 of the
    platform frame (liu2012: 0.76 × 0.70 m, [L12] Sect. 4), closed (5, 3)."""
    hx, hy = np.abs(points[:, 0]).max(), np.abs(points[:, 1]).max()
    return np.array(
        [[-hx, -hy, 0.0], [hx, -hy, 0.0], [hx, hy, 0.0], [-hx, hy, 0.0], [-hx, -hy, 0.0]]
    )


__all__ = ["Scene", "platform_scene"]
