"""Stability over a batch of poses: :func:`stability_scan`, :func:`stability_grid`.

Φ comes from the compiled kernel over a chunk of poses at once
(:func:`hexadyn.dynamics.linearize.state_matrices`; for the papers' legs about 10⁶ poses/s
on one core); the eigenvalues, the part that costs, run in ``numpy.linalg.eigvals`` on the
(chunk, 12, 12) stacks, the chunks spread over one thread per core (LAPACK and the kernels
release the GIL). The full 18-state linearisation (``full=True``) is the model's own
``linearize`` at the holding equilibrium, pose by pose
(:func:`hexadyn.analysis.eigen.full_matrices`).
"""

from __future__ import annotations

import csv
import math
import os
import warnings
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.analysis.eigen import (
    EigenAnalysis,
    as_batch,
    as_pose,
    clean_real,
    eigen_analysis,
    electrical_mask,
    full_matrices,
    params_of,
    phi_matrices,
    platform_of,
    sort_eigenvalues,
    stability_statement,
)
from hexadyn.errors import ParameterError, WorkspaceError
from hexadyn.pose import Pose

__all__ = ["MAX_GRID_POSES", "StabilityScan", "stability_grid", "stability_scan"]

#: the most poses one stability_grid may hold (the product of its axis counts)
MAX_GRID_POSES = 10**7

#: below this many poses a scan runs on the calling thread
_MIN_THREADED = 256

_GRID_AXES = ("x", "y", "z", "gamma", "theta", "upsilon")


