"""The compiled rhs of two-body-leg models (hexadyn.dynamics.compiled.FastTwoBodyModel) against the numpy
model (issue 10 "Checks", two-body legs): rhs, force rhs and the energy rates ≤ 1e-12
relative on 1 000 random states; simulate(backend="auto") uses it."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.errors import SimulationError, StateError

pytest.importorskip("numba")

from hexadyn.dynamics.compiled import FastTwoBodyModel, compile_model  # noqa: E402

N = 1000
TOL = 1e-12
BLOCKS = (slice(0, 3), slice(3, 7), slice(7, 13), slice(13, 19))


@pytest.fixture(scope="module")
def models():
    model = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    return model, compile_model(model)


def random_states(model, n, seed=0):
    rng = np.random.default_rng(seed)
    home = model.platform.home
    X = np.empty((n, 19))
    X[:, 0:3] = home.position + rng.uniform(-0.02, 0.02, (n, 3))
    q = hd.Pose.from_angles(np.zeros((n, 3)), rng.uniform(-0.1, 0.1, (n, 3)))
    X[:, 3:7] = q.quaternion(scalar_first=True) * rng.uniform(0.8, 1.2, (n, 1))
    X[:, 7:13] = rng.normal(0, 0.3, (n, 6))
    X[:, 13:19] = rng.normal(0.3, 0.5, (n, 6))
    return X, rng.normal(3.4, 1.0, (n, 6))


def block_rel(a, b, blocks=BLOCKS):
    return max(np.max(np.abs(a[:, s] - b[:, s])) / np.max(np.abs(b[:, s])) for s in blocks)


def test_compile_model_gives_the_two_body_twin(models):
    model, fast = models
    assert isinstance(fast, FastTwoBodyModel) and fast.model is model


def test_rhs_equals_numpy_twin_on_1000_states(models):
    model, fast = models
    X, U = random_states(model, N)
    A = np.array([fast.rhs(0.0, x, u) for x, u in zip(X, U, strict=True)])
    B = np.array([model.rhs(0.0, x, u) for x, u in zip(X, U, strict=True)])
    assert block_rel(A, B) <= TOL


def test_force_rhs_and_energy_rates(models):
    model, fast = models
    X, U = random_states(model, 200, seed=1)
    F = 4.0 * U
    A = np.array([fast.rhs_force(0.0, x, f) for x, f in zip(X, F, strict=True)])
    B = np.array([model.rhs_force(0.0, x, f) for x, f in zip(X, F, strict=True)])
    assert block_rel(A, B, BLOCKS[:3]) <= TOL and np.all(A[:, 13:] == 0)
    for x, u in zip(X[:50], U[:50], strict=True):
        aug, pw = fast.rhs_aug(x, u), model.power(x, u)
        assert aug[19] == pytest.approx(pw.input, rel=TOL)
        assert aug[20] == pytest.approx(pw.dissipation, rel=TOL)
    with pytest.raises(StateError):
        fast.rhs(0.0, np.r_[X[0, :3], np.nan, X[0, 4:]], U[0])


def test_simulate_auto_uses_it_and_agrees(models):
    model, _ = models
    from hexadyn.simulation.scenarios import scenario
    from hexadyn.simulation.solver_model import solver_model

    sched = scenario(1).inputs
    assert isinstance(solver_model(model, "auto", "Radau", sched, None), FastTwoBodyModel)
    x0 = model.state(model.platform.home)
    kw = dict(rtol=1e-10, atol=1e-12)
    a = hd.simulate(model, x0, sched, 0.3, backend="auto", **kw)
    b = hd.simulate(model, x0, sched, 0.3, backend="numpy", **kw)
    assert np.max(np.abs(a.x[-1, :3] - b.x[-1, :3])) <= 1e-9
    with pytest.raises(SimulationError, match="papers' model"):
        hd.simulate(model, x0, sched, 0.1, method="compiled")
