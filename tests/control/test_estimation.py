"""The extended Kalman filter on the model (hexadyn.control.estimation) in the compiled
sampled loop: under 10 µm encoder noise its pose estimate beats the forward kinematics of the
measured lengths (computed here from the same noise draws, by the Python FK), and the LQG
loop (LQR + filter) holds a 5 mm step on yildiz2012 within ±10 V."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.control.closed_loop import default_circle, track
from hexadyn.control.estimation import filter_estimates, kalman_controller, lqg
from hexadyn.control.sensors import Sensors
from hexadyn.control.trajectories import Hold, StepReference
from hexadyn.errors import ParameterError
from hexadyn.pose import Pose
from hexadyn.rotations import matrix_from_quat_wxyz

RATE = 1000.0


@pytest.fixture(scope="module")
def model():
    return hd.BondGraphModel(hd.preset("yildiz2012"))


def _fk_errors(model, X, noise):
    """|t − FK(L(x) + n)| per sample: the pose error of the FK estimate (m)."""
    plat = model.platform
    err = np.empty(X.shape[0])
    for j, x in enumerate(X):
        pose = Pose(x[:3], matrix_from_quat_wxyz(x[3:7]))
        meas = plat.forward_kinematics(
            plat.inverse_kinematics(pose).lengths + noise[j, :6], pose, check_stroke=False
        )
        err[j] = np.linalg.norm(meas.position - x[:3])
    return err


@pytest.mark.parametrize(("delay", "current_noise"), [(0, 0.0), (1, 0.0), (1, 1e-3)])
def test_filter_pose_error_is_below_the_forward_kinematics_error(model, delay, current_noise):
    home = model.platform.home
    ref = Hold(np.r_[home.position, home.angles()])
    sensors = Sensors(encoder_noise=1e-5, delay_samples=delay, current_noise=current_noise)
    ctl = kalman_controller(model, "lqr", rate=RATE, sensors=sensors, trajectory=ref)
    res = track(model, ref, ctl, duration=0.5, rate=RATE, sensors=sensors, seed=3)
    E = filter_estimates(res)
    ekf = np.linalg.norm(E[:-1, :3] - res.x[:-1, :3], axis=1)[50:]
    n = res.t.size
    fk = _fk_errors(model, res.x, sensors.draw(n, np.random.default_rng(3)))[50:]
    rms = lambda e: float(np.sqrt(np.mean(e**2)))  # noqa: E731
    assert rms(ekf) < 0.5 * rms(fk)  # measured here: 4.6 µm vs 22.5 µm (delay 0)
    assert res.status == "completed"


def test_lqg_holds_a_5_mm_step_within_10_volts(model):
    home = model.platform.home
    q0 = np.r_[home.position, home.angles()]
    step = StepReference(q0, q0 + [0, 0, 0.005, 0, 0, 0], t0=0.05, rise=0.3)
    sensors = Sensors(encoder_resolution=1e-6, encoder_noise=1e-5, delay_samples=1)
    ctl = lqg(model, step, rate=RATE, sensors=sensors)
    res = track(model, step, ctl, duration=1.0, rate=RATE, sensors=sensors)
    assert res.status == "completed"
    assert np.max(np.abs(res.u_raw)) < 10.0  # never saturated
    assert abs(res.q[-1, 2] - q0[2] - 0.005) < 5e-5  # moved up by 5 mm
    assert np.max(np.abs(res.error[-100:, :3])) < 5e-5


def test_filter_arguments_are_checked(model):
    home = model.platform.home
    ref = Hold(np.r_[home.position, home.angles()])
    with pytest.raises(ParameterError, match="encoder noise"):
        kalman_controller(model, "lqr", rate=RATE, sensors=Sensors(), trajectory=ref)
    with pytest.raises(ParameterError, match="delay_samples 0 or 1"):
        kalman_controller(
            model, "lqr", rate=RATE, sensors=Sensors(encoder_noise=1e-5, delay_samples=2),
            trajectory=ref,
        )  # fmt: skip
    with pytest.raises(ParameterError, match="needs the trajectory"):
        kalman_controller(model, "lqr", rate=RATE, sensors=Sensors(encoder_noise=1e-5))


def test_the_imu_angular_rate_sharpens_the_twist_estimate(model):
    """h = R̂ᵀω̂ with ∂h/∂δφ = R̂ᵀ[ω̂]×: a precise gyro (10 µrad/s) cuts the ω error."""
    ref = default_circle(model)
    errs = []
    for imu in (False, True):
        sensors = Sensors(encoder_noise=1e-5, imu=imu, gyro_noise=1e-5)
        ctl = kalman_controller(model, "lqr", rate=RATE, sensors=sensors, trajectory=ref)
        res = track(model, ref, ctl, duration=0.5, rate=RATE, sensors=sensors)
        E = filter_estimates(res)
        dw = E[100:-1, 7:10] - res.x[100:-1, 7:10]
        errs.append(np.sqrt(np.mean(np.sum(dw**2, axis=1))))
    assert errs[1] < errs[0] / 3  # measured here over 1 s: 1.6e-5 vs 9.6e-5 rad/s
