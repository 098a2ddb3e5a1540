"""The 18-state minimal-coordinate system z = [δt, δφ, ω, ṫ, i] about an operating point,
R = exp([δφ]×) R₀ (δφ a base-frame rotation vector), written with scipy's rotations and the
model's public 19-state ``rhs``; its central-difference Jacobian checks the chain rule of
:func:`hexadyn.dynamics.linearize.linearize` (tests only; docs/model.md §11.2).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation


def dexp_inv(phi: NDArray, omega: NDArray) -> NDArray:
    """δφ̇ = J_l(δφ)⁻¹ ω (3,): the rotation-vector rate for R = exp([δφ]×) R₀, ω in {B}."""
    th2 = float(phi @ phi)
    if th2 < 1e-6:
        c = 1 / 12 + th2 / 720 + th2**2 / 30240
    else:
        th = np.sqrt(th2)
        c = (1 - 0.5 * th / np.tan(0.5 * th)) / th2
    pxw = np.cross(phi, omega)
    return omega - 0.5 * pxw + c * np.cross(phi, pxw)


def state_of(x0: NDArray, z: NDArray) -> NDArray:
    """The 19-state x of minimal coordinates z about x0 (its quaternion scalar first)."""
    q0 = x0[3:7] / np.linalg.norm(x0[3:7])
    R0 = Rotation.from_quat(np.r_[q0[1:], q0[0]])
    R = Rotation.from_rotvec(z[3:6]) * R0
    qs = R.as_quat()
    q = np.r_[qs[3], qs[:3]]
    if q @ q0 < 0:
        q = -q
    return np.r_[x0[0:3] + z[0:3], q, z[6:18]]


def minimal_rhs(model, x0: NDArray, z: NDArray, u: NDArray) -> NDArray:
    """ż (18,) at minimal coordinates z about the operating point x0."""
    x = state_of(x0, z)
    dx = model.rhs(0.0, x, u)
    return np.r_[z[9:12], dexp_inv(z[3:6], z[6:9]), dx[7:19]]


def minimal_jacobian_fd(model, x0: NDArray, u: NDArray, h: float = 1e-6) -> NDArray:
    """∂ż/∂z (18, 18) at z0 = [0, 0, ω₀, ṫ₀, i₀] by central differences of step h."""
    z0 = np.r_[np.zeros(6), x0[7:19]]
    A = np.empty((18, 18))
    for j in range(18):
        e = np.zeros(18)
        e[j] = h
        A[:, j] = (minimal_rhs(model, x0, z0 + e, u) - minimal_rhs(model, x0, z0 - e, u)) / (2 * h)
    return A
