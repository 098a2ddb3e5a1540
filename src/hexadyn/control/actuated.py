"""Closed-loop tracking of a model with any actuator (docs/actuators.md, "Control"):
:func:`actuator_pid`, :func:`actuator_lqr` and :func:`track_actuated`, which
:func:`hexadyn.control.closed_loop.track` calls for a ball-screw, hydraulic, compliant or
force-driven model.

The plant is the model's derived bond-graph program
(:func:`hexadyn.simulation.derived_problem.derived_of`), advanced in one compiled call by
:func:`hexadyn.control.actuated_kernels.actuated_loop` with RK4 sub-steps. The sub-step is
set by the eigenvalues: h·ρ ≤ 2 with ρ the largest |λ| of the linearisation at the
equilibrium of the operating pose, with the inputs held there and at full command (so a
valve's open-orifice pressure poles count); classical RK4 is stable to h|λ| ≈ 2.8 on the
real and imaginary axes. The hydraulic rig's oil-column modes (|λ| ≈ 265 s⁻¹ on
``hydraulic66``) then take 1 sub-step at 1 kHz: it is stiff only where a chamber's pressure
drop across an open land goes to zero, which the loop does not reach in the tests' runs.

Laws: joint PID on the leg lengths in leg forces with the actuator's inversion, and LQR on
the derived linearisation at the operating pose. Computed torque runs for the rigid ball
screw: its inverse model is the equivalent linear motor (:func:`screw_as_motor`: Kt = n Km,
m_u + J n², the same state layout; docs/actuators.md checks the equivalence to 1e-15), whose
compiled inverse dynamics and motor inversion (force → current → voltage) the built-in
computed-torque step evaluates. Other actuators refuse it (they need an inverse model of
their own dynamics); sensors, measurement noise and continuous runs are refused for every
derived model.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hexadyn.control.actuated_kernels as ka
from hexadyn.analysis.operating_point import input_names, linear_state_names, linearize
from hexadyn.control.compiled import CompiledController, builtin_controller, reference_vector
from hexadyn.control.controllers import V_LIMIT, ComputedTorque, lqr_gain
from hexadyn.control.metrics import StewartTracking
from hexadyn.control.trajectories import LABELS, UNITS, Trajectory, check_workspace
from hexadyn.errors import ParameterError, SimulationError, SingularityError
from hexadyn.pose import Pose
from hexadyn.rotations import matrix_from_quat_wxyz
from hexadyn.simulation.arguments import MAX_MEMORY_GIB, MAX_STEPS, check_resources
from hexadyn.simulation.derived_problem import derived_of, uses_derived
from hexadyn.simulation.hold import hold_state

__all__ = [
    "FORCE_BANDWIDTH",
    "actuator_inversion",
    "actuator_lqr",
    "actuator_pid",
    "rk4_substeps_derived",
    "screw_as_motor",
    "track_actuated",
]

#: the cylinder force loop's bandwidth, rad/s (k_F from the valve and chamber constants)
FORCE_BANDWIDTH = 200.0
#: Bryson's-rule scales of the LQR weights by state-name prefix (m, rad, m/s, rad/s, A,
#: rad/s, m/s, Pa, N) and by input-name prefix (V, valve command, N); the chamber pressures
#: barely weighted (100 MPa): moving a leg changes the oil volumes in the ratio A_a/A_b
#: and the valve's flows in the ratio of its √Δp, so the pressures must drift to new levels
_STATE_SCALE = {
    "dt": 1e-3, "dphi": 1e-2, "omega_m": 100.0, "omega": 1.0, "v": 0.1, "i": 1.0,
    "xdot_a": 0.1, "p": 1e8, "F_s": 100.0,
}  # fmt: skip
_INPUT_SCALE = {"V": 1.0, "x": 0.1, "F": 10.0}


def _inner(act: Any) -> Any:
    return act.actuator if act.kind == "compliance" else act


def actuator_inversion(
    model: Any, *, current_gain: float = 0.0, force_bandwidth: float = FORCE_BANDWIDTH
) -> NDArray[np.float64]:
    """The parameters (:data:`~hexadyn.control.actuated_kernels.N_ACT`,) of the force →
    input inversion of the model's actuator (:mod:`hexadyn.control.actuated_kernels`):
    k_i V/A (motors), the cylinder force-loop bandwidth rad/s (k_F = ω_F / (β k_v
    √((p_s − p_r)/2) (A_a²/V_a + A_b²/V_b)/A_a), the valve's force gain at half the supply
    drop)."""
    act = model.actuator
    inner = _inner(act)
    names = model.state_names
    p = np.zeros(ka.N_ACT)
    p[ka.A_IDY : ka.A_IDY + 6] = -1.0
    if inner.kind in ("linear-dc", "ballscrew"):
        screw = inner.kind == "ballscrew"
        KF = inner.ratio * inner.Km if screw else inner.Kt
        p[ka.A_KIND] = ka.A_MOTOR
        p[ka.A_G1], p[ka.A_G2], p[ka.A_G4] = inner.Ra, KF, current_gain
        p[ka.A_IDX : ka.A_IDX + 6] = [names.index(f"i_{k}") for k in range(1, 7)]
        speed = "omega_m" if screw else "xdot_a"
        if act.kind == "compliance":  # the back-EMF of the actuator's own speed
            p[ka.A_G3] = inner.Km if screw else inner.Kt
            p[ka.A_IDY : ka.A_IDY + 6] = [names.index(f"{speed}_{k}") for k in range(1, 7)]
    elif inner.kind == "hydraulic":
        Va, Vb = inner.chamber_volumes
        Aa, Ab = inner.piston_area_a, inner.piston_area_b
        dp = 0.5 * (inner.supply_pressure - inner.return_pressure)
        gain = inner.bulk_modulus * inner.valve.flow_gain * np.sqrt(dp) * (Aa / Va + Ab / Vb)
        p[ka.A_KIND], p[ka.A_G1], p[ka.A_G2], p[ka.A_G3] = ka.A_CYLINDER, 0.0, Aa, Ab
        p[ka.A_G1] = force_bandwidth / gain
        p[ka.A_G4], p[ka.A_G5] = inner.valve.flow_gain, inner.supply_pressure
        p[ka.A_G6] = inner.return_pressure
        p[ka.A_IDX : ka.A_IDX + 6] = [names.index(f"p_a_{k}") for k in range(1, 7)]
        p[ka.A_IDY : ka.A_IDY + 6] = [names.index(f"p_b_{k}") for k in range(1, 7)]
    else:
        p[ka.A_KIND] = ka.A_FORCE
    return p


def _leg_mass(model: Any) -> float:
    """Mean diagonal of the leg-space inertia K^L⁻ᵀ Ĩ K^L⁻¹ at home, kg, with a ball
    screw's reflected rotor inertia J n²."""
    plat = model.platform
    Kinv = np.linalg.inv(plat.jacobian(plat.home))
    m = float(np.mean(np.diag(Kinv.T @ model.virtual_inertia(plat.home) @ Kinv)))
    inner = _inner(model.actuator)
    if inner.kind == "ballscrew":
        m += inner.rotor_inertia * inner.ratio**2
    return m


