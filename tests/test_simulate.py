"""simulate(): accuracy (fixed step vs adaptive, power balance, symmetry, mirror), stop events,
input schedules, the result object and bad input (issue 4; errata "Simulation")."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.errors import SimulationError, StateError, WorkspaceError
from hexadyn.simulation.driver import (
    Constant,
    Piecewise,
    Ramp,
    SimulationResult,
    Step,
    TimeSeries,
    as_input,
    simulate,
)
from hexadyn.simulation.scenarios import MIRROR_Y, initial_state, mirror_y, run_scenario, scenario


@pytest.fixture(scope="module")
def x0(model):
    return initial_state(model)


@pytest.fixture(scope="module")
def s1(model):
    """Scenario 1 on yildiz2012 until the stroke stop (≈ 1.8 s), numpy model (the path that
    works without numba)."""
    return run_scenario(model, 1, 3.0, backend="numpy")


@pytest.fixture(scope="module")
def s2s3(model):
    n = 151
    return (
        run_scenario(model, 2, 1.5, n_points=n),
        run_scenario(model, 3, 1.5, n_points=n),
    )


# ------------------------------------------------------------------ reference values
def test_scenario1_rise_matches_reference_implementation(model, x0):
    """Spec §9.3: every solver gives dz(1 s) = 30.1209 mm for scenario 1 from home."""
    res = simulate(model, x0, scenario(1).inputs, 1.0)
    assert res.status == 0 and res.success
    assert res.t[-1] == 1.0
    assert abs(1e3 * (res.pose[-1, 2] - 0.4) - 30.1209) < 5e-4


def test_scenario1_symmetric_and_stops_at_stroke(s1, model):
    res = s1
    assert res.status == 1
    ev = res.stop_event
    assert ev.kind == "stroke_max" and ev.legs == (1, 2, 3, 4, 5, 6)
    assert 1.79 < ev.time < 1.81  # errata: the stroke stop at ≈ 1.8 s
    assert "stroke maximum 0.45 m" in res.message and f"{ev.time:.6f}" in res.message
    assert res.t[-1] == pytest.approx(ev.time, abs=1e-12)
    np.testing.assert_allclose(res.leg_lengths[-1], 0.45, atol=1e-9)
    assert np.all(res.leg_lengths <= 0.45 + 1e-9)
    # symmetry: x, y and all three angles stay ≤ 1e-9 up to the stroke stop (errata)
    assert np.max(np.abs(res.pose[:, [0, 1, 3, 4, 5]])) <= 1e-9
    # all legs equal
    assert np.ptp(res.leg_lengths, axis=1).max() <= 1e-9


def test_stroke_minimum_stop(model, x0):
    res = simulate(model, x0, [2.0] * 6, 2.0)
    assert res.status == 1 and res.stop_event.kind == "stroke_min"
    assert "stroke minimum 0.35 m" in res.message
    np.testing.assert_allclose(res.leg_lengths[-1], 0.35, atol=1e-9)


def test_stroke_stop_switched_off_records_crossing(model, x0):
    res = simulate(model, x0, [3.662] * 6, 2.0, stop_at_stroke=False)
    assert res.status == 0 and res.t[-1] == 2.0
    assert res.leg_lengths[-1, 0] > 0.45
    cross = [e for e in res.events if e.kind == "stroke_max"]
    assert len(cross) == 1 and not cross[0].terminal and 1.79 < cross[0].time < 1.81


def test_singularity_stop(model, x0):
    c0 = model.platform.singularity(model.platform.home)[0]
    res = simulate(model, x0, [3.662] * 6, 1.0, singular_condition=1.05 * c0)
    assert res.status == 1 and res.stop_event.kind == "singularity"
    assert "near-singular" in res.message
    cond_end = model.platform.singularity(model.pose_of(res.x[-1]))[0]
    assert cond_end == pytest.approx(1.05 * c0, rel=1e-8)


# ------------------------------------------------------------------ accuracy
def _compiled() -> bool:
    try:
        from hexadyn.dynamics.compiled import numba_available
    except ImportError:
        return False
    return bool(numba_available())


@pytest.mark.parametrize(
    ("fixed_method", "duration"),
    [("rk4", 1.0 if _compiled() else 0.3), ("radau5", 1.0 if _compiled() else 0.05)],
)
def test_fixed_step_agrees_with_adaptive(model, x0, fixed_method, duration):
    """Papers' fixed 1e-4 s step against adaptive Radau: ≤ 1e-6 m in leg lengths.

    The issue's check is 1 s of scenario 1: run as filed with the compiled model (≈ 2 s rk4,
    4 s radau5); with the numpy model alone it takes ≈ 19 s (rk4) / 22 s (radau5) on this 2-core
    machine, so then the test covers 0.3 s / 0.05 s (HEXADYN_SLOW=1 runs the 1 s numpy check).
    Measured over 1 s: both schemes agree with Radau at rtol 1e-12 to 4e-15 m.
    """
    t_eval = np.linspace(0.0, duration, 11)
    ref = simulate(model, x0, [3.662] * 6, duration, rtol=1e-11, atol=1e-13, t_eval=t_eval)
    fix = simulate(
        model, x0, [3.662] * 6, duration, fixed_step=1e-4, fixed_method=fixed_method, t_eval=t_eval
    )
    assert fix.status == 0
    np.testing.assert_array_equal(fix.t, ref.t)
    err = np.max(np.abs(fix.leg_lengths - ref.leg_lengths))
    assert err <= 1e-6
    assert err <= 1e-11  # what it actually achieves
    assert np.max(np.abs(fix.currents - ref.currents)) <= 1e-9


@pytest.mark.parametrize(
    ("n", "backend"), [(1, "auto"), (2, "auto"), (3, "auto"), (4, "auto"), (2, "numpy")]
)
def test_power_balance_along_each_scenario(model, n, backend):
    """Energy in = dissipation + stored change, ≤ 1e-8 relative, yildiz2012, to the stroke stop
    (default backend, i.e. the compiled twin where numba is there, and the numpy model)."""
    res = run_scenario(model, n, 3.0, n_points=301, backend=backend)
    assert res.status == 1  # stroke-limited
    e = res.energy
    scale = np.maximum.reduce(
        [np.abs(e["input"]), np.abs(e["dissipated"]), np.abs(e["stored"] - e["stored"][0])]
    )
    rel = np.abs(res.energy_residual()[1:]) / scale[1:]
    assert rel.max() <= 1e-8
    assert res.energy_balance() <= 1e-8
    # the energy states really are ∫P dt (trapezoid on the output grid, independent)
    from scipy.integrate import cumulative_trapezoid

    for key, pk in (("input", "input"), ("dissipated", "dissipation")):
        trap = cumulative_trapezoid(res.power[pk], res.t, initial=0.0)
        assert np.max(np.abs(trap - e[key])) <= 1e-3 * e[key][-1]


def test_power_balance_catches_a_wrong_model(model, x0):
    """A model whose power report is 0.1 % off fails the balance: the check can fail."""

    class Wrong:
        def __init__(self, m):
            self._m = m

        def __getattr__(self, name):
            return getattr(self._m, name)

        def power(self, x, u):
            p = self._m.power(x, u)
            return {
                "input": 1.001 * p.input,
                "resistive": p.resistive,
                "friction": p.friction,
                "dissipation": p.dissipation,
            }

    res = simulate(Wrong(model), x0, [3.662] * 6, 0.2)
    assert res.energy_balance() > 1e-4


def test_force_mode_holds_and_balances(model, x0):
    F = model.holding_forces(model.platform.home)
    res = simulate(model, x0, F, 0.3, mode="force", n_points=31)
    assert res.status == 0 and res.mode == "force" and res.voltages is None
    assert np.max(np.abs(res.pose[:, :3] - [0, 0, 0.4])) < 1e-9
    np.testing.assert_allclose(res.leg_forces, np.tile(F, (31, 1)))
    # a force that lifts: the balance holds in force mode too
    lift = simulate(model, x0, F + 0.5, 0.3, mode="force")
    assert lift.pose[-1, 2] > 0.4 + 1e-3
    assert lift.energy_balance() <= 1e-8


# ------------------------------------------------------------------ symmetry
def test_scenario3_mirrors_scenario2(s2s3):
    """S3 = S2 mirrored y → −y: y, A_x, A_z flip; legs 1..6 → 2, 1, 6, 5, 4, 3 (errata)."""
    r2, r3 = s2s3
    assert r2.status == 0 and r3.status == 0
    np.testing.assert_array_equal(r2.t, r3.t)
    pose_m, legs_m = mirror_y(r2.pose, r2.leg_lengths)
    assert np.max(np.abs(pose_m - r3.pose)) <= 1e-9
    assert np.max(np.abs(legs_m - r3.leg_lengths)) <= 1e-9
    perm = [k - 1 for k in MIRROR_Y]
    assert np.max(np.abs(r2.currents[:, perm] - r3.currents)) <= 1e-9
    # and the tilt is real (not a trivially zero motion)
    assert np.max(np.abs(r2.pose[:, 3])) > 0.05


def test_scenario4_is_its_own_mirror(model):
    res = run_scenario(model, 4, 1.2)
    assert np.max(np.abs(res.pose[:, [1, 3, 5]])) <= 1e-9
    assert np.max(np.abs(res.pose[:, 4])) > 0.05


# ------------------------------------------------------------------ inputs
def test_step_schedule_restarts_at_breakpoint(model, x0):
    hold = model.holding_voltages(model.platform.home)
    step = Step(0.1, hold, np.full(6, 3.662))
    assert step.breakpoints == (0.1,)
    np.testing.assert_array_equal(step(0.05, None), hold)
    np.testing.assert_array_equal(step(0.1, None), np.full(6, 3.662))
    res = simulate(model, x0, step, 0.3)
    a = simulate(model, x0, hold, 0.1)
    b = simulate(model, a.x[-1], [3.662] * 6, (0.1, 0.3))
    # the solver stops exactly at the step (same steps as the held run) and restarts there
    k = int(np.flatnonzero(res.t == 0.1)[0])
    np.testing.assert_array_equal(res.x[k], a.x[-1])
    # after it, the same run up to tolerance-level step-size differences (the energy
    # states differ in size, so the error norms differ)
    np.testing.assert_allclose(res.x[-1], b.x[-1], rtol=0, atol=1e-9)
    assert np.max(np.abs(res.pose[res.t <= 0.1, 2] - 0.4)) < 1e-12  # held before the step


def test_schedules_values():
    r = Ramp(1.0, 2.0, np.zeros(6), np.full(6, 4.0))
    np.testing.assert_allclose(r(0.0, None), 0.0)
    np.testing.assert_allclose(r(1.5, None), 2.0)
    np.testing.assert_allclose(r(3.0, None), 4.0)
    p = Piecewise([0.0, 1.0, 2.0], [np.zeros(6), np.ones(6), 2 * np.ones(6)])
    assert p.breakpoints == (1.0, 2.0)
    np.testing.assert_allclose(p(1.5, None), 1.0)
    ts = TimeSeries([0.0, 1.0], [np.zeros(6), np.full(6, 2.0)])
    np.testing.assert_allclose(ts(0.25, None), 0.5)
    assert isinstance(as_input([1.0] * 6), Constant)
    assert as_input(lambda t, x: np.zeros(6))(0.0, None).shape == (6,)


def test_callable_input_feedback(model, x0):
    """u(t, x): a proportional height hold keeps z near 0.4 m."""
    hold = model.holding_voltages(model.platform.home)

    def u(t, x):
        return hold + 200.0 * (0.4 - x[2]) - 20.0 * x[12]

    res = simulate(model, x0, u, 0.3)
    assert res.status == 0
    assert np.max(np.abs(res.pose[:, 2] - 0.4)) < 1e-9


def test_csv_round_trip(model, x0, tmp_path):
    res = simulate(model, x0, scenario(2).inputs, 0.2, n_points=21)
    path = res.to_csv(tmp_path / "run.csv")
    header = path.read_text().splitlines()[0].split(",")
    assert header[:7] == ["t", "x", "y", "z", "A_x", "A_y", "A_z"]
    assert {"L1", "i6", "V3", "F2", "E_input", "E_dissipated", "P_friction"} <= set(header)
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    assert data.shape == (21, len(header))
    np.testing.assert_array_equal(data[:, 0], res.t)
    np.testing.assert_array_equal(data[:, header.index("L4")], res.leg_lengths[:, 3])
    # the CSV is an input series (t, V1..V6): rerunning it gives the same run
    again = simulate(model, x0, str(path), 0.2, n_points=21)
    np.testing.assert_allclose(again.x, res.x, atol=1e-12)


def test_to_pandas(model, x0):
    pd = pytest.importorskip("pandas")
    df = simulate(model, x0, [3.662] * 6, 0.05, n_points=6).to_pandas()
    assert isinstance(df, pd.DataFrame) and df.index.name == "t" and len(df) == 6


# ------------------------------------------------------------------ result object
def test_result_layout(model, x0):
    res = simulate(model, x0, scenario(2).inputs, 0.5, n_points=51)
    assert isinstance(res, SimulationResult)
    n = 51
    assert res.t.shape == (n,) and res.x.shape == (n, 19)
    for name in ("pose", "twist", "leg_lengths", "leg_rates", "currents", "voltages", "leg_forces"):
        assert getattr(res, name).shape == (n, 6), name
    np.testing.assert_allclose(np.linalg.norm(res.quaternion, axis=1), 1.0, atol=1e-15)
    # leg lengths and rates agree with the platform's kinematics, independently
    k = 37
    pose = model.pose_of(res.x[k])
    np.testing.assert_allclose(
        res.leg_lengths[k], model.platform.inverse_kinematics(pose).lengths, atol=1e-15
    )
    np.testing.assert_allclose(
        res.leg_rates[k], model.platform.jacobian(pose) @ res.twist[k], atol=1e-14
    )
    np.testing.assert_allclose(res.leg_forces, model.params.Kt * res.currents)
    np.testing.assert_array_equal(res.voltages, np.tile(scenario(2).voltages, (n, 1)))
    # angles: default xyz in pose; paper convention rebuilds the same rotation
    for conv in ("xyz", "paper", "zyx"):
        R = hd.Pose.from_angles(res.pose[k, :3], res.angles(conv)[k], conv).rotation
        np.testing.assert_allclose(R, res.rotation()[k], atol=1e-14)
    np.testing.assert_allclose(res.angles("xyz"), res.pose[:, 3:])
    np.testing.assert_array_equal(res.paper_angles(), res.angles("paper"))
    assert res.angles("paper")[-1, 0] == pytest.approx(-res.pose[-1, 3], rel=0.05)
    e = model.energy(res.x[k])
    # the result's energies come from the compiled twin's batched kernel where numba is there
    # (the same formulas, another evaluation order): equal to ≤ 1e-13 relative
    assert res.energy["kinetic"][k] == pytest.approx(e.kinetic, rel=1e-13, abs=0.0)
    assert res.energy["stored"][k] == pytest.approx(e.total, rel=1e-13, abs=0.0)
    assert "status 0" in res.summary() and "final leg lengths" in res.summary()


def test_progress_bar_runs(model, x0, capsys):
    pytest.importorskip("tqdm")
    res = simulate(model, x0, [3.662] * 6, 0.02, progress=True)
    assert res.status == 0


# ------------------------------------------------------------------ failures are reported
def test_non_finite_input_is_reported(model, x0):
    def u(t, x):
        return np.full(6, np.nan) if t > 0.05 else np.full(6, 3.4)

    res = simulate(model, x0, u, 0.2)
    assert res.status == -1 and not res.success
    assert "non-finite input nan on leg 1 at t = 0.05" in res.message
    assert res.t[-1] <= 0.05  # the result keeps the run up to the last good step


def test_model_error_is_reported_not_raised(model, x0):
    class Breaks:
        def __init__(self, m):
            self._m = m

        def __getattr__(self, name):
            return getattr(self._m, name)

        def rhs(self, t, x, u):
            if t > 0.03:
                raise hd.SingularityError("leg Jacobian K^L is singular at this state")
            return self._m.rhs(t, x, u)

    res = simulate(Breaks(model), x0, [3.5] * 6, 0.1)
    assert res.status == -1
    assert "SingularityError" in res.message and "singular" in res.message
    assert res.t[-1] <= 0.031


# ------------------------------------------------------------------ bad input
def test_bad_inputs_raise_clear_errors(model, x0, tmp_path):
    with pytest.raises(StateError, match="six entries.*shape \\(5,\\)"):
        simulate(model, x0, [3.0] * 5, 1.0)
    with pytest.raises(StateError, match="entry 3 is nan"):
        simulate(model, x0, [3.0, 3.0, np.nan, 3.0, 3.0, 3.0], 1.0)
    with pytest.raises(StateError, match="entry 2 is inf"):
        Constant([3.0, np.inf, 3, 3, 3, 3])
    with pytest.raises(SimulationError, match="duration must be positive.*-1"):
        simulate(model, x0, [3.0] * 6, -1.0)
    with pytest.raises(SimulationError, match="duration must be positive"):
        simulate(model, x0, [3.0] * 6, (1.0, 1.0))
    with pytest.raises(SimulationError, match="unknown method 'Euler'"):
        simulate(model, x0, [3.0] * 6, 1.0, method="Euler")
    with pytest.raises(StateError, match="19 entries"):
        simulate(model, x0[:13], [3.0] * 6, 1.0)
    with pytest.raises(StateError, match="unit quaternion"):
        bad = x0.copy()
        bad[3] = 2.0
        simulate(model, bad, [3.0] * 6, 1.0)
    high = model.state(hd.Pose.identity([0.0, 0.0, 0.5]))
    with pytest.raises(
        WorkspaceError, match="initial state outside the workspace: leg 1 .*> stroke maximum 0.45"
    ):
        simulate(model, high, [3.0] * 6, 1.0)
    with pytest.raises(StateError, match="inputs are forces but mode is 'voltage'"):
        simulate(model, x0, Constant(np.ones(6), kind="force"), 1.0)
    # CSV inputs
    miss = tmp_path / "miss.csv"
    miss.write_text("t,V1,V2,V3,V4,V5\n0,1,1,1,1,1\n1,1,1,1,1,1\n")
    with pytest.raises(StateError, match="missing column\\(s\\) V6"):
        TimeSeries.from_csv(miss)
    nonmono = tmp_path / "nonmono.csv"
    nonmono.write_text("t,V1,V2,V3,V4,V5,V6\n0,1,1,1,1,1,1\n0.5,1,1,1,1,1,1\n0.2,1,1,1,1,1,1\n")
    with pytest.raises(StateError, match="not strictly increasing at row 3 \\(t = 0.2 s after 0.5"):
        TimeSeries.from_csv(nonmono)
    short = tmp_path / "short.csv"
    short.write_text("t,V1,V2,V3,V4,V5,V6\n0,3,3,3,3,3,3\n0.5,3,3,3,3,3,3\n")
    with pytest.raises(SimulationError, match="covers 0–0.5 s but the run needs 0–1 s"):
        simulate(model, x0, str(short), 1.0)
    with pytest.raises(StateError, match="cannot read input file"):
        TimeSeries.from_csv(tmp_path / "nope.csv")


def test_readme_simulation_example(tmp_path, monkeypatch):
    """The README's ### Simulation python block runs as written."""
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
    section = readme.split("### Simulation", 1)[1]
    code = section.split("```python", 1)[1].split("```", 1)[0]
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {})
    assert (tmp_path / "run.csv").exists()


