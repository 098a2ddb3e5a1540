"""The paper's planar model of the 3-2-1 platform ([L12] (40)–(42), with the corrected input
matrix B; docs/orthogonal.md §5) and the out-of-plane instability of the planar controller
on the full mechanism (docs/orthogonal.md §6.3).

:class:`PlanarModel`: α = β = X_C = 0, F_1 = 0, F_2 = F_3, F_4 = F_5; state (Y_C, Z_C, γ) and
inputs the pair sums u = (F_23, F_45, F_6). :func:`out_of_plane_growth_rates` linearises the
planar computed-torque law on :class:`~hexadyn.OrthogonalModel`: X, β and α are unactuated
and unstable.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.dynamics.orthogonal.dimensions import (
    Liu321Dimensions,
    gravity_vector,
    rigid_body_params,
)
from hexadyn.dynamics.orthogonal.model import OrthogonalModel, check_vector
from hexadyn.errors import ParameterError, SingularityError, StateError, WorkspaceError
from hexadyn.geometry.platform import Platform

#: S (6, 3): drive forces F = S u from the pair sums u = (F_23, F_45, F_6) (docs/orthogonal.md §5)
PLANAR_SELECTION = np.array(
    [[0, 0, 0], [0.5, 0, 0], [0.5, 0, 0], [0, 0.5, 0], [0, 0.5, 0], [0, 0, 1.0]]
)
PLANAR_LABELS = ("Y", "Z", "gamma")
PLANAR_UNITS = ("m", "m", "rad")


class PlanarModel:
    """The simplified planar model ([L12] (40)–(42), corrected; docs/orthogonal.md §5).

    q_p = (Y_C, Z_C, γ) (m, m, rad) with α = β = X_C = 0, inputs u = (F_23, F_45, F_6) (N,
    pair sums, F_1 = 0):

        M Ÿ = Q_Y,  M Z̈ = Q_Z − M g,  J_x γ̈ = Q_γ,  (Q_Y, Q_Z, Q_γ) = B(q_p) u.

    State x = [Y, Z, γ, Ẏ, Ż, γ̇] (6).

    Parameters
    ----------
    platform : Platform
        A 3-2-1 layout (docs/orthogonal.md §1), e.g. ``hd.preset("liu2012")``.
    mass, inertia, g : optional
        As for :class:`OrthogonalModel`; the planar model uses M and J_x = I[0, 0].
    """

    labels = PLANAR_LABELS
    units = PLANAR_UNITS

    def __init__(self, platform: Platform, *, mass=None, inertia=None, g=None) -> None:
        self.platform = platform
        self.dims = Liu321Dimensions.from_platform(platform)
        self.mass, I3, self.g = rigid_body_params(platform, mass, inertia, g)
        gv = gravity_vector(platform, self.g, g, None)
        if np.abs(gv[:2]).max() > 1e-12 * max(1.0, abs(gv[2])) or gv[2] > 0.0:
            raise ParameterError(
                f"the planar model takes gravity along -z; platform {platform.name!r} has "
                f"gravity = {gv.tolist()} m/s^2 (use hd.OrthogonalModel)"
            )
        self.g = float(-gv[2])
        self.inertia = I3
        self.J_x = float(I3[0, 0])
        self._Mdiag = np.array([self.mass, self.mass, self.J_x])

    def with_params(self, **changes: Any) -> PlanarModel:
        """A copy with changed ``mass``, ``inertia`` or ``g``."""
        kw = {"mass": self.mass, "inertia": self.inertia, "g": self.g} | changes
        return PlanarModel(self.platform, **kw)

    @property
    def mass_matrix(self) -> NDArray[np.float64]:
        """diag(M, M, J_x) (kg, kg, kg m²); the paper prints M in the last entry
        (docs/orthogonal.md §7)."""
        return np.diag(self._Mdiag)

    def offsets(self, qp: ArrayLike) -> tuple[float, float, float]:
        """Rod offsets (MY, NY, BZ), m (docs/orthogonal.md §5)."""
        Y, Z, g = check_vector("q_p", qp, 3)
        D = self.dims
        cg, sg = np.cos(g), np.sin(g)
        MY = D.m - D.m * cg - D.h * sg - Y
        NY = D.n - D.n * cg + D.h * sg + Y
        BZ = Z - D.b * sg
        return MY, NY, BZ

    def input_matrix(self, qp: ArrayLike) -> NDArray[np.float64]:
        """B(q_p) (3, 3): (Q_Y, Q_Z, Q_γ) = B u (= rows Y, Z, γ of J_qᵀ S).

        Raises
        ------
        WorkspaceError
            A rod offset reaches the rod length c (rod perpendicular to its drive).
        """
        qp = check_vector("q_p", qp, 3)
        D = self.dims
        MY, NY, BZ = self.offsets(qp)
        c2 = D.c**2
        for name, v, drive in (("MY", MY, "4-5"), ("NY", NY, "6"), ("BZ", BZ, "2-3")):
            if v * v >= c2:
                raise WorkspaceError(
                    f"planar pose outside the workspace: |{name}| = {abs(v):.6g} m >= c = "
                    f"{D.c:.6g} m (rods of drives {drive} perpendicular to their drives)"
                )
        SM, SN, SB = np.sqrt(c2 - MY**2), np.sqrt(c2 - NY**2), np.sqrt(c2 - BZ**2)
        g = qp[2]
        cg, sg = np.cos(g), np.sin(g)
        return np.array(
            [
                [1.0, -MY / SM, NY / SN],
                [BZ / SB, 1.0, 1.0],
                [
                    D.b * (sg - BZ * cg / SB),
                    D.m * cg + D.h * sg + MY * (D.m * sg - D.h * cg) / SM,
                    D.h * sg - D.n * cg + NY * (D.n * sg + D.h * cg) / SN,
                ],
            ]
        )

    def printed_input_matrix(self, qp: ArrayLike) -> NDArray[np.float64]:
        """The paper's matrix form: B at γ = 0 whatever q_p's γ (exact only at γ = 0)."""
        qp = check_vector("q_p", qp, 3)
        return self.input_matrix([qp[0], qp[1], 0.0])

    def forward_dynamics(self, qp: ArrayLike, qpd: ArrayLike, u: ArrayLike):
        """q̈_p (3,) = diag(M, M, J_x)⁻¹ (B u − (0, M g, 0))."""
        u = check_vector("u", u, 3)
        check_vector("qpd", qpd, 3)
        Q = self.input_matrix(qp) @ u
        Q[1] -= self.mass * self.g
        return Q / self._Mdiag

    def inverse_dynamics(self, qp: ArrayLike, qpd: ArrayLike, qpdd: ArrayLike):
        """Pair sums u (3,) N giving q̈_p: u = B⁻¹ (diag(M, M, J_x) q̈_p + (0, M g, 0))."""
        a = check_vector("qpdd", qpdd, 3)
        check_vector("qpd", qpd, 3)
        rhs = self._Mdiag * a
        rhs[1] += self.mass * self.g
        try:
            return np.linalg.solve(self.input_matrix(qp), rhs)
        except np.linalg.LinAlgError as exc:
            raise SingularityError(f"planar input matrix B is singular at q_p = {qp}") from exc

    def rhs(self, t: float, x: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
        """dx/dt (6,) for x = [q_p, q̇_p] under pair sums u (3,) N."""
        x = np.asarray(x, dtype=float)
        if x.shape != (6,) or not np.all(np.isfinite(x)):
            raise StateError(f"planar rhs expects a finite state (6,), got {x!r} at t = {t} s")
        return np.concatenate([x[3:], self.forward_dynamics(x[:3], x[3:], u)])

    def energies(self, x: ArrayLike) -> dict[str, float]:
        """{"kinetic", "potential", "total"}, J."""
        x = check_vector("state", x, 6)
        T = 0.5 * float(self._Mdiag @ x[3:] ** 2)
        P = self.mass * self.g * float(x[1])
        return {"kinetic": T, "potential": P, "total": T + P}

    @staticmethod
    def drive_forces(u: ArrayLike) -> NDArray[np.float64]:
        """F (6,) = S u: F_1 = 0, F_2 = F_3 = F_23/2, F_4 = F_5 = F_45/2, F_6."""
        return PLANAR_SELECTION @ check_vector("u", u, 3)

    @staticmethod
    def embed(qp: ArrayLike, qpd: ArrayLike | None = None) -> tuple[NDArray, NDArray]:
        """Full coordinates (q, q̇) (6,) of a planar state (X = β = α = 0)."""
        qp = check_vector("q_p", qp, 3)
        qpd = np.zeros(3) if qpd is None else check_vector("qpd", qpd, 3)
        q = np.array([0.0, qp[0], qp[1], qp[2], 0.0, 0.0])
        qd = np.array([0.0, qpd[0], qpd[1], qpd[2], 0.0, 0.0])
        return q, qd


# --------------------------------------------------------------------------- out-of-plane finding
@dataclass(frozen=True)
class OutOfPlaneGrowth:
    """Out-of-plane instability of the planar controller on the full plant
    (docs/orthogonal.md §6.3).

    Attributes
    ----------
    eigenvalues : (6,) complex
        Eigenvalues of the (X, β, α) block of the linearised closed loop about home, 1/s.
    growth_rates : (3,) float
        The positive real eigenvalues, descending (lateral/pitch, yaw, pitch/lateral), 1/s.
    lateral_estimate, yaw_estimate : float
        Closed forms √(g/c) and n √(M g / (c J_z)), 1/s.
    coupling : float
        Largest |∂(in-plane accel)/∂(out-of-plane state)|: how much the blocks couple.
    matrix : (12, 12)
        The linearised closed loop in (q, q̇).
    """

    eigenvalues: NDArray[np.complex128]
    growth_rates: NDArray[np.float64]
    lateral_estimate: float
    yaw_estimate: float
    coupling: float
    matrix: NDArray[np.float64]

    def summary(self) -> str:
        r = ", ".join(f"{v:.3f}" for v in self.growth_rates)
        return (
            f"planar controller on the full 6-DOF plant (docs/orthogonal.md §6.3): out-of-plane "
            f"(X, beta, alpha) modes are UNSTABLE, growth rates {r} 1/s (closed forms: lateral "
            f"sqrt(g/c) = {self.lateral_estimate:.3f}, yaw n sqrt(Mg/(c Jz)) = "
            f"{self.yaw_estimate:.3f} 1/s); the full 6-DOF controller stabilises them"
        )


def closed_loop_jacobian(
    f: Callable[[NDArray], NDArray], z0: NDArray[np.float64], step: float = 1e-6
) -> NDArray[np.float64]:
    """Central-difference Jacobian ∂f/∂z (n, n) of a vector field at z0."""
    z0 = np.asarray(z0, dtype=float)
    cols = []
    for k in range(z0.size):
        dz = np.zeros_like(z0)
        dz[k] = step
        cols.append((f(z0 + dz) - f(z0 - dz)) / (2 * step))
    return np.array(cols).T


def out_of_plane_growth_rates(
    platform: Platform, *, omega_n: float = 10.0, zeta: float = 1.0
) -> OutOfPlaneGrowth:
    """Linearise the planar computed-torque law on the full plant about home
    (docs/orthogonal.md §6.3).

    The planar law u = B⁻¹[diag(M, M, J_x) v + (0, M g, 0)] (v = −K_D q̇_p − K_P q_p,
    holding home) drives the full :class:`OrthogonalModel` through F = S u. The closed loop
    in z = (q, q̇) (12) is linearised by central differences; the (X, β, α) block has
    eigenvalues ±5.745, ±4.620, ±2.007 s⁻¹ for ``liu2012``.
    """
    full = OrthogonalModel(platform)
    planar = PlanarModel(platform)
    kp, kd = omega_n**2, 2 * zeta * omega_n
    ip = [1, 2, 3]

    def f(z: NDArray) -> NDArray:
        q, qd = z[:6], z[6:]
        v = -kd * qd[ip] - kp * q[ip]
        u = planar.inverse_dynamics(q[ip], qd[ip], v)
        return np.concatenate([qd, full.forward_dynamics_q(q, qd, planar.drive_forces(u))])

    A = closed_loop_jacobian(f, np.zeros(12))
    out = [0, 4, 5]
    idx = out + [6 + i for i in out]
    inn = [i for i in range(12) if i not in idx]
    ev = np.linalg.eigvals(A[np.ix_(idx, idx)])
    rates = np.sort(ev.real[(np.abs(ev.imag) < 1e-9) & (ev.real > 0)])[::-1]
    D = planar.dims
    return OutOfPlaneGrowth(
        eigenvalues=ev,
        growth_rates=rates,
        lateral_estimate=float(np.sqrt(full.g / D.c)),
        yaw_estimate=float(D.n * np.sqrt(full.mass * full.g / (D.c * full.inertia[2, 2]))),
        coupling=float(np.abs(A[np.ix_(inn, idx)]).max()),
        matrix=A,
    )


__all__ = [
    "PLANAR_LABELS",
    "PLANAR_SELECTION",
    "PLANAR_UNITS",
    "OutOfPlaneGrowth",
    "PlanarModel",
    "closed_loop_jacobian",
    "out_of_plane_growth_rates",
]
