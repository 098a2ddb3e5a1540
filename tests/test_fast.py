"""hexadyn.dynamics.compiled against its numpy twins (issue 10 "Checks"): the compiled rhs, force rhs,
exact Jacobian, forward dynamics, power, batched rhs, batched IK and batched Φ equal the numpy
model to ≤ 1e-12 relative on ≥ 1 000 random states; the same errors for bad input.

Relative error: per block of the result (state blocks t | q | v | i, Jacobian blocks of those
rows and columns), max|fast − numpy| / max|numpy| over the block (a block that is zero in
the numpy twin must be zero to 1e-12 of its row block's scale).
"""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.analysis.stability import phi_matrices
from hexadyn.dynamics.leg_motion import rotation_from_quaternion
from hexadyn.errors import SingularityError, StateError

pytest.importorskip("numba")

from hexadyn.analysis.batch import inverse_kinematics_batch, phi_batch  # noqa: E402
from hexadyn.dynamics.compiled import FastModel, compile_model  # noqa: E402

N = 1000
TOL = 1e-12
BLOCKS = (slice(0, 3), slice(3, 7), slice(7, 13), slice(13, 19))


@pytest.fixture(scope="module", params=["yildiz2012", "yildiz2012_damped"])
def models(request):
    model = hd.BondGraphModel(hd.preset(request.param))
    return model, compile_model(model)


def random_states(model, n, seed=0):
    """n states around home: ±30 mm, tilts ±0.15 rad, |q| in [0.8, 1.2] (the rhs uses q/|q|),
    twists ~0.5 rad/s | m/s, currents ~0.5 A; voltages ~3 V."""
    rng = np.random.default_rng(seed)
    home = model.platform.home
    X = np.empty((n, 19))
    X[:, 0:3] = home.position + rng.uniform(-0.03, 0.03, (n, 3))
    ang = rng.uniform(-0.15, 0.15, (n, 3))
    q = hd.Pose.from_angles(np.zeros((n, 3)), ang).quaternion(scalar_first=True)
    X[:, 3:7] = q * rng.uniform(0.8, 1.2, (n, 1))
    X[:, 7:13] = rng.normal(0, 0.5, (n, 6))
    X[:, 13:19] = rng.normal(0.3, 0.5, (n, 6))
    U = rng.normal(3.4, 1.0, (n, 6))
    return X, U


def block_rel(a, b, blocks=BLOCKS):
    return max(np.max(np.abs(a[..., s] - b[..., s])) / np.max(np.abs(b[..., s])) for s in blocks)


def test_compile_model_gives_the_compiled_twin(models):
    model, fast = models
    assert isinstance(fast, FastModel) and fast.backend == "numba"
    assert fast.model is model
    assert fast.platform is model.platform  # delegation
    assert compile_model(fast).model is model


def test_rhs_equals_numpy_twin_on_1000_states(models):
    model, fast = models
    X, U = random_states(model, N)
    A = np.array([fast.rhs(0.0, x, u) for x, u in zip(X, U, strict=True)])
    B = np.array([model.rhs(0.0, x, u) for x, u in zip(X, U, strict=True)])
    assert block_rel(A, B) <= TOL
    # the batched kernel is the same code, threaded
    assert block_rel(fast.rhs_batch(X, U), B) <= TOL


def test_rhs_force_equals_numpy_twin(models):
    model, fast = models
    X, U = random_states(model, N, seed=1)
    F = 4.0 * U
    A = np.array([fast.rhs_force(0.0, x, f) for x, f in zip(X, F, strict=True)])
    B = np.array([model.rhs_force(0.0, x, f) for x, f in zip(X, F, strict=True)])
    assert np.all(A[:, 13:] == 0.0)
    assert block_rel(A, B, BLOCKS[:3]) <= TOL
    assert block_rel(fast.rhs_batch(X, F, mode="force"), B, BLOCKS[:3]) <= TOL