def actuator_pid(
    model: Any,
    *,
    rate: float,
    omega_n: float = 20.0,
    zeta: float = 1.0,
    integral: float = 0.1,
    current_gain: float = 0.0,
    force_bandwidth: float = FORCE_BANDWIDTH,
) -> CompiledController:
    """The joint PID in leg forces with the actuator inversion
    (:func:`~hexadyn.control.actuated_kernels.actuator_pid_step`) at ``rate`` Hz:
    K_P = m_eff ω_n² (N/m), K_D = 2ζω_n m_eff (N·s/m), K_I = ``integral``·ω_n·K_P
    (N/(m·s), 0: PD), the integral force bounded by K_P·1 cm (m_eff :func:`_leg_mass`)."""
    for name, v in (("omega_n", omega_n), ("zeta", zeta), ("rate", rate)):
        if not (np.isfinite(v) and v > 0):
            raise ParameterError(f"{name} = {v} must be finite and > 0")
    if not (np.isfinite(integral) and integral >= 0):
        raise ParameterError(f"integral = {integral} must be finite and >= 0")
    m = _leg_mass(model)
    kp, kd = m * omega_n**2, 2 * zeta * omega_n * m
    head = np.r_[kp, integral * omega_n * kp, kd, kp * 0.01, 1.0 / rate]
    act = actuator_inversion(model, current_gain=current_gain, force_bandwidth=force_bandwidth)
    name = "joint PID" if integral else "joint PD"
    return CompiledController(
        ka.actuator_pid_step, np.r_[head, act, model.kernel_data], n_state=6, name=name
    )


