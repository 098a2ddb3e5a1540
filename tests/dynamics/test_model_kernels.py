"""The model kernels (hexadyn.dynamics.model_kernels, both leg models) against the numpy
formulation (tests/reference/numpy_model.py): rhs, force rhs, exact Jacobian, forward and
inverse dynamics, Ĩ, gravity, energy, power and the batched kernels equal the reference to
≤ 1e-12 relative on random states; the same errors for bad input.

Relative error: per block of the result (state blocks t | q | v | i, Jacobian blocks of those
rows and columns), max|kernel − reference| / max|reference| over the block (a block that is
zero in the reference must be zero to 1e-12 of its row block's scale).
"""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.dynamics import model_batch_kernels as KB
from hexadyn.errors import SingularityError, StateError
from reference.numpy_model import NumpyModel

N = 1000
TOL = 1e-12
BLOCKS = (slice(0, 3), slice(3, 7), slice(7, 13), slice(13, 19))


def per_leg_legs(seed=0, **kw):
    """Different parameters on every leg and a large axial inertia (exercises the spin)."""
    rng = np.random.default_rng(seed)
    return hd.TwoBodyLegs(
        cyl_mass=rng.uniform(0.2, 0.6, 6),
        cyl_com=rng.uniform(0.05, 0.2, 6),
        cyl_inertia_perp=rng.uniform(1e-3, 5e-3, 6),
        cyl_inertia_axial=rng.uniform(1e-3, 2e-3, 6),
        pis_mass=rng.uniform(0.05, 0.2, 6),
        pis_com=rng.uniform(0.05, 0.2, 6),
        pis_inertia_perp=rng.uniform(1e-4, 1e-3, 6),
        pis_inertia_axial=rng.uniform(1e-4, 5e-4, 6),
        **kw,
    )


CASES = ["yildiz2012", "yildiz2012_damped", "yildiz2012_twobody", "per_leg", "no_spin"]


@pytest.fixture(scope="module", params=CASES)
def models(request):
    name = request.param
    if name == "per_leg":
        model = hd.BondGraphModel(hd.preset("yildiz2012_damped"), legs=per_leg_legs(1))
    elif name == "no_spin":
        model = hd.BondGraphModel(hd.preset("yildiz2012_damped"), legs=per_leg_legs(2, spin=False))
    else:
        model = hd.BondGraphModel(hd.preset(name))
    return model, NumpyModel(model)


def random_states(model, n, seed=0):
    """n states around home: ±20 mm, tilts ±0.1 rad, |q| in [0.8, 1.2] (the rhs uses q/|q|),
    twists ~0.5 rad/s | m/s, currents ~0.5 A; voltages ~3 V."""
    rng = np.random.default_rng(seed)
    home = model.platform.home
    X = np.empty((n, 19))
    X[:, 0:3] = home.position + rng.uniform(-0.02, 0.02, (n, 3))
    ang = rng.uniform(-0.1, 0.1, (n, 3))
    q = hd.Pose.from_angles(np.zeros((n, 3)), ang).quaternion(scalar_first=True)
    X[:, 3:7] = q * rng.uniform(0.8, 1.2, (n, 1))
    X[:, 7:13] = rng.normal(0, 0.5, (n, 6))
    X[:, 13:19] = rng.normal(0.3, 0.5, (n, 6))
    U = rng.normal(3.4, 1.0, (n, 6))
    return X, U


def block_rel(a, b, blocks=BLOCKS):
    return max(np.max(np.abs(a[..., s] - b[..., s])) / np.max(np.abs(b[..., s])) for s in blocks)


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


def test_rhs_equals_reference_on_1000_states(models):
    model, ref = models
    X, U = random_states(model, N)
    A = np.array([model.rhs(0.0, x, u) for x, u in zip(X, U, strict=True)])
    B = ref.rhs_raw(X, U)[0]
    assert block_rel(A, B) <= TOL
    # the batched kernel is the same code, threaded
    assert block_rel(model.rhs_batch(X, U), B) <= TOL


