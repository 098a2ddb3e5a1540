"""hexadyn.simulate (hexadyn.simulation.driver): the reference numbers, the default compiled
path against scipy's Radau, every scipy method by name, power balance, force mode,
symmetry, input schedules, failures reported in the result, bad arguments raised up front."""

from __future__ import annotations

import importlib
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

import hexadyn as hd
from hexadyn.errors import ParameterError, SimulationError, StateError, WorkspaceError
from hexadyn.simulation.driver import MAX_OUTPUT_SAMPLES, simulate
from hexadyn.simulation.inputs import Constant, Step
from hexadyn.simulation.scenarios import MIRROR_Y, initial_state, mirror_y, run_scenario, scenario

KW = dict(rtol=1e-10, atol=1e-12)


@pytest.fixture(scope="module")
def x0(model):
    return initial_state(model)


@pytest.fixture(scope="module")
def s1(model):
    """Scenario 1 on yildiz2012 until the stroke stop (≈ 1.8 s), default path."""
    return run_scenario(model, 1, 3.0)


class Delegating:
    """A duck-typed model: everything from the papers' model (evaluated from Python)."""

    def __init__(self, m):
        self._m = m

    def __getattr__(self, name):
        return getattr(self._m, name)


# ------------------------------------------------------------------ reference values
@pytest.mark.parametrize("method", ["compiled", "Radau"])
def test_scenario1_rise(model, x0, method):
    """dz(1 s) = 30.1209 mm for scenario 1 from home, on every path."""
    res = simulate(model, x0, scenario(1).inputs, 1.0, method=method)
    assert res.status == 0 and res.success and res.t[-1] == 1.0
    assert abs(1e3 * (res.pose[-1, 2] - 0.4) - 30.1209) < 5e-5


def test_scenario1_symmetric_stop_at_the_stroke(s1):
    assert s1.method.startswith("compiled Radau IIA")
    ev = s1.stop_event
    assert s1.status == 1 and ev.kind == "stroke_max" and ev.legs == (1, 2, 3, 4, 5, 6)
    assert f"{ev.time:.6f}" == "1.797789"
    assert s1.message.endswith("stroke maximum 0.45 m at t = 1.797789 s")
    np.testing.assert_allclose(s1.leg_lengths[-1], 0.45, atol=1e-9)
    assert np.all(s1.leg_lengths <= 0.45 + 1e-9)
    # symmetry: x, y and all three angles stay ≤ 1e-9 up to the stroke stop; legs equal
    assert np.max(np.abs(s1.pose[:, [0, 1, 3, 4, 5]])) <= 1e-9
    assert np.ptp(s1.leg_lengths, axis=1).max() <= 1e-9


def test_default_path_within_1e8_m_of_radau(damped):
    """The default (compiled) path on 2 s of scenario 2, yildiz2012_damped, against scipy's
    Radau at rtol 1e-11: ≤ 1e-8 m at 201 output times."""
    x0 = initial_state(damped)
    grid = np.linspace(0.0, 2.0, 201)
    ref = simulate(damped, x0, scenario(2).voltages, 2.0, method="Radau", rtol=1e-11,
                   atol=1e-13, t_eval=grid)  # fmt: skip
    res = simulate(damped, x0, scenario(2).voltages, 2.0, t_eval=grid)
    assert res.status == ref.status == 0 and "compiled" in res.method
    assert np.max(np.abs(res.position - ref.position)) <= 1e-8
    assert np.max(np.abs(res.leg_lengths - ref.leg_lengths)) <= 1e-8


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_compiled_agrees_with_radau_up_to_the_stop(model, x0, n):
    """Both at rtol 1e-10 (their agreement, not their truncation errors): ≤ 1e-8 m on a
    common grid up to the stroke stop; the power balance of both."""
    u = scenario(n).inputs
    t_end = simulate(model, x0, u, 2.0, **KW).stop_event.time
    grid = np.linspace(0.0, t_end, 41)
    kw = dict(KW, t_eval=grid, stop_at_stroke=False)
    r = simulate(model, x0, u, (0.0, t_end), method="Radau", **kw)
    c = simulate(model, x0, u, (0.0, t_end), **kw)
    np.testing.assert_array_equal(c.t, grid)
    assert np.max(np.abs(c.position - r.position)) <= 1e-8
    assert c.energy_balance() <= 1e-8 and r.energy_balance() <= 1e-8


