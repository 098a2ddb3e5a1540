"""Batched numpy formulation of the papers' Φ and of the full linearisation at rest, for the
papers' legs (tests only): the independent check of the kernels of
:mod:`hexadyn.dynamics.linearize_kernels` and of the chain-rule linearisation.

Everything is written from the leg geometry up (no hexadyn kinematics or dynamics code):

* K^L_i = [(q_i × s_i)ᵀ, s_iᵀ], K^θ_i = (1/L_i) [(s_i·q_i) E − q_i s_iᵀ, [s_i]×];
* Ĩ = m_u K^LᵀK^L + I_b Σ_i K^θ_iᵀK^θ_i + blockdiag(R I_P Rᵀ, m_p E₃);
* Φ = [[−Ĩ⁻¹(R_L K^LᵀK^L + R_θ ΣK^θᵀK^θ), Kt Ĩ⁻¹K^Lᵀ], [−(Kt/La) K^L, −(Ra/La) E₆]];
* the full linearisation at the holding equilibrium in its Hessian form: the velocity rows
  along the pose are −Ĩ⁻¹ H_U with H_U the analytic Hessian of
  U = V_grav − Σ_i F_i L_i over ξ = [δφ, δt] (docs/model.md §11.2–11.3).
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray


class LegGeometry(NamedTuple):
    K: NDArray  # (N, 6, 6) K^L
    Kth: NDArray  # (N, 6, 3, 6) K^θ
    s: NDArray  # (N, 6, 3) unit leg vectors
    q: NDArray  # (N, 6, 3) platform joints relative to the COM, base frame
    L: NDArray  # (N, 6) leg lengths
    R: NDArray  # (N, 3, 3)


def paper_params(model) -> SimpleNamespace:
    """The model's parameters with the leg fields (m_u, I_b, m_g, c_g) of its PaperLegs."""
    p = model.params
    d = {k: getattr(p, k) for k in ("m_p", "I_P", "R_L", "R_theta", "La", "Ra", "Kt", "g")}
    legs = model.legs
    d.update(m_u=legs.m_u, I_b=legs.I_b, m_g=legs.m_g, c_g=legs.c_g)
    return SimpleNamespace(**d)


def _skew(v: NDArray) -> NDArray:
    S = np.zeros(v.shape[:-1] + (3, 3))
    S[..., 0, 1], S[..., 0, 2] = -v[..., 2], v[..., 1]
    S[..., 1, 0], S[..., 1, 2] = v[..., 2], -v[..., 0]
    S[..., 2, 0], S[..., 2, 1] = -v[..., 1], v[..., 0]
    return S


def leg_geometry(model, poses) -> LegGeometry:
    """K^L, K^θ, s, q, L at N poses (a batched hexadyn Pose)."""
    T = np.reshape(poses.position, (-1, 3))
    R = np.reshape(poses.rotation, (-1, 3, 3))
    b = np.asarray(model.platform.base_points, dtype=float)
    p = np.asarray(model.platform.platform_points, dtype=float)
    q = np.einsum("nij,kj->nki", R, p)
    S = T[:, None, :] + q - b
    L = np.linalg.norm(S, axis=-1)
    s = S / L[..., None]
    K = np.concatenate([np.cross(q, s), s], axis=-1)
    sq = np.einsum("nki,nki->nk", s, q)
    Kth = np.empty(q.shape[:2] + (3, 6))
    Kth[..., :3] = sq[..., None, None] * np.eye(3) - q[..., :, None] * s[..., None, :]
    Kth[..., 3:] = _skew(s)
    Kth /= L[..., None, None]
    return LegGeometry(K, Kth, s, q, L, R)


def virtual_inertia(p, k: LegGeometry) -> tuple[NDArray, NDArray, NDArray]:
    """Ĩ (N, 6, 6) with K^LᵀK^L and Σ_i K^θ_iᵀK^θ_i."""
    KtK = np.swapaxes(k.K, -1, -2) @ k.K
    Kth = k.Kth.reshape(k.Kth.shape[0], 18, 6)
    KthtKth = np.swapaxes(Kth, -1, -2) @ Kth
    M = p.m_u * KtK + p.I_b * KthtKth
    I_P = np.asarray(p.I_P, dtype=float)
    M[:, :3, :3] += k.R @ I_P @ np.swapaxes(k.R, -1, -2)
    M[:, 3:, 3:] += p.m_p * np.eye(3)
    return M, KtK, KthtKth


def phi_from_geometry(p, k: LegGeometry) -> tuple[NDArray, NDArray]:
    """(Φ (N, 12, 12), Ĩ (N, 6, 6))."""
    n = k.K.shape[0]
    M, KtK, KthtKth = virtual_inertia(p, k)
    rhs = np.concatenate([p.R_L * KtK + p.R_theta * KthtKth, np.swapaxes(k.K, -1, -2)], axis=-1)
    sol = np.linalg.solve(M, rhs)
    phi = np.empty((n, 12, 12))
    phi[:, :6, :6] = -sol[:, :, :6]
    phi[:, :6, 6:] = p.Kt * sol[:, :, 6:]
    phi[:, 6:, :6] = -(p.Kt / p.La) * k.K
    phi[:, 6:, 6:] = -(p.Ra / p.La) * np.eye(6)
    return phi, M