def test_solver_failure_is_reported(model, x0, monkeypatch):
    """A scipy solver that gives up ends the run with status −1 and its message."""
    import importlib

    import scipy.integrate

    sim = importlib.import_module("hexadyn.simulation.driver")  # (hd.simulate is the function)

    class Failing(scipy.integrate.Radau):
        def _step_impl(self):
            if self.t > 0.01:
                return False, "Required step size is less than spacing between numbers."
            return super()._step_impl()

    monkeypatch.setitem(sim.SOLVERS, "Failing", Failing)
    res = simulate(model, x0, [3.5] * 6, 0.1, method="Failing")
    assert res.status == -1 and not res.success
    assert "the Failing solver stopped at t = 0.01" in res.message
    assert "Required step size" in res.message
    assert 0.01 < res.t[-1] < 0.05


@pytest.mark.slow
@pytest.mark.skipif(
    not __import__("os").environ.get("HEXADYN_SLOW"), reason="≈ 20 s; set HEXADYN_SLOW=1"
)
def test_fixed_step_one_second(model, x0):
    """The issue's check as filed, numpy model: 1 s of scenario 1, fixed 1e-4 s vs adaptive."""
    t_eval = np.linspace(0.0, 1.0, 11)
    kw = {"t_eval": t_eval, "backend": "numpy"}
    ref = simulate(model, x0, [3.662] * 6, 1.0, rtol=1e-11, atol=1e-13, **kw)
    fix = simulate(model, x0, [3.662] * 6, 1.0, fixed_step=1e-4, fixed_method="rk4", **kw)
    assert np.max(np.abs(fix.leg_lengths - ref.leg_lengths)) <= 1e-6