@pytest.mark.parametrize("method", ["BDF", "LSODA", "RK45", "RK23", "DOP853"])
def test_every_solve_ivp_method_by_name(model, x0, method):
    t_eval = np.linspace(0.0, 0.1, 6)
    ref = simulate(model, x0, [3.662] * 6, 0.1, t_eval=t_eval)
    res = simulate(model, x0, [3.662] * 6, 0.1, method=method, t_eval=t_eval)
    assert res.status == 0 and res.method.startswith(method)
    assert np.max(np.abs(res.leg_lengths - ref.leg_lengths)) <= 1e-7
    assert res.energy_balance() <= 1e-6


def test_t_eval_samples_are_the_step_polynomials(model, x0):
    """Output times between steps come from the step's collocation polynomial, output
    times at step ends are the steps themselves (bitwise)."""
    u = scenario(3).inputs
    steps = simulate(model, x0, u, 0.5)
    grid = np.unique(np.r_[np.linspace(0.0, 0.5, 26), steps.t[5:8]])
    samp = simulate(model, x0, u, 0.5, t_eval=grid)
    for k in (5, 6, 7):
        j = int(np.flatnonzero(samp.t == steps.t[k])[0])
        np.testing.assert_array_equal(samp.x[j], steps.x[k])
    ref = simulate(model, x0, u, 0.5, method="Radau", t_eval=grid)
    assert np.max(np.abs(samp.position - ref.position)) <= 1e-8


# ------------------------------------------------------------------ energy
@pytest.mark.parametrize(("n", "method"), [(1, "compiled"), (2, "compiled"), (3, "compiled"),
                                           (4, "compiled"), (2, "Radau")])  # fmt: skip
def test_power_balance_along_each_scenario(model, n, method):
    """Energy in = dissipation + stored change, ≤ 1e-8 relative, to the stroke stop; the
    energy states are ∫P dt (trapezoid on the output grid, independent)."""
    res = run_scenario(model, n, 3.0, n_points=301, method=method)
    assert res.status == 1
    e = res.energy
    scale = np.maximum.reduce(
        [np.abs(e["input"]), np.abs(e["dissipated"]), np.abs(e["stored"] - e["stored"][0])]
    )
    assert (np.abs(res.energy_residual()[1:]) / scale[1:]).max() <= 1e-8
    assert res.energy_balance() <= 8.9e-10
    for key, pk in (("input", "input"), ("dissipated", "dissipation")):
        trap = cumulative_trapezoid(res.power[pk], res.t, initial=0.0)
        assert np.max(np.abs(trap - e[key])) <= 1e-3 * e[key][-1]


def test_power_balance_catches_a_wrong_model(model, x0):
    """A duck-typed model whose power report is 0.1 % off fails the balance."""

    class Wrong(Delegating):
        def power(self, x, u):
            p = self._m.power(x, u)
            return {
                "input": 1.001 * p.input,
                "resistive": p.resistive,
                "friction": p.friction,
                "dissipation": p.dissipation,
            }

    res = simulate(Wrong(model), x0, [3.662] * 6, 0.2)
    assert res.method.startswith("Radau")  # not the papers' kernels: scipy's Radau
    assert res.energy_balance() > 1e-4


def test_duck_typed_model_runs_on_radau_and_agrees(model, x0):
    t_eval = np.linspace(0.0, 0.5, 11)
    a = simulate(model, x0, scenario(2).inputs, 0.5, t_eval=t_eval, **KW)
    b = simulate(Delegating(model), x0, scenario(2).inputs, 0.5, t_eval=t_eval, **KW)
    assert b.method.startswith("Radau") and a.method.startswith("compiled")
    assert np.max(np.abs(a.leg_lengths - b.leg_lengths)) <= 1e-9
    assert b.energy_balance() <= 1e-8


