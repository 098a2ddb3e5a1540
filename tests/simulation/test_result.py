"""SimulationResult and StopEvent (hexadyn.simulation.result): the time-first layout against
the kinematics and the model, angle conventions, CSV and pandas export, the figure, the
text summary and the stop sentences."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure

import hexadyn as hd
from hexadyn.simulation.driver import simulate
from hexadyn.simulation.result import SimulationResult, StopEvent
from hexadyn.simulation.result_plot import plot_result
from hexadyn.simulation.scenarios import initial_state, scenario

N = 51


@pytest.fixture(scope="module")
def res(model):
    return simulate(model, initial_state(model), scenario(2).inputs, 0.5, n_points=N)


def test_layout_is_time_first_and_consistent(model, res):
    assert isinstance(res, SimulationResult)
    assert res.t.shape == (N,) and res.x.shape == (N, 19)
    for name in ("pose", "twist", "leg_lengths", "leg_rates", "currents", "voltages", "leg_forces"):
        assert getattr(res, name).shape == (N, 6), name
    np.testing.assert_allclose(np.linalg.norm(res.quaternion, axis=1), 1.0, atol=1e-15)
    k = 37
    pose = model.pose_of(res.x[k])
    np.testing.assert_allclose(
        res.leg_lengths[k], model.platform.inverse_kinematics(pose).lengths, atol=1e-15
    )
    np.testing.assert_allclose(
        res.leg_rates[k], model.platform.jacobian(pose) @ res.twist[k], atol=1e-14
    )
    np.testing.assert_allclose(res.leg_forces, model.params.Kt * res.currents)
    np.testing.assert_array_equal(res.voltages, np.tile(scenario(2).voltages, (N, 1)))
    np.testing.assert_array_equal(res.position, res.pose[:, :3])
    e = model.energy(res.x[k])
    assert res.energy["kinetic"][k] == pytest.approx(e.kinetic, rel=1e-13, abs=0.0)
    assert res.energy["stored"][k] == pytest.approx(e.total, rel=1e-13, abs=0.0)
    assert res.duration == pytest.approx(0.5) and res.at(0.251) == 25
    assert res.success and res.stop_event is None and res.nfev > 0 and res.wall_time > 0


def test_angle_conventions_rebuild_the_rotation(res):
    k = 37
    for conv in ("xyz", "paper", "zyx"):
        R = hd.Pose.from_angles(res.pose[k, :3], res.angles(conv)[k], conv).rotation
        np.testing.assert_allclose(R, res.rotation()[k], atol=1e-14)
    np.testing.assert_allclose(res.angles("xyz"), res.pose[:, 3:])
    np.testing.assert_array_equal(res.paper_angles(), res.angles("paper"))
    assert res.angles("paper")[-1, 0] == pytest.approx(-res.pose[-1, 3], rel=0.05)


def test_energy_residual_and_balance(res):
    r = res.energy_residual()
    assert r.shape == (N,) and r[0] == 0.0
    assert np.max(np.abs(r)) <= 1e-9 * res.energy["input"][-1]
    assert res.energy_balance() <= 1e-9


def test_csv_columns_and_round_trip(res, tmp_path):
    path = res.to_csv(tmp_path / "run.csv")
    header = path.read_text().splitlines()[0].split(",")
    assert header[:7] == ["t", "x", "y", "z", "A_x", "A_y", "A_z"]
    assert {"L1", "i6", "V3", "F2", "E_input", "E_dissipated", "P_friction"} <= set(header)
    assert header == list(res.columns())
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    assert data.shape == (N, len(header))
    np.testing.assert_array_equal(data[:, 0], res.t)
    np.testing.assert_array_equal(data[:, header.index("L4")], res.leg_lengths[:, 3])


def test_to_pandas(res):
    pd = pytest.importorskip("pandas")
    df = res.to_pandas()
    assert isinstance(df, pd.DataFrame) and df.index.name == "t" and len(df) == N


def test_plot_draws_the_papers_layout(res):
    fig = res.plot(convention="paper")
    assert isinstance(fig, Figure)
    labels = [ax.get_ylabel() for ax in fig.get_axes()]
    assert labels[:3] == ["leg length (mm)", "displacement (mm)", "angle (rad, paper convention)"]
    assert labels[3:] == ["current (A)", "voltage (V)"]
    again = plot_result(res, fig=fig, title="again")
    assert again is fig and fig._suptitle.get_text() == "again"


def test_summary_and_repr(res):
    s = res.summary()
    assert "status 0: reached the end of the run at t = 0.500000 s" in s
    assert "final leg lengths (m)" in s and "relative balance error" in s
    assert repr(res).startswith("SimulationResult(51 samples")


def test_stop_event_sentences():
    one = StopEvent("stroke_max", 1.5, 2, 0.45, 0.45)
    assert str(one) == "leg 2 reached its stroke maximum 0.45 m at t = 1.500000 s"
    all_ = StopEvent("stroke_min", 0.25, 1, 0.35, 0.35, legs=(1, 2, 3))
    assert str(all_) == "legs 1, 2, 3 reached their stroke minimum 0.35 m at t = 0.250000 s"
    sing = StopEvent("singularity", 0.1, None, 1e6, 1e6)
    assert str(sing) == "near-singular pose at t = 0.100000 s: cond(K^L) reached 1e+06"
    assert str(StopEvent("solver", 0.2)) == "solver at t = 0.200000 s"


def test_energy_balance_is_nan_not_zero_for_non_finite_energies(res):
    import copy

    bad = copy.copy(res)
    bad.energy = dict(res.energy, input=np.full_like(res.t, np.nan))
    assert np.isnan(bad.energy_balance())
    assert "relative balance error nan" in bad.summary()
    bad.energy = dict(res.energy, stored=np.full_like(res.t, np.inf))
    assert np.isnan(bad.energy_balance())


def test_a_run_breaking_the_energy_balance_is_reported_as_failed(model, monkeypatch):
    from hexadyn.simulation import arguments

    x0 = model.state(model.platform.home)
    # the unstable rk4 run (h·Ra/La = 6.7), let past the step check: it used to exit 0
    # "stopped: legs reached their stroke maximum at 6.5 ms" with a balance error of 1.1
    monkeypatch.setattr(arguments, "explicit_step_stable", lambda *a: None)
    out = simulate(model, x0, [3.357] * 6, 0.2, fixed_step=1e-3, fixed_method="rk4")
    assert out.status == -1 and not out.success
    assert out.message.startswith("failed: relative energy balance error 1.07e+00 exceeds 0.001")
    assert "outcome: stopped: legs 1, 2, 3, 4, 5, 6 reached their stroke maximum" in out.message
    assert out.events[-1].kind == "energy_balance"
    # an adaptive run is held to max(1e-6, 100·rtol); a tighter bound is the caller's (at
    # rtol 1e-5 the balance error is ~4e-12; at the default rtol it is at round-off)
    tight = simulate(model, x0, scenario(2).inputs, 0.2, n_points=5, rtol=1e-5,
                     energy_tolerance=1e-15)  # fmt: skip
    assert tight.status == -1 and "exceeds 1e-15" in tight.message
    assert simulate(model, x0, scenario(2).inputs, 0.2, n_points=5).status == 0
    with pytest.raises(hd.ParameterError, match="energy_tolerance"):
        simulate(model, x0, [3.357] * 6, 0.05, energy_tolerance=-1)
