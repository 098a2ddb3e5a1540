"""Runs as the animations read them: a SimulationResult, its CSV, tracking results of both
mechanisms and their CSVs give the same poses; bad inputs are refused with one line."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.control.metrics import TrackingResult
from hexadyn.errors import ConfigError
from hexadyn.plotting.motion import Motion, motion_from


@pytest.fixture(scope="module")
def short_run():
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    return hd.simulate(
        model, model.state(model.platform.home), hd.scenario(1).voltages, 0.2, n_points=21
    )


def test_simulation_result_and_its_csv_agree(short_run, tmp_path):
    m = motion_from(short_run)
    assert m.platform is short_run.model.platform
    np.testing.assert_array_equal(m.pose, short_run.pose)
    np.testing.assert_array_equal(m.leg_forces, short_run.leg_forces)
    path = short_run.to_csv(tmp_path / "simulation.csv")
    c = motion_from(path, hd.preset("yildiz2012"))
    np.testing.assert_allclose(c.pose, short_run.pose, rtol=0, atol=0)  # repr() round trip
    np.testing.assert_allclose(c.leg_forces, short_run.leg_forces, rtol=0, atol=0)
    assert [p.title for p in c.panels] == [p.title for p in m.panels]
    dz = c.panels[0].curves["dz"]
    np.testing.assert_allclose(dz, 1e3 * (short_run.pose[:, 2] - 0.4), atol=1e-12)


def _tracking(labels, n=11, unit="N"):
    t = np.linspace(0, 1, n)
    q = np.c_[[0.01 * np.sin(t + k) for k in range(len(labels))]].T
    return TrackingResult(
        t=t,
        q=q,
        q_des=q + 1e-3,
        u=np.c_[[t * k for k in range(6)]].T,
        labels=labels,
        units=("m",) * len(labels),
        input_labels=tuple(f"F{i}" for i in range(1, 7)),
        input_unit=unit,
    )


@pytest.mark.parametrize(
    "labels",
    [("x", "y", "z", "gamma", "beta", "alpha"), ("X", "Y", "Z", "gamma", "beta", "alpha")],
)
def test_six_dof_tracking_and_csv(labels, tmp_path):
    plat = hd.preset("liu2012")
    res = _tracking(labels)
    m = motion_from(res, plat)
    np.testing.assert_array_equal(m.pose, res.q)
    np.testing.assert_array_equal(m.leg_forces, res.u)  # drive forces, N
    res.to_csv(tmp_path / "tracking.csv")
    c = motion_from(tmp_path / "tracking.csv", plat)
    np.testing.assert_allclose(c.pose, res.q, rtol=0, atol=0)
    np.testing.assert_allclose(c.leg_forces, res.u, rtol=0, atol=0)


def test_planar_tracking_embeds_in_the_plane():
    res = _tracking(("Y", "Z", "gamma"))
    res.u = res.u[:, :3]
    res.input_labels = ("F23", "F45", "F6")
    m = motion_from(res, hd.preset("liu2012"))
    np.testing.assert_array_equal(m.pose[:, [1, 2, 3]], res.q)
    assert np.all(m.pose[:, [0, 4, 5]] == 0.0) and m.leg_forces is None


def test_stewart_tracking_forces_are_kt_times_current():
    from hexadyn.control.closed_loop import default_circle, track

    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    res = track(model, default_circle(model), "ctc", duration=0.05)
    m = motion_from(res, model.platform)
    np.testing.assert_allclose(m.pose, res.q)
    kt = model.platform.params["model"]["Kt"]
    np.testing.assert_allclose(m.leg_forces, kt * res.x[:, 13:19])
    assert "ctc" in m.title


def test_frame_indices_even_in_time_with_both_ends():
    t = np.linspace(0.0, 2.0, 401)
    m = Motion(t, np.zeros((401, 6)), None)
    idx = m.frame_indices(60)
    assert idx[0] == 0 and idx[-1] == 400 and len(idx) == 60
    ideal = np.linspace(0.0, 2.0, 60)  # each frame is the sample nearest its ideal time
    assert np.max(np.abs(t[idx] - ideal)) <= 0.5 * (t[1] - t[0]) + 1e-12
    np.testing.assert_array_equal(m.frame_indices(1000), np.arange(401))


def test_bad_inputs(tmp_path, short_run):
    with pytest.raises(ConfigError, match="no platform"):
        motion_from(_tracking(("x", "y", "z", "gamma", "beta", "alpha")))
    bad = tmp_path / "other.csv"
    bad.write_text("t,a,b\n0,1,2\n")
    with pytest.raises(ConfigError, match="neither the pose columns"):
        motion_from(bad, hd.preset("yildiz2012"))
    with pytest.raises(ConfigError, match="no such file"):
        motion_from(tmp_path / "missing.csv", hd.preset("yildiz2012"))
    with pytest.raises(ConfigError, match="is a folder; give the run's CSV file"):
        motion_from(tmp_path, hd.preset("yildiz2012"))
    with pytest.raises(ConfigError, match="cannot animate a int"):
        motion_from(3)
    pose = short_run.pose.copy()
    pose[5, 2] = np.nan
    with pytest.raises(ConfigError, match=r"pose at sample 5 \(t = 0.05 s\) is not finite"):
        motion_from(Motion(short_run.t, pose, hd.preset("yildiz2012")))
    with pytest.raises(ConfigError, match="1 sample"):
        motion_from(Motion(short_run.t[:1], pose[:1], hd.preset("yildiz2012")))
