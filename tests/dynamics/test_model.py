"""BondGraphModel: equations of motion against independent computations (Newton–Euler,
Euler–Lagrange), energy balance, the Jacobian and linearisation against finite differences,
reference values of the papers' model, leg models, state helpers and bad input."""

import doctest

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import hexadyn as hd
from hexadyn.dynamics import leg_inertia, leg_motion, model_entries, params, state
from hexadyn.dynamics import model as mm
from hexadyn.dynamics.model import CURRENT, TWIST
from hexadyn.rotations import exp_so3


@pytest.fixture(scope="module")
def plat():
    return hd.preset("yildiz2012_damped")


@pytest.fixture(scope="module")
def model(plat):
    I_P = np.array([[0.02, 0.001, -0.002], [0.001, 0.015, 0.0005], [-0.002, 0.0005, 0.01]])
    return hd.BondGraphModel(plat, I_P=I_P, R_L=0.7)


def random_states(model, n, seed, scale=1.0):
    rng = np.random.default_rng(seed)
    home = model.platform.home
    out = []
    while len(out) < n:
        pose = hd.Pose.from_matrix(
            home.position + rng.uniform(-0.04, 0.04, 3), exp_so3(rng.uniform(-0.15, 0.15, 3))
        )
        if not model.platform.in_workspace(pose):
            continue
        twist = scale * rng.normal(0, 1, 6) * [1, 1, 1, 0.2, 0.2, 0.2]
        cur = model.holding_currents(pose) + rng.normal(0, 0.2, 6)
        out.append((pose, twist, cur, model.holding_voltages(pose) + rng.normal(0, 1, 6)))
    return out


# --------------------------------------------------------------------------- references
def newton_euler(plat, p, pose, twist, F):
    """Rigid platform on massless legs, written from scratch (no hexadyn dynamics code).

    Each leg pushes its platform joint with (F_i − R_L L̇_i) s_i; a damping torque
    M_i = −R_θ θ̇_i on a massless leg about its base joint is carried to the platform joint as
    the force (M_i × s_i)/L_i (equal virtual power: M·θ̇ = (M × s)·Ṡ / L).
    """
    R, t = pose.rotation, pose.position
    w, td = twist[:3], twist[3:]
    force = np.array([0.0, 0.0, -p.m_p * p.g])
    torque = np.zeros(3)
    for b, pp, Fi in zip(plat.base_points, plat.platform_points, F, strict=True):
        q = R @ pp
        S = q + t - b
        L = np.sqrt(S @ S)
        s = S / L
        Sd = np.cross(w, q) + td
        Ld = s @ Sd
        thd = np.cross(s, Sd) / L
        f = (Fi - p.R_L * Ld) * s + np.cross(-p.R_theta * thd, s) / L
        force += f
        torque += np.cross(q, f)
    Iw = R @ p.I_P @ R.T
    wd = np.linalg.solve(Iw, torque - np.cross(w, Iw @ w))
    return np.concatenate([wd, force / p.m_p])


def test_massless_legs_equal_newton_euler(plat, model):
    m0 = model.with_params(m_u=0.0, I_b=0.0, m_g=0.0)
    assert isinstance(m0.legs, hd.PaperLegs) and m0.legs.m_u == 0.0
    worst = 0.0
    for pose, twist, cur, _ in random_states(m0, 20, 10, scale=3.0):
        F = m0.params.Kt * cur
        a = m0.forward_dynamics(pose, twist, F)
        ref = newton_euler(plat, m0.params, pose, twist, F)
        worst = max(worst, np.abs(a - ref).max() / np.abs(ref).max())
    assert worst <= 1e-12, worst


