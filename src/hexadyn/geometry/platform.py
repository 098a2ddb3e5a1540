"""The mechanism's geometry: :class:`Platform`, an immutable description of six legs.

::

    base frame {B}: origin at the base centre, z up      platform frame {P}: at the COM
         b_i  base joint (base frame)                         p_i  platform joint ({P})
    leg i joins b_i to t + R p_i; its actuator coordinate is the leg length (UPS legs) or
    the slider displacement (PSS legs, see :mod:`hexadyn.legs.pss`).

Build a platform from explicit joint points (:meth:`Platform.from_points`), from the
papers' radial description (:meth:`Platform.from_radial`, [Y08] eqs. 1–2, Fig. 1), from
a TOML file (:meth:`Platform.from_toml`) or by preset name (:func:`hexadyn.preset`). The
workspace limits (strokes, joint angles, reach, singularity) of a pose are the methods of
:mod:`hexadyn.geometry.workspace_limits`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.errors import (
    ConfigError,
    GeometryError,
    HexadynError,
    KinematicsError,
    WorkspaceError,
)
from hexadyn.geometry import files
from hexadyn.geometry.workspace_limits import Violation, WorkspaceLimitsMixin
from hexadyn.kinematics import fk as fkin
from hexadyn.kinematics import ik as kin
from hexadyn.kinematics import workspace as ws
from hexadyn.legs import LegSet, PSSLegs, UPSLegs
from hexadyn.pose import Pose

__all__ = ["Platform", "Violation", "platform_from_dict"]


def _points(name: str, value: ArrayLike) -> NDArray[np.float64]:
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise GeometryError(f"{name} must be numeric (6, 3) metres: {exc}") from exc
    if a.shape != (6, 3):
        raise GeometryError(f"{name} must have shape (6, 3) (six joints, metres), got {a.shape}")
    bad = ~np.isfinite(a)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise GeometryError(f"{name}[{i}][{j}] = {a[i, j]} is not finite")
    a.setflags(write=False)
    return a


def _stroke(value: Any) -> NDArray[np.float64] | None:
    if value is None:
        return None
    a = np.array(value, dtype=float)
    if a.shape == (2,):
        a = np.tile(a, (6, 1))
    if a.shape != (6, 2):
        raise GeometryError(
            f"stroke must be (min, max) or six (min, max) pairs in metres, got shape {a.shape}"
        )
    for i, (lo, hi) in enumerate(a):
        if not (np.isfinite(lo) and np.isfinite(hi)):
            raise GeometryError(f"stroke of leg {i + 1} = ({lo}, {hi}) is not finite")
        if hi <= lo:
            raise GeometryError(
                f"stroke of leg {i + 1} is empty or inverted: min {lo} m >= max {hi} m"
            )
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Platform(WorkspaceLimitsMixin):
    """An immutable six-legged parallel mechanism.

    Attributes
    ----------
    base_points : (6, 3) ndarray
        Base joints b_i in the base frame, m (PSS legs: slider hinges at zero stroke, C_i⁰).
    platform_points : (6, 3) ndarray
        Platform joints p_i in the platform frame, m.
    com : (3,) ndarray
        The platform's centre of mass in the platform frame, m (default the frame origin;
        the dynamics take it from here, docs/rig.md).
    legs : UPSLegs or PSSLegs
        The leg type; its actuator coordinate and Jacobian row.
    stroke : (6, 2) ndarray or None
        Inclusive actuator range per leg [min, max], m; None for no limits.
    home : Pose or None
        The reference pose (also the default guess of forward kinematics).
    joint_limits : (2,) ndarray or None
        Optional maximum joint angles (base, platform), rad, measured from the joint axes.
    base_axes, platform_axes : (6, 3) ndarray
        Joint axes for the joint-angle limits (default e_z in each frame).
    name, description : str
    params : Mapping
        Further sections of a preset or file (e.g. ``"model"``, the dynamic parameters),
        read by the dynamics layer; the geometry does not interpret them.
    """

    base_points: NDArray[np.float64]
    platform_points: NDArray[np.float64]
    legs: LegSet = field(default_factory=UPSLegs)
    stroke: NDArray[np.float64] | None = None
    home: Pose | None = None
    joint_limits: NDArray[np.float64] | None = None
    base_axes: NDArray[np.float64] | None = None
    platform_axes: NDArray[np.float64] | None = None
    name: str = "custom"
    description: str = ""
    params: Mapping[str, Any] = field(default_factory=dict)
    com: NDArray[np.float64] | None = None

    def __post_init__(self) -> None:
        b = _points("base_points", self.base_points)
        p = _points("platform_points", self.platform_points)
        c = np.zeros(3) if self.com is None else np.array(self.com, dtype=float).reshape(-1)
        if c.shape != (3,) or not np.all(np.isfinite(c)):
            raise GeometryError(
                f"com must be three finite numbers (m, platform frame), got "
                f"{np.asarray(self.com).tolist()}"
            )
        c.setflags(write=False)
        object.__setattr__(self, "com", c)
        object.__setattr__(self, "base_points", b)
        object.__setattr__(self, "platform_points", p)
        object.__setattr__(self, "stroke", _stroke(self.stroke))
        for nm in ("base_axes", "platform_axes"):
            v = getattr(self, nm)
            v = np.tile([0.0, 0.0, 1.0], (6, 1)) if v is None else _points(nm, v).copy()
            n = np.linalg.norm(v, axis=1)
            if np.any(n < 1e-12):
                raise GeometryError(f"{nm}: joint axis of leg {int(np.argmin(n)) + 1} is zero")
            v = v / n[:, None]
            v.setflags(write=False)
            object.__setattr__(self, nm, v)
        if self.joint_limits is not None:
            jl = np.array(self.joint_limits, dtype=float)
            if jl.shape != (2,) or not np.all(np.isfinite(jl)) or np.any(jl <= 0):
                raise GeometryError(
                    f"joint_limits must be two positive angles (base, platform) in rad, got "
                    f"{np.asarray(self.joint_limits).tolist()}"
                )
            object.__setattr__(self, "joint_limits", jl)
        if not isinstance(self.legs, UPSLegs | PSSLegs):
            raise GeometryError(f"legs must be UPSLegs or PSSLegs, got {type(self.legs).__name__}")
        object.__setattr__(self, "params", MappingProxyType(dict(self.params)))
        self._validate_layout()

    # ---------------------------------------------------------------- validation
    def _validate_layout(self) -> None:
        b, p = self.base_points, self.platform_points
        # two identical legs
        for i in range(6):
            for j in range(i + 1, 6):
                if np.allclose(b[i], b[j], atol=1e-12) and np.allclose(p[i], p[j], atol=1e-12):
                    raise GeometryError(
                        f"legs {i + 1} and {j + 1} are identical (same base and platform joints)"
                    )
        # degenerate layouts: all base (platform) joints collinear
        for nm, pts in (("base", b), ("platform", p)):
            c = pts - pts.mean(axis=0)
            sv = np.linalg.svd(c, compute_uv=False)
            scale = max(sv[0], 1e-300)
            if sv[1] <= 1e-9 * scale:
                raise GeometryError(
                    f"degenerate layout: all {nm} joints are collinear (second singular value "
                    f"{sv[1]:.3e} m of the centred joint cloud, limit > 1e-9 × {scale:.3e} m)"
                )
        if self.home is not None:
            if self.home.is_batch:
                raise GeometryError("home must be a single pose")
            st = kin.leg_state(self.legs, b, p, self.home.position, self.home.rotation)
            if isinstance(self.legs, UPSLegs):
                zero = np.flatnonzero(st.lengths < 1e-9)
                if zero.size:
                    raise GeometryError(
                        f"leg {zero[0] + 1}: base and platform joints coincide at home "
                        f"(length {st.lengths[zero[0]]:.3e} m)"
                    )
            if not np.all(st.reachable):
                leg = int(np.flatnonzero(~st.reachable)[0]) + 1
                raise GeometryError(f"leg {leg} cannot reach its platform joint at home")
            cond, smin = ws.singularity_measures(kin.jacobian_rows(st))
            if not np.isfinite(cond) or cond > 1e12:
                raise GeometryError(
                    f"the leg Jacobian is singular at home (condition number {cond:.3e}, "
                    f"smallest singular value {smin:.3e})"
                )

    # ---------------------------------------------------------------- builders
    @classmethod
    def from_points(
        cls,
        base_points: ArrayLike,
        platform_points: ArrayLike,
        *,
        stroke: ArrayLike | None = None,
        home: Pose | None = None,
        legs: LegSet | None = None,
        joint_limits: ArrayLike | None = None,
        name: str = "custom",
        description: str = "",
        params: Mapping[str, Any] | None = None,
        com: ArrayLike | None = None,
    ) -> Platform:
        """Platform from explicit joint points.

        Parameters
        ----------
        base_points : array_like (6, 3)
            Base joints b_i, base frame, m.
        platform_points : array_like (6, 3)
            Platform joints p_i, platform frame, m.
        com : (3,) array_like, optional
            The platform's centre of mass in the platform frame, m. Default the origin.
        stroke : (min, max) or (6, 2), optional
            Inclusive actuator range, m. Default: no limits.
        home : Pose, optional
            Reference pose; the default guess of :meth:`forward_kinematics`.

        Examples
        --------
        >>> import hexadyn as hd
        >>> A = np.deg2rad([-15, 15, 105, 135, 225, 255])   # base joints, pairs
        >>> a = np.deg2rad([315, 45, 75, 165, 195, 285])    # platform joints, crossed pairs
        >>> b = 0.5 * np.c_[np.cos(A), np.sin(A), np.zeros(6)]
        >>> p = 0.3 * np.c_[np.cos(a), np.sin(a), np.zeros(6)]
        >>> plat = hd.Platform.from_points(b, p, home=hd.Pose.identity([0, 0, 0.6]))
        >>> plat.inverse_kinematics(plat.home).lengths.round(4)
        array([0.6635, 0.6635, 0.6635, 0.6635, 0.6635, 0.6635])
        """
        return cls(
            base_points,  # validated (shape, finiteness) in __post_init__
            platform_points,
            legs=UPSLegs() if legs is None else legs,
            stroke=stroke,
            home=home,
            joint_limits=joint_limits,
            name=name,
            description=description,
            params=params or {},
            com=com,
        )

    @classmethod
    def from_radial(
        cls,
        base_radius: float,
        platform_radius: float,
        base_angles: ArrayLike,
        platform_angles: ArrayLike,
        *,
        base_z: float = 0.0,
        platform_z: float = 0.0,
        **kwargs: Any,
    ) -> Platform:
        """Platform from the papers' radial description ([Y08] eqs. 1–2, Fig. 1).

        b_i = (r_B cos Λ_i, r_B sin Λ_i, b_z), p_i = (r_P cos λ_i, r_P sin λ_i, p_z).
        Angles in radians from the x axis. Repeated platform (or base) angles give shared
        joints: 6-3 and 3-3 layouts (the papers' "3×3" rig is 6-3).

        Other keyword arguments go to :meth:`from_points`.
        """
        for nm, r in (("base_radius", base_radius), ("platform_radius", platform_radius)):
            if not (np.isfinite(r) and r > 0):
                raise GeometryError(f"{nm} must be finite and > 0 m, got {r}")
        A = np.asarray(base_angles, dtype=float)
        a = np.asarray(platform_angles, dtype=float)
        for nm, v in (("base_angles", A), ("platform_angles", a)):
            if v.shape != (6,) or not np.all(np.isfinite(v)):
                raise GeometryError(f"{nm} must be six finite angles in rad, got {v.tolist()}")
        b = np.c_[base_radius * np.cos(A), base_radius * np.sin(A), np.full(6, base_z)]
        p = np.c_[platform_radius * np.cos(a), platform_radius * np.sin(a), np.full(6, platform_z)]
        return cls.from_points(b, p, **kwargs)

    @classmethod
    def from_toml(cls, path: str | Path) -> Platform:
        """Platform from a TOML geometry file (schema in README and :mod:`hexadyn.geometry.files`).

        Raises
        ------
        ConfigError
            The file cannot be read, is not TOML, or a key is missing, unknown, mistyped or
            out of range (the message names the file, the table and the key).
        """
        return cls.from_dict(files.read_toml(path), str(path))

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "<dict>") -> Platform:
        """Platform from a parsed TOML mapping (the schema of :mod:`hexadyn.geometry.files`);
        ``source`` names it in error messages (:class:`ConfigError`)."""
        kwargs = files.platform_arguments(data, source)
        try:
            return cls.from_points(**kwargs)
        except HexadynError as exc:
            raise ConfigError(f"{source}: {exc}") from exc

    def replace(self, **changes: Any) -> Platform:
        """A changed copy (the platform itself is immutable)."""
        return dataclasses.replace(self, **changes)

    # ---------------------------------------------------------------- kinematics
    def _pose(self, pose: Pose) -> Pose:
        if not isinstance(pose, Pose):
            raise KinematicsError(f"expected a hexadyn.Pose, got {type(pose).__name__}")
        return pose

    def inverse_kinematics(self, pose: Pose, *, strict: bool = False) -> kin.LegState:
        """Leg state at a pose (single or batched): ``.lengths``, ``.unit_vectors``, ...

        UPS legs: S_i = R p_i + t − b_i, L_i = |S_i|, s_i = S_i / L_i ([Y08] eqs. 4–7);
        PSS legs: the slider displacement Δl_i that lets the rod of length c reach its
        platform joint (docs/orthogonal.md). ``pose``: position (3,) or (N, 3),
        m; the returned arrays carry the same leading axis N (coordinates (..., 6), m).
        ``strict=True`` raises :class:`WorkspaceError` if any stroke/joint limit is broken.
        An unreachable PSS rod always raises.
        """
        pose = self._pose(pose)
        st = kin.leg_state(
            self.legs, self.base_points, self.platform_points, pose.position, pose.rotation
        )
        if not np.all(st.reachable):
            bad = np.argwhere(~st.reachable)[0]
            raise WorkspaceError(
                f"pose unreachable: leg {bad[-1] + 1} cannot reach its platform joint"
                + (f" (pose {bad[0]} of the batch)" if pose.is_batch else "")
            )
        if strict:
            self.check_pose(pose, _state=st)
        return st

    def actuator_coordinates(self, pose: Pose, *, strict: bool = False) -> NDArray[np.float64]:
        """Actuator coordinates (..., 6), m: leg lengths (UPS) or slider displacements (PSS)."""
        return self.inverse_kinematics(pose, strict=strict).coordinates

    def jacobian(self, pose: Pose) -> NDArray[np.float64]:
        """K^L (..., 6, 6) with ρ̇ = K^L [ω; ṫ], ω in the base frame ([Y08] eq. 11); for PSS
        legs the rows [(q_i × a_i)ᵀ, a_iᵀ] of :func:`hexadyn.kinematics.ik.jacobian_rows`."""
        pose = self._pose(pose)
        _, K, ok = kin.coordinates_and_jacobian(
            self.legs, self.base_points, self.platform_points, pose.position, pose.rotation
        )
        if not np.all(ok):
            self.inverse_kinematics(pose)  # raises the WorkspaceError naming the leg
        return K

    def leg_angular_jacobian(self, pose: Pose) -> NDArray[np.float64]:
        """K^θ (..., 6, 3, 6) with θ̇_i = K^θ_i [ω; ṫ] ([Y08] eq. 12). UPS legs only."""
        if not isinstance(self.legs, UPSLegs):
            raise KinematicsError("leg_angular_jacobian is defined for extensible (UPS) legs")
        return kin.angular_jacobian(self.inverse_kinematics(pose))

    def forward_kinematics(
        self,
        coordinates: ArrayLike,
        guess: Pose | None = None,
        *,
        continuation: bool = False,
        tol: float = 1e-12,
        max_iter: int = 50,
        check_stroke: bool = True,
        max_condition: float = ws.SINGULAR_CONDITION,
        return_info: bool = False,
    ) -> Pose | tuple[Pose, fkin.FKInfo]:
        """The pose with the given actuator coordinates (leg lengths for UPS legs), m.

        ``coordinates``: shape (6,) or (N, 6), m; returns a Pose (position (3,) or (N, 3), m).
        Newton–Raphson on ρ(pose) = coordinates with the Jacobian K^L ([Y08] eq. 11) from
        ``guess`` (default: :attr:`home`) to |Δρ|₂ < ``tol`` (m; this bounds every leg's
        error), then one polishing Newton step (:func:`hexadyn.kinematics.fk.newton_fk`, a
        compiled kernel for both leg types). The pose error is then at most about
        cond(K^L)·1e-16 (m, rad) while cond ≤ 1e6; measured on yildiz2012 at home height,
        yawed towards the singular 90° about the COM: 2e-15 rad at cond 1e2, 3e-13 rad at
        1e4, 3.4e-12 rad (1.5e-13 m) at 1e5. Nearer the singularity the error is set by the
        stop test, not by cond: 2e-7 rad (7e-9 m) at cond 1e7, and at the exactly singular
        pose (cond 1e16) 1.1e-6 rad and 4.8e-8 m, returned with cond ≈ 1.6e7 at the solution.
        ``continuation=True`` walks from the guess to the target without ever changing the
        sign of det K (no jump to another assembly branch). A batch (N, 6) of coordinates is
        solved one by one, each from the previous solution.

        Every solution's conditioning is checked: where cond(K^L) > ``max_condition``
        (default :data:`~hexadyn.kinematics.workspace.SINGULAR_CONDITION`, 1e6) it raises
        :class:`SingularityError`, unless ``return_info=True``, which returns
        ``(pose, info)`` with :class:`hexadyn.kinematics.fk.FKInfo` (``condition``,
        ``near_singular``, iterations, residual; arrays (N,) for a batch) and flags instead.

        Raises
        ------
        WorkspaceError
            Coordinates outside the strokes (unless ``check_stroke=False``).
        SingularityError
            cond(K^L) > ``max_condition`` at a solution (unless ``return_info=True``).
        KinematicsError
            No guess and no home, or no convergence (residual and iterations named).
        """
        try:
            rho = np.asarray(coordinates, dtype=float)
        except (TypeError, ValueError) as exc:
            raise KinematicsError(f"actuator coordinates must be numeric: {exc}") from exc
        if not (np.isfinite(tol) and tol > 0.0):
            raise KinematicsError(f"forward kinematics tolerance tol = {tol} m must be > 0")
        if int(max_iter) != max_iter or max_iter < 0:
            raise KinematicsError(f"max_iter = {max_iter} must be a non-negative integer")
        if not max_condition >= 1.0:
            raise KinematicsError(f"max_condition = {max_condition} must be >= 1")
        if rho.shape[-1:] != (6,) or rho.ndim > 2:
            raise KinematicsError(f"expected six actuator coordinates, got shape {rho.shape}")
        if not np.all(np.isfinite(rho)):
            raise KinematicsError(f"actuator coordinates must be finite, got {rho.tolist()}")
        if guess is None:
            guess = self.home
        if guess is None:
            raise KinematicsError(
                "forward_kinematics needs a guess: this platform has no home pose"
            )
        if guess.is_batch:
            raise KinematicsError("the forward-kinematics guess must be a single pose")
        poses, infos = [], []
        for k, row in enumerate(np.atleast_2d(rho)):
            try:
                guess, info = self._fk_one(row, guess, continuation, tol, max_iter, check_stroke)
                info = dataclasses.replace(
                    info, near_singular=not info.condition <= max_condition, bound=max_condition
                )
                if info.near_singular and not return_info:
                    raise fkin.singular_solution_error(info)
            except HexadynError as exc:  # a batch names its row (from 0)
                if rho.ndim == 1:
                    raise
                raise type(exc)(f"row {k} of {len(rho)}: {exc}") from exc
            poses.append(guess)
            infos.append(info)
        if rho.ndim == 1:
            pose, info = poses[0], infos[0]
        else:
            pose = Pose.stack(poses)
            info = fkin.FKInfo(
                *(np.array([getattr(x, k) for x in infos]) for k in fkin.FK_INFO_ARRAYS),
                bound=max_condition,
            )
        return (pose, info) if return_info else pose

    def _fk_one(
        self,
        rho: NDArray,
        guess: Pose,
        continuation: bool,
        tol: float,
        max_iter: int,
        check_stroke: bool,
    ) -> tuple[Pose, fkin.FKInfo]:
        """One FK solve of :meth:`forward_kinematics` (its info not yet against a bound)."""
        if check_stroke and self.stroke is not None:
            lo, hi = self.stroke[:, 0], self.stroke[:, 1]
            outside = np.logical_or(*ws.outside_stroke(rho, self.stroke))
            if outside.any():
                i = int(np.flatnonzero(outside)[0])
                raise WorkspaceError(
                    f"leg {i + 1} coordinate {rho[i]:.6g} m is outside its stroke "
                    f"[{lo[i]:.6g}, {hi[i]:.6g}] m"
                )
        solver = fkin.continuation_fk if continuation else fkin.newton_fk
        b, p = self.base_points, self.platform_points
        pose, it, res = solver(self.legs, b, p, rho, guess, tol=tol, max_iter=max_iter)
        return pose, fkin.solution_info(self.legs, b, p, pose, it, res, np.inf)

    # ---------------------------------------------------------------- report
    def summary(self) -> str:
        """A human-readable geometry summary (what ``hexadyn info`` prints)."""
        lines = [f"platform {self.name!r}: {self.legs.describe()}"]
        if self.description:
            lines.append(f"  {self.description}")
        lines.append("  leg  base joint b_i (m)               platform joint p_i (m)")
        for i in range(6):
            b, p = self.base_points[i], self.platform_points[i]
            lines.append(
                f"  {i + 1:>3}  ({b[0]:+.5f}, {b[1]:+.5f}, {b[2]:+.5f})  "
                f"({p[0]:+.5f}, {p[1]:+.5f}, {p[2]:+.5f})"
            )
        if np.any(self.com != 0.0):
            lines.append(
                f"  platform COM (m, platform frame): {np.array2string(self.com, precision=5)}"
            )
        if self.stroke is not None:
            if np.allclose(self.stroke, self.stroke[0]):
                lines.append(f"  stroke: [{self.stroke[0, 0]:.4f}, {self.stroke[0, 1]:.4f}] m")
            else:
                lines.append(f"  stroke per leg (m): {self.stroke.tolist()}")
        else:
            lines.append("  stroke: no limits")
        if self.home is not None:
            h = self.home
            c = self.actuator_coordinates(h)
            cond, _ = self.singularity(h)
            lines.append(
                f"  home: t = {np.array2string(h.position + 0.0, precision=5)} m, "
                f"angles (xyz) = {np.array2string(h.angles() + 0.0, precision=5)} rad"
            )  # (+ 0.0 prints -0.0 as 0.)
            lines.append(f"  home coordinates (m): {np.array2string(c, precision=5)}")
            lines.append(f"  cond(K^L) at home: {cond:.3f}")
            lines.extend(
                f"  warning: home pose outside the workspace: {v}" for v in self.violations(h)
            )
        return "\n".join(lines)


def platform_from_dict(data: Mapping[str, Any], source: str = "<dict>") -> Platform:
    """:meth:`Platform.from_dict` as a function: a platform from a parsed TOML mapping."""
    return Platform.from_dict(data, source)
