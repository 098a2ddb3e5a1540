"""Reference trajectories in task space, mechanism-independent.

A trajectory gives, at any time t (s), the six pose coordinates

    q = (x, y, z, γ, β, α)    (m, m, m, rad, rad, rad),  R = Rx(γ) Ry(β) Rz(α)

(the default "xyz" convention of :mod:`hexadyn.rotations`; for the 3-2-1 platform these are
the generalised coordinates (X_C, Y_C, Z_C, γ, β, α) of docs/orthogonal.md) with their first
and second time derivatives. From them :meth:`Trajectory.pose`, :meth:`Trajectory.twist`
([ω, ṫ], ω in the base frame, ω = E(θ) θ̇) and :meth:`Trajectory.accel` ([ω̇, ẗ],
ω̇ = E θ̈ + Ė θ̇) follow.

Shapes: a scalar t gives (6,) arrays; an array t (N,) gives (N, 6).

:func:`check_workspace` samples a trajectory and raises
:class:`~hexadyn.errors.WorkspaceError` naming the first infeasible time and leg (drive).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn._jit import jit
from hexadyn.errors import ParameterError, WorkspaceError
from hexadyn.kinematics.ik import leg_state
from hexadyn.pose import Pose
from hexadyn.rotations import matrix_from_angles
from hexadyn.tables import read_csv_columns

LABELS = ("x", "y", "z", "gamma", "beta", "alpha")
UNITS = ("m", "m", "m", "rad", "rad", "rad")


def _six(name: str, v: ArrayLike) -> NDArray[np.float64]:
    a = np.broadcast_to(np.asarray(v, dtype=float), (6,)).copy()
    if not np.all(np.isfinite(a)):
        raise ParameterError(f"{name} must be finite, got {a.tolist()}")
    return a


def angular_rates(theta: NDArray, thd: NDArray, thdd: NDArray) -> tuple[NDArray, NDArray]:
    """ω = E θ̇ and ω̇ = E θ̈ + Ė θ̇ (rad/s, rad/s², base frame) of xyz angles θ with rates θ̇
    and θ̈, each (..., 3)."""
    g, b = theta[..., 0], theta[..., 1]
    cg, sg, cb, sb = np.cos(g), np.sin(g), np.cos(b), np.sin(b)
    gd, bd, ad = thd[..., 0], thd[..., 1], thd[..., 2]
    w = np.stack([gd + sb * ad, cg * bd - sg * cb * ad, sg * bd + cg * cb * ad], axis=-1)
    # Ė θ̇ (from differentiating the rows of E)
    edot = np.stack(
        [
            cb * bd * ad,
            -sg * gd * bd + (-cg * cb * gd + sg * sb * bd) * ad,
            cg * gd * bd + (-sg * cb * gd - cg * sb * bd) * ad,
        ],
        axis=-1,
    )
    gdd, bdd, add = thdd[..., 0], thdd[..., 1], thdd[..., 2]
    ew = np.stack(
        [gdd + sb * add, cg * bdd - sg * cb * add, sg * bdd + cg * cb * add],
        axis=-1,
    )
    return w, ew + edot


class Trajectory(ABC):
    """Base class: a reference q(t) with q̇(t), q̈(t) in the six pose coordinates.

    Subclasses implement :meth:`evaluate`; everything else derives from it.
    """

    labels: tuple[str, ...] = LABELS
    units: tuple[str, ...] = UNITS
    #: a suggested duration for runs (s), or None
    duration: float | None = None

    @abstractmethod
    def evaluate(self, t: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
        """(q, q̇, q̈) at t: each (6,) for scalar t or (N, 6) for t (N,)."""

    def coordinates(self, t: ArrayLike) -> NDArray[np.float64]:
        """q(t), (6,) or (N, 6)."""
        return self.evaluate(t)[0]

    def pose(self, t: ArrayLike) -> Pose:
        """The reference :class:`~hexadyn.Pose` (batched for array t)."""
        q = self.coordinates(t)
        return Pose(q[..., :3], matrix_from_angles(q[..., 3:]))

    def twist(self, t: ArrayLike) -> NDArray[np.float64]:
        """[ω, ṫ] (6,) or (N, 6), ω in the base frame (rad/s), ṫ (m/s)."""
        q, qd, qdd = self.evaluate(t)
        w, _ = angular_rates(q[..., 3:], qd[..., 3:], qdd[..., 3:])
        return np.concatenate([w, qd[..., :3]], axis=-1)

    def accel(self, t: ArrayLike) -> NDArray[np.float64]:
        """[ω̇, ẗ] (6,) or (N, 6), base frame (rad/s², m/s²)."""
        q, qd, qdd = self.evaluate(t)
        _, wd = angular_rates(q[..., 3:], qd[..., 3:], qdd[..., 3:])
        return np.concatenate([wd, qdd[..., :3]], axis=-1)

    def __add__(self, other: Trajectory) -> Trajectory:
        return Sum([self, other])


class Sum(Trajectory):
    """The sum of trajectories (e.g. an offset plus a motion)."""

    def __init__(self, parts: Sequence[Trajectory]) -> None:
        self.parts = list(parts)

    def evaluate(self, t):
        out = [p.evaluate(t) for p in self.parts]
        return tuple(sum(o[k] for o in out) for k in range(3))


class Hold(Trajectory):
    """Constant q = ``q0`` (6,)."""

    def __init__(self, q0: ArrayLike = 0.0) -> None:
        self.q0 = _six("q0", q0)

    def evaluate(self, t):
        t = np.asarray(t, dtype=float)
        q = np.broadcast_to(self.q0, t.shape + (6,)).copy()
        z = np.zeros_like(q)
        return q, z, z.copy()


class Sinusoid(Trajectory):
    """q = offset + amplitude · sin(ω t + phase), per coordinate.

    Parameters
    ----------
    amplitude : (6,) or scalar, m / rad
    omega : (6,) or scalar, angular frequency ω, rad/s
    phase : (6,) or scalar, rad
    offset : (6,) or scalar, m / rad
    """

    def __init__(self, amplitude, omega, phase=0.0, offset=0.0) -> None:
        self.amplitude = _six("amplitude", amplitude)
        self.omega = _six("omega", omega)
        self.phase = _six("phase", phase)
        self.offset = _six("offset", offset)

    def evaluate(self, t):
        t = np.asarray(t, dtype=float)[..., None]
        arg = self.omega * t + self.phase
        s, c = np.sin(arg), np.cos(arg)
        A, w = self.amplitude, self.omega
        return self.offset + A * s, A * w * c, -A * w * w * s


class Ellipse(Trajectory):
    """q = centre + u sin(ω t + φ) + v cos(ω t + φ) for coordinate-space vectors u, v (6,).

    A circle of radius r in the x–y plane is ``Ellipse(c, r·e_x, r·e_y, ω)`` (or
    :func:`circle`).
    """

    def __init__(self, centre, u, v, omega: float, phase: float = 0.0) -> None:
        self.centre = _six("centre", centre)
        self.u = _six("u", u)
        self.v = _six("v", v)
        if not np.isfinite(omega):
            raise ParameterError(f"omega must be finite, got {omega}")
        self.omega = float(omega)
        self.phase = float(phase)
        self.duration = 2 * np.pi / abs(self.omega) if self.omega else None

    def evaluate(self, t):
        t = np.asarray(t, dtype=float)[..., None]
        w = self.omega
        s, c = np.sin(w * t + self.phase), np.cos(w * t + self.phase)
        q = self.centre + self.u * s + self.v * c
        qd = w * (self.u * c - self.v * s)
        qdd = -w * w * (self.u * s + self.v * c)
        return q, qd, qdd


def circle(
    centre: ArrayLike,
    radius: float,
    frequency: float,
    plane: tuple[int, int] = (0, 1),
    *,
    phase: float = 0.0,
) -> Ellipse:
    """A circle of ``radius`` (m) at ``frequency`` (Hz) in the coordinate plane ``plane``
    (indices into q, default x–y), about ``centre`` (6,): q_a = c_a + r cos, q_b = c_b + r sin."""
    if not (np.isfinite(radius) and radius > 0):
        raise ParameterError(f"circle radius must be > 0 m, got {radius}")
    u = np.zeros(6)
    v = np.zeros(6)
    v[plane[0]] = radius
    u[plane[1]] = radius
    return Ellipse(centre, u, v, 2 * np.pi * frequency, phase)


#: time-scaling profiles: name -> kernel code (:func:`time_scaling`)
PROFILES = {"quintic": 0, "septic": 1}


@jit
def time_scaling_kernel(tau, profile, out):  # pragma: no cover - compiled
    """σ(τ), σ'(τ), σ''(τ) into out (N, 3) for τ (N,) clipped to [0, 1]; profile 0 quintic
    10τ³ − 15τ⁴ + 6τ⁵, 1 septic 35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷."""
    for k in range(tau.shape[0]):
        u = min(max(tau[k], 0.0), 1.0)
        v = 1.0 - u
        if profile == 0:
            out[k, 0] = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
            out[k, 1] = 30.0 * u * u * v * v
            out[k, 2] = 60.0 * u * v * (1.0 - 2.0 * u)
        else:
            out[k, 0] = u**4 * (35.0 - 84.0 * u + 70.0 * u * u - 20.0 * u**3)
            out[k, 1] = 140.0 * u**3 * v**3
            out[k, 2] = 420.0 * u * u * v * v * (1.0 - 2.0 * u)
    return out


def time_scaling(tau: ArrayLike, profile: str = "septic") -> NDArray[np.float64]:
    """(σ, dσ/dτ, d²σ/dτ²) (N, 3) of the named profile at τ (N,), clipped to [0, 1]."""
    if profile not in PROFILES:
        raise ParameterError(
            f"time-scaling profile must be one of {list(PROFILES)}, got {profile!r}"
        )
    t = np.ascontiguousarray(np.atleast_1d(np.asarray(tau, dtype=float)))
    return time_scaling_kernel(t, PROFILES[profile], np.empty((t.size, 3)))


class StepReference(Trajectory):
    """A smooth step from q0 to q1 starting at t0 and lasting ``rise`` s.

    Quintic (minimum-jerk) profile s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = (t − t0)/rise, zero velocity
    and acceleration at both ends.
    """

    def __init__(self, q0, q1, t0: float = 0.0, rise: float = 1.0) -> None:
        if not (np.isfinite(rise) and rise > 0):
            raise ParameterError(f"step rise time must be > 0 s, got {rise}")
        self.q0, self.q1 = _six("q0", q0), _six("q1", q1)
        self.t0, self.rise = float(t0), float(rise)
        self.duration = self.t0 + 3 * self.rise

    def evaluate(self, t):
        t = np.asarray(t, dtype=float)
        sig = time_scaling(np.ravel((t - self.t0) / self.rise), "quintic")
        s, sd, sdd = (sig[:, k].reshape(t.shape + (1,)) / self.rise**k for k in range(3))
        dq = self.q1 - self.q0
        return self.q0 + s * dq, sd * dq, sdd * dq


class Sampled(Trajectory):
    """A trajectory through samples (t_k, q_k), interpolated by a C² cubic spline.

    Outside [t_0, t_N] it holds the end values (zero velocity). Use :meth:`from_csv` for a
    file with columns ``t, x, y, z, gamma, beta, alpha`` (s, m, rad).
    """

    def __init__(self, times: ArrayLike, q: ArrayLike) -> None:
        from scipy.interpolate import CubicSpline

        t = np.asarray(times, dtype=float)
        q = np.asarray(q, dtype=float)
        if t.ndim != 1 or t.size < 2 or q.shape != (t.size, 6):
            raise ParameterError(
                f"sampled trajectory needs times (N >= 2,) and q (N, 6), got {t.shape}, {q.shape}"
            )
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(q))):
            raise ParameterError("sampled trajectory has non-finite samples")
        bad = np.flatnonzero(np.diff(t) <= 0)
        if bad.size:
            raise ParameterError(
                f"sample times must increase strictly: t[{bad[0] + 1}] = {t[bad[0] + 1]} s <= "
                f"t[{bad[0]}] = {t[bad[0]]} s"
            )
        self.t0, self.t1 = float(t[0]), float(t[-1])
        self.duration = self.t1
        self._s = CubicSpline(t, q, axis=0, bc_type="natural")
        self._d = self._s.derivative()
        self._dd = self._s.derivative(2)

    @classmethod
    def from_csv(cls, path: str | Path, columns: Sequence[str] = ("t",) + LABELS) -> Sampled:
        """Read columns t, x, y, z, gamma, beta, alpha (header row required)."""
        a = read_csv_columns(path, list(columns))
        return cls(a[:, 0], a[:, 1:7])

    def evaluate(self, t):
        t = np.asarray(t, dtype=float)
        tc = np.clip(t, self.t0, self.t1)
        inside = ((t >= self.t0) & (t <= self.t1))[..., None]
        return self._s(tc), np.where(inside, self._d(tc), 0.0), np.where(inside, self._dd(tc), 0.0)


def check_workspace(
    platform,
    trajectory: Trajectory,
    duration: float,
    *,
    dt: float = 0.01,
    t0: float = 0.0,
    what: str = "trajectory",
) -> None:
    """Sample ``trajectory`` on [t0, t0 + duration] every ``dt`` s and check every pose; the
    first infeasible time is then refined by bisection between its sample and the one before.

    Raises
    ------
    WorkspaceError
        "<what> is outside the workspace at t = … s: drive i …" for the first sample that
        breaks a reach, stroke or joint-angle limit (legs are called "drive" for PSS legs).
    """
    if not (np.isfinite(duration) and duration >= 0 and dt > 0):
        raise ParameterError(f"need duration >= 0 s and dt > 0 s, got {duration}, {dt}")
    n = int(np.floor(duration / dt + 1e-9)) + 1
    times = t0 + dt * np.arange(n)
    if times[-1] < t0 + duration - 1e-12:
        times = np.append(times, t0 + duration)
    poses = trajectory.pose(times)
    ok = platform.in_workspace(poses)
    if np.all(ok):
        return
    k = int(np.flatnonzero(~ok)[0])
    t_bad = float(times[k])
    if k > 0:  # refine the first infeasible time by bisection (to ~1e-9 dt)
        lo, hi = float(times[k - 1]), t_bad
        for _ in range(30):
            mid = 0.5 * (lo + hi)
            if platform.in_workspace(trajectory.pose(mid)):
                lo = mid
            else:
                hi = mid
        t_bad = hi
    raise WorkspaceError(
        f"{what} is outside the workspace at t = {t_bad:.6g} s: "
        + describe_violation(platform, trajectory.pose(t_bad))
    )


def describe_violation(platform, pose: Pose) -> str:
    """One phrase naming the first broken limit at a single pose ('drive i …' for PSS legs)."""
    v = platform.violations(pose)
    if not v:
        return "no limit broken"
    first = v[0]
    word = "drive" if getattr(platform.legs, "kind", "") == "pss" else "leg"
    if first.kind == "unreachable" and word == "drive":
        st = leg_state(
            platform.legs,
            platform.base_points,
            platform.platform_points,
            pose.position,
            pose.rotation,
        )
        i = first.leg - 1
        w = st.platform_joints[i] - platform.base_points[i]
        e = platform.legs.axes[i]
        D = platform.legs.rod_lengths[i] ** 2 - (w @ w - (e @ w) ** 2)
        return (
            f"drive {first.leg}: its rod (c = {platform.legs.rod_lengths[i]:.6g} m) cannot reach "
            f"its platform joint (discriminant c² − |w⊥|² = {D:.4g} m² < 0)"
        )
    return str(first).replace("leg ", f"{word} ", 1)


__all__ = [
    "PROFILES",
    "Ellipse",
    "Hold",
    "LABELS",
    "Sampled",
    "Sinusoid",
    "StepReference",
    "Sum",
    "Trajectory",
    "UNITS",
    "angular_rates",
    "check_workspace",
    "circle",
    "time_scaling",
    "time_scaling_kernel",
    "describe_violation",
]
