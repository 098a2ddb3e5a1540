"""Minimum-time point-to-point moves in task space under actuator limits (docs/guide.md §6.1).

The path from pose (p₀, R₀) to pose (p₁, R₁) is fixed: the straight line in position and the
geodesic in rotation,

    p(s) = p₀ + s Δp,    R(s) = R₀ exp(s [φ]×),    Δp = p₁ − p₀,  φ = log(R₀ᵀ R₁),

for a path parameter s ∈ [0, 1]. Its twist is a constant direction times ṡ:

    [ω; ṫ] = c ṡ,   [ω̇; ẗ] = c s̈,   c = [R₀ φ; Δp]     (ω in the base frame).

Only the timing s(t) = σ(t/T) is chosen: a polynomial time scaling σ(τ), τ ∈ [0, 1], with
zero rate and acceleration at both ends (``"quintic"``: 10τ³ − 15τ⁴ + 6τ⁵) and also zero jerk
(``"septic"``, the default: 35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷, so that the current rates, and with
them the La di/dt part of the voltages, start and end at zero). On the path samples
(fixed τ_k, so fixed poses) the leg rates scale exactly as 1/T,

    L̇_k(T) = K(τ_k) c σ'(τ_k) / T,

so the shortest duration for a leg-speed limit is T_speed = T₁ max|L̇_k(T₁)| / L̇_max for any
T₁. The forces F (the model's inverse dynamics at the sampled pose, twist and acceleration),
currents i = F/Kt, voltages V = Ra i + Kt L̇ + La di/dt (di/dt by differences of the samples)
and electrical power V·i are gravity (independent of T) plus terms in powers of 1/T (F: 1/T
for viscous friction, 1/T² for inertia and the velocity products; La di/dt adds 1/T and
1/T³): the shortest T with every peak within its limit is found by bisection on T, taking
the peaks to fall as T grows (true for the moves tested, not proved in general). The
duration is the largest of these; :attr:`PointToPoint.binding` names the limit that sets it.
Limits are per leg (a scalar or six values, as in the rig's ``[actuator]`` table).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from hexadyn.control.trajectories import (
    PROFILES,
    Trajectory,
    angular_rates,
    describe_violation,
    time_scaling,
    time_scaling_kernel,
)
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.dynamics.motors import steady_voltage
from hexadyn.errors import ParameterError, StateError, WorkspaceError
from hexadyn.pose import Pose
from hexadyn.rotations import angle_rate_matrix, angles_from_matrix, exp_so3


class PointToPoint(Trajectory):
    """A rest-to-rest move along the straight line / rotation geodesic from ``start`` to
    ``end`` in ``duration`` s with a polynomial time scaling (module docstring).

    Before t = 0 it holds ``start``, after ``duration`` it holds ``end``.

    Attributes
    ----------
    start, end : Pose
    duration : float, s
    profile : "septic" | "quintic"
    direction : (6,) c = [R₀ φ; Δp] (rad, m): twist = c ṡ
    binding : str
        The limit that sets the duration: ``"leg speed"``, ``"voltage"``, ``"current"``,
        ``"force"``, ``"power"`` or ``"given"`` (a duration chosen by the caller).
    peak_speed, peak_voltage : float or None
        max |L̇| (m/s) and max |V| (V) over the sampled move, None where not computed.
    peaks : dict
        signal name ("speed", "force", "current", "voltage", "power") -> max |value| on the
        samples, for the limits :func:`point_to_point` imposed.
    """

    def __init__(self, start: Pose, end: Pose, duration: float, profile: str = "septic") -> None:
        for name, p in (("start", start), ("end", end)):
            if not isinstance(p, Pose) or p.is_batch:
                raise StateError(f"{name} pose must be a single hexadyn.Pose, got {p!r}")
        if not (np.isfinite(duration) and duration > 0):
            raise ParameterError(f"move duration must be finite and > 0 s, got {duration}")
        if profile not in PROFILES:
            raise ParameterError(
                f"time-scaling profile must be one of {list(PROFILES)}, got {profile!r}"
            )
        self.start, self.end, self.duration, self.profile = start, end, float(duration), profile
        self._p0, self._R0 = start.position, start.rotation
        self._dp = end.position - start.position
        self._phi = Rotation.from_matrix(self._R0.T @ end.rotation).as_rotvec()
        self.direction = np.concatenate([self._R0 @ self._phi, self._dp])
        self.binding = "given"
        self.peak_speed: float | None = None
        self.peak_voltage: float | None = None
        self.peaks: dict[str, float] = {}

    def with_duration(self, duration: float) -> PointToPoint:
        """The same path and profile over another duration (s)."""
        return PointToPoint(self.start, self.end, duration, self.profile)

    def path(self, s: ArrayLike) -> Pose:
        """The poses at path parameters s (N,) in [0, 1] (batched Pose)."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        R = self._R0 @ exp_so3(s[:, None] * self._phi)
        return Pose(self._p0 + s[:, None] * self._dp, R)

    def scaling(self, t: ArrayLike) -> NDArray[np.float64]:
        """(s, ṡ, s̈) (N, 3) at times t (N,) s: σ(t/T), σ'/T, σ''/T²."""
        T = self.duration
        out = time_scaling(np.atleast_1d(np.asarray(t, dtype=float)) / T, self.profile)
        return out / np.array([1.0, T, T * T])

    def evaluate(self, t):
        t = np.asarray(t, dtype=float)
        sc = self.scaling(t.ravel())
        s, sd, sdd = sc[:, 0], sc[:, 1:2], sc[:, 2:3]
        poses = self.path(s)
        theta = angles_from_matrix(poses.rotation)
        w = sd * self.direction[:3]  # ω = R₀φ ṡ (base frame)
        wd = sdd * self.direction[:3]
        E = angle_rate_matrix(theta)
        thd = np.linalg.solve(E, w[..., None])[..., 0]
        _, edot = angular_rates(theta, thd, np.zeros_like(thd))  # Ė θ̇
        thdd = np.linalg.solve(E, (wd - edot)[..., None])[..., 0]
        q = np.concatenate([poses.position, theta], axis=1)
        qd = np.concatenate([sd * self._dp, thd], axis=1)
        qdd = np.concatenate([sdd * self._dp, thdd], axis=1)
        shape = t.shape + (6,)
        return q.reshape(shape), qd.reshape(shape), qdd.reshape(shape)

    def leg_rates(self, t: ArrayLike, model: Any) -> NDArray[np.float64]:
        """L̇ (N, 6), m/s, at times t (N,): K(pose) c ṡ."""
        sc = self.scaling(t)
        K = model.platform.jacobian(self.path(sc[:, 0]))
        return sc[:, 1:2] * (K @ self.direction)

    def actuator_signals(self, t: ArrayLike, model: BondGraphModel) -> dict[str, NDArray]:
        """Leg forces (N), and with the motor constants currents (A), voltages (V) and the
        electrical power V·i (W), each (N, 6), at sorted times t (N ≥ 2,) s: F from
        ``model.inverse_dynamics`` at each sample, i = F/Kt, V = Ra i + Kt L̇ + La di/dt
        with di/dt by second-order differences of the samples
        (:func:`hexadyn.dynamics.motors.steady_voltage`)."""
        t = np.asarray(t, dtype=float)
        sc = self.scaling(t)
        poses = self.path(sc[:, 0])
        c = self.direction
        F = np.stack(
            [model.inverse_dynamics(poses[k], c * sc[k, 1], c * sc[k, 2]) for k in range(t.size)]
        )
        out = {"force": F}
        p = model.params
        if p.has_motor:
            Ld = sc[:, 1:2] * (model.platform.jacobian(poses) @ c)
            i = F / p.Kt
            di = np.gradient(i, t, axis=0, edge_order=2)
            out["current"] = i
            out["voltage"] = steady_voltage(i, Ld, p.Ra, p.Kt, p.La, di)
            out["power"] = out["voltage"] * i  # electrical, V·i
        return out

    def voltages(self, t: ArrayLike, model: BondGraphModel) -> NDArray[np.float64]:
        """The voltages (N, 6), V, of :meth:`actuator_signals`."""
        model.params.require_motor("PointToPoint.voltages")
        return self.actuator_signals(t, model)["voltage"]

    def __repr__(self) -> str:
        return (
            f"PointToPoint(duration={self.duration:.6g} s, profile={self.profile!r}, "
            f"binding={self.binding!r})"
        )


