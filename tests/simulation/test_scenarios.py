"""The papers' four scenarios as named inputs ([Y12] §3.1, Fig. 13; scenario 3 mirrors 2)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.errors import SimulationError
from hexadyn.simulation.scenarios import (
    EXTENDED_LEGS,
    MIRROR_Y,
    PAPER,
    V_EXTEND,
    V_HOLD,
    calibrate_leg_gravity,
    initial_state,
    minimum_length_pose,
    mirror_y,
    scenario,
)


@pytest.mark.parametrize(
    ("n", "legs"), [(1, (1, 2, 3, 4, 5, 6)), (2, (1, 6)), (3, (2, 3)), (4, (4, 5))]
)
def test_scenario_voltages(n, legs):
    """Fig. 13: the named legs at 3.662 V, the rest at 3.357 V."""
    sc = scenario(n)
    assert sc.extended == legs == EXTENDED_LEGS[n]
    for k in range(1, 7):
        assert sc.voltages[k - 1] == (V_EXTEND if k in legs else V_HOLD)
    assert V_EXTEND == 3.662 and V_HOLD == 3.357
    np.testing.assert_array_equal(sc.inputs(1.0, None), sc.voltages)
    assert sc.inputs.kind == "voltage"
    assert f"Fig. {13 + n}" in sc.describe()


def test_pairs_share_a_platform_joint():
    plat = hd.preset("yildiz2012")
    for n in (2, 3, 4):
        i, j = (k - 1 for k in EXTENDED_LEGS[n])
        np.testing.assert_allclose(plat.platform_points[i], plat.platform_points[j])


@pytest.mark.parametrize("bad", [0, 5, -1, 2.5, "2"])
def test_unknown_scenario(bad):
    with pytest.raises(SimulationError, match="scenario must be 1, 2, 3 or 4"):
        scenario(bad)


def test_mirror_map_is_the_geometry_mirror():
    """MIRROR_Y is the y → −y reflection of the yildiz2012 joints, and S2 ↔ S3 under it."""
    plat = hd.preset("yildiz2012")
    flip = np.array([1.0, -1.0, 1.0])
    perm = [k - 1 for k in MIRROR_Y]
    np.testing.assert_allclose(plat.base_points[perm], plat.base_points * flip, atol=1e-15)
    np.testing.assert_allclose(plat.platform_points[perm], plat.platform_points * flip, atol=1e-15)
    np.testing.assert_array_equal(scenario(2).voltages[perm], scenario(3).voltages)
    np.testing.assert_array_equal(scenario(4).voltages[perm], scenario(4).voltages)
    pose = np.array([[0.1, 0.2, 0.4, 0.01, 0.02, 0.03]])
    legs = np.arange(6.0)[None, :]
    p, l_ = mirror_y(pose, legs)
    np.testing.assert_array_equal(p, [[0.1, -0.2, 0.4, -0.01, 0.02, -0.03]])
    np.testing.assert_array_equal(l_, [[1, 0, 5, 4, 3, 2]])


def test_initial_state_is_home_at_rest_with_holding_currents():
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    x0 = initial_state(model)
    np.testing.assert_array_equal(x0[:3], [0.0, 0.0, 0.4])
    np.testing.assert_array_equal(x0[3:7], [1.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(x0[7:13], 0.0)
    hold = model.holding_voltages(model.platform.home)
    np.testing.assert_allclose(x0[13:], hold / model.params.Ra, rtol=1e-14)
    # an equilibrium under the holding voltages; 3.357 V is the paper's value of them
    assert np.max(np.abs(model.rhs(0.0, x0, hold))) < 1e-12
    np.testing.assert_allclose(hold, V_HOLD, atol=5e-4)


def test_paper_values_recorded():
    assert PAPER[2] == {"dz": 0.027, "A_x": 0.3, "A_y": 0.2}
    assert PAPER[3] == {"dz": 0.030, "A_x": -0.4, "A_y": 0.2}
    assert PAPER[4]["dz"] == 0.038 and PAPER[4]["A_y"] == -0.4


def test_minimum_length_start_and_gravity_calibration():
    """The minimum-length start: all legs at 350 mm (z = 0.349253 m), m_g = 0.1651 holds 3.357 V."""
    model = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    pose = minimum_length_pose(model.platform)
    np.testing.assert_allclose(model.platform.inverse_kinematics(pose).lengths, 0.35, atol=1e-12)
    assert pose.position[2] == pytest.approx(0.349253, abs=1e-6)
    cal = calibrate_leg_gravity(model, pose)
    assert cal.params.m_g == pytest.approx(0.1651, abs=1e-4)
    np.testing.assert_allclose(cal.holding_voltages(pose), V_HOLD, rtol=1e-12)
    x0 = initial_state(cal, "minimum")
    assert np.max(np.abs(cal.rhs(0.0, x0, np.full(6, V_HOLD)))) < 1e-9
    with pytest.raises(SimulationError, match="start must be one of home, minimum"):
        initial_state(cal, "top")
    # the home calibration of the preset itself is reproduced
    home = calibrate_leg_gravity(model, model.platform.home)
    assert home.params.m_g == pytest.approx(model.params.m_g, abs=5e-4)