def test_compiled_model_through_simulate(model, x0):
    """A model with ``rhs_aug`` (hexadyn.dynamics.compiled's compiled twin) gives the same run."""
    pytest.importorskip("numba")
    from hexadyn.dynamics.compiled import compile_model

    fast = compile_model(model)
    if getattr(fast, "backend", "") != "numba":
        pytest.skip("compiled backend unavailable")
    t_eval = np.linspace(0.0, 0.5, 11)
    a = simulate(model, x0, scenario(2).inputs, 0.5, t_eval=t_eval, backend="numpy")
    b = simulate(fast, x0, scenario(2).inputs, 0.5, t_eval=t_eval)
    assert np.max(np.abs(a.leg_lengths - b.leg_lengths)) <= 1e-10
    assert b.energy_balance() <= 1e-8


def test_more_bad_arguments(model, x0, tmp_path):
    with pytest.raises(SimulationError, match="max_step must be a positive number, got -1"):
        simulate(model, x0, [3.0] * 6, 1.0, max_step=-1.0)
    with pytest.raises(SimulationError, match="t_eval must be strictly increasing"):
        simulate(model, x0, [3.0] * 6, 1.0, t_eval=[0.0, 0.5, 0.2])
    with pytest.raises(SimulationError, match="fixed_step must be a positive time"):
        simulate(model, x0, [3.0] * 6, 1.0, fixed_step=0.0)
    with pytest.raises(SimulationError, match="mode must be 'voltage' or 'force'"):
        simulate(model, x0, [3.0] * 6, 1.0, mode="current")
    with pytest.raises(StateError, match="input at t0 = 0 s must have six entries"):
        simulate(model, x0, lambda t, x: np.zeros(4), 1.0)
    forces = tmp_path / "forces.csv"
    forces.write_text("t,F1,F2,F3,F4,F5,F6\n0,3,3,3,3,3,3\n1,3,3,3,3,3,3\n")
    with pytest.raises(StateError, match="the inputs are forces but mode is 'voltage'"):
        simulate(model, x0, str(forces), 1.0)
    res = simulate(model, x0, str(forces), 0.01, mode="force")
    assert res.mode == "force" and res.status == 0