def _check_path(platform: Any, move: PointToPoint, s: NDArray) -> None:
    """WorkspaceError at the first path parameter s (refined by bisection between samples)
    where the straight path breaks a stroke, reach or joint limit."""
    ok = platform.in_workspace(move.path(s))
    if np.all(ok):
        return
    k = int(np.flatnonzero(~ok)[0])
    lo, hi = (float(s[k - 1]), float(s[k])) if k else (float(s[0]), float(s[0]))
    for _ in range(40 if k else 0):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if platform.in_workspace(move.path(mid))[0] else (lo, mid)
    raise WorkspaceError(
        f"the straight path leaves the workspace at path fraction s = {hi:.6g}: "
        + describe_violation(platform, move.path(hi)[0])
        + "; no timing can avoid it"
    )


def _limit(name: str, given: Any, table: dict, key: str, unit: str) -> NDArray | None:
    """The limit (6,) per leg: ``given`` (scalar or six values), else the rig's ``key``."""
    v = given if given is not None else table.get(key)
    if v is None:
        return None
    try:
        a = np.broadcast_to(np.asarray(v, dtype=float), (6,)).copy()
    except ValueError:
        raise ParameterError(f"{name} must be a scalar or six values ({unit}), got {v!r}") from None
    if not (np.all(np.isfinite(a)) and np.all(a > 0)):
        raise ParameterError(f"{name} must be finite and > 0 {unit}, got {a.tolist()}")
    return a