def test_energies_and_powers_equal_the_model(model, x0):
    res = simulate(model, x0, scenario(4).inputs, 0.3, n_points=7)
    for k in range(len(res.t)):
        e = model.energy(res.x[k])
        p = model.power(res.x[k], res.inputs[k])
        assert res.energy["kinetic"][k] == pytest.approx(e.kinetic, rel=1e-12, abs=1e-300)
        assert res.energy["potential"][k] == pytest.approx(e.potential, rel=1e-13)
        assert res.energy["magnetic"][k] == pytest.approx(e.magnetic, rel=1e-13)
        assert res.power["input"][k] == pytest.approx(p.input, rel=1e-13)
        assert res.power["dissipation"][k] == pytest.approx(p.dissipation, rel=1e-12)


@pytest.mark.parametrize("method", ["compiled", "Radau"])
def test_force_mode_holds_lifts_and_balances(model, x0, method):
    F = model.holding_forces(model.platform.home)
    res = simulate(model, x0, F, 0.3, mode="force", n_points=31, method=method)
    assert res.status == 0 and res.mode == "force" and res.voltages is None
    assert np.max(np.abs(res.pose[:, :3] - [0, 0, 0.4])) < 1e-9
    np.testing.assert_allclose(res.leg_forces, np.tile(F, (31, 1)))
    lift = simulate(model, x0, F * 1.05, 0.2, mode="force", n_points=5, method=method)
    assert lift.pose[-1, 2] > 0.4 + 1e-4 and lift.energy_balance() <= 1e-8
    assert np.all(lift.x[:, 13:19] == x0[13:19])  # currents frozen
    for k in range(len(lift.t)):
        p = model.power(lift.x[k], np.zeros(6))
        assert lift.power["friction"][k] == pytest.approx(p.friction, rel=1e-12, abs=1e-300)
        assert lift.power["input"][k] == pytest.approx(
            lift.inputs[k] @ lift.leg_rates[k], rel=1e-12, abs=1e-300
        )
        assert lift.power["resistive"][k] == 0.0


# ------------------------------------------------------------------ symmetry
def test_scenario3_mirrors_scenario2(model):
    """S3 = S2 mirrored y → −y: y, A_x, A_z flip; legs 1..6 → 2, 1, 6, 5, 4, 3."""
    r2 = run_scenario(model, 2, 1.5, n_points=151)
    r3 = run_scenario(model, 3, 1.5, n_points=151)
    assert r2.status == 0 and r3.status == 0
    np.testing.assert_array_equal(r2.t, r3.t)
    pose_m, legs_m = mirror_y(r2.pose, r2.leg_lengths)
    assert np.max(np.abs(pose_m - r3.pose)) <= 1e-9
    assert np.max(np.abs(legs_m - r3.leg_lengths)) <= 1e-9
    perm = [k - 1 for k in MIRROR_Y]
    assert np.max(np.abs(r2.currents[:, perm] - r3.currents)) <= 1e-9
    assert np.max(np.abs(r2.pose[:, 3])) > 0.05  # a real tilt


def test_scenario4_is_its_own_mirror(model):
    res = run_scenario(model, 4, 1.2)
    assert np.max(np.abs(res.pose[:, [1, 3, 5]])) <= 1e-9
    assert np.max(np.abs(res.pose[:, 4])) > 0.05


# ------------------------------------------------------------------ input schedules
@pytest.mark.parametrize("method", ["compiled", "Radau"])
def test_step_schedule_restarts_at_its_breakpoint(model, x0, method):
    hold = model.holding_voltages(model.platform.home)
    step = Step(0.1, hold, np.full(6, 3.662))
    res = simulate(model, x0, step, 0.3, method=method)
    a = simulate(model, x0, hold, 0.1, method=method)
    b = simulate(model, a.x[-1], [3.662] * 6, (0.1, 0.3), method=method)
    k = int(np.flatnonzero(res.t == 0.1)[0])  # the run stops exactly at the step
    np.testing.assert_array_equal(res.x[k], a.x[-1])
    np.testing.assert_allclose(res.x[-1], b.x[-1], rtol=0, atol=1e-9)
    assert np.max(np.abs(res.pose[res.t <= 0.1, 2] - 0.4)) < 1e-12  # held before the step


