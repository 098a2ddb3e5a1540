"""The compiled sampled closed loop (hexadyn.control.closed_loop) against its numpy twin
(control.tracking.simulate_closed_loop with a ZeroOrderHold, same RK4 sub-steps), and the
backend choice of control.stewart.track (issue 7 benchmark, issue 10 "closed-loop runs at a
fixed control rate in compiled code")."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.control import stewart as cs
from hexadyn.errors import ParameterError

ROOT = Path(__file__).resolve().parents[1]
TOL = 1e-9  # m / rad
RATE, T = 1000.0, 0.5


@pytest.fixture(scope="module")
def circle(model):
    return cs.default_circle(model)


def _pair(model, traj, controller, **kw):
    """(compiled, numpy) runs of the same sampled loop."""
    pytest.importorskip("numba")
    fast = cs.track(model, traj, controller, duration=T, rate=RATE, backend="numba", **kw)
    slow = cs.track(model, traj, controller, duration=T, rate=RATE, backend="numpy", **kw)
    assert fast.info["backend"] == "numba" and slow.info["backend"] == "numpy"
    return fast, slow


def _assert_same(fast, slow):
    assert fast.t.shape == slow.t.shape
    np.testing.assert_array_equal(fast.t, slow.t)
    # pose: position (m) and quaternion / angles (rad); twist and currents looser in units
    assert np.max(np.abs(fast.x[:, :7] - slow.x[:, :7])) <= TOL
    assert np.max(np.abs(fast.q - slow.q)) <= TOL
    assert np.max(np.abs(fast.x[:, 7:13] - slow.x[:, 7:13])) <= 1e-7
    assert np.max(np.abs(fast.x[:, 13:] - slow.x[:, 13:])) <= 1e-6
    assert np.max(np.abs(fast.u - slow.u)) <= 1e-6
    assert np.max(np.abs(fast.u_raw - slow.u_raw)) <= 1e-6
    np.testing.assert_array_equal(fast.saturated, slow.saturated)
    assert fast.saturation_fraction == slow.saturation_fraction
    assert fast.status == slow.status and fast.message == slow.message


def test_ctc_unsaturated_equals_numpy(model, circle):
    fast, slow = _pair(model, circle, "ctc", v_limit=None)
    _assert_same(fast, slow)
    assert not fast.saturated.any()
    # and it tracks: the circle error after the transient is small (issue 7's check)
    assert np.max(np.abs(fast.error[fast.t > 0.3, :3])) < 1e-3


def test_ctc_saturated_equals_numpy(model, circle):
    fast, slow = _pair(model, circle, "ctc", v_limit=6.0)
    _assert_same(fast, slow)
    assert fast.saturated.any() and not fast.saturated.all()
    assert np.max(np.abs(fast.u)) <= 6.0
    assert np.max(np.abs(fast.u_raw)) > 6.0
    assert fast.report()["saturation_fraction"] == slow.report()["saturation_fraction"]
    assert "first at t" in fast.summary()


def test_ctc_current_gain_and_array_gains(model, circle):
    pytest.importorskip("numba")
    gains = hd.control.tracking.Gains(
        kp=np.array([300.0, 300, 300, 400, 400, 500]), kd=np.array([35.0, 35, 35, 40, 40, 45])
    )
    ctl = cs.ComputedTorque(model, circle, gains=gains, current_gain=2.0)
    kw = dict(duration=0.1, rate=RATE, v_limit=None)
    fast = cs.track(model, circle, ctl, backend="numba", **kw)
    slow = cs.track(model, circle, ctl, backend="numpy", **kw)
    _assert_same(fast, slow)


def test_joint_pd_equals_numpy(model, circle):
    fast, slow = _pair(model, circle, "pd")
    _assert_same(fast, slow)


def test_lqr_equals_numpy(model, circle):
    fast, slow = _pair(model, circle, "lqr")
    _assert_same(fast, slow)


def test_plant_differs_from_model(model, circle):
    """Controller's model and plant with different parameters (robustness runs)."""
    pytest.importorskip("numba")
    plant = model.with_params(m_p=1.1 * model.params.m_p)
    kw = dict(duration=0.1, rate=RATE, plant=plant)
    fast = cs.track(model, circle, "ctc", backend="numba", **kw)
    slow = cs.track(model, circle, "ctc", backend="numpy", **kw)
    _assert_same(fast, slow)


def test_compiled_twin_as_plant(model, circle):
    """A FastModel plant (hexadyn.dynamics.compiled.compile_model) runs compiled too, same result."""
    pytest.importorskip("numba")
    from hexadyn.dynamics.compiled import compile_model

    kw = dict(duration=0.05, rate=RATE)
    fast = cs.track(model, circle, "ctc", plant=compile_model(model), **kw)
    assert fast.info["backend"] == "numba"
    _assert_same(fast, cs.track(model, circle, "ctc", backend="numpy", **kw))
    from hexadyn.dynamics import PaperLegs
    from hexadyn.dynamics.compiled import BackendError

    class MyLegs(PaperLegs):  # a leg model without kernels
        pass

    lg = model.legs
    other = model.with_legs(MyLegs(lg.m_u, lg.I_b, lg.m_g, lg.c_g))
    r = cs.track(model, circle, "ctc", plant=other, **kw)
    assert r.info["backend"] == "numpy"
    with pytest.raises(BackendError, match="plant"):
        cs.track(model, circle, "ctc", plant=other, backend="numba", **kw)


