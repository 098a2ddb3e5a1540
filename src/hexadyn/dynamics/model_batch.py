"""The batched methods of :class:`hexadyn.BondGraphModel` (the loops of
:mod:`hexadyn.dynamics.model_batch_kernels` over a leading axis) and their errors: the
first bad row raises, its index in the message."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hexadyn.dynamics.model_batch_kernels as KB
from hexadyn.dynamics.state import N_INPUT, N_STATE
from hexadyn.errors import HexadynError, StateError


def state_arrays(X: ArrayLike, U: ArrayLike) -> tuple[NDArray, NDArray]:
    """States X (N, 19) and inputs U (N, 6) (broadcast from (6,)), C-contiguous float64."""
    X = np.ascontiguousarray(X, dtype=float)
    if X.ndim != 2 or X.shape[1] != N_STATE:
        raise StateError(f"X must have shape (N, {N_STATE}), got {X.shape}")
    U = np.ascontiguousarray(np.broadcast_to(np.asarray(U, dtype=float), (X.shape[0], N_INPUT)))
    return X, U


def _raise_row(model, status: NDArray, info: NDArray, a, b, names, pose, what: str) -> None:
    bad = np.flatnonzero(status)
    if not bad.size:
        return
    k = int(bad[0])
    model._ws[0] = info[k]
    try:
        model._fail(int(status[k]), a[k], b[k], names(k), pose(k))
    except HexadynError as exc:
        raise type(exc)(f"{what} {k} of the batch: {exc}") from exc


def rhs(model, X: ArrayLike, U: ArrayLike, mode: str) -> NDArray[np.float64]:
    """dx/dt (N, 19) (:meth:`hexadyn.BondGraphModel.rhs_batch`)."""
    X, U = state_arrays(X, U)
    DX = np.empty_like(X)
    status = np.zeros(X.shape[0], dtype=np.int64)
    info = np.empty(X.shape[0])
    b, p, prm = model.kernel_args
    KB.rhs_batch(X, U, b, p, prm, int(mode == "force"), DX, status, info)
    _raise_row(model, status, info, X, U, lambda k: (f"X[{k}]", f"U[{k}]"), lambda k: X[k], "row")
    return DX


def energy_power(model, X: ArrayLike, U: ArrayLike, mode: str) -> tuple[NDArray, NDArray]:
    """(E (N, 3), P (N, 3)) (:meth:`hexadyn.BondGraphModel.energy_power_batch`)."""
    X, U = state_arrays(X, U)
    if not np.all(np.isfinite(X)):
        k = int(np.flatnonzero(~np.all(np.isfinite(X), axis=1))[0])
        raise StateError(f"X[{k}] is not finite")
    E = np.empty((X.shape[0], 3))
    P = np.empty((X.shape[0], 3))
    KB.energy_power_batch(X, U, model.kernel_data, int(mode == "force"), E, P)
    return E, P


def terms(model, pose, twist: ArrayLike | None = None):
    """(Ĩ, Q_free, K^L, L̇) at a single ((6, 6), (6,), (6, 6), (6,)) or batched pose
    ((N, ...)), twist zero by default (then Q_free = Q_grav)."""
    pos, R = model._pose(pose)
    T = np.ascontiguousarray(np.reshape(pos, (-1, 3)), dtype=float)
    Rs = np.ascontiguousarray(np.reshape(R, (-1, 3, 3)), dtype=float)
    n = T.shape[0]
    V = np.zeros((n, 6)) if twist is None else np.ascontiguousarray(np.reshape(twist, (n, 6)))
    M, Q = np.empty((n, 6, 6)), np.empty((n, 6))
    KL, Ld = np.empty((n, 6, 6)), np.empty((n, 6))
    status = np.zeros(n, dtype=np.int64)
    KB.terms_batch(T, Rs, V, model.kernel_data, M, Q, KL, Ld, status)
    if n == 1 and np.ndim(pos) == 1:
        if status[0]:
            model._fail(int(status[0]), V[0], V[0], ("twist", "twist"), (T[0], Rs[0]))
        return M[0], Q[0], KL[0], Ld[0]
    names = lambda k: ("twist", "twist")  # noqa: E731
    _raise_row(model, status, np.zeros(n), V, V, names, lambda k: (T[k], Rs[k]), "pose")
    return M, Q, KL, Ld