def test_step_then_stroke_stop_matches_radau(model, x0):
    hold = model.holding_voltages(model.platform.home)
    u = Step(0.3, hold, scenario(4).voltages)
    ref = simulate(model, x0, u, 2.5, method="Radau", **KW)
    comp = simulate(model, x0, u, 2.5, **KW)
    assert ref.status == comp.status == 1
    # legs 4 and 5 reach the limit together (the mirror symmetry): both are named
    assert (comp.events[-1].kind, comp.events[-1].legs) == ("stroke_max", (4, 5))
    assert ref.events[-1].legs == (4, 5)
    assert comp.t[-1] == pytest.approx(ref.t[-1], abs=1e-8)
    assert np.max(np.abs(comp.x[-1, :3] - ref.x[-1, :3])) <= 1e-8


def test_ramp_and_time_series_run_compiled_and_agree_with_radau(model, x0):
    hold = model.holding_voltages(model.platform.home)
    ramp = hd.Ramp(0.05, 0.25, hold, hold + 0.3)
    rng = np.random.default_rng(2)
    series = hd.TimeSeries(np.linspace(0.0, 0.3, 7), hold + 0.2 * rng.random((7, 6)))
    grid = np.linspace(0.0, 0.3, 16)
    for u in (ramp, series):
        c = simulate(model, x0, u, 0.3, t_eval=grid, **KW)
        r = simulate(model, x0, u, 0.3, t_eval=grid, method="Radau", **KW)
        assert c.method.startswith("compiled")
        assert np.max(np.abs(c.x[:, :13] - r.x[:, :13])) <= 1e-9
        np.testing.assert_allclose(c.inputs, r.inputs)


def test_callable_input_feedback_runs_on_radau(model, x0):
    """u(t, x): a proportional height hold keeps z near 0.4 m (scipy's Radau)."""
    hold = model.holding_voltages(model.platform.home)

    def u(t, x):
        return hold + 200.0 * (0.4 - x[2]) - 20.0 * x[12]

    res = simulate(model, x0, u, 0.3)
    assert res.status == 0 and res.method.startswith("Radau")
    assert np.max(np.abs(res.pose[:, 2] - 0.4)) < 1e-9


def test_csv_input_round_trip(model, x0, tmp_path):
    res = simulate(model, x0, scenario(2).inputs, 0.2, n_points=21)
    path = res.to_csv(tmp_path / "run.csv")
    again = simulate(model, x0, str(path), 0.2, n_points=21)  # t, V1..V6 as inputs
    np.testing.assert_allclose(again.x, res.x, atol=1e-12)


def test_progress_bar_runs(model, x0):
    pytest.importorskip("tqdm")
    assert simulate(model, x0, [3.662] * 6, 0.02, progress=True).status == 0
    assert simulate(model, x0, [3.662] * 6, 0.02, progress=True, method="LSODA").status == 0


# ------------------------------------------------------------------ failures are reported
def test_non_finite_input_is_reported(model, x0):
    def u(t, x):
        return np.full(6, np.nan) if t > 0.05 else np.full(6, 3.4)

    res = simulate(model, x0, u, 0.2)
    assert res.status == -1 and not res.success
    assert "non-finite input nan on leg 1 at t = 0.05" in res.message
    assert res.t[-1] <= 0.05 and res.events[-1].kind == "non-finite"


def test_model_error_is_reported_not_raised(model, x0):
    class Breaks(Delegating):
        def rhs(self, t, x, u):
            if t > 0.03:
                raise hd.SingularityError("leg Jacobian K^L is singular at this state")
            return self._m.rhs(t, x, u)

    res = simulate(Breaks(model), x0, [3.5] * 6, 0.1)
    assert res.status == -1
    assert "SingularityError" in res.message and "singular" in res.message
    assert res.t[-1] <= 0.031


