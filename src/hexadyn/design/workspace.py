"""Translational and orientation workspace of a platform, as volumes (docs/design.md §2).

A pose is in the workspace where every leg reaches its joint, every actuator coordinate lies
in its stroke, every joint angle within the platform's joint-angle limits (if it has them)
and cond(K^L) ≤ ``max_condition``. Each pose is tested by the batched kinematics kernels
(:func:`hexadyn.kinematics.ik.leg_state`, :func:`~hexadyn.kinematics.ik.jacobian_rows`) and
the limit tests of :mod:`hexadyn.kinematics.workspace`.

* :func:`workspace` — positions at a fixed orientation, on a cell-centred grid: volume =
  (cells inside) × (cell volume), m³;
* :func:`orientation_workspace` — orientations at a fixed position in tilt-and-torsion
  angles R = Rz(φ) Ry(θ) Rz(σ − φ) (azimuth φ, tilt θ of the platform normal R e_z from the
  base z axis, torsion σ fixed): the solid angle (sr) of the reachable normals,
  Ω = Σ_cells inside (cos θ_lo − cos θ_hi) Δφ, at most 4π.

Both grids are refined once: a coarse pass finds the region that holds the workspace and the
fine pass covers that region (plus one coarse cell on each side).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.dynamics.model import BondGraphModel
from hexadyn.dynamics.orthogonal.model import OrthogonalModel
from hexadyn.errors import GeometryError, ParameterError
from hexadyn.geometry.platform import Platform
from hexadyn.kinematics import ik as kin
from hexadyn.kinematics import workspace as ws
from hexadyn.legs import UPSLegs
from hexadyn.rotations import matrix_from_angles

#: default bound on cond(K^L) of a workspace pose
MAX_CONDITION = 1e3
#: poses per call of the batched kernels (bounds the memory of a large grid)
CHUNK = 20_000


def platform_arg(plat: Any) -> Platform:
    """The platform of a Platform or a model; GeometryError for anything else."""
    if isinstance(plat, BondGraphModel | OrthogonalModel):
        return plat.platform
    if not isinstance(plat, Platform):
        raise GeometryError(f"expected a hexadyn.Platform or a model, got {type(plat).__name__}")
    return plat


def _check_condition(max_condition: float) -> float:
    c = float(max_condition)
    if not c >= 1.0:  # also NaN
        raise ParameterError(f"max_condition = {max_condition} must be >= 1 (cond K^L >= 1)")
    return c


def _check_resolution(name: str, n: int, low: int = 4, high: int = 1000) -> int:
    if int(n) != n or not low <= n <= high:
        raise ParameterError(f"{name} = {n} must be an integer in [{low}, {high}]")
    return int(n)


def evaluate_poses(
    plat: Platform, T: NDArray[np.float64], R: NDArray[np.float64]
) -> tuple[NDArray[np.bool_], NDArray[np.float64], NDArray[np.float64]]:
    """(within strokes, reach and joint limits (N,), cond K^L (N,), K^L (N, 6, 6)) of poses
    T (N, 3), R (N, 3, 3) or R (3, 3) for all; cond is evaluated only where the other limits
    hold (∞ elsewhere), K^L has NaN rows where a leg cannot reach."""
    n = T.shape[0]
    R = np.broadcast_to(R, (n, 3, 3)) if R.ndim == 2 else R
    inside = np.empty(n, dtype=bool)
    cond = np.empty(n)
    K = np.empty((n, 6, 6))
    for lo in range(0, n, CHUNK):
        sl = slice(lo, min(n, lo + CHUNK))
        Rc = np.ascontiguousarray(R[sl])
        st = kin.leg_state(plat.legs, plat.base_points, plat.platform_points, T[sl], Rc)
        angles = None
        if plat.joint_limits is not None:
            angles = ws.joint_angles(st.unit_vectors, Rc, plat.base_axes, plat.platform_axes)
        ok = ws.within_limits(st.coordinates, st.reachable, plat.stroke, angles, plat.joint_limits)
        Kc = kin.jacobian_rows(st)
        c = np.full(ok.shape, np.inf)
        if ok.any():  # the SVD is most of the cost: only where the other limits hold
            c[ok] = ws.singularity_measures(Kc[ok])[0]
        inside[sl], cond[sl], K[sl] = ok, c, Kc
    return inside, cond, K


def default_bounds(plat: Platform, rotation: NDArray[np.float64]) -> NDArray[np.float64]:
    """A box (3, 2), m, that holds every position reachable at ``rotation`` within the
    strokes: each leg confines the platform origin to a box about its base joint (UPS: the
    sphere of the longest leg; PSS: the slider's segment widened by the rod length); their
    intersection. GeometryError if the platform has no strokes."""
    if plat.stroke is None:
        raise GeometryError(
            f"platform {plat.name!r} has no stroke limits: give the box to search, "
            "bounds=[[xmin, xmax], [ymin, ymax], [zmin, zmax]] m (--bounds on the command line)"
        )
    q = plat.platform_points @ rotation.T
    if isinstance(plat.legs, UPSLegs):
        r = plat.stroke[:, 1][:, None]
        lo, hi = plat.base_points - q - r, plat.base_points - q + r
    else:
        e, c = plat.legs.axes, plat.legs.rod_lengths[:, None]
        a = plat.base_points + plat.stroke[:, :1] * e - q
        b = plat.base_points + plat.stroke[:, 1:] * e - q
        lo, hi = np.minimum(a, b) - c, np.maximum(a, b) + c
    box = np.stack([lo.max(axis=0), hi.min(axis=0)], axis=1)
    if np.any(box[:, 1] <= box[:, 0]):
        raise GeometryError("the strokes admit no position at this orientation")
    return box


def _check_bounds(bounds: ArrayLike) -> NDArray[np.float64]:
    b = np.asarray(bounds, dtype=float)
    if b.shape != (3, 2) or not np.all(np.isfinite(b)):
        raise ParameterError(
            f"bounds must be [[xmin, xmax], [ymin, ymax], [zmin, zmax]] m, got {b.shape}"
        )
    for k, (lo, hi) in enumerate(b):
        if not hi > lo:
            raise ParameterError(f"bounds of {'xyz'[k]}: max {hi} m <= min {lo} m")
    return b


def _centres(lo: float, hi: float, n: int) -> NDArray[np.float64]:
    h = (hi - lo) / n
    return lo + h * (np.arange(n) + 0.5)


@dataclass(frozen=True, eq=False)
class WorkspaceResult:
    """Translational workspace at a fixed orientation.

    Attributes
    ----------
    volume : float, m³
    rotation : (3, 3) the fixed orientation (platform → base)
    axes : tuple of three (n,) arrays, the cell centres along x, y, z, m
    inside : (nx, ny, nz) bool, the cells in the workspace (those connected to the home
        position's cell, else the largest connected set)
    condition : (nx, ny, nz) cond K^L at the cell centres (∞ where a leg cannot reach)
    cell_volume : float, m³
    max_condition : float
    """

    volume: float
    rotation: NDArray[np.float64]
    axes: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]
    inside: NDArray[np.bool_]
    condition: NDArray[np.float64]
    cell_volume: float
    max_condition: float

    @property
    def bounds(self) -> NDArray[np.float64]:
        """The box (3, 2) the fine grid covers, m."""
        return np.array(
            [[a[0] - 0.5 * (a[1] - a[0]), a[-1] + 0.5 * (a[1] - a[0])] for a in self.axes]
        )

    def to_pandas(self):
        """One row per cell: ``x_m``, ``y_m``, ``z_m``, ``inside``, ``condition``."""
        import pandas as pd

        X, Y, Z = np.meshgrid(*self.axes, indexing="ij")
        return pd.DataFrame(
            {
                "x_m": X.ravel(),
                "y_m": Y.ravel(),
                "z_m": Z.ravel(),
                "inside": self.inside.ravel(),
                "condition": self.condition.ravel(),
            }
        )

    def plot(self, *, fig=None):
        """Projections of the workspace on the x–y, x–z and y–z planes (mm), shaded by the
        fraction of cells inside along the projected axis."""
        import matplotlib.pyplot as plt

        fig = fig or plt.figure(figsize=(12, 4), layout="constrained")
        axs = fig.subplots(1, 3)
        mm = [1e3 * a for a in self.axes]
        names = ("x", "y", "z")
        im = None
        for ax, (i, j) in zip(axs, ((0, 1), (0, 2), (1, 2)), strict=True):
            other = 3 - i - j
            frac = self.inside.mean(axis=other)
            frac = np.where(frac > 0, frac, np.nan)
            ext = [mm[i][0], mm[i][-1], mm[j][0], mm[j][-1]]
            im = ax.imshow(
                frac.T, origin="lower", extent=ext, vmin=0, vmax=1, aspect="equal", cmap="viridis"
            )
            ax.set_xlabel(f"{names[i]} (mm)")
            ax.set_ylabel(f"{names[j]} (mm)")
            ax.set_title(f"{names[i]}–{names[j]} projection")
        fig.colorbar(
            im, ax=axs, label="fraction of the cells inside along the projected axis", shrink=0.8
        )
        fig.suptitle(
            f"translational workspace: {self.volume * 1e6:.4g} cm³ "
            f"(cond K^L ≤ {self.max_condition:g})"
        )
        return fig


def connected_to(inside: NDArray[np.bool_], seed: tuple[int, ...] | None) -> NDArray[np.bool_]:
    """The cells of ``inside`` connected (through faces) to the cell ``seed``, or the largest
    connected set where ``seed`` is None or outside: the workspace the platform can move in
    (a UPS platform also "reaches" the mirror image of its workspace below the base)."""
    import scipy.ndimage

    labels, count = scipy.ndimage.label(inside)
    if count <= 1:
        return inside
    if seed is not None and labels[seed]:
        return labels == labels[seed]
    sizes = np.bincount(labels.ravel())[1:]
    return labels == 1 + int(np.argmax(sizes))


def _grid_volume(plat, R, box, n, max_condition):
    axes = tuple(_centres(lo, hi, n) for lo, hi in box)
    mesh = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    ok, cond, _ = evaluate_poses(plat, np.ascontiguousarray(mesh), R)
    inside = (ok & (cond <= max_condition)).reshape(n, n, n)
    seed = None
    if plat.home is not None:
        h = (box[:, 1] - box[:, 0]) / n
        k = np.floor((plat.home.position - box[:, 0]) / h).astype(int)
        if np.all((k >= 0) & (k < n)):
            seed = tuple(int(v) for v in k)
    return axes, connected_to(inside, seed), cond.reshape(n, n, n)


def workspace(
    plat: Any,
    orientation: ArrayLike = (0.0, 0.0, 0.0),
    *,
    convention: str = "xyz",
    bounds: ArrayLike | None = None,
    resolution: int = 41,
    max_condition: float = MAX_CONDITION,
) -> WorkspaceResult:
    """The translational workspace at a fixed orientation and its volume, m³.

    Parameters
    ----------
    plat : Platform or a model (its platform)
    orientation : (3,) angles, rad, in ``convention`` (default "xyz": R = Rx Ry Rz)
    bounds : (3, 2), m, optional
        The box to search; default :func:`default_bounds` (needs strokes).
    resolution : int
        Cells per axis of the fine grid (and of the coarse pass), 4 … 1000.
    max_condition : float
        Bound on cond(K^L) (default :data:`MAX_CONDITION`).

    Returns
    -------
    WorkspaceResult
    """
    plat = platform_arg(plat)
    R = matrix_from_angles(np.asarray(orientation, dtype=float), convention)
    n = _check_resolution("resolution", resolution)
    cmax = _check_condition(max_condition)
    box = default_bounds(plat, R) if bounds is None else _check_bounds(bounds)
    axes, inside, cond = _grid_volume(plat, R, box, n, cmax)
    if inside.any():  # refine to the cells found, one coarse cell wider on each side
        h = (box[:, 1] - box[:, 0]) / n
        idx = np.argwhere(inside)
        lo = np.maximum(box[:, 0], box[:, 0] + (idx.min(axis=0) - 1) * h)
        hi = np.minimum(box[:, 1], box[:, 0] + (idx.max(axis=0) + 2) * h)
        box = np.stack([lo, hi], axis=1)
        axes, inside, cond = _grid_volume(plat, R, box, n, cmax)
    cell = float(np.prod((box[:, 1] - box[:, 0]) / n))
    return WorkspaceResult(float(inside.sum()) * cell, R, axes, inside, cond, cell, cmax)


def tilt_torsion_matrix(azimuth: ArrayLike, tilt: ArrayLike, torsion: float = 0.0) -> NDArray:
    """R = Rz(φ) Ry(θ) Rz(σ − φ) (..., 3, 3) of azimuth φ, tilt θ (rad, arrays of one shape)
    and torsion σ (rad): the platform normal R e_z = (cos φ sin θ, sin φ sin θ, cos θ)."""
    phi = np.asarray(azimuth, dtype=float)
    th = np.broadcast_to(np.asarray(tilt, dtype=float), phi.shape)
    zero = np.zeros_like(phi)
    Rz1 = matrix_from_angles(np.stack([zero, zero, phi], axis=-1).reshape(-1, 3))
    Ry = matrix_from_angles(np.stack([zero, th, zero], axis=-1).reshape(-1, 3))
    Rz2 = matrix_from_angles(np.stack([zero, zero, torsion - phi], axis=-1).reshape(-1, 3))
    return (Rz1 @ Ry @ Rz2).reshape(phi.shape + (3, 3))


@dataclass(frozen=True, eq=False)
class OrientationWorkspaceResult:
    """Orientation workspace at a fixed position (tilt-and-torsion angles, fixed torsion).

    Attributes
    ----------
    solid_angle : float, sr, the reachable directions of the platform normal (≤ 4π)
    position : (3,) m
    torsion : float, rad
    tilt, azimuth : (n_tilt,), (n_azimuth,) cell centres, rad
    tilt_edges : (n_tilt + 1,) rad
    inside : (n_tilt, n_azimuth) bool
    condition : (n_tilt, n_azimuth) cond K^L
    max_condition : float
    """

    solid_angle: float
    position: NDArray[np.float64]
    torsion: float
    tilt: NDArray[np.float64]
    azimuth: NDArray[np.float64]
    tilt_edges: NDArray[np.float64]
    inside: NDArray[np.bool_]
    condition: NDArray[np.float64]
    max_condition: float

    @property
    def volume(self) -> float:
        """The solid angle, sr (the orientation workspace's measure)."""
        return self.solid_angle

    @property
    def max_tilt(self) -> float:
        """The largest tilt (rad, cell centre) reached in any direction."""
        rows = np.flatnonzero(self.inside.any(axis=1))
        return float(self.tilt[rows[-1]]) if rows.size else 0.0

    def to_pandas(self):
        """One row per cell: ``tilt_rad``, ``azimuth_rad``, ``inside``, ``condition``."""
        import pandas as pd

        T, A = np.meshgrid(self.tilt, self.azimuth, indexing="ij")
        return pd.DataFrame(
            {
                "tilt_rad": T.ravel(),
                "azimuth_rad": A.ravel(),
                "inside": self.inside.ravel(),
                "condition": self.condition.ravel(),
            }
        )

    def plot(self, *, fig=None):
        """Polar map of the reachable platform-normal directions: angle = azimuth, radius =
        tilt (deg), colour = cond K^L inside the workspace."""
        import matplotlib.pyplot as plt
        from matplotlib.colors import LogNorm

        fig = fig or plt.figure(figsize=(6, 5.4), layout="constrained")
        ax = fig.add_subplot(projection="polar")
        h = self.azimuth[1] - self.azimuth[0]
        az_edges = np.concatenate([self.azimuth - 0.5 * h, [self.azimuth[-1] + 0.5 * h]])
        c = np.where(self.inside, self.condition, np.nan)
        finite = c[np.isfinite(c)]
        norm = (
            LogNorm(vmin=max(1.0, finite.min()), vmax=max(finite.max(), 1.01))
            if finite.size
            else None
        )
        m = ax.pcolormesh(
            az_edges, np.rad2deg(self.tilt_edges), c, cmap="viridis", norm=norm, shading="flat"
        )
        top = np.rad2deg(max(self.max_tilt * 1.15, self.tilt_edges[1]))
        ax.set_ylim(0, top)
        ax.set_title(
            f"orientation workspace at {np.round(self.position * 1e3, 1).tolist()} mm, torsion "
            f"{np.rad2deg(self.torsion):.3g}°\n{self.solid_angle:.4g} sr of platform-normal "
            "directions (radius: tilt, deg)",
            fontsize=9,
        )
        fig.colorbar(m, ax=ax, label="cond K^L", shrink=0.8)
        return fig


def _tilt_grid(plat, t, torsion, tilt_lo, tilt_hi, n_tilt, n_az, cmax):
    edges = np.linspace(tilt_lo, tilt_hi, n_tilt + 1)
    tilt = 0.5 * (edges[1:] + edges[:-1])
    az = _centres(-np.pi, np.pi, n_az)
    A, T = np.meshgrid(az, tilt)
    R = np.ascontiguousarray(tilt_torsion_matrix(A.ravel(), T.ravel(), torsion))
    pos = np.ascontiguousarray(np.broadcast_to(t, (R.shape[0], 3)))
    ok, cond, _ = evaluate_poses(plat, pos, R)
    inside = (ok & (cond <= cmax)).reshape(n_tilt, n_az)
    weights = (np.cos(edges[:-1]) - np.cos(edges[1:])) * (2 * np.pi / n_az)
    return edges, tilt, az, inside, cond.reshape(n_tilt, n_az), float(weights @ inside.sum(axis=1))


def orientation_workspace(
    plat: Any,
    position: ArrayLike | None = None,
    *,
    torsion: float = 0.0,
    resolution: tuple[int, int] = (90, 120),
    max_condition: float = MAX_CONDITION,
) -> OrientationWorkspaceResult:
    """The orientation workspace at a fixed position, as a solid angle (sr).

    Parameters
    ----------
    plat : Platform or a model (its platform)
    position : (3,), m; default the home position
    torsion : float, rad, the fixed torsion σ of the tilt-and-torsion angles
    resolution : (n_tilt, n_azimuth) cells of the fine grid (tilt over the reached range,
        azimuth over [−π, π))
    max_condition : float, bound on cond(K^L)

    Returns
    -------
    OrientationWorkspaceResult
    """
    plat = platform_arg(plat)
    if position is None:
        if plat.home is None:
            raise GeometryError(f"platform {plat.name!r} has no home pose: give position (m)")
        position = plat.home.position
    t = np.asarray(position, dtype=float)
    if t.shape != (3,) or not np.all(np.isfinite(t)):
        raise ParameterError(f"position must be three finite numbers (m), got {t.tolist()}")
    if not np.isfinite(torsion):
        raise ParameterError(f"torsion = {torsion} rad is not finite")
    n_tilt, n_az = (
        _check_resolution(nm, v) for nm, v in zip(("n_tilt", "n_azimuth"), resolution, strict=True)
    )
    cmax = _check_condition(max_condition)
    coarse = _tilt_grid(plat, t, torsion, 0.0, np.pi, 90, 36, cmax)
    rows = np.flatnonzero(coarse[3].any(axis=1))
    hi = np.pi if not rows.size else min(np.pi, coarse[0][rows[-1] + 2])
    edges, tilt, az, inside, cond, omega = _tilt_grid(plat, t, torsion, 0.0, hi, n_tilt, n_az, cmax)
    return OrientationWorkspaceResult(omega, t, float(torsion), tilt, az, edges, inside, cond, cmax)
