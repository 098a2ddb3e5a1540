"""The numpy formulation of the two-body leg terms (the implementation before the kernels):
Ĩ_legs, the bias G_legs v, gravity, potential and kinetic energy of
:class:`hexadyn.TwoBodyLegs`, batched and complex-analytic (complex step).

Reads only the legs' public parameters (``parameters()``, ``ujoint_axis``, ``spin``) and
the numpy leg kinematics (:class:`reference.leg_kinematics_numpy.LegKinematics`).
"""

from __future__ import annotations

import numpy as np

from reference.leg_kinematics_numpy import cross, dot

SPIN_SINGULAR = 1e-6


class TwoBodyNumpy:
    """The two-body legs' share of the model terms, from their parameters (numpy)."""

    def __init__(self, legs) -> None:
        par = legs.parameters()
        self.e1 = np.asarray(legs.ujoint_axis, dtype=float)
        self.spin = bool(legs.spin)
        self.mc, self.dc = par["cyl_mass"], par["cyl_com"]
        self.mp, self.dp = par["pis_mass"], par["pis_com"]
        self.Iperp = par["cyl_inertia_perp"] + par["pis_inertia_perp"]
        ax = par["cyl_inertia_axial"] + par["pis_inertia_axial"]
        self.Iax = ax if self.spin else np.zeros(6)
        self.has_spin = bool(self.spin and np.any(self.Iax != 0.0))

    def J(self, L):
        """J(L) = m_c d_c² + m_p (L − d_p)² + I⊥,c + I⊥,p (..., 6), kg m²."""
        return self.mc * self.dc**2 + self.mp * (L - self.dp) ** 2 + self.Iperp

    def phi_prime(self, L):
        return 2.0 * self.mp * (L - self.dp) / L**2 - 2.0 * self.J(L) / L**3

    def spin_terms(self, kin):
        """(c, 1 − c², k, e₁ × u, r) per leg."""
        u = kin.s
        c = dot(u, self.e1)
        den = 1.0 - c * c
        if np.any(np.real(den) < SPIN_SINGULAR):
            raise ValueError("spin singular")
        k = c / den
        ex = cross(self.e1, u)
        r = k[..., None] * ex / kin.L[..., None]
        return c, den, k, ex, r

    def spin_rate(self, kin):
        """σ (..., 6), rad/s."""
        if not self.spin:
            return np.zeros_like(kin.L * kin.Ldot)
        _, _, k, ex, _ = self.spin_terms(kin)
        return k * dot(ex, kin.Sdot) / kin.L

    def virtual_inertia(self, kin):
        """Σ_i m_p K^L_iᵀK^L_i + J_i K^θ_iᵀK^θ_i + I_ax ρ_iᵀρ_i (..., 6, 6)."""
        KL, Kt = kin.KL, kin.Ktheta
        out = np.einsum("...k,...ki,...kj->...ij", self.mp + 0.0 * kin.L, KL, KL)
        out = out + np.einsum("...k,...kai,...kaj->...ij", self.J(kin.L), Kt, Kt)
        if self.has_spin:
            r = self.spin_terms(kin)[4]
            rho = np.concatenate([cross(kin.q, r), r], axis=-1)
            out = out + np.einsum("k,...ki,...kj->...ij", self.Iax, rho, rho)
        return out

    def bias_force(self, kin):
        """f_i = M_a α_i + C_a ȧ_i (..., 6, 3), N."""
        u, L, Ld = kin.s, kin.L, kin.Ldot
        ud = kin.sdot()
        ad = kin.Sdot
        wv = kin.omega[..., None, :]
        alpha = cross(wv, cross(wv, kin.q))
        phi = self.J(L) / L**2
        phip = self.phi_prime(L)
        ud2 = dot(ud, ud)
        ua = dot(u, alpha)
        mp = self.mp
        f = (
            (mp * ua + (mp - phi) * L * ud2 - 0.5 * phip * L**2 * ud2)[..., None] * u
            + phi[..., None] * (alpha - ua[..., None] * u)
            + (phip * L * Ld)[..., None] * ud
        )
        if self.has_spin:
            e1 = self.e1
            c, den, k, ex, r = self.spin_terms(kin)
            kp = (1.0 + c * c) / den**2
            wsp = dot(ex, ad) / L
            sig = k * wsp
            cdot = dot(ud, e1)
            rdot = (
                (kp * cdot)[..., None] * ex / L[..., None]
                + k[..., None] * cross(np.broadcast_to(e1, ud.shape), ud) / L[..., None]
                - r * (Ld / L)[..., None]
            )

            def proj(x):
                return x - dot(u, x)[..., None] * u

            axe = cross(ad, np.broadcast_to(e1, ad.shape))
            JrT_ad = (
                (kp * wsp)[..., None] * proj(np.broadcast_to(e1, u.shape))
                + (k / L)[..., None] * proj(axe)
                - (k * wsp)[..., None] * u
            ) / L[..., None]
            f = f + self.Iax[..., None] * (
                dot(r, alpha)[..., None] * r
                + sig[..., None] * rdot
                + dot(rdot, ad)[..., None] * r
                - sig[..., None] * JrT_ad
            )
        return f

    def bias(self, kin):
        """G_legs v = Σ_i [q_i × f_i; f_i] (..., 6)."""
        f = self.bias_force(kin)
        return np.concatenate([np.sum(cross(kin.q, f), axis=-2), np.sum(f, axis=-2)], axis=-1)

    def gravity(self, kin, g):
        """−Σ_i [q_i × ∇_a V_i; ∇_a V_i] (..., 6)."""
        u, L = kin.s, kin.L
        w = (self.mc * self.dc - self.mp * self.dp) / L
        f = (w[..., None] * (-u[..., 2:3] * u)) * g
        f = f + 0.0
        f[..., 2] = f[..., 2] + g * (self.mp + w)
        return -np.concatenate([np.sum(cross(kin.q, f), axis=-2), np.sum(f, axis=-2)], axis=-1)

    def potential_energy(self, kin, g):
        """Σ_i g [(m_c + m_p) b_iz + m_c d_c u_iz + m_p (L_i − d_p) u_iz] (...), J."""
        bz = kin.base_points[:, 2]
        uz = kin.s[..., 2]
        return g * np.sum(
            (self.mc + self.mp) * bz + self.mc * self.dc * uz + self.mp * (kin.L - self.dp) * uz,
            axis=-1,
        )

    def kinetic_energy(self, kin):
        """Σ_i ½ m_p L̇_i² + ½ J_i |ω_⊥,i|² + ½ I_ax σ_i² (...), J."""
        T = 0.5 * np.sum(
            self.mp * kin.Ldot**2 + self.J(kin.L) * dot(kin.thetadot, kin.thetadot), axis=-1
        )
        if self.has_spin:
            sig = self.spin_rate(kin)
            T = T + 0.5 * np.sum(self.Iax * sig**2, axis=-1)
        return T