def test_solver_failure_is_reported(model, x0, monkeypatch):
    """A scipy solver that gives up ends the run with status −1 and its message."""
    import scipy.integrate

    stepwise = importlib.import_module("hexadyn.simulation.stepwise")

    class Failing(scipy.integrate.Radau):
        def _step_impl(self):
            if self.t > 0.01:
                return False, "Required step size is less than spacing between numbers."
            return super()._step_impl()

    monkeypatch.setitem(stepwise.SOLVERS, "Failing", Failing)
    driver = importlib.import_module("hexadyn.simulation.driver")
    monkeypatch.setattr(driver, "METHODS", (*driver.METHODS, "Failing"))
    res = simulate(model, x0, [3.5] * 6, 0.1, method="Failing")
    assert res.status == -1 and not res.success
    assert "the Failing solver stopped at t = 0.01" in res.message
    assert "Required step size" in res.message
    assert 0.01 < res.t[-1] < 0.05


def test_compiled_failure_is_reported(model):
    """The compiled path cannot go on (a pose through the base plane, K^L singular): status
    −1 with the integrator's reason, nothing raised."""
    x = initial_state(model)
    x[2] = float(model.platform.base_points[0, 2])
    res = simulate(model, x, np.zeros(6), 0.1, check_workspace=False, stop_at_stroke=False)
    assert res.status == -1 and res.events[-1].kind == "solver"
    assert res.message.startswith("failed: the compiled Radau5 stopped at t = 0.000000 s")
    assert "the leg Jacobian K^L became singular" in res.message
    lsoda = simulate(model, x, np.zeros(6), 0.1, check_workspace=False, stop_at_stroke=False,
                     method="LSODA")  # fmt: skip
    assert lsoda.status == -1 and "K^L became singular" in lsoda.message


# ------------------------------------------------------------------ bad arguments
def test_bad_arguments_raise_clear_errors(model, x0, tmp_path):
    with pytest.raises(StateError, match="six entries.*shape \\(5,\\)"):
        simulate(model, x0, [3.0] * 5, 1.0)
    with pytest.raises(StateError, match="entry 3 is nan"):
        simulate(model, x0, [3.0, 3.0, np.nan, 3.0, 3.0, 3.0], 1.0)
    with pytest.raises(SimulationError, match="duration must be positive.*-1"):
        simulate(model, x0, [3.0] * 6, -1.0)
    with pytest.raises(SimulationError, match="duration must be positive"):
        simulate(model, x0, [3.0] * 6, (1.0, 1.0))
    with pytest.raises(SimulationError, match="unknown method 'Euler'"):
        simulate(model, x0, [3.0] * 6, 1.0, method="Euler")
    with pytest.raises(StateError, match="19 entries"):
        simulate(model, x0[:13], [3.0] * 6, 1.0)
    bad = x0.copy()
    bad[3] = 2.0
    with pytest.raises(StateError, match="unit quaternion"):
        simulate(model, bad, [3.0] * 6, 1.0)
    high = model.state(hd.Pose.identity([0.0, 0.0, 0.5]))
    with pytest.raises(
        WorkspaceError, match="initial state outside the workspace: leg 1 .*> stroke maximum 0.45"
    ):
        simulate(model, high, [3.0] * 6, 1.0)
    with pytest.raises(StateError, match="inputs are forces but mode is 'voltage'"):
        simulate(model, x0, Constant(np.ones(6), kind="force"), 1.0)
    with pytest.raises(SimulationError, match="max_step must be a positive number, got -1"):
        simulate(model, x0, [3.0] * 6, 1.0, max_step=-1.0)
    with pytest.raises(SimulationError, match="t_eval must be strictly increasing"):
        simulate(model, x0, [3.0] * 6, 1.0, t_eval=[0.0, 0.5, 0.2])
    with pytest.raises(SimulationError, match="mode must be 'voltage' or 'force'"):
        simulate(model, x0, [3.0] * 6, 1.0, mode="current")
    with pytest.raises(StateError, match="input at t0 = 0 s must have six entries"):
        simulate(model, x0, lambda t, x: np.zeros(4), 1.0)
    with pytest.raises(SimulationError, match="singular_condition must be > 1"):
        simulate(model, x0, [3.0] * 6, 1.0, singular_condition=0.5)
    with pytest.raises(SimulationError, match="give t_eval or n_points, not both"):
        simulate(model, x0, [3.0] * 6, 1.0, t_eval=[0.0, 1.0], n_points=3)
    with pytest.raises(TypeError):
        simulate(model, x0, [3.0] * 6, 1.0, backend="numpy")  # no such switch
    short = tmp_path / "short.csv"
    short.write_text("t,V1,V2,V3,V4,V5,V6\n0,3,3,3,3,3,3\n0.5,3,3,3,3,3,3\n")
    with pytest.raises(SimulationError, match="covers 0–0.5 s but the run needs 0–1 s"):
        simulate(model, x0, str(short), 1.0)
    forces = tmp_path / "forces.csv"
    forces.write_text("t,F1,F2,F3,F4,F5,F6\n0,3,3,3,3,3,3\n1,3,3,3,3,3,3\n")
    with pytest.raises(StateError, match="the inputs are forces but mode is 'voltage'"):
        simulate(model, x0, str(forces), 1.0)
    res = simulate(model, x0, str(forces), 0.01, mode="force")
    assert res.mode == "force" and res.status == 0


