"""Zero-phase smoothing and differentiation of measured runs (docs/identification.md).

The filter is a Savitzky–Golay filter (:func:`scipy.signal.savgol_filter`, polynomial order
4, ``mode="interp"``): a symmetric FIR, hence zero-phase (no lag between a signal and its
derivatives, which would bias every inertial parameter), and its derivatives are those of
the local least-squares polynomial, exact for polynomials up to order 4 inside the window.
The window is set from a cutoff frequency by Schafer's rule (R. W. Schafer, "What is a
Savitzky–Golay filter?", IEEE Signal Processing Magazine 28(4), 2011: the −3 dB frequency
of order p and half-width M is about (p + 1)/(3.2 M − 4.6) times the Nyquist frequency).
Every signal of one equation (lengths, currents, voltages, forces) passes through the same
filter ("parallel filtering"), so the filter's small attenuation acts alike on both sides.

The platform's motion comes from the measured leg lengths: the forward kinematics of every
raw sample (Newton from the previous solution), then the same filter on the position and on
the quaternion (w, x, y, z; sign kept continuous), with ω = 2 vec(q̇ ⊗ q*) and
ω̇ = 2 vec(q̈ ⊗ q*) in the base frame (q̇ = ½ [0; ω] ⊗ q, docs/model.md §2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.signal import savgol_coeffs, savgol_filter

from hexadyn.errors import StateError
from hexadyn.pose import Pose
from hexadyn.rotations import quat_multiply_wxyz

__all__ = [
    "FilteredRun",
    "POLYORDER",
    "UNIFORM_TOL",
    "check_uniform",
    "filter_run",
    "savgol_half_width",
]

#: the Savitzky–Golay polynomial order
POLYORDER = 4
#: default cutoff frequency, Hz
DEFAULT_CUTOFF = 20.0


def savgol_half_width(sample_rate: float, cutoff: float, polyorder: int = POLYORDER) -> int:
    """Half-width M (window 2M + 1 samples) whose −3 dB frequency is about ``cutoff`` Hz
    (Schafer's rule, module docstring); at least polyorder // 2 + 1."""
    if not (cutoff > 0 and np.isfinite(cutoff)):
        raise StateError(f"filter cutoff = {cutoff!r} Hz must be a positive frequency")
    nyq = 0.5 * sample_rate
    if cutoff >= nyq:
        raise StateError(
            f"filter cutoff = {cutoff:g} Hz must be below the Nyquist frequency {nyq:g} Hz"
        )
    m = ((polyorder + 1) * nyq / cutoff + 4.6) / 3.2
    return max(int(round(m)), polyorder // 2 + 1)


def smooth(x: NDArray, m: int, dt: float, deriv: int = 0) -> NDArray[np.float64]:
    """The filter (module docstring) along axis 0 of x: its ``deriv``-th derivative (per s)."""
    return savgol_filter(x, 2 * m + 1, POLYORDER, deriv=deriv, delta=dt, axis=0, mode="interp")


@dataclass(frozen=True, eq=False)
class FilteredRun:
    """A run after the filter: the platform's motion and the filtered signals.

    Attributes
    ----------
    t : (N,) s; pose : Pose batch (N); twist, accel : (N, 6) [ω, ṫ], [ω̇, ẗ] (base frame)
    quaternion : (N, 4) unit, scalar first
    L, Ld : (N, 6) filtered leg lengths (m) and rates (m/s); L_raw : (N, 6) as measured
    inputs : (N, 6) filtered voltages or forces; currents, current_rates : (N, 6) or None
    half_width : M of the window (2M + 1 samples); valid : (N,) bool, samples at least M
        from the ends
    noise_L, noise_i : estimated white-noise levels of the lengths (m) and currents (A)
    """

    t: NDArray[np.float64]
    pose: Pose
    quaternion: NDArray[np.float64]
    twist: NDArray[np.float64]
    accel: NDArray[np.float64]
    L: NDArray[np.float64]
    Ld: NDArray[np.float64]
    L_raw: NDArray[np.float64]
    inputs: NDArray[np.float64]
    currents: NDArray[np.float64] | None
    current_rates: NDArray[np.float64] | None
    half_width: int
    valid: NDArray[np.bool_]
    noise_L: float
    noise_i: float | None


def _noise(raw: NDArray, m: int, dt: float) -> float:
    """The white-noise level of ``raw`` from its residual to the filter (its variance is
    σ² (1 − c₀), c₀ the window's centre coefficient)."""
    if raw.shape[0] < 2 * m + 1:
        return 0.0
    c0 = savgol_coeffs(2 * m + 1, POLYORDER)[m]
    res = raw - smooth(raw, m, dt)
    core = res[m:-m] if m else res
    return float(np.sqrt(np.mean(core**2) / (1.0 - c0)))


#: the largest deviation of a sample interval from the median period, relative, that the
#: filter accepts (timestamps printed with six decimals at 1 kHz deviate by up to 5e-4)
UNIFORM_TOL = 1e-3


def check_uniform(name: str, t: NDArray[np.float64]) -> None:
    """Raise StateError naming the worst sample interval where ``t`` is not uniform to
    :data:`UNIFORM_TOL` of its median period (the filter's coefficients assume one period)."""
    dts = np.diff(t)
    dt = float(np.median(dts))
    dev = np.abs(dts - dt)
    k = int(np.argmax(dev))
    if dev[k] > UNIFORM_TOL * dt:
        raise StateError(
            f"{name}: the filter needs uniform sampling: the interval t[{k + 1}] - t[{k}] = "
            f"{dts[k]:.6g} s at t = {t[k]:.6g} s differs from the median period {dt:.6g} s by "
            f"{dev[k] / dt:.3g} of it (limit {UNIFORM_TOL:g}); resample the log"
        )


def filter_run(platform, run, cutoff: float = DEFAULT_CUTOFF) -> FilteredRun:
    """The filtered motion and signals of a Measurement (module docstring).

    Raises
    ------
    StateError
        A run shorter than the filter window or not uniformly sampled (:func:`check_uniform`).
    KinematicsError, SingularityError
        The forward kinematics fails at a sample.
    """
    t = run.t
    dt = run.sample_period
    check_uniform(run.name, t)
    m = savgol_half_width(1.0 / dt, cutoff)
    if len(run) < 2 * m + 1 + 2 * m:
        raise StateError(
            f"{run.name}: {len(run)} samples are too few for the filter window of {2 * m + 1} "
            f"samples ({cutoff:g} Hz cutoff at {1 / dt:g} Hz); need at least {4 * m + 1}"
        )
    raw = run.leg_lengths
    poses = platform.forward_kinematics(raw, check_stroke=False, return_info=True)[0]
    q = poses.quaternion(scalar_first=True)
    flip = np.cumprod(np.where(np.sum(q[1:] * q[:-1], axis=1) < 0.0, -1.0, 1.0))
    q[1:] *= flip[:, None]
    pos = [smooth(poses.position, m, dt, d) for d in range(3)]
    qs = [smooth(q, m, dt, d) for d in range(3)]
    qn = qs[0] / np.linalg.norm(qs[0], axis=1)[:, None]
    conj = qn * np.array([1.0, -1.0, -1.0, -1.0])
    omega = 2.0 * quat_multiply_wxyz(qs[1], conj)[:, 1:]
    alpha = 2.0 * quat_multiply_wxyz(qs[2], conj)[:, 1:]
    pose = Pose.from_quaternion(pos[0], qn, scalar_first=True)
    valid = np.zeros(len(run), dtype=bool)
    valid[m:-m] = True
    cur = run.currents
    return FilteredRun(
        t=t,
        pose=pose,
        quaternion=qn,
        twist=np.hstack([omega, pos[1]]),
        accel=np.hstack([alpha, pos[2]]),
        L=smooth(raw, m, dt),
        Ld=smooth(raw, m, dt, 1),
        L_raw=raw,
        inputs=smooth(run.inputs, m, dt),
        currents=None if cur is None else smooth(cur, m, dt),
        current_rates=None if cur is None else smooth(cur, m, dt, 1),
        half_width=m,
        valid=valid,
        noise_L=_noise(raw, m, dt),
        noise_i=None if cur is None else _noise(cur, m, dt),
    )