def test_rhs_force_equals_reference(models):
    model, ref = models
    X, U = random_states(model, N, seed=1)
    F = 4.0 * U
    A = np.array([model.rhs_force(0.0, x, f) for x, f in zip(X, F, strict=True)])
    B = ref.rhs_raw(X, F, force_mode=True)[0]
    assert np.all(A[:, 13:] == 0.0)
    assert block_rel(A, B, BLOCKS[:3]) <= TOL
    assert block_rel(model.rhs_batch(X, F, mode="force"), B, BLOCKS[:3]) <= TOL


def test_jacobian_equals_reference_complex_step(models):
    model, ref = models
    X, U = random_states(model, 100, seed=2)
    A = np.array([model.jacobian(0.0, x, u) for x, u in zip(X, U, strict=True)])
    B = np.array([ref.jacobian(x, u) for x, u in zip(X, U, strict=True)])
    assert _jac_rel(A, B) <= TOL
    x, F = X[0], 4.0 * U[0]
    assert _jac_rel(model.jacobian_force(0.0, x, F), ref.jacobian(x, F, force_mode=True)) <= TOL


def test_jacobian_against_finite_differences(models):
    """Independent of both complex-step codes: central differences of the compiled rhs."""
    model, _ = models
    X, U = random_states(model, 3, seed=3)
    for x, u in zip(X, U, strict=True):
        J = model.jacobian(0.0, x, u)
        h = 1e-6
        Jfd = np.empty((19, 19))
        for j in range(19):
            e = np.zeros(19)
            e[j] = h
            Jfd[:, j] = (model.rhs(0, x + e, u) - model.rhs(0, x - e, u)) / (2 * h)
        assert np.max(np.abs(J - Jfd)) <= 1e-6 * np.max(np.abs(J))


def test_forward_and_inverse_dynamics_equal_reference(models):
    model, ref = models
    X, U = random_states(model, 300, seed=5)
    for x, u in zip(X, U, strict=True):
        pose = model.pose_of(x)
        F = 4.0 * u
        a = model.forward_dynamics(pose, x[7:13], F)
        b = ref.forward_dynamics(pose, x[7:13], F)
        assert np.max(np.abs(a - b)) <= TOL * np.max(np.abs(b))
        f = model.inverse_dynamics(pose, x[7:13], a)
        g = ref.inverse_dynamics(pose, x[7:13], a)
        assert np.max(np.abs(f - g)) <= TOL * np.max(np.abs(g))
        full = model.inverse_dynamics_full(pose, x[7:13], a)
        assert np.max(np.abs(full.forces - f)) == 0.0


def test_inertia_and_gravity_equal_reference(models):
    model, ref = models
    X, _ = random_states(model, 200, seed=6)
    poses = hd.Pose.from_quaternion(X[:, :3], X[:, 3:7], scalar_first=True)
    M, Mr = model.virtual_inertia(poses), ref.virtual_inertia(poses)
    assert np.max(np.abs(M - Mr)) <= TOL * np.max(np.abs(Mr))
    np.testing.assert_array_equal(M, np.swapaxes(M, -1, -2))
    Q, Qr = model.generalized_gravity(poses), ref.generalized_gravity(poses)
    assert np.max(np.abs(Q - Qr)) <= TOL * np.max(np.abs(Qr))
    np.testing.assert_array_equal(model.virtual_inertia(poses[7]), M[7])


