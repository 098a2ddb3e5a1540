"""OrthogonalModel, the 6-DOF dynamics of the 3-2-1 platform (docs/orthogonal.md §4): static
equilibrium, Newton–Euler against Euler–Lagrange, energy balance, coordinates, errors."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import hexadyn as hd
from hexadyn.dynamics.orthogonal.dimensions import Liu321Dimensions
from hexadyn.dynamics.orthogonal.model import (
    angles_xyz,
    rate_matrix,
    rate_matrix_dot,
    rotation_xyz,
)
from hexadyn.rotations import matrix_from_angles, skew


@pytest.fixture(scope="module")
def model():
    return hd.OrthogonalModel(hd.preset("liu2012"))


def _random_state(rng, model):
    q = rng.uniform(-1, 1, 6) * np.r_[[0.05] * 3, [0.1] * 3]
    qd = rng.uniform(-1, 1, 6) * np.r_[[0.3] * 3, [0.5] * 3]
    return q, qd


def test_static_equilibrium_at_home(model):
    F = model.equilibrium_forces(model.platform.home)
    M, g, m, n = 4.0, 9.81, 0.129, 0.241
    np.testing.assert_allclose(F[:3], 0.0, atol=1e-13)
    assert F[3] == pytest.approx(n * M * g / (2 * (m + n)), rel=1e-13)
    assert F[4] == pytest.approx(F[3], rel=1e-13)
    assert F[5] == pytest.approx(m * M * g / (m + n), rel=1e-13)
    np.testing.assert_allclose(F[3:].round(3), [12.780, 12.780, 13.681])


def test_forward_inverse_round_trip(model):
    rng = np.random.default_rng(5)
    for _ in range(20):
        q, qd = _random_state(rng, model)
        pose, v = model.unpack(model.state_from_coordinates(q, qd))
        a = rng.normal(size=6)
        F = model.inverse_dynamics(pose, v, a)
        np.testing.assert_allclose(model.forward_dynamics(pose, v, F), a, atol=1e-12)
        qdd = rng.normal(size=6)
        Fq = model.inverse_dynamics_q(q, qd, qdd)
        np.testing.assert_allclose(model.forward_dynamics_q(q, qd, Fq), qdd, atol=1e-12)


def _lagrangian_parts(model, q, qd):
    """T and P in q from the *body-frame* angular velocity of [L12] (19), independent of the
    model's base-frame E."""
    g, b, a = q[3:]
    Eb = np.array(
        [
            [np.cos(b) * np.cos(a), np.sin(a), 0.0],
            [-np.cos(b) * np.sin(a), np.cos(a), 0.0],
            [np.sin(b), 0.0, 1.0],
        ]
    )
    w = Eb @ qd[3:]
    T = 0.5 * model.mass * qd[:3] @ qd[:3] + 0.5 * w @ model.inertia @ w
    return T, model.mass * model.g * q[2]


def test_newton_euler_equals_lagrange(model):
    """d/dt ∂T/∂q̇ − ∂T/∂q + ∂P/∂q = J_qᵀ F ([L12] (16)), all derivatives by FD of T."""
    rng = np.random.default_rng(6)
    h = 1e-5
    for _ in range(5):
        q, qd = _random_state(rng, model)
        F = model.equilibrium_forces(model.pose_from_coordinates(q)) + rng.normal(size=6)
        qdd = model.forward_dynamics_q(q, qd, F)

        def dT_dqd(q_, qd_):
            out = np.empty(6)
            for k in range(6):
                d = np.zeros(6)
                d[k] = h
                out[k] = (
                    _lagrangian_parts(model, q_, qd_ + d)[0]
                    - _lagrangian_parts(model, q_, qd_ - d)[0]
                ) / (2 * h)
            return out

        # d/dt along (q̇, q̈): central difference in time
        dt = 1e-5
        ddt = (dT_dqd(q + dt * qd, qd + dt * qdd) - dT_dqd(q - dt * qd, qd - dt * qdd)) / (2 * dt)
        dTdq = np.empty(6)
        dPdq = np.empty(6)
        for k in range(6):
            d = np.zeros(6)
            d[k] = h
            Tp, Pp = _lagrangian_parts(model, q + d, qd)
            Tm, Pm = _lagrangian_parts(model, q - d, qd)
            dTdq[k] = (Tp - Tm) / (2 * h)
            dPdq[k] = (Pp - Pm) / (2 * h)
        Q = model.coordinate_jacobian(q).T @ F
        np.testing.assert_allclose(ddt - dTdq + dPdq, Q, atol=2e-6 * np.abs(Q).max())


