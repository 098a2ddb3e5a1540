"""Sensors of the compiled sampled loop (hexadyn.control.sensors): encoder quantisation and
noise, the sample-and-hold delay, leg force sensors and the IMU, checked against the true
states of the run (inverse kinematics, finite differences of the recorded twist)."""

from __future__ import annotations

import numba
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import hexadyn as hd
from hexadyn.control.closed_loop import track
from hexadyn.control.compiled import CONTROLLER_SIG, CompiledController
from hexadyn.control.sensors import MEASURED, Sensors
from hexadyn.control.trajectories import Hold
from hexadyn.errors import ParameterError
from hexadyn.pose import Pose
from hexadyn.rotations import matrix_from_quat_wxyz

RATE = 1000.0


@numba.njit(CONTROLLER_SIG)
def recorder(t, x, ref, z, p, u):  # holds the voltages p (6,), records what it measures
    for k in range(x.shape[0]):
        z[k] = x[k]
    for k in range(6):
        u[k] = p[k]
    return 0


@pytest.fixture(scope="module")
def model():
    return hd.BondGraphModel(hd.preset("yildiz2012"))


def _run(model, sensors, duration=0.05):
    home = model.platform.home
    ctl = CompiledController(recorder, model.holding_voltages(home), n_state=37)
    ref = Hold(np.r_[home.position, home.angles()])
    res = track(model, ref, ctl, duration=duration, rate=RATE, sensors=sensors)
    return res, res.info["controller_state"][1:]  # row j: the measurement used at sample j


def _lengths(model, X):
    plat = model.platform
    return np.array(
        [plat.inverse_kinematics(Pose(x[:3], matrix_from_quat_wxyz(x[3:7]))).lengths for x in X]
    )


def test_encoders_quantise_and_the_measurement_is_one_sample_old(model):
    res_m = 1e-4
    res, M = _run(model, Sensors(encoder_resolution=res_m, delay_samples=1))
    L_true = _lengths(model, res.x)
    Lm = M[:, MEASURED["lengths"]]
    steps = Lm / res_m
    assert np.max(np.abs(steps - np.round(steps))) < 1e-6  # on the encoder grid
    # sample j sees round(L(t_{j−1})/res)·res (sample 0 at j = 0)
    expect = res_m * np.floor(L_true[:-2] / res_m + 0.5)
    assert np.array_equal(Lm[1:], expect)
    assert np.array_equal(Lm[0], res_m * np.floor(L_true[0] / res_m + 0.5))
    # the measured pose is the forward kinematics of the quantised lengths
    meas = _lengths(model, M[:, :19])
    assert np.max(np.abs(meas - Lm)) < 1e-9


def test_encoder_noise_has_the_given_sigma(model):
    res, M = _run(model, Sensors(encoder_noise=1e-5, delay_samples=0), duration=0.2)
    dL = M[:, MEASURED["lengths"]] - _lengths(model, res.x[:-1])
    assert abs(np.std(dL) / 1e-5 - 1) < 0.1 and abs(np.mean(dL)) < 2e-6


def test_differenced_twist_is_the_backward_difference_of_the_measured_poses(model):
    res, M = _run(model, Sensors(encoder_noise=1e-6, delay_samples=0, twist="difference"))
    assert np.array_equal(M[0, 7:13], np.zeros(6))
    v = (M[1:, 0:3] - M[:-1, 0:3]) * RATE
    assert np.allclose(M[1:, 10:13], v, rtol=1e-12, atol=1e-12)
    R = matrix_from_quat_wxyz(M[:, 3:7])
    w = Rotation.from_matrix(R[1:] @ np.transpose(R[:-1], (0, 2, 1))).as_rotvec() * RATE
    assert np.allclose(M[1:, 7:10], w, rtol=1e-9, atol=1e-9)
    # it follows the plant's twist to within the noise: 1e-6 m · √2 · 1 kHz ≈ 1.4 mm/s
    assert np.max(np.abs(M[1:, 10:13] - res.x[1:-1, 10:13])) < 0.02


def test_current_noise_has_the_given_sigma(model):
    res, M = _run(model, Sensors(current_noise=1e-3, delay_samples=0), duration=0.2)
    di = M[:, 13:19] - res.x[:-1, 13:19]
    assert abs(np.std(di) / 1e-3 - 1) < 0.1
    assert np.allclose(M[:, :13], res.x[:-1, :13], rtol=0, atol=1e-10)  # noise-free encoders


def test_force_sensors_and_imu_read_the_true_state(model):
    res, M = _run(model, Sensors(delay_samples=0, force_sensors=True, imu=True))
    X = res.x[:-1]
    Kt = model.params.Kt
    assert np.allclose(M[:, MEASURED["forces"]], Kt * X[:, 13:19], rtol=1e-12, atol=1e-9)
    R = matrix_from_quat_wxyz(X[:, 3:7])
    w_body = np.einsum("nki,nk->ni", R, X[:, 7:10])
    assert np.allclose(M[:, MEASURED["angular_rate"]], w_body, atol=1e-12)
    # specific force Rᵀ(ẗ − g) with ẗ by central differences of the recorded velocity
    acc = (res.x[2:, 10:13] - res.x[:-2, 10:13]) * RATE / 2
    f = np.einsum("nki,nk->ni", R[1:], acc - model.params.gravity)
    assert np.allclose(M[1:, MEASURED["specific_force"]], f, atol=1e-3)
    assert abs(np.linalg.norm(f[0]) - 9.81) < 0.01  # at rest: gravity's reaction


def test_noise_free_sensors_without_delay_equal_the_plain_loop(model):
    home = model.platform.home
    ref = Hold(np.r_[home.position, home.angles()])
    a = track(model, ref, "pd", duration=0.05, rate=RATE)
    b = track(model, ref, "pd", duration=0.05, rate=RATE, sensors=Sensors(delay_samples=0))
    assert np.array_equal(a.x, b.x)


def test_bad_sensor_arguments_are_refused(model):
    with pytest.raises(ParameterError, match="encoder_noise"):
        Sensors(encoder_noise=-1.0)
    with pytest.raises(ParameterError, match="delay_samples"):
        Sensors(delay_samples=0.5)
    home = model.platform.home
    ref = Hold(np.r_[home.position, home.angles()])
    with pytest.raises(ParameterError, match="sampled run"):
        track(model, ref, "pd", duration=0.05, sensors=Sensors())
    with pytest.raises(ParameterError, match="compiled loop"):
        track(model, ref, lambda t, x: np.zeros(6), duration=0.05, rate=RATE, sensors=Sensors())
