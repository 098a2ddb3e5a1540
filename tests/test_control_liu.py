"""Trajectories, gains, closed-loop tracking of the 3-2-1 platform, ``hexadyn track``
(liu321.md §7–§9)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.cli import main
from hexadyn.control.liu321 import (
    check_scenario,
    initial_coordinates,
    run_tracking,
    scaled_ellipse,
)
from hexadyn.control.tracking import (
    ZeroOrderHold,
    design_gains,
    pd_error_response,
    simulate_closed_loop,
    tracking_metrics,
)
from hexadyn.control.trajectories import Ellipse, Hold, Sampled, Sinusoid, Step, circle
from hexadyn.rotations import matrix_from_angles, skew


@pytest.fixture(scope="module")
def plat():
    return hd.preset("liu2012")


# --------------------------------------------------------------------------- gains
def test_design_gains():
    g = design_gains(10.0, 1.0)
    assert (g.kp, g.kd, g.ki) == (100.0, 20.0, 0.0) and not g.integral
    g = design_gains(10.0, 1.0, integral=True)
    assert (g.kp, g.kd, g.ki) == (300.0, 30.0, 1000.0) and g.integral
    # the PID error polynomial s³ + K_D s² + K_P s + K_I has a triple root at −ω_n
    np.testing.assert_allclose(np.roots([1, g.kd, g.kp, g.ki]).real, -10.0, atol=1e-3)
    for bad in ((0.0, 1.0), (10.0, -1.0), (np.nan, 1.0)):
        with pytest.raises(hd.ParameterError):
            design_gains(*bad)


@pytest.mark.parametrize("zeta", [0.4, 1.0, 2.5])
def test_pd_error_response_solves_the_ode(zeta):
    wn, h = 7.0, 1e-4
    t = np.linspace(0.01, 1.0, 100)
    e0, ed0 = np.array([0.1, -0.2]), np.array([0.5, 0.3])
    e = pd_error_response(t, e0, ed0, wn, zeta)
    ep = pd_error_response(t + h, e0, ed0, wn, zeta)
    em = pd_error_response(t - h, e0, ed0, wn, zeta)
    ed = (ep - em) / (2 * h)
    edd = (ep - 2 * e + em) / h**2
    assert np.abs(edd + 2 * zeta * wn * ed + wn**2 * e).max() < 1e-4
    s0 = pd_error_response(np.array([0.0, h, 2 * h]), e0, ed0, wn, zeta)
    np.testing.assert_allclose(s0[0], e0, atol=1e-15)
    np.testing.assert_allclose((-3 * s0[0] + 4 * s0[1] - s0[2]) / (2 * h), ed0, atol=1e-5)


# --------------------------------------------------------------------------- trajectories
@pytest.mark.parametrize(
    "traj",
    [
        scaled_ellipse(0.05),
        Sinusoid(
            [0.01, 0.02, 0, 0.1, -0.05, 0.2], [1.0, 2.0, 0, 3.0, 1.5, 0.5], [0, 1, 0, 2, 0, 1]
        ),
        circle(np.zeros(6), 0.02, 0.5),
        Step(np.zeros(6), [0.01, 0, 0.02, 0.1, 0.2, -0.1], t0=0.2, rise=0.8),
        Ellipse(np.zeros(6), [0, 0, 0, 0.2, 0.1, 0.3], [0, 0, 0, 0.1, -0.2, 0.1], 2.0, 0.3),
    ],
)
def test_trajectory_derivatives(traj):
    t = np.linspace(0.05, 2.0, 25)
    h = 1e-5
    q, qd, qdd = traj.evaluate(t)
    np.testing.assert_allclose(
        qd, (traj.coordinates(t + h) - traj.coordinates(t - h)) / (2 * h), atol=1e-8
    )
    np.testing.assert_allclose(
        qdd, (traj.evaluate(t + h)[1] - traj.evaluate(t - h)[1]) / (2 * h), atol=1e-7
    )
    # twist [ω, ṫ]: [ω]× = Ṙ Rᵀ; accel = d(twist)/dt
    tw, ac = traj.twist(t), traj.accel(t)
    for k in (0, 7, 19):
        R = matrix_from_angles(q[k, 3:])
        Rd = (traj.pose(t[k] + h).rotation - traj.pose(t[k] - h).rotation) / (2 * h)
        np.testing.assert_allclose(Rd @ R.T, skew(tw[k, :3]), atol=1e-8)
    np.testing.assert_allclose(ac, (traj.twist(t + h) - traj.twist(t - h)) / (2 * h), atol=1e-7)
    assert traj.pose(t).is_batch and traj.coordinates(0.3).shape == (6,)


def test_sampled_trajectory_and_csv(tmp_path):
    t = np.linspace(0, 2, 41)
    ref = Sinusoid(0.01, 1.0)
    q = ref.coordinates(t)
    s = Sampled(t, q)
    np.testing.assert_allclose(s.coordinates(t), q, atol=1e-15)
    assert np.abs(s.coordinates(0.73) - ref.coordinates(0.73)).max() < 1e-6
    np.testing.assert_array_equal(s.evaluate(5.0)[1], 0.0)
    p = tmp_path / "traj.csv"
    lines = ["t,x,y,z,gamma,beta,alpha"] + [
        ",".join(map(str, [ti, *qi])) for ti, qi in zip(t, q, strict=True)
    ]
    p.write_text("\n".join(lines))
    np.testing.assert_allclose(Sampled.from_csv(p).coordinates(t), q, atol=1e-12)
    with pytest.raises(hd.ParameterError, match="increase"):
        Sampled([0, 1, 1], np.zeros((3, 6)))
    assert Hold([0, 0, 0.4, 0, 0, 0]).coordinates(np.zeros(3)).shape == (3, 6)


# --------------------------------------------------------------------------- scenario
def test_scaled_ellipse_and_initial_error():
    tr = scaled_ellipse(0.05)
    q = tr.coordinates(0.0)
    e0 = q - initial_coordinates(0.05)
    np.testing.assert_allclose(e0[[0, 3, 4, 5]], 0.05)
    assert e0[1] == pytest.approx(0.100) and e0[2] == pytest.approx(0.0933, abs=1e-4)
    assert tr.duration == pytest.approx(2 * np.pi)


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


# --------------------------------------------------------------------------- tracking
def test_full_computed_torque_matches_analytic_error(plat):
    r = run_tracking(plat, duration=2.0)
    tr = scaled_ellipse()
    e0 = tr.coordinates(0.0) - initial_coordinates()
    an = pd_error_response(r.t, e0, tr.evaluate(0.0)[1], 10.0, 1.0)
    assert np.abs(r.error - an).max() < 1e-9
    late = r.t >= 0.7
    err = np.abs(r.error[late])
    assert err[:, :3].max() < 1e-3 and err[:, 3:].max() < 1e-3
    np.testing.assert_allclose(
        np.abs(r.error[np.searchsorted(r.t, 1.0)])[[0, 3, 4, 5]], 2.5e-5, rtol=0.02
    )
    assert np.abs(r.u).max() == pytest.approx(51.3, abs=0.1)
    assert r.info["max_tilt_deg"] == pytest.approx(19.5, abs=0.1)
    m = r.metrics(t_from=0.7)
    assert max(v["settle"] for v in m.values()) == pytest.approx(0.67, abs=0.015)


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
    """Spec §9.3 P4/P4b: +20 % plant → Z sag ≈ 0.2 (g + Z̈_d)/K_P; PID removes it."""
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
    """Spec §9.5 F2: with a 1 mm / 1 mrad out-of-plane offset the rods reach 87° at ~1.1 s."""
    q0 = initial_coordinates()
    q0[[0, 4, 5]] = 1e-3
    r = run_tracking(plat, model="planar-on-full", duration=2.0, q0=q0)
    assert r.status == "stopped"
    assert 1.0 < r.t[-1] < 1.2


def test_closed_loop_runner_sampled_matches_continuous():
    """A linear plant ẍ = u with u = −k x − d ẋ: ZOH at a high rate ≈ continuous."""

    def rhs(t, x, u):
        return np.array([x[1], u[0]])

    def ctl(t, y):
        return np.array([-100.0 * y[0] - 20.0 * y[1]])

    c = simulate_closed_loop(rhs, ctl, [1.0, 0.0], 1.0, dt_out=0.01)
    s = simulate_closed_loop(rhs, ZeroOrderHold(ctl, 10000.0), [1.0, 0.0], 1.0)
    an = pd_error_response(c.t, [1.0], [0.0], 10.0, 1.0)[:, 0]
    np.testing.assert_allclose(c.x[:, 0], an, atol=1e-10)
    np.testing.assert_allclose(s.x[::100, 0], an, atol=2e-3)
    m = tracking_metrics(c.t, c.x[:, :1], ["x"], bands=1e-3)
    assert 0.8 < m["x"]["settle"] < 1.0


# --------------------------------------------------------------------------- CLI
def test_cli_track_liu(tmp_path, capsys):
    rc = main(["track", "liu2012", "--duration", "1.0", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0
    assert "RMS error" in out and "gamma" in out and "peak |input|" in out
    for f in ("tracking.csv", "tracking.png", "errors.png", "forces.png"):
        assert (tmp_path / f).stat().st_size > 0
    header = (tmp_path / "tracking.csv").read_text().splitlines()[0]
    assert header.startswith("t,X,Y,Z,gamma,beta,alpha,X_des") and header.endswith("F6")


def test_cli_track_errors(capsys):
    assert main(["track", "liu2012", "--scale", "1"]) == 2
    assert "outside the workspace at t = 0 s: drive 1" in capsys.readouterr().err
    from hexadyn.cli import track_cmd

    assert set(track_cmd.TRACKERS) >= {"pss", "ups"}  # one command, dispatch on leg kind
    assert track_cmd.defaults_for(hd.preset("liu2012"))["trajectory"] == "ellipse"
    assert main(["track", "liu2012", "--controller", "lqr"]) == 2
    assert "lqr" in capsys.readouterr().err


def test_cli_track_planar(capsys):
    rc = main(["track", "liu2012", "--model", "planar", "--duration", "1.0"])
    out = capsys.readouterr().out
    assert rc == 0 and "UNSTABLE" in out and "5.745" in out


def test_pose_noise_and_tilt_of_state(plat):
    from hexadyn.control.liu321 import pose_noise
    from hexadyn.rotations import exp_so3, matrix_from_quat_wxyz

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
    """Spec §9.3 P2: the paper's γ = 0 matrix in the law; γ error grows to 0.058 rad first."""
    from hexadyn.control.liu321 import PlanarComputedTorque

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
    """Spec §9.3 P3: γ = 0 matrix and diag(M, M, M): still stable, settle 0.77 s, 100.2 N."""
    from hexadyn.control.liu321 import PlanarComputedTorque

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
    """Spec §9.6: cond J_q(0) in [6.0, 12.2]; feed-forward peak force 15.74 N for each (d, e)."""
    import dataclasses

    from hexadyn.dynamics.orthogonal.dimensions import Liu321Dimensions

    dims = dataclasses.replace(Liu321Dimensions.from_platform(plat), d=d_e[0], e=d_e[1])
    p2 = dims.platform()
    model = hd.OrthogonalModel(p2)
    assert 6.0 <= np.linalg.cond(model.coordinate_jacobian(np.zeros(6))) <= 12.25  # spec: 12.2
    tr = scaled_ellipse()
    t = np.linspace(0, 2 * np.pi, 400)
    q, qd, qdd = tr.evaluate(t)
    peak = max(np.abs(model.inverse_dynamics_q(*row)).max() for row in zip(q, qd, qdd, strict=True))
    assert peak == pytest.approx(15.74, abs=0.01)