def test_matches_euler_lagrange(model):
    """v̇ against Lagrange's equations in coordinates [φ, t] (R = exp([φ]×)R₀), the mass
    matrix differentiated by central differences: checks G (incl. its skew part) from Ĩ."""

    def Jl(phi):
        th = np.sqrt(phi @ phi)
        K = hd.rotations.skew(phi)
        if th < 1e-2:  # series: avoids the cancellation in 1 − cos θ
            a, b = 0.5 - th**2 / 24 + th**4 / 720, 1 / 6 - th**2 / 120 + th**4 / 5040
        else:
            a, b = (1 - np.cos(th)) / th**2, (th - np.sin(th)) / th**3
        return np.eye(3) + a * K + b * K @ K

    for pose, twist, cur, _ in random_states(model, 5, 11):
        R0, t0 = pose.rotation, pose.position

        def mass(c, t0=t0, R0=R0):
            W = np.eye(6)
            W[:3, :3] = Jl(c[:3])
            P = hd.Pose.from_matrix(t0 + c[3:], exp_so3(c[:3]) @ R0)
            return W.T @ model.virtual_inertia(P) @ W

        qd = twist  # at φ = 0: v = q̇c and v̇ = q̈c (J̇_l q̇ = ½ φ̇ × φ̇ = 0)
        h = 1e-6
        dM = []
        for k in range(6):
            e = np.zeros(6)
            e[k] = h
            dM.append((mass(e) - mass(-e)) / (2 * h))
        dM = np.array(dM)  # (k, 6, 6) = ∂M/∂c_k
        Mdot_qd = np.einsum("kij,k,j->i", dM, qd, qd)
        dT = 0.5 * np.einsum("kij,i,j->k", dM, qd, qd)
        kin = model.leg_kinematics(pose, twist)
        p = model.params
        friction = -p.R_L * kin.KL.T @ kin.Ldot - p.R_theta * np.einsum(
            "kai,ka->i", kin.Ktheta, kin.thetadot
        )
        Q = kin.KL.T @ (p.Kt * cur) + friction + model.generalized_gravity(pose)
        qdd = np.linalg.solve(mass(np.zeros(6)), Q - Mdot_qd + dT)
        a = model.forward_dynamics(pose, twist, model.params.Kt * cur)
        np.testing.assert_allclose(a, qdd, rtol=0, atol=1e-9 * np.abs(a).max())


# --------------------------------------------------------------------------- energy
def test_instantaneous_power_balance(model):
    for pose, twist, cur, V in random_states(model, 10, 12):
        x = model.state(pose, twist, cur)
        f = model.rhs(0.0, x, V)
        h = 1e-6
        dE = (model.energy(x + h * f).total - model.energy(x - h * f).total) / (2 * h)
        P = model.power(x, V)
        assert abs(dE - (P.input - P.dissipation)) <= 1e-7 * max(abs(P.input), P.dissipation)


def test_power_balance_integrated_2s(plat):
    """yildiz2012_damped, V_i = V_hold,i + 0.2 sin(2πt + i), 2 s, input and dissipated
    energies as extra ODE states (rhs_aug), relative residual ≤ 1e-9."""
    m = hd.BondGraphModel(plat)
    home = plat.home
    Vh = m.holding_voltages(home)
    k = np.arange(1, 7)

    def f(t, y):
        V = Vh + 0.2 * np.sin(2 * np.pi * t + k)
        out = m.rhs_aug(y[:19], V)
        P = m.power(y[:19], V)  # the same rates as power()
        assert out[19] == pytest.approx(P.input, rel=1e-13, abs=1e-300)
        assert out[20] == pytest.approx(P.dissipation, rel=1e-13)
        return out

    x0 = m.state(home)
    sol = solve_ivp(
        f, (0.0, 2.0), np.concatenate([x0, [0.0, 0.0]]), method="Radau", rtol=1e-11, atol=1e-13
    )
    assert sol.success
    xe = sol.y[:19, -1]
    dE = m.energy(xe).total - m.energy(x0).total
    E_in, E_diss = sol.y[19, -1], sol.y[20, -1]
    assert E_in > 1.0 and E_diss > 1.0
    assert np.abs(xe[:3] - x0[:3]).max() < 1e-3  # stays put
    assert abs(dE - E_in + E_diss) / max(E_in, E_diss, abs(dE)) <= 1e-9