#: the limits point_to_point imposes besides the leg speed: keyword -> (signal, rig key, unit)
DYNAMIC_LIMITS = {
    "force_limit": ("force", "force_max", "N"),
    "current_limit": ("current", "current_max", "A"),
    "voltage_limit": ("voltage", "voltage_max", "V"),
    "power_limit": ("power", "power_max", "W"),
}


def point_to_point(
    model: BondGraphModel,
    start: Pose,
    end: Pose,
    *,
    speed_limit: ArrayLike | None = None,
    voltage_limit: ArrayLike | None = None,
    current_limit: ArrayLike | None = None,
    force_limit: ArrayLike | None = None,
    power_limit: ArrayLike | None = None,
    profile: str = "septic",
    samples: int = 201,
    rtol: float = 1e-6,
) -> PointToPoint:
    """The shortest rest-to-rest move from ``start`` to ``end`` within the leg-speed,
    voltage, current and force limits (module docstring for the path, the scaling and the
    search).

    Parameters
    ----------
    model : BondGraphModel
    start, end : Pose (single)
    speed_limit : float or (6,), m/s, optional
        max |L̇| per leg; default the platform's ``[actuator] speed_max``.
    voltage_limit, current_limit, force_limit, power_limit : float or (6,), optional
        max |V| (V), |i| (A), |F| (N), |V i| (W, electrical); default ``[actuator]
        voltage_max``, ``current_max``, ``force_max``, ``power_max``. All but the force
        need the motor constants La, Ra, Kt.
    profile : "septic" | "quintic"
        The time scaling (septic: zero jerk at the ends).
    samples : int
        Path samples (uniform in τ) on which the limits are imposed (≥ 11).
    rtol : float
        Relative tolerance of a dynamically limited duration.

    Returns
    -------
    PointToPoint
        With ``duration`` (s), ``binding`` ("leg speed", "voltage", "current", "force" or
        "power"),
        ``peak_speed`` (m/s), ``peak_voltage`` (V, None without a voltage limit) and
        ``peaks`` (signal name -> max |value| on the samples for every limit imposed).

    Raises
    ------
    WorkspaceError
        The straight path leaves a stroke or joint limit (time scaling cannot help).
    ParameterError
        No limit given or known, a limit ≤ 0, a move of zero length, or holding forces,
        currents or voltages along the path already at a limit.
    """
    if not isinstance(model, BondGraphModel):
        raise ParameterError(f"point_to_point needs a BondGraphModel, got {type(model).__name__}")
    if int(samples) < 11:
        raise ParameterError(f"samples must be >= 11, got {samples}")
    table = dict(model.platform.params.get("actuator", {}) or {})
    vmax_speed = _limit("speed_limit", speed_limit, table, "speed_max", "m/s")
    given = {"force_limit": force_limit, "current_limit": current_limit}
    given.update(voltage_limit=voltage_limit, power_limit=power_limit)
    limits: dict[str, NDArray] = {}
    for kw, (name, key, unit) in DYNAMIC_LIMITS.items():
        v = _limit(kw, given[kw], table, key, unit)
        if v is not None:
            limits[name] = v
    if limits.keys() - {"force"}:
        model.params.require_motor(f"point_to_point with a {' and '.join(limits)} limit")
    if vmax_speed is None and not limits:
        raise ParameterError(
            "point_to_point needs a leg-speed, voltage, current or force limit: give "
            "speed_limit (m/s), voltage_limit (V), current_limit (A) or force_limit (N), or "
            "the [actuator] speed_max / voltage_max / current_max / force_max of the rig file"
        )
    move = PointToPoint(start, end, 1.0, profile)
    if not np.any(move.direction):
        raise ParameterError("start and end poses are equal: a move of zero length has no duration")
    tau = np.linspace(0.0, 1.0, int(samples))
    _check_path(model.platform, move, tau)
    # speeds scale exactly as 1/T: on the unit-duration move max|L̇| = T_speed · L̇_max
    peak1 = np.max(np.abs(move.leg_rates(tau, model)), axis=0)  # (6,) at T = 1 s
    T = 0.0 if vmax_speed is None else float(np.max(peak1 / vmax_speed))
    binding = "leg speed"
    peaks: dict[str, float] = {}
    if limits:

        def peaks_at(T: float) -> dict[str, NDArray]:
            sig = move.with_duration(T).actuator_signals(tau * T, model)
            return {n: np.max(np.abs(sig[n]), axis=0) for n in limits}

        def ok(T: float) -> bool:
            return all(np.all(v <= limits[n]) for n, v in peaks_at(T).items())

        _check_holding(model, move.path(tau), tau, limits)
        hi = max(T, 1e-3)
        for _ in range(60):
            if ok(hi):
                break
            hi *= 2.0
        else:
            raise ParameterError(
                f"no duration up to {hi:.3g} s keeps the {', '.join(limits)} within the limits"
            )
        if T > 0 and ok(T):
            hi = T  # the speed limit binds
        else:
            lo = T if T > 0 else hi / 2.0
            while T == 0 and ok(lo):
                hi, lo = lo, lo / 2.0
            while hi - lo > rtol * hi:
                mid = 0.5 * (lo + hi)
                lo, hi = (lo, mid) if ok(mid) else (mid, hi)
            at = peaks_at(hi)
            binding = max(at, key=lambda n: float(np.max(at[n] / limits[n])))
        T = hi
        peaks.update({n: float(np.max(v)) for n, v in peaks_at(T).items()})
    if vmax_speed is not None:
        peaks["speed"] = float(np.max(peak1)) / T
    out = move.with_duration(T)
    out.binding = binding
    out.peak_speed = float(np.max(peak1)) / T
    out.peak_voltage = peaks.get("voltage")
    out.peaks = peaks
    return out