@dataclass(frozen=True, eq=False)
class StabilityScan:
    """Eigenvalues over a batch of poses (leading axis N = pose), sorted per pose by descending
    real part.

    ``scan[k]`` is the full :class:`~hexadyn.analysis.eigen.EigenAnalysis` of pose k
    (recomputed with eigenvectors).

    Attributes
    ----------
    model : the dynamic model
    poses : Pose, batched (N)
    phi_eigenvalues : (N, 12) complex ndarray, s⁻¹ ((N, n − 7) for another actuator:
        docs/actuators.md)
    full_eigenvalues : (N, 18) complex ndarray or None (``full=False``; (N, n − 1))
    electrical : (N, 12) bool ndarray, mask of the electrical (actuator) cluster
    in_workspace : (N,) bool ndarray (strokes and joint limits of the platform)
    grid : dict or None
        For grid scans (:func:`stability_grid`): the axis values {"x": (nx,), ..., "upsilon":
        (nu,)} (m, rad) in that order, and ``grid_index`` (N,) the flat index of each pose
        into the grid of shape ``grid_shape``.
    angle_convention : str
        Convention of the grid's and the CSV's angles.
    """

    model: Any
    poses: Pose
    phi_eigenvalues: NDArray[np.complex128]
    full_eigenvalues: NDArray[np.complex128] | None
    electrical: NDArray[np.bool_]
    in_workspace: NDArray[np.bool_]
    grid: dict[str, NDArray[np.float64]] | None = None
    grid_index: NDArray[np.int64] | None = None
    angle_convention: str = "xyz"
    _cache: dict = field(default_factory=dict, repr=False)

    def __len__(self) -> int:
        return self.phi_eigenvalues.shape[0]

    def __getitem__(self, k: int) -> EigenAnalysis:
        if not -len(self) <= k < len(self):
            raise IndexError(f"scan index {k} out of range for {len(self)} poses")
        return eigen_analysis(self.model, self.poses[k])

    def __iter__(self) -> Iterator[EigenAnalysis]:
        for k in range(len(self)):
            yield self[k]

    def select(self, index: ArrayLike) -> StabilityScan:
        """The scan restricted to some poses (integer indices or a boolean mask (N,))."""
        idx = np.arange(len(self))[np.asarray(index)]
        return StabilityScan(
            model=self.model,
            poses=self.poses[idx],
            phi_eigenvalues=self.phi_eigenvalues[idx],
            full_eigenvalues=None if self.full_eigenvalues is None else self.full_eigenvalues[idx],
            electrical=self.electrical[idx],
            in_workspace=self.in_workspace[idx],
            grid=self.grid,
            grid_index=None if self.grid_index is None else self.grid_index[idx],
            angle_convention=self.angle_convention,
        )

    @property
    def grid_shape(self) -> tuple[int, ...] | None:
        """Shape (nx, ny, nz, nγ, nϑ, nυ) of the grid, or None."""
        return None if self.grid is None else tuple(len(v) for v in self.grid.values())

    # ---- per-pose quantities (N,)
    @property
    def stable(self) -> NDArray[np.bool_]:
        """(N,) Φ stable (all Re λ < 0)."""
        return np.all(self.phi_eigenvalues.real < 0, axis=-1)

    @property
    def max_real_part(self) -> NDArray[np.float64]:
        """(N,) largest real part of Φ's eigenvalues, s⁻¹."""
        return self.phi_eigenvalues.real.max(axis=-1)

    @property
    def mechanical_eigenvalues(self) -> NDArray[np.complex128]:
        """(N, 6) the mechanical cluster, descending real part."""
        return self.phi_eigenvalues[~self.electrical].reshape(len(self), 6)

    @property
    def electrical_eigenvalues(self) -> NDArray[np.complex128]:
        """(N, 6) the electrical cluster ((N, m − 6): the actuator cluster of another
        actuator), descending real part."""
        return self.phi_eigenvalues[self.electrical].reshape(len(self), -1)

    @property
    def slowest_mechanical(self) -> NDArray[np.float64]:
        """(N,) largest real part of the mechanical cluster (the slowest pole), s⁻¹."""
        return self.mechanical_eigenvalues.real.max(axis=-1)

    @property
    def all_real(self) -> NDArray[np.bool_]:
        """(N,) Φ has 12 real eigenvalues."""
        return np.all(self.phi_eigenvalues.imag == 0, axis=-1)

    def _need_full(self) -> NDArray:
        if self.full_eigenvalues is None:
            raise ParameterError(
                "this scan has no full linearisation; rerun stability_scan(..., full=True)"
            )
        return self.full_eigenvalues

    @property
    def open_loop_stable(self) -> NDArray[np.bool_]:
        """(N,) full linearisation stable (all Re λ < 0)."""
        return np.all(self._need_full().real < 0, axis=-1)

    @property
    def full_max_real_part(self) -> NDArray[np.float64]:
        """(N,) largest real part of the full linearisation, s⁻¹."""
        return self._need_full().real.max(axis=-1)

    def quantity(self, name: str) -> NDArray[np.float64]:
        """A per-pose quantity (N,) by name: "slowest_mechanical", "max_real_part",
        "full_max_real_part", "fastest_mechanical", "electrical_max"."""
        if name == "slowest_mechanical":
            return self.slowest_mechanical
        if name == "max_real_part":
            return self.max_real_part
        if name == "full_max_real_part":
            return self.full_max_real_part
        if name == "fastest_mechanical":
            return self.mechanical_eigenvalues.real.min(axis=-1)
        if name == "electrical_max":
            return self.electrical_eigenvalues.real.max(axis=-1)
        raise ParameterError(
            f"unknown scan quantity {name!r}; expected slowest_mechanical, max_real_part, "
            "full_max_real_part, fastest_mechanical or electrical_max"
        )

    def grid_values(self, name: str) -> np.ma.MaskedArray:
        """A quantity on the grid (masked outside the reachable workspace), shape grid_shape."""
        if self.grid is None or self.grid_index is None:
            raise ParameterError("grid_values needs a grid scan (stability_grid)")
        out = np.ma.masked_all(int(np.prod(self.grid_shape)))
        out[self.grid_index] = self.quantity(name)
        return out.reshape(self.grid_shape)

    def statement(self) -> str:
        """The honest stability statement over the scan."""
        return stability_statement(self)

    def to_csv(self, path: str | Path) -> Path:
        """Write one row per pose: position (m), angles (rad, ``angle_convention``), flags,
        cluster summaries and every eigenvalue's real and imaginary parts (s⁻¹)."""
        path = Path(path)
        ang = self.poses.angles(self.angle_convention)
        c = self.angle_convention
        header = ["index", "x", "y", "z", f"gamma_{c}", f"theta_{c}", f"upsilon_{c}"]
        header += ["in_workspace", "phi_stable", "phi_max_real", "slowest_mechanical"]
        header += ["fastest_mechanical", "electrical_max", "electrical_min"]
        full = self.full_eigenvalues is not None
        if full:
            header += ["open_loop_stable", "full_max_real"]
        m = self.phi_eigenvalues.shape[1]
        header += [f"phi_re_{k + 1}" for k in range(m)] + [f"phi_im_{k + 1}" for k in range(m)]
        if full:
            m = self.full_eigenvalues.shape[1]
            header += [f"full_re_{k + 1}" for k in range(m)]
            header += [f"full_im_{k + 1}" for k in range(m)]
        mech, el = self.mechanical_eigenvalues.real, self.electrical_eigenvalues.real
        with path.open("w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(header)
            for k in range(len(self)):
                row: list[Any] = [k, *self.poses.position[k], *ang[k]]
                row += [int(self.in_workspace[k]), int(self.stable[k]), self.max_real_part[k]]
                row += [mech[k].max(), mech[k].min(), el[k].max(), el[k].min()]
                if full:
                    row += [int(self.open_loop_stable[k]), self.full_max_real_part[k]]
                row += list(self.phi_eigenvalues[k].real) + list(self.phi_eigenvalues[k].imag)
                if full:
                    row += list(self.full_eigenvalues[k].real)
                    row += list(self.full_eigenvalues[k].imag)
                w.writerow([v if isinstance(v, int) else f"{float(v):.12g}" for v in row])
        return path


def _progress(total: int, enabled: bool, desc: str):
    if not enabled:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:  # pragma: no cover - tqdm is a light, listed dependency
        warnings.warn("tqdm is not installed: no progress bar", stacklevel=3)
        return None
    return tqdm(total=total, desc=desc, unit="pose")


def _chunk_bounds(n: int, chunk: int, threads: int) -> list[tuple[int, int]]:
    """[a, b) ranges of at most ``chunk`` poses, a multiple of ``threads`` of them of nearly
    equal size (so that every thread gets the same work)."""
    k = math.ceil(n / chunk)
    if threads > 1:
        k = threads * math.ceil(k / threads)
    k = max(1, min(k, n))
    edges = [round(j * n / k) for j in range(k + 1)]
    return [(a, b) for a, b in zip(edges[:-1], edges[1:], strict=True) if b > a]


def stability_scan(
    model: Any,
    poses: Pose | ArrayLike,
    *,
    full: bool = False,
    progress: bool = False,
    chunk: int = 4096,
) -> StabilityScan:
    """Eigenvalues of Φ (and optionally of the full linearisation) over a batch of poses.

    Φ by the compiled kernel for a chunk of poses at once, ``numpy.linalg.eigvals`` on the
    (chunk, 12, 12) stack, the chunks on one thread per core.

    Parameters
    ----------
    model : hexadyn.BondGraphModel
    poses : Pose (batched or single) or positions (N, 3) in m (R = E)
    full : bool
        Also the full 18×18 linearisation (the model's ``linearize`` pose by pose; far
        slower than Φ alone).
    progress : bool
        A tqdm progress bar (off by default; the CLI turns it on).
    chunk : int
        The most poses per batch (memory ∝ chunk).

    Returns
    -------
    StabilityScan
        One result per pose, ``.to_csv(path)``.

    Examples
    --------
    >>> import hexadyn as hd
    >>> model = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> scan = hd.stability_scan(model, hd.table1_points(), full=True)
    >>> len(scan), bool(scan.stable.all()), bool(scan.open_loop_stable.any())
    (14, True, False)
    """
    pose = as_batch(as_pose(poses))
    n = len(pose)
    if chunk < 1:
        raise ParameterError(f"chunk must be >= 1, got {chunk}")
    params_of(model)
    plat = platform_of(model)
    nx = len(getattr(model, "state_names", ())) or 19  # 19: the papers' state
    phi_ev = np.empty((n, nx - 7), dtype=complex)
    full_ev = np.empty((n, nx - 1), dtype=complex) if full else None

    def work(a: int, b: int) -> None:
        sub = pose[a:b]
        phi_ev[a:b] = np.linalg.eigvals(phi_matrices(model, sub, offset=a))
        if full:
            A, _ = full_matrices(model, sub, offset=a)
            full_ev[a:b] = np.linalg.eigvals(A)

    threads = (os.cpu_count() or 1) if n >= _MIN_THREADED else 1
    bounds = _chunk_bounds(n, chunk, threads)
    bar = _progress(n, progress, "eigenvalues")
    try:
        if threads < 2 or len(bounds) < 2:
            for a, b in bounds:
                work(a, b)
                if bar is not None:
                    bar.update(b - a)
        else:
            with ThreadPoolExecutor(threads) as ex:
                futures = [(ex.submit(work, a, b), b - a) for a, b in bounds]
                try:
                    for fut, size in futures:  # in order: the first failing pose is reported
                        fut.result()
                        if bar is not None:
                            bar.update(size)
                except BaseException:
                    for fut, _ in futures:
                        fut.cancel()
                    raise
    finally:
        if bar is not None:
            bar.close()
    phi_ev, _ = sort_eigenvalues(clean_real(phi_ev))
    if full:
        full_ev, _ = sort_eigenvalues(clean_real(full_ev))
    return StabilityScan(
        model=model,
        poses=pose,
        phi_eigenvalues=phi_ev,
        full_eigenvalues=full_ev,
        electrical=electrical_mask(phi_ev),
        in_workspace=np.asarray(plat.in_workspace(pose), dtype=bool),
    )


def stability_grid(
    model: Any,
    *,
    x: ArrayLike | None = None,
    y: ArrayLike | None = None,
    z: ArrayLike | None = None,
    gamma: ArrayLike | None = None,
    theta: ArrayLike | None = None,
    upsilon: ArrayLike | None = None,
    convention: str = "xyz",
    full: bool = False,
    progress: bool = False,
    chunk: int = 4096,
) -> StabilityScan:
    """A stability scan over a grid of x, y, z (m) and three angles (rad), restricted to the
    reachable workspace (:meth:`Platform.workspace_grid`, :meth:`Platform.in_workspace`).

    An axis left at None takes the home pose's value (angles in ``convention``). The result
    keeps the grid, so :meth:`StabilityScan.grid_values` and the workspace maps of
    :mod:`hexadyn.plotting.stability` can put values back on it.

    Raises
    ------
    ParameterError
        An empty or non-finite axis, or more than ``MAX_GRID_POSES`` (10^7) grid poses.
    WorkspaceError
        No grid pose lies in the workspace.
    """
    plat = platform_of(model)
    home = plat.home if plat.home is not None else Pose.identity([0.0, 0.0, 0.0])
    h_ang = home.angles(convention)
    defaults = dict(zip(_GRID_AXES, [*home.position, *h_ang], strict=True))
    given = dict(zip(_GRID_AXES, (x, y, z, gamma, theta, upsilon), strict=True))
    axes = {
        k: np.atleast_1d(np.asarray(defaults[k] if v is None else v, dtype=float))
        for k, v in given.items()
    }
    for k, v in axes.items():
        if v.ndim != 1 or v.size == 0 or not np.all(np.isfinite(v)):
            raise ParameterError(f"grid axis {k} must be a non-empty 1-D array of finite values")
    n_grid = math.prod(v.size for v in axes.values())
    if n_grid > MAX_GRID_POSES:
        raise ParameterError(
            f"the {'×'.join(str(v.size) for v in axes.values())} grid has {n_grid:.3g} poses, "
            f"more than the limit of {MAX_GRID_POSES:.0e}; use fewer points per axis"
        )
    poses, mask = plat.workspace_grid(*axes.values(), convention=convention)
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        raise WorkspaceError(
            f"no pose of the {'×'.join(str(len(v)) for v in axes.values())} grid lies in the "
            "workspace"
        )
    scan = stability_scan(model, poses[idx], full=full, progress=progress, chunk=chunk)
    return StabilityScan(
        model=model,
        poses=scan.poses,
        phi_eigenvalues=scan.phi_eigenvalues,
        full_eigenvalues=scan.full_eigenvalues,
        electrical=scan.electrical,
        in_workspace=scan.in_workspace,
        grid=axes,
        grid_index=idx,
        angle_convention=convention,
    )
