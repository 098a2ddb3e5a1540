"""The sensors of a sampled closed loop: :class:`Sensors`.

The compiled loop (:func:`hexadyn.control.closed_loop_kernels.sampled_loop`, its measurement
:func:`~hexadyn.control.closed_loop_kernels._measure`) measures, at every sample t_j:

* the leg lengths by encoders: L̃ = res · round((L + n_L)/res), n_L ~ N(0, σ_L²) (no rounding
  for res = 0); the measured pose is the forward kinematics of L̃ from the true pose;
* the currents of the drives: ĩ = i + n_i (``current_noise``);
* optionally the leg forces F̃ = Kt i + n_F (the force the drive puts into the leg: the legs
  of the model are rigid, so an in-line load cell reads the actuator force);
* optionally an IMU on the platform: ω̃ = Rᵀ ω + n_ω and f̃ = Rᵀ (ẗ − g) + n_f (angular rate
  and specific force in the platform frame, ẗ from the plant's rhs);

and holds the measurement: the controller at t_j acts on the measurement of sample
j − delay (of sample 0 before that) — with ``delay_samples = 1`` the computational delay of
one sample. The controller step receives the measured state (19,) followed by the raw
readings (:data:`~hexadyn.control.closed_loop_kernels.N_MEAS` = 37 entries: see
:data:`MEASURED`). All noise is drawn before the run from the seeded generator.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

import hexadyn.control.closed_loop_kernels as kc
from hexadyn.errors import ParameterError

#: the entries of the measured vector a controller step receives with sensors: name → slice
MEASURED = {
    "state": slice(0, 19),
    "lengths": slice(kc.M_LENGTHS, kc.M_LENGTHS + 6),
    "forces": slice(kc.M_FORCES, kc.M_FORCES + 6),
    "angular_rate": slice(kc.M_GYRO, kc.M_GYRO + 3),
    "specific_force": slice(kc.M_ACCEL, kc.M_ACCEL + 3),
}


def _nonneg(name: str, value: float) -> float:
    v = float(value)
    if not (np.isfinite(v) and v >= 0):
        raise ParameterError(f"{name} = {value} must be finite and >= 0")
    return v


@dataclass(frozen=True)
class Sensors:
    """Encoders, optional leg force sensors and IMU, and the sample-and-hold delay of a
    sampled :func:`~hexadyn.control.closed_loop.track` run (module doc).

    Parameters
    ----------
    encoder_resolution : float, m
        Quantisation step of the leg-length encoders (0: none).
    encoder_noise : float, m
        σ of the Gaussian noise on the leg lengths (before quantisation).
    delay_samples : int
        Samples between a measurement and the controller acting on it (default 1).
    force_sensors : bool
        Leg force sensors fitted; ``force_noise`` σ in N.
    imu : bool
        Platform IMU fitted; ``gyro_noise`` σ in rad/s, ``accel_noise`` σ in m/s².
    current_noise : float, A
        σ of the drives' current measurement (the measured state's currents).
    twist : "true" | "difference"
        The measured state's twist: the plant's (default), or the backward difference of the
        measured poses (ṫ = Δt/T_s, ω = rotvec(R_j R_{j−1}ᵀ)/T_s; zero at the first sample).

    Examples
    --------
    >>> s = Sensors(encoder_resolution=1e-6, encoder_noise=1e-5)
    >>> s.config()
    array([1.e-06, 1.e+00, 0.e+00, 0.e+00, 1.e+00, 0.e+00])
    """

    encoder_resolution: float = 0.0
    encoder_noise: float = 0.0
    delay_samples: int = 1
    force_sensors: bool = False
    force_noise: float = 0.0
    imu: bool = False
    gyro_noise: float = 0.0
    accel_noise: float = 0.0
    current_noise: float = 0.0
    twist: str = "true"

    def __post_init__(self) -> None:
        for name in ("encoder_resolution", "encoder_noise", "force_noise", "gyro_noise",
                     "accel_noise", "current_noise"):  # fmt: skip
            _nonneg(name, getattr(self, name))
        if self.twist not in ("true", "difference"):
            raise ParameterError(f"twist = {self.twist!r} must be 'true' or 'difference'")
        d = self.delay_samples
        if isinstance(d, bool) or int(d) != d or d < 0:
            raise ParameterError(f"delay_samples = {d} must be an integer >= 0")

    def config(self) -> NDArray[np.float64]:
        """The sensor vector (:data:`~hexadyn.control.closed_loop_kernels.N_SENS`,) of the
        loop kernel."""
        c = np.zeros(kc.N_SENS)
        c[kc.S_RES] = self.encoder_resolution
        c[kc.S_DELAY] = int(self.delay_samples)
        c[kc.S_FORCE] = float(bool(self.force_sensors))
        c[kc.S_IMU] = float(bool(self.imu))
        c[kc.S_EXT] = 1.0
        c[kc.S_VEL] = float(self.twist == "difference")
        return c

    def draw(self, n: int, rng: np.random.Generator) -> NDArray[np.float64] | None:
        """The noise (n, 24) of n samples (leg lengths m, forces N, angular rate rad/s,
        specific force m/s², currents A), None without noise. The leg-length columns are
        drawn first, as ``rng.normal(0, σ_L, (n, 6))``."""
        sig = np.r_[
            np.full(6, self.encoder_noise),
            np.full(6, self.force_noise if self.force_sensors else 0.0),
            np.full(3, self.gyro_noise if self.imu else 0.0),
            np.full(3, self.accel_noise if self.imu else 0.0),
            np.full(6, self.current_noise),
        ]
        if not np.any(sig):
            return None
        out = np.zeros((n, 24))
        out[:, :6] = rng.normal(0.0, self.encoder_noise, (n, 6))
        if np.any(sig[6:]):
            out[:, 6:] = rng.normal(0.0, 1.0, (n, 18)) * sig[6:]
        return out

    def length_variance(self) -> float:
        """The variance of an encoder reading about the true length, m²: σ_L² + res²/12."""
        return self.encoder_noise**2 + self.encoder_resolution**2 / 12.0


__all__ = ["MEASURED", "Sensors"]
