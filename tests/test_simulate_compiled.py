"""``hd.simulate(..., method="compiled")`` (issue 4's ≥ 200 × real time, errata: through the
compiled integrator of issue 10) against the same public function on scipy's Radau
(``solve_ivp``'s stepper): the trajectory over 2 s of each scenario or up to the stroke stop,
the stroke-stop time and leg, the singularity stop, non-terminal crossings, ``t_eval``
sampling and the energy balance. Both at rtol 1e-10, atol 1e-12 so that the comparison
measures the integrators' agreement, not their rtol 1e-8 truncation errors.
"""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.kinematics import ik as kin
from hexadyn.kinematics.workspace import singularity_measures
from hexadyn.simulation.scenarios import initial_state, scenario

pytest.importorskip("numba")

KW = dict(rtol=1e-10, atol=1e-12)


@pytest.fixture(scope="module")
def x0(model):
    return initial_state(model)


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_compiled_simulate_agrees_with_radau_to_the_stroke_stop(model, x0, n):
    u = scenario(n).inputs
    ref = hd.simulate(model, x0, u, 2.0, method="Radau", **KW)
    comp = hd.simulate(model, x0, u, 2.0, method="compiled", **KW)
    assert ref.status == 1 and comp.status == 1  # every scenario reaches a stroke end < 2 s
    er, ec = ref.stop_event, comp.stop_event
    assert (ec.kind, ec.leg, ec.legs) == (er.kind, er.leg, er.legs)
    assert comp.t[-1] == ec.time
    assert comp.leg_lengths[-1, ec.leg - 1] == pytest.approx(ec.limit, abs=1e-12)
    # positions on a common grid up to the stop (each run sampled by its own interpolant)
    t_end = min(er.time, ec.time)
    grid = np.linspace(0.0, t_end, 41)
    kw = dict(KW, t_eval=grid, stop_at_stroke=False)
    r = hd.simulate(model, x0, u, (0.0, t_end), method="Radau", **kw)
    c = hd.simulate(model, x0, u, (0.0, t_end), method="compiled", **kw)
    np.testing.assert_array_equal(c.t, grid)
    dev = np.max(np.abs(c.position - r.position))
    assert dev <= 1e-8, f"scenario {n}: max |Δt| = {dev:.2e} m"
    assert comp.energy_balance() <= 1e-8 and c.energy_balance() <= 1e-8


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_stroke_stop_time_equals_radau_and_the_compiled_integrator(model, x0, n):
    """The stop time: simulate's compiled path locates the crossing on the same collocation
    polynomial as hexadyn.simulation.compiled_run's own stop (≤ 1e-12 s, the issue's rtol 1e-8), and
    agrees with scipy's Radau to ≤ 1e-9 s once both integrators are converged that far
    (measured: at rtol 1e-10 the compiled Radau5's truncation error alone moves scenario 1's
    stop by 4e-9 s — radau5.f's tolerance map 0.1·rtol^(2/3) is looser than scipy's)."""
    from hexadyn.simulation.compiled_run import integrate

    u = scenario(n).inputs
    comp8 = hd.simulate(model, x0, u, 2.0, method="compiled")
    own = integrate(model, x0, np.array(scenario(n).voltages), (0.0, 2.0))
    assert own.status == 1 and own.event_leg == comp8.stop_event.leg
    assert abs(comp8.stop_event.time - own.t[-1]) <= 1e-12
    ref = hd.simulate(model, x0, u, 2.0, method="Radau", rtol=1e-11, atol=1e-13)
    comp = hd.simulate(model, x0, u, 2.0, method="compiled", rtol=1e-13, atol=1e-15)
    dt = comp.stop_event.time - ref.stop_event.time
    assert abs(dt) <= 1e-9, f"scenario {n}: Δt_stop = {dt:.2e} s"