def _check_holding(model: BondGraphModel, path: Pose, s: NDArray, limits: dict) -> None:
    """ParameterError where the holding force, current or voltage somewhere on the path
    already reaches its limit (the peaks tend to these as T → ∞)."""
    F = np.stack([model.holding_forces(path[k]) for k in range(s.size)])
    p = model.params
    hold = {"force": F}
    if p.has_motor:
        hold["current"] = F / p.Kt
        hold["voltage"] = steady_voltage(F / p.Kt, 0.0, p.Ra, p.Kt)
        hold["power"] = hold["voltage"] * hold["current"]
    units = {v[0]: v[2] for v in DYNAMIC_LIMITS.values()}
    for name, lim in limits.items():
        a = np.abs(hold[name])  # (N, 6)
        bad = np.argwhere(a >= lim)
        if bad.size:
            k, leg = bad[0]
            raise ParameterError(
                f"holding {name} {a[k, leg]:.6g} {units[name]} of leg {leg + 1} at path "
                f"fraction s = {s[k]:.3g} already reaches the {name} limit "
                f"{lim[leg]:.6g} {units[name]}: no duration meets it"
            )


__all__ = [
    "DYNAMIC_LIMITS",
    "PROFILES",
    "PointToPoint",
    "point_to_point",
    "time_scaling",
    "time_scaling_kernel",
]
