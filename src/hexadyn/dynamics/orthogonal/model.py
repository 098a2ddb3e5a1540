"""The 6-DOF model of the orthogonal 3-2-1 PSS platform (docs/orthogonal.md §4).

::

    drive i: slider C_i = C_i⁰ + Δl_i e_i ──(massless rod, length c)── B_i = t + A r_i
    F_i > 0 pushes slider i towards +e_i; rod i acts on the platform at B_i with
        f_i = F_i u_i / (u_i · e_i)

:class:`OrthogonalModel` is the full rigid platform (mass M, central inertia I) under six
drive forces, with massless rods and drives: Newton–Euler in the base frame,
M ẗ = Σ f_i − M g e_z, I_w ω̇ + ω × I_w ω = Σ q_i × f_i, I_w = A I Aᵀ, the wrench Kᵀ F with K
the actuator Jacobian in the twist [ω, ṫ]. State x = [t (3), quaternion wxyz (4), ω (3), ṫ
(3)] (13), ω in the base frame, as for the Stewart model. It also works in the paper's
generalised coordinates q = (X_C, Y_C, Z_C, γ, β, α), A = Rx(γ) Ry(β) Rz(α) ([L12] (17)),
for the controllers of :mod:`hexadyn.control.liu321`. Every equation is a kernel of
:mod:`hexadyn.dynamics.orthogonal.kernels`; this module checks inputs and turns the kernels'
status codes into hexadyn errors.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hexadyn.dynamics.orthogonal.kernels as k
from hexadyn.dynamics.orthogonal.dimensions import gravity_vector, rigid_body_params
from hexadyn.dynamics.orthogonal.kernels import DET_SINGULAR, OrthogonalData
from hexadyn.errors import (
    GeometryError,
    HexadynError,
    ParameterError,
    SingularityError,
    StateError,
    WorkspaceError,
)
from hexadyn.geometry.platform import Platform
from hexadyn.legs import PSSLegs
from hexadyn.pose import Pose
from hexadyn.rotations import matrix_from_quat_wxyz, quat_wxyz_from_matrix

#: names and units of the generalised coordinates q = (X_C, Y_C, Z_C, γ, β, α)
COORDINATE_LABELS = ("X", "Y", "Z", "gamma", "beta", "alpha")
COORDINATE_UNITS = ("m", "m", "m", "rad", "rad", "rad")


def check_vector(name: str, v: ArrayLike, n: int) -> NDArray[np.float64]:
    """``v`` as a finite, contiguous float array of shape (n,); StateError otherwise."""
    a = np.asarray(v, dtype=float)
    if a.shape == (n,) and math.isfinite(a.sum()):  # fast path (a finite sum: all finite)
        return np.ascontiguousarray(a)
    if a.shape != (n,):
        raise StateError(f"{name} must have shape ({n},), got {a.shape}")
    if not np.all(np.isfinite(a)):
        i = int(np.flatnonzero(~np.isfinite(a))[0])
        raise StateError(f"{name}[{i}] = {a[i]} is not finite")
    return np.ascontiguousarray(a)


# --------------------------------------------------------------------------- angle helpers
def rotation_xyz(theta: ArrayLike) -> NDArray[np.float64]:
    """A = Rx(γ) Ry(β) Rz(α) (3, 3) of θ = (γ, β, α) (3,), rad."""
    R = np.empty((3, 3))
    k.rotation_xyz(check_vector("theta", theta, 3), R)
    return R


def rate_matrix(theta: ArrayLike) -> NDArray[np.float64]:
    """E(θ) (3, 3) with ω_base = E θ̇ for θ = (γ, β, α) ([L12] (24));
    E = [[1, 0, sβ], [0, cγ, −sγ cβ], [0, sγ, cγ cβ]], singular at β = ±π/2."""
    E = np.empty((3, 3))
    k.rate_matrix(check_vector("theta", theta, 3), E)
    return E


def rate_matrix_dot(theta: ArrayLike, theta_dot: ArrayLike) -> NDArray[np.float64]:
    """dE/dt (3, 3) for :func:`rate_matrix`, θ and θ̇ (3,)."""
    Ed = np.empty((3, 3))
    k.rate_matrix_dot(check_vector("theta", theta, 3), check_vector("theta_dot", theta_dot, 3), Ed)
    return Ed


def angles_xyz(R: ArrayLike) -> NDArray[np.float64]:
    """(γ, β, α) of A = Rx(γ) Ry(β) Rz(α), (..., 3, 3) → (..., 3), with |β| ≤ π/2.

    From a_13 = sin β, a_11 = cβ cα, a_12 = −cβ sα, a_23 = −sγ cβ, a_33 = cγ cβ.
    """
    R = np.asarray(R, dtype=float)
    if R.shape[-2:] != (3, 3):
        raise StateError(f"rotation matrices must have shape (..., 3, 3), got {R.shape}")
    Rs = np.ascontiguousarray(R.reshape(-1, 3, 3))
    out = np.empty((Rs.shape[0], 3))
    k.angles_xyz(Rs, out)
    return out.reshape(R.shape[:-2] + (3,))


# --------------------------------------------------------------------------- 6-DOF model
class OrthogonalModel:
    """Rigid platform on six PSS legs with massless rods and drives (docs/orthogonal.md §4).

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
    gravity : array_like (3,), optional
        The gravity vector γ in the base frame, m/s² (instead of g; a tilted base), or the
        ``[rigid_body] gravity`` of the file. ``g`` is then |γ|.

    Notes
    -----
    Twist v = [ω, ṫ] (ω in the base frame, rad/s; ṫ in m/s); acceleration [ω̇, ẗ]; drive
    forces F (6,) in N along e_i. Actuator Jacobian K (6, 6) with Δl̇ = K v, rows
    [(q_i × a_i)ᵀ, a_iᵀ], a_i = u_i / (u_i · e_i). Virtual work gives the wrench on the
    platform about its centre of mass, [moment; force] = Kᵀ F. ``data`` holds the numbers
    the kernels read (:class:`~hexadyn.dynamics.orthogonal.kernels.OrthogonalData`).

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
        gravity: ArrayLike | None = None,
    ) -> None:
        if not isinstance(platform, Platform):
            raise GeometryError(f"expected a hexadyn.Platform, got {type(platform).__name__}")
        if not isinstance(platform.legs, PSSLegs):
            raise GeometryError(
                f"OrthogonalModel needs PSS legs (slider + rod); platform {platform.name!r} has "
                f"{platform.legs.kind!r} legs"
            )
        self.platform = platform
        self.mass, self.inertia, self.g = rigid_body_params(platform, mass, inertia, g)
        self.gravity = gravity_vector(platform, self.g, g, gravity)
        self.g = float(np.linalg.norm(self.gravity))
        self.data = OrthogonalData(
            base_points=platform.base_points,
            platform_points=platform.platform_points,
            axes=platform.legs.axes,
            rod_lengths=np.broadcast_to(np.asarray(platform.legs.rod_lengths, float), (6,)),
            mass=self.mass,
            gravity=self.gravity,
            inertia=self.inertia,
        )
        self._packed = self.data.pack()

    def with_params(self, **changes: Any) -> OrthogonalModel:
        """A copy with changed ``mass``, ``inertia``, ``g`` (γ's direction kept) or
        ``gravity``."""
        bad = set(changes) - {"mass", "inertia", "g", "gravity"}
        if bad:
            raise ParameterError(
                f"unknown parameter(s) {sorted(bad)}; expected mass, inertia, g, gravity"
            )
        gravity = self.gravity
        if "g" in changes and "gravity" not in changes:
            unit = gravity / self.g if self.g > 0 else np.array([0.0, 0.0, -1.0])
            gravity = float(changes.pop("g")) * unit
        kw = {"mass": self.mass, "inertia": self.inertia, "gravity": gravity} | changes
        return OrthogonalModel(self.platform, **kw)

    def __repr__(self) -> str:
        return (
            f"OrthogonalModel({self.platform.name!r}, M = {self.mass:g} kg, "
            f"I = diag({', '.join(f'{v:.6g}' for v in np.diag(self.inertia))}) kg m², "
            f"g = {self.g:g} m/s²)"
        )

    # ------------------------------------------------------------------ errors
    @staticmethod
    def _raise(status: int, t: float | None = None, det: float = 0.0) -> None:
        """The hexadyn error of a kernel status code."""
        at = "" if t is None else f" at t = {t} s"
        if status == k.BAD_SHAPE:
            raise StateError("rhs expects x (13,) and forces (6,)")
        if status == k.NOT_FINITE:
            raise StateError(f"rhs got a non-finite state or force{at}")
        if status == k.ZERO_QUATERNION:
            raise StateError(f"the state's quaternion is zero{at}")
        if status == k.SINGULAR:
            raise SingularityError(
                f"inverse dynamics at a direct (type-II) singularity: |det K| = {det:.3e} "
                f"<= {DET_SINGULAR:.0e} (at home |det K| = 4de(m + n) = 0.0603 for liu2012)"
            )
        if status == k.GIMBAL_LOCK:
            raise SingularityError(
                f"the angles (gamma, beta, alpha) are singular at beta = ±pi/2 (E(theta) "
                f"not invertible){at}"
            )
        raise WorkspaceError(
            f"pose outside the workspace: rod {status} cannot reach its platform joint (rod "
            f"perpendicular to drive {status}, a leg singularity){at}"
        )

    @staticmethod
    def _pose_arrays(pose: Pose) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        t = np.ascontiguousarray(pose.position, dtype=float)
        R = np.ascontiguousarray(pose.rotation, dtype=float)
        if t.shape != (3,) or R.shape != (3, 3):
            raise StateError(f"expected a single pose, got position shape {t.shape}")
        return t, R

    # ------------------------------------------------------------------ kinematics, wrench
    def jacobian(self, pose: Pose) -> NDArray[np.float64]:
        """K (6, 6): Δl̇ = K [ω; ṫ] (docs/orthogonal.md §3)."""
        K = np.empty((6, 6))
        st = k.jacobian(*self._pose_arrays(pose), self._packed, K)
        if st:
            self._raise(st)
        return K

    def wrench(self, pose: Pose, forces: ArrayLike) -> NDArray[np.float64]:
        """[moment about the COM; force] (6,), base frame, N m and N: Kᵀ F."""
        F = check_vector("forces", forces, 6)
        W = np.empty(6)
        st = k.wrench(*self._pose_arrays(pose), F, self._packed, W)
        if st:
            self._raise(st)
        return W

    def forward_dynamics(self, pose: Pose, twist: ArrayLike, forces: ArrayLike):
        """[ω̇, ẗ] (6,), base frame (rad/s², m/s²), under drive forces F (6,) N.

        M ẗ = Σ f_i − M g e_z,  I_w ω̇ + ω × I_w ω = Σ q_i × f_i,  with [Σ q×f; Σ f] = Kᵀ F.
        """
        v = check_vector("twist", twist, 6)
        F = check_vector("forces", forces, 6)
        acc = np.empty(6)
        st = k.forward_dynamics(*self._pose_arrays(pose), v, F, self._packed, acc)
        if st:
            self._raise(st)
        return acc

    def inverse_dynamics(self, pose: Pose, twist: ArrayLike, accel: ArrayLike):
        """Drive forces F (6,) N that give the acceleration ``accel`` = [ω̇, ẗ].

        F = K⁻ᵀ [I_w ω̇ + ω × I_w ω; M (ẗ + g e_z)].

        Raises
        ------
        SingularityError
            At a direct (type-II) singularity, where K is not invertible.
        """
        v = check_vector("twist", twist, 6)
        a = check_vector("accel", accel, 6)
        F, det = np.empty(6), np.empty(1)
        st = k.inverse_dynamics(*self._pose_arrays(pose), v, a, self._packed, F, det)
        if st:
            self._raise(st, det=float(det[0]))
        return F

    def equilibrium_forces(self, pose: Pose) -> NDArray[np.float64]:
        """Static drive forces (6,) N holding the platform at rest at ``pose``.

        At home: F_1 = F_2 = F_3 = 0, F_4 = F_5 = nMg / (2(m + n)), F_6 = mMg / (m + n).
        """
        return self.inverse_dynamics(pose, np.zeros(6), np.zeros(6))

    # ------------------------------------------------------------------ state
    def state(self, pose: Pose, twist: ArrayLike | None = None) -> NDArray[np.float64]:
        """Packed state x (13,) = [t, quaternion (w, x, y, z), ω (base frame), ṫ]."""
        v = np.zeros(6) if twist is None else check_vector("twist", twist, 6)
        q = quat_wxyz_from_matrix(pose.rotation)
        return np.concatenate([pose.position, q, v])

    def unpack(self, x: ArrayLike) -> tuple[Pose, NDArray[np.float64]]:
        """(pose, twist [ω, ṫ]) of a packed state (13,)."""
        x = check_vector("state", x, 13)
        return Pose(x[:3], matrix_from_quat_wxyz(x[3:7])), x[7:13].copy()

    def rhs(self, t: float, x: ArrayLike, forces: ArrayLike) -> NDArray[np.float64]:
        """dx/dt (13,) under drive forces F (6,) N, for ``solve_ivp``.

        ṫ, q̇ = ½ [0, ω] ⊗ q (ω in the base frame), [ω̇, ẗ] from :meth:`forward_dynamics`.
        The quaternion need not be exactly unit: A is built from q/|q|.

        Raises
        ------
        StateError
            Wrong shape or non-finite state or forces, or a zero quaternion.
        WorkspaceError
            A rod cannot reach its joint (the state left the workspace).
        """
        x = np.ascontiguousarray(x, dtype=float)
        F = np.ascontiguousarray(forces, dtype=float)
        if x.ndim != 1 or F.ndim != 1:
            raise StateError(f"rhs expects x (13,) and forces (6,), got {x.shape} and {F.shape}")
        dx = np.empty(13)
        st = k.rhs(x, F, self._packed, dx)
        if st:
            self._raise(st, t)
        return dx

    def rhs_batch(self, X: ArrayLike, forces: ArrayLike) -> NDArray[np.float64]:
        """dx/dt (N, 13) for states X (N, 13) and forces (N, 6) or (6,)."""
        X = np.ascontiguousarray(X, dtype=float)
        if X.ndim != 2 or X.shape[1] != 13:
            raise StateError(f"X must have shape (N, 13), got {X.shape}")
        F = np.ascontiguousarray(np.broadcast_to(np.asarray(forces, dtype=float), (X.shape[0], 6)))
        DX = np.empty_like(X)
        status = np.empty(X.shape[0], dtype=np.int64)
        k.rhs_batch(X, F, self._packed, DX, status)
        bad = np.flatnonzero(status)
        if bad.size:
            row = int(bad[0])
            try:
                self._raise(int(status[row]))
            except HexadynError as exc:
                raise type(exc)(f"row {row} of the batch: {exc}") from exc
        return DX

    # ------------------------------------------------------------------ energies
    def energies(self, x: ArrayLike) -> dict[str, float]:
        """{"kinetic", "potential", "total"} in J: T = ½ M |ṫ|² + ½ ωᵀ I_w ω,
        P = M g Z_C (rods and drives are massless)."""
        out = np.empty(2)
        st = k.energies(check_vector("state", x, 13), self._packed, out)
        if st:
            self._raise(st)
        T, P = float(out[0]), float(out[1])
        return {"kinetic": T, "potential": P, "total": T + P}

    def kinetic_energy(self, x: ArrayLike) -> float:
        """T = ½ M |ṫ|² + ½ ωᵀ I_w ω, J."""
        return self.energies(x)["kinetic"]

    def potential_energy(self, x: ArrayLike) -> float:
        """P = M g Z_C, J."""
        return self.energies(x)["potential"]

    def drive_rates(self, x: ArrayLike) -> NDArray[np.float64]:
        """Δl̇ (6,) m/s = K v of a packed state (13,)."""
        out = np.empty(6)
        st = k.drive_rates(check_vector("state", x, 13), self._packed, out)
        if st:
            self._raise(st)
        return out

    def input_power(self, x: ArrayLike, forces: ArrayLike) -> float:
        """Power of the drives Fᵀ Δl̇, W (= d(T + P)/dt)."""
        return float(check_vector("forces", forces, 6) @ self.drive_rates(x))

    # ------------------------------------------------------------------ coordinates q
    @staticmethod
    def pose_from_coordinates(q: ArrayLike) -> Pose:
        """Pose of q = (X_C, Y_C, Z_C, γ, β, α) (m, rad)."""
        q = check_vector("q", q, 6)
        return Pose(q[:3], rotation_xyz(q[3:]))

    def coordinates(self, x: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(q, q̇) (6,), (6,) of a packed state; θ̇ = E(θ)⁻¹ ω (valid for |β| < π/2)."""
        q, qd = np.empty(6), np.empty(6)
        st = k.coordinates(check_vector("state", x, 13), q, qd)
        if st:
            self._raise(st)
        return q, qd

    def state_from_coordinates(self, q: ArrayLike, qd: ArrayLike | None = None):
        """Packed state (13,) from q and q̇ (default 0): ω = E(θ) θ̇."""
        q = check_vector("q", q, 6)
        qd = np.zeros(6) if qd is None else check_vector("qd", qd, 6)
        w = rate_matrix(q[3:]) @ qd[3:]
        return self.state(self.pose_from_coordinates(q), np.concatenate([w, qd[:3]]))

    def coordinate_jacobian(self, q: ArrayLike) -> NDArray[np.float64]:
        """J_q (6, 6) with Δl̇ = J_q q̇: J_q = K [[0, E], [I, 0]]."""
        J = np.empty((6, 6))
        st = k.coordinate_jacobian(check_vector("q", q, 6), self._packed, J)
        if st:
            self._raise(st)
        return J

    def mass_matrix_q(self, q: ArrayLike) -> NDArray[np.float64]:
        """M_q (6, 6) = blockdiag(M I₃, Eᵀ I_w E) of the Lagrange form."""
        Mq = np.empty((6, 6))
        k.mass_matrix_q(check_vector("q", q, 6), self._packed, Mq)
        return Mq

    def forward_dynamics_q(self, q: ArrayLike, qd: ArrayLike, forces: ArrayLike):
        """q̈ (6,) under drive forces (6,) N: θ̈ = E⁻¹(ω̇ − Ė θ̇)."""
        qdd = np.empty(6)
        st = k.forward_dynamics_q(
            check_vector("q", q, 6),
            check_vector("qd", qd, 6),
            check_vector("forces", forces, 6),
            self._packed,
            qdd,
        )
        if st:
            self._raise(st)
        return qdd

    def inverse_dynamics_q(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike):
        """Drive forces (6,) N giving q̈: ω̇* = E θ̈ + Ė θ̇, F = K⁻ᵀ W.

        Equal to J_q⁻ᵀ (M_q q̈ + C q̇ + G).
        """
        F, det = np.empty(6), np.empty(1)
        st = k.inverse_dynamics_q(
            check_vector("q", q, 6),
            check_vector("qd", qd, 6),
            check_vector("qdd", qdd, 6),
            self._packed,
            F,
            det,
        )
        if st:
            self._raise(st, det=float(det[0]))
        return F

    # ------------------------------------------------------------------ reporting
    def rod_tilt_of_state(self, x: ArrayLike) -> NDArray[np.float64]:
        """:meth:`rod_tilt` (6,) rad of a packed state (13,); π/2 where a rod cannot reach."""
        out = np.empty(6)
        if k.rod_tilts(np.ascontiguousarray(x, dtype=float), self._packed, out) < 0:
            self._raise(k.ZERO_QUATERNION)
        return out

    def rod_tilt(self, pose: Pose) -> NDArray[np.float64]:
        """Angle between each rod and its drive axis, rad (…, 6); π/2 is the leg singularity.

        Raises
        ------
        WorkspaceError
            A rod cannot reach its platform joint.
        """
        t = np.asarray(pose.position, dtype=float)
        T = np.ascontiguousarray(t.reshape(-1, 3))
        Rs = np.ascontiguousarray(np.asarray(pose.rotation, dtype=float).reshape(-1, 3, 3))
        out = np.empty((T.shape[0], 6))
        for j in range(T.shape[0]):
            st = k.rod_tilts_at(T[j], Rs[j], self._packed, out[j])
            if st:
                self._raise(st)
        return out.reshape(t.shape[:-1] + (6,))


__all__ = [
    "COORDINATE_LABELS",
    "COORDINATE_UNITS",
    "DET_SINGULAR",
    "OrthogonalModel",
    "angles_xyz",
    "check_vector",
    "rate_matrix",
    "rate_matrix_dot",
    "rotation_xyz",
]