def test_energy_power_and_rhs_aug_equal_reference(models):
    model, ref = models
    X, U = random_states(model, 200, seed=7)
    E, P = model.energy_power_batch(X, U)
    Ef, Pf = model.energy_power_batch(X, 4.0 * U, mode="force")
    for k, (x, u) in enumerate(zip(X, U, strict=True)):
        e, er = model.energy(x), ref.energy(x)
        for j, name in enumerate(("kinetic", "potential", "magnetic")):
            assert getattr(e, name) == pytest.approx(er[j], rel=TOL, abs=1e-300)
            assert E[k, j] == getattr(e, name)
        pw, pr = model.power(x, u), ref.power(x, u)
        for j, name in enumerate(("input", "resistive", "friction")):
            assert getattr(pw, name) == pytest.approx(pr[j], rel=TOL, abs=1e-300)
            assert P[k, j] == getattr(pw, name)
        aug = model.rhs_aug(x, u)
        assert np.array_equal(aug[:19], model.rhs(0.0, x, u))
        assert aug[19] == pytest.approx(pw.input, rel=TOL)
        assert aug[20] == pytest.approx(pw.dissipation, rel=TOL)
        # force mode: P_in = Σ F L̇, no resistive loss
        F = 4.0 * u
        pf = model.power_force(x, F)
        Ld = model.leg_kinematics(model.pose_of(x), x[7:13]).Ldot
        assert pf.input == pytest.approx(F @ Ld, rel=1e-12)
        assert pf.resistive == 0.0 and pf.friction == pytest.approx(pr[2], rel=TOL, abs=1e-300)
        assert Pf[k, 0] == pf.input and Pf[k, 2] == pf.friction
        augf = model.rhs_aug(x, F, 1)
        assert augf[19] == pytest.approx(pf.input, rel=TOL)
        assert augf[20] == pytest.approx(pf.friction, rel=TOL, abs=1e-300)


def test_terms_are_complex_analytic(models):
    """dĨ/dt along a motion: the complex step through the kernel equals the reference's."""
    model, ref = models
    X, _ = random_states(model, 5, seed=8)
    H = 1e-30
    for x in X:
        pose = model.pose_of(x)
        v = x[7:13]
        K = hd.rotations.skew(v[:3])
        Rc = (np.eye(3) + 1j * H * K) @ pose.rotation  # exp(i h [ω]×) R to first order
        tc = pose.position + 1j * H * v[3:]
        T, Rs = tc[None, :].astype(complex), Rc[None].astype(complex)
        V = np.zeros((1, 6), dtype=complex)
        M = np.empty((1, 6, 6), dtype=complex)
        Q = np.empty((1, 6), dtype=complex)
        KL, Ld = np.empty((1, 6, 6), dtype=complex), np.empty((1, 6), dtype=complex)
        st = np.zeros(1, dtype=np.int64)
        KB.terms_batch(T, Rs, V, model.kernel_data, M, Q, KL, Ld, st)
        assert st[0] == 0
        kin = ref.kinematics(tc, Rc)
        Mr = ref.mass(kin)
        assert np.max(np.abs(M[0].imag - Mr.imag)) <= 1e-12 * np.max(np.abs(Mr.imag))
        assert np.max(np.abs(M[0].real - Mr.real)) <= 1e-12 * np.max(np.abs(Mr.real))