def test_non_terminal_stroke_crossing_and_full_2s(model, x0):
    """stop_at_stroke=False: the crossing is recorded once, the run covers the 2 s."""
    u = scenario(2).inputs
    ref = hd.simulate(model, x0, u, 2.0, method="Radau", stop_at_stroke=False, **KW)
    comp = hd.simulate(model, x0, u, 2.0, method="compiled", stop_at_stroke=False, **KW)
    assert comp.status == 0 and comp.t[-1] == 2.0
    assert [e.kind for e in comp.events] == [e.kind for e in ref.events] == ["stroke_max"]
    assert not comp.events[0].terminal
    assert abs(comp.events[0].time - ref.events[0].time) <= 1e-9
    assert np.max(np.abs(comp.x[-1, :3] - ref.x[-1, :3])) <= 1e-8


def test_singularity_stop_matches_radau(model, x0):
    """A condition-number limit reached during scenario 1's motion stops both runs at the
    same time (the compiled path checks it on the step grid in one vectorised pass)."""
    u = scenario(1).inputs
    free = hd.simulate(model, x0, u, 1.5, method="compiled", stop_at_stroke=False, **KW)
    K = kin.jacobian_rows(
        kin.leg_state(
            model.platform.legs,
            model.platform.base_points,
            model.platform.platform_points,
            free.position,
            free.rotation(),
        )
    )
    cond, _ = singularity_measures(K)
    limit = float(cond[0] + 0.5 * (cond.max() - cond[0]))  # crossed mid-run
    kw = dict(KW, stop_at_stroke=False, singular_condition=limit)
    ref = hd.simulate(model, x0, u, 1.5, method="Radau", **kw)
    comp = hd.simulate(model, x0, u, 1.5, method="compiled", **kw)
    assert ref.stop_event.kind == comp.stop_event.kind == "singularity"
    assert abs(comp.stop_event.time - ref.stop_event.time) <= 1e-9
    assert comp.stop_event.value == pytest.approx(limit, rel=1e-9)


def test_t_eval_samples_equal_the_step_polynomials(model, x0):
    """n_points output of the compiled path: exact at the steps' ends, and between them the
    collocation polynomial (= the run's states to rounding where both exist)."""
    u = scenario(3).inputs
    steps = hd.simulate(model, x0, u, 0.5, method="compiled")
    grid = np.unique(np.r_[np.linspace(0.0, 0.5, 26), steps.t[5:8]])
    samp = hd.simulate(model, x0, u, 0.5, method="compiled", t_eval=grid)
    for k in (5, 6, 7):
        j = int(np.flatnonzero(samp.t == steps.t[k])[0])
        np.testing.assert_array_equal(samp.x[j], steps.x[k])
    ref = hd.simulate(model, x0, u, 0.5, method="Radau", t_eval=grid)
    assert np.max(np.abs(samp.position - ref.position)) <= 1e-8


def test_compiled_result_energies_and_powers(model, x0):
    """The batched compiled energies / powers against the numpy model sample by sample."""
    res = hd.simulate(model, x0, scenario(4).inputs, 0.3, method="compiled", n_points=7)
    for k in range(len(res.t)):
        e = model.energy(res.x[k])
        p = model.power(res.x[k], res.inputs[k])
        assert res.energy["kinetic"][k] == pytest.approx(e.kinetic, rel=1e-12, abs=1e-300)
        assert res.energy["potential"][k] == pytest.approx(e.potential, rel=1e-13)
        assert res.energy["magnetic"][k] == pytest.approx(e.magnetic, rel=1e-13)
        assert res.power["input"][k] == pytest.approx(p.input, rel=1e-13)
        assert res.power["dissipation"][k] == pytest.approx(p.dissipation, rel=1e-12)


def test_force_mode_powers(model, x0):
    """Force mode: P_in = Σ F_i L̇_i, no resistive loss, the friction of the numpy model."""
    F = model.params.Kt * x0[13:19] * 1.05  # 5 % above the holding forces
    res = hd.simulate(model, x0, F, 0.2, mode="force", method="compiled", n_points=5)
    assert res.success
    for k in range(len(res.t)):
        p = model.power(res.x[k], np.zeros(6))
        assert res.power["friction"][k] == pytest.approx(p.friction, rel=1e-12, abs=1e-300)
        assert res.power["input"][k] == pytest.approx(res.inputs[k] @ res.leg_rates[k], rel=1e-12)
        assert res.power["resistive"][k] == 0.0
