"""Whole compiled runs (hexadyn.simulation.compiled_run) against scipy's solve_ivp with the
same right-hand side: 2 s of each scenario, the stroke stop, the energy balance in voltage
and force mode, continued runs, the fixed-rate closed loop; failures and bad arguments."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hexadyn.errors import SimulationError, StateError
from hexadyn.simulation.compiled_run import closed_loop, integrate
from hexadyn.simulation.scenarios import initial_state, scenario

RTOL, ATOL = 1e-10, 1e-12


def scipy_run(model, x0, u, t_end, mode=0, events=None):
    def fun(t, y):
        return model.rhs_aug(y[:19], u, mode)

    jacf = model.jacobian if mode == 0 else model.jacobian_force

    def jac(t, y):
        J = np.zeros((21, 21))
        J[:19, :19] = jacf(t, y[:19], u)
        return J

    return solve_ivp(fun, (0.0, t_end), np.r_[x0, 0.0, 0.0], method="Radau", jac=jac,
                     rtol=RTOL, atol=ATOL, dense_output=True, events=events)  # fmt: skip


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_agrees_with_solve_ivp_over_each_scenario(model, n):
    x0 = initial_state(model)
    u = np.array(scenario(n).voltages)
    stop = integrate(model, x0, u, (0.0, 2.0))  # default: stop at the stroke
    t_end = float(stop.t[-1])
    assert stop.status == 1 and t_end > 1.7
    run = integrate(model, x0, u, (0.0, t_end), rtol=RTOL, atol=ATOL, stroke=None)
    assert run.status == 0 and run.t[-1] == t_end
    ref = scipy_run(model, x0, u, t_end)
    ts = np.linspace(0.0, t_end, 60)
    assert np.max(np.abs(run.sol(ts)[:, :3] - ref.sol(ts).T[:, :3])) <= 1e-8
    assert np.max(np.abs(run.y[-1, :3] - ref.y[:3, -1])) <= 1e-8


def test_stroke_stop_matches_solve_ivp_event(model):
    x0 = initial_state(model)
    u = np.array(scenario(2).voltages)
    plat = model.platform
    lo, hi = plat.stroke[:, 0], plat.stroke[:, 1]

    def margin(t, y):
        L = plat.inverse_kinematics(model.pose_of(y[:19])).lengths
        return float(np.min(np.minimum(L - lo, hi - L)))

    margin.terminal = True
    margin.direction = -1
    ref = scipy_run(model, x0, u, 2.0, events=margin)
    run = integrate(model, x0, u, (0.0, 2.0), rtol=RTOL, atol=ATOL)
    assert run.status == 1 and list(run.i_events) == [0]
    assert run.t[-1] == run.t_events[0] == pytest.approx(ref.t_events[0][0], abs=1e-9)
    L = plat.inverse_kinematics(model.pose_of(run.y[-1, :19])).lengths
    assert np.max(L) == pytest.approx(hi[int(np.argmax(L))], abs=1e-9)


@pytest.mark.parametrize("mode", ["voltage", "force"])
def test_energy_balance(damped, mode):
    """E_stored(t) − E_stored(0) = E_in − E_diss along the run (damped preset, moving)."""
    home = damped.platform.home
    x0 = damped.state(home, twist=[0.05, -0.04, 0.03, 0.01, 0.0, -0.01])
    u = damped.holding_voltages(home) + 0.2 if mode == "voltage" else damped.holding_forces(home)
    run = integrate(damped, x0, u * (1.0 if mode == "voltage" else 1.02), (0.0, 1.0),
                    mode=mode, rtol=RTOL, atol=ATOL)  # fmt: skip
    assert run.status == 0

    def stored(x):
        e = damped.energy(x)
        return e.total if mode == "voltage" else e.kinetic + e.potential

    e0 = stored(run.y[0, :19])
    for y in run.y[1 :: max(1, len(run.t) // 10)]:
        d = stored(y[:19]) - e0
        scale = max(abs(y[19]), abs(y[20]), abs(d))
        assert abs(d - y[19] + y[20]) <= 1e-7 * scale


def test_force_mode_agrees_with_solve_ivp(model):
    x0 = initial_state(model)
    F = model.holding_forces(model.platform.home) + np.array([0.3, 0, 0, 0, 0, 0.3])
    run = integrate(model, x0, F, (0.0, 0.8), mode="force", rtol=RTOL, atol=ATOL, stroke=None)
    ref = scipy_run(model, x0, F, 0.8, mode=1)
    assert np.max(np.abs(run.y[-1, :3] - ref.y[:3, -1])) <= 1e-8
    assert np.all(run.y[:, 13:19] == x0[13:19])  # currents frozen in force mode


def test_continued_runs_equal_one_run(model):
    """Runs continued period by period (as a fixed-rate loop does) equal one run."""
    x0 = initial_state(model)
    u = np.full(6, 3.5)
    one = integrate(model, x0, u, (0.0, 0.3), rtol=RTOL, atol=ATOL)
    y, h, J = one.y[0], 1e-6, None
    for k in range(30):
        r = integrate(model, y, u, (k * 0.01, (k + 1) * 0.01), rtol=RTOL, atol=ATOL,
                      first_step=h, jac0=J)  # fmt: skip
        assert r.status == 0 and r.t[-1] == pytest.approx((k + 1) * 0.01, abs=1e-15)
        y, h, J = r.y[-1], min(r.h_next, 0.01), r.jac
    assert np.max(np.abs(y[:3] - one.y[-1, :3])) <= 1e-10
    assert np.max(np.abs(y[19:] - one.y[-1, 19:])) <= 1e-9 * np.max(np.abs(one.y[-1, 19:]))


def test_closed_loop_equals_zero_order_hold_solve_ivp(model):
    """A leg-length PD controller at 200 Hz (zero-order hold) against solve_ivp period by
    period with the same held inputs."""
    plat = model.platform
    home = plat.home
    Vh = model.holding_voltages(home)
    target = plat.inverse_kinematics(home).lengths + np.array([0.01, 0, 0, 0, 0, 0.01])

    def ctrl(t, x):
        pose = model.pose_of(x)
        L = plat.inverse_kinematics(pose).lengths
        return Vh + 200.0 * (target - L) - 20.0 * (plat.jacobian(pose) @ x[7:13])

    x0 = model.state(home)
    rate, T = 200.0, 0.4
    run = closed_loop(model, x0, ctrl, rate, T, rtol=RTOL, atol=ATOL)
    assert run.status == 0 and run.t[-1] == pytest.approx(T) and run.u.shape == (80, 6)
    assert run.message == "done" and run.stats["naccept"] > 80
    y = np.r_[x0, 0.0, 0.0]
    for k in range(80):
        u = ctrl(k / rate, y[:19])
        assert np.max(np.abs(u - run.u[k])) <= 1e-9
        ref = scipy_run(model, y[:19], u, 1 / rate)
        y = np.r_[ref.y[:19, -1], y[19:] + ref.y[19:, -1]]
    assert np.max(np.abs(run.x[-1, :3] - y[:3])) <= 1e-9
    assert np.max(np.abs(run.energy[-1] - y[19:])) <= 1e-8 * np.max(np.abs(y[19:]))
    L = plat.inverse_kinematics(model.pose_of(run.x[-1])).lengths
    assert np.max(np.abs(L - target)) < 2e-3  # it tracks: legs 1 and 6 extended by 10 mm


def test_singular_start_is_reported_not_raised(model):
    x = initial_state(model)
    x[2] = float(model.platform.base_points[0, 2])
    run = integrate(model, x, np.zeros(6), (0.0, 0.1))
    assert run.status == 3 and run.rhs_status == 4  # the kernels' SINGULAR_KL


def test_bad_arguments(model):
    x0 = initial_state(model)
    u = np.full(6, 3.4)
    with pytest.raises(StateError):
        integrate(model, x0[:10], u, (0, 1))
    with pytest.raises(StateError):
        integrate(model, x0, u[:3], (0, 1))
    with pytest.raises(SimulationError, match="increasing"):
        integrate(model, x0, u, (1, 0))
    with pytest.raises(SimulationError, match="mode must be"):
        integrate(model, x0, u, (0, 1), mode="current")
    with pytest.raises(SimulationError, match="runs a BondGraphModel"):
        integrate(object(), x0, u, (0, 1))
    with pytest.raises(SimulationError, match="rate must be a positive frequency"):
        closed_loop(model, x0, lambda t, x: u, 0.0, 1.0)
    with pytest.raises(SimulationError, match="controller returned"):
        closed_loop(model, x0, lambda t, x: np.zeros(5), 100.0, 0.05)


def test_derived_models_run_in_their_own_layout():
    import hexadyn as hd
    from hexadyn.simulation.hold import hold_state

    cyl = hd.BondGraphModel(hd.preset("hydraulic66"))
    x0, u0 = hold_state(cyl)
    u = np.array([0.02, -0.01, 0.015, 0.0, -0.02, 0.01])
    r = integrate(cyl, x0, u, (0.0, 0.05), rtol=1e-10, atol=1e-10)
    assert r.status == 0 and r.y.shape[1] == 27
    ref = hd.simulate(cyl, x0, u, 0.05, rtol=1e-10, atol=1e-10)
    assert np.max(np.abs(r.y[-1, :3] - ref.x[-1, :3])) < 1e-10
    np.testing.assert_allclose(
        r.y[-1, 25:], [ref.energy["input"][-1], ref.energy["dissipated"][-1]]
    )
    with pytest.raises(StateError, match="x_v_1 = 1.2"):
        integrate(cyl, x0, [1.2, 0, 0, 0, 0, 0], (0.0, 0.01))
    with pytest.raises(StateError, match="y0 must be 25 or 27"):
        integrate(cyl, x0[:19], u, (0.0, 0.01))
    # a closed loop holding the valves at the hold keeps the platform at rest
    run = closed_loop(cyl, x0, lambda t, x: u0, 1000.0, 0.01)
    assert run.status == 0 and run.x.shape == (11, 25)
    assert np.max(np.abs(run.x[:, 7:13])) < 1e-9