# ---------------------------------------------------------------------- same errors
def test_bad_input_raises_like_the_reference(models):
    model, _ = models
    x = model.state(model.platform.home)
    u = np.full(6, 3.357)
    want = model.rhs(0.0, x, u)
    for bad_x, bad_u, word in (
        (np.r_[x[:5], np.nan, x[6:]], u, r"state x\[5\] = nan"),
        (x, np.r_[u[:2], np.inf, u[3:]], r"input u \(voltages\)\[2\] = inf"),
        (x[:18], u, "shape"),
        (x, u[:5], "shape"),
        (np.r_[x[:3], 0, 0, 0, 0, x[7:]], u, "quaternion"),
    ):
        with pytest.raises(StateError, match=word):
            model.rhs(0.0, bad_x, bad_u)
    # lists, other dtypes and strided views are converted
    np.testing.assert_array_equal(model.rhs(0.0, x.tolist(), list(u)), want)
    xi = np.r_[1.0, 2.0, 3.0, 1.0, 0.0, 0.0, 0.0, np.zeros(12)]
    np.testing.assert_array_equal(model.rhs(0.0, xi.astype(int), u), model.rhs(0.0, xi, u))
    x32 = x.astype(np.float32)
    np.testing.assert_array_equal(model.rhs(0.0, x32, u), model.rhs(0.0, x32.astype(float), u))
    Y = np.tile(x, (3, 1)).T.copy()
    np.testing.assert_array_equal(model.rhs(0.0, Y[:, 1], u), want)
    np.testing.assert_array_equal(model.jacobian(0.0, Y[:, 2], u), model.jacobian(0.0, x, u))
    np.testing.assert_array_equal(model.rhs_aug(Y[:, 0], u)[:19], want)
    assert model.energy(Y[:, 0]) == model.energy(x)
    with pytest.raises(StateError, match="leg forces F"):
        model.rhs_force(0.0, x, np.r_[u[:5], np.nan])
    with pytest.raises(StateError, match=r"twist\[2\]"):
        model.forward_dynamics(model.platform.home, [0, 0, np.nan, 0, 0, 0], np.zeros(6))
    with pytest.raises(StateError, match=r"leg_forces\[0\]"):
        model.forward_dynamics(model.platform.home, np.zeros(6), [np.inf, 0, 0, 0, 0, 0])
    with pytest.raises(StateError, match="Pose"):
        model.forward_dynamics(x[:3], np.zeros(6), np.zeros(6))
    with pytest.raises(StateError):
        model.energy(np.r_[x[:3], 0, 0, 0, 0, x[7:]])
    with pytest.raises(StateError, match=r"X\[3\]"):
        X = np.tile(x, (5, 1))
        X[3, 4] = np.nan
        model.rhs_batch(X, u)


def test_singular_pose_raises_singularity_error(models):
    """Flat platform in the base-joint plane: every s_z = 0, K^L singular."""
    model, _ = models
    x = model.state(model.platform.home)
    x[2] = float(model.platform.base_points[0, 2])
    u = np.zeros(6)
    with pytest.raises(SingularityError, match="singular"):
        model.rhs(0.0, x, u)
    with pytest.raises(SingularityError):
        model.jacobian(0.0, x, u)
    with pytest.raises(SingularityError, match="row 3"):
        X = np.tile(model.state(model.platform.home), (5, 1))
        X[3] = x
        model.rhs_batch(X, u)
    with pytest.raises(SingularityError, match="condition number"):
        model.holding_forces(model.pose_of(x))


def test_with_params_and_zero_leg_masses():
    """The massless-leg limit (m_u = I_b = m_g = 0) and changed friction evaluate too."""
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    m0 = model.with_params(m_u=0.0, I_b=0.0, m_g=0.0, R_L=0.7, R_theta=0.3)
    ref = NumpyModel(m0)
    X, U = random_states(m0, 100, seed=9)
    assert block_rel(m0.rhs_batch(X, U), ref.rhs_raw(X, U)[0]) <= TOL


def test_simulate_runs_two_body_legs_on_the_kernels():
    """hd.simulate with two-body legs follows the reference rhs."""
    from scipy.integrate import solve_ivp

    from hexadyn.simulation.scenarios import scenario

    model = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    ref = NumpyModel(model)
    sched = scenario(1).inputs
    x0 = model.state(model.platform.home)
    kw = dict(rtol=1e-10, atol=1e-12)
    a = hd.simulate(model, x0, sched, 0.3, **kw)
    u = np.asarray(scenario(1).voltages, dtype=float)
    b = solve_ivp(lambda t, x: ref.rhs(x, u), (0.0, 0.3), x0, method="Radau", **kw)
    assert np.max(np.abs(a.x[-1, :3] - b.y[:3, -1])) <= 1e-8
