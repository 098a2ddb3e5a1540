"""One batch of samples (hexadyn.studies.tasks): the metrics equal the library's own results
run directly, and a failing sample is recorded, not raised."""

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.control.closed_loop import default_circle, track
from hexadyn.studies.description import Study, Vary
from hexadyn.studies.tasks import run_batch, spec_of


def _batch(study, columns):
    n = len(next(iter(columns.values())))
    return run_batch(spec_of(study), np.arange(n), {k: np.asarray(v) for k, v in columns.items()})


def test_track_metrics_are_the_direct_runs(model):
    study = Study(
        rig="yildiz2012", task={"kind": "track", "duration": 0.4}, samples=2,
        vary=[Vary("m_p", low=1.0, high=2.0), Vary("payload", low=0.0, high=1.0)],
        metrics=("max_error", "peak_voltage", "saturation_fraction", "energy", "final_z"),
        limits={"max_error": 1e-3},
    )  # fmt: skip
    out = _batch(study, {"m_p": [1.387, 1.5], "payload": [0.0, 0.3]})
    assert list(out["status"]) == ["ok", "ok"]
    for i, (m_p, extra) in enumerate([(1.387, 0.0), (1.5, 0.3)]):
        # a point mass at the platform's COM adds to m_p; the controller keeps the nominal model
        plant = model.with_params(m_p=m_p + extra)
        res = track(model, default_circle(model), "ctc", plant=plant, duration=0.4, rate=1000.0)
        sel = res.t >= 0.2 - 1e-12  # the run's second half
        e = np.abs(res.q_des - res.q)[sel, :3]
        assert out["max_error"][i] == pytest.approx(e.max(), rel=1e-9)
        assert out["peak_voltage"][i] == pytest.approx(np.abs(res.u).max(), rel=1e-9)
        assert out["saturation_fraction"][i] == res.saturation_fraction
        assert out["final_z"][i] == pytest.approx(res.q[-1, 2], rel=1e-12)
        assert out["passed"][i] == (e.max() <= 1e-3)
    assert out["max_error"][1] > out["max_error"][0]  # the unknown mass costs accuracy


def test_failing_sample_is_recorded():
    study = Study(rig="yildiz2012", task={"kind": "track", "duration": 0.1}, samples=2,
                  vary=[Vary("Kt", low=-1.0, high=12.0)])  # fmt: skip
    out = _batch(study, {"Kt": [-1.0, 11.0]})
    assert list(out["status"]) == ["error", "ok"]
    assert "Kt" in out["message"][0] and "\n" not in out["message"][0]
    assert np.isnan(out["max_error"][0]) and np.isfinite(out["max_error"][1])


def test_simulate_scenario_one_matches_the_papers_number():
    study = Study(rig="yildiz2012", task={"kind": "simulate", "scenario": 1, "duration": 1.0},
                  samples=1, vary=[Vary("m_p", distribution="values", values=(1.387,))])  # fmt: skip
    out = _batch(study, {"m_p": [1.387]})
    assert out["status"][0] == "ok"
    assert round(1e3 * (out["final_z"][0] - 0.4), 4) == 30.1209  # dz(1 s), README


def test_stability_batch_is_the_scan(model):
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-0.05, 0.05, (2, 300))
    r = np.r_[np.full(150, 0.15), np.full(150, 0.14)]
    study = Study(rig="yildiz2012", task={"kind": "stability"}, samples=300,
                  vary=[Vary("x", low=-0.05, high=0.05), Vary("y", low=-0.05, high=0.05),
                        Vary("geometry.platform_radius", low=0.1, high=0.2)])  # fmt: skip
    out = _batch(study, {"x": x, "y": y, "geometry.platform_radius": r})
    assert set(out["status"]) == {"ok"}
    for radius, sel in ((0.15, slice(0, 150)), (0.14, slice(150, 300))):
        plat = hd.preset("yildiz2012")
        if radius != 0.15:
            from hexadyn.geometry.files import read_toml
            from hexadyn.geometry.presets import preset_path

            data = read_toml(preset_path("yildiz2012"))
            data["geometry"]["platform_radius"] = radius
            plat = hd.Platform.from_dict(data)
        m = hd.BondGraphModel(plat)
        poses = hd.Pose.from_angles(np.c_[x[sel], y[sel], np.full(150, 0.4)], np.zeros((150, 3)))
        scan = hd.stability_scan(m, poses)
        np.testing.assert_array_equal(out["max_real_part"][sel], scan.max_real_part)
        np.testing.assert_array_equal(out["in_workspace"][sel], scan.in_workspace)
    assert not np.array_equal(out["max_real_part"][:150], out["max_real_part"][150:])


def test_design_metrics_are_the_design_analyses():
    from hexadyn.control.closed_loop import default_circle
    from hexadyn.design.requirements import actuator_requirements
    from hexadyn.design.stiffness import stiffness
    from hexadyn.design.workspace import workspace
    from hexadyn.geometry.files import read_toml
    from hexadyn.geometry.presets import preset_path

    study = Study(rig="yildiz2012", task={"kind": "design", "resolution": 15}, samples=1,
                  vary=[Vary("geometry.platform_radius", low=0.1, high=0.2)])  # fmt: skip
    out = _batch(study, {"geometry.platform_radius": [0.17]})
    assert out["status"][0] == "ok", out["message"][0]
    data = read_toml(preset_path("yildiz2012"))
    data["geometry"]["platform_radius"] = 0.17
    m = hd.BondGraphModel(hd.Platform.from_dict(data))
    assert out["workspace_volume"][0] == workspace(m.platform, resolution=15).volume
    K = stiffness(m, leg_stiffness=1e7).matrix
    assert out["min_stiffness"][0] == pytest.approx(np.linalg.eigvalsh(K[3:, 3:])[0], rel=1e-12)
    req = actuator_requirements(m, default_circle(m), times=np.arange(0.0, 2.0, 0.01))
    assert out["peak_voltage"][0] == pytest.approx(np.abs(req.signals["voltage"]).max())