def test_energy_parts(model):
    pose, twist, cur, V = random_states(model, 1, 13)[0]
    x = model.state(pose, twist, cur)
    e = model.energy(x)
    M = model.virtual_inertia(pose)
    assert e.kinetic == pytest.approx(0.5 * twist @ M @ twist, rel=1e-13)
    assert e.magnetic == pytest.approx(0.5 * model.params.La * cur @ cur, rel=1e-14)
    assert e.total == pytest.approx(e.kinetic + e.potential + e.magnetic)
    d = e.as_dict()
    assert set(d) == {"kinetic", "potential", "magnetic", "total"}
    P = model.power(x, V)
    assert P.dissipation == pytest.approx(P.resistive + P.friction)
    assert set(P.as_dict()) == {"input", "resistive", "friction", "dissipation"}
    # gravity is −∇V: potential along a motion vs generalised gravity
    h = 1e-6
    dU = (
        model.energy(model.state(_moved(pose, twist, h), currents=cur)).potential
        - model.energy(model.state(_moved(pose, twist, -h), currents=cur)).potential
    ) / (2 * h)
    assert dU == pytest.approx(-model.generalized_gravity(pose) @ twist, rel=1e-8)


def _moved(pose, twist, tau):
    return hd.Pose.from_matrix(
        pose.position + tau * twist[3:], exp_so3(tau * twist[:3]) @ pose.rotation
    )


