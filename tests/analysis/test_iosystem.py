"""The nonlinear plant as a python-control system (hexadyn.analysis.iosystem)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.analysis.iosystem import IOSYSTEM_OUTPUT_NAMES, to_iosystem
from hexadyn.dynamics.state import STATE_NAMES
from hexadyn.errors import ParameterError

control = pytest.importorskip("control")

RADAU = dict(solve_ivp_method="Radau", solve_ivp_kwargs=dict(rtol=1e-10, atol=1e-12))


def test_signal_names_follow_the_state_layout_and_the_csv_columns(model):
    sys_ = to_iosystem(model)
    assert isinstance(sys_, control.NonlinearIOSystem) and sys_.isctime()
    assert sys_.state_labels == list(STATE_NAMES)
    assert sys_.input_labels == [f"V{k}" for k in range(1, 7)]
    assert sys_.output_labels == list(IOSYSTEM_OUTPUT_NAMES)
    res_columns = set(
        hd.simulate(model, model.state(model.platform.home), np.zeros(6), 1e-3).columns()
    )
    assert set(IOSYSTEM_OUTPUT_NAMES) <= res_columns
    force = to_iosystem(model, inputs="force", state_outputs=True)
    assert force.input_labels == [f"F{k}" for k in range(1, 7)]
    assert force.output_labels == [*IOSYSTEM_OUTPUT_NAMES, *STATE_NAMES]


def test_outputs_at_home_are_pose_leg_lengths_and_holding_currents(model):
    home = model.platform.home
    x = model.state(home)
    y = to_iosystem(model).output(0.0, x, model.holding_voltages(home))
    np.testing.assert_allclose(y[0:3], home.position, atol=1e-15)
    np.testing.assert_allclose(y[3:6], home.angles("xyz"), atol=1e-15)
    np.testing.assert_allclose(y[6:12], model.platform.actuator_coordinates(home), atol=1e-15)
    np.testing.assert_allclose(y[12:18], model.holding_currents(home), rtol=1e-15)


def test_force_mode_is_backed_by_rhs_force(model):
    home = model.platform.home
    x = model.state(home, twist=[0.01, -0.02, 0.03, 0.001, 0.002, -0.003])
    F = model.holding_forces(home) + np.arange(6.0)
    sys_ = to_iosystem(model, inputs="force")
    np.testing.assert_array_equal(sys_.dynamics(0.0, x, F), model.rhs_force(0.0, x, F))


def test_unknown_input_mode_is_a_parameter_error(model):
    with pytest.raises(ParameterError, match="voltage"):
        to_iosystem(model, inputs="current")


def test_input_output_response_matches_simulate_under_scenario_2(model):
    x0 = model.state(model.platform.home)
    v = hd.scenario(2).voltages
    T = np.linspace(0.0, 1.0, 101)
    resp = control.input_output_response(
        to_iosystem(model), T, np.tile(v[:, None], (1, T.size)), x0, **RADAU
    )
    sim = hd.simulate(model, x0, v, 1.0, t_eval=T, rtol=1e-10, atol=1e-12)
    np.testing.assert_array_equal(sim.t, T)
    assert np.ptp(sim.pose[:, 2]) > 5e-3  # the platform moves (dz(1 s) ≈ 10 mm)
    np.testing.assert_allclose(resp.outputs[0:3].T, sim.pose[:, :3], rtol=0, atol=1e-8)
    np.testing.assert_allclose(resp.outputs[3:6].T, sim.pose[:, 3:], rtol=0, atol=1e-8)
    np.testing.assert_allclose(resp.outputs[6:12].T, sim.leg_lengths, rtol=0, atol=1e-8)
    np.testing.assert_allclose(resp.outputs[12:18].T, sim.currents, rtol=0, atol=1e-6)


def test_linearize_has_the_statespace_poles_plus_the_quaternion_norm_zero(model):
    # The iosystem's state is the model's 19-entry state with a quaternion; to_statespace
    # uses 18 minimal coordinates (a rotation vector instead). The quaternion's norm is a
    # direction the dynamics ignore (R from q/|q|, q̇ linear in q), so the 19-state Jacobian
    # has the 18 poles of the minimal one plus an eigenvalue 0. python-control linearises by
    # forward differences: eps = 1e-8 keeps the truncation error of the slowest poles
    # (|λ| ≈ 0.12 /s) below 1e-7 relative (eps = 1e-6, the default, gives 4e-6).
    home = model.platform.home
    x0, u0 = model.state(home), model.holding_voltages(home)
    lin = to_iosystem(model).linearize(x0, u0, eps=1e-8)
    minimal = hd.to_statespace(model, home)
    ev19 = list(np.linalg.eigvals(lin.A))
    for lam in np.linalg.eigvals(minimal.A):
        k = int(np.argmin(np.abs(np.asarray(ev19) - lam)))
        assert abs(ev19[k] - lam) <= 1e-6 * abs(lam), (lam, ev19[k])
        ev19.pop(k)
    assert len(ev19) == 1 and abs(ev19[0]) < 1e-6
    # the voltages drive the currents alone: B of both is [0; I/La] in the current rows
    np.testing.assert_allclose(lin.B[13:], minimal.B[12:], rtol=1e-6)
    np.testing.assert_array_equal(lin.B[:13], 0.0)


def _minimal_coordinates(x_eq: np.ndarray) -> np.ndarray:
    """M (18, 19): the 18 minimal deviations [dt, dphi, ω, v, di] of to_statespace from the
    19-state deviation x − x_eq, to first order; dphi = 2 vec(q ⊗ q₀*) (base frame)."""
    w0, v0 = x_eq[3], x_eq[4:7]
    cross = np.array([[0.0, -v0[2], v0[1]], [v0[2], 0.0, -v0[0]], [-v0[1], v0[0], 0.0]])
    M = np.zeros((18, 19))
    M[0:3, 0:3] = np.eye(3)
    M[3:6, 3] = -2.0 * v0
    M[3:6, 4:7] = 2.0 * (w0 * np.eye(3) + cross)
    M[6:18, 7:19] = np.eye(12)
    return M


def test_interconnected_lqr_holds_the_open_loop_unstable_platform(model):
    home = model.platform.home
    x_eq, u_eq = model.state(home), model.holding_voltages(home)
    minimal = hd.to_statespace(model, home)
    assert np.max(minimal.poles().real) > 1.0  # open-loop unstable
    Q = np.diag([1e6] * 6 + [1e2] * 6 + [1e-2] * 6)
    K, _, cl_poles = control.lqr(minimal, Q, np.eye(6))
    assert np.max(cl_poles.real) < -1.0
    gain = K @ _minimal_coordinates(x_eq)
    lqr = control.nlsys(
        None,
        lambda t, _, x, p: u_eq - gain @ (x - x_eq),
        inputs=list(STATE_NAMES),
        outputs=[f"V{k}" for k in range(1, 7)],
        name="lqr",
    )
    plant = to_iosystem(model, state_outputs=True)
    loop = control.interconnect(
        [plant, lqr],
        inplist=[],
        outlist=["x", "y", "z"],
        outputs=["x", "y", "z"],
        check_unused=False,
    )
    x0 = x_eq.copy()
    x0[0] += 1e-3  # 1 mm sideways
    T = np.linspace(0.0, 1.0, 101)
    tol = dict(solve_ivp_method="Radau", solve_ivp_kwargs=dict(rtol=1e-8, atol=1e-10))
    closed = control.input_output_response(loop, T, 0.0, x0, **tol)
    dev = np.linalg.norm(closed.outputs.T - x_eq[:3], axis=1)
    assert dev.max() <= 1e-3 + 1e-12 and dev[-1] < 1e-6
    U = np.tile(u_eq[:, None], (1, T.size))
    opened = control.input_output_response(plant, T, U, x0, **tol)
    assert np.linalg.norm(opened.outputs[0:3].T - x_eq[:3], axis=1).max() > 1e-2


def test_iosystem_of_a_hydraulic_rig_uses_the_derived_equations():
    m = hd.BondGraphModel(hd.preset("hydraulic66"))
    from hexadyn.simulation.derived_problem import derived_of
    from hexadyn.simulation.hold import hold_state

    x, u = hold_state(m, m.platform.home)
    sys = to_iosystem(m)
    assert sys.nstates == 25 and sys.state_labels[13] == "p_a_1"
    assert sys.input_labels[0] == "x_v_1" and sys.output_labels[12] == "p_a_1"
    dx = sys.dynamics(0.0, x, u)
    np.testing.assert_allclose(dx, derived_of(m).rhs(0.0, x, u), rtol=0, atol=0)
    y = sys.output(0.0, x, u)
    np.testing.assert_allclose(y[12:], x[13:])
    full = to_iosystem(m, state_outputs=True)
    assert full.noutputs == 24 + 13
    with pytest.raises(ParameterError, match="hydraulic"):
        to_iosystem(m, inputs="force")