def test_stroke_stop_same_as_numpy(model, circle):
    """A leg leaving the (narrowed) stroke ends both runs at the same sample."""
    pytest.importorskip("numba")
    L0 = model.platform.inverse_kinematics(model.platform.home).lengths[0]
    narrow = hd.BondGraphModel(model.platform.replace(stroke=(L0 - 0.004, L0 + 0.004)))
    kw = dict(duration=T, rate=RATE, check=False)
    fast = cs.track(narrow, circle, "ctc", backend="numba", **kw)
    slow = cs.track(narrow, circle, "ctc", backend="numpy", **kw)
    assert fast.status == "stopped"
    assert "stroke limit" in fast.message
    _assert_same(fast, slow)


def test_auto_choice(model, circle):
    pytest.importorskip("numba")
    kw = dict(duration=0.02, rate=RATE)
    assert cs.track(model, circle, "ctc", **kw).info["backend"] == "numba"
    # noise, continuous runs and plain callables take the numpy path
    assert cs.track(model, circle, "ctc", noise=1e-6, **kw).info["backend"] == "numpy"
    assert cs.track(model, circle, "ctc", duration=0.02).info["backend"] == "numpy"
    ctl = cs.ComputedTorque(model, circle)
    r = cs.track(model, circle, lambda t, x: ctl(t, x), **kw)
    assert r.info["backend"] == "numpy"
    from hexadyn.dynamics.compiled import BackendError

    with pytest.raises(BackendError, match="noise"):
        cs.track(model, circle, "ctc", noise=1e-6, backend="numba", **kw)
    with pytest.raises(BackendError, match="rate"):
        cs.track(model, circle, "ctc", duration=0.02, backend="numba")
    with pytest.raises(BackendError, match="controller"):
        cs.track(model, circle, lambda t, x: ctl(t, x), backend="numba", **kw)


def test_bad_backend(model, circle):
    with pytest.raises(ParameterError, match="backend"):
        cs.track(model, circle, "ctc", duration=0.01, rate=RATE, backend="jax")


def test_auto_falls_back_when_numba_reported_missing(model, circle, monkeypatch):
    from hexadyn.control import closed_loop as closed_loop

    monkeypatch.setattr(closed_loop, "numba_available", lambda: False)
    r = cs.track(model, circle, "ctc", duration=0.02, rate=RATE)
    assert r.info["backend"] == "numpy"


_NO_NUMBA = r"""
import sys
sys.modules["numba"] = None  # import numba raises ImportError
import hexadyn as hd
from hexadyn.control import stewart as cs
from hexadyn.dynamics.compiled import BackendError
m = hd.BondGraphModel(hd.preset("yildiz2012"))
traj = cs.default_circle(m)
r = cs.track(m, traj, "ctc", duration=0.01, rate=1000.0)
assert r.info["backend"] == "numpy", r.info
try:
    cs.track(m, traj, "ctc", duration=0.01, rate=1000.0, backend="numba")
except BackendError as exc:
    assert "numba" in str(exc), exc
else:
    raise AssertionError("backend='numba' ran without numba")
print("ok")
"""


def test_numpy_path_without_numba():
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    out = subprocess.run(
        [sys.executable, "-c", _NO_NUMBA],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    assert "ok" in out.stdout


def test_reference_sampling_matches_trajectory(model, circle):
    """The loop's reference (one evaluate, written-out xyz rotation) = the trajectory's
    pose / twist / accel."""
    from hexadyn.control.closed_loop import _matrix_xyz, _reference
    from hexadyn.rotations import matrix_from_angles

    rng = np.random.default_rng(3)
    a = rng.uniform(-3, 3, (200, 3))
    assert np.max(np.abs(_matrix_xyz(a) - matrix_from_angles(a))) < 1e-14
    step = hd.control.trajectories.Step(
        np.r_[model.platform.home.position, 0, 0, 0],
        np.r_[model.platform.home.position, 0.01, -0.02, 0.03],
        0.0,
        0.2,
    )
    T = np.arange(51) * 0.01
    for traj in (circle, step):
        TR, RR, VR, AR = _reference(traj, T)
        ref = traj.pose(T)
        assert np.max(np.abs(TR - ref.position)) < 1e-15
        assert np.max(np.abs(RR - ref.rotation)) < 1e-14
        assert np.max(np.abs(VR - traj.twist(T))) < 1e-14
        assert np.max(np.abs(AR - traj.accel(T))) < 1e-13


@pytest.mark.parametrize("bad", ["nan_current", "zero_quaternion"])
def test_bad_state_is_a_hexadyn_error(model, circle, bad):
    pytest.importorskip("numba")
    from hexadyn.errors import HexadynError, SimulationError

    x0 = model.state(model.platform.home)
    if bad == "nan_current":
        x0[13] = np.nan
    else:
        x0[3:7] = 0.0
    with pytest.raises(SimulationError, match="t = 0 s") as exc:
        cs.track(model, circle, "ctc", duration=0.01, rate=RATE, x0=x0, backend="numba")
    assert ("x[13]" in str(exc.value)) if bad == "nan_current" else "quaternion" in str(exc.value)
    with pytest.raises(HexadynError):  # the numpy twin refuses it too
        cs.track(model, circle, "ctc", duration=0.01, rate=RATE, x0=x0, backend="numpy")
