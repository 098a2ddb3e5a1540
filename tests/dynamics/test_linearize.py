"""The papers' Φ and the full linearisation (hexadyn.dynamics.linearize and its kernels)
against the batched numpy formulation of tests/reference/phi_numpy.py, finite differences of
the rhs, and the numbers of docs/model.md §11."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.dynamics.linearize import MINIMAL_STATE_NAMES, state_matrices
from hexadyn.errors import KinematicsError, StateError
from reference.minimal_coordinates import minimal_jacobian_fd
from reference.phi_numpy import full_matrices as reference_full_matrices
from reference.phi_numpy import phi_matrices as reference_phi
from reference.phi_numpy import phi_with_inertia

JIT_OFF = os.environ.get("NUMBA_DISABLE_JIT", "0") == "1"
#: random poses per comparison (fewer when the kernels run as plain Python)
N = 40 if JIT_OFF else 1000
P5 = hd.Pose.identity([0.0, 0.0, 0.45])


def random_poses(model, n, seed=0):
    """n poses about home: ±30 mm, ±0.15 rad."""
    rng = np.random.default_rng(seed)
    home = model.platform.home
    pos = home.position + rng.uniform(-0.03, 0.03, (n, 3))
    return hd.Pose.from_angles(pos, rng.uniform(-0.15, 0.15, (n, 3)))


def block_rel(a, b):
    """max over the four 6×6 blocks of max|a − b| / max|b|."""
    worst = 0.0
    for r in (slice(0, 6), slice(6, 12)):
        for c in (slice(0, 6), slice(6, 12)):
            worst = max(
                worst, np.max(np.abs(a[..., r, c] - b[..., r, c])) / np.max(np.abs(b[..., r, c]))
            )
    return worst


def fd_phi(model, pose, h=1e-6):
    """Central-difference Jacobian (12, 12) of the rhs over [ω, ṫ, i] at rest at the holding
    currents."""
    x0 = model.state(pose)
    u0 = model.holding_voltages(pose)
    J = np.empty((12, 12))
    for j in range(12):
        xp, xm = x0.copy(), x0.copy()
        xp[7 + j] += h
        xm[7 + j] -= h
        J[:, j] = (model.rhs(0.0, xp, u0)[7:] - model.rhs(0.0, xm, u0)[7:]) / (2 * h)
    return J


@pytest.mark.pure_python
def test_state_matrix_eigenvalues_at_p5(model):
    """docs/model.md §11.1: P5 mechanical roots −2.276 (×2), −11.138, −27.396 (×2), −30.620."""
    lam = np.sort(np.linalg.eigvals(model.state_matrix(P5)).real)[::-1]
    np.testing.assert_allclose(
        lam[:6], [-2.2757, -2.2757, -11.1379, -27.3963, -27.3963, -30.6205], atol=1e-4
    )
    np.testing.assert_allclose(  # the electrical cluster
        lam[6:], [-6636.2, -6639.4, -6639.4, -6655.6, -6664.4, -6664.4], atol=0.05
    )


@pytest.mark.pure_python
@pytest.mark.parametrize("preset", ["yildiz2012", "yildiz2012_damped"])
def test_state_matrices_equal_numpy_reference(preset):
    """The kernel against the batched numpy Φ on random poses, ≤ 1e-12 per block; also with
    a non-diagonal platform inertia."""
    m = hd.BondGraphModel(hd.preset(preset))
    mi = m.with_params(I_P=[[0.02, 0.001, 0.0], [0.001, 0.015, 0.0], [0.0, 0.0, 0.009]])
    for mod in (m, mi):
        poses = random_poses(mod, N, seed=8)
        assert block_rel(state_matrices(mod, poses), reference_phi(mod, poses)) <= 1e-12


def test_single_pose_equals_batch_row(model):
    poses = random_poses(model, 5, seed=1)
    batch = state_matrices(model, poses)
    for k in range(5):
        np.testing.assert_array_equal(model.state_matrix(poses[k]), batch[k])
    assert model.state_matrix(poses[0]).shape == (12, 12)


@pytest.mark.parametrize("preset", ["yildiz2012_twobody", "yildiz2012_damped"])
def test_state_matrices_equal_reference_assembly_on_the_models_inertia(preset):
    """Both leg models: the kernel against the numpy assembly of Φ from the leg geometry and
    the model's own Ĩ (model.virtual_inertia), ≤ 1e-12 per block."""
    m = hd.BondGraphModel(hd.preset(preset))
    poses = random_poses(m, 50, seed=2)
    M = np.stack([m.virtual_inertia(poses[k]) for k in range(50)])
    assert block_rel(state_matrices(m, poses), phi_with_inertia(m, poses, M)) <= 1e-12


@pytest.mark.parametrize("name", ["P1", "P5", "P6", "P11"])
def test_phi_eigenvalues_against_fd_jacobian_of_rhs(model, name):
    """Eigenvalues of Φ against a central-difference Jacobian of the rhs over [ω, ṫ, i] at
    rest at the holding currents, ≤ 1e-6 relative."""
    pose = hd.Pose.identity(hd.table1_points()[int(name[1:]) - 1])
    ev_fd = np.sort_complex(np.linalg.eigvals(fd_phi(model, pose)))
    ev = np.sort_complex(np.linalg.eigvals(model.state_matrix(pose)))
    assert np.max(np.abs(ev_fd - ev) / np.abs(ev)) <= 1e-6


