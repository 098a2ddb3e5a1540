"""The excitation design: inside the limits, a better-conditioned base regressor, forces equal
to the model's inverse dynamics."""

from __future__ import annotations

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