# --------------------------------------------------------------------------- consistency
def test_forward_inverse_and_force_mode(model):
    for pose, twist, cur, V in random_states(model, 5, 14):
        F = model.params.Kt * cur
        a = model.forward_dynamics(pose, twist, F)
        np.testing.assert_allclose(model.inverse_dynamics(pose, twist, a), F, rtol=1e-10)
        x = model.state(pose, twist, cur)
        dx = model.rhs(0.0, x, V)
        dxf = model.rhs_force(0.0, x, F)
        np.testing.assert_allclose(dx[mm.TWIST], a, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(dxf[:13], dx[:13], rtol=1e-12, atol=1e-12)
        assert np.all(dxf[mm.CURRENT] == 0.0)
        # voltages that keep these currents steady
        full = model.inverse_dynamics_full(pose, twist, a)
        np.testing.assert_allclose(full.currents, cur, rtol=1e-10)
        dx2 = model.rhs(0.0, x, full.voltages)
        assert np.abs(dx2[mm.CURRENT]).max() < 1e-9
        di = np.arange(6.0)
        full2 = model.inverse_dynamics_full(pose, twist, a, current_rate=di)
        np.testing.assert_allclose(model.rhs(0.0, x, full2.voltages)[mm.CURRENT], di, atol=1e-9)
        # q̇ = ½ [0; ω] ⊗ q
        q = x[mm.QUAT]
        qd = 0.5 * hd.rotations.quat_multiply_wxyz(np.concatenate([[0.0], twist[:3]]), q)
        np.testing.assert_allclose(dx[mm.QUAT], qd, atol=1e-15)
        np.testing.assert_array_equal(dx[mm.POS], twist[3:])


def test_holding_equilibrium(plat):
    m = hd.BondGraphModel(plat)
    for pose in (plat.home, hd.Pose.from_angles([0.01, -0.02, 0.38], [0.05, -0.03, 0.1])):
        x = m.state(pose)
        np.testing.assert_allclose(x[mm.CURRENT], m.holding_currents(pose))
        dx = m.rhs(0.0, x, m.holding_voltages(pose))
        assert np.abs(dx).max() < 1e-12


def test_state_helpers(model):
    pose, twist, cur, _ = random_states(model, 1, 15)[0]
    x = model.state(pose, twist, cur)
    assert x.shape == (mm.N_STATE,) and len(mm.STATE_NAMES) == 19
    assert (mm.POS, mm.QUAT, mm.OMEGA, mm.VEL, mm.TWIST, mm.CURRENT) == (
        slice(0, 3),
        slice(3, 7),
        slice(7, 10),
        slice(10, 13),
        slice(7, 13),
        slice(13, 19),
    )
    np.testing.assert_allclose(x[mm.QUAT], pose.quaternion(scalar_first=True))
    p2, tw2, c2 = model.unpack(x)
    np.testing.assert_allclose(p2.rotation, pose.rotation, atol=1e-15)
    np.testing.assert_allclose(p2.position, pose.position)
    np.testing.assert_array_equal(tw2, twist)
    np.testing.assert_array_equal(c2, cur)
    # a non-unit quaternion gives the same pose (R from q/|q|)
    x3 = x.copy()
    x3[mm.QUAT] *= 1.7
    np.testing.assert_allclose(model.pose_of(x3).rotation, pose.rotation, atol=1e-15)
    np.testing.assert_allclose(
        model.rhs(0, x3, np.ones(6))[mm.TWIST], model.rhs(0, x, np.ones(6))[mm.TWIST]
    )


# --------------------------------------------------------------------------- linearisation
def test_jacobian_against_finite_differences(model):
    for pose, twist, cur, V in random_states(model, 3, 16):
        x = model.state(pose, twist, cur)
        J = model.jacobian(0.0, x, V)
        assert J.shape == (19, 19)
        fd = np.empty((19, 19))
        for k in range(19):
            h = 1e-6 * max(1.0, abs(x[k]))
            e = np.zeros(19)
            e[k] = h
            fd[:, k] = (model.rhs(0, x + e, V) - model.rhs(0, x - e, V)) / (2 * h)
        scale = np.abs(fd).max(axis=1, keepdims=True)
        assert np.all(np.abs(J - fd) <= 1e-7 * scale + 1e-9)


def _rhs_minimal(model, pose, z, V):
    """Public rhs at the pose exp([δφ]×)R₀, t₀ + δt with twist/currents z[6:], rows 7:."""
    R0, t0 = pose.rotation, pose.position
    x = model.state(hd.Pose.from_matrix(t0 + z[:3], exp_so3(z[3:6]) @ R0), z[6:12], z[12:])
    return model.rhs(0, x, V)[7:]


def test_linearize_against_finite_differences(model):
    for pose, twist, cur, V in random_states(model, 3, 17):
        x = model.state(pose, twist, cur)
        A, B = model.linearize(x, V)
        z0 = np.concatenate([np.zeros(6), twist, cur])
        fd = np.empty((12, 18))  # d/dz of [v̇, di/dt] (rows 6: of A) via the public rhs
        h = 1e-6
        for k in range(18):
            e = np.zeros(18)
            e[k] = h
            fd[:, k] = (
                _rhs_minimal(model, pose, z0 + e, V) - _rhs_minimal(model, pose, z0 - e, V)
            ) / (2 * h)
        scale = np.abs(fd).max(axis=1, keepdims=True)
        assert np.all(np.abs(A[6:] - fd) <= 1e-7 * scale + 1e-9)
        # kinematic rows: δṫ = ṫ; δφ̇ = ω + ½ ω × δφ to first order
        np.testing.assert_array_equal(A[:3, 9:12], np.eye(3))
        np.testing.assert_allclose(A[3:6, 6:9], np.eye(3), atol=1e-15)
        np.testing.assert_allclose(A[3:6, 3:6], 0.5 * hd.rotations.skew(twist[:3]), atol=1e-15)
        np.testing.assert_allclose(B[12:], np.eye(6) / model.params.La, rtol=1e-14)
        assert np.all(B[:12] == 0)
        # B by finite differences of the input as well
        for k in range(6):
            e = np.zeros(6)
            e[k] = 1.0
            d = (model.rhs(0, x, V + e) - model.rhs(0, x, V - e))[7:] / 2.0
            np.testing.assert_allclose(B[6:, k], d, rtol=1e-9, atol=1e-9)


def test_state_matrix_is_the_linearisation_at_rest(model):
    pose = hd.Pose.from_angles([0.02, -0.01, 0.42], [0.03, 0.02, -0.05])
    Phi = model.state_matrix(pose)
    A, _ = model.linearize(model.state(pose), model.holding_voltages(pose))
    np.testing.assert_allclose(Phi, A[6:, 6:], rtol=0, atol=1e-10 * np.abs(Phi).max())
    np.testing.assert_array_equal(model.input_matrix(pose)[6:], np.eye(6) / model.params.La)


# --------------------------------------------------------------------------- bad input
def test_bad_state_and_inputs(plat):
    m = hd.BondGraphModel(plat)
    x = m.state(plat.home)
    u = m.holding_voltages(plat.home)
    for bad in (np.r_[x[:5], np.nan, x[6:]], x[:18], np.r_[x[:18], np.inf]):
        with pytest.raises(hd.StateError):
            m.rhs(0.0, bad, u)
    with pytest.raises(hd.StateError, match="u"):
        m.rhs(0.0, x, np.r_[u[:5], np.nan])
    with pytest.raises(hd.StateError):
        m.rhs(0.0, x, u[:5])
    with pytest.raises(hd.StateError, match="F"):
        m.rhs_force(0.0, x, np.full(6, np.inf))
    x0 = x.copy()
    x0[mm.QUAT] = 0.0
    with pytest.raises(hd.StateError, match="quaternion"):
        m.rhs(0.0, x0, u)
    with pytest.raises(hd.StateError, match="twist"):
        m.forward_dynamics(plat.home, [0, 0, np.nan, 0, 0, 0], np.zeros(6))


def test_singular_pose(plat):
    m = hd.BondGraphModel(plat)
    # platform in the base plane (t_z = base_z, R = E): every leg horizontal and the
    # z-column of K^L vanishes — the flat singularity
    pose = hd.Pose.identity([0.0, 0.0, 0.032])
    with pytest.raises(hd.SingularityError):
        m.rhs(0.0, m.state(pose, currents=np.zeros(6)), np.zeros(6))
    with pytest.raises(hd.SingularityError):
        m.holding_voltages(pose)
    with pytest.raises(hd.SingularityError):
        m.forward_dynamics(pose, np.zeros(6), np.zeros(6))


# --------------------------------------------------------------------------- leg models, more checks
def _power_residual(m, x, V):
    f = m.rhs(0.0, x, V)
    h = 1e-6
    dE = (m.energy(x + h * f).total - m.energy(x - h * f).total) / (2 * h)
    P = m.power(x, V)
    return abs(dE - (P.input - P.dissipation)) / max(abs(P.input), P.dissipation)


def test_other_leg_models_are_refused(plat):
    class OwnLegs:  # the old duck-typed leg interface: no kernels evaluate it
        def virtual_inertia(self, kin):
            return np.zeros((6, 6))

    for legs in (object(), OwnLegs()):
        with pytest.raises(hd.ParameterError, match=r"hd\.PaperLegs.*hd\.TwoBodyLegs"):
            hd.BondGraphModel(plat, legs=legs)
    assert mm.SUPPORTED_LEGS == (hd.PaperLegs, hd.TwoBodyLegs)


def test_given_papers_legs_are_kept(plat):
    m = hd.BondGraphModel(plat)
    legs = hd.PaperLegs(m_u=0.2, I_b=0.01, m_g=0.1, c_g=0.4)
    own = hd.BondGraphModel(plat, legs=legs)
    assert own.legs is legs
    # with_params keeps a given leg model; with_legs(None) returns to the parameters' legs
    assert own.with_params(R_L=0.1).legs is legs
    assert own.with_legs(None).legs == hd.PaperLegs.from_params(m.params)
    x = m.state(plat.home, [1, -2, 1.5, 0.1, 0, 0])
    V = m.holding_voltages(plat.home)
    same = hd.BondGraphModel(plat, legs=hd.PaperLegs.from_params(m.params))
    np.testing.assert_array_equal(same.rhs(0, x, V), m.rhs(0, x, V))
    assert np.abs(own.rhs(0, x, V) - m.rhs(0, x, V)).max() > 1e-3
    assert _power_residual(own, x, V) < 1e-8


def test_pss_platform_rejected():
    names = [n for n in hd.presets() if "liu" in n]
    if not names:
        pytest.skip("no PSS preset available")
    with pytest.raises(hd.GeometryError, match="UPS"):
        hd.BondGraphModel(hd.preset(names[0]), **_yildiz_params())


def _yildiz_params():
    return dict(hd.preset("yildiz2012").params["model"])


def test_state_matrix_P6_and_pairing():
    m = hd.BondGraphModel(hd.preset("yildiz2012"))
    lam = np.sort(np.linalg.eigvals(m.state_matrix(hd.Pose.identity([0.0, 0.0, 0.35]))).real)
    np.testing.assert_allclose(lam[6:], [-28.62, -25.72, -25.72, -14.90, -3.37, -3.37], atol=0.006)
    # electrical and mechanical roots pair to about −Ra/La
    np.testing.assert_allclose(lam[:6] + lam[6:][::-1], -10.0 / 0.0015, rtol=1e-3)


def test_damped_saddle_at_home(plat):
    m = hd.BondGraphModel(plat)
    A, _ = m.linearize(m.state(plat.home), m.holding_voltages(plat.home))
    lam = np.linalg.eigvals(A)
    up = np.sort(lam.real[lam.real > 0])[::-1]
    # +0.78 (sway, ×2), +0.48 (yaw), +0.11 (heave)
    np.testing.assert_allclose(up, [0.78, 0.78, 0.48, 0.11], atol=0.01)


def test_leg_kinematics_batched_equals_single(plat):
    m = hd.BondGraphModel(plat)
    poses = hd.Pose.from_angles(
        np.array([[0.0, 0.0, 0.4], [0.01, 0.02, 0.38]]), np.array([[0, 0, 0], [0.1, 0, -0.1]])
    )
    kb = m.leg_kinematics(poses)
    for k in range(2):
        ks = m.leg_kinematics(poses[k])
        np.testing.assert_allclose(kb.KL[k], ks.KL, atol=0)
        np.testing.assert_allclose(kb.Ktheta[k], ks.Ktheta, atol=0)
    np.testing.assert_allclose(
        m.generalized_gravity(poses)[1], m.generalized_gravity(poses[1]), atol=1e-15
    )


def test_force_mode_holds_with_holding_forces(plat):
    m = hd.BondGraphModel(plat)
    x = m.state(plat.home)
    dx = m.rhs_force(0.0, x, m.holding_forces(plat.home))
    assert np.abs(dx[TWIST]).max() < 1e-12 and np.all(dx[CURRENT] == 0)


def test_force_mode_power_balance(plat):
    m = hd.BondGraphModel(plat)
    x = m.state(
        hd.Pose.from_angles([0.01, 0.0, 0.41], [0.02, -0.01, 0.03]), [1, -2, 1.5, 0.1, 0, 0]
    )
    F = m.holding_forces(plat.home) + np.arange(6.0)
    f = m.rhs_force(0.0, x, F)
    h = 1e-6
    dE = (m.energy(x + h * f).total - m.energy(x - h * f).total) / (2 * h)
    P = m.power_force(x, F)
    assert P.resistive == 0.0
    assert abs(dE - (P.input - P.dissipation)) < 1e-8 * max(abs(P.input), P.dissipation)


def test_scenario1_dz_at_1s():
    """Scenario 1 (all legs 3.662 V) from home, `yildiz2012`: dz(1 s) = 30.1209 mm,
    integrated with the exact Jacobian."""
    from scipy.integrate import solve_ivp

    m = hd.BondGraphModel(hd.preset("yildiz2012"))
    u = np.full(6, 3.662)
    sol = solve_ivp(
        lambda t, x: m.rhs(t, x, u),
        (0.0, 1.0),
        m.state(m.platform.home),
        method="Radau",
        rtol=1e-8,
        atol=1e-10,
        jac=lambda t, x: m.jacobian(t, x, u),
    )
    assert sol.success
    assert (sol.y[2, -1] - 0.4) * 1e3 == pytest.approx(30.1209, abs=2e-4)


@pytest.mark.parametrize("mod", [params, leg_motion, leg_inertia, mm, model_entries, state])
def test_doctests(mod):
    res = doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS)
    assert res.failed == 0


