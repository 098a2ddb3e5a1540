"""The compiled 3-2-1 model (hexadyn.dynamics.compiled.FastOrthogonalModel) against OrthogonalModel, the
numpy twin (issue 10 "Checks"): rhs and forward dynamics ≤ 1e-12 relative on 1 000 random
states, the same errors."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.errors import StateError, WorkspaceError

pytest.importorskip("numba")

from hexadyn.dynamics.compiled import FastOrthogonalModel, compile_model  # noqa: E402

N = 1000
TOL = 1e-12


@pytest.fixture(scope="module")
def models():
    model = hd.OrthogonalModel(hd.preset("liu2012"))
    return model, compile_model(model)


def random_states(model, n, seed=0):
    rng = np.random.default_rng(seed)
    home = model.platform.home
    pos = home.position + rng.uniform(-0.01, 0.01, (n, 3))
    poses = hd.Pose.from_angles(pos, rng.uniform(-0.05, 0.05, (n, 3)))
    X = np.array([model.state(poses[k]) for k in range(n)])
    X[:, 3:7] *= rng.uniform(0.8, 1.2, (n, 1))  # the rhs uses q/|q|
    X[:, 7:13] = rng.normal(0, 0.3, (n, 6))
    F = rng.normal(10.0, 5.0, (n, 6))
    return X, F


def test_compile_model_gives_the_compiled_3_2_1(models):
    model, fast = models
    assert isinstance(fast, FastOrthogonalModel) and fast.model is model
    assert fast.platform is model.platform


def test_rhs_equals_numpy_twin_on_1000_states(models):
    model, fast = models
    X, F = random_states(model, N)
    A = np.array([fast.rhs(0.0, x, f) for x, f in zip(X, F, strict=True)])
    B = np.array([model.rhs(0.0, x, f) for x, f in zip(X, F, strict=True)])
    for s in (slice(0, 3), slice(3, 7), slice(7, 10), slice(10, 13)):
        assert np.max(np.abs(A[:, s] - B[:, s])) <= TOL * np.max(np.abs(B[:, s]))
    assert np.max(np.abs(fast.rhs_batch(X, F) - A)) == 0.0


def test_forward_dynamics_equals_numpy_twin(models):
    model, fast = models
    X, F = random_states(model, 200, seed=1)
    for x, f in zip(X, F, strict=True):
        pose, v = model.unpack(x)
        a, b = fast.forward_dynamics(pose, v, f), model.forward_dynamics(pose, v, f)
        assert np.max(np.abs(a - b)) <= TOL * np.max(np.abs(b))


def test_same_errors(models):
    model, fast = models
    x = model.state(model.platform.home)
    F = np.ones(6)
    for bad in ((x[:12], F), (x, F[:5]), (np.r_[np.nan, x[1:]], F), (x, np.r_[F[:5], np.inf])):
        with pytest.raises(StateError):
            model.rhs(0.0, *bad)
        with pytest.raises(StateError):
            fast.rhs(0.0, *bad)
    far = x.copy()
    far[0] += 5.0  # rods cannot reach
    with pytest.raises(WorkspaceError):
        model.rhs(0.0, far, F)
    with pytest.raises(WorkspaceError, match="cannot reach"):
        fast.rhs(0.0, far, F)
    with pytest.raises(WorkspaceError, match="row 1"):
        fast.rhs_batch(np.vstack([x, far]), F)
