"""Closed-loop runs of the Stewart platform: :func:`track`.

A sampled run (``rate`` given) of :class:`~hexadyn.control.controllers.ComputedTorque`,
:class:`~hexadyn.control.controllers.JointPD` or :class:`~hexadyn.control.controllers.LQR`
on a :class:`~hexadyn.dynamics.model.BondGraphModel` (papers' or two-body legs) is one
compiled call, :func:`sampled_run` (:func:`hexadyn.control.closed_loop_kernels.sampled_loop`): the
reference is sampled on the control grid once, before the loop; at each sample the optional
leg-length noise (drawn before the loop from the seeded generator) is applied, the controller
computes the voltages, they are clipped at ±v_limit and held while the plant is advanced by
RK4 sub-steps short enough for the −Ra/La electrical pole; the run stops where a leg leaves
its stroke.

Plain callables ``V = f(t, x)``, and plants that are not BondGraphModels, run the same
zero-order hold in Python (:func:`hexadyn.control.tracking.simulate_closed_loop`, about
60× slower); continuous runs (no ``rate``) integrate the controller with ``solve_ivp``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hexadyn.control.closed_loop_kernels as kc
from hexadyn.control.controllers import (
    LQR,
    V_LIMIT,
    ComputedTorque,
    JointPD,
    Saturation,
    make_controller,
)
from hexadyn.control.metrics import StewartTracking
from hexadyn.control.tracking import ControlLoopRun, ZeroOrderHold, simulate_closed_loop
from hexadyn.control.trajectories import (
    LABELS,
    UNITS,
    Trajectory,
    angular_rates,
    check_workspace,
    circle,
)
from hexadyn.dynamics.model import POS, QUAT, BondGraphModel
from hexadyn.dynamics.model_kernels import SINGULAR_HADAMARD
from hexadyn.dynamics.params import (
    BAD_INPUT,
    BAD_STATE,
    NOT_PD,
    SINGULAR_KL,
    SPIN,
    ZERO_LEG,
    ZERO_QUAT,
)
from hexadyn.errors import (
    KinematicsError,
    ParameterError,
    SimulationError,
    SingularityError,
    StateError,
)
from hexadyn.pose import Pose
from hexadyn.rotations import matrix_from_quat_wxyz, quat_wxyz_from_matrix

#: controller class -> kind of the compiled loop
_KINDS = {ComputedTorque: kc.CTC, JointPD: kc.PD, LQR: kc.LQR}


def default_circle(model: Any, radius: float = 0.02, frequency: float = 0.5) -> Trajectory:
    """The "20 mm, 0.5 Hz circle": horizontal, centred at the platform's home pose; radius m,
    frequency Hz."""
    home = model.platform.home
    centre = np.r_[home.position, home.angles()]
    return circle(centre, radius, frequency, plane=(0, 1))


# --------------------------------------------------------------------------- compiled loop
def has_loop_kernels(model: Any) -> bool:
    """True if the compiled loop covers ``model`` as controller model or plant: a
    :class:`~hexadyn.dynamics.model.BondGraphModel` (papers' or two-body legs)."""
    return isinstance(model, BondGraphModel)


def runs_compiled(controller: Any, plant: Any) -> bool:
    """True if :func:`sampled_run` covers ``controller`` (a ComputedTorque, JointPD or LQR —
    exact type — whose model has loop kernels) on ``plant``."""
    return (
        type(controller) in _KINDS
        and has_loop_kernels(controller.model)
        and has_loop_kernels(plant)
    )


def sample_reference(
    trajectory: Trajectory, T: NDArray
) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Reference position (n, 3) m, rotation (n, 3, 3), twist (n, 6) and acceleration (n, 6)
    at times T (n,) s: one ``evaluate`` where the trajectory derives its pose, twist and
    acceleration from it (the :class:`Trajectory` methods), else its own methods."""
    cls = type(trajectory)
    n = T.size
    if all(getattr(cls, k) is getattr(Trajectory, k) for k in ("pose", "twist", "accel")):
        q, qd, qdd = (np.broadcast_to(a, (n, 6)) for a in trajectory.evaluate(T))
        w, wd = angular_rates(q[:, 3:], qd[:, 3:], qdd[:, 3:])
        pos = q[:, :3]
        R = np.empty((n, 3, 3))
        kc.rotations_xyz(np.ascontiguousarray(q[:, 3:]), R)
        tw, ac = np.concatenate([w, qd[:, :3]], axis=1), np.concatenate([wd, qdd[:, :3]], axis=1)
    else:
        ref = trajectory.pose(T)
        pos, R, tw, ac = ref.position, ref.rotation, trajectory.twist(T), trajectory.accel(T)
    shapes = ((n, 3), (n, 3, 3), (n, 6), (n, 6))
    return tuple(
        np.ascontiguousarray(np.broadcast_to(np.asarray(a, dtype=float), sh))
        for a, sh in zip((pos, R, tw, ac), shapes, strict=True)
    )


def _six(v: Any) -> NDArray[np.float64]:
    return np.ascontiguousarray(np.broadcast_to(np.asarray(v, dtype=float), (6,)), dtype=float)


def sampled_run(
    controller: Any,
    plant: Any,
    x0: NDArray,
    duration: float,
    rate: float,
    *,
    v_limit: float | None,
    substeps: int,
    stroke: NDArray | None,
    noise: NDArray | None = None,
) -> ControlLoopRun:
    """Run ``controller`` (ComputedTorque, JointPD or LQR) sampled at ``rate`` Hz with a
    zero-order hold on ``plant`` for ``duration`` s (samples t_j = j/rate, j = 0 … ⌊duration·
    rate⌋), in one compiled call.

    ``substeps`` RK4 steps per period; voltages clipped at ±``v_limit`` V (None: no limit);
    the run stops at the first sample where a leg length of the controller's platform is
    outside ``stroke`` (6, 2) m (None: no check). ``noise`` (n, 6) m, one row per sample, is
    added to the leg lengths the controller measures (the measured pose is their forward
    kinematics). Returns the samples with the applied and the raw voltages.

    Raises
    ------
    ParameterError
        A controller or plant the compiled loop does not cover (:func:`runs_compiled`).
    SingularityError
        The controller's inverse dynamics met a singular K^L or Ĩ.
    KinematicsError
        Forward kinematics of the noisy leg lengths failed.
    SimulationError
        The plant's rhs failed (non-finite state, singular K^L) during the run.
    """
    if not runs_compiled(controller, plant):
        raise ParameterError(
            "the compiled closed loop covers ComputedTorque, JointPD and LQR on a "
            f"BondGraphModel; got {type(controller).__name__} on {type(plant).__name__}"
        )
    kind = _KINDS[type(controller)]
    cmodel = controller.model
    Ts = 1.0 / rate
    nsteps = int(np.floor(duration / Ts + 1e-9))
    T = np.arange(nsteps + 1) * Ts
    n = T.size
    TR, RR, VR, AR = sample_reference(controller.trajectory, T)
    K = np.zeros((6, 18))
    gain_i = 0.0
    kp, kd = np.zeros(6), np.zeros(6)
    if kind == kc.CTC:
        kp, kd = controller.outer_gains
        gain_i = float(controller.current_gain)
    elif kind == kc.PD:
        kp, kd = controller.leg_gains
        gain_i = float(controller.current_gain)
    else:
        K = np.ascontiguousarray(controller.K, dtype=float)
    has_stroke = stroke is not None
    st_arr = np.ascontiguousarray(stroke if has_stroke else np.zeros((6, 2)), dtype=float)
    has_noise = noise is not None
    nz = np.ascontiguousarray(noise if has_noise else np.zeros((1, 6)), dtype=float)
    if has_noise and nz.shape != (n, 6):
        raise ParameterError(f"noise must have shape ({n}, 6), one row per sample; got {nz.shape}")
    x0 = np.ascontiguousarray(x0, dtype=float)
    if x0.shape != (19,):
        raise StateError(f"x0 must have shape (19,), got {x0.shape}")
    X, U, UR = np.empty((n, 19)), np.empty((n, 6)), np.empty((n, 6))
    info = np.zeros(4)
    status = kc.sampled_loop(
        kind, x0, TR, RR, VR, AR, kp, kd, gain_i, K, cmodel.kernel_data, plant.kernel_data,
        Ts, nsteps, int(substeps), -1.0 if v_limit is None else float(v_limit), st_arr,
        has_stroke, nz, has_noise, X, U, UR, info,
    )  # fmt: skip
    rows, j = int(info[0]), int(info[3])
    if status == kc.CTL_FAILED:
        raise SingularityError(
            f"controller's inverse dynamics failed at t = {T[j]:.6g} s: "
            + _describe(int(info[1]), info[2])
        )
    if status == kc.PLANT_FAILED:
        raise SimulationError(
            f"sampled closed-loop run failed at t = {T[j]:.6g} s: "
            + _describe(int(info[1]), info[2])
        )
    if status == kc.MEASURE_FAILED:
        raise KinematicsError(
            f"forward kinematics of the noisy leg lengths failed at t = {T[j]:.6g} s "
            f"(status {int(info[1])}: no convergence from the true pose)"
        )
    st, msg = "completed", ""
    if status == kc.STOPPED:
        st, msg = "stopped", f"stop condition reached at t = {T[rows - 1]:.6g} s"
    nfev = 4 * int(substeps) * (rows - 1)
    return ControlLoopRun(
        T[:rows], X[:rows], U[:rows], np.zeros((rows, 0)), st, msg, nfev, u_raw=UR[:rows]
    )


def _describe(status: int, info: float) -> str:
    """The cause of a kernel status of :mod:`hexadyn.dynamics.params` (``info``: the bad
    index or the Hadamard ratio of K^L)."""
    if status == BAD_STATE:
        return f"state x[{int(info)}] is not finite"
    if status == BAD_INPUT:
        return f"input u[{int(info)}] is not finite"
    if status == ZERO_QUAT:
        return "state quaternion is zero"
    if status == SINGULAR_KL:
        return (
            f"leg Jacobian K^L is singular (|det K^L|/Π|K^L_i| = {info:.3e} "
            f"< {SINGULAR_HADAMARD:.0e})"
        )
    if status == NOT_PD:
        return "the virtual inertia Ĩ is not positive definite"
    if status == ZERO_LEG:
        return "a leg has zero length"
    if status == SPIN:
        return "a two-body leg's spin is singular (its axis along the first joint axis e₁)"
    return f"compiled kernel status {status}"  # pragma: no cover


# --------------------------------------------------------------------------- track
def _leg_noise(plat: Any, noise: NDArray, rate: float):
    """Measurement noise of the Python loop: the pre-drawn row of sample round(t·rate) added
    to the leg lengths, the measured pose their forward kinematics from the true pose."""

    def apply(t: float, x: NDArray) -> NDArray:
        pose = Pose(x[POS], matrix_from_quat_wxyz(x[QUAT]))
        L = plat.inverse_kinematics(pose).lengths + noise[int(round(t * rate))]
        meas = plat.forward_kinematics(L, pose, check_stroke=False)
        y = np.array(x, dtype=float)
        y[POS] = meas.position
        y[QUAT] = quat_wxyz_from_matrix(meas.rotation)
        return y

    return apply


class _NoisyMeasurement:
    """A controller that sees the state through a measurement ``measure(t, x)``."""

    def __init__(self, controller: Any, measure: Any) -> None:
        self.controller, self.measure = controller, measure

    def __call__(self, t: float, x: NDArray) -> NDArray:
        return self.controller(t, self.measure(t, x))


def track(
    model: Any,
    trajectory: Trajectory,
    controller: Any = "ctc",
    *,
    duration: float | None = None,
    x0: ArrayLike | None = None,
    plant: Any | None = None,
    v_limit: float | None = V_LIMIT,
    rate: float | None = None,
    noise: float = 0.0,
    seed: int | None = 0,
    dt_out: float = 0.005,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    method: str = "LSODA",
    check: bool = True,
    bands: float = 1e-4,
    **controller_kw: Any,
) -> StewartTracking:
    """Run ``trajectory`` in closed loop on the Stewart model.

    Parameters
    ----------
    model : BondGraphModel
        The controller's model, and the plant unless ``plant`` is given.
    trajectory : Trajectory
        Checked against strokes and joint limits first (``check``): a reference leaving the
        workspace is rejected with the first infeasible time and leg.
    controller : "pd" | "ctc" | "lqr" | controller instance | callable V = f(t, x)
        The named controllers and ComputedTorque / JointPD / LQR instances run sampled
        loops compiled (1 kHz, 4 s of the circle: ≈ 45× real time); any other callable runs
        in a Python loop, one call per sample (≈ 0.7× real time, 60× slower).
    duration : float, s
        Default: the trajectory's own duration, else 2 s.
    x0 : (19,), optional
        Initial state; default: at rest at home with the holding currents.
    v_limit : float or None
        Voltage saturation, V (default ±10 V, an assumption: see
        :mod:`hexadyn.control.controllers`); None disables it.
    rate : float, optional
        Sample the controller at ``rate`` Hz with a zero-order hold (the plant is advanced by
        RK4 sub-steps short enough for the −Ra/La electrical pole); default continuous.
    noise : float
        σ (m) of Gaussian noise on the measured leg lengths, applied through the pose (the
        measured pose is FK of the noisy lengths); needs ``rate``. The noise is drawn before
        the run from ``numpy.random.default_rng(seed)``, one row of six per sample.
    method, rtol, atol, dt_out
        Continuous runs: ``solve_ivp`` method (default LSODA, which switches to its stiff
        BDF mode for the −Ra/La electrical poles: about 4× faster than Radau here), tolerances
        and output spacing (s).

    Returns
    -------
    StewartTracking
        ``info["loop"]`` says which loop ran: "compiled", "python" (sampled) or "continuous".
    """
    plant = model if plant is None else plant
    plat = model.platform
    if duration is None:
        duration = trajectory.duration or 2.0
    if not (np.isfinite(duration) and duration > 0):
        raise ParameterError(f"duration must be > 0 s, got {duration}")
    if rate is not None and not (np.isfinite(rate) and rate > 0):
        raise ParameterError(f"sampling rate {rate} Hz must be finite and > 0")
    if not (np.isfinite(noise) and noise >= 0):
        raise ParameterError(f"measurement noise σ = {noise} m must be finite and >= 0")
    if noise and not rate:
        raise ParameterError("measurement noise needs a sampled controller: give rate (Hz)")
    if check:
        check_workspace(plat, trajectory, duration, what="reference trajectory")
    if isinstance(controller, str):
        ctl = make_controller(model, trajectory, controller, **controller_kw)
    elif callable(controller):
        ctl = controller
    else:
        raise ParameterError(f"controller must be a name or callable, got {controller!r}")
    sat = Saturation(ctl, v_limit)
    if x0 is None:
        home = plat.home if plat.home is not None else trajectory.pose(0.0)
        x0 = plant.state(home)
    x0 = np.asarray(x0, dtype=float)

    def stop(t: float, x: NDArray) -> float:
        if plat.stroke is None:
            return 1.0
        st = plat.inverse_kinematics(Pose(x[POS], matrix_from_quat_wxyz(x[QUAT])))
        return float(
            min(np.min(st.lengths - plat.stroke[:, 0]), np.min(plat.stroke[:, 1] - st.lengths))
        )

    if rate:
        p = plant.params
        substeps = max(1, int(np.ceil((1.0 / rate) * (p.Ra / p.La) / 2.0)))
        n = int(np.floor(duration * rate + 1e-9)) + 1
        draws = np.random.default_rng(seed).normal(0.0, noise, (n, 6)) if noise else None
        if runs_compiled(ctl, plant):
            loop = "compiled"
            run = sampled_run(
                ctl, plant, x0, duration, rate, v_limit=v_limit, substeps=substeps,
                stroke=plat.stroke, noise=draws,
            )  # fmt: skip
        else:
            loop = "python"
            seen = sat if draws is None else _NoisyMeasurement(sat, _leg_noise(plat, draws, rate))
            run = simulate_closed_loop(
                plant.rhs, ZeroOrderHold(seen, rate), x0, duration, stop=stop, substeps=substeps
            )
    else:
        loop = "continuous"
        run = simulate_closed_loop(
            plant.rhs, sat, x0, duration, dt_out=dt_out, stop=stop, rtol=rtol, atol=atol,
            method=method,
        )  # fmt: skip
    T, X = run.t, run.x
    poses = Pose(X[:, POS], matrix_from_quat_wxyz(X[:, QUAT]))
    q = np.c_[poses.position, poses.angles()]
    U_raw = run.u_raw
    if U_raw is None:  # the raw command at the recorded samples (noise-free measurement)
        U_raw = np.array([sat.raw(t, x) for t, x in zip(T, X, strict=True)])
    name = controller if isinstance(controller, str) else type(controller).__name__
    return StewartTracking(
        t=T,
        q=q,
        q_des=trajectory.coordinates(T),
        u=run.u,
        labels=LABELS,
        units=UNITS,
        input_labels=tuple(f"V{i}" for i in range(1, 7)),
        input_unit="V",
        status=run.status,
        message=(run.message + ": a leg reached its stroke limit") if run.message else "",
        info={"controller": name, "rate": rate, "noise": noise, "bands": bands, "loop": loop},
        x=X,
        u_raw=U_raw,
        v_limit=v_limit,
    )


__all__ = [
    "default_circle",
    "has_loop_kernels",
    "runs_compiled",
    "sample_reference",
    "sampled_run",
    "track",
]