def test_property_forward_inverse_roundtrip_and_gyristor_identity():
    from hypothesis import given
    from hypothesis import strategies as st

    m = hd.BondGraphModel(hd.preset("yildiz2012_damped"), I_P=[0.02, 0.015, 0.01], R_L=0.3)
    f = st.floats(-1.0, 1.0)

    @given(st.tuples(*[f] * 6), st.tuples(*[f] * 6), st.tuples(*[f] * 6))
    def check(a, b, c):
        pose = hd.Pose.from_angles(
            np.array([0.0, 0.0, 0.4]) + 0.04 * np.array(a[:3]), 0.15 * np.array(a[3:])
        )
        v = 2.0 * np.array(b)
        F = m.holding_forces(pose) + 5.0 * np.array(c)
        acc = m.forward_dynamics(pose, v, F)
        np.testing.assert_allclose(m.inverse_dynamics(pose, v, acc), F, rtol=1e-9, atol=1e-9)
        # the platform's gyroscopic block does no work: vᵀ G_full v = vᵀ G_legs v
        G = m.gyristor(pose, v)
        G_legs = m.legs.gyristor(m.leg_kinematics(pose, v))
        assert abs(v @ G @ v - v @ G_legs @ v) < 1e-12

    check()


# --------------------------------------------------------------------------- reference values
@pytest.fixture(scope="module")
def paper():
    """The papers' model on the ``yildiz2012`` preset."""
    return hd.BondGraphModel(hd.preset("yildiz2012"))