def _weights(model: Any) -> tuple[NDArray, NDArray]:
    def scale(name: str, table: dict[str, float]) -> float:
        return next(v for k, v in table.items() if name.startswith(k))

    q = [scale(n, _STATE_SCALE) for n in linear_state_names(model)]
    r = [scale(n, _INPUT_SCALE) for n in input_names(model)]
    return np.diag(1.0 / np.square(q)), np.diag(1.0 / np.square(r))


def actuator_lqr(
    model: Any,
    *,
    operating_pose: Pose | None = None,
    Q: ArrayLike | None = None,
    R: ArrayLike | None = None,
) -> CompiledController:
    """LQR on the derived linearisation (:func:`hexadyn.analysis.operating_point.linearize`)
    at the equilibrium of ``operating_pose`` (default home): u = u_eq − K δz
    (:func:`~hexadyn.control.actuated_kernels.actuator_lqr_step`). Default weights Bryson's
    rule: 1 mm, 10 mrad, 0.1 m/s, 1 rad/s, 1 A, 100 rad/s (ω_m), 100 MPa, 100 N (F_s); 1 V,
    0.1 valve command, 10 N. Modes that neither the dynamics nor the inputs move
    (wᵀ[A B] = 0: with a leak-free valve, one pressure level per leg) are left out of the
    Riccati equation (it has no stabilising solution with them) and stay constant."""
    pose = model.platform.home if operating_pose is None else operating_pose
    x, u = hold_state(model, pose)
    A, B = linearize(model, x, u)
    Qd, Rd = _weights(model)
    Q = Qd if Q is None else np.asarray(Q, dtype=float)
    R = Rd if R is None else np.asarray(R, dtype=float)
    if Q.shape != A.shape or R.shape != (6, 6):
        raise ParameterError(f"LQR weights must be {A.shape} and (6, 6), got {Q.shape}, {R.shape}")
    # solved in the Bryson-scaled coordinates z = S z̃ (pressures in Pa next to metres make
    # the Riccati equation ill-conditioned otherwise); K = K̃ S⁻¹
    s = 1.0 / np.sqrt(np.diag(Qd))
    r = 1.0 / np.sqrt(np.diag(Rd))
    As, Bs, Qs = A * s / s[:, None], B * r / s[:, None], Q * s * s[:, None]
    # leave out the modes w that neither the dynamics nor the inputs move, wᵀ[A B] = 0 (a
    # leak-free valve's pressure level, one per leg): they stay constant in closed loop
    U, sv, _ = np.linalg.svd(np.c_[As, Bs])
    P = U[:, : int(np.sum(sv > 1e-9 * sv[0]))]
    Kr = lqr_gain(P.T @ As @ P, P.T @ Bs, P.T @ Qs @ P, R * r * r[:, None])
    K = (Kr @ P.T) / s * r[:, None]
    p = np.r_[x.size - 13, u, x[13:], np.ravel(K)]
    return CompiledController(ka.actuator_lqr_step, p, n_state=0, name="LQR")