def _jac_rel(A, B):
    worst = 0.0
    for r in BLOCKS:
        row_scale = np.max(np.abs(B[..., r, :]))
        for c in BLOCKS:
            err = np.max(np.abs(A[..., r, c] - B[..., r, c]))
            scale = np.max(np.abs(B[..., r, c]))
            if scale > 0:
                worst = max(worst, err / scale)
            elif row_scale > 0:
                worst = max(worst, err / row_scale)
            else:
                assert err == 0.0
    return worst


def test_jacobian_equals_numpy_twin_on_1000_states(models):
    model, fast = models
    X, U = random_states(model, N, seed=2)
    A = np.array([fast.jacobian(0.0, x, u) for x, u in zip(X, U, strict=True)])
    B = np.array([model.jacobian(0.0, x, u) for x, u in zip(X, U, strict=True)])
    assert _jac_rel(A, B) <= TOL


def test_jacobian_against_finite_differences(models):
    """Independent of both complex-step codes: central differences of the compiled rhs."""
    model, fast = models
    X, U = random_states(model, 3, seed=3)
    for x, u in zip(X, U, strict=True):
        J = fast.jacobian(0.0, x, u)
        h = 1e-6
        Jfd = np.empty((19, 19))
        for j in range(19):
            e = np.zeros(19)
            e[j] = h
            Jfd[:, j] = (fast.rhs(0, x + e, u) - fast.rhs(0, x - e, u)) / (2 * h)
        assert np.max(np.abs(J - Jfd)) <= 1e-6 * np.max(np.abs(J))


def test_force_jacobian_equals_complex_step_of_force_rhs(models):
    model, fast = models
    x, F = random_states(model, 1, seed=4)
    x, F = x[0], 4.0 * F[0]
    J = fast.jacobian_force(0.0, x, F)
    Jn = np.empty((19, 19))
    X = np.tile(x.astype(complex), (19, 1))
    X[np.arange(19), np.arange(19)] += 1e-30j
    dx, _ = model._rhs_raw(X, F.astype(complex), force_mode=True)
    Jn = (dx.imag / 1e-30).T
    assert _jac_rel(J, Jn) <= TOL


def test_forward_dynamics_equals_numpy_twin_on_1000_states(models):
    model, fast = models
    X, U = random_states(model, N, seed=5)
    for x, u in zip(X, U, strict=True):
        pose = model.pose_of(x)
        F = 4.0 * u
        a = fast.forward_dynamics(pose, x[7:13], F)
        b = model.forward_dynamics(pose, x[7:13], F)
        assert np.max(np.abs(a - b)) <= TOL * np.max(np.abs(b))


def test_power_and_rhs_aug_equal_numpy_twin(models):
    model, fast = models
    X, U = random_states(model, 200, seed=6)
    for x, u in zip(X, U, strict=True):
        pa, pb = fast.power(x, u), model.power(x, u)
        for k in ("input", "resistive", "friction"):
            assert getattr(pa, k) == pytest.approx(getattr(pb, k), rel=TOL, abs=1e-300)
        aug = fast.rhs_aug(x, u)
        assert np.array_equal(aug[:19], fast.rhs(0.0, x, u))
        assert aug[19] == pytest.approx(pb.input, rel=TOL)
        assert aug[20] == pytest.approx(pb.dissipation, rel=TOL)


def test_energy_equals_numpy_twin(models):
    model, fast = models
    X, _ = random_states(model, 200, seed=10)
    for x in X:
        ea, eb = fast.energy(x), model.energy(x)
        for k in ("kinetic", "potential", "magnetic"):
            assert getattr(ea, k) == pytest.approx(getattr(eb, k), rel=TOL, abs=1e-300)
    with pytest.raises(StateError):
        fast.energy(np.r_[X[0, :3], 0, 0, 0, 0, X[0, 7:]])


def test_batched_ik_equals_kinematics(models):
    model, _ = models
    plat = model.platform
    X, _ = random_states(model, N, seed=7)
    poses = hd.Pose(X[:, :3], rotation_from_quaternion(X[:, 3:7]))
    L, KL = inverse_kinematics_batch(plat, poses)
    st = plat.inverse_kinematics(poses)
    assert np.max(np.abs(L - st.lengths)) <= TOL * np.max(st.lengths)
    assert np.max(np.abs(KL - plat.jacobian(poses))) <= TOL