def test_holding_voltage_home(paper):
    V = paper.holding_voltages(paper.platform.home)
    assert V.shape == (6,)
    np.testing.assert_allclose(V, 3.35704154, rtol=1e-8)
    # F = 3.693 N, i = 0.3357 A per leg at home (docs/model.md §10)
    np.testing.assert_allclose(paper.holding_forces(paper.platform.home), 3.693, atol=5e-4)


def test_state_matrix_P5(paper):
    Phi = paper.state_matrix(hd.Pose.identity([0.0, 0.0, 0.45]))
    lam = np.linalg.eigvals(Phi)
    assert np.max(np.abs(lam.imag)) < 1e-6 * np.max(np.abs(lam))
    lam = np.sort(lam.real)
    mech = lam[6:]
    elec = lam[:6]
    np.testing.assert_allclose(mech, [-30.62, -27.40, -27.40, -11.14, -2.28, -2.28], atol=0.006)
    ref_elec = [-6664.4, -6664.4, -6655.6, -6639.4, -6639.4, -6636.2]
    np.testing.assert_allclose(elec, ref_elec, rtol=0.01)
    np.testing.assert_allclose(elec, ref_elec, atol=0.06)
    assert np.all(elec > -6664 * 1.01) and np.all(elec < -6636 * 0.99)


