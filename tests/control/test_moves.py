"""Minimum-time point-to-point moves (hexadyn.control.moves): the path against an independent
rotation library and finite differences, the limits on the samples, a 10 % shorter move
breaking the binding limit, and the move tracked in closed loop within the limits."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import hexadyn as hd
from hexadyn.control.closed_loop import track
from hexadyn.control.moves import PointToPoint, point_to_point, time_scaling
from hexadyn.errors import ParameterError, StateError, WorkspaceError

#: simulated peaks may exceed the sampled-plan peaks by this fraction (1 kHz sampling, the
#: controller's feedback, di/dt by differences)
MARGIN = 0.02
FAST = {"samples": 101, "rtol": 1e-4}


@pytest.fixture(scope="module")
def poses(model):
    h = model.platform.home
    end = hd.Pose.from_angles(h.position + [0.02, -0.01, 0.015], [0.03, -0.02, 0.05])
    return h, end


@pytest.fixture(scope="module")
def voltage_move(model, poses):
    return point_to_point(model, *poses, voltage_limit=8.0, speed_limit=0.5, **FAST)


@pytest.mark.parametrize("profile", ["quintic", "septic"])
def test_time_scaling_derivatives_and_ends(profile):
    tau = np.linspace(0.01, 0.99, 50)
    h = 1e-6
    s = time_scaling(tau, profile)
    sp, sm = time_scaling(tau + h, profile), time_scaling(tau - h, profile)
    np.testing.assert_allclose((sp[:, 0] - sm[:, 0]) / (2 * h), s[:, 1], atol=1e-7)
    np.testing.assert_allclose((sp[:, 1] - sm[:, 1]) / (2 * h), s[:, 2], atol=1e-6)
    ends = time_scaling([0.0, 1.0], profile)
    np.testing.assert_allclose(ends, [[0, 0, 0], [1, 0, 0]], atol=1e-12)
    if profile == "septic":  # zero jerk at the ends: s'' has a double root there
        jerk = time_scaling([1e-5], profile)[0, 2] / 1e-5  # the quintic's is 60
        assert abs(jerk) < 1e-2


def test_path_is_line_and_geodesic(poses):
    start, end = poses
    mv = PointToPoint(start, end, 0.7)
    s = np.linspace(0, 1, 11)
    p = mv.path(s)
    np.testing.assert_allclose(
        p.position, start.position + s[:, None] * (end.position - start.position), atol=1e-15
    )
    # geodesic, by scipy's slerp (an independent formula)
    from scipy.spatial.transform import Slerp

    slerp = Slerp([0, 1], Rotation.from_matrix(np.stack([start.rotation, end.rotation])))
    np.testing.assert_allclose(p.rotation, slerp(s).as_matrix(), atol=1e-12)
    # rest to rest, at the end poses
    np.testing.assert_allclose(mv.pose(0.0).position, start.position, atol=1e-15)
    np.testing.assert_allclose(mv.pose(0.7).rotation, end.rotation, atol=1e-12)
    np.testing.assert_allclose(mv.twist(np.array([0.0, 0.7, 1.0])), 0.0, atol=1e-15)


def test_coordinates_derivatives_and_twist(poses):
    mv = PointToPoint(*poses, 0.7)
    t = np.linspace(0.02, 0.68, 15)
    h = 1e-6
    q, qd, qdd = mv.evaluate(t)
    np.testing.assert_allclose(
        (mv.coordinates(t + h) - mv.coordinates(t - h)) / (2 * h), qd, atol=1e-8
    )
    qdp, qdm = mv.evaluate(t + h)[1], mv.evaluate(t - h)[1]
    np.testing.assert_allclose((qdp - qdm) / (2 * h), qdd, atol=1e-6)
    # the base-class twist (from the angle rates) is the geodesic's constant direction × ṡ
    sd = mv.scaling(t)[:, 1:2]
    np.testing.assert_allclose(mv.twist(t), sd * mv.direction, atol=1e-12)
    # ω by differences of the rotation matrices: Ṙ Rᵀ = [ω]×
    Rp, Rm, R = mv.pose(t + h).rotation, mv.pose(t - h).rotation, mv.pose(t).rotation
    W = (Rp - Rm) / (2 * h) @ np.swapaxes(R, 1, 2)
    np.testing.assert_allclose(
        np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], 1), mv.twist(t)[:, :3], atol=1e-8
    )


def test_speed_limit_binds_exactly(model, poses):
    mv = point_to_point(model, *poses, speed_limit=0.05, **FAST)
    assert mv.binding == "leg speed"
    assert mv.peak_voltage is None
    # leg rates by differences of the leg lengths (independent of the Jacobian)
    t = np.linspace(0, mv.duration, 2001)
    L = model.platform.actuator_coordinates(mv.pose(t))
    peak = np.max(np.abs(np.gradient(L, t, axis=0, edge_order=2)))
    assert peak == pytest.approx(0.05, rel=1e-3)
    short = mv.with_duration(0.9 * mv.duration)
    assert np.max(np.abs(short.leg_rates(t * 0.9, model))) > 0.05 * 1.1


def test_voltage_limit_binds(model, voltage_move):
    mv = voltage_move
    assert mv.binding == "voltage"
    assert mv.peak_voltage == pytest.approx(8.0, rel=2e-4)
    # the design check, on a finer grid than the search's
    req = hd.actuator_requirements(model, mv, times=np.linspace(0, mv.duration, 1001))
    assert req.peak("voltage").max() == pytest.approx(8.0, rel=MARGIN)
    T = 0.9 * mv.duration
    req = hd.actuator_requirements(model, mv.with_duration(T), times=np.linspace(0, T, 1001))
    assert req.peak("voltage").max() > 8.0 * (1 + MARGIN)


def test_tracked_move_stays_within_limits(model, voltage_move):
    mv = voltage_move
    res = track(model, mv, "ctc", duration=mv.duration + 0.1, rate=1000.0, v_limit=None)
    req = hd.actuator_requirements(model, res)
    assert req.peak("voltage").max() <= 8.0 * (1 + MARGIN)
    assert req.peak("speed").max() <= mv.peak_speed * (1 + MARGIN)
    errs = res.report()["errors"]
    assert max(e["max"] for e in errs.values()) < 2e-4  # m and rad
    # 10 % shorter: the tracked run breaks the binding limit
    short = mv.with_duration(0.9 * mv.duration)
    res = track(model, short, "ctc", duration=short.duration + 0.1, rate=1000.0, v_limit=None)
    assert np.max(np.abs(res.u)) > 8.0 * (1 + MARGIN)


def test_current_and_force_limits(model, poses):
    """A current limit binds like the voltage limit, and the force limit Kt·i_max gives the
    same duration (F = Kt i); the tracked currents stay within the margin."""
    i_max = 0.6  # A; the holding current at home is 0.336 A
    mv = point_to_point(model, *poses, current_limit=i_max, **FAST)
    assert mv.binding == "current" and mv.peaks["current"] == pytest.approx(i_max, rel=2e-4)
    mf = point_to_point(model, *poses, force_limit=model.params.Kt * i_max, **FAST)
    assert mf.binding == "force" and mf.duration == pytest.approx(mv.duration, rel=2e-4)
    res = track(model, mv, "ctc", duration=mv.duration + 0.1, rate=1000.0, v_limit=None)
    req = hd.actuator_requirements(model, res)
    assert req.peak("current").max() <= i_max * (1 + MARGIN)
    short = mv.with_duration(0.9 * mv.duration)
    res = track(model, short, "ctc", duration=short.duration + 0.1, rate=1000.0, v_limit=None)
    assert hd.actuator_requirements(model, res).peak("current").max() > i_max * (1 + MARGIN)


def test_power_limit_binds(model, poses):
    mv = point_to_point(model, *poses, power_limit=4.0, **FAST)
    assert mv.binding == "power"
    T = mv.duration
    req = hd.actuator_requirements(model, mv, times=np.linspace(0, T, 1001))
    assert req.peak("power").max() == pytest.approx(4.0, rel=MARGIN)
    req = hd.actuator_requirements(
        model, mv.with_duration(0.9 * T), times=np.linspace(0, 0.9 * T, 1001)
    )
    assert req.peak("power").max() > 4.0 * (1 + MARGIN)


def test_path_outside_stroke_refused(model):
    h = model.platform.home
    with pytest.raises(WorkspaceError, match="straight path leaves the workspace") as e:
        point_to_point(model, h, hd.Pose.identity(h.position + [0, 0, 0.1]), speed_limit=0.1)
    # the first fraction where a leg reaches the stroke maximum 0.45 m
    s = float(str(e.value).split("s = ")[1].split(":")[0])
    L = model.platform.actuator_coordinates(hd.Pose.identity(h.position + [0, 0, 0.1 * s]))
    assert L.max() == pytest.approx(0.45, abs=1e-6)  # s is printed to 6 digits


def test_bad_inputs(model, poses):
    h, end = poses
    with pytest.raises(ParameterError, match="needs a leg-speed, voltage, current or force limit"):
        point_to_point(model, h, end)
    with pytest.raises(ParameterError, match="speed_limit must be finite and > 0"):
        point_to_point(model, h, end, speed_limit=-1.0)
    with pytest.raises(ParameterError, match="zero length"):
        point_to_point(model, h, h, speed_limit=0.1)
    with pytest.raises(ParameterError, match="reaches the voltage limit 3 V") as e:
        point_to_point(model, h, end, voltage_limit=3.0)
    # the first sample that breaks it: leg 1 at home (s = 0), 3.35704 V
    assert "of leg 1 at path fraction s = 0 " in str(e.value)
    v = float(str(e.value).split()[2])
    assert v == pytest.approx(model.holding_voltages(h)[0], rel=1e-5)
    with pytest.raises(ParameterError, match="holding force .* reaches the force limit 1 N"):
        point_to_point(model, h, end, force_limit=1.0)
    with pytest.raises(ParameterError, match="profile"):
        point_to_point(model, h, end, speed_limit=0.1, profile="cubic")
    with pytest.raises(StateError, match="single hexadyn.Pose"):
        PointToPoint(h, "end", 1.0)
    with pytest.raises(ParameterError, match="> 0 s"):
        PointToPoint(h, end, 0.0)


def test_rig_limits_are_the_default(model, poses):
    plat = model.platform
    params = dict(plat.params)
    params["actuator"] = {"speed_max": np.full(6, 0.05)}
    rig = hd.BondGraphModel(plat.replace(params=params))
    mv = point_to_point(rig, *poses, **FAST)
    assert mv.binding == "leg speed" and mv.peak_speed == pytest.approx(0.05)


def test_rig_file_limits_per_leg():
    """The flight-simulator rig's [actuator] limits (docs/rig.md), checked independently by
    hd.actuator_requirements (which reads the same table): the move passes, 10 % shorter
    fails."""
    from pathlib import Path

    rig = Path(__file__).resolve().parents[1] / "data" / "rigs" / "flight_simulator_6-6.toml"
    model = hd.BondGraphModel(hd.Platform.from_toml(rig))
    h = model.platform.home
    end = hd.Pose.from_angles(h.position + [0.15, 0.0, 0.1], h.angles() + [0.0, 0.05, 0.0])
    mv = point_to_point(model, h, end, **FAST)
    T = mv.duration
    req = hd.actuator_requirements(model, mv, times=np.linspace(0, T, 1001))
    ratio = {
        n: np.max(req.peak(n) / req.limits[n]) for n in req.signals if req.limits.get(n) is not None
    }
    assert max(ratio.values()) == pytest.approx(1.0, abs=MARGIN)
    short = mv.with_duration(0.9 * T)
    req = hd.actuator_requirements(model, short, times=np.linspace(0, 0.9 * T, 1001))
    assert not np.all(req.passed)
