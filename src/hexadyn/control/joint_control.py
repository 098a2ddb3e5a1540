"""Decentralised joint controllers of the compiled sampled loop: :func:`joint_pid` (PID per
leg with gravity feed-forward) and :func:`integral_force_feedback` (active damping with leg
force sensors), both :class:`~hexadyn.control.compiled.CompiledController` s whose laws are
the kernels of :mod:`hexadyn.control.joint_kernels`.
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np

import hexadyn.control.joint_kernels as kj
from hexadyn.control.compiled import (
    CONTROLLER_SIG,
    CompiledController,
    builtin_controller,
    typed_step,
)
from hexadyn.errors import ParameterError

#: default joint PID gains: k_P V/m, k_I V/(m·s), k_D V·s/m, integral voltage bound V
PID_GAINS = (1e4, 1e5, 150.0, 2.0)


def joint_pid(
    model: Any,
    *,
    rate: float,
    kp: float = PID_GAINS[0],
    ki: float = PID_GAINS[1],
    kd: float = PID_GAINS[2],
    v_integral: float = PID_GAINS[3],
) -> CompiledController:
    """The decentralised joint PID with gravity feed-forward of ``model``
    (:func:`~hexadyn.control.joint_kernels.joint_pid_step`) at ``rate`` Hz: gains kp V/m,
    ki V/(m·s), kd V·s/m, the integral term bounded by ±v_integral V (anti-windup)."""
    for name, v in (("kp", kp), ("ki", ki), ("kd", kd), ("v_integral", v_integral)):
        if not (np.isfinite(v) and v >= 0):
            raise ParameterError(f"{name} = {v} must be finite and >= 0")
    if not (np.isfinite(rate) and rate > 0):
        raise ParameterError(f"sampling rate {rate} Hz must be finite and > 0")
    p = np.r_[kp, ki, kd, v_integral, 1.0 / rate, model.kernel_data]
    return CompiledController(kj.joint_pid_step, p, n_state=6, name="joint PID")


#: the IFF steps compiled so far, per inner step: id → (inner, step)
_STEPS: dict[int, tuple[Any, Any]] = {}


def _iff_step(inner: Any) -> Any:
    """``inner``, then the IFF term (a compiled closure, once per inner step and process)."""
    hit = _STEPS.get(id(inner))
    if hit is not None and hit[0] is inner:
        return hit[1]
    nf, nw, filt = kj.N_IFF, kj.N_IFF_STATE, kj.iff_filter

    @numba.njit(CONTROLLER_SIG)
    def iff_step(t, x, ref, z, p, u):
        st = inner(t, x, ref, z[nw:], p[nf:], u)
        if st != 0:
            return st
        filt(x, z[0:nw], p[0:nf], u)
        return 0

    _STEPS[id(inner)] = (inner, iff_step)
    return iff_step


def integral_force_feedback(
    controller: Any, *, rate: float, gain: float, corner: float = 0.0
) -> CompiledController:
    """``controller`` (a CompiledController or a built-in instance) with integral force
    feedback u_i −= g/(s + ω_i) (F̃_i − F̃_i(0)) (:func:`~hexadyn.control.joint_kernels.iff_filter`):
    ``gain`` g V/(N·s), ``corner`` ω_i rad/s. The run needs ``Sensors(force_sensors=True)``
    (the forces are read from the measured vector)."""
    if not (np.isfinite(gain) and gain >= 0):
        raise ParameterError(f"IFF gain = {gain} V/(N s) must be finite and >= 0")
    if not (np.isfinite(corner) and corner >= 0):
        raise ParameterError(f"IFF corner = {corner} rad/s must be finite and >= 0")
    inner = controller if isinstance(controller, CompiledController) else None
    if inner is None:
        inner = builtin_controller(controller)
    p = np.zeros(kj.N_IFF)
    p[kj.I_GAIN], p[kj.I_CORNER], p[kj.I_TS] = gain, corner, 1.0 / rate
    return CompiledController(
        _iff_step(typed_step(inner.step)),
        np.r_[p, inner.params],
        n_state=kj.N_IFF_STATE + inner.n_state,
        name=f"IFF+{inner.name}",
    )


__all__ = ["PID_GAINS", "integral_force_feedback", "joint_pid"]
