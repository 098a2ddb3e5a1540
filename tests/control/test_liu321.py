"""Tracking control of the 3-2-1 platform (hexadyn.control.liu321; docs/orthogonal.md §6):
the scaled scenario, the computed-torque runs against the analytic error, the planar law and
its out-of-plane instability, noise models."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.control.liu321 import (
    PlanarComputedTorque,
    check_scenario,
    initial_coordinates,
    planar_noise,
    pose_noise,
    run_tracking,
    scaled_ellipse,
)
from hexadyn.control.metrics import tracking_metrics
from hexadyn.control.tracking import design_gains, pd_error_response, simulate_closed_loop
from hexadyn.dynamics.orthogonal.dimensions import Liu321Dimensions
from hexadyn.rotations import exp_so3, matrix_from_quat_wxyz


@pytest.fixture(scope="module")
def plat():
    return hd.preset("liu2012")


def test_paper_trajectory_is_rejected(plat):
    with pytest.raises(hd.WorkspaceError, match=r"outside the workspace at t = 0 s: drive 1"):
        run_tracking(plat, scale=1.0)
    # s = 0.16 > c/2: the ellipse first leaves the disc Y² + Z² < c² at sin²(t + π/6) > 0.838
    t_exit = np.arcsin(np.sqrt((0.09 / 0.16**2 - 1) / 3)) - np.pi / 6
    with pytest.raises(hd.WorkspaceError) as info:
        check_scenario(plat, scaled_ellipse(0.16), 20.0, dt=0.01)
    msg = str(info.value)
    t_msg = float(msg.split("t = ")[1].split(" s")[0])
    assert t_msg == pytest.approx(t_exit, abs=1e-5) and "drive 1" in msg
    check_scenario(plat, scaled_ellipse(0.14), 20.0, initial_coordinates(0.14))


def test_planar_computed_torque(plat):
    r = run_tracking(plat, model="planar", duration=2.0)
    tr = scaled_ellipse()
    e0 = (tr.coordinates(0.0) - initial_coordinates())[[1, 2, 3]]
    an = pd_error_response(r.t, e0, tr.evaluate(0.0)[1][[1, 2, 3]], 10.0, 1.0)
    assert np.abs(r.error - an).max() < 1e-9
    assert np.abs(r.u).max() == pytest.approx(60.7, abs=0.1)
    assert r.labels == ("Y", "Z", "gamma")
    assert r.info["out_of_plane"].growth_rates[0] > 5


def test_plant_error_pd_sags_and_pid_removes_it(plat):
    """+20 % plant: Z sags by 0.2 (g + Z̈_d)/K_P under PD; the PID outer loop removes it."""
    pd = run_tracking(plat, model="planar", duration=3.0, plant_error=0.2)
    pid = run_tracking(plat, model="planar", duration=3.0, plant_error=0.2, integral=True)
    t = pd.t
    late = t >= 2.0
    zdd = scaled_ellipse().evaluate(t)[2][:, 2]
    sag = 0.2 * (9.81 + zdd) / 100.0
    np.testing.assert_allclose(pd.error[late, 1], sag[late], atol=1e-4)
    assert np.abs(pid.error[late]).max() < 1e-4


def test_zero_order_hold_with_noise(plat):
    r = run_tracking(plat, duration=1.2, rate=1000.0, noise=1e-5, dt_out=0.001)
    assert np.diff(r.t).max() == pytest.approx(1e-3)
    late = r.t >= 0.9
    assert np.abs(r.error[late]).max() < 2e-4
    with pytest.raises(hd.ParameterError, match="rate"):
        run_tracking(plat, duration=1.0, noise=1e-5)


def test_planar_controller_on_full_plant_leaves_workspace(plat):
    """With a 1 mm / 1 mrad out-of-plane offset the rods reach 87° after about 1.1 s."""
    q0 = initial_coordinates()
    q0[[0, 4, 5]] = 1e-3
    r = run_tracking(plat, model="planar-on-full", duration=2.0, q0=q0)
    assert r.status == "stopped"
    assert 1.0 < r.t[-1] < 1.2


def test_pose_noise_and_tilt_of_state(plat):
    model = hd.OrthogonalModel(plat)
    x = model.state_from_coordinates([0.01, 0.02, -0.01, 0.05, -0.03, 0.04], np.ones(6))
    y = pose_noise(1e-3, 2e-3)(np.random.default_rng(0), x)
    rng = np.random.default_rng(0)
    dt, phi = rng.normal(0, 1e-3, 3), rng.normal(0, 2e-3, 3)
    np.testing.assert_allclose(y[:3], x[:3] + dt, atol=1e-16)
    R = exp_so3(phi) @ matrix_from_quat_wxyz(x[3:7])
    np.testing.assert_allclose(matrix_from_quat_wxyz(y[3:7]), R, atol=1e-15)
    np.testing.assert_array_equal(y[7:], x[7:])
    pose, _ = model.unpack(x)
    np.testing.assert_allclose(model.rod_tilt_of_state(x), model.rod_tilt(pose), atol=1e-12)


def test_planar_controller_with_the_printed_matrix(plat):
    """The paper's γ = 0 matrix in the law: the γ error grows to 0.058 rad first."""
    pm = hd.PlanarModel(plat)
    tr = scaled_ellipse()
    ctl = PlanarComputedTorque(pm, tr, design_gains(), printed=True)
    x0 = np.r_[initial_coordinates(planar=True), 0.0, 0.0, 0.0]
    run = simulate_closed_loop(pm.rhs, ctl, x0, 2.0)
    e = tr.coordinates(run.t)[:, [1, 2, 3]] - run.x[:, :3]
    assert np.abs(e[:, 2]).max() == pytest.approx(0.058, abs=0.001)
    assert np.abs(run.u).max() == pytest.approx(61.0, abs=0.1)
    assert np.abs(e[run.t >= 1.5]).max() < 1e-4


