"""A Newton–Euler regressor of the papers' model (numpy), written from the rigid-body
equations, not from the model's assembly: the platform's Newton and Euler equations, the
papers' leg as an axial point mass m_u plus a transverse rotor I_b about its base joint, the
leg weight m_g c_g g at the platform joint and the two viscous frictions. Each column is the
wrench on the twist [ω, ṫ] that one unit parameter needs, mapped to leg forces by K^L⁻ᵀ.
"""

from __future__ import annotations

import numpy as np

NAMES = (
    "m_p", "I_xx", "I_xy", "I_xz", "I_yy", "I_yz", "I_zz",
    "m_u", "I_b", "m_g*c_g", "R_L", "R_theta",
)  # fmt: skip
_ENTRIES = {"I_xx": [(0, 0)], "I_xy": [(0, 1), (1, 0)], "I_xz": [(0, 2), (2, 0)],
            "I_yy": [(1, 1)], "I_yz": [(1, 2), (2, 1)], "I_zz": [(2, 2)]}  # fmt: skip


def _wrench(q, f):
    """The wrench [q × f; f] on the twist coordinates of a force f at the joint q."""
    return np.concatenate([np.cross(q, f), f])


def newton_euler_regressor(b, p, g, t, R, v, a):
    """Y (6, 12) in the order of NAMES at one state (b, p (6, 3) joints, g m/s², pose
    (t, R), twist v = [ω, ṫ], accel a = [ω̇, ẗ])."""
    w, td, al, tdd = v[:3], v[3:], a[:3], a[3:]
    W = np.zeros((6, len(NAMES)))
    # platform: Newton m_p (ẗ + g e_z), Euler I_w ω̇ + ω × I_w ω, I_w = R E Rᵀ
    W[3:, 0] = tdd + np.array([0.0, 0.0, g])
    for j, name in enumerate(NAMES[1:7], start=1):
        E = np.zeros((3, 3))
        for r, c in _ENTRIES[name]:
            E[r, c] = 1.0
        Iw = R @ E @ R.T
        W[:3, j] = Iw @ al + np.cross(w, Iw @ w)
    KL = np.zeros((6, 6))
    ez = np.array([0.0, 0.0, g])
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
        W[:, 7] += _wrench(q, Ldd * s)  # m_u L̈ along the leg
        # rotor: L s × f⊥ = I_b θ̈, θ̈ = s × s̈  =>  f⊥ = I_b (s̈ − (s·s̈) s) / L
        W[:, 8] += _wrench(q, (sdd - (s @ sdd) * s) / L)
        W[:, 9] += _wrench(q, ez)  # the leg weight's share at the platform joint
        W[:, 10] += _wrench(q, Ld * s)  # R_L L̇ along the leg
        # R_θ θ̇ at the base joint, θ̇ = s × ṡ  =>  f⊥ = −s × (s × ṡ) / L = ṡ / L
        W[:, 11] += _wrench(q, sd / L)
    return np.linalg.solve(KL.T, W)
