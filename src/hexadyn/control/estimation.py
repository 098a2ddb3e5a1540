"""State estimation in the sampled closed loop: the extended Kalman filter on the model.

:func:`kalman_controller` puts the filter of :mod:`hexadyn.control.estimation_kernels`
(prediction by the model's rhs and exact Jacobian, discretised per sample; update with the
encoder leg lengths and, optionally, the currents) in front of a controller: the result is a
:class:`~hexadyn.control.compiled.CompiledController` whose step runs the filter and hands the
controller the estimate instead of the forward kinematics of the measured lengths. Its own
state z holds the estimate and the covariance (:data:`~hexadyn.control.estimation_kernels.
N_Z` entries, then the inner controller's state). With :class:`~hexadyn.control.controllers.
LQR` inside it is the LQG controller (:func:`lqg`).
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray

import hexadyn.control.estimation_kernels as ke
from hexadyn.control.closed_loop import rk4_substeps
from hexadyn.control.compiled import (
    CONTROLLER_SIG,
    CompiledController,
    builtin_controller,
    typed_step,
)
from hexadyn.control.controllers import V_LIMIT, make_controller
from hexadyn.control.sensors import Sensors
from hexadyn.errors import ParameterError

#: default process-noise intensities of the filter: angular and linear acceleration
#: ((rad/s²)²·s, (m/s²)²·s) and di/dt (A²/s); the initial σ of the twist and the currents
PROCESS_NOISE = (1e-6, 1e-6, 1e-6)
INITIAL_SIGMA = (1e-3, 1e-2)


#: the filter steps compiled so far, per inner step: id → (inner, step)
_STEPS: dict[int, tuple[Any, Any]] = {}


def _filter_step(inner: Any) -> Any:
    """The step ``filter, then inner(t, x̂, …), then hold u``: a compiled closure over the
    inner step, compiled once per inner step and process (the built-in controllers share
    one)."""
    hit = _STEPS.get(id(inner))
    if hit is not None and hit[0] is inner:
        return hit[1]
    nz, hdr, nd_slot = ke.N_Z, ke.E_HDR, ke.E_NDATA
    estimate, after = ke.ekf_estimate, ke.ekf_after

    @numba.njit(CONTROLLER_SIG)
    def kalman_step(t, x, ref, z, p, u):
        xin = x.copy()
        st = estimate(x, z, p, xin)
        if st != 0:
            return st
        nd = int(p[nd_slot])
        st = inner(t, xin, ref, z[nz:], p[hdr + nd :], u)
        if st != 0:
            return st
        return after(z, p, u)

    _STEPS[id(inner)] = (inner, kalman_step)
    return kalman_step


def kalman_controller(
    model: Any,
    controller: Any,
    *,
    rate: float,
    sensors: Sensors,
    trajectory: Any = None,
    v_limit: float | None = V_LIMIT,
    current_noise: float | None = None,
    process_noise: tuple[float, float, float] = PROCESS_NOISE,
    initial_sigma: tuple[float, float] = INITIAL_SIGMA,
    **controller_kw: Any,
) -> CompiledController:
    """``controller`` fed by the extended Kalman filter on ``model`` (module doc).

    Parameters
    ----------
    model : BondGraphModel
        The filter's model (its rhs, Jacobian and leg kinematics).
    controller : str | ComputedTorque | JointPD | LQR | CompiledController
        The controller that receives the estimate (a name needs ``trajectory``).
    rate : float, Hz
        The sample rate of the run (the filter's period 1/rate and RK4 sub-steps).
    sensors : Sensors
        The run's sensors: encoder variance σ_L² + res²/12, the delay (0 or 1 samples); the
        IMU's angular rate is used where it has ``gyro_noise`` > 0.
    v_limit : float or None, V
        The loop's saturation (the filter predicts with the applied voltages).
    current_noise : float, optional, A
        σ the filter assumes for the measured currents, which it then also updates with;
        default: ``sensors.current_noise`` where > 0, else the currents are not used.
    process_noise : (3,)
        Intensities of the angular and linear acceleration and of di/dt (module constants).
    initial_sigma : (2,)
        Initial σ of the twist (m/s, rad/s) and of the currents (A); the pose starts at the
        first measurement with the encoder variance.

    Returns
    -------
    CompiledController
        n_state = N_Z + the inner controller's; its estimates: :func:`filter_estimates`.
    """
    if not isinstance(sensors, Sensors):
        raise ParameterError(f"sensors must be a Sensors, got {sensors!r}")
    if sensors.delay_samples not in (0, 1):
        raise ParameterError(
            f"the Kalman filter handles delay_samples 0 or 1, got {sensors.delay_samples}"
        )
    if not (np.isfinite(rate) and rate > 0):
        raise ParameterError(f"sampling rate {rate} Hz must be finite and > 0")
    if isinstance(controller, str):
        if trajectory is None:
            raise ParameterError(f"controller {controller!r} by name needs the trajectory")
        controller = make_controller(model, trajectory, controller, **controller_kw)
    inner = controller if isinstance(controller, CompiledController) else None
    if inner is None:
        inner = builtin_controller(controller)
    rl = sensors.length_variance()
    if rl <= 0:
        raise ParameterError("the Kalman filter needs encoder noise or resolution > 0 (m)")
    if current_noise is None and sensors.current_noise > 0:
        current_noise = sensors.current_noise
    ri = -1.0 if current_noise is None else float(current_noise) ** 2
    if current_noise is not None and not (np.isfinite(current_noise) and current_noise > 0):
        raise ParameterError(f"current_noise = {current_noise} A must be finite and > 0")
    data = np.asarray(model.kernel_data, dtype=float)
    hdr = np.zeros(ke.E_HDR)
    hdr[ke.E_TS] = 1.0 / rate
    hdr[ke.E_SUB] = rk4_substeps(model, rate)
    hdr[ke.E_VLIM] = -1.0 if v_limit is None else float(v_limit)
    hdr[ke.E_DELAY] = sensors.delay_samples
    hdr[ke.E_RL], hdr[ke.E_RI] = rl, ri
    hdr[ke.E_QW], hdr[ke.E_QV], hdr[ke.E_QI] = process_noise
    hdr[ke.E_P0V], hdr[ke.E_P0I] = initial_sigma
    hdr[ke.E_NDATA] = data.size
    hdr[ke.E_RG] = sensors.gyro_noise**2 if sensors.imu and sensors.gyro_noise > 0 else -1.0
    p = np.r_[hdr, data, inner.params]
    return CompiledController(
        _filter_step(typed_step(inner.step)),
        p,
        n_state=ke.N_Z + inner.n_state,
        name=f"EKF+{inner.name}",
    )


def lqg(model: Any, trajectory: Any, *, rate: float, sensors: Sensors, **kw: Any):
    """LQG: the :class:`~hexadyn.control.controllers.LQR` on the linearisation fed by the
    extended Kalman filter (:func:`kalman_controller`)."""
    return kalman_controller(model, "lqr", rate=rate, sensors=sensors, trajectory=trajectory, **kw)


def filter_estimates(result: Any) -> NDArray[np.float64]:
    """The estimates (N, 19) the controller of a :func:`kalman_controller` run was given,
    aligned with ``result.x`` (the last row NaN: not recorded)."""
    Z = result.info.get("controller_state")
    if Z is None or Z.ndim != 2 or Z.shape[1] < ke.N_Z:
        raise ParameterError("the result is not a run of a kalman_controller")
    E = np.full((Z.shape[0], 19), np.nan)
    E[:-1] = Z[1:, ke.Z_XC : ke.Z_XC + 19]
    return E


__all__ = ["INITIAL_SIGMA", "PROCESS_NOISE", "filter_estimates", "kalman_controller", "lqg"]