def phi_matrices(model, poses) -> NDArray[np.float64]:
    """Φ (N, 12, 12) at N poses of a model with the papers' legs."""
    phi, _ = phi_from_geometry(paper_params(model), leg_geometry(model, poses))
    return phi


def _gravity_force(p, k: LegGeometry) -> NDArray:
    """Generalised gravity force Q_g (N, 6) over [ω, ṫ] = −∇V_grav, N·m and N."""
    n = k.K.shape[0]
    a = p.m_g * p.g * p.c_g
    Q = np.zeros((n, 6))
    # ∂S_iz/∂δφ = q_i × e_z = (q_y, −q_x, 0); ∂S_iz/∂δt = e_z
    Q[:, 0] = -a * np.sum(k.q[..., 1], axis=-1)
    Q[:, 1] = a * np.sum(k.q[..., 0], axis=-1)
    Q[:, 5] = -6.0 * a - p.m_p * p.g
    return Q


def holding_currents(model, poses) -> NDArray[np.float64]:
    """Currents (N, 6), A: Kt K^Lᵀ i = −Q_g."""
    p = paper_params(model)
    k = leg_geometry(model, poses)
    return _holding(p, k)


def _holding(p, k: LegGeometry) -> NDArray:
    F = np.linalg.solve(np.swapaxes(k.K, -1, -2), -_gravity_force(p, k)[..., None])[..., 0]
    return F / p.Kt


def _hessian(p, k: LegGeometry, currents: NDArray) -> NDArray:
    """H_U (N, 6, 6) over ξ = [δφ, δt] (base-frame rotation vector first)."""
    n = k.K.shape[0]
    s, q, L = k.s, k.q, k.L
    F = p.Kt * currents
    # J_i = ∂S_i/∂ξ = [−[q_i]×, E₃]  (3 × 6)
    J = np.zeros((n, 6, 3, 6))
    J[..., :3] = -_skew(q)
    J[..., 0, 3] = J[..., 1, 4] = J[..., 2, 5] = 1.0
    P = np.eye(3) - s[..., :, None] * s[..., None, :]
    HL = np.swapaxes(J, -1, -2) @ P @ J / L[..., None, None]
    # second-order term of S(ξ) along δφ: ½ δφ × (δφ × q), contracted with s
    sq = np.einsum("...i,...i->...", s, q)
    sym = 0.5 * (s[..., :, None] * q[..., None, :] + q[..., :, None] * s[..., None, :])
    HL[..., :3, :3] += sym - sq[..., None, None] * np.eye(3)
    H = -np.einsum("ni,nijk->njk", F, HL)
    # gravity: m_g g c_g Σ_i S_iz; Hessian along δφ: ½(e_z q_iᵀ + q_i e_zᵀ) − q_iz E₃
    qs = q.sum(axis=1)
    Hg = np.zeros((n, 3, 3))
    Hg[:, 2, :] += 0.5 * qs
    Hg[:, :, 2] += 0.5 * qs
    Hg -= qs[:, 2, None, None] * np.eye(3)
    H[:, :3, :3] += p.m_g * p.g * p.c_g * Hg
    return H


def potential_hessian(model, poses) -> NDArray[np.float64]:
    """H_U (N, 6, 6) at the holding forces of N poses."""
    p = paper_params(model)
    k = leg_geometry(model, poses)
    return _hessian(p, k, _holding(p, k))


def full_matrices(model, poses) -> NDArray[np.float64]:
    """The full linearisation A (N, 18, 18) over [δt, δφ, ω, ṫ, i] at the holding
    equilibrium, in its Hessian form."""
    p = paper_params(model)
    k = leg_geometry(model, poses)
    n = k.K.shape[0]
    phi, M = phi_from_geometry(p, k)
    H = _hessian(p, k, _holding(p, k))
    G = -np.linalg.solve(M, H)  # ∂v̇/∂ξ, columns [δφ, δt]
    A = np.zeros((n, 18, 18))
    A[:, 0:3, 9:12] = np.eye(3)
    A[:, 3:6, 6:9] = np.eye(3)
    A[:, 6:12, 0:3] = G[:, :, 3:]
    A[:, 6:12, 3:6] = G[:, :, :3]
    A[:, 6:, 6:] = phi
    return A


def phi_with_inertia(model, poses, M: NDArray) -> NDArray[np.float64]:
    """Φ (N, 12, 12) of any leg model given its Ĩ (N, 6, 6) (e.g. ``model.virtual_inertia``);
    friction and motor from ``model.params``."""
    p = model.params
    k = leg_geometry(model, poses)
    KtK = np.swapaxes(k.K, -1, -2) @ k.K
    Kth = k.Kth.reshape(k.Kth.shape[0], 18, 6)
    rhs = np.concatenate(
        [p.R_L * KtK + p.R_theta * (np.swapaxes(Kth, -1, -2) @ Kth), np.swapaxes(k.K, -1, -2)],
        axis=-1,
    )
    sol = np.linalg.solve(M, rhs)
    phi = np.empty((k.K.shape[0], 12, 12))
    phi[:, :6, :6] = -sol[:, :, :6]
    phi[:, :6, 6:] = p.Kt * sol[:, :, 6:]
    phi[:, 6:, :6] = -(p.Kt / p.La) * k.K
    phi[:, 6:, 6:] = -(p.Ra / p.La) * np.eye(6)
    return phi