def test_paper_literal_planar_law(plat):
    """γ = 0 matrix and diag(M, M, M): still stable, settles in 0.77 s, 100.2 N."""
    pm = hd.PlanarModel(plat)
    tr = scaled_ellipse()
    ctl = PlanarComputedTorque(pm, tr, design_gains(), printed=True, mass_diagonal=[4.0] * 3)
    x0 = np.r_[initial_coordinates(planar=True), 0.0, 0.0, 0.0]
    run = simulate_closed_loop(pm.rhs, ctl, x0, 1.5)
    e = tr.coordinates(run.t)[:, [1, 2, 3]] - run.x[:, :3]
    m = tracking_metrics(run.t, e, ["Y", "Z", "g"])
    assert max(v["settle"] for v in m.values()) == pytest.approx(0.77, abs=0.015)
    assert np.abs(run.u).max() == pytest.approx(100.2, abs=0.2)
    assert abs(e[np.searchsorted(run.t, 1.0), 2]) == pytest.approx(3e-4, rel=0.2)


@pytest.mark.parametrize("d_e", [(0.2036, 0.20), (0.38, 0.20), (0.2036, 0.38), (0.10, 0.10)])
def test_sensitivity_to_missing_d_e(plat, d_e):
    """The unpublished d, e: cond J_q(0) in [6.0, 12.2]; feed-forward peak 15.74 N for each."""
    dims = dataclasses.replace(Liu321Dimensions.from_platform(plat), d=d_e[0], e=d_e[1])
    p2 = dims.platform()
    model = hd.OrthogonalModel(p2)
    assert 6.0 <= np.linalg.cond(model.coordinate_jacobian(np.zeros(6))) <= 12.25
    tr = scaled_ellipse()
    t = np.linspace(0, 2 * np.pi, 400)
    q, qd, qdd = tr.evaluate(t)
    peak = max(np.abs(model.inverse_dynamics_q(*row)).max() for row in zip(q, qd, qdd, strict=True))
    assert peak == pytest.approx(15.74, abs=0.01)


def test_noise_models_refuse_a_negative_or_nan_deviation():
    with pytest.raises(hd.ParameterError, match="std_position σ = -1 must be finite and >= 0"):
        pose_noise(-1, 0.0)
    with pytest.raises(hd.ParameterError, match="std_rotation σ = nan must be finite"):
        planar_noise(0.0, float("nan"))
    with pytest.raises(hd.ParameterError, match=r"noise σ = -1.0 \(m, rad\) must be finite"):
        run_tracking(hd.preset("liu2012"), duration=0.1, rate=100.0, noise=-1.0)
