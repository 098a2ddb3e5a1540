"""hd.actuator_requirements: signals from a trajectory against the model's inverse dynamics
and motor equation; a simulation's own signals; peaks, RMS and pass/fail."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.control.trajectories import circle
from hexadyn.design.requirements import actuator_requirements
from hexadyn.errors import ParameterError, WorkspaceError


@pytest.fixture(scope="module")
def stewart():
    return hd.BondGraphModel(hd.preset("yildiz2012"))


def test_trajectory_signals(stewart):
    home = stewart.platform.home
    tr = circle(np.r_[home.position, 0, 0, 0], 0.02, 0.5)
    t = np.linspace(0, 2, 401)
    res = actuator_requirements(stewart, tr, times=t, force_limit=4.966, voltage_limit=10)
    p = stewart.params
    k = 123
    full = stewart.inverse_dynamics_full(tr.pose(t[k]), tr.twist(t[k]), tr.accel(t[k]))
    np.testing.assert_allclose(res.signals["force"][k], full.forces, rtol=1e-12)
    np.testing.assert_allclose(res.signals["current"][k], full.forces / p.Kt, rtol=1e-12)
    # L̇ by differences of the leg lengths along the trajectory
    L = np.array([stewart.platform.actuator_coordinates(tr.pose(s)) for s in t[k - 1 : k + 2]])
    np.testing.assert_allclose(
        res.signals["speed"][k], (L[2] - L[0]) / (t[k + 1] - t[k - 1]), rtol=1e-4
    )
    i = res.signals["current"]
    di = (i[k + 1] - i[k - 1]) / (t[k + 1] - t[k - 1])
    V = p.Ra * i[k] + p.Kt * res.signals["speed"][k] + p.La * di
    np.testing.assert_allclose(res.signals["voltage"][k], V, rtol=1e-12)
    np.testing.assert_allclose(res.signals["power"], res.signals["voltage"] * i)
    # RMS of a sampled signal ≈ its mean-square root
    np.testing.assert_allclose(
        res.rms("force"), np.sqrt(np.mean(res.signals["force"] ** 2, axis=0)), rtol=1e-2
    )
    # the limit 4.966 N sits between the legs' peaks: some pass, some fail
    peaks = res.peak("force")
    np.testing.assert_array_equal(res.passed, peaks <= 4.966)
    assert res.passed.any() and not res.passed.all()
    df = res.to_pandas()
    assert list(df["passed"]) == list(res.passed)
    assert np.isnan(df["limit_speed_m_per_s"]).all()
    assert "FAIL" in res.summary()
    # with no limit at all nothing is checked, and the table says so instead of "pass"
    bare = type(res)(res.t, res.signals, dict.fromkeys(res.signals), res.source)
    text = bare.summary()
    assert "pass" not in text and "FAIL" not in text and "nothing is checked" in text


def test_simulation_result(stewart, tmp_path):
    home = stewart.platform.home
    V = stewart.holding_voltages(home) + 0.2
    run = hd.simulate(stewart, stewart.state(home), V, 0.2, n_points=101)
    res = actuator_requirements(stewart, run)
    np.testing.assert_array_equal(res.signals["force"], run.leg_forces)
    np.testing.assert_array_equal(res.signals["voltage"], run.voltages)
    np.testing.assert_allclose(res.peak("current"), np.max(np.abs(run.currents), axis=0))
    res.plot().savefig(tmp_path / "req.png")


def test_orthogonal_trajectory():
    model = hd.OrthogonalModel(hd.preset("liu2012"))
    tr = circle(np.zeros(6), 0.01, 1.0)
    res = actuator_requirements(model, tr, times=np.linspace(0, 1, 51), force_limit=50)
    assert set(res.signals) == {"force", "speed", "power"}
    np.testing.assert_allclose(
        res.signals["force"][7],
        model.inverse_dynamics(tr.pose(0.14), tr.twist(0.14), tr.accel(0.14)),
    )
    assert res.passed.all()


def test_trajectory_outside_the_workspace(stewart):
    home = stewart.platform.home
    far = circle(np.r_[home.position, 0, 0, 0], 0.3, 0.5)
    with pytest.raises(WorkspaceError, match="outside the workspace at t = "):
        actuator_requirements(stewart, far)


def test_bad_motion(stewart):
    with pytest.raises(ParameterError, match="motion must be"):
        actuator_requirements(stewart, np.zeros(3))
    with pytest.raises(ParameterError, match="voltage limit of leg 1 = 0.0 V"):
        actuator_requirements(stewart, circle(np.zeros(6), 0.01, 1.0), voltage_limit=0.0)


def test_orthogonal_tracking_run():
    """A 3-2-1 tracking run: forces are its inputs, speeds the differences of the drive
    coordinates (checked against the drive rates K v of the run's reference, which it tracks
    closely)."""
    from hexadyn.control.liu321 import run_tracking, scaled_ellipse

    plat = hd.preset("liu2012")
    run = run_tracking(plat, duration=3.0, dt_out=0.005)
    model = hd.OrthogonalModel(plat)
    res = actuator_requirements(model, run, force_limit=1e3)
    np.testing.assert_array_equal(res.signals["force"], run.u)
    k = run.t >= 2.0  # after the start-up transient
    rates = []
    ref = scaled_ellipse()
    for s in run.t[k]:
        pose = ref.pose(s)
        rates.append(model.jacobian(pose) @ ref.twist(s))
    np.testing.assert_allclose(res.signals["speed"][k], np.array(rates), atol=1e-5)  # m/s
    assert res.passed.all()
    with pytest.raises(ParameterError, match="OrthogonalModel"):
        actuator_requirements(hd.BondGraphModel(hd.preset("yildiz2012")), run)