@pytest.mark.parametrize("fixed_method", ["rk4", "radau5"])
def test_fixed_step_stroke_stop_located_like_adaptive(model, fixed_method):
    """The fixed-step schemes locate a stroke stop inside a step (partial steps) to the
    same time as the adaptive run."""
    x0 = model.state(model.platform.forward_kinematics(np.full(6, 0.3503)))
    ref = simulate(model, x0, [1.0] * 6, 0.2, rtol=1e-10, atol=1e-12)
    fix = simulate(model, x0, [1.0] * 6, 0.2, fixed_step=1e-4, fixed_method=fixed_method)
    assert ref.status == fix.status == 1 and fix.stop_event.kind == "stroke_min"
    assert fix.stop_event.legs == (1, 2, 3, 4, 5, 6)
    assert fix.stop_event.time == pytest.approx(ref.stop_event.time, abs=1e-9)
    assert fix.stop_event.time % 1e-4 > 1e-7  # inside a step, not at a step end
    np.testing.assert_allclose(fix.leg_lengths[-1], 0.35, atol=1e-12)


@pytest.mark.parametrize("method", ["BDF", "LSODA", "RK45", "DOP853"])
def test_every_solve_ivp_method_by_name(model, x0, method):
    t_eval = np.linspace(0.0, 0.1, 6)
    ref = simulate(model, x0, [3.662] * 6, 0.1, t_eval=t_eval)
    res = simulate(model, x0, [3.662] * 6, 0.1, method=method, t_eval=t_eval)
    assert res.status == 0 and method in res.method
    assert np.max(np.abs(res.leg_lengths - ref.leg_lengths)) <= 1e-7
    assert res.energy_balance() <= 1e-6
