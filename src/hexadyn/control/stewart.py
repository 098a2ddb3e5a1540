"""The Stewart platform's control in one namespace: ``from hexadyn.control import stewart as
cs`` then ``cs.track(model, ref, "ctc", duration=..., rate=...)``.

The names of :mod:`hexadyn.control.controllers` (the built-in controllers),
:mod:`hexadyn.control.closed_loop` (the sampled loop and ``track``) and
:mod:`hexadyn.control.compiled` (a user's compiled controller), gathered for scripts written
against earlier hexadyn versions, where this module held them; nothing is defined here.
"""

from __future__ import annotations

from hexadyn.control.closed_loop import default_circle, track
from hexadyn.control.compiled import (
    CONTROLLER_SIG,
    CompiledController,
    leg_lengths,
    reference_leg_lengths,
)
from hexadyn.control.controllers import LQR, ComputedTorque, JointPD, Saturation
from hexadyn.control.metrics import StewartTracking

__all__ = [
    "CONTROLLER_SIG",
    "LQR",
    "CompiledController",
    "ComputedTorque",
    "JointPD",
    "Saturation",
    "StewartTracking",
    "default_circle",
    "leg_lengths",
    "reference_leg_lengths",
    "track",
]
