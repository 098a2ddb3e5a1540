"""The Stewart platform's controllers: their kernels against the numpy formulation of
tests/reference/closed_loop_numpy.py, the LQR design, names and argument checks."""

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.control.closed_loop import default_circle
from hexadyn.control.controllers import (
    LQR,
    ComputedTorque,
    JointPD,
    Saturation,
    forces_to_voltages,
    make_controller,
    pose_error,
)
from hexadyn.control.tracking import Gains
from hexadyn.control.trajectories import Hold
from reference import closed_loop_numpy as ref


def _states(model, n=8, seed=1):
    """States near home: pose, twist and currents perturbed."""
    rng = np.random.default_rng(seed)
    home = model.platform.home
    out = []
    for _ in range(n):
        pose = hd.Pose.from_angles(
            home.position + rng.uniform(-0.01, 0.01, 3), rng.uniform(-0.05, 0.05, 3)
        )
        out.append(model.state(pose, rng.uniform(-0.1, 0.1, 6), rng.uniform(-1, 1, 6) + 0.5))
    return out


@pytest.fixture(scope="module")
def circle(model):
    return default_circle(model)


@pytest.mark.pure_python
@pytest.mark.parametrize("kind", ["ctc", "pd", "lqr"])
def test_controller_voltages_equal_the_numpy_formulation(model, circle, kind):
    kw = {"current_gain": 1.5} if kind != "lqr" else {}
    ctl = make_controller(model, circle, kind, **kw)
    twin = ref.twin_of(ctl)
    for k, x in enumerate(_states(model)):
        t = 0.137 * k
        np.testing.assert_allclose(ctl(t, x), twin(t, x), rtol=0, atol=1e-9)


def test_computed_torque_with_per_coordinate_gains(model, circle):
    gains = Gains(kp=np.array([300.0, 300, 300, 400, 400, 500]), kd=np.array([35.0] * 6))
    ctl = ComputedTorque(model, circle, gains=gains, current_gain=2.0)
    twin = ref.twin_of(ctl)
    for x in _states(model, 4, seed=5):
        np.testing.assert_allclose(ctl(0.3, x), twin(0.3, x), rtol=0, atol=1e-9)


def test_controllers_run_on_two_body_legs():
    """The laws use the controller model's own inverse dynamics: any leg model."""
    m2 = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    traj = default_circle(m2)
    x = m2.state(m2.platform.home)
    for kind in ("ctc", "pd", "lqr"):
        ctl = make_controller(m2, traj, kind)
        np.testing.assert_allclose(ctl(0.2, x), ref.twin_of(ctl)(0.2, x), rtol=0, atol=1e-9)


def test_forces_to_voltages_is_the_motor_inversion(model):
    x = _states(model, 1, seed=7)[0]
    F = np.linspace(-20.0, 30.0, 6)
    np.testing.assert_allclose(
        forces_to_voltages(model, x, F, current_gain=0.7),
        ref.forces_to_voltages(model, x, F, 0.7),
        rtol=0,
        atol=1e-12,
    )


@pytest.mark.pure_python
def test_pose_error_is_ordered_like_the_twist():
    a = hd.Pose.from_angles([0, 0, 0.4], [0.0, 0.0, 0.01])
    b = hd.Pose.from_angles([0.001, 0, 0.4], [0.0, 0.0, 0.0])
    e = pose_error(a, b)
    assert np.allclose(e, [0, 0, 0.01, -0.001, 0, 0], atol=1e-12)
    rng = np.random.default_rng(3)
    for _ in range(20):
        p = hd.Pose.from_angles(rng.normal(size=3), rng.uniform(-3, 3, 3))
        q = hd.Pose.from_angles(rng.normal(size=3), rng.uniform(-3, 3, 3))
        np.testing.assert_allclose(pose_error(p, q), ref.pose_error(p, q), atol=1e-12)


def test_lqr_stabilises_the_full_linearisation_at_home(model):
    home = model.platform.home
    lq = LQR(model, Hold(np.r_[home.position, 0, 0, 0]))
    A, _ = model.linearize(model.state(home), model.holding_voltages(home))
    assert np.max(np.linalg.eigvals(A).real) > 4.0  # open loop: a saddle
    assert np.max(lq.closed_loop_poles().real) < 0
    with pytest.raises(hd.ParameterError, match="LQR weights"):
        LQR(model, Hold(np.r_[home.position, 0, 0, 0]), Q=np.eye(3))


def test_joint_pd_default_gains_from_the_leg_space_inertia(model, circle):
    pd = JointPD(model, circle, omega_n=10.0, zeta=0.5)
    K = model.platform.jacobian(model.platform.home)
    Kinv = np.linalg.inv(K)
    m_eff = np.mean(np.diag(Kinv.T @ model.virtual_inertia(model.platform.home) @ Kinv))
    assert pd.kp == pytest.approx(m_eff * 100.0) and pd.kd == pytest.approx(10.0 * m_eff)


def test_saturation_clips_and_keeps_the_raw_command():
    sat = Saturation(lambda t, x: np.array([12.0, -15.0, 3.0, 0, 0, 0]), 10.0)
    np.testing.assert_array_equal(sat(0.0, None), [10.0, -10.0, 3.0, 0, 0, 0])
    assert sat.raw(0.0, None)[1] == -15.0
    assert Saturation(sat.controller, None)(0.0, None)[0] == 12.0
    for bad in (-1.0, 0.0, np.nan):
        with pytest.raises(hd.ParameterError, match="voltage limit"):
            Saturation(sat.controller, bad)


def test_unknown_controller_name(model, circle):
    with pytest.raises(hd.ParameterError, match="unknown controller 'mpc'"):
        make_controller(model, circle, "mpc")
