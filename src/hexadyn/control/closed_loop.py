"""Compiled sampled closed loop of the Stewart platform (issue 7 benchmark, issue 10 "closed-loop
runs at a fixed control rate in compiled code").

:func:`sampled_tracking` runs a zero-order-hold loop of one of the controllers of
:mod:`hexadyn.control.stewart` — :class:`~hexadyn.control.stewart.ComputedTorque`,
:class:`~hexadyn.control.stewart.JointPD` or :class:`~hexadyn.control.stewart.LQR` — on the
papers' model in one numba call (:mod:`hexadyn.control.closed_loop_kernels`): the reference is sampled
on the control grid once, in numpy, before the loop; at each sample the controller computes
the voltages, :class:`~hexadyn.control.stewart.Saturation` clips them, and the plant is advanced
by the same RK4 sub-steps as the numpy twin :func:`hexadyn.control.tracking.simulate_closed_loop`
(tests/test_fast_closed_loop.py: equal to ≤ 1e-9 m / rad). :func:`hexadyn.control.stewart.track`
uses it with ``backend="auto"`` (the default) when it applies (:func:`supports_tracking`).

Measurement noise is not compiled (it needs forward kinematics per sample): noisy runs take
the numpy path.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.dynamics.compiled import (
    BackendError,
    _kernels,
    _params_vector,
    numba_available,
    supports,
)
from hexadyn.errors import SimulationError, SingularityError, StateError


@dataclass
class SampledRun:
    """A compiled sampled run: sample times t (N,) s, states x (N, 19), applied voltages
    u (N, 6) V, raw (unclipped) command u_raw (N, 6) V; ``status`` "completed" or "stopped"
    (a leg left its stroke at a sample; the run ends there), ``message``."""

    t: NDArray[np.float64]
    x: NDArray[np.float64]
    u: NDArray[np.float64]
    u_raw: NDArray[np.float64]
    status: str = "completed"
    message: str = ""
    nfev: int = 0


def _kind(controller: Any) -> int | None:
    from hexadyn.control import stewart as cs

    kinds = {cs.ComputedTorque: 0, cs.JointPD: 1, cs.LQR: 2}
    return kinds.get(type(controller))


def _unwrap(model: Any) -> Any:
    """The numpy model behind a compiled twin (FastModel / NumpyModel), else the model."""
    from hexadyn.dynamics.compiled import _Delegating

    return model.model if isinstance(model, _Delegating) else model


def supports_tracking(controller: Any, plant: Any) -> bool:
    """True if the compiled loop can run ``controller`` (a ComputedTorque, JointPD or LQR
    instance — exact type — on a papers'-legs model) on ``plant`` (papers' legs), numba
    installed."""
    if _kind(controller) is None or not numba_available():
        return False
    return supports(_unwrap(controller.model)) and supports(_unwrap(plant))


def _data(model) -> NDArray[np.float64]:
    plat = model.platform
    return np.ascontiguousarray(
        np.concatenate(
            [
                np.asarray(plat.base_points, dtype=float).ravel(),
                np.asarray(plat.platform_points, dtype=float).ravel(),
                _params_vector(model),
            ]
        )
    )


def _six(v) -> NDArray[np.float64]:
    return np.ascontiguousarray(np.broadcast_to(np.asarray(v, dtype=float), (6,)), dtype=float)


def _matrix_xyz(a: NDArray) -> NDArray[np.float64]:
    """R = R_x(γ) R_y(β) R_z(α) (N, 3, 3) for angles (N, 3) [γ, β, α]: the "xyz" convention
    of :func:`hexadyn.rotations.matrix_from_angles` (scipy intrinsic "XYZ"), written out
    (10× cheaper than scipy's ``from_euler``; equal to it to rounding, tested)."""
    cg, cb, ca = np.cos(a).T
    sg, sb, sa = np.sin(a).T
    R = np.empty(a.shape[:-1] + (3, 3))
    R[:, 0, 0] = cb * ca
    R[:, 0, 1] = -cb * sa
    R[:, 0, 2] = sb
    R[:, 1, 0] = sg * sb * ca + cg * sa
    R[:, 1, 1] = cg * ca - sg * sb * sa
    R[:, 1, 2] = -sg * cb
    R[:, 2, 0] = sg * sa - cg * sb * ca
    R[:, 2, 1] = cg * sb * sa + sg * ca
    R[:, 2, 2] = cg * cb
    return R


def _reference(traj: Any, T: NDArray) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Reference position (n, 3), rotation (n, 3, 3), twist (n, 6), accel (n, 6) at times T:
    one ``evaluate`` where the trajectory derives pose/twist/accel from it (the base class's
    methods), else its own ``pose``, ``twist``, ``accel``."""
    from hexadyn.control.trajectories import Trajectory, _rates

    cls = type(traj)
    n = T.size
    if all(getattr(cls, k) is getattr(Trajectory, k) for k in ("pose", "twist", "accel")):
        q, qd, qdd = (np.broadcast_to(a, (n, 6)) for a in traj.evaluate(T))
        w, wd = _rates(q[:, 3:], qd[:, 3:], qdd[:, 3:])
        pos, R = q[:, :3], _matrix_xyz(q[:, 3:])
        tw, ac = np.concatenate([w, qd[:, :3]], axis=1), np.concatenate([wd, qdd[:, :3]], axis=1)
    else:
        ref = traj.pose(T)
        pos, R, tw, ac = ref.position, ref.rotation, traj.twist(T), traj.accel(T)
    shapes = ((n, 3), (n, 3, 3), (n, 6), (n, 6))
    return tuple(
        np.ascontiguousarray(np.broadcast_to(np.asarray(a, dtype=float), sh))
        for a, sh in zip((pos, R, tw, ac), shapes, strict=True)
    )


def sampled_tracking(
    controller: Any,
    plant: Any,
    x0: NDArray,
    duration: float,
    rate: float,
    *,
    v_limit: float | None,
    substeps: int,
    stroke: NDArray | None,
) -> SampledRun:
    """Run ``controller`` (ComputedTorque, JointPD or LQR) sampled at ``rate`` Hz with a
    zero-order hold on ``plant`` for ``duration`` s (samples t_j = j/rate, j = 0 … ⌊duration·
    rate⌋), ``substeps`` RK4 steps per period, voltages clipped at ±``v_limit`` V (None: no
    limit); the run stops at the first sample where a leg length of the controller's platform
    is outside ``stroke`` (6, 2) m (None: no check). Same scheme as the numpy twin
    (:func:`hexadyn.control.tracking.simulate_closed_loop` with a ZeroOrderHold).

    Raises
    ------
    BackendError
        numba missing, or a controller / plant the kernels do not cover.
    SingularityError
        The controller's inverse dynamics met a singular K^L or Ĩ.
    SimulationError
        The plant's rhs failed (non-finite state, singular K^L) during the run.
    """
    kind = _kind(controller)
    cmodel, plant = _unwrap(getattr(controller, "model", None)), _unwrap(plant)
    if kind is None or not (supports(cmodel) and supports(plant)):
        raise BackendError(
            "the compiled closed loop covers ComputedTorque, JointPD and LQR on the papers' "
            f"model; got {type(controller).__name__}; use backend='numpy'"
        )
    _kernels()  # BackendError with the install hint if numba is missing
    from hexadyn.control import closed_loop_kernels as kc

    Ts = 1.0 / rate
    nsteps = int(np.floor(duration / Ts + 1e-9))
    T = np.arange(nsteps + 1) * Ts
    TR, RR, VR, AR = _reference(controller.trajectory, T)
    K = np.zeros((6, 18))
    kc_gain = 0.0
    if kind == kc.CTC:
        kp, kd = _six(controller.gains.kp), _six(controller.gains.kd)
        kc_gain = float(controller.current_gain)
    elif kind == kc.PD:
        kp, kd = _six(controller.kp), _six(controller.kd)
        kc_gain = float(controller.current_gain)
    else:
        kp, kd = np.zeros(6), np.zeros(6)
        K = np.ascontiguousarray(controller.K, dtype=float)
    has_stroke = stroke is not None
    st_arr = np.ascontiguousarray(stroke if has_stroke else np.zeros((6, 2)), dtype=float)
    n = T.size
    X = np.empty((n, 19))
    U = np.empty((n, 6))
    UR = np.empty((n, 6))
    info = np.zeros(4)
    x0 = np.ascontiguousarray(x0, dtype=float)
    if x0.shape != (19,):
        raise StateError(f"x0 must have shape (19,), got {x0.shape}")
    status = kc.sampled_loop(
        kind, x0, TR, RR, VR, AR, kp, kd, kc_gain, K, _data(cmodel), _data(plant),
        Ts, nsteps, int(substeps), -1.0 if v_limit is None else float(v_limit), st_arr,
        has_stroke, X, U, UR, info,
    )  # fmt: skip
    rows = int(info[0])
    j = int(info[3])
    if status == kc.CTL_FAILED:
        raise SingularityError(
            f"controller's inverse dynamics failed at t = {T[j]:.6g} s: "
            + _describe(int(info[1]), info[2], cmodel)
        )
    if status == kc.PLANT_FAILED:
        raise SimulationError(
            f"sampled closed-loop run failed at t = {T[j]:.6g} s: "
            + _describe(int(info[1]), info[2], plant)
        )
    msg = ""
    st = "completed"
    if status == kc.STOPPED:
        st, msg = "stopped", f"stop condition reached at t = {T[rows - 1]:.6g} s"
    nfev = 4 * int(substeps) * (rows - 1)
    return SampledRun(T[:rows], X[:rows], U[:rows], UR[:rows], st, msg, nfev)


def _describe(status: int, info: float, model) -> str:
    k = _kernels()
    if status == k.BAD_STATE:
        return f"state x[{int(info)}] is not finite"
    if status == k.BAD_INPUT:
        return f"input u[{int(info)}] is not finite"
    if status == k.ZERO_QUAT:
        return "state quaternion is zero"
    if status == k.SINGULAR_KL:
        return (
            f"leg Jacobian K^L is singular (|det K^L|/Π|K^L_i| = {info:.3e} "
            f"< {k.SINGULAR_HADAMARD:.0e})"
        )
    if status == k.NOT_PD:
        return "the virtual inertia Ĩ is not positive definite"
    if status == k.ZERO_LEG:
        return "a leg has zero length"
    return f"compiled kernel status {status}"  # pragma: no cover


__all__ = ["SampledRun", "sampled_tracking", "supports_tracking"]
