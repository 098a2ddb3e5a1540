"""Trajectory-tracking control.

* :mod:`hexadyn.control.trajectories` — mechanism-independent reference trajectories and
  the workspace check.
* :mod:`hexadyn.control.tracking` — gains from ω_n and ζ, the analytic error response, and
  closed-loop runs of Python controllers (continuous or zero-order hold, measurement noise).
* :mod:`hexadyn.control.metrics` — tracking results: RMS / max error, settling time, peak
  input, saturation, energy, CSV; :mod:`hexadyn.control.plots` — their figures.
* :mod:`hexadyn.control.controllers` — the Stewart platform's voltage-limited controllers
  (joint PD with gravity compensation, task-space computed torque, LQR), their laws written
  once in :mod:`hexadyn.control.closed_loop_kernels`.
* :mod:`hexadyn.control.compiled` — :class:`~hexadyn.control.compiled.CompiledController`:
  a user's numba controller step, run by the compiled sampled loop like the built-in ones.
* :mod:`hexadyn.control.sensors` — :class:`~hexadyn.control.sensors.Sensors`: encoders
  (quantisation, noise), leg force sensors, IMU and the sample-and-hold delay of the loop.
* :mod:`hexadyn.control.estimation` — the extended Kalman filter on the model in front of a
  controller (:func:`~hexadyn.control.estimation.kalman_controller`) and LQG.
* :mod:`hexadyn.control.joint_control` — the joint PID with gravity feed-forward and
  integral force feedback, compiled steps of :mod:`hexadyn.control.joint_kernels`.
* :mod:`hexadyn.control.closed_loop` — :func:`~hexadyn.control.closed_loop.track`: Stewart
  runs, sampled ones in one compiled call.
* :mod:`hexadyn.control.liu321` — the orthogonal 3-2-1 platform's scenario and computed-torque
  controllers (docs/orthogonal.md §6).
"""

from hexadyn.control.closed_loop import default_circle, track
from hexadyn.control.compiled import (
    CONTROLLER_SIG,
    CompiledController,
    leg_lengths,
    reference_leg_lengths,
)
from hexadyn.control.controllers import LQR, ComputedTorque, JointPD, Saturation
from hexadyn.control.estimation import filter_estimates, kalman_controller, lqg
from hexadyn.control.joint_control import integral_force_feedback, joint_pid
from hexadyn.control.metrics import StewartTracking, TrackingResult, tracking_metrics
from hexadyn.control.sensors import Sensors
from hexadyn.control.tracking import (
    Gains,
    ZeroOrderHold,
    design_gains,
    pd_error_response,
    simulate_closed_loop,
)
from hexadyn.control.trajectories import (
    Ellipse,
    Hold,
    Sampled,
    Sinusoid,
    StepReference,
    Trajectory,
    check_workspace,
)

__all__ = [
    "CONTROLLER_SIG",
    "LQR",
    "CompiledController",
    "ComputedTorque",
    "Ellipse",
    "Gains",
    "Hold",
    "JointPD",
    "Sampled",
    "Saturation",
    "Sensors",
    "Sinusoid",
    "StepReference",
    "StewartTracking",
    "TrackingResult",
    "Trajectory",
    "ZeroOrderHold",
    "check_workspace",
    "default_circle",
    "design_gains",
    "filter_estimates",
    "integral_force_feedback",
    "joint_pid",
    "kalman_controller",
    "leg_lengths",
    "lqg",
    "pd_error_response",
    "reference_leg_lengths",
    "simulate_closed_loop",
    "track",
    "tracking_metrics",
]