def test_coordinate_jacobian_vs_fd(model):
    rng = np.random.default_rng(7)
    plat = model.platform
    for _ in range(20):
        q, _ = _random_state(rng, model)
        J = model.coordinate_jacobian(q)
        fd = np.empty((6, 6))
        for k in range(6):
            d = np.zeros(6)
            d[k] = 1e-6
            fd[:, k] = (
                plat.actuator_coordinates(model.pose_from_coordinates(q + d))
                - plat.actuator_coordinates(model.pose_from_coordinates(q - d))
            ) / 2e-6
        assert np.abs(fd - J).max() < 1e-8


def test_rate_matrix_and_angles():
    rng = np.random.default_rng(8)
    th = rng.uniform(-0.5, 0.5, 3)
    thd = rng.normal(size=3)
    h = 1e-6
    R = matrix_from_angles(th)
    Rd = (matrix_from_angles(th + h * thd) - matrix_from_angles(th - h * thd)) / (2 * h)
    np.testing.assert_allclose(Rd @ R.T, skew(rate_matrix(th) @ thd), atol=1e-9)
    Ed = (rate_matrix(th + h * thd) - rate_matrix(th - h * thd)) / (2 * h)
    np.testing.assert_allclose(rate_matrix_dot(th, thd), Ed, atol=1e-9)
    np.testing.assert_allclose(angles_xyz(R), th, atol=1e-15)
    # [L12] (24): Ω = (γ̇ + α̇ sβ, β̇ cγ − α̇ cβ sγ, β̇ sγ + α̇ cβ cγ)
    g, b, _ = th
    gd, bd, ad = thd
    Om = [
        gd + ad * np.sin(b),
        bd * np.cos(g) - ad * np.cos(b) * np.sin(g),
        bd * np.sin(g) + ad * np.cos(b) * np.cos(g),
    ]
    np.testing.assert_allclose(rate_matrix(th) @ thd, Om, atol=1e-15)


def test_quaternion_kinematics_in_rhs(model):
    q, qd = np.array([0.01, 0.02, -0.01, 0.05, -0.03, 0.04]), np.array([0, 0, 0, 0.3, -0.2, 0.5])
    x = model.state_from_coordinates(q, qd)
    F = model.equilibrium_forces(model.pose_from_coordinates(q))
    dx = model.rhs(0.0, x, F)
    from hexadyn.rotations import matrix_from_quat_wxyz

    h = 1e-7
    Rd = matrix_from_quat_wxyz(x[3:7] + h * dx[3:7]) - matrix_from_quat_wxyz(x[3:7] - h * dx[3:7])
    Rd /= 2 * h
    R = matrix_from_quat_wxyz(x[3:7])
    np.testing.assert_allclose(Rd @ R.T, skew(x[7:10]), atol=1e-8)


def test_free_rigid_body_conserves_angular_momentum(model):
    free = model.with_params(g=0.0)
    x0 = free.state(hd.Pose.identity(), [0.4, -0.3, 0.7, 0.0, 0.0, 0.0])
    sol = solve_ivp(lambda t, x: free.rhs(t, x, np.zeros(6)), (0, 0.5), x0, rtol=1e-11, atol=1e-13)
    from hexadyn.rotations import matrix_from_quat_wxyz

    def L(x):
        R = matrix_from_quat_wxyz(x[3:7])
        return R @ free.inertia @ R.T @ x[7:10]

    np.testing.assert_allclose(L(sol.y[:, -1]), L(x0), atol=1e-10)
    assert not np.allclose(sol.y[7:10, -1], x0[7:10], atol=1e-3)  # ω itself precesses


