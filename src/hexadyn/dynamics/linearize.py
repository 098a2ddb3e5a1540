"""The papers' state matrix Φ and the full linearisation (docs/model.md §11).

* :func:`state_matrix` / :func:`state_matrices` — Φ = [[A, B], [C, D]] of [Y08] eq. (47) /
  [Y12] eq. (52) over [ω, ṫ, i] at rest with the pose frozen (G = 0 at rest)::

      A = −Ĩ⁻¹ (R_L K^LᵀK^L + R_θ Σ K^θ_iᵀK^θ_i),   B = Kt Ĩ⁻¹ K^Lᵀ,
      C = −(Kt/La) K^L,                              D = −(Ra/La) E₆,

  input matrix [0; E₆/La] (the papers print La for 1/La, docs/model.md §13 item 7).
  Computed by the kernels of :mod:`hexadyn.dynamics.linearize_kernels` from the model's
  packed kernel data (``model.kernel_data``; Ĩ of either leg model from the model kernel).
* :func:`linearize` — the 18-state linearisation over [δt, δφ, ω, ṫ, i] at any operating
  point, R = exp([δφ]×) R₀ (δφ a base-frame rotation vector), from the model's exact
  19-state Jacobian ``model.jacobian`` by the chain rule
  (:func:`~hexadyn.dynamics.linearize_kernels.minimal_state_matrix`);
  :func:`holding_linearizations` — the same at the holding equilibrium of a batch of poses
  in one kernel call.

This module reads the model only through its public attributes and methods (``platform``,
``params``, ``kernel_data``, ``pose_of``, ``jacobian``), so the model module imports it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.dynamics.linearize_kernels import (
    NOT_PD,
    ZERO_LEG,
    holding_state_matrix_batch,
    minimal_state_matrix,
    state_matrix_batch,
)
from hexadyn.dynamics.state import QUAT
from hexadyn.errors import HexadynError, KinematicsError, SingularityError
from hexadyn.pose import Pose

#: labels of the 18 minimal-coordinate states of :func:`linearize`
MINIMAL_STATE_NAMES: tuple[str, ...] = (
    "dt_x",
    "dt_y",
    "dt_z",
    "dphi_x",
    "dphi_y",
    "dphi_z",
    "omega_x",
    "omega_y",
    "omega_z",
    "v_x",
    "v_y",
    "v_z",
    *(f"i_{k}" for k in range(1, 7)),
)


def _batch_arrays(poses: Pose) -> tuple[NDArray, NDArray]:
    if not isinstance(poses, Pose):
        raise KinematicsError(f"expected a hexadyn.Pose, got {type(poses).__name__}")
    T = np.ascontiguousarray(np.reshape(poses.position, (-1, 3)), dtype=float)
    R = np.ascontiguousarray(np.reshape(poses.rotation, (-1, 3, 3)), dtype=float)
    return T, R


def _raise_status(status: NDArray, offset: int, batch: bool) -> None:
    bad = np.flatnonzero(status)
    if not bad.size:
        return
    j = int(bad[0])
    where = f"pose {offset + j} of the batch: " if batch else ""
    if status[j] == ZERO_LEG:
        raise KinematicsError(f"{where}a leg has zero length")
    if status[j] == NOT_PD:
        raise SingularityError(f"{where}the virtual inertia Ĩ is not positive definite")
    raise KinematicsError(f"{where}Φ is not defined (kernel status {int(status[j])})")


def state_matrices(model, poses: Pose, *, offset: int = 0) -> NDArray[np.float64]:
    """Φ (N, 12, 12) at rest at N poses (a batched :class:`~hexadyn.Pose`), or (12, 12) at
    a single pose, over [ω, ṫ, i] ([Y12] eq. (52); docs/model.md §11.1).

    Units: s⁻¹ on the diagonal blocks, (m/s²)/A and A/(m/s) off the diagonal. ``offset``
    is added to the pose index in error messages (for a chunk of a larger batch).

    Raises
    ------
    KinematicsError
        A leg of zero length.
    SingularityError
        Ĩ is not positive definite.
    """
    T, R = _batch_arrays(poses)
    n = T.shape[0]
    PHI = np.empty((n, 12, 12))
    status = np.zeros(n, dtype=np.int64)
    state_matrix_batch(T, R, np.ascontiguousarray(model.kernel_data), PHI, status)
    _raise_status(status, offset, poses.is_batch)
    return PHI if poses.is_batch else PHI[0]


def state_matrix(model, pose: Pose) -> NDArray[np.float64]:
    """Φ (12, 12) over [ω, ṫ, i] at rest at ``pose`` ([Y12] eq. (52); docs/model.md §11.1).

    Examples
    --------
    >>> import hexadyn as hd
    >>> m = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> lam = np.sort(np.linalg.eigvals(m.state_matrix(hd.Pose.identity([0, 0, 0.45]))).real)
    >>> np.round(lam[-6:], 2)
    array([-30.62, -27.4 , -27.4 , -11.14,  -2.28,  -2.28])
    """
    return state_matrices(model, pose)


def input_matrix(model, pose=None) -> NDArray[np.float64]:
    """Voltage input matrix (12, 6) = [0₆; E₆/La] of Φ (independent of the pose), 1/H."""
    B = np.zeros((12, 6))
    B[6:, :] = np.eye(6) / model.params.La
    return B


def linearize(model, x: ArrayLike, u: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """A (18, 18), B (18, 6) of the minimal-coordinate system at (x, u) (docs/model.md §11.2).

    States [δt (m), δφ (rad, base-frame rotation vector, R = exp([δφ]×) R₀), ω, ṫ, i];
    inputs the six voltages. A is the model's 19-state Jacobian ``model.jacobian`` (exact)
    mapped by the chain rule; B = [0; E₆/La].

    Examples
    --------
    >>> import hexadyn as hd
    >>> m = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> home = m.platform.home
    >>> A, B = m.linearize(m.state(home), m.holding_voltages(home))
    >>> lam = np.sort(np.linalg.eigvals(A).real)[::-1]
    >>> np.round(lam[:4], 1)
    array([4.4, 4.4, 2.8, 0.1])
    """
    model.pose_of(x)  # checks the state (19 finite entries, a non-zero quaternion)
    xn = np.array(x, dtype=float)
    xn[QUAT] /= np.sqrt(xn[QUAT] @ xn[QUAT])  # q/|q| (the rhs uses R(q/|q|))
    J = np.ascontiguousarray(model.jacobian(0.0, xn, u), dtype=float)
    A = np.empty((18, 18))
    minimal_state_matrix(J, xn, A)
    B = np.zeros((18, 6))
    B[12:, :] = np.eye(6) / model.params.La
    return A, B


def holding_linearizations(
    model, poses: Pose, *, offset: int = 0
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """The full linearisation at the holding equilibrium (rest, holding currents, constant
    holding voltages) of N poses: A (N, 18, 18), B (18, 6), holding currents (N, 6) A; for a
    single pose A (18, 18) and currents (6,). The same as :func:`linearize` at
    ``(model.state(pose), model.holding_voltages(pose))``, in one kernel call.

    ``offset`` is added to the pose index in error messages (for a chunk of a larger batch).

    Raises
    ------
    ParameterError
        The model has no motor constants (La, Ra, Kt): there is no voltage-mode equilibrium.
    SingularityError
        No holding currents (K^L singular) or a singular state, with the model's message.
    """
    model.params.require_motor("the holding linearisation (voltage mode)")
    T, R = _batch_arrays(poses)
    Q = np.ascontiguousarray(np.reshape(poses.quaternion(scalar_first=True), (-1, 4)), dtype=float)
    n = T.shape[0]
    A = np.empty((n, 18, 18))
    I0 = np.empty((n, 6))
    status = np.zeros(n, dtype=np.int64)
    holding_state_matrix_batch(T, R, Q, np.ascontiguousarray(model.kernel_data), A, I0, status)
    bad = np.flatnonzero(status)
    if bad.size:
        j = int(bad[0])
        pose = Pose(T[j], R[j])
        try:  # the model's own checks name the cause
            i0 = model.holding_currents(pose)
            model.linearize(model.state(pose, currents=i0), model.params.Ra * i0)
        except HexadynError as exc:
            if not poses.is_batch:
                raise
            raise type(exc)(f"pose {offset + j} of the batch: {exc}") from exc
        raise SingularityError(
            f"pose {offset + j}: no linearisation at the holding equilibrium (kernel status "
            f"{int(status[j])})"
        )
    B = np.zeros((18, 6))
    B[12:, :] = np.eye(6) / model.params.La
    return (A, B, I0) if poses.is_batch else (A[0], B, I0[0])