def rk4_substeps_derived(model: Any, rate: float, u_limit: float | None) -> int:
    """RK4 sub-steps per period 1/rate s: h ρ ≤ 2, ρ the largest |λ| of the derived
    linearisation at the home equilibrium with its inputs and at full command (module doc)."""
    x, u = hold_state(model, model.platform.home)
    rho = 0.0
    for du in (0.0, 1.0 if u_limit is None else u_limit):
        A, _ = linearize(model, x, u + du)
        rho = max(rho, float(np.abs(np.linalg.eigvals(A)).max()))
    return max(1, int(np.ceil(rho / rate / 2.0)))


def screw_as_motor(model: Any) -> Any:
    """The compiled linear-motor model equivalent to a rigid ball-screw model: Kt = n Km,
    m_u + J n², the screw's La and Ra (docs/actuators.md, "Check"); the papers' legs only."""
    act = model.actuator
    if act.kind != "ballscrew" or type(model.legs).__name__ != "PaperLegs":
        raise _refuse("the equivalent linear motor", model)
    n = act.ratio
    return model.with_actuator(None).with_params(
        Kt=n * act.Km, m_u=model.params.m_u + act.rotor_inertia * n**2, La=act.La, Ra=act.Ra
    )


def _refuse(what: str, model: Any) -> ParameterError:
    return ParameterError(
        f"{what} is not available for a {model.actuator.kind!r} actuator; use the joint "
        "laws 'pd' / 'pid' or 'lqr' (and 'ctc' for a rigid ball screw) with rate "
        "(docs/actuators.md)"
    )


