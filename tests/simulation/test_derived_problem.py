"""Runs of the derived equations (hexadyn.simulation.derived_problem) through hd.simulate:
the compiled problem against the DerivedModel and finite differences, the ball screw
against the equivalent linear motor, the power balance of every actuator type, the state
layout in results and CSV, and the up-front errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.actuators import BallScrew, LinearDCMotor, SeriesCompliance
from hexadyn.errors import StateError
from hexadyn.simulation import derived_problem as dp
from hexadyn.simulation.hold import hold_state
from hexadyn.simulation.inputs import TimeSeries


@pytest.fixture(scope="module")
def screw_model():
    return hd.BondGraphModel(hd.preset("yildiz2012_ballscrew"))


@pytest.fixture(scope="module")
def cylinder_model():
    return hd.BondGraphModel(hd.preset("hydraulic66"))


def _random_state(model, rng):
    d = dp.derived_of(model)
    x, _ = hold_state(model)
    x = x.copy()
    x[7:13] = rng.normal(0.0, 0.05, 6)
    x[13:] *= 1.0 + rng.normal(0.0, 0.05, d.n_state - 13)
    x[13:] += rng.normal(0.0, 0.1, d.n_state - 13)
    return d, x


@pytest.mark.pure_python
@pytest.mark.parametrize("which", ["screw_model", "cylinder_model"])
def test_compiled_problem_is_the_derived_model_and_its_jacobian_the_derivative(which, request):
    model = request.getfixturevalue(which)
    rng = np.random.default_rng(7)
    d, x = _random_state(model, rng)
    u = rng.uniform(-0.5, 0.5, 6)
    data = dp.pack(d, model.platform, stroke=model.platform.stroke)
    data[4:10] = u  # the constant input piece (problem_data.PIECE_VA)
    n = d.n_state
    y = np.concatenate([x, [0.3, 0.1]])
    dy = np.empty(n + 2)
    assert dp.derived_rhs(0.0, y, data, dy) == 0
    np.testing.assert_array_equal(dy[:n], d.rhs(0.0, x, u))
    _, p_src, p_diss, dEdt = d.energy_rate(x, u)
    # (energy_rate evaluates them on the complex-step point: equal to round-off)
    np.testing.assert_allclose(dy[n:], [p_src, p_diss], rtol=1e-14)
    assert abs(dEdt - (p_src - p_diss)) <= 1e-9 * (abs(p_src) + p_diss)
    J = np.zeros((n + 2, n + 2))
    assert dp.derived_jacobian(0.0, y, data, J) == 0
    assert not J[:, n:].any()  # the energy states feed nothing back
    # central differences, step relative to each state's size (the energy rows too)
    fd = np.empty((n + 2, n))
    for j in range(n):
        h = 1e-6 * max(1.0, abs(x[j]))
        yp, ym = y.copy(), y.copy()
        yp[j] += h
        ym[j] -= h
        fp, fm = np.empty(n + 2), np.empty(n + 2)
        dp.derived_rhs(0.0, yp, data, fp)
        dp.derived_rhs(0.0, ym, data, fm)
        fd[:, j] = (fp - fm) / (2 * h)
    scale = np.abs(J[:, :n]).max(axis=1, keepdims=True) + 1e-300
    assert np.max(np.abs(J[:, :n] - fd) / scale) < 1e-6
    assert np.abs(J[n:, :n]).max() > 0  # the power rows are there


def test_ballscrew_run_equals_the_equivalent_linear_motor(screw_model):
    screw = screw_model.actuator
    n = 2 * math.pi * screw.gear_ratio / screw.lead
    p = screw_model.params
    lin = hd.BondGraphModel(
        screw_model.platform,
        actuator=LinearDCMotor(screw.La, screw.Ra, screw.Km * n),
        m_u=p.m_u + screw.rotor_inertia * n * n,
    )
    x0 = lin.state(lin.platform.home)
    u = hd.Step(0.05, [3.4, 3.5, 3.3, 3.6, 3.2, 3.4], [3.8, 3.0, 3.9, 3.1, 3.7, 3.3])
    kw = {"n_points": 31, "rtol": 1e-10, "atol": 1e-12}
    a = hd.simulate(screw_model, x0, u, 0.3, **kw)
    b = hd.simulate(lin, x0, u, 0.3, **kw)
    assert a.success and b.success, (a.message, b.message)
    assert a.state_names == b.state_names == lin.state_names
    assert np.ptp(a.leg_lengths) > 1e-3  # it moved
    assert np.max(np.abs(a.leg_lengths - b.leg_lengths)) < 1e-9  # m
    assert np.max(np.abs(a.currents - b.currents)) < 1e-7  # A
    assert abs(a.energy["input"][-1] - b.energy["input"][-1]) < 1e-7 * b.energy["input"][-1]


SCREW = BallScrew(lead=0.005, rotor_inertia=1e-6, Km=0.0087535, Ra=10.0, La=0.0015, viscous=1e-5)


@pytest.mark.parametrize(
    "kind, inputs",
    [
        ("ballscrew", [3.5, 3.7, 3.2, 3.6, 3.3, 3.9]),
        ("hydraulic", [0.02, -0.01, 0.015, 0.0, -0.02, 0.01]),
        ("compliant ballscrew", [3.5, 3.7, 3.2, 3.6, 3.3, 3.9]),
        ("compliant linear-dc", [3.5, 3.7, 3.2, 3.6, 3.3, 3.9]),
    ],
)
def test_power_balance_of_runs_of_every_actuator(kind, inputs, screw_model, cylinder_model):
    if kind == "ballscrew":
        model = screw_model.with_actuator(SCREW)
    elif kind == "hydraulic":
        model = cylinder_model
    elif kind == "compliant ballscrew":
        model = screw_model.with_actuator(SeriesCompliance(2e5, 20.0, SCREW))
    else:
        p = screw_model.params
        model = screw_model.with_actuator(
            SeriesCompliance(2e5, 20.0, LinearDCMotor(p.La, p.Ra, p.Kt))
        )
    x0, _ = hold_state(model)
    res = hd.simulate(model, x0, inputs, 0.1, n_points=11)
    assert res.success, res.message
    assert res.x.shape == (11, len(model.state_names))
    assert res.state_names == model.state_names
    # E(t) − E(0) = ∫ (P_sources − P_dissipated) dt along the run
    throughput = abs(res.energy["input"][-1]) + res.energy["dissipated"][-1]
    assert throughput > 1e-3
    assert np.max(np.abs(res.energy_residual())) < 1e-8 * throughput


def test_scipy_radau_and_a_callable_input_agree_with_the_compiled_path(cylinder_model):
    x0, _ = hold_state(cylinder_model)
    u = [0.02, -0.01, 0.015, 0.0, -0.02, 0.01]
    kw = {"n_points": 6, "rtol": 1e-9, "atol": 1e-9}
    a = hd.simulate(cylinder_model, x0, u, 0.05, **kw)
    b = hd.simulate(cylinder_model, x0, u, 0.05, method="Radau", **kw)
    c = hd.simulate(cylinder_model, x0, lambda t, x: np.array(u), 0.05, **kw)
    assert a.success and b.success and c.success
    for r in (b, c):
        assert np.max(np.abs(r.leg_lengths - a.leg_lengths)) < 1e-8
        assert np.max(np.abs(r.per_leg("p_a") - a.per_leg("p_a"))) < 1e-5 * 1e7


def test_results_and_csv_name_the_actuator_states(cylinder_model, tmp_path):
    x0, _ = hold_state(cylinder_model)
    u = [0.01] * 6
    res = hd.simulate(cylinder_model, x0, u, 0.02, n_points=5)
    assert res.currents is None and res.voltages is None
    assert res.input_names == tuple(f"x_v_{i}" for i in range(1, 7))
    assert res.actuator_state_names == cylinder_model.state_names[13:]
    np.testing.assert_array_equal(res.per_leg("p_b")[:, 2], res.state("p_b_3"))
    with pytest.raises(KeyError, match="no state 'i_1'"):
        res.state("i_1")
    path = res.to_csv(tmp_path / "run.csv")
    header = path.read_text().splitlines()[0].split(",")
    assert header[:7] == ["t", "x", "y", "z", "A_x", "A_y", "A_z"]
    for name in (*cylinder_model.state_names[13:], *res.input_names, "F1", "E_stored", "P_input"):
        assert name in header
    assert "i1" not in header and "E_kinetic" not in header
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_array_equal(data[:, header.index("p_a_2")], res.state("p_a_2"))
    # the file drives a run again: its valve columns are an input series
    series = TimeSeries.from_csv(path)
    np.testing.assert_array_equal(series.values, res.inputs)
    assert "final actuator states: p_a_1 =" in res.summary()


def test_result_plot_shows_the_actuator_quantities(screw_model, cylinder_model):
    x0, _ = hold_state(cylinder_model)
    res = hd.simulate(cylinder_model, x0, [0.01] * 6, 0.02, n_points=5)
    labels = [ax.get_ylabel() for ax in res.plot().get_axes()]
    assert "chamber pressure (MPa)" in labels and "valve command (1)" in labels
    model = screw_model.with_actuator(SeriesCompliance(2e5, 20.0, SCREW))
    x0, u0 = hold_state(model)
    res = hd.simulate(model, x0, u0, 0.01, n_points=3)
    labels = [ax.get_ylabel() for ax in res.plot().get_axes()]
    for lab in ("current (A)", "motor speed (rad/s)", "spring force (N)", "voltage (V)"):
        assert lab in labels


def test_bad_inputs_are_refused_up_front(cylinder_model):
    x0, _ = hold_state(cylinder_model)
    with pytest.raises(StateError, match="x0 must have 25 entries"):
        hd.simulate(
            cylinder_model, cylinder_model.state(cylinder_model.platform.home), [0] * 6, 0.1
        )
    with pytest.raises(StateError, match=r"valve command x_v_2 = 1\.5 .* outside \[-1, 1\]"):
        hd.simulate(cylinder_model, x0, [0, 1.5, 0, 0, 0, 0], 0.1)
    with pytest.raises(StateError, match="must have six entries"):
        hd.simulate(cylinder_model, x0, [0.0] * 5, 0.1)


def test_force_mode_drives_the_ports_in_the_compiled_layout(cylinder_model):
    home = cylinder_model.platform.home
    F = cylinder_model.holding_forces(home)
    res = hd.simulate(cylinder_model, cylinder_model.state(home), F, 0.05, mode="force")
    assert res.success and res.x.shape[1] == 19
    assert np.max(np.abs(res.leg_rates)) < 1e-9


def test_fixed_step_radau5_runs_the_derived_equations(screw_model):
    x0, u0 = hold_state(screw_model)
    u = u0 + [0.4, -0.4, 0.4, -0.4, 0.4, -0.4]
    a = hd.simulate(screw_model, x0, u, 0.02, fixed_step=1e-4, n_points=5)
    b = hd.simulate(screw_model, x0, u, 0.02, rtol=1e-10, atol=1e-12, n_points=5)
    assert a.success and b.success and "fixed-step radau5" in a.method
    assert np.max(np.abs(a.leg_lengths - b.leg_lengths)) < 1e-9
    assert np.max(np.abs(a.currents - b.currents)) < 1e-6


def test_leg_forces_are_the_actuator_forces_on_the_legs(screw_model, cylinder_model):
    # cylinder: F = A_a p_a − A_b p_b on the piston (the leg's m_u)
    cyl = cylinder_model.actuator
    x0, _ = hold_state(cylinder_model)
    u = [0.05, -0.03, 0.02, 0.04, -0.05, 0.01]
    res = hd.simulate(cylinder_model, x0, u, 0.05, n_points=11)
    F = cyl.piston_area_a * res.per_leg("p_a") - cyl.piston_area_b * res.per_leg("p_b")
    assert np.ptp(F) > 100.0  # N: the pressures moved
    assert np.max(np.abs(res.leg_forces - F)) < 1e-8 * np.max(np.abs(F))
    # compliant ball screw: F = F_s + c δ̇, δ̇ = ω_m/n − L̇ (the spring-damper on the leg)
    k, c = 2e5, 20.0
    model = screw_model.with_actuator(SeriesCompliance(k, c, SCREW))
    x0, u0 = hold_state(model)
    res = hd.simulate(model, x0, u0 + 0.5, 0.05, n_points=11)
    n = 2 * math.pi / SCREW.lead
    F = res.per_leg("F_s") + c * (res.per_leg("omega_m") / n - res.leg_rates)
    assert np.ptp(F) > 0.01
    assert np.max(np.abs(res.leg_forces - F)) < 1e-8 * np.max(np.abs(F))
    # behind a compliance the linear motor carries the leg's axial mass: no port force
    p = screw_model.params
    soft = screw_model.with_actuator(SeriesCompliance(k, c, LinearDCMotor(p.La, p.Ra, p.Kt)))
    x0, u0 = hold_state(soft)
    assert hd.simulate(soft, x0, u0, 0.01, n_points=3).leg_forces is None
