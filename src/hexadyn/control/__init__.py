"""Trajectory-tracking control.

* :mod:`hexadyn.control.trajectories` — mechanism-independent reference trajectories and
  the workspace check.
* :mod:`hexadyn.control.tracking` — gains from ω_n and ζ, closed-loop runs (continuous or
  zero-order hold, measurement noise), metrics, CSV and plots.
* :mod:`hexadyn.control.liu321` — the orthogonal 3-2-1 platform's scenario and computed-torque
  controllers (liu321.md §7–§9).
* :mod:`hexadyn.control.stewart` — the Stewart platform's voltage-limited controllers
  (joint PD with gravity compensation, task-space computed torque, LQR) and :func:`track`.
"""

from hexadyn.control.stewart import LQR, ComputedTorque, JointPD, Saturation, StewartTracking, track
from hexadyn.control.tracking import (
    Gains,
    TrackingResult,
    ZeroOrderHold,
    design_gains,
    pd_error_response,
    simulate_closed_loop,
    tracking_metrics,
)
from hexadyn.control.trajectories import (
    Ellipse,
    Hold,
    Sampled,
    Sinusoid,
    Step,
    Trajectory,
    check_workspace,
)

__all__ = [
    "LQR",
    "ComputedTorque",
    "Ellipse",
    "JointPD",
    "Saturation",
    "StewartTracking",
    "track",
    "Gains",
    "Hold",
    "Sampled",
    "Sinusoid",
    "Step",
    "TrackingResult",
    "Trajectory",
    "ZeroOrderHold",
    "check_workspace",
    "design_gains",
    "pd_error_response",
    "simulate_closed_loop",
    "tracking_metrics",
]
