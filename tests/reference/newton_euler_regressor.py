"""A Newton–Euler regressor of the papers' model (numpy), written from the rigid-body
equations, not from the model's assembly: the platform's Newton and Euler equations about
its frame origin (mass, first moment, inertia; any gravity vector), the
papers' leg as an axial point mass m_u plus a transverse rotor I_b about its base joint, the
leg weight m_g c_g g at the platform joint and the two viscous frictions. Each column is the
wrench on the twist [ω, ṫ] that one unit parameter needs, mapped to leg forces by K^L⁻ᵀ.
"""

from __future__ import annotations

import numpy as np

NAMES = (
    "m_p", "mc_x", "mc_y", "mc_z", "I_xx", "I_xy", "I_xz", "I_yy", "I_yz", "I_zz",
    "m_u", "I_b", "m_g*c_g", "R_L", "R_theta",
)  # fmt: skip
_ENTRIES = {"I_xx": [(0, 0)], "I_xy": [(0, 1), (1, 0)], "I_xz": [(0, 2), (2, 0)],
            "I_yy": [(1, 1)], "I_yz": [(1, 2), (2, 1)], "I_zz": [(2, 2)]}  # fmt: skip


def _wrench(q, f):
    """The wrench [q × f; f] on the twist coordinates of a force f at the joint q."""
    return np.concatenate([np.cross(q, f), f])


def newton_euler_regressor(b, p, gamma, t, R, v, a):
    """Y (6, 15) in the order of NAMES at one state (b, p (6, 3) joints, γ (3,) the gravity
    vector m/s², pose (t, R) of the platform frame, twist v = [ω, ṫ] of its origin, accel
    a = [ω̇, ẗ]). The rigid body about the frame origin O: mass m, first moment h = m c
    (platform frame), inertia I_O (platform frame)."""
    w, td, al, tdd = v[:3], v[3:], a[:3], a[3:]
    W = np.zeros((6, len(NAMES)))
    # Newton: f = m (ẗ − γ) + α × h_w + ω × (ω × h_w); Euler about O:
    # τ = I_O,w ω̇ + ω × I_O,w ω + h_w × (ẗ − γ), h_w = R h, I_O,w = R I_O Rᵀ
    W[3:, 0] = tdd - gamma
    for k in range(3):
        hw = R[:, k]
        W[3:, 1 + k] = np.cross(al, hw) + np.cross(w, np.cross(w, hw))
        W[:3, 1 + k] = np.cross(hw, tdd - gamma)
    for j, name in enumerate(NAMES[4:10], start=4):
        E = np.zeros((3, 3))
        for r, c in _ENTRIES[name]:
            E[r, c] = 1.0
        Iw = R @ E @ R.T
        W[:3, j] = Iw @ al + np.cross(w, Iw @ w)
    KL = np.zeros((6, 6))
    ez = -np.asarray(gamma, dtype=float)
    for i in range(6):
        q = R @ p[i]
        S = q + t - b[i]
        L = np.linalg.norm(S)
        s = S / L
        Sd = np.cross(w, q) + td
        Sdd = np.cross(al, q) + np.cross(w, np.cross(w, q)) + tdd
        Ld = s @ Sd
        sd = (Sd - Ld * s) / L
        Ldd = s @ Sdd + L * (sd @ sd)
        sdd = (Sdd - Ldd * s - 2.0 * Ld * sd) / L
        KL[i] = np.concatenate([np.cross(q, s), s])
        W[:, 10] += _wrench(q, Ldd * s)  # m_u L̈ along the leg
        # rotor: L s × f⊥ = I_b θ̈, θ̈ = s × s̈  =>  f⊥ = I_b (s̈ − (s·s̈) s) / L
        W[:, 11] += _wrench(q, (sdd - (s @ sdd) * s) / L)
        W[:, 12] += _wrench(q, ez)  # the leg weight's share at the platform joint, −γ
        W[:, 13] += _wrench(q, Ld * s)  # R_L L̇ along the leg
        # R_θ θ̇ at the base joint, θ̇ = s × ṡ  =>  f⊥ = −s × (s × ṡ) / L = ṡ / L
        W[:, 14] += _wrench(q, sd / L)
    return np.linalg.solve(KL.T, W)