def test_energy_balance_under_forces(model):
    """Δ(T + P) = ∫ Fᵀ Δl̇ dt over 0.5 s open loop, relative ≤ 1e-12 (4.7e-14 measured)."""
    F0 = model.equilibrium_forces(model.platform.home)
    amp = np.array([0.3, -0.2, 0.25, 0.4, -0.3, 0.2])

    def forces(t):
        return F0 + amp * np.sin(2 * np.pi * 2 * t + np.arange(6))

    def f(t, s):
        x = s[:13]
        F = forces(t)
        return np.append(model.rhs(t, x, F), model.input_power(x, F))

    x0 = model.state(hd.Pose.identity(), [0.1, -0.1, 0.2, 0.02, -0.01, 0.03])
    sol = solve_ivp(f, (0, 0.5), np.append(x0, 0.0), method="DOP853", rtol=1e-12, atol=1e-14)
    x1 = sol.y[:13, -1]
    dE = model.energies(x1)["total"] - model.energies(x0)["total"]
    Ein = sol.y[13, -1]
    assert abs(np.abs(x1[:3]).max()) > 1e-3  # it moved
    assert abs(dE - Ein) / max(abs(Ein), abs(dE)) <= 1e-12


def test_rhs_bad_input(model):
    x = model.state(hd.Pose.identity())
    with pytest.raises(hd.StateError):
        model.rhs(0.0, x[:12], np.zeros(6))
    bad = x.copy()
    bad[0] = np.nan
    with pytest.raises(hd.StateError, match="non-finite"):
        model.rhs(0.0, bad, np.zeros(6))
    far = model.state(hd.Pose.identity([0.0, 0.31, 0.0]))
    with pytest.raises(hd.WorkspaceError, match="rod 1"):
        model.rhs(0.0, far, np.zeros(6))
    with pytest.raises(hd.ParameterError, match="mass"):
        model.with_params(mass=-1.0)
    with pytest.raises(hd.ParameterError, match="positive definite"):
        model.with_params(inertia=[1.0, -1.0, 1.0])
    with pytest.raises(hd.GeometryError, match="PSS"):
        hd.OrthogonalModel(hd.preset("yildiz2012"))


def test_translational_generalised_forces_match_paper(model):
    """Q_Y of [L12] (27) without friction against J_qᵀ F."""
    rng = np.random.default_rng(9)
    q, _ = _random_state(rng, model)
    F = rng.normal(size=6) * 10
    st = model.platform.inverse_kinematics(model.pose_from_coordinates(q))
    B, C = st.platform_joints, st.base_joints
    QY = F[0] * (C[0, 1] - B[0, 1]) / (C[0, 0] - B[0, 0]) + F[1] + F[2]
    QY += sum(F[j] * (C[j, 1] - B[j, 1]) / (C[j, 2] - B[j, 2]) for j in (3, 4, 5))
    Q = model.coordinate_jacobian(q).T @ F
    assert Q[1] == pytest.approx(QY, rel=1e-13)


def test_jacobian_and_rotation_match_generic_kinematics(model):
    """The kernel's K and A(θ) against kinematics.leg_state/jacobian_rows and rotations."""
    from hexadyn.kinematics import ik as kin

    plat = model.platform
    rng = np.random.default_rng(12)
    for _ in range(20):
        q, _ = _random_state(rng, model)
        R = matrix_from_angles(q[3:])
        np.testing.assert_allclose(rotation_xyz(q[3:]), R, atol=1e-15)
        st = kin.leg_state(plat.legs, plat.base_points, plat.platform_points, q[:3], R)
        K = model.jacobian(hd.Pose(q[:3], R))
        np.testing.assert_allclose(K, kin.jacobian_rows(st), atol=1e-14)
        np.testing.assert_allclose(K, plat.jacobian(hd.Pose(q[:3], R)), atol=1e-14)


def test_coordinate_jacobian_at_home_is_exact(model):
    """J_q(0): rows e_i and [q_i × e_i] at home, E(0) = I, every entry exact."""
    dims = Liu321Dimensions.from_platform(model.platform)
    d, e, m, n = dims.d, dims.e, dims.m, dims.n
    assert (d, e, m, n) == pytest.approx((0.2036, 0.20, 0.129, 0.241), abs=5e-5)
    ref = np.array(
        [
            [1, 0, 0, 0, 0, 0],
            [0, 1, 0, 0, 0, -e],
            [0, 1, 0, 0, 0, e],
            [0, 0, 1, m, -d, 0],
            [0, 0, 1, m, d, 0],
            [0, 0, 1, -n, 0, 0],
        ]
    )
    assert np.array_equal(model.coordinate_jacobian(np.zeros(6)), ref)