def test_phi_batch_equals_stability_phi(models):
    model, _ = models
    X, _ = random_states(model, N, seed=8)
    poses = hd.Pose(X[:, :3], rotation_from_quaternion(X[:, 3:7]))
    A = phi_batch(model, poses)
    B = phi_matrices(model, poses)
    for r in (slice(0, 6), slice(6, 12)):
        for c in (slice(0, 6), slice(6, 12)):
            assert np.max(np.abs(A[:, r, c] - B[:, r, c])) <= TOL * np.max(np.abs(B[:, r, c]))


def test_stability_scan_with_compiled_phi_equals_numpy_scan(models, monkeypatch):
    """hd.stability_scan's hook (compiled Φ, threaded eigvals) against its numpy path."""
    import hexadyn.analysis.batch as fb

    model, _ = models
    X, _ = random_states(model, 600, seed=11)
    poses = hd.Pose(X[:, :3], rotation_from_quaternion(X[:, 3:7]))
    fast_scan = hd.stability_scan(model, poses, chunk=256)
    monkeypatch.setattr(fb, "numba_available", lambda: False)
    assert fb.compiled_phi(model, poses) is None
    ref = hd.stability_scan(model, poses)
    a, b = fast_scan.phi_eigenvalues, ref.phi_eigenvalues
    assert np.max(np.abs(a - b) / np.abs(b)) <= 1e-9


# ---------------------------------------------------------------------- same errors
def test_bad_input_raises_like_the_twin(models):
    model, fast = models
    x = model.state(model.platform.home)
    u = np.full(6, 3.357)
    for bad_x, bad_u in (
        (np.r_[x[:5], np.nan, x[6:]], u),
        (x, np.r_[u[:2], np.inf, u[3:]]),
        (x[:18], u),
        (x, u[:5]),
        (np.r_[x[:3], 0, 0, 0, 0, x[7:]], u),
        (x.tolist(), list(u)),  # lists are fine (converted)
    ):
        try:
            want = model.rhs(0.0, bad_x, bad_u)
        except StateError:
            with pytest.raises(StateError):
                fast.rhs(0.0, bad_x, bad_u)
        else:
            got = fast.rhs(0.0, bad_x, bad_u)
            assert np.max(np.abs(got - want)) <= TOL * np.max(np.abs(want))
    with pytest.raises(StateError):
        fast.rhs(0.0, x.astype(int), u)  # int zeros quaternion after truncation


def test_singular_pose_raises_singularity_error(models):
    """Flat platform in the base-joint plane: every s_z = 0, K^L singular."""
    model, fast = models
    x = model.state(model.platform.home)
    x[2] = float(model.platform.base_points[0, 2])
    u = np.zeros(6)
    with pytest.raises(SingularityError):
        model.rhs(0.0, x, u)
    with pytest.raises(SingularityError, match="singular"):
        fast.rhs(0.0, x, u)
    with pytest.raises(SingularityError):
        fast.jacobian(0.0, x, u)
    with pytest.raises(SingularityError, match="row 3"):
        X = np.tile(model.state(model.platform.home), (5, 1))
        X[3] = x
        fast.rhs_batch(X, u)


def test_with_params_and_zero_leg_masses(models):
    """The massless-leg limit (m_u = I_b = m_g = 0) and changed friction compile too."""
    model, _ = models
    m0 = model.with_params(m_u=0.0, I_b=0.0, m_g=0.0, R_L=0.7, R_theta=0.3)
    f0 = compile_model(m0)
    X, U = random_states(m0, 100, seed=9)
    A = f0.rhs_batch(X, U)
    B = np.array([m0.rhs(0.0, x, u) for x, u in zip(X, U, strict=True)])
    assert block_rel(A, B) <= TOL
