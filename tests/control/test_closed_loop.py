"""Closed-loop runs of the Stewart platform (hexadyn.control.closed_loop.track): the compiled
sampled loop against the numpy loop of tests/reference/closed_loop_numpy.py, the tracking
results the README quotes, and the argument checks."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

import hexadyn as hd
from hexadyn.control.closed_loop import (
    check_run_size,
    default_circle,
    runs_compiled,
    sample_reference,
    sampled_run,
    track,
)
from hexadyn.control.controllers import ComputedTorque, make_controller
from hexadyn.control.tracking import Gains, pd_error_response
from hexadyn.control.trajectories import Hold, StepReference, Trajectory, circle
from hexadyn.errors import HexadynError, ParameterError, SimulationError
from hexadyn.rotations import matrix_from_angles
from reference import closed_loop_numpy as ref

TOL = 1e-9  # m / rad
RATE, T = 1000.0, 0.5


@pytest.fixture(scope="module")
def ref_circle(model):
    return default_circle(model)


def _reference_run(model, traj, controller, *, duration, plant=None, v_limit=10.0, x0=None,
                   noise=None, **kw):  # fmt: skip
    ctl = (
        make_controller(model, traj, controller, **kw)
        if isinstance(controller, str)
        else controller
    )
    plant = model if plant is None else plant
    p = plant.params
    substeps = max(1, int(np.ceil((1.0 / RATE) * (p.Ra / p.La) / 2.0)))
    x0 = plant.state(model.platform.home) if x0 is None else x0
    return ref.sampled_run(
        ref.twin_of(ctl), plant, x0, duration, RATE, v_limit=v_limit, substeps=substeps,
        stroke=model.platform.stroke, noise=noise,
    )  # fmt: skip


def _assert_same(fast, slow):
    assert fast.t.shape == slow.t.shape
    np.testing.assert_allclose(fast.t, slow.t, rtol=0, atol=1e-15)
    assert np.max(np.abs(fast.x[:, :7] - slow.x[:, :7])) <= TOL  # position m, quaternion
    assert np.max(np.abs(fast.x[:, 7:13] - slow.x[:, 7:13])) <= 1e-7
    assert np.max(np.abs(fast.x[:, 13:] - slow.x[:, 13:])) <= 1e-6
    assert np.max(np.abs(fast.u - slow.u)) <= 1e-6
    assert np.max(np.abs(fast.u_raw - slow.u_raw)) <= 1e-6


# --------------------------------------------------------------------------- kernel vs numpy
def test_ctc_unsaturated_equals_the_numpy_loop(model, ref_circle):
    fast = track(model, ref_circle, "ctc", duration=T, rate=RATE, v_limit=None)
    assert fast.info["loop"] == "compiled"
    _assert_same(fast, _reference_run(model, ref_circle, "ctc", duration=T, v_limit=None))
    assert not fast.saturated.any()
    assert np.max(np.abs(fast.error[fast.t > 0.3, :3])) < 1e-3


def test_ctc_saturated_equals_the_numpy_loop(model, ref_circle):
    fast = track(model, ref_circle, "ctc", duration=T, rate=RATE, v_limit=6.0)
    _assert_same(fast, _reference_run(model, ref_circle, "ctc", duration=T, v_limit=6.0))
    assert fast.saturated.any() and not fast.saturated.all()
    assert np.max(np.abs(fast.u)) <= 6.0 < np.max(np.abs(fast.u_raw))
    assert "first at t" in fast.summary()


@pytest.mark.pure_python
def test_ctc_current_gain_and_per_coordinate_gains(model, ref_circle):
    gains = Gains(
        kp=np.array([300.0, 300, 300, 400, 400, 500]), kd=np.array([35.0, 35, 35, 40, 40, 45])
    )
    ctl = ComputedTorque(model, ref_circle, gains=gains, current_gain=2.0)
    fast = track(model, ref_circle, ctl, duration=0.1, rate=RATE, v_limit=None)
    _assert_same(fast, _reference_run(model, ref_circle, ctl, duration=0.1, v_limit=None))


@pytest.mark.parametrize("kind", ["pd", "lqr"])
def test_joint_pd_and_lqr_equal_the_numpy_loop(model, ref_circle, kind):
    fast = track(model, ref_circle, kind, duration=T, rate=RATE)
    _assert_same(fast, _reference_run(model, ref_circle, kind, duration=T))


def test_plant_differs_from_the_controller_model(model, ref_circle):
    plant = model.with_params(m_p=1.1 * model.params.m_p)
    fast = track(model, ref_circle, "ctc", duration=0.1, rate=RATE, plant=plant)
    _assert_same(fast, _reference_run(model, ref_circle, "ctc", duration=0.1, plant=plant))


def test_stroke_stop_at_the_same_sample(model, ref_circle):
    L0 = model.platform.inverse_kinematics(model.platform.home).lengths[0]
    narrow = hd.BondGraphModel(model.platform.replace(stroke=(L0 - 0.004, L0 + 0.004)))
    fast = track(narrow, ref_circle, "ctc", duration=T, rate=RATE, check=False)
    slow = _reference_run(narrow, ref_circle, "ctc", duration=T)
    assert fast.status == slow.status == "stopped"
    assert "stroke limit" in fast.message
    _assert_same(fast, slow)


def test_measurement_noise_runs_compiled_reproducibly(model, ref_circle):
    p0, v0 = ref_circle.pose(0.0), ref_circle.twist(0.0)
    x0 = model.state(p0, v0, model.inverse_dynamics_full(p0, v0, ref_circle.accel(0.0)).currents)
    kw = dict(duration=0.2, rate=RATE, x0=x0, noise=1e-5, seed=4)
    res = track(model, ref_circle, "ctc", **kw)
    assert res.info["loop"] == "compiled"
    np.testing.assert_array_equal(res.x, track(model, ref_circle, "ctc", **kw).x)  # same seed
    draws = np.random.default_rng(4).normal(0.0, 1e-5, (res.t.size, 6))
    _assert_same(res, _reference_run(model, ref_circle, "ctc", duration=0.2, x0=x0, noise=draws))
    assert np.allclose(np.diff(res.t), 1e-3)
    assert np.max(np.abs(res.error[:, :3])) < 1e-3
    clean = track(model, ref_circle, "ctc", duration=0.2, rate=RATE, x0=x0)
    assert not np.allclose(res.u, clean.u)  # the noise reaches the controller
    other = track(model, ref_circle, "ctc", **{**kw, "seed": 5})
    assert not np.allclose(res.u, other.u)


def test_plain_callable_runs_in_the_python_loop(model, ref_circle):
    ctl = ComputedTorque(model, ref_circle)
    kw = dict(duration=0.02, rate=RATE)
    fast = track(model, ref_circle, ctl, **kw)
    slow = track(model, ref_circle, lambda t, x: ctl(t, x), **kw)
    assert fast.info["loop"] == "compiled" and slow.info["loop"] == "python"
    _assert_same(fast, slow)
    noisy = track(model, ref_circle, lambda t, x: ctl(t, x), noise=1e-5, **kw)
    np.testing.assert_allclose(
        noisy.x, track(model, ref_circle, ctl, noise=1e-5, **kw).x, rtol=0, atol=1e-9
    )
    assert track(model, ref_circle, "ctc", duration=0.02).info["loop"] == "continuous"


class _Wrapped:
    """A plant the loop kernels do not know (no kernel data): rhs, state and params only."""

    def __init__(self, model):
        self.model, self.params = model, model.params

    def rhs(self, t, x, u):
        return self.model.rhs(t, x, u)

    def state(self, *args):
        return self.model.state(*args)


def test_runs_compiled_needs_a_named_controller_and_kernel_models(model, ref_circle):
    ctl = ComputedTorque(model, ref_circle)
    assert runs_compiled(ctl, model)
    assert not runs_compiled(lambda t, x: ctl(t, x), model)
    other = _Wrapped(model)
    assert not runs_compiled(ctl, other)
    with pytest.raises(
        ParameterError, match="covers CompiledController, ComputedTorque, JointPD and LQR"
    ):
        sampled_run(ctl, other, model.state(model.platform.home), 0.01, RATE,
                    v_limit=None, substeps=4, stroke=None)  # fmt: skip
    kw = dict(duration=0.02, rate=RATE)
    r = track(model, ref_circle, "ctc", plant=other, **kw)
    assert r.info["loop"] == "python"
    _assert_same(r, track(model, ref_circle, "ctc", **kw))


def test_two_body_legs_run_compiled():
    m2 = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    traj = default_circle(m2)
    fast = track(m2, traj, "ctc", duration=0.2, rate=RATE)
    assert fast.info["loop"] == "compiled"
    _assert_same(fast, _reference_run(m2, traj, "ctc", duration=0.2))


@pytest.mark.parametrize("bad", ["nan_current", "zero_quaternion"])
def test_bad_state_is_a_hexadyn_error(model, ref_circle, bad):
    x0 = model.state(model.platform.home)
    if bad == "nan_current":
        x0[13] = np.nan
    else:
        x0[3:7] = 0.0
    with pytest.raises(SimulationError, match="t = 0 s") as exc:
        track(model, ref_circle, "ctc", duration=0.01, rate=RATE, x0=x0)
    assert ("x[13]" in str(exc.value)) if bad == "nan_current" else "quaternion" in str(exc.value)
    with pytest.raises(HexadynError):  # the numpy loop refuses it too
        _reference_run(model, ref_circle, "ctc", duration=0.01, x0=x0)


def test_reference_sampling_matches_the_trajectory(model, ref_circle):
    step = StepReference(
        np.r_[model.platform.home.position, 0, 0, 0],
        np.r_[model.platform.home.position, 0.01, -0.02, 0.03],
        0.0,
        0.2,
    )

    class Own(Trajectory):  # a trajectory with its own pose method
        def evaluate(self, t):
            return step.evaluate(t)

        def pose(self, t):
            return step.pose(t)

    times = np.arange(51) * 0.01
    for traj in (ref_circle, step, Own()):
        REF = sample_reference(traj, times)
        assert REF.shape == (times.size, 18) and REF.flags.c_contiguous
        TR, VR, AR = REF[:, :3], REF[:, 6:12], REF[:, 12:]
        RR = hd.Pose(TR, matrix_from_angles(REF[:, 3:6])).rotation
        pose = traj.pose(times)
        assert np.max(np.abs(TR - pose.position)) < 1e-15
        assert np.max(np.abs(RR - pose.rotation)) < 1e-14
        assert np.max(np.abs(VR - traj.twist(times))) < 1e-14
        assert np.max(np.abs(AR - traj.accel(times))) < 1e-13


# --------------------------------------------------------------------------- README numbers
@pytest.fixture(scope="module")
def ctc_run(model, ref_circle):
    return track(model, ref_circle, "ctc", duration=1.0, v_limit=None)


def test_default_circle_is_20mm_half_hertz_centred_at_home(model, ref_circle):
    t = np.linspace(0, 2.0, 201)
    q = ref_circle.coordinates(t)
    home = model.platform.home.position
    assert np.allclose(np.hypot(q[:, 0] - home[0], q[:, 1] - home[1]), 0.02, atol=1e-15)
    assert np.allclose(q[:, 2], home[2])
    assert np.allclose(q[0], q[-1], atol=1e-12)  # period 2 s


def test_computed_torque_tracks_the_circle_below_0p1_mm(ctc_run):
    res = ctc_run
    assert res.status == "completed"
    after = res.t >= 0.6
    assert np.max(np.abs(res.error[after, :3])) < 1e-4
    assert np.max(np.abs(res.error[after, 3:])) < 1e-4


def test_computed_torque_error_follows_the_designed_second_order_response(
    model, ref_circle, ctc_run
):
    res = ctc_run
    home = model.platform.home
    e0 = ref_circle.coordinates(0.0) - np.r_[home.position, 0, 0, 0]
    ed0 = np.r_[ref_circle.twist(0.0)[3:], 0, 0, 0]
    analytic = pd_error_response(res.t, e0[:3], ed0[:3], 20.0, 1.0)
    # ë + 40 ė + 400 e = 0 in each position coordinate, to 0.1 % of the 20 mm initial error
    assert np.max(np.abs(res.error[:, :3] - analytic)) < 2e-5
    assert np.max(np.abs(res.error[:, 0])) > 0.019  # the error does move by 20 mm


def test_sampled_computed_torque_tracks_the_circle_too(model, ref_circle):
    res = track(model, ref_circle, "ctc", duration=1.0, rate=RATE, v_limit=None)
    assert np.max(np.abs(res.error[res.t >= 0.6, :3])) < 1e-4


def test_lqr_holds_a_5mm_step_as_designed(model):
    home = model.platform.home
    target = np.r_[home.position + [0, 0, 0.005], 0, 0, 0]
    hold = Hold(target)
    target_pose = hold.pose(0.0)
    lq = make_controller(model, hold, "lqr", operating_pose=target_pose)
    res = track(model, hold, lq, duration=1.5, dt_out=0.01)
    assert res.status == "completed"
    assert np.max(np.abs(res.error[-1])) < 1e-6  # no steady error
    dx0 = np.zeros(18)
    dx0[2] = -0.005
    dx0[12:] = model.holding_currents(home) - model.holding_currents(target_pose)
    Acl = lq.A - lq.B @ lq.K
    lin = np.array([(expm(Acl * t) @ dx0)[2] for t in res.t])
    assert np.max(np.abs(-res.error[:, 2] - lin)) < 0.05 * 0.005  # within 5 % of linear


def test_joint_pd_with_gravity_compensation_holds_and_tracks(model):
    home = model.platform.home
    q0 = np.r_[home.position, 0, 0, 0]
    step = StepReference(q0, q0 + [0, 0, 0.005, 0, 0, 0], t0=0.0, rise=0.3)
    res = track(model, step, "pd", duration=0.8, dt_out=0.01)
    assert res.status == "completed"
    assert abs(res.q[-1, 2] - res.q[0, 2] - 0.005) < 1e-4  # it moved up by 5 mm
    assert np.max(np.abs(res.error[-1])) < 1e-4


def test_saturation_is_honoured_and_reported(model, ref_circle):
    res = track(model, ref_circle, "ctc", duration=0.4, v_limit=10.0)
    assert np.max(np.abs(res.u)) <= 10.0 + 1e-12 < np.max(np.abs(res.u_raw))
    assert 0 < res.saturation_fraction < 1 and res.saturated[0]
    assert "saturated" in res.summary() and "±10 V" in res.summary()


# --------------------------------------------------------------------------- argument checks
def test_infeasible_reference_is_rejected_with_time_and_leg(model):
    big = circle(np.r_[model.platform.home.position, 0, 0, 0], 0.2, 0.5)
    with pytest.raises(hd.WorkspaceError, match=r"t = 0 s: leg \d"):
        track(model, big, "ctc", duration=1.0)


def test_bad_arguments(model, ref_circle):
    with pytest.raises(ParameterError, match="unknown controller"):
        track(model, ref_circle, "mpc", duration=0.1)
    with pytest.raises(ParameterError, match="voltage limit"):
        track(model, ref_circle, "ctc", duration=0.1, v_limit=-1.0)
    with pytest.raises(ParameterError, match="needs a sampled controller"):
        track(model, ref_circle, "ctc", duration=0.1, noise=1e-5)
    with pytest.raises(ParameterError, match="duration"):
        track(model, ref_circle, "ctc", duration=-1.0)
    with pytest.raises(ParameterError, match="a CompiledController or a callable"):
        track(model, ref_circle, 3, duration=0.1)


@pytest.mark.parametrize(
    ("kw", "needle"),
    [
        ({"rate": np.nan}, "sampling rate nan Hz"),
        ({"rate": -5.0}, "sampling rate -5.0 Hz"),
        ({"rate": np.inf}, "sampling rate inf Hz"),
        ({"rate": 100.0, "noise": -1.0}, "noise σ = -1.0 m"),
        ({"rate": 100.0, "noise": np.nan}, "noise σ = nan m"),
    ],
)
def test_bad_rate_or_noise(model, ref_circle, kw, needle):
    with pytest.raises(ParameterError, match=needle):
        track(model, ref_circle, "ctc", duration=0.01, **kw)


def test_the_stewart_namespace_runs_the_same_track():
    """``from hexadyn.control import stewart as cs`` (earlier versions' module) gives the same
    functions: a 1 kHz run through ``cs.track`` equals one through ``closed_loop.track``."""
    import numpy as np

    import hexadyn as hd
    from hexadyn.control import closed_loop
    from hexadyn.control import stewart as cs

    assert cs.track is closed_loop.track and cs.default_circle is closed_loop.default_circle
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    ref = cs.default_circle(model)
    a = cs.track(model, ref, "pd", duration=0.1, rate=1000.0)
    b = closed_loop.track(model, ref, "pd", duration=0.1, rate=1000.0)
    assert np.array_equal(a.q, b.q) and np.array_equal(a.u, b.u)


# --------------------------------------------------------------------------- resource bounds
def test_oversized_runs_are_refused_before_allocating(model, ref_circle):
    """--rate 1e9 over 0.2 s (2e8 samples) and 1e6 s continuous are refused at once, naming
    the estimate and the limit; max_memory / max_steps raise the limits."""
    import time

    t = time.perf_counter()
    with pytest.raises(ParameterError) as exc:
        track(model, ref_circle, duration=0.2, rate=1e9)
    assert "2e+08 samples would need about 134 GiB" in str(exc.value)
    assert "limit of 2 GiB" in str(exc.value)
    with pytest.raises(ParameterError, match="2e\\+08 samples would need about 134 GiB"):
        track(model, ref_circle, duration=1e6, check=False)
    assert time.perf_counter() - t < 1.0
    # the memory limit raised, the work limit (RK4 sub-steps) still refuses; both raised: ok
    with pytest.raises(ParameterError, match="2e\\+08 steps of work, more than the limit of 1e"):
        check_run_size(model, 0.2, 1e9, 0.005, max_memory=200.0)
    check_run_size(model, 0.2, 1e9, 0.005, max_memory=200.0, max_steps=None)
    with pytest.raises(ParameterError, match="limit of 1e-06 GiB"):
        track(model, ref_circle, duration=0.01, rate=1000, max_memory=1e-6)
    with pytest.raises(ParameterError, match="steps of work, more than the limit of 10"):
        track(model, ref_circle, duration=0.01, rate=1000, max_steps=10)
    assert track(model, ref_circle, duration=0.01, rate=1000, max_memory=1e-3).t.size == 11
