"""The excitation design: inside the limits, a better-conditioned base regressor, forces equal
to the model's inverse dynamics."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import hexadyn as hd


@pytest.fixture(scope="module")
def design():
    model = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    return model, hd.excitation_trajectory(
        model, 2.0, harmonics=1, samples_per_period=24, max_iterations=2, sample_rate=200.0
    )


def test_design_keeps_the_limits_and_lowers_the_condition_number(design):
    model, ex = design
    lo, hi = model.platform.stroke[:, 0], model.platform.stroke[:, 1]
    assert np.all(ex.leg_lengths >= lo) and np.all(ex.leg_lengths <= hi)
    assert np.abs(ex.voltages).max() <= 10.0 * 1.05
    assert ex.condition_number <= ex.start_condition
    assert "cond(base regressor)" in ex.report()


def test_trajectory_is_periodic_and_consistent(design):
    model, ex = design
    T = ex.period
    k = int(round(T * 200.0))
    assert np.allclose(ex.pose.position[k], ex.pose.position[0], atol=1e-12)
    assert np.allclose(ex.pose.position[0], model.platform.home.position, atol=1e-12)
    j = 37
    F = model.inverse_dynamics(ex.pose[j], ex.twist[j], ex.accel[j])
    assert np.allclose(F, ex.leg_forces[j], rtol=1e-12, atol=1e-12)
    # the twist is the derivative of the pose: leg rates against a central difference
    dt = 1 / 200.0
    Ld = (ex.leg_lengths[j + 1] - ex.leg_lengths[j - 1]) / (2 * dt)
    assert np.allclose(model.platform.jacobian(ex.pose[j]) @ ex.twist[j], Ld, atol=2e-4)


def test_bad_arguments():
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    with pytest.raises(hd.ParameterError, match="duration"):
        hd.excitation_trajectory(model, -1.0)
    with pytest.raises(hd.ParameterError, match="harmonics"):
        hd.excitation_trajectory(model, 1.0, harmonics=0)


def test_reference_is_the_designed_motion(design):
    model, ex = design
    ref = ex.reference()
    k = [0, 37, 211]
    t = ex.t[k]
    assert np.allclose(ref.pose(t).position, ex.pose[k].position, atol=1e-14)
    assert np.allclose(ref.twist(t), ex.twist[k], atol=1e-6)  # ex: Ė by a central difference
    assert np.allclose(ref.accel(t), ex.accel[k], atol=1e-5)


@pytest.mark.slow
def test_tracked_excitation_gives_a_well_conditioned_identification():
    """Design (1 s period, ±6 V for the loop's headroom), track it for 2 s with the joint PID
    on a rig whose parameters differ, identify from the closed-loop log (held inputs told
    from the currents): nothing unidentifiable, nothing saturated, step 1 within 10 %."""
    from hexadyn.control.closed_loop import track
    from hexadyn.control.joint_control import joint_pid
    from reference.synthetic_runs import start_model, true_model, true_value

    model, truth = start_model(), true_model()
    ex = hd.excitation_trajectory(
        model, 2.0, period=1.0, harmonics=2, samples_per_period=30, max_iterations=8,
        voltage_limit=6.0,
    )  # fmt: skip
    run = track(model, ex.reference(), joint_pid(model, rate=1000.0), plant=truth,
                duration=2.0, rate=1000.0)  # fmt: skip
    assert run.status == "completed"
    x = run.x
    pose = hd.Pose.from_quaternion(x[:, :3], x[:, 3:7], scalar_first=True)
    L = truth.platform.inverse_kinematics(pose).lengths
    log = hd.Measurement(run.t, L, voltages=run.u, currents=x[:, 13:])
    assert log.hold == "zoh"
    names = ["m_p", "I_xx", "I_yy", "I_zz", "I_b", "R_L", "Ra", "Kt"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no flag: inside the strokes, not saturated
        res = hd.identify(model, log, names, method="inverse-dynamics")
    assert res.unidentifiable == [] and res.flags == []
    for n in names:  # measured: m_p 3e-3, I_b 9e-2, R_L 7e-2, Ra 3e-5, Kt 2e-3
        assert res.estimates[n] == pytest.approx(true_value(truth, n), rel=0.1)