def test_open_loop_saddle_at_home(paper):
    home = paper.platform.home
    A, B = paper.linearize(paper.state(home), paper.holding_voltages(home))
    assert A.shape == (18, 18) and B.shape == (18, 6)
    lam = np.linalg.eigvals(A)
    unstable = np.sort(lam.real[lam.real > 0])[::-1]
    assert len(unstable) == 4
    np.testing.assert_allclose(unstable[:3], [4.4, 4.4, 2.8], atol=0.05)
    assert abs(unstable[3] - 0.12) < 0.01


def test_geometric_stiffness_is_the_hessian_of_the_potential(paper):
    """A dynamics-free check: at home under constant (holding) leg forces, the
    Hessian of U = V_grav − Σ F_i L_i in (δφ, δt) has eigenvalues −52 (×2, lateral),
    −7.8 (heave), −0.72 (yaw), +0.11 (×2, tilt); and the linearisation's pose block is
    −Ĩ⁻¹ times that Hessian."""
    from hexadyn.rotations import exp_so3

    home = paper.platform.home
    F = paper.holding_forces(home)

    def U(z):
        pose = hd.Pose.from_matrix(home.position + z[3:], exp_so3(z[:3]) @ home.rotation)
        x = paper.state(pose, currents=np.zeros(6))
        return paper.energy(x).potential - F @ paper.platform.actuator_coordinates(pose)

    h = 1e-4
    E = np.eye(6) * h
    H = np.array(
        [
            [
                (U(E[i] + E[j]) - U(E[i] - E[j]) - U(E[j] - E[i]) + U(-E[i] - E[j])) / (4 * h * h)
                for j in range(6)
            ]
            for i in range(6)
        ]
    )
    lam = np.linalg.eigvalsh(H)
    np.testing.assert_allclose(lam, [-52.0, -52.0, -7.8, -0.72, 0.11, 0.11], rtol=0.02)
    A, _ = paper.linearize(paper.state(home), paper.holding_voltages(home))
    K = -paper.virtual_inertia(home) @ A[6:12, 0:6][:, [3, 4, 5, 0, 1, 2]]
    np.testing.assert_allclose(K, H, rtol=0, atol=1e-6 * np.abs(H).max())
