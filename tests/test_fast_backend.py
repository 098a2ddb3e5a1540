"""simulate()'s backends (issue 10): "numpy", "auto" (the compiled twin), method="compiled";
and the numpy path without numba (a subprocess where ``import numba`` fails)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.errors import SimulationError
from hexadyn.scenarios import initial_state, scenario
from hexadyn.simulate import Step

ROOT = Path(__file__).resolve().parents[1]


def test_numpy_backend_runs_the_model_itself(model):
    from hexadyn.fast.hook import solver_model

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
    from hexadyn.fast import compile_model, supports
    from hexadyn.fast.hook import solver_model

    class MyLegs(PaperLegs):
        pass

    m2 = model.with_legs(MyLegs(0.135, 0.00593, 0.1772, 2 / 3))
    assert not supports(m2)
    assert compile_model(m2).backend == "numpy"
    assert solver_model(m2, "auto", "Radau", scenario(1).inputs, None) is m2


_NO_NUMBA = r"""
import sys
sys.modules["numba"] = None  # import numba raises ImportError
import numpy as np
import hexadyn as hd
from hexadyn.fast import BackendError, compile_model, numba_available
from hexadyn.fast.integrate import integrate
from hexadyn.errors import SimulationError
assert not numba_available()
m = hd.BondGraphModel(hd.preset("yildiz2012"))
f = compile_model(m)
assert f.backend == "numpy" and f.model is m
home = m.platform.home
x, u = m.state(home), m.holding_voltages(home)
assert np.array_equal(f.rhs(0.0, x, u), m.rhs(0.0, x, u))
for call in (lambda: compile_model(m, backend="numba"), lambda: integrate(m, x, u, (0, 0.1))):
    try:
        call()
    except BackendError as exc:
        assert "numba" in str(exc)
    else:
        raise AssertionError("no BackendError without numba")
try:
    hd.simulate(m, x, u, 0.01, backend="numba")
except SimulationError as exc:
    assert "numba" in str(exc)
else:
    raise AssertionError("backend='numba' ran without numba")
res = hd.simulate(m, x, [3.662] * 6, 0.05)  # backend="auto" falls back to numpy
assert res.success
L, K = hd.fast.inverse_kinematics_batch(m.platform, hd.Pose(np.tile(home.position, (3, 1)),
                                                            np.tile(home.rotation, (3, 1, 1))))
assert L.shape == (3, 6)
import pytest
sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", "src/hexadyn/fast",
                      "tests/test_fast.py", "tests/test_fast_integrate.py",
                      "tests/test_fast_orthogonal.py", "tests/test_fast_two_body.py"]))
"""


def test_numpy_path_without_numba():
    """The package, simulate and this issue's tests (skipping) work where numba is missing."""
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    out = subprocess.run(
        [sys.executable, "-c", _NO_NUMBA],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    assert "skipped" in out.stdout
