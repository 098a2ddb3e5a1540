"""Dexterity and singularity-distance maps over a grid of positions (docs/design.md §5).

At each position (fixed orientation) of a plane through the workspace: the condition number
cond K^L = σ_max/σ_min of the actuator Jacobian (1 is isotropic; the simulation's
singularity event watches it) and the Hadamard ratio |det K^L| / Π_i |K^L_i| that the model's
singularity test compares with its threshold (1 for orthogonal rows, 0 at a singularity;
:func:`hexadyn.design.kernels.hadamard_batch`). Poses outside the strokes, reach or joint
limits are masked (``inside`` False).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.design.kernels import hadamard_batch
from hexadyn.design.workspace import _check_resolution, default_bounds, evaluate_poses, platform_arg
from hexadyn.dynamics.model_kernels import SINGULAR_HADAMARD
from hexadyn.errors import GeometryError, ParameterError
from hexadyn.rotations import matrix_from_angles

_PLANES = {"xy": (0, 1, 2), "xz": (0, 2, 1), "yz": (1, 2, 0)}


@dataclass(frozen=True, eq=False)
class DexterityMap:
    """cond K^L and the Hadamard ratio on a plane of positions.

    Attributes
    ----------
    plane : "xy", "xz" or "yz"
    u, v : (nu,), (nv,) positions along the plane's two axes, m
    offset : float, the third coordinate, m
    rotation : (3, 3)
    inside : (nu, nv) bool, within strokes, reach and joint limits
    condition : (nu, nv) cond K^L (∞ outside)
    hadamard : (nu, nv) |det K^L| / Π|K^L_i| (0 outside)
    """

    plane: str
    u: NDArray[np.float64]
    v: NDArray[np.float64]
    offset: float
    rotation: NDArray[np.float64]
    inside: NDArray[np.bool_]
    condition: NDArray[np.float64]
    hadamard: NDArray[np.float64]

    @property
    def singularity_margin(self) -> NDArray[np.float64]:
        """log10(ratio / threshold) (nu, nv): decades above the model's singularity test
        (:data:`hexadyn.dynamics.model_kernels.SINGULAR_HADAMARD`), −∞ outside."""
        with np.errstate(divide="ignore"):
            return np.where(self.inside, np.log10(self.hadamard / SINGULAR_HADAMARD), -np.inf)

    def to_pandas(self):
        """One row per grid point: the two plane coordinates (``x_m`` …), ``inside``,
        ``condition``, ``hadamard_ratio``."""
        import pandas as pd

        a, b, _ = _PLANES[self.plane]
        U, V = np.meshgrid(self.u, self.v, indexing="ij")
        return pd.DataFrame(
            {
                f"{'xyz'[a]}_m": U.ravel(),
                f"{'xyz'[b]}_m": V.ravel(),
                "inside": self.inside.ravel(),
                "condition": self.condition.ravel(),
                "hadamard_ratio": self.hadamard.ravel(),
            }
        )

    def plot(self, *, fig=None):
        """Two maps (mm): cond K^L and the Hadamard ratio, inside the
        workspace only."""
        import matplotlib.pyplot as plt

        fig = fig or plt.figure(figsize=(11, 4.4), layout="constrained")
        axs = fig.subplots(1, 2)
        a, b, c = _PLANES[self.plane]
        ext = [1e3 * self.u[0], 1e3 * self.u[-1], 1e3 * self.v[0], 1e3 * self.v[-1]]
        cond = np.where(self.inside, self.condition, np.nan)
        had = np.where(self.inside, self.hadamard, np.nan)
        finite = cond[np.isfinite(cond)]
        lo = finite.min() if finite.size else 1.0
        hi = max(finite.max(), 1.01 * lo) if finite.size else 2.0
        im1 = axs[0].imshow(cond.T, origin="lower", extent=ext, vmin=lo, vmax=hi, cmap="viridis_r")
        fig.colorbar(im1, ax=axs[0], label="cond K^L")
        im2 = axs[1].imshow(had.T, origin="lower", extent=ext, cmap="viridis")
        fig.colorbar(im2, ax=axs[1], label="|det K^L| / Π|K^L_i|")
        for ax, title in zip(
            axs, ("dexterity: condition number", "singularity distance"), strict=True
        ):
            ax.set_xlabel(f"{'xyz'[a]} (mm)")
            ax.set_ylabel(f"{'xyz'[b]} (mm)")
            ax.set_title(f"{title} at {'xyz'[c]} = {1e3 * self.offset:.4g} mm", fontsize=10)
        return fig


def dexterity_map(
    plat: Any,
    *,
    plane: str = "xy",
    offset: float | None = None,
    orientation: ArrayLike = (0.0, 0.0, 0.0),
    convention: str = "xyz",
    bounds: ArrayLike | None = None,
    resolution: int = 61,
) -> DexterityMap:
    """cond K^L and the Hadamard ratio over a plane of positions at a fixed orientation.

    Parameters
    ----------
    plat : Platform or a model
    plane : "xy", "xz" or "yz"
    offset : float, m, the third coordinate; default the home position's
    orientation : (3,) rad, in ``convention``
    bounds : ((u_min, u_max), (v_min, v_max)), m; default the stroke box of
        :func:`~hexadyn.design.workspace.default_bounds`
    resolution : int, points per axis
    """
    plat = platform_arg(plat)
    if plane not in _PLANES:
        raise ParameterError(f"plane {plane!r} must be one of {list(_PLANES)}")
    a, b, c = _PLANES[plane]
    n = _check_resolution("resolution", resolution)
    R = matrix_from_angles(np.asarray(orientation, dtype=float), convention)
    if offset is None:
        if plat.home is None:
            raise GeometryError(f"platform {plat.name!r} has no home pose: give offset (m)")
        offset = float(plat.home.position[c])
    bounds_given = bounds
    if bounds is None:
        box = default_bounds(plat, R)
        bounds = (box[a], box[b])
    bd = np.asarray(bounds, dtype=float)
    if bd.shape != (2, 2) or not np.all(np.isfinite(bd)) or np.any(bd[:, 1] <= bd[:, 0]):
        raise ParameterError(
            f"bounds must be ((u_min, u_max), (v_min, v_max)) m, got {bd.tolist()}"
        )
    grid = _grid(plat, R, bd, n, a, b, c, offset)
    if bounds_given is None and grid[2].any():  # crop to the workspace, one point wider
        box = []
        for axis_values, hit in ((grid[0], grid[2].any(axis=1)), (grid[1], grid[2].any(axis=0))):
            k = np.flatnonzero(hit)
            box.append((axis_values[max(0, k[0] - 1)], axis_values[min(n - 1, k[-1] + 1)]))
        grid = _grid(plat, R, np.array(box), n, a, b, c, offset)
    u, v, inside, cond, had = grid
    return DexterityMap(plane, u, v, float(offset), R, inside, cond, had)


def _grid(plat, R, bd, n, a, b, c, offset):
    u, v = np.linspace(*bd[0], n), np.linspace(*bd[1], n)
    U, V = np.meshgrid(u, v, indexing="ij")
    T = np.empty((n * n, 3))
    T[:, a], T[:, b], T[:, c] = U.ravel(), V.ravel(), offset
    inside, cond, K = evaluate_poses(plat, T, R)
    had = np.zeros(n * n)
    if inside.any():
        h = np.empty(int(inside.sum()))
        hadamard_batch(np.ascontiguousarray(K[inside]), h)
        had[inside] = h
    shape = (n, n)
    return u, v, inside.reshape(shape), cond.reshape(shape), had.reshape(shape)
