"""Batched kernels over a leading axis of poses: IK with K^L, the papers' Φ, threaded eigvals.

IK and Φ take a platform (or a model) and a batched :class:`~hexadyn.Pose`; with numba they
run compiled loops over the poses (one core: 10⁷ IK and ~10⁶ Φ per second, far above what
a scan needs), without it (or with ``backend="numpy"``) the numpy functions of
:mod:`hexadyn.kinematics.ik` and :mod:`hexadyn.analysis.stability`. :func:`eigvals_stack` splits an
eigenvalue stack over the cores (the part of a stability scan that costs).
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from numpy.typing import NDArray

from hexadyn.dynamics.compiled import (
    BackendError,
    _kernels,
    _params_vector,
    numba_available,
    supports,
)
from hexadyn.errors import KinematicsError, SingularityError
from hexadyn.pose import Pose


def _use_numba(backend: str) -> bool:
    if backend not in ("auto", "numba", "numpy"):
        raise BackendError(f"backend must be 'auto', 'numba' or 'numpy', got {backend!r}")
    if backend == "numpy":
        return False
    ok = numba_available()
    if backend == "numba" and not ok:
        raise BackendError("backend='numba' needs numba: pip install 'hexadyn[fast]'")
    return ok


def _batch_pose(poses: Pose) -> tuple[NDArray, NDArray]:
    if not isinstance(poses, Pose):
        raise KinematicsError(f"expected a hexadyn.Pose, got {type(poses).__name__}")
    T = np.ascontiguousarray(np.atleast_2d(poses.position), dtype=float)
    R = np.ascontiguousarray(poses.rotation.reshape(-1, 3, 3), dtype=float)
    return T, R


def inverse_kinematics_batch(
    platform, poses: Pose, *, backend: str = "auto"
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Leg lengths L (N, 6), m, and K^L (N, 6, 6) of N poses of a UPS platform.

    The same numbers as ``platform.inverse_kinematics(poses).lengths`` and
    ``platform.jacobian(poses)`` ([Y08] eqs. 4–7, 11); no stroke checks.
    """
    from hexadyn.legs import UPSLegs

    if not isinstance(platform.legs, UPSLegs):
        raise KinematicsError("inverse_kinematics_batch covers extensible (UPS) legs")
    T, R = _batch_pose(poses)
    if not _use_numba(backend):
        st = platform.inverse_kinematics(Pose(T, R))
        from hexadyn.kinematics import ik as kin

        return st.lengths, kin.jacobian_rows(st)
    b = np.ascontiguousarray(platform.base_points, dtype=float)
    p = np.ascontiguousarray(platform.platform_points, dtype=float)
    n = T.shape[0]
    L = np.empty((n, 6))
    KL = np.empty((n, 6, 6))
    _kernels().inverse_kinematics_batch(T, R, b, p, L, KL)
    if not np.all(L > 0):
        k = int(np.argwhere(~(L > 0))[0, 0])
        raise KinematicsError(f"pose {k} of the batch: a leg has zero length")
    return L, KL


def phi_batch(model, poses: Pose, *, backend: str = "auto") -> NDArray[np.float64]:
    """The papers' state matrix Φ (N, 12, 12) at rest at N poses ([Y12] eq. 52, spec §5).

    Equals :func:`hexadyn.analysis.stability.phi_matrices` (the numpy twin, also the fallback).
    """
    T, R = _batch_pose(poses)
    if not (_use_numba(backend) and supports(model)):
        from hexadyn.analysis.stability import phi_matrices

        return np.asarray(phi_matrices(model, Pose(T, R)))
    n = T.shape[0]
    PHI = np.empty((n, 12, 12))
    status = np.empty(n, dtype=np.int64)
    b = np.ascontiguousarray(model.platform.base_points, dtype=float)
    p = np.ascontiguousarray(model.platform.platform_points, dtype=float)
    k = _kernels()
    k.phi_batch(T, R, b, p, _params_vector(model), PHI, status)
    bad = np.flatnonzero(status)
    if bad.size:
        j = int(bad[0])
        if status[j] == k.ZERO_LEG:
            raise KinematicsError(f"pose {j} of the batch: a leg has zero length")
        raise SingularityError(f"pose {j} of the batch: Ĩ is not positive definite")
    return PHI


def compiled_phi(model, poses: Pose) -> NDArray[np.float64] | None:
    """Φ (N, 12, 12) by the compiled kernel where numba and kernels for ``model`` exist,
    else None (the caller keeps its numpy path). Used by :func:`hexadyn.stability_scan`."""
    if not (numba_available() and supports(model)):
        return None
    return phi_batch(model, poses, backend="numba")


def eigvals_stack(A: NDArray, *, threads: int | None = None) -> NDArray[np.complex128]:
    """``numpy.linalg.eigvals`` of a stack (N, n, n), the stack split over threads (LAPACK
    runs without the GIL, so both cores work); the same values as one call."""
    n = A.shape[0]
    threads = threads or os.cpu_count() or 1
    if threads < 2 or n < 256:
        return np.linalg.eigvals(A)
    parts = np.array_split(A, threads)
    with ThreadPoolExecutor(threads) as ex:
        return np.concatenate(list(ex.map(np.linalg.eigvals, parts)))
