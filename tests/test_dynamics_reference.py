"""Reference values of the papers' model (spec yildiz-model.md §5, §7, §9)."""

import numpy as np

import hexadyn as hd


def test_holding_voltage_home(model):
    V = model.holding_voltages(model.platform.home)
    assert V.shape == (6,)
    np.testing.assert_allclose(V, 3.357, atol=0.005)
    # spec §6.1: F = 3.693 N, i = 0.3357 A per leg at home
    np.testing.assert_allclose(model.holding_forces(model.platform.home), 3.693, atol=5e-4)


def test_state_matrix_P5(model):
    Phi = model.state_matrix(hd.Pose.identity([0.0, 0.0, 0.45]))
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


def test_open_loop_saddle_at_home(model):
    home = model.platform.home
    A, B = model.linearize(model.state(home), model.holding_voltages(home))
    assert A.shape == (18, 18) and B.shape == (18, 6)
    lam = np.linalg.eigvals(A)
    unstable = np.sort(lam.real[lam.real > 0])[::-1]
    assert len(unstable) == 4
    np.testing.assert_allclose(unstable[:3], [4.4, 4.4, 2.8], atol=0.05)
    assert abs(unstable[3] - 0.12) < 0.01


def test_geometric_stiffness_is_the_hessian_of_the_potential(model):
    """spec §5's dynamics-free check: at home under constant (holding) leg forces, the
    Hessian of U = V_grav − Σ F_i L_i in (δφ, δt) has eigenvalues −52 (×2, lateral),
    −7.8 (heave), −0.72 (yaw), +0.11 (×2, tilt); and the linearisation's pose block is
    −Ĩ⁻¹ times that Hessian."""
    from hexadyn.rotations import exp_so3

    home = model.platform.home
    F = model.holding_forces(home)

    def U(z):
        pose = hd.Pose.from_matrix(home.position + z[3:], exp_so3(z[:3]) @ home.rotation)
        x = model.state(pose, currents=np.zeros(6))
        return model.energy(x).potential - F @ model.platform.actuator_coordinates(pose)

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
    A, _ = model.linearize(model.state(home), model.holding_voltages(home))
    K = -model.virtual_inertia(home) @ A[6:12, 0:6][:, [3, 4, 5, 0, 1, 2]]
    np.testing.assert_allclose(K, H, rtol=0, atol=1e-6 * np.abs(H).max())
