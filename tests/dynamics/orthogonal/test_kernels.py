"""The 3-2-1 kernels (hexadyn.dynamics.orthogonal.kernels, called by OrthogonalModel) against
the plain-numpy formulation in tests/reference/orthogonal_numpy.py: ≤ 1e-12 relative on
random states; the data-vector layout; the errors; the same source as plain Python."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import hexadyn as hd
import hexadyn.dynamics.orthogonal.kernels as k
from hexadyn.dynamics.orthogonal.model import (
    angles_xyz,
    rate_matrix,
    rate_matrix_dot,
    rotation_xyz,
)
from hexadyn.errors import StateError, WorkspaceError
from reference.orthogonal_numpy import NumpyOrthogonal
from reference.orthogonal_numpy import angles_xyz as ref_angles_xyz
from reference.orthogonal_numpy import rate_matrix as ref_rate_matrix
from reference.orthogonal_numpy import rate_matrix_dot as ref_rate_matrix_dot
from reference.orthogonal_numpy import rotation_xyz as ref_rotation_xyz

#: the whole module also runs with NUMBA_DISABLE_JIT=1 (make test's plain-Python sample)
pytestmark = pytest.mark.pure_python

N = 1000
TOL = 1e-12


@pytest.fixture(scope="module")
def model():
    return hd.OrthogonalModel(hd.preset("liu2012"))


@pytest.fixture(scope="module")
def ref(model):
    return NumpyOrthogonal.of(model)


def random_states(model, n, seed=0):
    """States near home (±1 cm, ±0.05 rad), quaternions not unit, random twists; forces."""
    rng = np.random.default_rng(seed)
    home = model.platform.home
    pos = home.position + rng.uniform(-0.01, 0.01, (n, 3))
    poses = hd.Pose.from_angles(pos, rng.uniform(-0.05, 0.05, (n, 3)))
    X = np.array([model.state(poses[j]) for j in range(n)])
    X[:, 3:7] *= rng.uniform(0.8, 1.2, (n, 1))  # the rhs uses q/|q|
    X[:, 7:13] = rng.normal(0, 0.3, (n, 6))
    F = rng.normal(10.0, 5.0, (n, 6))
    return X, F


def random_coordinates(n, seed=0):
    rng = np.random.default_rng(seed)
    scale_q = np.r_[[0.05] * 3, [0.1] * 3]
    scale_qd = np.r_[[0.3] * 3, [0.5] * 3]
    return (
        rng.uniform(-1, 1, (n, 6)) * scale_q,
        rng.uniform(-1, 1, (n, 6)) * scale_qd,
        rng.normal(size=(n, 6)),
    )


def close(a, b, tol=TOL):
    """max |a − b| ≤ tol · max |b|."""
    a, b = np.asarray(a), np.asarray(b)
    return np.max(np.abs(a - b)) <= tol * max(np.max(np.abs(b)), 1e-300)


def test_rhs_matches_reference_on_1000_states(model, ref):
    X, F = random_states(model, N)
    A = np.array([model.rhs(0.0, x, f) for x, f in zip(X, F, strict=True)])
    B = np.array([ref.rhs(x, f) for x, f in zip(X, F, strict=True)])
    for s in (slice(0, 3), slice(3, 7), slice(7, 10), slice(10, 13)):
        assert close(A[:, s], B[:, s])
    assert np.array_equal(model.rhs_batch(X, F), A)


def test_forward_and_inverse_dynamics_match_reference(model, ref):
    X, F = random_states(model, 200, seed=1)
    rng = np.random.default_rng(2)
    for x, f in zip(X, F, strict=True):
        pose, v = model.unpack(x)
        t, R = pose.position, pose.rotation
        assert close(model.forward_dynamics(pose, v, f), ref.forward_dynamics(t, R, v, f))
        a = rng.normal(size=6)
        assert close(model.inverse_dynamics(pose, v, a), ref.inverse_dynamics(t, R, v, a))
        assert close(model.jacobian(pose), ref.jacobian(t, R))
        assert close(model.wrench(pose, f), ref.jacobian(t, R).T @ f)
        assert close(model.drive_rates(x), ref.jacobian(t, R) @ v)


def test_quantities_in_coordinates_match_reference(model, ref):
    Q, QD, QDD = random_coordinates(200, seed=3)
    for q, qd, qdd in zip(Q, QD, QDD, strict=True):
        F = model.equilibrium_forces(model.pose_from_coordinates(q)) + qdd
        assert close(model.coordinate_jacobian(q), ref.coordinate_jacobian(q))
        assert close(model.mass_matrix_q(q), ref.mass_matrix_q(q))
        assert close(model.forward_dynamics_q(q, qd, F), ref.forward_dynamics_q(q, qd, F))
        assert close(model.inverse_dynamics_q(q, qd, qdd), ref.inverse_dynamics_q(q, qd, qdd))
        x = model.state_from_coordinates(q, qd)
        for got, want in zip(model.coordinates(x), ref.coordinates(x), strict=True):
            assert close(got, want)
        assert model.kinetic_energy(x) == pytest.approx(ref.kinetic_energy(x), rel=TOL)
        assert close(model.rod_tilt_of_state(x), ref.rod_tilt_of_state(x))


def test_mass_matrix_is_that_of_the_inverse_dynamics(model):
    """At q̇ = 0: F(q̈) − F(0) = J_q⁻ᵀ M_q q̈ (the Lagrange form's inertia term)."""
    Q, _, QDD = random_coordinates(20, seed=4)
    z = np.zeros(6)
    for q, qdd in zip(Q, QDD, strict=True):
        dF = model.inverse_dynamics_q(q, z, qdd) - model.inverse_dynamics_q(q, z, z)
        J = model.coordinate_jacobian(q)
        assert close(J.T @ dF, model.mass_matrix_q(q) @ qdd, 1e-13)


def test_angle_helpers_match_reference():
    rng = np.random.default_rng(5)
    for _ in range(50):
        th, thd = rng.uniform(-1.2, 1.2, 3), rng.normal(size=3)
        np.testing.assert_array_equal(rotation_xyz(th), ref_rotation_xyz(th))
        np.testing.assert_array_equal(rate_matrix(th), ref_rate_matrix(th))
        np.testing.assert_array_equal(rate_matrix_dot(th, thd), ref_rate_matrix_dot(th, thd))
    Rs = np.array([ref_rotation_xyz(th) for th in rng.uniform(-1.2, 1.2, (24, 3))])
    Rs = Rs.reshape(2, 3, 4, 3, 3)
    assert angles_xyz(Rs).shape == (2, 3, 4, 3)
    np.testing.assert_allclose(angles_xyz(Rs), ref_angles_xyz(Rs), rtol=0, atol=1e-15)


def test_data_vector_layout(model):
    """pack() writes every named field where the kernels read it."""
    data = model.data
    packed = data.pack()
    assert packed.shape == (k.N_DATA,)
    b, p, e, c, M, g, inertia, inertia_inv = getattr(k._fields, "py_func", k._fields)(packed)
    np.testing.assert_array_equal(b, model.platform.base_points)
    np.testing.assert_array_equal(p, model.platform.platform_points)
    np.testing.assert_array_equal(e, model.platform.legs.axes)
    np.testing.assert_array_equal(c, np.broadcast_to(model.platform.legs.rod_lengths, (6,)))
    assert M == model.mass
    np.testing.assert_array_equal(g, model.gravity)
    np.testing.assert_array_equal(g, [0.0, 0.0, -model.g])
    np.testing.assert_array_equal(inertia, model.inertia)
    np.testing.assert_array_equal(inertia_inv, np.linalg.inv(model.inertia))
    heavy = model.with_params(mass=8.0)
    assert heavy.data.mass == 8.0 and heavy.data.pack()[k.OFFSET_MASS] == 8.0


def test_errors(model):
    x = model.state(model.platform.home)
    F = np.ones(6)
    for bad in ((x[:12], F), (x, F[:5]), (np.r_[np.nan, x[1:]], F), (x, np.r_[F[:5], np.inf])):
        with pytest.raises(StateError):
            model.rhs(0.0, *bad)
    with pytest.raises(StateError, match="expects"):
        model.rhs(0.0, np.tile(x, (2, 1)), F)
    zero = x.copy()
    zero[3:7] = 0.0
    with pytest.raises(StateError, match="quaternion"):
        model.rhs(0.0, zero, F)
    far = x.copy()
    far[0] += 5.0  # rods cannot reach
    with pytest.raises(WorkspaceError, match="cannot reach"):
        model.rhs(0.0, far, F)
    with pytest.raises(WorkspaceError, match="row 1"):
        model.rhs_batch(np.vstack([x, far]), F)
    with pytest.raises(StateError):
        model.rhs_batch(x, F)
    with pytest.raises(WorkspaceError):
        model.inverse_dynamics_q([0, 5.0, 0, 0, 0, 0], np.zeros(6), np.zeros(6))


_PLAIN_PYTHON = textwrap.dedent(
    """
    import json
    import numpy as np, hexadyn as hd
    import hexadyn.dynamics.orthogonal.kernels as k
    assert not hasattr(k.rhs, "py_func"), "numba is still compiling"
    m = hd.OrthogonalModel(hd.preset("liu2012"))
    q = np.array([0.01, -0.02, 0.015, 0.05, -0.04, 0.03])
    qd = np.array([0.1, 0.2, -0.1, 0.3, -0.2, 0.1])
    x = m.state_from_coordinates(q, qd)
    F = m.equilibrium_forces(m.platform.home) + 0.5
    out = np.concatenate([m.rhs(0.0, x, F), m.inverse_dynamics_q(q, qd, qd),
                          m.coordinate_jacobian(q).ravel(), m.rhs_batch(x[None], F)[0]])
    print(json.dumps(out.tolist()))
    """
)


def test_kernels_run_as_plain_python(model):
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    res = subprocess.run(
        [sys.executable, "-c", _PLAIN_PYTHON], env=env, capture_output=True, text=True, check=True
    )
    plain = np.array(json.loads(res.stdout))
    q = np.array([0.01, -0.02, 0.015, 0.05, -0.04, 0.03])
    qd = np.array([0.1, 0.2, -0.1, 0.3, -0.2, 0.1])
    x = model.state_from_coordinates(q, qd)
    F = model.equilibrium_forces(model.platform.home) + 0.5
    compiled = np.concatenate(
        [
            model.rhs(0.0, x, F),
            model.inverse_dynamics_q(q, qd, qd),
            model.coordinate_jacobian(q).ravel(),
            model.rhs_batch(x[None], F)[0],
        ]
    )
    np.testing.assert_allclose(plain, compiled, rtol=1e-13, atol=1e-15)
