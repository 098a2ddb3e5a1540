"""Closed-loop control of the Stewart platform (issue 7)."""

import numpy as np
import pytest
from scipy.linalg import expm

import hexadyn as hd
from hexadyn.cli import main
from hexadyn.control import stewart as cs
from hexadyn.control.tracking import pd_error_response
from hexadyn.control.trajectories import Hold, Step, circle


@pytest.fixture(scope="module")
def ctc_run(model):
    traj = cs.default_circle(model)
    return traj, cs.track(model, traj, "ctc", duration=1.0, v_limit=None)


def test_default_circle_is_20mm_half_hertz_centred_at_home(model):
    traj = cs.default_circle(model)
    t = np.linspace(0, 2.0, 201)
    q = traj.coordinates(t)
    home = model.platform.home.position
    r = np.hypot(q[:, 0] - home[0], q[:, 1] - home[1])
    assert np.allclose(r, 0.02, atol=1e-15)
    assert np.allclose(q[:, 2], home[2])
    assert np.allclose(q[0], q[-1], atol=1e-12)  # period 2 s


def test_computed_torque_tracks_circle_below_0p1_mm(ctc_run):
    traj, res = ctc_run
    assert res.status == "completed"
    after = res.t >= 0.6
    assert np.max(np.abs(res.error[after, :3])) < 1e-4
    assert np.max(np.abs(res.error[after, 3:])) < 1e-4


def test_computed_torque_error_follows_the_designed_second_order_response(model, ctc_run):
    traj, res = ctc_run
    home = model.platform.home
    e0 = traj.coordinates(0.0) - np.r_[home.position, 0, 0, 0]
    ed0 = np.r_[traj.twist(0.0)[3:], 0, 0, 0]
    analytic = pd_error_response(res.t, e0[:3], ed0[:3], 20.0, 1.0)
    # ë + 40 ė + 400 e = 0 in each position coordinate, to 0.1 % of the 20 mm initial error
    assert np.max(np.abs(res.error[:, :3] - analytic)) < 2e-5
    # and it is not trivially satisfied: the error does move by 20 mm
    assert np.max(np.abs(res.error[:, 0])) > 0.019


def test_saturation_is_honoured_and_reported(model):
    traj = cs.default_circle(model)
    res = cs.track(model, traj, "ctc", duration=0.4, v_limit=10.0)
    assert np.max(np.abs(res.u)) <= 10.0 + 1e-12
    assert np.max(np.abs(res.u_raw)) > 10.0
    assert 0 < res.saturation_fraction < 1
    assert res.saturated[0]
    assert "saturated" in res.summary() and "±10 V" in res.summary()


def test_lqr_stabilises_the_full_linearisation_at_home(model):
    home = model.platform.home
    lq = cs.LQR(model, Hold(np.r_[home.position, 0, 0, 0]))
    A, B = model.linearize(model.state(home), model.holding_voltages(home))
    assert np.max(np.linalg.eigvals(A).real) > 4.0  # open loop: a saddle (spec §5)
    assert np.max(lq.closed_loop_poles().real) < 0


def test_lqr_holds_a_5mm_step_as_designed(model):
    home = model.platform.home
    target = np.r_[home.position + [0, 0, 0.005], 0, 0, 0]
    ref = Hold(target)
    target_pose = ref.pose(0.0)
    lq = cs.LQR(model, ref, operating_pose=target_pose)
    res = cs.track(model, ref, lq, duration=1.5, dt_out=0.01)
    assert res.status == "completed"
    # no steady error: the target is an equilibrium under the feed-forward voltages
    assert np.max(np.abs(res.error[-1])) < 1e-6
    # the transient is the one the linear design predicts (5 mm start, same gain)
    dx0 = np.zeros(18)
    dx0[2] = -0.005
    dx0[12:] = model.holding_currents(home) - model.holding_currents(target_pose)
    Acl = lq.A - lq.B @ lq.K
    lin = np.array([(expm(Acl * t) @ dx0)[2] for t in res.t])
    assert np.max(np.abs(-res.error[:, 2] - lin)) < 0.05 * 0.005


def test_joint_pd_with_gravity_compensation_holds_and_tracks(model):
    home = model.platform.home
    q0 = np.r_[home.position, 0, 0, 0]
    step = Step(q0, q0 + [0, 0, 0.005, 0, 0, 0], t0=0.0, rise=0.3)
    res = cs.track(model, step, "pd", duration=0.8, dt_out=0.01)
    assert res.status == "completed"
    assert abs(res.q[-1, 2] - res.q[0, 2] - 0.005) < 1e-4  # it moved up by 5 mm
    assert np.max(np.abs(res.error[-1])) < 1e-4


def test_sampled_controller_with_leg_noise(model):
    traj = cs.default_circle(model)
    p0, v0 = traj.pose(0.0), traj.twist(0.0)
    x0 = model.state(p0, v0, model.inverse_dynamics_full(p0, v0, traj.accel(0.0)).currents)
    res = cs.track(model, traj, "ctc", duration=0.2, rate=1000.0, noise=1e-5, x0=x0)
    assert np.allclose(np.diff(res.t), 1e-3)
    assert np.max(np.abs(res.error[:, :3])) < 1e-3
    clean = cs.track(model, traj, "ctc", duration=0.2, rate=1000.0, x0=x0)
    assert not np.allclose(res.u, clean.u)  # the noise reaches the controller


def test_infeasible_reference_is_rejected_with_time_and_leg(model):
    home = model.platform.home
    big = circle(np.r_[home.position, 0, 0, 0], 0.2, 0.5)
    with pytest.raises(hd.WorkspaceError, match=r"t = 0 s: leg \d"):
        cs.track(model, big, "ctc", duration=1.0)


def test_bad_arguments(model):
    traj = cs.default_circle(model)
    with pytest.raises(hd.ParameterError, match="unknown controller"):
        cs.track(model, traj, "mpc", duration=0.1)
    with pytest.raises(hd.ParameterError, match="voltage limit"):
        cs.track(model, traj, "ctc", duration=0.1, v_limit=-1.0)
    with pytest.raises(hd.ParameterError, match="needs a sampled controller"):
        cs.track(model, traj, "ctc", duration=0.1, noise=1e-5)
    with pytest.raises(hd.ParameterError, match="duration"):
        cs.track(model, traj, "ctc", duration=-1.0)


def test_pose_error_is_ordered_like_the_twist():
    a = hd.Pose.from_angles([0, 0, 0.4], [0.0, 0.0, 0.01])
    b = hd.Pose.from_angles([0.001, 0, 0.4], [0.0, 0.0, 0.0])
    e = cs.pose_error(a, b)
    assert np.allclose(e, [0, 0, 0.01, -0.001, 0, 0], atol=1e-12)


def test_cli_track_stewart(tmp_path, capsys):
    rc = main(["track", "yildiz2012", "--duration", "0.6", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0
    assert "controller ctc" in out and "RMS error" in out and "saturated" in out
    for f in ("tracking.csv", "tracking.png", "errors.png", "voltages.png"):
        assert (tmp_path / f).stat().st_size > 0
    rc = main(["track", "yildiz2012", "--model", "planar"])
    assert rc == 2
    assert "3-2-1 platform only" in capsys.readouterr().err
