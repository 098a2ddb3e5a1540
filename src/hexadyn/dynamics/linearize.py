"""The papers' state matrix Φ and the full linearisation (spec yildiz-model.md §5).

* :func:`state_matrix` — Φ = [[A, B], [C, D]] of [Y08] eq. (47) / [Y12] eq. (52) over
  [ω, ṫ, i] at rest with the pose frozen (analytic; G = 0 at rest)::

      A = −Ĩ⁻¹ (R_L K^LᵀK^L + R_θ Σ K^θ_iᵀK^θ_i),   B = Kt Ĩ⁻¹ K^Lᵀ,
      C = −(Kt/La) K^L,                              D = −(Ra/La) E₆,

  input matrix [0; E₆/La] (the papers print La for 1/La, errata 2).
* :func:`linearize` — the 18-state linearisation over [δt, δφ, ω, ṫ, i] at any operating
  point, R = exp([δφ]×) R₀ (δφ a base-frame rotation vector), exact to round-off by the
  **complex step** f'(x) = Im f(x + i h) / h, h = 1e-30: the whole model is written with
  complex-analytic operations (no abs, no conjugation), so no truncation error arises.
* :func:`jacobian` — ∂rhs/∂x (19 × 19) of the 19-state rhs, the same way.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.dynamics import leg_motion as bg
from hexadyn.dynamics.model import (
    CURRENT,
    N_INPUT,
    N_STATE,
    POS,
    QUAT,
    TWIST,
    BondGraphModel,
    _vector,
)
from hexadyn.dynamics.motors import current_rate

#: complex-step size
H_CS = 1e-30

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


def state_matrix(model: BondGraphModel, pose) -> NDArray[np.float64]:
    """Φ (12, 12) over [ω, ṫ, i] at rest at ``pose`` ([Y12] eq. 52; spec §5), analytic.

    Examples
    --------
    >>> import hexadyn as hd
    >>> m = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> lam = np.sort(np.linalg.eigvals(m.state_matrix(hd.Pose.identity([0, 0, 0.45]))).real)
    >>> np.round(lam[-6:], 2)
    array([-30.62, -27.4 , -27.4 , -11.14,  -2.28,  -2.28])
    """
    kin = model.leg_kinematics(pose)
    p = model.params
    M = model._mass(kin)
    KL = kin.KL
    Fr = p.R_L * KL.T @ KL
    if p.R_theta != 0.0:
        Fr = Fr + p.R_theta * np.einsum("kai,kaj->ij", kin.Ktheta, kin.Ktheta)
    Phi = np.zeros((12, 12))
    sol = np.linalg.solve(M, np.concatenate([Fr, KL.T], axis=1))
    Phi[:6, :6] = -sol[:, :6]
    Phi[:6, 6:] = p.Kt * sol[:, 6:]
    Phi[6:, :6] = -(p.Kt / p.La) * KL
    Phi[6:, 6:] = -(p.Ra / p.La) * np.eye(6)
    return Phi


def input_matrix(model: BondGraphModel, pose=None) -> NDArray[np.float64]:
    """Voltage input matrix (12, 6) = [0₆; E₆/La] of Φ (independent of the pose)."""
    B = np.zeros((12, 6))
    B[6:, :] = np.eye(6) / model.params.La
    return B


def _exp_so3(phi: NDArray) -> NDArray:
    """exp([φ]×) (..., 3, 3), complex-analytic Rodrigues (series near 0)."""
    th2 = bg.dot(phi, phi)
    small = np.abs(th2) < 1e-6
    th2s = np.where(small, 1.0, th2)
    th = np.sqrt(th2s)
    a = np.where(small, 1 - th2 / 6 + th2**2 / 120, np.sin(th) / th)
    b = np.where(small, 0.5 - th2 / 24 + th2**2 / 720, (1 - np.cos(th)) / th2s)
    K = bg.skew(phi)
    return np.eye(3) + a[..., None, None] * K + b[..., None, None] * (K @ K)


def _dexp_inv(phi: NDArray, omega: NDArray) -> NDArray:
    """δφ̇ = J_l(δφ)⁻¹ ω (..., 3): the rotation-vector rate for R = exp([δφ]×) R₀, ω in {B}."""
    th2 = bg.dot(phi, phi)
    small = np.abs(th2) < 1e-6
    th2s = np.where(small, 1.0, th2)
    th = np.sqrt(th2s)
    c = np.where(
        small, 1 / 12 + th2 / 720 + th2**2 / 30240, (1 - 0.5 * th / np.tan(0.5 * th)) / th2s
    )
    pxw = bg.cross(phi, omega)
    return omega - 0.5 * pxw + c[..., None] * bg.cross(phi, pxw)


def minimal_rhs(model: BondGraphModel, z: NDArray, u: NDArray, R0: NDArray, t0: NDArray):
    """ż (..., 18) of the minimal-coordinate system z = [δt, δφ, ω, ṫ, i] about (t0, R0)."""
    R = _exp_so3(z[..., 3:6]) @ R0
    v = z[..., 6:12]
    kin = bg.leg_kinematics(model._b, model._p, t0 + z[..., 0:3], R, v)
    p = model.params
    i = z[..., 12:18]
    dz = np.empty(np.broadcast_shapes(z.shape, u.shape[:-1] + (18,)), dtype=kin.KL.dtype)
    dz[..., 0:3] = z[..., 9:12]
    dz[..., 3:6] = _dexp_inv(z[..., 3:6], z[..., 6:9])
    dz[..., 6:12] = model._accel(kin, p.Kt * i)
    dz[..., 12:18] = current_rate(u, i, kin.Ldot, p.La, p.Ra, p.Kt)
    return dz


def linearize(
    model: BondGraphModel, x: ArrayLike, u: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """A (18, 18), B (18, 6) of the minimal-coordinate system at (x, u) (spec §5).

    States [δt (m), δφ (rad, base-frame rotation vector, R = exp([δφ]×) R₀), ω, ṫ, i];
    inputs the six voltages. Exact to round-off (complex step, :data:`H_CS`).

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
    x = model._check_state(x)
    u = _vector("input u (voltages)", u, N_INPUT)
    R0 = bg.rotation_from_quaternion(x[QUAT])
    t0 = x[POS]
    z0 = np.concatenate([np.zeros(6), x[TWIST], x[CURRENT]])
    model._check_singular(bg.leg_kinematics(model._b, model._p, t0, R0).KL)
    # 24 perturbations at once: 18 state directions, then 6 input directions
    Z = np.tile(z0.astype(complex), (24, 1))
    U = np.tile(u.astype(complex), (24, 1))
    Z[np.arange(18), np.arange(18)] += 1j * H_CS
    U[18 + np.arange(6), np.arange(6)] += 1j * H_CS
    D = minimal_rhs(model, Z, U, R0, t0).imag / H_CS  # (24, 18)
    return D[:18].T.copy(), D[18:].T.copy()


def jacobian(model: BondGraphModel, x: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
    """∂rhs/∂x (19, 19) of :meth:`BondGraphModel.rhs` at (x, u), exact (complex step).

    Includes the dependence through q/|q| (the rhs does not renormalise), so it is the
    Jacobian of the 19-state ODE as ``solve_ivp`` integrates it.
    """
    x = model._check_state(x)
    u = _vector("input u (voltages)", u, N_INPUT)
    X = np.tile(x.astype(complex), (N_STATE, 1))
    X[np.arange(N_STATE), np.arange(N_STATE)] += 1j * H_CS
    dx, kin = model._rhs_raw(X, u.astype(complex))
    model._check_singular(kin.KL[0].real)
    return (dx.imag / H_CS).T.copy()
