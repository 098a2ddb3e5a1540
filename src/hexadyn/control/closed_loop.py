"""Closed-loop runs of the Stewart platform: :func:`track`.

A sampled run (``rate`` given) of a
:class:`~hexadyn.control.compiled.CompiledController` (a user's numba step) or of
:class:`~hexadyn.control.controllers.ComputedTorque`,
:class:`~hexadyn.control.controllers.JointPD` or :class:`~hexadyn.control.controllers.LQR`
(the same mechanism: :func:`~hexadyn.control.compiled.builtin_controller`) on a
:class:`~hexadyn.dynamics.model.BondGraphModel` (papers' or two-body legs) is one compiled
call, :func:`sampled_run` (:func:`hexadyn.control.closed_loop_kernels.sampled_loop`): the
reference is sampled on the control grid once, before the loop; at each sample the optional
leg-length noise (drawn before the loop from the seeded generator) is applied, the controller
computes the voltages, they are clipped at ±v_limit and held while the plant is advanced by
RK4 sub-steps short enough for the −Ra/La electrical pole; the run stops where a leg leaves
its stroke.

Plain callables ``V = f(t, x)``, and plants that are not BondGraphModels, run the same
zero-order hold in Python (:func:`hexadyn.control.tracking.simulate_closed_loop`, about
40× slower); continuous runs (no ``rate``) integrate the controller with ``solve_ivp``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hexadyn.control.closed_loop_kernels as kc
from hexadyn.control.actuated import track_actuated
from hexadyn.control.compiled import CompiledController, builtin_controller, reference_vector
from hexadyn.control.controllers import (
    LQR,
    V_LIMIT,
    ComputedTorque,
    JointPD,
    Saturation,
    make_controller,
)
from hexadyn.control.metrics import StewartTracking
from hexadyn.control.sensors import Sensors
from hexadyn.control.tracking import ControlLoopRun, ZeroOrderHold, simulate_closed_loop
from hexadyn.control.trajectories import (
    LABELS,
    UNITS,
    Trajectory,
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
from hexadyn.simulation.arguments import MAX_MEMORY_GIB, MAX_STEPS, check_resources
from hexadyn.simulation.derived_problem import uses_derived

#: bytes one sample of a run holds, float64: t, the reference (18), the states (19), the
#: applied and raw voltages and the noise (6 each) of the loop, then the result's q, q_des
#: (6 each), poses (12), angles and the controller state (a few)
TRACK_BYTES_PER_SAMPLE = 8 * 90

#: the built-in controller classes the compiled loop runs by :func:`builtin_controller`
_BUILTIN = (ComputedTorque, JointPD, LQR)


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
    """True if :func:`sampled_run` covers ``controller`` on ``plant``: a
    :class:`~hexadyn.control.compiled.CompiledController`, or a ComputedTorque, JointPD or LQR
    (exact type) whose model has loop kernels, on a plant with loop kernels."""
    if not has_loop_kernels(plant):
        return False
    if isinstance(controller, CompiledController):
        return True
    return type(controller) in _BUILTIN and has_loop_kernels(controller.model)


def sample_reference(trajectory: Trajectory, T: NDArray) -> NDArray[np.float64]:
    """The reference at times T (n,) s as rows (n, 18): position (3) m, xyz angles (3) rad,
    twist [ω; ṫ] (6), acceleration [ω̇; ẗ] (6) — the ``ref`` a controller step receives. One
    ``evaluate`` where the trajectory derives its pose, twist and acceleration from it (the
    :class:`Trajectory` methods), else its own methods."""
    return reference_vector(trajectory, T)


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
    model: Any | None = None,
    trajectory: Trajectory | None = None,
    sensors: Sensors | None = None,
) -> ControlLoopRun:
    """Run ``controller`` sampled at ``rate`` Hz with a zero-order hold on ``plant`` for
    ``duration`` s (samples t_j = j/rate, j = 0 … ⌊duration·rate⌋), in one compiled call.

    ``controller`` is a :class:`~hexadyn.control.compiled.CompiledController` (then ``model``,
    whose platform measures the leg lengths, and ``trajectory`` are needed) or a
    ComputedTorque, JointPD or LQR (its own model and trajectory by default). ``substeps``
    RK4 steps per period; voltages clipped at ±``v_limit`` V (None: no limit); the run stops
    at the first sample where a leg length of the model's platform is outside ``stroke``
    (6, 2) m (None: no check). ``noise`` (n, 6) m, one row per sample, is added to the leg
    lengths the controller measures (the measured pose is their forward kinematics); with
    ``sensors`` (:class:`~hexadyn.control.sensors.Sensors`) ``noise`` is (n, 24) (lengths,
    forces, IMU, currents: :meth:`~hexadyn.control.sensors.Sensors.draw`), the encoders
    quantise, the measurement is held ``delay_samples`` samples and the step receives the
    measured state and the raw readings (37,). Returns the samples with the applied and the
    raw voltages and the controller state z.

    Raises
    ------
    ParameterError
        A controller or plant the compiled loop does not cover (:func:`runs_compiled`), or a
        user step that returned a non-zero status.
    SingularityError
        A built-in controller's inverse dynamics met a singular K^L or Ĩ.
    KinematicsError
        Forward kinematics of the noisy leg lengths failed.
    SimulationError
        The plant's rhs failed (non-finite state, singular K^L) during the run.
    """
    if not runs_compiled(controller, plant):
        raise ParameterError(
            "the compiled closed loop covers CompiledController, ComputedTorque, JointPD and "
            f"LQR on a BondGraphModel; got {type(controller).__name__} on "
            f"{type(plant).__name__}"
        )
    builtin = not isinstance(controller, CompiledController)
    if builtin:
        model = controller.model if model is None else model
        trajectory = controller.trajectory if trajectory is None else trajectory
        controller = builtin_controller(controller)
    if model is None or trajectory is None:
        raise ParameterError("a CompiledController's run needs the model and the trajectory")
    if not has_loop_kernels(model):
        raise ParameterError(f"the measuring model must be a BondGraphModel, got {model!r}")
    Ts = 1.0 / rate
    nsteps = int(np.floor(duration / Ts + 1e-9))
    T = np.arange(nsteps + 1) * Ts
    n = T.size
    REF = sample_reference(trajectory, T)
    has_stroke = stroke is not None
    st_arr = np.array(stroke if has_stroke else np.zeros((6, 2)), dtype=float, order="C")
    has_noise = noise is not None
    ncol = 6 if sensors is None else 24
    nz = np.array(noise if has_noise else np.zeros((1, ncol)), dtype=float, order="C")
    if has_noise and nz.shape != (n, ncol):
        raise ParameterError(
            f"noise must have shape ({n}, {ncol}), one row per sample; got {nz.shape}"
        )
    if ncol == 6:  # leg-length noise only: the kernel reads (n, 24)
        nz = np.ascontiguousarray(np.c_[nz, np.zeros((nz.shape[0], 18))])
    sens = np.zeros(kc.N_SENS) if sensors is None else sensors.config()
    x0 = np.ascontiguousarray(x0, dtype=float)
    if x0.shape != (19,):
        raise StateError(f"x0 must have shape (19,), got {x0.shape}")
    X, U, UR = np.empty((n, 19)), np.empty((n, 6)), np.empty((n, 6))
    z = np.zeros(controller.n_state)
    Z = np.empty((n, controller.n_state))
    info = np.zeros(4)
    status = kc.sampled_loop(
        controller.function, x0, REF, z, controller.params, model.kernel_data,
        plant.kernel_data, Ts, nsteps, int(substeps), -1.0 if v_limit is None else float(v_limit),
        st_arr, has_stroke, nz, has_noise, sens, X, U, UR, Z, info,
    )  # fmt: skip
    rows, j = int(info[0]), int(info[3])
    if status == kc.CTL_FAILED:
        if builtin:
            raise SingularityError(
                f"controller's inverse dynamics failed at t = {T[j]:.6g} s: "
                + _describe(int(info[1]), info[2])
            )
        raise ParameterError(
            f"controller {controller.name} returned status {int(info[1])} at t = {T[j]:.6g} s"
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
    zrec = Z[:rows] if not builtin else np.zeros((rows, 0))
    return ControlLoopRun(T[:rows], X[:rows], U[:rows], zrec, st, msg, nfev, u_raw=UR[:rows])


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


class _Recorded:
    """A saturated controller that records its raw command at every call (one per sample)."""

    def __init__(self, sat: Saturation) -> None:
        self.sat, self.raw = sat, []

    def __call__(self, t: float, x: NDArray) -> NDArray:
        u = self.sat.raw(t, x)
        self.raw.append(u)
        return u if self.sat.v_limit is None else np.clip(u, -self.sat.v_limit, self.sat.v_limit)


def rk4_substeps(plant: Any, rate: float) -> int:
    """RK4 sub-steps per sample period 1/rate s: short enough for the −Ra/La electrical
    pole (h·Ra/La ≤ 2)."""
    p = plant.params
    return max(1, int(np.ceil((1.0 / rate) * float(np.max(p.Ra / p.La)) / 2.0)))


def check_run_size(
    plant: Any,
    duration: float,
    rate: float | None,
    dt_out: float,
    *,
    max_memory: float | None = MAX_MEMORY_GIB,
    max_steps: float | None = MAX_STEPS,
) -> None:
    """ParameterError, before anything is allocated, when a :func:`track` run of
    ``duration`` s at ``rate`` Hz (None: continuous, one sample per ``dt_out`` s) would need
    more than ``max_memory`` GiB of sample arrays or more than ``max_steps`` RK4 sub-steps;
    the message names the estimate and the limit."""
    if rate:
        samples = np.floor(duration * rate + 1e-9) + 1.0
        steps = samples * rk4_substeps(plant, rate)
        what = f"tracking {duration:g} s at {rate:g} Hz"
    else:
        if not (np.isfinite(dt_out) and dt_out > 0):
            raise ParameterError(f"output spacing dt_out = {dt_out} s must be > 0")
        samples, steps = np.floor(duration / dt_out) + 2.0, 0.0
        what = f"tracking {duration:g} s sampled every {dt_out:g} s"
    check_resources(
        what,
        samples=samples,
        bytes_per_sample=TRACK_BYTES_PER_SAMPLE,
        steps=steps,
        max_memory=max_memory,
        max_steps=max_steps,
    )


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
    sensors: Sensors | None = None,
    seed: int | None = 0,
    dt_out: float = 0.005,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    method: str = "LSODA",
    check: bool = True,
    bands: float = 1e-4,
    max_memory: float | None = MAX_MEMORY_GIB,
    max_steps: float | None = MAX_STEPS,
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
    controller : "pd" | "ctc" | "lqr" | controller instance | CompiledController | callable
        The named controllers, ComputedTorque / JointPD / LQR instances and
        :class:`~hexadyn.control.compiled.CompiledController` (a user's numba step) run
        sampled loops compiled (1 kHz, 4 s of the circle: ≈ 50× real time); a plain callable
        ``V = f(t, x)`` runs in a Python loop, one call per sample (≈ 1× real time, about
        40× slower).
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
    sensors : Sensors, optional
        Encoders (quantisation, noise), leg force sensors, IMU and the sample-and-hold delay
        (:class:`~hexadyn.control.sensors.Sensors`); a compiled sampled run only, instead of
        ``noise``. The controller step then receives the measured state and the raw
        readings (37,: :data:`hexadyn.control.sensors.MEASURED`).
    method, rtol, atol, dt_out
        Continuous runs: ``solve_ivp`` method (default LSODA, which switches to its stiff
        BDF mode for the −Ra/La electrical poles: about 4× faster than Radau here), tolerances
        and output spacing (s).
    bands : float, m and rad
        The settling band of the result's :meth:`~StewartTracking.summary` and
        :meth:`~StewartTracking.report` (default 1e-4: 0.1 mm / 0.1 mrad).
    max_memory : float or None, GiB
        Refuse, before anything is allocated, a run whose samples (⌊duration·rate⌋ + 1, or
        duration/dt_out + 1 continuous; :data:`TRACK_BYTES_PER_SAMPLE` each) would need
        more (default 2 GiB); None: no bound.
    max_steps : float or None
        Refuse a sampled run of more RK4 sub-steps (samples × sub-steps) than this (default
        1e8); None: no bound.

    A model whose actuator is not the linear DC motor (ball screw, cylinder, compliance,
    force; docs/actuators.md) runs :func:`hexadyn.control.actuated.track_actuated`: the
    derived equations in a compiled sampled loop (``rate`` needed) with the joint laws
    "pid" / "pd" or "lqr".

    Returns
    -------
    StewartTracking
        ``info["loop"]`` says which loop ran: "compiled", "python" (sampled) or "continuous".
    """
    plant = model if plant is None else plant
    if uses_derived(model, "voltage") or uses_derived(
        plant, "voltage"
    ):  # docs/actuators.md: any actuator
        return track_actuated(
            model, trajectory, controller, duration=duration, x0=x0, plant=plant, rate=rate,
            v_limit=v_limit, noise=noise, sensors=sensors, check=check, bands=bands,
            max_memory=max_memory, max_steps=max_steps, **controller_kw,
        )  # fmt: skip
    for m in (model, plant):  # the loop drives the motors: La, Ra, Kt must be there
        if hasattr(m.params, "require_motor"):
            m.params.require_motor("track (voltage-driven closed loop)")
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
    if sensors is not None:
        if not isinstance(sensors, Sensors):
            raise ParameterError(f"sensors must be a Sensors, got {sensors!r}")
        if not rate or noise:
            raise ParameterError(
                "sensors need a sampled run (rate) and replace noise= (give encoder_noise)"
            )
    check_run_size(plant, duration, rate, dt_out, max_memory=max_memory, max_steps=max_steps)
    if check:
        check_workspace(plat, trajectory, duration, what="reference trajectory")
    if isinstance(controller, str):
        ctl = make_controller(model, trajectory, controller, **controller_kw)
    elif callable(controller) or isinstance(controller, CompiledController):
        ctl = controller
    else:
        raise ParameterError(
            f"controller must be a name, a CompiledController or a callable, got {controller!r}"
        )
    compiled_step = isinstance(ctl, CompiledController)
    if compiled_step and not rate:
        raise ParameterError("a CompiledController is a sampled controller: give rate (Hz)")
    sat = Saturation(ctl.bind(trajectory, rate) if compiled_step else ctl, v_limit)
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
        substeps = rk4_substeps(plant, rate)
        n = int(np.floor(duration * rate + 1e-9)) + 1
        draws = np.random.default_rng(seed).normal(0.0, noise, (n, 6)) if noise else None
        if sensors is not None:
            draws = sensors.draw(n, np.random.default_rng(seed))
            if not runs_compiled(ctl, plant):
                raise ParameterError(
                    "sensors are modelled by the compiled loop: give a CompiledController or "
                    f"a built-in controller on a BondGraphModel, got {type(ctl).__name__}"
                )
        if runs_compiled(ctl, plant):
            loop = "compiled"
            run = sampled_run(
                ctl, plant, x0, duration, rate, v_limit=v_limit, substeps=substeps,
                stroke=plat.stroke, noise=draws, model=model if compiled_step else None,
                trajectory=trajectory if compiled_step else None, sensors=sensors,
            )  # fmt: skip
        else:
            loop = "python"
            rec = _Recorded(sat)
            seen = rec if draws is None else _NoisyMeasurement(rec, _leg_noise(plat, draws, rate))
            run = simulate_closed_loop(
                plant.rhs, ZeroOrderHold(seen, rate), x0, duration, stop=stop, substeps=substeps
            )
            run.u_raw = np.array(rec.raw[: run.t.size]).reshape(run.t.size, -1)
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
    if isinstance(controller, str):
        name = controller
    elif compiled_step:
        name = ctl.name
    else:
        name = type(controller).__name__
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
        info={
            "controller": name,
            "rate": rate,
            "noise": noise,
            "bands": bands,
            "loop": loop,
            "sensors": sensors,
            "controller_state": run.z,
        },  # fmt: skip
        x=X,
        u_raw=U_raw,
        v_limit=v_limit,
    )


__all__ = [
    "TRACK_BYTES_PER_SAMPLE",
    "check_run_size",
    "default_circle",
    "has_loop_kernels",
    "rk4_substeps",
    "runs_compiled",
    "sample_reference",
    "sampled_run",
    "track",
]
