"""An independent spring-leg model to check the design analyses against: the potential of a
rigid platform on six axial springs (plus joint bending springs and gravity), written from
the geometric definitions in plain numpy, and its Hessian by a complex step of the potential
(first derivatives, exact) followed by central differences (second derivatives).

Pose coordinates x = [φ (3), δt (3)]: R = exp([φ]×) R⁰ (a Taylor series, complex-safe),
t = t⁰ + δt, the same exponential coordinates in which a stiffness on the twist [ω; ṫ] is the
Hessian at an equilibrium.
"""

from __future__ import annotations

import numpy as np


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]], dtype=v.dtype)


def expm_so3(phi, terms: int = 30):
    """exp([φ]×) by its Taylor series (complex φ allowed)."""
    W = skew(phi)
    out = np.eye(3, dtype=W.dtype)
    term = np.eye(3, dtype=W.dtype)
    for n in range(1, terms):
        term = term @ W / n
        out = out + term
    return out


class SpringLegs:
    """Potential U(x) of the platform on spring legs about a reference pose (t0, R0).

    legs: "ups" (coordinate |P − b|) or "pss" (slider Δl with |P − C⁰ − Δl e| = c, the
    branch with e·(P − C) > 0); k (6,) N/m; kb, kp (6,) N·m/rad joint bending springs (UPS,
    at rest at the reference pose); weight (3,) = m g, N, acting at the point ``com`` (3,),
    m, of the platform frame (default its origin).
    The rest lengths make the reference pose an equilibrium (:meth:`rest_from_equilibrium`).
    """

    def __init__(
        self,
        legs,
        b,
        p,
        t0,
        R0,
        k,
        *,
        axes=None,
        rods=None,
        kb=None,
        kp=None,
        weight=(0.0, 0.0, 0.0),
        com=(0.0, 0.0, 0.0),
    ):
        self.legs, self.b, self.p = legs, np.asarray(b, float), np.asarray(p, float)
        self.t0, self.R0 = np.asarray(t0, float), np.asarray(R0, float)
        self.k = np.asarray(k, float)
        self.e = None if axes is None else np.asarray(axes, float)
        self.c = None if rods is None else np.asarray(rods, float)
        self.kb = np.zeros(6) if kb is None else np.asarray(kb, float)
        self.kp = np.zeros(6) if kp is None else np.asarray(kp, float)
        self.weight = np.asarray(weight, float)
        self.com = np.asarray(com, float)
        self.rest = self.coordinates(np.zeros(6))
        self.s0 = self.unit(np.zeros(6))

    def pose(self, x):
        return self.t0 + x[3:], expm_so3(x[:3]) @ self.R0

    def joints(self, x):
        t, R = self.pose(x)
        return t + self.p @ R.T

    def coordinates(self, x):
        P = self.joints(x)
        w = P - self.b
        if self.legs == "ups":
            return np.sqrt(np.sum(w * w, axis=1))
        ew = np.sum(self.e * w, axis=1)
        return ew - np.sqrt(self.c**2 - np.sum(w * w, axis=1) + ew**2)

    def unit(self, x):
        w = self.joints(x) - self.b
        if self.legs == "ups":
            return w / np.sqrt(np.sum(w * w, axis=1))[:, None]
        return None

    def potential(self, x):
        rho = self.coordinates(x)
        U = 0.5 * np.sum(self.k * (rho - self.rest) ** 2)
        t, R = self.pose(x)
        U = U - self.weight @ (t + R @ self.com)
        if self.legs == "ups" and (np.any(self.kb) or np.any(self.kp)):
            s = self.unit(x)
            Rrel = expm_so3(x[:3])
            ds_base = s - self.s0
            ds_plat = s - self.s0 @ Rrel.T
            U = U + 0.5 * np.sum(self.kb * np.sum(ds_base * ds_base, axis=1))
            U = U + 0.5 * np.sum(self.kp * np.sum(ds_plat * ds_plat, axis=1))
        return U

    def gradient(self, x, h: float = 1e-30):
        """∇U (6,) by complex steps (exact to round-off)."""
        x = np.asarray(x, dtype=complex)
        return np.array([self.potential(x + 1j * h * np.eye(6)[j]).imag / h for j in range(6)])

    def coordinate_jacobian(self, h: float = 1e-30):
        """∂ρ/∂x (6, 6) at the reference pose by complex steps."""
        x = np.zeros(6, dtype=complex)
        return np.stack(
            [self.coordinates(x + 1j * h * np.eye(6)[j]).imag / h for j in range(6)], axis=1
        )

    def rest_from_equilibrium(self):
        """Rest lengths ρ⁰ = ρ(x⁰) + F/k with Jᵀ F = −(the weight's wrench), so ∇U(0) = 0; returns
        the static leg forces F (6,), N (positive extends the leg)."""
        J = self.coordinate_jacobian()
        arm = self.R0 @ self.com  # the weight's moment about the origin, base frame
        rhs = np.concatenate([np.cross(arm, self.weight), self.weight])
        F = np.linalg.solve(J.T, -rhs)  # ∇U(0) = −Jᵀ F − [c′ × w; w] = 0
        self.rest = self.coordinates(np.zeros(6)) + F / self.k
        return F

    def hessian(self, delta: float = 1e-5):
        """∂²U/∂x² (6, 6) at the reference pose: central differences of the gradient."""
        cols = [
            (self.gradient(delta * np.eye(6)[j]) - self.gradient(-delta * np.eye(6)[j]))
            / (2 * delta)
            for j in range(6)
        ]
        H = np.stack(cols, axis=1)
        return 0.5 * (H + H.T)
