"""Fixed-step runs of hexadyn.simulate at the papers' sampling time 1e-4 s ([Y12] §2.3.3):
the compiled Radau IIA (``fixed_method="radau5"``) and the classical Runge–Kutta scheme
(``"rk4"``) against adaptive runs; stops located inside a step; what each scheme accepts."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.actuators import IdealForce
from hexadyn.errors import SimulationError
from hexadyn.simulation.driver import simulate
from hexadyn.simulation.scenarios import initial_state


@pytest.fixture(scope="module")
def x0(model):
    return initial_state(model)


@pytest.mark.parametrize("fixed_method", ["radau5", "rk4"])
def test_fixed_step_agrees_with_adaptive(model, x0, fixed_method):
    """1 s of scenario 1 at h = 1e-4 s against adaptive Radau at rtol 1e-11: ≤ 1e-11 m in
    leg lengths (the order-5 and order-4 schemes are that accurate at this step)."""
    duration = 1.0
    t_eval = np.linspace(0.0, duration, 11)
    ref = simulate(model, x0, [3.662] * 6, duration, rtol=1e-11, atol=1e-13, t_eval=t_eval)
    fix = simulate(model, x0, [3.662] * 6, duration, fixed_step=1e-4,
                   fixed_method=fixed_method, t_eval=t_eval)  # fmt: skip
    assert fix.status == 0 and fix.method == f"fixed-step {fixed_method}, h = 0.0001 s"
    np.testing.assert_array_equal(fix.t, ref.t)
    assert np.max(np.abs(fix.leg_lengths - ref.leg_lengths)) <= 1e-11
    assert np.max(np.abs(fix.currents - ref.currents)) <= 1e-9
    assert fix.energy_balance() <= (1e-9 if fixed_method == "radau5" else 1e-7)


def test_fixed_radau5_step_of_a_heavy_force_driven_rig_agrees_with_adaptive():
    """hydraulic66 with IdealForce: 0.5 s at 1.001 × the holding forces (2 kN legs, 1 mm of
    leg travel). At h = 1 ms the first Newton iteration of the energy states used to look
    like divergence (the energy rows were missing from the Jacobian) and the run stopped
    at t = 0; now it matches adaptive Radau at rtol 1e-11 in leg lengths to 1e-12 m."""
    m = hd.BondGraphModel(hd.preset("hydraulic66"), actuator=IdealForce())
    x0, f0 = hd.hold_state(m)
    t_eval = np.linspace(0.0, 0.5, 11)
    ref = simulate(m, x0, 1.001 * f0, 0.5, mode="force", rtol=1e-11, atol=1e-13, t_eval=t_eval)
    for h in (1e-3, 2e-3):
        fix = simulate(m, x0, 1.001 * f0, 0.5, mode="force", fixed_step=h, t_eval=t_eval)
        assert fix.status == 0, fix.message
        assert np.min(fix.leg_lengths[-1] - fix.leg_lengths[0]) > 1e-3
        assert np.max(np.abs(fix.leg_lengths - ref.leg_lengths)) <= 1e-12
        assert fix.energy_balance() <= 1e-10


def test_fixed_step_records_every_step(model, x0):
    res = simulate(model, x0, [3.662] * 6, 0.01, fixed_step=1e-3)
    np.testing.assert_allclose(res.t, np.linspace(0.0, 0.01, 11), rtol=0, atol=1e-15)
    assert res.t[-1] == 0.01


@pytest.mark.parametrize("fixed_method", ["radau5", "rk4"])
def test_fixed_step_stroke_stop_located_like_adaptive(model, fixed_method):
    """A stroke stop inside a step is located to the adaptive run's time."""
    x0 = model.state(model.platform.forward_kinematics(np.full(6, 0.3503)))
    ref = simulate(model, x0, [1.0] * 6, 0.2, rtol=1e-10, atol=1e-12)
    fix = simulate(model, x0, [1.0] * 6, 0.2, fixed_step=1e-4, fixed_method=fixed_method)
    assert ref.status == fix.status == 1 and fix.stop_event.kind == "stroke_min"
    assert fix.stop_event.legs == (1, 2, 3, 4, 5, 6)
    assert fix.stop_event.time == pytest.approx(ref.stop_event.time, abs=1e-9)
    assert fix.stop_event.time % 1e-4 > 1e-7  # inside a step, not at a step end
    np.testing.assert_allclose(fix.leg_lengths[-1], 0.35, atol=1e-12)


def test_rk4_takes_callable_inputs_radau5_refuses_them(model, x0):
    hold = model.holding_voltages(model.platform.home)

    def u(t, x):
        return hold + 200.0 * (0.4 - x[2])

    res = simulate(model, x0, u, 0.01, fixed_step=1e-4, fixed_method="rk4")
    assert res.status == 0 and np.max(np.abs(res.pose[:, 2] - 0.4)) < 1e-9
    with pytest.raises(SimulationError, match="fixed_method='radau5' runs the compiled"):
        simulate(model, x0, u, 0.01, fixed_step=1e-4)


def test_bad_fixed_step_arguments(model, x0):
    with pytest.raises(SimulationError, match="fixed_step must be a positive time"):
        simulate(model, x0, [3.0] * 6, 1.0, fixed_step=0.0)
    with pytest.raises(SimulationError, match="fixed_step h = 1 s is longer than the run"):
        simulate(model, x0, [3.0] * 6, 0.01, fixed_step=1.0)
    with pytest.raises(SimulationError, match="unknown fixed_method 'euler'"):
        simulate(model, x0, [3.0] * 6, 0.01, fixed_step=1e-4, fixed_method="euler")


def test_rk4_step_beyond_the_electrical_pole_limit_is_refused(model, x0):
    # h·Ra/La = 1e-3 · 6 667 = 6.7 > 2.785: the run used to exit "stopped at the stroke
    # maximum at 6.5 ms" with 8e4 A currents and a balance error of 1.1
    with pytest.raises(SimulationError) as info:
        simulate(model, x0, [3.357] * 6, 0.2, fixed_step=1e-3, fixed_method="rk4")
    msg = str(info.value)
    assert "h = 0.001 s" in msg and "Ra/La = 6666.67 1/s" in msg and "2.785" in msg
    assert "h ≤ 0.000418 s" in msg
    # the limit is the model's own: a smaller inductance makes 1e-4 s unstable too
    fast = model.with_params(La=model.params.La / 10)
    with pytest.raises(SimulationError, match="h·\\|λ\\| = 6.667 > 2.785"):
        simulate(fast, fast.state(fast.platform.home), [3.357] * 6, 0.01, fixed_step=1e-4,
                 fixed_method="rk4")  # fmt: skip
    # Radau IIA is A-stable and force mode has no electrical pole: no check
    res = simulate(model, x0, [3.357] * 6, 0.01, fixed_step=1e-3, fixed_method="radau5")
    assert res.status == 0
    res = simulate(model, x0, model.holding_forces(model.platform.home), 0.01, mode="force",
                   fixed_step=1e-3, fixed_method="rk4")  # fmt: skip
    assert res.success