def test_huge_output_grids_are_refused(model, x0):
    u = [3.662] * 6
    with pytest.raises(SimulationError, match=r"n_points = 2e\+11 .* limit of 1e\+07"):
        simulate(model, x0, u, 1e9, n_points=2 * 10**11)
    with pytest.raises(SimulationError, match=r"t_eval has 10000001 output times"):
        simulate(model, x0, u, 1.0, t_eval=np.linspace(0, 1, MAX_OUTPUT_SAMPLES + 1))
    with pytest.raises(SimulationError, match=r"records every step: 1e\+06 s / h = 0\.0001 s"):
        simulate(model, x0, u, 1e6, fixed_step=1e-4)


@pytest.mark.parametrize(
    ("kw", "needle"),
    [
        ({"rtol": 1e-20}, "rtol = 1e-20 is below the smallest relative tolerance"),
        ({"rtol": 0.0}, "rtol must be a positive number, got 0.0"),
        ({"atol": 0.0}, "atol must be a positive number, got 0.0"),
        ({"atol": -1e-9}, "atol must be a positive number, got -1e-09"),
    ],
)
def test_tolerances_are_parameter_errors(model, x0, kw, needle):
    with pytest.raises(ParameterError, match=needle):
        simulate(model, x0, [3.662] * 6, 0.01, **kw)


# ------------------------------------------------------------------ plain Python
_PLAIN = textwrap.dedent(
    """
    import sys
    import numpy as np
    import hexadyn as hd
    from hexadyn._jit import jit

    assert not hasattr(jit(lambda: 0), "overloads"), "numba compiled despite NUMBA_DISABLE_JIT"
    m = hd.BondGraphModel(hd.preset("yildiz2012"))
    x0 = m.state(m.platform.home)
    out = {}
    for name, kw in (("compiled", {}), ("LSODA", {"method": "LSODA"}),
                     ("fixed", {"fixed_step": 1e-3})):
        r = hd.simulate(m, x0, hd.scenario(2).voltages, 0.01, n_points=3, **kw)
        out[name] = r.x
    np.savez(sys.argv[1] + "/out.npz", **out)
    """
)


