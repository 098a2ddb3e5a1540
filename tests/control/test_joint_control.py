"""Decentralised joint controllers (hexadyn.control.joint_control): the joint PID with
gravity feed-forward equals its Python twin (the model's holding voltages at the reference
pose and leg kinematics, the Python loop) and holds a 5 mm step; integral force feedback
follows its filter recursion on the measured leg forces and damps the residual oscillation
of a weakly damped joint loop."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.control.closed_loop import track
from hexadyn.control.joint_control import PID_GAINS, integral_force_feedback, joint_pid
from hexadyn.control.sensors import Sensors
from hexadyn.control.trajectories import Hold, StepReference
from hexadyn.errors import ParameterError
from hexadyn.pose import Pose
from hexadyn.rotations import matrix_from_quat_wxyz

RATE = 1000.0


@pytest.fixture(scope="module")
def model():
    return hd.BondGraphModel(hd.preset("yildiz2012"))


@pytest.fixture(scope="module")
def step(model):
    q0 = np.r_[model.platform.home.position, model.platform.home.angles()]
    return StepReference(q0, q0 + [0, 0, 0.005, 0, 0, 0], t0=0.05, rise=0.3)


class PythonJointPID:
    """The joint PID with gravity feed-forward as a plain callable V = f(t, x)."""

    def __init__(self, model, traj):
        self.model, self.traj, self.z = model, traj, np.zeros(6)

    def __call__(self, t, x):
        if t == 0.0:
            self.z[:] = 0.0
        kp, ki, kd, vmax = PID_GAINS
        kin = self.model.leg_kinematics(Pose(x[:3], matrix_from_quat_wxyz(x[3:7])), x[7:13])
        ref_pose = self.traj.pose(t)
        kin_d = self.model.leg_kinematics(ref_pose, self.traj.twist(t))
        e = kin_d.L - kin.L
        self.z = np.clip(self.z + e / RATE, -vmax / ki, vmax / ki)
        hold = self.model.holding_voltages(ref_pose)
        return hold + kp * e + ki * self.z + kd * (kin_d.Ldot - kin.Ldot)


def test_joint_pid_equals_its_python_twin_and_holds_the_step(model, step):
    kw = dict(duration=0.6, rate=RATE)
    fast = track(model, step, joint_pid(model, rate=RATE), **kw)
    slow = track(model, step, PythonJointPID(model, step), **kw)
    assert fast.info["loop"] == "compiled" and slow.info["loop"] == "python"
    assert np.max(np.abs(fast.x[:, :3] - slow.x[:, :3])) <= 1e-9  # m
    assert np.max(np.abs(fast.u_raw - slow.u_raw)) <= 1e-6  # V
    assert np.max(np.abs(fast.error[-50:, :3])) < 1e-5  # the step is held
    assert np.max(np.abs(fast.u_raw)) < 10.0


def _kicked(model, controller, duration=1.0):
    home = model.platform.home
    x0 = model.state(home)
    x0[12] = 0.02  # 20 mm/s upwards
    sensors = Sensors(delay_samples=0, force_sensors=True)
    ref = Hold(np.r_[home.position, home.angles()])
    return track(model, ref, controller, duration=duration, rate=RATE, sensors=sensors, x0=x0)


def test_iff_filter_state_follows_its_recursion(model):
    g, wi = 3.0, 1.0
    base = joint_pid(model, rate=RATE, ki=0.0, kd=0.0)
    res = _kicked(model, integral_force_feedback(base, rate=RATE, gain=g, corner=wi), 0.1)
    W = res.info["controller_state"][:, :6]  # row j: the filter state before sample j
    dF = model.params.Kt * (res.x[:, 13:19] - res.x[0, 13:19])  # tared force sensors
    pred = W[:-1] + (dF[:-1] - wi * W[:-1]) / RATE
    assert np.allclose(W[1:], pred, rtol=1e-12, atol=1e-12)
    assert np.max(np.abs(W)) > 1e-4  # the filter moved


def test_iff_damps_the_residual_oscillation(model):
    base = joint_pid(model, rate=RATE, ki=0.0, kd=0.0)
    plain = _kicked(model, base)
    damped = _kicked(model, integral_force_feedback(base, rate=RATE, gain=3.0, corner=1.0))
    tail = slice(500, None)  # 0.5 … 1 s
    a = np.max(np.abs(plain.error[tail, 2]))
    b = np.max(np.abs(damped.error[tail, 2]))
    assert b < 0.85 * a  # measured here: 2.8e-5 vs 3.6e-5 m over 0.2 … 1 s


def test_bad_gains_are_refused(model):
    with pytest.raises(ParameterError, match="kp"):
        joint_pid(model, rate=RATE, kp=-1.0)
    with pytest.raises(ParameterError, match="IFF gain"):
        integral_force_feedback(joint_pid(model, rate=RATE), rate=RATE, gain=np.nan)
