"""Excitation trajectories for identification (docs/identification.md).

A periodic task-space trajectory, a finite Fourier series per pose coordinate (Swevers,
Ganseman, Tükel, De Schutter, Van Brussel, IEEE Trans. Robot. Autom. 13(5), 1997)::

    c_j(t) = c_j,home + Σ_k=1..K [ a_jk sin(k ω_f t) + b_jk (cos(k ω_f t) − 1) ],  ω_f = 2π/T

for the position (m) and the "xyz" angles (rad) of the platform, so that it starts at home at
rest in its periodic motion's phase and repeats with the period T. Its coefficients minimise
the condition number of the stacked base regressor (:mod:`hexadyn.dynamics.regressor`,
columns scaled to unit norm) over samples of one period, subject to: every leg inside its
stroke with a margin, the workspace limits, and the motor voltages of the inverse dynamics
(V = Ra i + La di/dt + Kt L̇, i = F/Kt) within ±``voltage_limit``: L-BFGS-B on
log cond + a quadratic penalty of the violated limits, keeping the best feasible iterate. ω = E(a) ȧ
(:func:`hexadyn.rotations.angle_rate_matrix`), ω̇ = E ä + Ė ȧ (Ė by a central difference).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize

from hexadyn.control.trajectories import Trajectory
from hexadyn.dynamics.regressor import base_parameters, linear_parameters
from hexadyn.errors import ParameterError, StateError
from hexadyn.pose import Pose
from hexadyn.rotations import angle_rate_matrix

__all__ = ["ExcitationTrajectory", "FourierReference", "excitation_trajectory"]


@dataclass(frozen=True, eq=False)
class ExcitationTrajectory:
    """A designed excitation (module docstring).

    Attributes
    ----------
    t : (N,) s over ``periods`` periods; pose : Pose batch; twist, accel : (N, 6)
    leg_lengths, leg_forces, voltages : (N, 6) m, N, V (the model's inverse dynamics)
    condition_number : of the stacked base regressor over one period (start: ``start_condition``)
    coefficients : (6, K, 2) a_jk, b_jk (m, rad) in the order x, y, z, γ, ϑ, υ
    period : s; base : the base parameters (:class:`~hexadyn.dynamics.regressor.BaseParameters`)
    home : (6,) the series' offset, the home pose's coordinates (m, rad)
    """

    t: NDArray[np.float64]
    pose: Pose
    twist: NDArray[np.float64]
    accel: NDArray[np.float64]
    leg_lengths: NDArray[np.float64]
    leg_forces: NDArray[np.float64]
    voltages: NDArray[np.float64]
    condition_number: float
    start_condition: float
    coefficients: NDArray[np.float64]
    period: float
    base: object
    message: str
    home: NDArray[np.float64]

    def reference(self) -> FourierReference:
        """The designed motion as a :class:`hexadyn.control.trajectories.Trajectory`, for
        ``hexadyn.track`` (the platform is open-loop unstable: track it in closed loop)."""
        return FourierReference(self.coefficients, 2 * np.pi / self.period, self.home,
                                duration=float(self.t[-1]))  # fmt: skip

    def report(self) -> str:
        """One line: the condition number, the largest |V| and the stroke used."""
        return (
            f"excitation: period {self.period:g} s, cond(base regressor) = "
            f"{self.condition_number:.4g} (start {self.start_condition:.4g}), max |V| = "
            f"{np.abs(self.voltages).max():.3g} V, legs {self.leg_lengths.min():.4f}–"
            f"{self.leg_lengths.max():.4f} m; {self.message}"
        )


class FourierReference(Trajectory):
    """The Fourier series of the module docstring as a tracking reference: coordinates
    (x, y, z, γ, ϑ, υ) in m and rad ("xyz" angles), coefficients (6, K, 2)."""

    def __init__(self, coefficients, omega_f: float, home, duration: float | None = None):
        self.coefficients = np.asarray(coefficients, dtype=float)
        self.omega_f = float(omega_f)
        self.home = np.asarray(home, dtype=float)
        self.duration = duration

    def evaluate(self, t):
        t = np.asarray(t, dtype=float)
        q, qd, qdd = _coordinates(self.coefficients, np.atleast_1d(t), self.omega_f, self.home)
        if t.ndim == 0:
            return q[0], qd[0], qdd[0]
        return q, qd, qdd


def _coordinates(c, t, omega_f, home):
    """(c (N, 6), ċ, c̈) of the Fourier series (module docstring)."""
    K = c.shape[1]
    k = np.arange(1, K + 1)
    wt = np.outer(t, k) * omega_f  # (N, K)
    s, co = np.sin(wt), np.cos(wt)
    a, b = c[..., 0], c[..., 1]  # (6, K)
    x = home + s @ a.T + (co - 1.0) @ b.T
    xd = (co * k * omega_f) @ a.T - (s * k * omega_f) @ b.T
    xdd = -(s * (k * omega_f) ** 2) @ a.T - (co * (k * omega_f) ** 2) @ b.T
    return x, xd, xdd


def _motion(c, t, omega_f, home):
    x, xd, xdd = _coordinates(c, t, omega_f, home)
    ang, angd, angdd = x[:, 3:], xd[:, 3:], xdd[:, 3:]
    E = angle_rate_matrix(ang)
    h = 1e-6
    x_p, xd_p, _ = _coordinates(c, t + h, omega_f, home)
    x_m, _, _ = _coordinates(c, t - h, omega_f, home)
    Ed = (angle_rate_matrix(x_p[:, 3:]) - angle_rate_matrix(x_m[:, 3:])) / (2 * h)
    omega = np.einsum("nij,nj->ni", E, angd)
    alpha = np.einsum("nij,nj->ni", E, angdd) + np.einsum("nij,nj->ni", Ed, angd)
    pose = Pose.from_angles(x[:, :3], ang)
    return pose, np.hstack([omega, xd[:, :3]]), np.hstack([alpha, xdd[:, :3]])


def excitation_trajectory(
    model,
    duration: float,
    *,
    harmonics: int = 3,
    period: float | None = None,
    sample_rate: float = 1000.0,
    samples_per_period: int = 60,
    voltage_limit: float = 10.0,
    stroke_margin: float = 0.1,
    amplitude: float = 0.3,
    seed: int = 0,
    max_iterations: int = 30,
) -> ExcitationTrajectory:
    """Design a periodic excitation (module docstring).

    Parameters
    ----------
    model : BondGraphModel
    duration : s, the length of the returned trajectory (a whole number of periods is not
        required)
    harmonics : K; period : s, default min(duration, 10 s) / 2 (at least 0.5 s)
    sample_rate : Hz of the returned samples; samples_per_period : of the design
    voltage_limit : V, bound on |V| of every leg; stroke_margin : the fraction of each
        stroke kept free at both ends
    amplitude : the starting coefficients' scale as a fraction of the free stroke
    seed : of the random start

    Raises
    ------
    ParameterError
        Bad arguments. StateError: no trajectory found inside the limits.
    """
    if not (np.isfinite(duration) and duration > 0):
        raise ParameterError(f"duration = {duration!r} s must be positive")
    if int(harmonics) != harmonics or harmonics < 1:
        raise ParameterError(f"harmonics = {harmonics!r} must be a positive integer")
    plat = model.platform
    if plat.stroke is None or plat.home is None:
        raise ParameterError("the excitation needs a platform with strokes and a home pose")
    T = float(period) if period is not None else max(min(duration, 10.0) / 2.0, 0.5)
    if not T > 0:
        raise ParameterError(f"period = {period!r} s must be positive")
    omega_f = 2 * np.pi / T
    home = np.concatenate([plat.home.position, plat.home.angles()])
    lo, hi = plat.stroke[:, 0], plat.stroke[:, 1]
    span = hi - lo
    lo_m, hi_m = lo + stroke_margin * span, hi - stroke_margin * span
    ts = np.arange(samples_per_period) * (T / samples_per_period)
    p = model.params

    last: dict = {}

    def evaluate(z):
        """(pose, twist, accel, lengths, regressor or None) of the design samples; the last
        z is remembered (the objective asks for it twice)."""
        if last.get("z") is not None and np.array_equal(last["z"], z):
            return last["out"]
        c = z.reshape(6, harmonics, 2)
        pose, v, a = _motion(c, ts, omega_f, home)
        L = plat.inverse_kinematics(pose).lengths
        try:
            Y = model.regressor(pose, v, a)
        except Exception:  # a singular pose: the worst value
            Y = None
        last["z"], last["out"] = z.copy(), (pose, v, a, L, Y)
        return last["out"]

    rng = np.random.default_rng(seed)
    scale = np.array([0.02, 0.02, 0.02, 0.05, 0.05, 0.05]) * amplitude * span.min() / 0.1
    decay = np.arange(1, harmonics + 1)[None, :, None]
    z0 = (rng.normal(size=(6, harmonics, 2)) * scale[:, None, None] / decay).ravel()
    bp = base_parameters(model)
    names = bp.names
    ind = [names.index(n) for n in bp.independent]

    def cond(z):
        Y = evaluate(z)[4]
        if Y is None:
            return 1e12
        Y = Y.reshape(-1, len(names))[:, ind]
        Y = Y / np.maximum(np.linalg.norm(Y, axis=0), 1e-300)
        s = np.linalg.svd(Y, compute_uv=False)
        return float(s[0] / s[-1]) if s[-1] > 0 else 1e12

    def constraints(z):
        pose, v, a, L, Y = evaluate(z)
        g = [(L - lo_m[None]).ravel() / span.min(), (hi_m[None] - L).ravel() / span.min()]
        if Y is None:
            return -np.ones(2 * L.size + 6 * ts.size)
        F = Y @ linear_parameters(model)
        i = F / p.Kt
        di = np.gradient(i, ts, axis=0)
        Ld = np.einsum("nij,nj->ni", plat.jacobian(pose), v)
        V = p.Ra * i + p.La * di + p.Kt * Ld
        g.append((voltage_limit - np.abs(V)).ravel() / voltage_limit)
        return np.concatenate(g)

    c0 = cond(z0)
    best = {"z": z0, "c": c0 if np.all(constraints(z0) >= 0) else np.inf}

    def objective(z):
        g = constraints(z)
        c = cond(z)
        viol = float(np.sum(np.minimum(g, 0.0) ** 2))
        if viol == 0.0 and c < best["c"]:
            best["z"], best["c"] = z.copy(), c
        return np.log(c) + 1e4 * viol

    sol = minimize(
        objective, z0, method="L-BFGS-B", options={"maxiter": max_iterations, "eps": 1e-7}
    )
    z = best["z"]
    if not np.isfinite(best["c"]):
        raise StateError(
            "no excitation inside the strokes and voltage limits was found: lower amplitude, "
            "raise voltage_limit or lengthen the period"
        )
    t = np.arange(int(round(duration * sample_rate)) + 1) / sample_rate
    c = z.reshape(6, harmonics, 2)
    pose, v, a = _motion(c, t, omega_f, home)
    L = plat.inverse_kinematics(pose).lengths
    F = model.regressor(pose, v, a) @ linear_parameters(model)
    i = F / p.Kt
    di = np.gradient(i, t, axis=0)
    Ld = np.einsum("nij,nj->ni", plat.jacobian(pose), v)
    V = p.Ra * i + p.La * di + p.Kt * Ld
    return ExcitationTrajectory(
        t=t, pose=pose, twist=v, accel=a, leg_lengths=L, leg_forces=F, voltages=V,
        condition_number=cond(z), start_condition=c0, coefficients=c, period=T, base=bp,
        message=str(sol.message), home=home,
    )  # fmt: skip
