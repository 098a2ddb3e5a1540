"""The compiled Radau5 (hexadyn.simulation.compiled_run) against scipy's solve_ivp (issue 10 "Checks").

* 2 s of each of the papers' four scenarios, or up to the stroke stop: the compiled run and
  solve_ivp (Radau with the exact Jacobian) agree to ≤ 1e-8 m at every one of 60 output
  times (both at rtol 1e-10, atol 1e-12, so that each is well inside the bound);
* the stroke stop: the same time (to 1e-9 s) and leg as solve_ivp's event location;
* the energy balance of the compiled run (integrated input and dissipation against the
  model's stored energy), in voltage and force mode.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import hexadyn as hd
from hexadyn.dynamics.leg_motion import rotation_from_quaternion
from hexadyn.errors import SimulationError, StateError
from hexadyn.simulation.scenarios import initial_state, scenario

pytest.importorskip("numba")

from hexadyn.dynamics.compiled import BackendError, compile_model  # noqa: E402
from hexadyn.simulation.compiled_run import integrate  # noqa: E402

RTOL, ATOL = 1e-10, 1e-12


@pytest.fixture(scope="module")
def fast():
    return compile_model(hd.BondGraphModel(hd.preset("yildiz2012")))


def scipy_run(fast, x0, u, t_end, mode=0, events=None):
    def fun(t, y):
        return fast.rhs_aug(y[:19], u, mode)

    jacf = fast.jacobian if mode == 0 else fast.jacobian_force

    def jac(t, y):
        J = np.zeros((21, 21))
        J[:19, :19] = jacf(t, y[:19], u)
        return J

    y0 = np.r_[x0, 0.0, 0.0]
    return solve_ivp(
        fun,
        (0.0, t_end),
        y0,
        method="Radau",
        jac=jac,
        rtol=RTOL,
        atol=ATOL,
        dense_output=True,
        events=events,
    )


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_compiled_radau_agrees_with_solve_ivp_over_2s(fast, n):
    x0 = initial_state(fast)
    u = np.array(scenario(n).voltages)
    stop = integrate(fast, x0, u, (0.0, 2.0))  # default: stop at the stroke
    t_end = stop.t[-1]
    assert stop.status in (0, 1)
    assert t_end > 1.7  # the scenarios reach a stroke end after ~1.8–1.96 s
    run = integrate(fast, x0, u, (0.0, t_end), rtol=RTOL, atol=ATOL, stroke=None)
    assert run.status == 0 and run.t[-1] == t_end
    ref = scipy_run(fast, x0, u, t_end)
    assert ref.success
    ts = np.linspace(0.0, t_end, 60)
    dev = max(np.max(np.abs(run(t)[:3] - ref.sol(t)[:3])) for t in ts)
    assert dev <= 1e-8, f"scenario {n}: max |Δt| = {dev:.3e} m"
    # the end points themselves (no interpolation)
    assert np.max(np.abs(run.y[-1, :3] - ref.y[:3, -1])) <= 1e-8


def test_stroke_stop_matches_solve_ivp_event(fast):
    x0 = initial_state(fast)
    u = np.array(scenario(2).voltages)
    plat = fast.platform
    lo, hi = plat.stroke[:, 0], plat.stroke[:, 1]
    R = rotation_from_quaternion

    def margin(t, y):
        L = plat.inverse_kinematics(hd.Pose(y[:3], R(y[3:7]))).lengths
        return float(np.min(np.minimum(L - lo, hi - L)))

    margin.terminal = True
    margin.direction = -1
    ref = scipy_run(fast, x0, u, 2.0, events=margin)
    te = ref.t_events[0][0]
    run = integrate(fast, x0, u, (0.0, 2.0), rtol=RTOL, atol=ATOL)
    assert run.status == 1 and run.message == "event"
    assert run.t[-1] == pytest.approx(te, abs=1e-9)
    L = plat.inverse_kinematics(hd.Pose(run.y[-1, :3], R(run.y[-1, 3:7]))).lengths
    k = int(np.argmax(L))
    assert run.event_leg == k + 1
    assert L[k] == pytest.approx(hi[k], abs=1e-9)


@pytest.mark.parametrize("mode", ["voltage", "force"])
def test_energy_balance_of_compiled_run(mode):
    """E_stored(t) − E_stored(0) = E_in − E_diss along the compiled run (damped preset)."""
    model = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    fast = compile_model(model)
    home = model.platform.home
    x0 = model.state(home, twist=[0.05, -0.04, 0.03, 0.01, 0.0, -0.01])
    if mode == "voltage":
        u = model.holding_voltages(home) + 0.2
    else:
        u = model.holding_forces(home) * 1.02
    run = integrate(fast, x0, u, (0.0, 1.0), mode=mode, rtol=RTOL, atol=ATOL)
    assert run.status == 0

    def stored(x):
        e = model.energy(x)
        return e.total if mode == "voltage" else e.kinetic + e.potential

    e0 = stored(run.y[0, :19])
    for y in run.y[1 :: max(1, len(run.t) // 10)]:
        d = stored(y[:19]) - e0
        e_in, e_diss = y[19], y[20]
        scale = max(abs(e_in), abs(e_diss), abs(d))
        assert abs(d - e_in + e_diss) <= 1e-7 * scale


def test_force_mode_agrees_with_solve_ivp(fast):
    x0 = initial_state(fast)
    F = fast.holding_forces(fast.platform.home) + np.array([0.3, 0, 0, 0, 0, 0.3])
    run = integrate(fast, x0, F, (0.0, 0.8), mode="force", rtol=RTOL, atol=ATOL, stroke=None)
    ref = scipy_run(fast, x0, F, 0.8, mode=1)
    assert np.max(np.abs(run.y[-1, :3] - ref.y[:3, -1])) <= 1e-8
    assert np.all(run.y[:, 13:19] == x0[13:19])  # currents frozen in force mode


def test_bad_arguments(fast):
    x0 = initial_state(fast)
    u = np.full(6, 3.4)
    with pytest.raises(StateError):
        integrate(fast, x0[:10], u, (0, 1))
    with pytest.raises(StateError):
        integrate(fast, x0, u[:3], (0, 1))
    with pytest.raises(SimulationError):
        integrate(fast, x0, u, (1, 0))
    with pytest.raises(SimulationError):
        integrate(fast, x0, u, (0, 1), mode="current")
    with pytest.raises(BackendError):
        integrate(compile_model(fast.model, backend="numpy"), x0, u, (0, 1))


def test_singular_start_is_reported_not_raised(fast):
    x = initial_state(fast)
    x[2] = float(fast.platform.base_points[0, 2])
    run = integrate(fast, x, np.zeros(6), (0.0, 0.1))
    assert run.status == 3 and run.rhs_status == 4  # SINGULAR_KL


def test_restarted_runs_equal_one_run(fast):
    """Runs continued period by period (as a fixed-rate loop does) equal one run: a
    regression test for the last step of a run (it must end on t1) and for reused
    Jacobians (Newton must measure its contraction before trusting it)."""
    x0 = initial_state(fast)
    u = np.full(6, 3.5)
    one = integrate(fast, x0, u, (0.0, 0.3), rtol=RTOL, atol=ATOL)
    y = one.y[0]
    for k in range(30):
        r = integrate(fast, y, u, (k * 0.01, (k + 1) * 0.01), rtol=RTOL, atol=ATOL)
        assert r.status == 0 and r.t[-1] == pytest.approx((k + 1) * 0.01, abs=1e-15)
        y = r.y[-1]
    assert np.max(np.abs(y[:3] - one.y[-1, :3])) <= 1e-10
    assert np.max(np.abs(y[19:] - one.y[-1, 19:])) <= 1e-9 * np.max(np.abs(one.y[-1, 19:]))


def test_closed_loop_equals_zero_order_hold_solve_ivp(fast):
    """A leg-length PD controller at 200 Hz (zero-order hold) against solve_ivp period by
    period with the same held inputs."""
    from hexadyn.dynamics.leg_motion import rotation_from_quaternion as Rq
    from hexadyn.simulation.compiled_run import closed_loop

    plat = fast.platform
    home = plat.home
    Vh = fast.holding_voltages(home)
    target = plat.inverse_kinematics(home).lengths + np.array([0.01, 0, 0, 0, 0, 0.01])

    def ctrl(t, x):
        pose = hd.Pose(x[:3], Rq(x[3:7]))
        L = plat.inverse_kinematics(pose).lengths
        return Vh + 200.0 * (target - L) - 20.0 * (plat.jacobian(pose) @ x[7:13])

    x0 = fast.state(home)
    rate, T = 200.0, 0.4
    run = closed_loop(fast, x0, ctrl, rate, T, rtol=RTOL, atol=ATOL)
    assert run.status == 0 and run.t[-1] == pytest.approx(T) and run.u.shape == (80, 6)
    y = np.r_[x0, 0.0, 0.0]
    for k in range(80):
        u = ctrl(k / rate, y[:19])
        assert np.array_equal(u, run.u[k]) or np.max(np.abs(u - run.u[k])) <= 1e-9
        ref = scipy_run(fast, y[:19], u, 1 / rate)
        y = np.r_[ref.y[:19, -1], y[19:] + ref.y[19:, -1]]
    assert np.max(np.abs(run.x[-1, :3] - y[:3])) <= 1e-9
    assert np.max(np.abs(run.energy[-1] - y[19:])) <= 1e-8 * np.max(np.abs(y[19:]))
    # it tracks: legs 1 and 6 extended by 10 mm
    L = plat.inverse_kinematics(hd.Pose(run.x[-1, :3], Rq(run.x[-1, 3:7]))).lengths
    assert np.max(np.abs(L - target)) < 2e-3
