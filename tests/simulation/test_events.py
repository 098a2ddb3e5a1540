"""Stop events (hexadyn.simulation.events): the compiled margins against the kinematics
layer, the singular values against LAPACK, and the stroke / singularity stops of every
integration path (compiled, scipy, fixed step), terminal or recorded once."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.kinematics import ik as kin
from hexadyn.kinematics.workspace import STROKE_ROUNDOFF
from hexadyn.linalg_kernels import singular_value_range
from hexadyn.simulation.events import (
    Events,
    lengths_and_condition,
    platform_events,
)
from hexadyn.simulation.model_problem import run_data
from hexadyn.simulation.scenarios import (
    calibrate_leg_gravity,
    initial_state,
    minimum_length_pose,
    scenario,
)

KW = dict(rtol=1e-10, atol=1e-12)


@pytest.fixture(scope="module")
def x0(model):
    return initial_state(model)


def _random_states(model, n, seed=0):
    rng = np.random.default_rng(seed)
    home = model.platform.home
    X = np.empty((n, 21))
    for k in range(n):
        pose = hd.Pose.from_angles(
            home.position + rng.uniform(-0.02, 0.02, 3), rng.uniform(-0.15, 0.15, 3)
        )
        X[k, :19] = model.state(pose)
        X[k, 19:] = 0.0
    return X


def test_singular_values_equal_lapack():
    rng = np.random.default_rng(3)
    for scale in (1.0, 1e-3, 1e3):
        for k in range(200):
            A = rng.normal(size=(6, 6)) * scale
            if k % 4 == 0:  # ill-conditioned: nearly dependent columns
                A[:, 5] = A[:, 4] + 1e-7 * scale * rng.normal(size=6)
            sv = np.linalg.svd(A, compute_uv=False)
            smax, smin = singular_value_range(A.copy())
            assert smax == pytest.approx(sv[0], rel=1e-13)
            assert smin == pytest.approx(sv[-1], rel=1e-8 if k % 4 == 0 else 1e-12)


def test_margins_equal_the_kinematics_layer(model):
    """The stroke margin and leg lengths equal the kinematics layer's; the singularity
    margin is exact near (and past) the limit, and far from it a positive lower bound
    within log10(6) of the exact one."""
    plat = model.platform
    data = run_data(model, "voltage", stroke=plat.stroke, cond_limit=1e6)
    Y = _random_states(model, 50)
    R = hd.rotations.matrix_from_quat_wxyz(Y[:, 3:7])
    st = kin.leg_state(plat.legs, plat.base_points, plat.platform_points, Y[:, :3], R)
    cond, _ = plat.singularity(hd.Pose(Y[:, :3], R))
    g = np.empty(2)
    L = np.empty(6)
    for k, y in enumerate(Y):
        assert platform_events(0.0, y, data, g) == 0
        c = st.coordinates[k]
        m = np.min(np.minimum(c - plat.stroke[:, 0], plat.stroke[:, 1] - c))
        assert g[0] == pytest.approx(m + STROKE_ROUNDOFF, abs=1e-15)
        exact = 6.0 - np.log10(cond[k])
        assert 0.0 < g[1] <= exact + 1e-13 and g[1] >= exact - np.log10(6.0) - 1e-13
        near = run_data(model, "voltage", stroke=plat.stroke, cond_limit=0.999 * cond[k])
        platform_events(0.0, y, near, g)
        assert g[1] == pytest.approx(np.log10(0.999), abs=1e-13)
        assert lengths_and_condition(y, near, L) == pytest.approx(cond[k], rel=1e-13)
        np.testing.assert_allclose(L, c, rtol=0, atol=1e-15)


def test_no_stroke_event_without_limits(model):
    data = run_data(model, "voltage", stroke=None, cond_limit=10.0)
    g = np.empty(2)
    y = np.r_[initial_state(model), 0.0, 0.0]
    platform_events(0.0, y, data, g)
    assert g[0] == 1.0 and g[1] < 1.0
    ev = Events(data, None, True, True, 10.0)
    assert list(ev.terminal) == [0, 1]


def test_crossings_and_bookkeeping(model):
    data = run_data(model, "voltage", stroke=model.platform.stroke, cond_limit=1e6)
    ev = Events(data, model.platform.stroke, False, True, 1e6)
    assert Events.crossed(np.array([1.0, 1.0]), np.array([-1.0, 0.5])) == [0]
    assert Events.crossed(np.array([-1.0, 0.0]), np.array([-2.0, -1e-9])) == [1]
    y = np.r_[model.state(model.platform.forward_kinematics(np.full(6, 0.45))), 0.0, 0.0]
    assert ev.add(0, 1.0, y) is None and ev.add(0, 2.0, y) is None  # recorded once
    assert len(ev.found) == 1 and ev.found[0].kind == "stroke_max"
    assert ev.found[0].legs == (1, 2, 3, 4, 5, 6) and not ev.found[0].terminal
    stop = ev.add(1, 3.0, y)
    assert stop is not None and stop.terminal and stop.kind == "singularity"


# ------------------------------------------------------------------ stops in runs
@pytest.mark.parametrize("method", ["compiled", "Radau"])
def test_stroke_maximum_stop(model, x0, method):
    res = hd.simulate(model, x0, [3.662] * 6, 3.0, method=method)
    assert res.status == 1
    ev = res.stop_event
    assert ev.kind == "stroke_max" and ev.legs == (1, 2, 3, 4, 5, 6)
    assert "stroke maximum 0.45 m" in res.message and f"{ev.time:.6f}" in res.message
    assert res.t[-1] == pytest.approx(ev.time, abs=1e-12)
    np.testing.assert_allclose(res.leg_lengths[-1], 0.45, atol=1e-9)


def test_stroke_minimum_stop(model, x0):
    res = hd.simulate(model, x0, [2.0] * 6, 2.0)
    assert res.status == 1 and res.stop_event.kind == "stroke_min"
    assert "stroke minimum 0.35 m" in res.message
    np.testing.assert_allclose(res.leg_lengths[-1], 0.35, atol=1e-9)


@pytest.mark.parametrize("method", ["compiled", "Radau"])
def test_stroke_stop_switched_off_records_the_crossing_once(model, x0, method):
    res = hd.simulate(model, x0, [3.662] * 6, 2.0, stop_at_stroke=False, method=method)
    assert res.status == 0 and res.t[-1] == 2.0
    assert res.leg_lengths[-1, 0] > 0.45
    cross = [e for e in res.events if e.kind == "stroke_max"]
    assert len(cross) == 1 and not cross[0].terminal and 1.79 < cross[0].time < 1.81


@pytest.mark.parametrize("method", ["compiled", "Radau", "LSODA"])
def test_singularity_stop(model, x0, method):
    c0 = model.platform.singularity(model.platform.home)[0]
    res = hd.simulate(model, x0, [3.662] * 6, 1.0, singular_condition=1.05 * c0, method=method)
    assert res.status == 1 and res.stop_event.kind == "singularity"
    assert "near-singular" in res.message
    cond_end = model.platform.singularity(model.pose_of(res.x[-1]))[0]
    assert cond_end == pytest.approx(1.05 * c0, rel=1e-8)
    assert res.stop_event.value == pytest.approx(1.05 * c0, rel=1e-8)


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_stroke_stop_time_and_leg_agree_between_paths(model, x0, n):
    """The compiled path and scipy's Radau stop at the same time (≤ 1e-9 s, both
    converged that far) on the same leg(s)."""
    u = scenario(n).inputs
    ref = hd.simulate(model, x0, u, 2.0, method="Radau", rtol=1e-11, atol=1e-13)
    comp = hd.simulate(model, x0, u, 2.0, rtol=1e-11, atol=1e-13)
    er, ec = ref.stop_event, comp.stop_event
    assert ref.status == comp.status == 1
    assert (ec.kind, ec.legs) == (er.kind, er.legs)  # symmetric legs: all of them named
    assert ec.leg in ec.legs and ec.legs == tuple(scenario(n).extended)
    assert abs(ec.time - er.time) <= 1e-9, f"scenario {n}: Δt_stop = {ec.time - er.time:.2e}"
    assert comp.leg_lengths[-1, ec.leg - 1] == pytest.approx(ec.limit, abs=1e-12)


def test_singularity_stop_mid_motion_matches_radau(model, x0):
    """A condition-number limit crossed during scenario 1's motion stops both paths at the
    same time; the singularity is recorded, not terminal, with stop_at_singularity=False."""
    u = scenario(1).inputs
    free = hd.simulate(model, x0, u, 1.5, stop_at_stroke=False, **KW)
    plat = model.platform
    cond, _ = plat.singularity(hd.Pose(free.position, free.rotation()))
    limit = float(cond[0] + 0.5 * (cond.max() - cond[0]))  # crossed mid-run
    kw = dict(KW, stop_at_stroke=False, singular_condition=limit)
    ref = hd.simulate(model, x0, u, 1.5, method="Radau", **kw)
    comp = hd.simulate(model, x0, u, 1.5, **kw)
    assert ref.stop_event.kind == comp.stop_event.kind == "singularity"
    assert abs(comp.stop_event.time - ref.stop_event.time) <= 1e-9
    assert comp.stop_event.value == pytest.approx(limit, rel=1e-9)
    on = hd.simulate(model, x0, u, 1.5, stop_at_singularity=False, **kw)
    assert on.status == 0 and [e.kind for e in on.events] == ["singularity"]
    assert on.events[0].time == pytest.approx(comp.stop_event.time, abs=1e-12)


def test_a_run_started_on_a_stroke_limit_does_not_report_round_off_as_leaving_it():
    """Every leg exactly at 350 mm (the inclusive minimum) at t = 0: the held legs first
    rise and leave the stroke only at 0.0534 s; the default path and scipy's Radau agree
    (without the round-off band the compiled path reported all six legs at t ≈ 1e-6 s)."""
    m = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    pose = minimum_length_pose(m.platform)
    m = calibrate_leg_gravity(m, pose)
    found = {}
    for method in ("compiled", "Radau"):
        r = hd.run_scenario(m, 2, 0.1, start="minimum", stop_at_stroke=False, method=method)
        first = r.events[0]
        found[method] = first.time
        assert first.kind == "stroke_min" and first.legs == (2, 5)
    assert found["compiled"] == pytest.approx(found["Radau"], abs=1e-8)
    assert 0.05 < found["compiled"] < 0.06
