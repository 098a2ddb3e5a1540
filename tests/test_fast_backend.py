"""simulate()'s backends (issue 10): "numpy", "auto" (the compiled twin), method="compiled";
and the numpy path without numba (a subprocess where ``import numba`` fails)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.errors import SimulationError
from hexadyn.simulation.driver import Step
from hexadyn.simulation.scenarios import initial_state, scenario

ROOT = Path(__file__).resolve().parents[1]


def test_numpy_backend_runs_the_model_itself(model):
    from hexadyn.simulation.solver_model import solver_model

    sched = scenario(1).inputs
    assert solver_model(model, "numpy", "Radau", sched, None) is model
    with pytest.raises(SimulationError, match="backend must be"):
        hd.simulate(model, initial_state(model), sched, 0.01, backend="fast")


def test_backends_agree_on_scenario_2(model):
    pytest.importorskip("numba")
    x0 = initial_state(model)
    kw = dict(rtol=1e-10, atol=1e-12, stop_at_stroke=False)
    ref = hd.simulate(model, x0, scenario(2).inputs, 1.0, backend="numpy", **kw)
    auto = hd.simulate(model, x0, scenario(2).inputs, 1.0, backend="auto", **kw)
    comp = hd.simulate(model, x0, scenario(2).inputs, 1.0, method="compiled", **kw)
    for res in (auto, comp):
        assert res.success and res.model is model
        assert np.max(np.abs(res.x[-1, :3] - ref.x[-1, :3])) <= 1e-9
        assert res.energy_balance() <= 1e-8
    assert "compiled" in comp.method


def test_compiled_method_with_a_step_and_the_stroke_stop(model):
    pytest.importorskip("numba")
    x0 = initial_state(model)
    hold = model.holding_voltages(model.platform.home)
    u = Step(0.3, hold, scenario(4).voltages)
    kw = dict(rtol=1e-10, atol=1e-12)
    ref = hd.simulate(model, x0, u, 2.5, backend="numpy", **kw)
    comp = hd.simulate(model, x0, u, 2.5, method="compiled", **kw)
    assert ref.status == 1 and comp.status == 1
    assert comp.events[-1].kind == ref.events[-1].kind
    assert comp.events[-1].leg == ref.events[-1].leg
    assert comp.t[-1] == pytest.approx(ref.t[-1], abs=1e-8)
    assert np.max(np.abs(comp.x[-1, :3] - ref.x[-1, :3])) <= 1e-8


def test_compiled_method_needs_piecewise_constant_inputs(model):
    x0 = initial_state(model)
    with pytest.raises(SimulationError, match="piecewise-constant"):
        hd.simulate(model, x0, lambda t, x: np.full(6, 3.4), 0.1, method="compiled")
    with pytest.raises(SimulationError, match="needs backend"):
        hd.simulate(model, x0, scenario(1).inputs, 0.1, method="compiled", backend="numpy")


def test_custom_leg_model_stays_on_numpy(model):
    """No compiled kernels for other leg models: 'auto' runs the model itself."""
    from hexadyn.dynamics import PaperLegs
    from hexadyn.dynamics.compiled import compile_model, supports
    from hexadyn.simulation.solver_model import solver_model

    class MyLegs(PaperLegs):
        pass

    m2 = model.with_legs(MyLegs(0.135, 0.00593, 0.1772, 2 / 3))
    assert not supports(m2)
    assert compile_model(m2).backend == "numpy"
    assert solver_model(m2, "auto", "Radau", scenario(1).inputs, None) is m2