def test_rod_tilt_of_a_state_and_of_a_pose(model):
    rng = np.random.default_rng(13)
    for _ in range(10):
        q, qd = _random_state(rng, model)
        x = model.state_from_coordinates(q, qd)
        pose = model.pose_from_coordinates(q)
        np.testing.assert_allclose(model.rod_tilt_of_state(x), model.rod_tilt(pose), atol=1e-12)
    assert np.array_equal(model.rod_tilt(model.platform.home), np.zeros(6))
    far = model.state(hd.Pose.identity([0.0, 0.31, 0.0]))
    assert model.rod_tilt_of_state(far)[0] == pytest.approx(np.pi / 2)
    with pytest.raises(hd.WorkspaceError, match="rod 1"):
        model.rod_tilt(hd.Pose.identity([0.0, 0.31, 0.0]))


def test_inverse_dynamics_at_a_direct_singularity():
    """All three Z rods parallel to one horizontal line: the platform can roll freely about
    it (det K = 0); inverse dynamics must refuse rather than return huge forces."""
    plat = hd.preset("liu2012")
    p = plat.platform_points.copy()
    b = plat.base_points.copy()
    p[[3, 4, 5], 1] = 0.0  # B4, B5, B6 on the x axis
    b[[3, 4, 5], 1] = 0.0
    sing = plat.replace(platform_points=p, base_points=b, home=None)
    model = hd.OrthogonalModel(sing)
    with pytest.raises(hd.SingularityError, match="det K"):
        model.inverse_dynamics(hd.Pose.identity(), np.zeros(6), np.zeros(6))


def test_tilted_gravity_equals_rotated_rig():
    """The 3-2-1 platform in a base frame rotated by Q with γ = Qᵀ(0, 0, −g): accelerations
    map by Qᵀ, the drive forces and the energies are the same."""
    from hexadyn.legs import PSSLegs
    from hexadyn.rotations import exp_so3

    plat = hd.preset("liu2012")
    m0 = hd.OrthogonalModel(plat)
    Q = exp_so3(np.array([0.2, -0.1, 0.3]))
    h = plat.home
    rotated = plat.replace(
        base_points=plat.base_points @ Q,
        legs=PSSLegs(plat.legs.axes @ Q, plat.legs.rod_lengths),
        home=hd.Pose.from_matrix(Q.T @ h.position, Q.T @ h.rotation),
    )
    m1 = hd.OrthogonalModel(rotated, gravity=Q.T @ [0.0, 0.0, -9.81])
    assert abs(m1.g - 9.81) < 1e-12
    rng = np.random.default_rng(2)
    v = rng.normal(0, 0.3, 6)
    F = m0.equilibrium_forces(h) + rng.normal(0, 1, 6)
    a0 = m0.forward_dynamics(h, v, F)
    a1 = m1.forward_dynamics(rotated.home, np.r_[Q.T @ v[:3], Q.T @ v[3:]], F)
    np.testing.assert_allclose(np.r_[Q.T @ a0[:3], Q.T @ a0[3:]], a1, atol=1e-12)
    np.testing.assert_allclose(m0.equilibrium_forces(h), m1.equilibrium_forces(rotated.home),
                               atol=1e-12)  # fmt: skip
    e0 = m0.energies(m0.state(h, v))
    e1 = m1.energies(m1.state(rotated.home, np.r_[Q.T @ v[:3], Q.T @ v[3:]]))
    for k in e0:
        assert abs(e0[k] - e1[k]) < 1e-12
    # g keeps γ's direction; the planar model and a COM offset are refused
    np.testing.assert_allclose(m1.with_params(g=1.62).gravity, 1.62 / 9.81 * m1.gravity)
    with pytest.raises(hd.ParameterError, match="planar model takes gravity along -z"):
        hd.PlanarModel(plat.replace(params={**plat.params, "rigid_body": {
            **plat.params["rigid_body"], "gravity": [0.0, 1.0, -9.7]}}))  # fmt: skip
    with pytest.raises(hd.ParameterError, match="takes the platform frame at the COM"):
        hd.OrthogonalModel(plat.replace(com=[0.0, 0.0, 0.01]))