@pytest.mark.pure_python
def test_every_path_runs_as_plain_python(model, x0, tmp_path):
    """The compiled path, the scipy path and the fixed step run uncompiled
    (NUMBA_DISABLE_JIT=1, a subprocess) to the compiled results (≤ 1e-12 m, 1e-10 A)."""
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    run = subprocess.run(
        [sys.executable, "-c", _PLAIN, str(tmp_path)],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    got = np.load(tmp_path / "out.npz")
    for name, kw in (
        ("compiled", {}),
        ("LSODA", {"method": "LSODA"}),
        ("fixed", {"fixed_step": 1e-3}),
    ):
        want = simulate(model, x0, scenario(2).voltages, 0.01, n_points=3, **kw).x
        np.testing.assert_allclose(got[name][:, :13], want[:, :13], rtol=0, atol=1e-12)
        np.testing.assert_allclose(got[name][:, 13:], want[:, 13:], rtol=0, atol=1e-10)


def test_start_exactly_at_a_stroke_limit(model):
    """FK of lengths at the inclusive stroke maximum gives a pose an ulp outside it; the
    start check accepts it (STROKE_ROUNDOFF) and the run starts; 1e-9 m outside does not."""
    plat = model.platform
    top = plat.forward_kinematics(plat.stroke[:, 1].copy())
    assert np.any(plat.inverse_kinematics(top).coordinates > plat.stroke[:, 1])
    res = simulate(model, model.state(top), model.holding_voltages(top), 0.01)
    assert res.t[0] == 0.0 and res.t[-1] > 0.0
    out = plat.forward_kinematics(plat.stroke[:, 1] + 1e-9, check_stroke=False)
    with pytest.raises(WorkspaceError, match="initial state outside the workspace"):
        simulate(model, model.state(out), model.holding_voltages(out), 0.01)


# --------------------------------------------------------------------------- resource bounds
def test_fixed_step_count_is_bounded_even_with_thinned_output(model, x0):
    """h = 1e-9 s over 2 s is 2e9 steps: refused before the run, also when n_points (or
    t_eval) thin the output to a few samples."""
    u = [3.357] * 6
    for kw in ({"n_points": 101}, {"t_eval": np.linspace(0.0, 2.0, 5)}):
        with pytest.raises(ParameterError) as exc:
            simulate(model, x0, u, 2.0, fixed_step=1e-9, **kw)
        msg = str(exc.value)
        assert "2e+09 steps" in msg and "limit of 1e+08" in msg and "max_steps" in msg
    with pytest.raises(SimulationError, match="records every step"):
        simulate(model, x0, u, 2.0, fixed_step=1e-9)


def test_max_steps_raises_or_lifts_the_step_bound(model, x0):
    u = [3.357] * 6
    with pytest.raises(ParameterError, match="2e\\+03 steps of work, more than the limit of 1e"):
        simulate(model, x0, u, 2e-6, fixed_step=1e-9, n_points=5, max_steps=1000)
    res = simulate(model, x0, u, 2e-6, fixed_step=1e-9, n_points=5, max_steps=None)
    assert res.status == 0 and res.t.size == 5


def test_output_memory_is_estimated_and_bounded(model, x0):
    """The result arrays (about 800 B a sample) are estimated before the run; max_memory
    (GiB) sets the bound."""
    u = [3.357] * 6
    with pytest.raises(ParameterError) as exc:
        simulate(model, x0, u, 2.0, n_points=9_000_000)
    assert "9e+06 samples would need about 5.97 GiB" in str(exc.value)
    assert "limit of 2 GiB" in str(exc.value)
    with pytest.raises(ParameterError, match="limit of 1e-06 GiB"):
        simulate(model, x0, u, 0.01, n_points=101, max_memory=1e-6)
    assert simulate(model, x0, u, 0.01, n_points=101, max_memory=1e-3).t.size == 101
    with pytest.raises(ParameterError, match="max_memory must be > 0"):
        simulate(model, x0, u, 0.01, n_points=11, max_memory=-1.0)


def test_a_run_on_past_the_stroke_says_so_in_its_message(model, x0):
    """stop_at_stroke=False: the run reaches its end (status 0) and the message names the
    first stroke crossing recorded in result.events."""
    res = simulate(model, x0, [0.0] * 6, 1.0, n_points=11, stop_at_stroke=False)
    ev = [e for e in res.events if e.kind == "stroke_min"]
    assert res.status == 0 and len(ev) == 1 and not ev[0].terminal
    assert res.message.startswith("reached the end of the run at t = 1.000000 s; ")
    assert f"stroke minimum 0.35 m at t = {ev[0].time:.6f} s" in res.message
    assert "went on outside the stroke" in res.message
    inside = simulate(model, x0, [3.357] * 6, 0.05, n_points=6, stop_at_stroke=False)
    assert inside.message == "reached the end of the run at t = 0.050000 s"