def test_two_body_phi_against_fd_jacobian_of_rhs():
    model = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    pose = model.platform.home
    ev_fd = np.sort_complex(np.linalg.eigvals(fd_phi(model, pose)))
    ev = np.sort_complex(np.linalg.eigvals(model.state_matrix(pose)))
    assert np.max(np.abs(ev_fd - ev) / np.abs(ev)) <= 1e-6


def test_input_matrix(model):
    B = model.input_matrix()
    np.testing.assert_array_equal(B[:6], 0.0)
    np.testing.assert_array_equal(B[6:], np.eye(6) / model.params.La)


def test_degenerate_leg_names_the_pose_of_the_batch(model):
    """A platform joint on its base joint (a leg of zero length to round-off): Φ is not
    defined there, and the error names the pose (SingularityError is a KinematicsError)."""
    plat = model.platform
    t = plat.base_points[0] - plat.platform_points[0]  # joint 1 on its base joint, R = E
    poses = hd.Pose.identity(np.array([[0.0, 0.0, 0.4], t]))
    with pytest.raises(KinematicsError, match="^pose 1 of the batch: "):
        state_matrices(model, poses)
    with pytest.raises(KinematicsError, match="^(a leg has zero length|the virtual inertia)"):
        model.state_matrix(poses[1])


# --------------------------------------------------------------------------- full linearisation


def test_linearisation_at_home_is_a_saddle(model):
    """docs/model.md §11.3: +4.415 (×2), +2.842, +0.123, −0.152 (×2) at home."""
    home = model.platform.home
    A, B = model.linearize(model.state(home), model.holding_voltages(home))
    lam = np.sort(np.linalg.eigvals(A).real)[::-1]
    np.testing.assert_allclose(lam[:6], [4.4151, 4.4151, 2.8424, 0.1231, -0.1521, -0.1521],
                               atol=1e-4)  # fmt: skip
    assert A.shape == (18, 18) and B.shape == (18, 6)
    np.testing.assert_array_equal(B[12:], np.eye(6) / model.params.La)
    np.testing.assert_array_equal(B[:12], 0.0)
    assert len(MINIMAL_STATE_NAMES) == 18 and MINIMAL_STATE_NAMES[12] == "i_1"


@pytest.mark.parametrize("preset", ["yildiz2012", "yildiz2012_damped"])
def test_linearisation_at_rest_equals_hessian_form(preset):
    """The chain rule on the model's Jacobian against the analytic Hessian form of the
    reference at the holding equilibrium, ≤ 1e-12 of max |A|."""
    m = hd.BondGraphModel(hd.preset(preset))
    poses = random_poses(m, 6, seed=2)
    ref = reference_full_matrices(m, poses)
    for k in range(6):
        A, _ = m.linearize(m.state(poses[k]), m.holding_voltages(poses[k]))
        assert np.abs(A - ref[k]).max() <= 1e-12 * np.abs(ref[k]).max()


@pytest.mark.parametrize("preset", ["yildiz2012", "yildiz2012_damped", "yildiz2012_twobody"])
def test_linearisation_in_motion_against_finite_differences(preset):
    """Away from rest (a twist, currents off the holding values, |q| ≠ 1): the chain rule
    against central differences of the minimal-coordinate system built from the rhs."""
    m = hd.BondGraphModel(hd.preset(preset))
    rng = np.random.default_rng(4)
    pose = random_poses(m, 1, seed=3)[0]
    x = m.state(pose, rng.normal(0, 0.3, 6), m.holding_currents(pose) + rng.normal(0, 0.2, 6))
    u = m.holding_voltages(pose) + rng.normal(0, 0.5, 6)
    A, _ = m.linearize(x, u)
    Afd = minimal_jacobian_fd(m, x, u)
    assert np.abs(A - Afd).max() <= 1e-6 * np.abs(A).max()
    x2 = x.copy()
    x2[3:7] *= 1.3  # the rhs uses q/|q|: the same linearisation
    np.testing.assert_allclose(m.linearize(x2, u)[0], A, rtol=0, atol=1e-12 * np.abs(A).max())


def test_linearize_rejects_bad_states(model):
    x = model.state(model.platform.home)
    u = model.holding_voltages(model.platform.home)
    for bad in (x[:18], np.r_[x[:3], 0, 0, 0, 0, x[7:]], np.r_[x[:5], np.nan, x[6:]]):
        with pytest.raises(StateError):
            model.linearize(bad, u)


_PLAIN_PYTHON = textwrap.dedent(
    """
    import numpy as np, hexadyn as hd
    m = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    home = m.platform.home
    A, _ = m.linearize(m.state(home), m.holding_voltages(home))
    print(repr(np.r_[m.state_matrix(home).ravel(), A.ravel()].tolist()))
    """
)


@pytest.mark.skipif(JIT_OFF, reason="compares against the compiled kernels")
def test_kernels_run_as_plain_python(damped):
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    res = subprocess.run(
        [sys.executable, "-c", _PLAIN_PYTHON], env=env, capture_output=True, text=True, check=True
    )
    plain = np.array(eval(res.stdout))  # noqa: S307 (our own subprocess's list of floats)
    home = damped.platform.home
    A, _ = damped.linearize(damped.state(home), damped.holding_voltages(home))
    compiled = np.r_[damped.state_matrix(home).ravel(), A.ravel()]
    np.testing.assert_allclose(plain, compiled, rtol=1e-12, atol=1e-12 * np.abs(compiled).max())
