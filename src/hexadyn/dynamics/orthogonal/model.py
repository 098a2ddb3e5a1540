"""Dynamics of the orthogonal 3-2-1 PSS platform (liu321.md §5–§6).

::

    drive i: slider C_i = C_i⁰ + Δl_i e_i ──(massless rod, length c)── B_i = t + A r_i
    F_i > 0 pushes slider i towards +e_i; rod i acts on the platform at B_i with
        f_i = F_i u_i / (u_i · e_i)                                     (liu321.md §5)

Two models:

* :class:`OrthogonalModel` — the full 6-DOF rigid platform (mass M, principal central
  inertia I) under six drive forces, with massless rods and drives (spec §5). Newton–Euler
  in the base frame, M ẗ = Σ f_i − M g e_z, I_w ω̇ + ω × I_w ω = Σ q_i × f_i, I_w = A I Aᵀ;
  the wrench is Kᵀ F with K the actuator Jacobian in the twist [ω, ṫ] (errata, "The
  orthogonal 3-2-1 platform"). State x = [t(3), quaternion wxyz(4), ω(3), ṫ(3)] (13), ω in
  the base frame, as for the Stewart model. It also works in the paper's generalised
  coordinates q = (X_C, Y_C, Z_C, γ, β, α), A = Rx(γ) Ry(β) Rz(α) (spec §1.1), for the
  controllers of spec §7.
* :class:`PlanarModel` — the paper's simplified model (spec §6, eqs. 40–42 corrected):
  α = β = X_C = 0, F_1 = 0, F_2 = F_3, F_4 = F_5; state (Y_C, Z_C, γ) and inputs the pair sums
  u = (F_23, F_45, F_6).

:func:`out_of_plane_growth_rates` shows the spec §9.5 finding: the planar controller leaves
X, β and α unactuated and unstable on the full mechanism.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.errors import (
    GeometryError,
    ParameterError,
    SingularityError,
    StateError,
    WorkspaceError,
)
from hexadyn.geometry.platform import Platform
from hexadyn.kinematics import ik as kin
from hexadyn.legs import PSSLegs
from hexadyn.pose import Pose
from hexadyn.rotations import matrix_from_quat_wxyz, quat_wxyz_from_matrix

E_Z = np.array([0.0, 0.0, 1.0])
#: |det K| at or below which inverse dynamics reports a direct (type-II) singularity
DET_SINGULAR = 1e-10

#: names and units of the generalised coordinates q = (X_C, Y_C, Z_C, γ, β, α)
COORDINATE_LABELS = ("X", "Y", "Z", "gamma", "beta", "alpha")
COORDINATE_UNITS = ("m", "m", "m", "rad", "rad", "rad")


# --------------------------------------------------------------------------- angle helpers
def angles_xyz(R: NDArray[np.float64]) -> NDArray[np.float64]:
    """(γ, β, α) of A = Rx(γ) Ry(β) Rz(α) (spec §1.1), for |β| < π/2; (..., 3, 3) → (..., 3).

    From a_13 = sin β, a_11 = cβ cα, a_12 = −cβ sα, a_23 = −sγ cβ, a_33 = cγ cβ.
    """
    beta = np.arcsin(np.clip(R[..., 0, 2], -1.0, 1.0))
    alpha = np.arctan2(-R[..., 0, 1], R[..., 0, 0])
    gamma = np.arctan2(-R[..., 1, 2], R[..., 2, 2])
    return np.stack([gamma, beta, alpha], axis=-1)


def rate_matrix(theta: NDArray[np.float64]) -> NDArray[np.float64]:
    """E(θ) with ω_base = E θ̇ for θ = (γ, β, α) (spec §1.1 eq. 24 form), (3,) → (3, 3).

    E = [[1, 0, sβ], [0, cγ, −sγ cβ], [0, sγ, cγ cβ]]; singular at β = ±π/2.
    """
    cg, sg = np.cos(theta[0]), np.sin(theta[0])
    cb, sb = np.cos(theta[1]), np.sin(theta[1])
    return np.array([[1.0, 0.0, sb], [0.0, cg, -sg * cb], [0.0, sg, cg * cb]])


def rate_matrix_dot(theta: NDArray[np.float64], theta_dot: NDArray[np.float64]):
    """dE/dt for :func:`rate_matrix`, (3,), (3,) → (3, 3)."""
    cg, sg = np.cos(theta[0]), np.sin(theta[0])
    cb, sb = np.cos(theta[1]), np.sin(theta[1])
    gd, bd = theta_dot[0], theta_dot[1]
    return np.array(
        [
            [0.0, 0.0, cb * bd],
            [0.0, -sg * gd, -cg * cb * gd + sg * sb * bd],
            [0.0, cg * gd, -sg * cb * gd - cg * sb * bd],
        ]
    )


def rotation_xyz(theta: NDArray[np.float64]) -> NDArray[np.float64]:
    """A = Rx(γ) Ry(β) Rz(α) written out (spec §1.1), (3,) → (3, 3); single pose, fast."""
    cg, sg = np.cos(theta[0]), np.sin(theta[0])
    cb, sb = np.cos(theta[1]), np.sin(theta[1])
    ca, sa = np.cos(theta[2]), np.sin(theta[2])
    return np.array(
        [
            [cb * ca, -cb * sa, sb],
            [cg * sa + sg * sb * ca, cg * ca - sg * sb * sa, -sg * cb],
            [sg * sa - cg * sb * ca, sg * ca + cg * sb * sa, cg * cb],
        ]
    )


def _quat_matrix(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rotation matrix of a scalar-first quaternion (normalised here), single, fast."""
    w, x, y, z = q / np.sqrt(q @ q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _cross3(a: NDArray, b: NDArray) -> NDArray:
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def _check_vec(name: str, v: ArrayLike, n: int) -> NDArray[np.float64]:
    a = np.asarray(v, dtype=float)
    if a.shape != (n,):
        raise StateError(f"{name} must have shape ({n},), got {a.shape}")
    if not np.all(np.isfinite(a)):
        i = int(np.flatnonzero(~np.isfinite(a))[0])
        raise StateError(f"{name}[{i}] = {a[i]} is not finite")
    return a


def _rigid_body_params(platform: Platform, mass, inertia, g) -> tuple[float, NDArray, float]:
    rb = dict(platform.params.get("rigid_body", {}))
    if mass is not None:
        rb["mass"] = mass
    if inertia is not None:
        rb["inertia"] = inertia
    if g is not None:
        rb["g"] = g
    for k in ("mass", "inertia"):
        if k not in rb:
            raise ParameterError(
                f"platform {platform.name!r} has no rigid_body {k!r}: give it as a keyword or in "
                "the [rigid_body] section of its TOML file"
            )
    M = float(rb["mass"])
    if not (np.isfinite(M) and M > 0):
        raise ParameterError(f"platform mass M = {M} kg must be finite and > 0")
    Ib = np.asarray(rb["inertia"], dtype=float)
    if Ib.shape == (3,):
        Ib = np.diag(Ib)
    if Ib.shape != (3, 3) or not np.all(np.isfinite(Ib)):
        raise ParameterError(f"inertia must be 3 principal values or a 3×3 matrix, got {Ib}")
    if not np.allclose(Ib, Ib.T, rtol=0, atol=1e-12 * np.abs(Ib).max()):
        raise ParameterError(f"inertia must be symmetric, got {Ib.tolist()} kg m²")
    ev = np.linalg.eigvalsh(Ib)
    if ev[0] <= 0:
        raise ParameterError(
            f"inertia must be positive definite: smallest eigenvalue {ev[0]:.3e} kg m² <= 0"
        )
    gv = float(rb.get("g", 9.81))
    if not (np.isfinite(gv) and gv >= 0):
        raise ParameterError(f"gravity g = {gv} m/s² must be finite and >= 0")
    return M, Ib, gv


# --------------------------------------------------------------------------- 6-DOF model
class OrthogonalModel:
    """Rigid platform on six PSS legs with massless rods and drives (liu321.md §5).

    Parameters
    ----------
    platform : Platform
        A platform with :class:`~hexadyn.PSSLegs` (e.g. ``hd.preset("liu2012")``).
    mass : float, optional
        Platform mass M, kg. Default: the platform's ``[rigid_body]`` section.
    inertia : array_like (3,) or (3, 3), optional
        Central inertia in the body frame, kg m² (principal values or matrix).
    g : float, optional
        Gravity, m/s², acting along −z of the base frame (default 9.81).

    Notes
    -----
    Twist v = [ω, ṫ] (ω in the base frame, rad/s; ṫ in m/s); acceleration [ω̇, ẗ]; drive
    forces F (6,) in N along e_i. Actuator Jacobian K (6, 6) with Δl̇ = K v, rows
    [(q_i × a_i)ᵀ, a_iᵀ], a_i = u_i / (u_i · e_i). Virtual work gives the wrench on the
    platform about its centre of mass, [moment; force] = Kᵀ F (spec §5).

    Examples
    --------
    >>> import hexadyn as hd
    >>> model = hd.OrthogonalModel(hd.preset("liu2012"))
    >>> model.equilibrium_forces(model.platform.home).round(3)
    array([ 0.   ,  0.   ,  0.   , 12.78 , 12.78 , 13.681])
    """

    def __init__(
        self,
        platform: Platform,
        *,
        mass: float | None = None,
        inertia: ArrayLike | None = None,
        g: float | None = None,
    ) -> None:
        if not isinstance(platform, Platform):
            raise GeometryError(f"expected a hexadyn.Platform, got {type(platform).__name__}")
        if not isinstance(platform.legs, PSSLegs):
            raise GeometryError(
                f"OrthogonalModel needs PSS legs (slider + rod); platform {platform.name!r} has "
                f"{platform.legs.kind!r} legs"
            )
        self.platform = platform
        self.mass, self.inertia, self.g = _rigid_body_params(platform, mass, inertia, g)
        self._b = platform.base_points
        self._p = platform.platform_points
        self._legs = platform.legs
        self._e = platform.legs.axes
        self._c = platform.legs.rod_lengths
        self._c2 = self._c**2
        self._Minv = 1.0 / self.mass
        self._Iinv = np.linalg.inv(self.inertia)

    def with_params(self, **changes: Any) -> OrthogonalModel:
        """A copy with changed ``mass``, ``inertia`` or ``g``."""
        bad = set(changes) - {"mass", "inertia", "g"}
        if bad:
            raise ParameterError(f"unknown parameter(s) {sorted(bad)}; expected mass, inertia, g")
        kw = {"mass": self.mass, "inertia": self.inertia, "g": self.g} | changes
        return OrthogonalModel(self.platform, **kw)

    def __repr__(self) -> str:
        return (
            f"OrthogonalModel({self.platform.name!r}, M = {self.mass:g} kg, "
            f"I = diag{tuple(np.round(np.diag(self.inertia), 6))} kg m², g = {self.g:g} m/s²)"
        )

    # ------------------------------------------------------------------ kinematics
    def _state(self, t: NDArray, R: NDArray) -> kin.LegState:
        st = kin.leg_state(self._legs, self._b, self._p, t, R)
        if not np.all(st.reachable):
            i = int(np.flatnonzero(~st.reachable)[0]) + 1
            raise WorkspaceError(
                f"pose outside the workspace: rod {i} cannot reach its platform joint (rod "
                f"perpendicular to drive {i}, a leg singularity)"
            )
        return st

    def _K(self, t: NDArray, R: NDArray) -> NDArray[np.float64]:
        """K (6, 6) at one pose, written out (the lean twin of kinematics.leg_state +
        jacobian_rows, which tests compare it against)."""
        e, c = self._e, self._c
        q = self._p @ R.T
        w = q + t - self._b
        ew = (w * e).sum(axis=1)
        D = self._c2 - ((w * w).sum(axis=1) - ew * ew)
        if not D.min() > 0:
            i = int(np.argmin(D)) + 1
            raise WorkspaceError(
                f"pose outside the workspace: rod {i} cannot reach its platform joint (rod "
                f"perpendicular to drive {i}, a leg singularity)"
            )
        root = np.sqrt(D)
        u = (w - (ew - root)[:, None] * e) / c[:, None]
        a = u * (c / root)[:, None]
        K = np.empty((6, 6))
        K[:, 0] = q[:, 1] * a[:, 2] - q[:, 2] * a[:, 1]
        K[:, 1] = q[:, 2] * a[:, 0] - q[:, 0] * a[:, 2]
        K[:, 2] = q[:, 0] * a[:, 1] - q[:, 1] * a[:, 0]
        K[:, 3:] = a
        return K

    def jacobian(self, pose: Pose) -> NDArray[np.float64]:
        """K (6, 6): Δl̇ = K [ω; ṫ] (errata "The orthogonal 3-2-1 platform"; spec §3)."""
        return self._K(pose.position, pose.rotation)

    def wrench(self, pose: Pose, forces: ArrayLike) -> NDArray[np.float64]:
        """[moment about the COM; force] (6,), base frame, N m and N: Kᵀ F (spec §5)."""
        F = _check_vec("forces", forces, 6)
        return self.jacobian(pose).T @ F

    def _inertia_world(self, R: NDArray) -> NDArray:
        return R @ self.inertia @ R.T

    def _accel(self, t, R, w, td, F) -> NDArray[np.float64]:
        W = self._K(t, R).T @ F
        # I_w⁻¹ = R I⁻¹ Rᵀ
        wd = R @ (self._Iinv @ (R.T @ (W[:3] - _cross3(w, R @ (self.inertia @ (R.T @ w))))))
        tdd = W[3:] * self._Minv - self.g * E_Z
        return np.concatenate([wd, tdd])

    def forward_dynamics(self, pose: Pose, twist: ArrayLike, forces: ArrayLike):
        """[ω̇, ẗ] (6,), base frame (rad/s², m/s²), under drive forces F (6,) N (spec §5).

        M ẗ = Σ f_i − M g e_z,  I_w ω̇ + ω × I_w ω = Σ q_i × f_i,  with [Σ q×f; Σ f] = Kᵀ F.
        """
        v = _check_vec("twist", twist, 6)
        F = _check_vec("forces", forces, 6)
        return self._accel(pose.position, pose.rotation, v[:3], v[3:], F)

    def inverse_dynamics(self, pose: Pose, twist: ArrayLike, accel: ArrayLike):
        """Drive forces F (6,) N that give the acceleration ``accel`` = [ω̇, ẗ] (spec §7).

        F = K⁻ᵀ [I_w ω̇ + ω × I_w ω; M (ẗ + g e_z)].

        Raises
        ------
        SingularityError
            At a direct (type-II) singularity, where K is not invertible.
        """
        v = _check_vec("twist", twist, 6)
        a = _check_vec("accel", accel, 6)
        return self._inverse(pose.position, pose.rotation, v[:3], a)

    def _inverse(self, t, R, w, a) -> NDArray[np.float64]:
        K = self._K(t, R)
        Iw = self._inertia_world(R)
        W = np.concatenate([Iw @ a[:3] + _cross3(w, Iw @ w), self.mass * (a[3:] + self.g * E_Z)])
        det = np.linalg.det(K)
        if not abs(det) > DET_SINGULAR:
            raise SingularityError(
                f"inverse dynamics at a direct (type-II) singularity: |det K| = {abs(det):.3e} "
                f"<= {DET_SINGULAR:.0e} (at home |det K| = 4de(m + n) = 0.0603 for liu2012)"
            )
        return np.linalg.solve(K.T, W)

    def equilibrium_forces(self, pose: Pose) -> NDArray[np.float64]:
        """Static drive forces (6,) N holding the platform at rest at ``pose`` (spec §5).

        At home: F_1 = F_2 = F_3 = 0, F_4 = F_5 = nMg / (2(m + n)), F_6 = mMg / (m + n).
        """
        return self.inverse_dynamics(pose, np.zeros(6), np.zeros(6))

    # ------------------------------------------------------------------ state
    def state(self, pose: Pose, twist: ArrayLike | None = None) -> NDArray[np.float64]:
        """Packed state x (13,) = [t, quaternion (w, x, y, z), ω (base frame), ṫ]."""
        v = np.zeros(6) if twist is None else _check_vec("twist", twist, 6)
        q = quat_wxyz_from_matrix(pose.rotation)
        return np.concatenate([pose.position, q, v])

    def unpack(self, x: ArrayLike) -> tuple[Pose, NDArray[np.float64]]:
        """(pose, twist [ω, ṫ]) of a packed state (13,)."""
        x = _check_vec("state", x, 13)
        return Pose(x[:3], matrix_from_quat_wxyz(x[3:7])), x[7:13].copy()

    def rhs(self, t: float, x: ArrayLike, forces: ArrayLike) -> NDArray[np.float64]:
        """dx/dt (13,) under drive forces F (6,) N, for ``solve_ivp``.

        ṫ, q̇ = ½ [0, ω] ⊗ q (ω in the base frame), [ω̇, ẗ] from :meth:`forward_dynamics`.
        The quaternion need not be exactly unit: A is built from q/|q|.

        Raises
        ------
        StateError
            Wrong shape or non-finite state or forces.
        WorkspaceError
            A rod cannot reach its joint (the state left the workspace).
        """
        x = np.asarray(x, dtype=float)
        F = np.asarray(forces, dtype=float)
        if x.shape != (13,) or F.shape != (6,):
            raise StateError(f"rhs expects x (13,) and forces (6,), got {x.shape} and {F.shape}")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(F))):
            raise StateError(f"rhs got a non-finite state or force at t = {t} s")
        qu = x[3:7]
        w = x[7:10]
        R = _quat_matrix(qu)
        acc = self._accel(x[:3], R, w, x[10:13], F)
        dq = np.empty(4)
        dq[0] = -0.5 * (w @ qu[1:])
        dq[1:] = 0.5 * (qu[0] * w + _cross3(w, qu[1:]))
        out = np.empty(13)
        out[:3] = x[10:13]
        out[3:7] = dq
        out[7:] = acc
        return out

    # ------------------------------------------------------------------ energies
    def kinetic_energy(self, x: ArrayLike) -> float:
        """T = ½ M |ṫ|² + ½ ωᵀ I_w ω, J."""
        pose, v = self.unpack(x)
        Iw = self._inertia_world(pose.rotation)
        return float(0.5 * self.mass * v[3:] @ v[3:] + 0.5 * v[:3] @ Iw @ v[:3])

    def potential_energy(self, x: ArrayLike) -> float:
        """P = M g Z_C, J (rods and drives are massless)."""
        return float(self.mass * self.g * np.asarray(x, dtype=float)[2])

    def energies(self, x: ArrayLike) -> dict[str, float]:
        """{"kinetic", "potential", "total"} in J."""
        T, P = self.kinetic_energy(x), self.potential_energy(x)
        return {"kinetic": T, "potential": P, "total": T + P}

    def drive_rates(self, x: ArrayLike) -> NDArray[np.float64]:
        """Δl̇ (6,) m/s = K v."""
        pose, v = self.unpack(x)
        return self.jacobian(pose) @ v

    def input_power(self, x: ArrayLike, forces: ArrayLike) -> float:
        """Power of the drives Fᵀ Δl̇, W (= d(T + P)/dt, spec §9.2)."""
        return float(_check_vec("forces", forces, 6) @ self.drive_rates(x))

    # ------------------------------------------------------------------ coordinates q
    @staticmethod
    def pose_from_coordinates(q: ArrayLike) -> Pose:
        """Pose of q = (X_C, Y_C, Z_C, γ, β, α) (m, rad; spec §1.1)."""
        q = _check_vec("q", q, 6)
        return Pose(q[:3], rotation_xyz(q[3:]))

    def coordinates(self, x: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(q, q̇) (6,), (6,) of a packed state; θ̇ = E(θ)⁻¹ ω (valid for |β| < π/2)."""
        x = _check_vec("state", x, 13)
        R = _quat_matrix(x[3:7])
        th = angles_xyz(R)
        thd = np.linalg.solve(rate_matrix(th), x[7:10])
        return np.concatenate([x[:3], th]), np.concatenate([x[10:13], thd])

    def state_from_coordinates(self, q: ArrayLike, qd: ArrayLike | None = None):
        """Packed state (13,) from q and q̇ (default 0): ω = E(θ) θ̇."""
        q = _check_vec("q", q, 6)
        qd = np.zeros(6) if qd is None else _check_vec("qd", qd, 6)
        w = rate_matrix(q[3:]) @ qd[3:]
        return self.state(self.pose_from_coordinates(q), np.concatenate([w, qd[:3]]))

    def coordinate_jacobian(self, q: ArrayLike) -> NDArray[np.float64]:
        """J_q (6, 6) with Δl̇ = J_q q̇ (spec §3): J_q = K [[0, E], [I, 0]]."""
        q = _check_vec("q", q, 6)
        K = self.jacobian(self.pose_from_coordinates(q))
        return np.concatenate([K[:, 3:], K[:, :3] @ rate_matrix(q[3:])], axis=1)

    def mass_matrix_q(self, q: ArrayLike) -> NDArray[np.float64]:
        """M_q (6, 6) = blockdiag(M I₃, Eᵀ I_w E) of the Lagrange form (spec §5)."""
        q = _check_vec("q", q, 6)
        R = rotation_xyz(q[3:])
        E = rate_matrix(q[3:])
        Mq = np.zeros((6, 6))
        Mq[:3, :3] = self.mass * np.eye(3)
        Mq[3:, 3:] = E.T @ self._inertia_world(R) @ E
        return Mq

    def forward_dynamics_q(self, q: ArrayLike, qd: ArrayLike, forces: ArrayLike):
        """q̈ (6,) under drive forces: θ̈ = E⁻¹(ω̇ − Ė θ̇) (spec §5)."""
        q = _check_vec("q", q, 6)
        qd = _check_vec("qd", qd, 6)
        F = _check_vec("forces", forces, 6)
        th, thd = q[3:], qd[3:]
        E = rate_matrix(th)
        R = rotation_xyz(th)
        a = self._accel(q[:3], R, E @ thd, qd[:3], F)
        thdd = np.linalg.solve(E, a[:3] - rate_matrix_dot(th, thd) @ thd)
        return np.concatenate([a[3:], thdd])

    def inverse_dynamics_q(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike):
        """Drive forces (6,) N giving q̈ (spec §7): ω̇* = E θ̈ + Ė θ̇, F = K⁻ᵀ W.

        Equal to J_q⁻ᵀ (M_q q̈ + C q̇ + G).
        """
        q = _check_vec("q", q, 6)
        qd = _check_vec("qd", qd, 6)
        qdd = _check_vec("qdd", qdd, 6)
        th, thd = q[3:], qd[3:]
        E = rate_matrix(th)
        R = rotation_xyz(th)
        wd = E @ qdd[3:] + rate_matrix_dot(th, thd) @ thd
        return self._inverse(q[:3], R, E @ thd, np.concatenate([wd, qdd[:3]]))

    # ------------------------------------------------------------------ reporting
    def rod_tilt_of_state(self, x: ArrayLike) -> NDArray[np.float64]:
        """:meth:`rod_tilt` (6,) rad of a packed state (13,); π/2 where a rod cannot reach."""
        x = np.asarray(x, dtype=float)
        R = _quat_matrix(x[3:7])
        w = self._p @ R.T + x[:3] - self._b
        ew = (w * self._e).sum(axis=1)
        D = self._c2 - ((w * w).sum(axis=1) - ew * ew)
        return np.arccos(np.clip(np.sqrt(np.maximum(D, 0.0)) / self._c, -1.0, 1.0))

    def rod_tilt(self, pose: Pose) -> NDArray[np.float64]:
        """Angle between each rod and its drive axis, rad (…, 6); π/2 is the leg singularity."""
        st = self._state(pose.position, pose.rotation)
        ue = np.einsum("...ki,ki->...k", st.unit_vectors, self._legs.axes)
        return np.arccos(np.clip(ue, -1.0, 1.0))


# --------------------------------------------------------------------------- planar model
@dataclass(frozen=True)
class Liu321Dimensions:
    """The dimensions a, b, e, h, m, n, d, c (m) of a 3-2-1 layout (spec §1.2–§1.3)."""

    a: float
    b: float
    e: float
    h: float
    m: float
    n: float
    d: float
    c: float

    @classmethod
    def from_platform(cls, platform: Platform) -> Liu321Dimensions:
        """Read the dimensions from a platform laid out as in spec §1.3; GeometryError if not."""
        legs = platform.legs
        if not isinstance(legs, PSSLegs):
            raise GeometryError(f"platform {platform.name!r} does not have PSS legs")
        p = platform.platform_points
        a, e, b = -p[0, 0], p[2, 0], -p[1, 1]
        d, m, h, n = p[3, 0], p[3, 1], -p[3, 2], -p[5, 1]
        c = float(legs.rod_lengths[0])
        dims = cls(*(float(v) for v in (a, b, e, h, m, n, d, c)))
        ref = dims.platform_points()
        axes = np.array([[1, 0, 0], [0, 1, 0], [0, 1, 0], [0, 0, 1], [0, 0, 1], [0, 0, 1.0]])
        err = np.abs(p - ref).max()
        if (
            err > 1e-12
            or np.abs(legs.axes - axes).max() > 1e-12
            or np.ptp(legs.rod_lengths) > 1e-15
            or np.abs(platform.base_points - (ref - c * axes)).max() > 1e-12
        ):
            raise GeometryError(
                f"platform {platform.name!r} is not a 3-2-1 layout of liu321.md §1.3 (joint "
                f"points differ by {err:.3e} m, or axes / rod lengths / slider hinges differ)"
            )
        return dims

    def platform_points(self) -> NDArray[np.float64]:
        """B_i in body coordinates (6, 3), m (spec §1.3 table)."""
        a, b, e, h, m, n, d = self.a, self.b, self.e, self.h, self.m, self.n, self.d
        return np.array(
            [[-a, 0, 0], [-e, -b, 0], [e, -b, 0], [d, m, -h], [-d, m, -h], [0, -n, -h]],
            dtype=float,
        )

    def platform(
        self,
        *,
        mass: float = 4.0,
        inertia: ArrayLike | None = None,
        g: float = 9.81,
        name: str = "liu321-custom",
    ) -> Platform:
        """A 3-2-1 :class:`~hexadyn.Platform` with these dimensions (slider hinges
        C_i⁰ = B_i − c e_i, home q = 0). Default inertia: the uniform cuboid 2a × 2b × 2h of
        ``mass`` (assumption A5).

        Examples
        --------
        >>> import dataclasses
        >>> import hexadyn as hd
        >>> dims = Liu321Dimensions.from_platform(hd.preset("liu2012"))
        >>> plat = dataclasses.replace(dims, d=0.38).platform()   # spec §9.6 variant
        """
        axes = np.array([[1, 0, 0], [0, 1, 0], [0, 1, 0], [0, 0, 1], [0, 0, 1], [0, 0, 1.0]])
        p = self.platform_points()
        if inertia is None:
            a, b, h = self.a, self.b, self.h
            inertia = mass / 3 * np.array([b * b + h * h, a * a + h * h, a * a + b * b])
        return Platform.from_points(
            p - self.c * axes,
            p,
            legs=PSSLegs(axes, self.c),
            home=Pose.identity(),
            name=name,
            description=f"3-2-1 PSS platform {self}",
            params={"rigid_body": {"mass": mass, "inertia": np.asarray(inertia), "g": g}},
        )


#: S (6, 3): drive forces F = S u from the pair sums u = (F_23, F_45, F_6) (spec §6)
PLANAR_SELECTION = np.array(
    [[0, 0, 0], [0.5, 0, 0], [0.5, 0, 0], [0, 0.5, 0], [0, 0.5, 0], [0, 0, 1.0]]
)
PLANAR_LABELS = ("Y", "Z", "gamma")
PLANAR_UNITS = ("m", "m", "rad")


class PlanarModel:
    """The simplified planar model (liu321.md §6; the paper's eqs. 40–42, corrected).

    q_p = (Y_C, Z_C, γ) (m, m, rad) with α = β = X_C = 0, inputs u = (F_23, F_45, F_6) (N,
    pair sums, F_1 = 0):

        M Ÿ = Q_Y,  M Z̈ = Q_Z − M g,  J_x γ̈ = Q_γ,  (Q_Y, Q_Z, Q_γ) = B(q_p) u.

    State x = [Y, Z, γ, Ẏ, Ż, γ̇] (6).

    Parameters
    ----------
    platform : Platform
        A 3-2-1 layout (spec §1.3), e.g. ``hd.preset("liu2012")``.
    mass, inertia, g : optional
        As for :class:`OrthogonalModel`; the planar model uses M and J_x = I[0, 0].
    """

    labels = PLANAR_LABELS
    units = PLANAR_UNITS

    def __init__(self, platform: Platform, *, mass=None, inertia=None, g=None) -> None:
        self.platform = platform
        self.dims = Liu321Dimensions.from_platform(platform)
        self.mass, I3, self.g = _rigid_body_params(platform, mass, inertia, g)
        self.inertia = I3
        self.J_x = float(I3[0, 0])
        self._Mdiag = np.array([self.mass, self.mass, self.J_x])

    def with_params(self, **changes: Any) -> PlanarModel:
        """A copy with changed ``mass``, ``inertia`` or ``g``."""
        kw = {"mass": self.mass, "inertia": self.inertia, "g": self.g} | changes
        return PlanarModel(self.platform, **kw)

    @property
    def mass_matrix(self) -> NDArray[np.float64]:
        """diag(M, M, J_x) (kg, kg, kg m²) — the paper prints M in the last entry (S9)."""
        return np.diag(self._Mdiag)

    def offsets(self, qp: ArrayLike) -> tuple[float, float, float]:
        """Rod offsets (MY, NY, BZ), m (spec §6)."""
        Y, Z, g = _check_vec("q_p", qp, 3)
        D = self.dims
        cg, sg = np.cos(g), np.sin(g)
        MY = D.m - D.m * cg - D.h * sg - Y
        NY = D.n - D.n * cg + D.h * sg + Y
        BZ = Z - D.b * sg
        return MY, NY, BZ

    def input_matrix(self, qp: ArrayLike) -> NDArray[np.float64]:
        """B(q_p) (3, 3): (Q_Y, Q_Z, Q_γ) = B u (spec §6; = rows Y, Z, γ of J_qᵀ S).

        Raises
        ------
        WorkspaceError
            A rod offset reaches the rod length c (rod perpendicular to its drive).
        """
        qp = _check_vec("q_p", qp, 3)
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
        """The paper's matrix form: B at γ = 0 whatever q_p's γ (spec §6; exact only at γ = 0)."""
        qp = _check_vec("q_p", qp, 3)
        return self.input_matrix([qp[0], qp[1], 0.0])

    def forward_dynamics(self, qp: ArrayLike, qpd: ArrayLike, u: ArrayLike):
        """q̈_p (3,) = diag(M, M, J_x)⁻¹ (B u − (0, M g, 0))."""
        u = _check_vec("u", u, 3)
        _check_vec("qpd", qpd, 3)
        Q = self.input_matrix(qp) @ u
        Q[1] -= self.mass * self.g
        return Q / self._Mdiag

    def inverse_dynamics(self, qp: ArrayLike, qpd: ArrayLike, qpdd: ArrayLike):
        """Pair sums u (3,) N giving q̈_p: u = B⁻¹ (diag(M, M, J_x) q̈_p + (0, M g, 0)) (§7)."""
        a = _check_vec("qpdd", qpdd, 3)
        _check_vec("qpd", qpd, 3)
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
        x = _check_vec("state", x, 6)
        T = 0.5 * float(self._Mdiag @ x[3:] ** 2)
        P = self.mass * self.g * float(x[1])
        return {"kinetic": T, "potential": P, "total": T + P}

    @staticmethod
    def drive_forces(u: ArrayLike) -> NDArray[np.float64]:
        """F (6,) = S u: F_1 = 0, F_2 = F_3 = F_23/2, F_4 = F_5 = F_45/2, F_6."""
        return PLANAR_SELECTION @ _check_vec("u", u, 3)

    @staticmethod
    def embed(qp: ArrayLike, qpd: ArrayLike | None = None) -> tuple[NDArray, NDArray]:
        """Full coordinates (q, q̇) (6,) of a planar state (X = β = α = 0)."""
        qp = _check_vec("q_p", qp, 3)
        qpd = np.zeros(3) if qpd is None else _check_vec("qpd", qpd, 3)
        q = np.array([0.0, qp[0], qp[1], qp[2], 0.0, 0.0])
        qd = np.array([0.0, qpd[0], qpd[1], qpd[2], 0.0, 0.0])
        return q, qd


# --------------------------------------------------------------------------- §9.5 finding
@dataclass(frozen=True)
class OutOfPlaneGrowth:
    """Out-of-plane instability of the planar controller on the full plant (spec §9.5).

    Attributes
    ----------
    eigenvalues : (6,) complex
        Eigenvalues of the (X, β, α) block of the linearised closed loop about home, 1/s.
    growth_rates : (3,) float
        The positive real eigenvalues, descending (lateral/pitch, yaw, pitch/lateral), 1/s.
    lateral_estimate, yaw_estimate : float
        Closed forms √(g/c) and n √(M g / (c J_z)) of spec §6, 1/s.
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
            f"planar controller on the full 6-DOF plant (liu321.md §9.5): out-of-plane "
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
    """Linearise the planar computed-torque law on the full plant about home (spec §9.5).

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
    "COORDINATE_LABELS",
    "COORDINATE_UNITS",
    "Liu321Dimensions",
    "OrthogonalModel",
    "OutOfPlaneGrowth",
    "PLANAR_SELECTION",
    "PlanarModel",
    "angles_xyz",
    "out_of_plane_growth_rates",
    "rate_matrix",
    "rate_matrix_dot",
    "rotation_xyz",
]