def track_actuated(
    model: Any,
    trajectory: Trajectory,
    controller: Any = "pid",
    *,
    duration: float | None = None,
    x0: ArrayLike | None = None,
    plant: Any | None = None,
    rate: float | None = None,
    v_limit: float | None = V_LIMIT,
    noise: float = 0.0,
    sensors: Any = None,
    check: bool = True,
    bands: float = 1e-4,
    max_memory: float | None = MAX_MEMORY_GIB,
    max_steps: float | None = MAX_STEPS,
    **controller_kw: Any,
) -> StewartTracking:
    """A sampled closed-loop run of a model with any actuator (module doc); the arguments
    as :func:`hexadyn.control.closed_loop.track`. ``controller``: "pid" / "pd"
    (:func:`actuator_pid`, "pd" without the integral), "lqr" (:func:`actuator_lqr`) or a
    :class:`~hexadyn.control.compiled.CompiledController` whose step reads the model's
    state layout. Input limit: ±``v_limit`` V for motors, ±1 for a valve command, none for
    leg forces."""
    plant = model if plant is None else plant
    if not (uses_derived(plant, "voltage") and plant.state_names == model.state_names):
        raise ParameterError(
            "the controller's model and the plant must have the same actuator state layout"
        )
    kind = model.actuator.kind
    native = not uses_derived(model, "voltage")  # a motor model driving another plant
    if isinstance(controller, str) and controller == "ctc" and kind != "ballscrew" and not native:
        raise _refuse("computed torque (ctc), which needs the actuator's inverse dynamics,", model)
    if not rate:
        raise _refuse("a continuous (unsampled) run", model)
    if noise or sensors is not None:
        raise _refuse("measurement noise and sensors", model)
    if not (np.isfinite(rate) and rate > 0):
        raise ParameterError(f"sampling rate {rate} Hz must be finite and > 0")
    plat = model.platform
    if duration is None:
        duration = trajectory.duration or 2.0
    if not (np.isfinite(duration) and duration > 0):
        raise ParameterError(f"duration must be > 0 s, got {duration}")
    if check:
        check_workspace(plat, trajectory, duration, what="reference trajectory")
    inner = _inner(model.actuator).kind
    u_limit = 1.0 if inner == "hydraulic" else (None if inner == "force" else v_limit)
    if isinstance(controller, CompiledController):
        ctl = controller
    elif controller in ("pid", "pd"):
        kw = dict(controller_kw)
        if controller == "pd":
            kw["integral"] = 0.0
        ctl = actuator_pid(model, rate=rate, **kw)
    elif controller == "lqr":
        ctl = actuator_lqr(model, **controller_kw)
    elif controller == "ctc":  # the motor model's law; a rigid ball screw: its equivalent motor
        design = model if native else screw_as_motor(model)
        ctl = builtin_controller(ComputedTorque(design, trajectory, **controller_kw))
    else:
        raise ParameterError(
            f"controller {controller!r} for a {kind!r} actuator: expected 'pid', 'pd', 'lqr' "
            "or a CompiledController"
        )
    substeps = rk4_substeps_derived(plant, rate, u_limit)
    nsteps = int(np.floor(duration * rate + 1e-9))
    n = nsteps + 1
    check_resources(
        f"tracking {duration:g} s at {rate:g} Hz", samples=n, bytes_per_sample=8 * (40 + 2 *
        len(plant.state_names)), steps=n * substeps, max_memory=max_memory, max_steps=max_steps,
    )  # fmt: skip
    d = derived_of(plant)
    x0 = hold_state(plant, plat.home)[0] if x0 is None else np.asarray(x0, dtype=float)
    if x0.shape != (d.n_state,):
        raise ParameterError(f"x0 must have shape ({d.n_state},), got {x0.shape}")
    T = np.arange(n) / rate
    REF = np.ascontiguousarray(reference_vector(trajectory, T))
    X, U, UR = np.empty((n, d.n_state)), np.empty((n, 6)), np.empty((n, 6))
    z = np.zeros(ctl.n_state)
    Z = np.empty((n, ctl.n_state))
    info = np.zeros(4)
    st_arr = np.array(plat.stroke if plat.stroke is not None else np.zeros((6, 2)), order="C")
    status = ka.actuated_loop(
        ctl.function, np.ascontiguousarray(x0), REF, z, ctl.params, d._prog, d._fpar, d._hdr,
        d._data, model.kernel_data, 1.0 / rate, nsteps, substeps,
        -1.0 if u_limit is None else float(u_limit), st_arr, plat.stroke is not None,
        X, U, UR, Z, info,
    )  # fmt: skip
    rows, j = int(info[0]), int(info[3])
    if status == ka.CTL_FAILED:
        raise SingularityError(f"controller {ctl.name} failed at t = {T[j]:.6g} s (status "
                               f"{int(info[1])}: a singular K^L or Ĩ)")  # fmt: skip
    if status == ka.PLANT_FAILED:
        raise SimulationError(
            f"closed-loop run of the {kind!r} model failed at t = {T[j]:.6g} s: the derived "
            f"equations returned status {int(info[1])} (a non-finite or singular state)"
        )
    msg = ""
    if status == ka.STOPPED:
        msg = f"stop condition reached at t = {T[rows - 1]:.6g} s: a leg reached its stroke limit"
    T, X = T[:rows], X[:rows]
    poses = Pose(X[:, 0:3], matrix_from_quat_wxyz(X[:, 3:7]))
    names = input_names(model)
    return StewartTracking(
        t=T,
        q=np.c_[poses.position, poses.angles()],
        q_des=trajectory.coordinates(T),
        u=U[:rows],
        labels=LABELS,
        units=UNITS,
        input_labels=tuple(names),
        input_unit={"V": "V", "x": "1", "F": "N"}[names[0][0]],
        status="stopped" if msg else "completed",
        message=msg,
        info={
            "controller": ctl.name,
            "rate": rate,
            "noise": 0.0,
            "bands": bands,
            "loop": "compiled (derived equations)",
            "sensors": None,
            "substeps": substeps,
            "controller_state": Z[:rows],
            "actuator": kind,
            "state_names": plant.state_names,
        },  # fmt: skip
        x=X,
        u_raw=UR[:rows],
        v_limit=u_limit,
    )
