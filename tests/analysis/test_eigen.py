"""Eigen-analysis at one pose (hexadyn.analysis.eigen): the full linearisation's open-loop
saddle, the potential Hessian, clusters and mode shapes (docs/model.md §11)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import hexadyn as hd
from hexadyn.analysis import eigen
from hexadyn.errors import HexadynError, KinematicsError, ParameterError, SingularityError
from reference.phi_numpy import full_matrices as reference_full_matrices
from reference.phi_numpy import potential_hessian as reference_hessian


def _random_poses(n, seed=1):
    rng = np.random.default_rng(seed)
    pos = np.c_[rng.uniform(-0.03, 0.03, (n, 2)), rng.uniform(0.37, 0.43, n)]
    return hd.Pose.from_angles(pos, rng.uniform(-0.12, 0.12, (n, 3)))


def test_full_linearisation_at_home_is_a_saddle(model):
    res = hd.eigen_analysis(model, model.platform.home)
    assert res.stable and not res.open_loop_stable
    ev = res.full_eigenvalues.real
    assert ev.shape == (18,) and res.phi_eigenvalues.shape == (12,)
    # docs/model.md §11.3: +4.4 (×2, sway), +2.8 (yaw), +0.12 (heave), −0.15 (×2, tilt)
    np.testing.assert_allclose(ev[:4], [4.42, 4.42, 2.84, 0.12], atol=0.01)
    np.testing.assert_allclose(ev[4:6], [-0.15, -0.15], atol=0.01)
    labels = [lab for _, lab in res.unstable_modes]
    assert sorted(labels) == ["rz", "x", "y", "z"]
    text = res.statement()
    assert "pose is frozen" in text and "saddle" in text and "NOT stable" in text
    # the 12 remaining roots are Φ's, shifted only slightly
    assert res.max_real_part < 0 < res.full_max_real_part


def test_full_matrices_equal_hessian_form_of_reference(model, damped):
    """The batched full linearisation (the model's linearize at the holding equilibrium)
    against the analytic Hessian form, ≤ 1e-12 of max |A|."""
    poses = _random_poses(6, seed=2)
    for m in (model, damped):
        A, B = eigen.full_matrices(m, poses)
        ref = reference_full_matrices(m, poses)
        for k in range(6):
            assert np.abs(A[k] - ref[k]).max() <= 1e-12 * np.abs(ref[k]).max()
        np.testing.assert_array_equal(B[12:], np.eye(6) / m.params.La)


def test_potential_hessian(model):
    """docs/model.md §11.3: the Hessian of U = V_grav − Σ F_i L_i at home (−52 ×2, −7.8,
    −0.72, +0.11 ×2), against the analytic reference and a second-difference Hessian of U
    computed from inverse kinematics alone."""
    home = model.platform.home
    H = eigen.potential_hessian(model, home)
    np.testing.assert_allclose(H, H.T, atol=1e-12)
    ev = np.linalg.eigvalsh(H)
    np.testing.assert_allclose(ev, [-51.99, -51.99, -7.76, -0.716, 0.108, 0.108], atol=0.01)
    poses = _random_poses(4, seed=6)
    ref = reference_hessian(model, poses)
    assert np.abs(eigen.potential_hessian(model, poses) - ref).max() <= 1e-10 * np.abs(ref).max()
    p, plat = model.params, model.platform
    F = model.holding_forces(home)

    def U(xi):
        R = Rotation.from_rotvec(xi[:3]).as_matrix() @ home.rotation
        pose = hd.Pose(home.position + xi[3:], R)
        S = plat.inverse_kinematics(pose).leg_vectors
        L = np.linalg.norm(S, axis=1)
        return p.m_p * p.g * pose.position[2] + p.m_g * p.g * p.c_g * S[:, 2].sum() - F @ L

    h = 1e-4
    Hfd = np.empty((6, 6))
    E = np.eye(6) * h
    for a in range(6):
        for b in range(6):
            Hfd[a, b] = (U(E[a] + E[b]) - U(E[a] - E[b]) - U(-E[a] + E[b]) + U(-E[a] - E[b])) / (
                4 * h * h
            )
    assert np.abs(Hfd - H).max() <= 1e-5 * np.abs(H).max()


def test_damped_preset_is_still_unstable(damped):
    """docs/model.md §11.3: R_θ = 1.719 slows the divergence (+0.78 sway, +0.48 yaw, +0.11
    heave)."""
    res = hd.eigen_analysis(damped, damped.platform.home)
    np.testing.assert_allclose(res.full_eigenvalues.real[:4], [0.78, 0.78, 0.48, 0.11], atol=0.01)
    assert not res.open_loop_stable and res.stable


def test_mode_shapes_at_p5(model):
    res = hd.eigen_analysis(model, [0.0, 0.0, 0.45])
    mech = res.mechanical_eigenvalues.real
    np.testing.assert_allclose(mech, [-2.28, -2.28, -11.14, -27.40, -27.40, -30.62], atol=0.005)
    assert set(res.mode_labels[:2]) == {"x", "y"}  # slow doublet: lateral sway
    assert res.mode_labels[2] == "rz"  # yaw
    assert res.mode_labels[5] == "z"  # heave
    assert all(set(lab.split("+")) <= {"rx", "ry"} for lab in res.mode_labels[3:5])
    np.testing.assert_allclose(res.mode_shapes.sum(axis=1), 1.0)
    np.testing.assert_allclose(res.natural_frequencies, np.abs(res.phi_eigenvalues))
    np.testing.assert_allclose(res.damping_ratios, 1.0)
    np.testing.assert_allclose(res.holding_voltages, 3.3042, atol=1e-4)
    assert 200 < res.cluster_separation < 230
    assert "Φ" in res.summary()


def test_phi_of_the_analysis_is_the_models_state_matrix(model):
    pose = _random_poses(1, seed=9)[0]
    res = hd.eigen_analysis(model, pose)
    np.testing.assert_array_equal(res.phi, model.state_matrix(pose))
    A, _ = model.linearize(model.state(pose), model.holding_voltages(pose))
    np.testing.assert_allclose(res.full, A, rtol=0, atol=1e-14 * np.abs(A).max())


def test_errors(model):
    with pytest.raises(KinematicsError, match="one pose"):
        hd.eigen_analysis(model, hd.Pose.identity(hd.table1_points()))
    with pytest.raises(ParameterError, match="expected a dynamic model such as hd.BondGraphModel"):
        hd.eigen_analysis(object(), [0, 0, 0.4])
    with pytest.raises(KinematicsError, match="shape"):
        hd.eigen_analysis(model, [0.0, 0.4])
    # the flat singularity: platform joints in the plane of the base joints (z = b_z)
    with pytest.raises(SingularityError, match="cond"):
        hd.eigen_analysis(model, [0.0, 0.0, 0.032])
    assert issubclass(KinematicsError, HexadynError)


# --------------------------------------------------------------------------- other actuators
def _screw_rig_and_motor():
    bs = hd.BondGraphModel(hd.preset("yildiz2012_ballscrew"))
    act = bs.actuator
    n = act.ratio
    lm = hd.BondGraphModel(
        hd.preset("yildiz2012"),
        Kt=act.Km * n,
        m_u=bs.params.m_u + act.rotor_inertia * n**2,
        La=act.La,
        Ra=act.Ra,
    )
    return bs, lm


def test_ballscrew_phi_is_the_equivalent_motors_papers_phi():
    """Φ of a derived model (A[6:, 6:] at the equilibrium) against the papers' Φ kernel of
    the equivalent linear motor (Kt = n Km, m_u + J n²)."""
    bs, lm = _screw_rig_and_motor()
    pose = hd.Pose.identity([0.01, -0.02, 0.43])
    res, ref = eigen.eigen_analysis(bs, pose), eigen.eigen_analysis(lm, pose)
    assert res.phi.shape == (12, 12) and res.full.shape == (18, 18)
    np.testing.assert_allclose(res.phi, lm.state_matrix(pose), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(res.phi_eigenvalues, ref.phi_eigenvalues, rtol=1e-8)
    np.testing.assert_allclose(res.full_eigenvalues, ref.full_eigenvalues, rtol=1e-7, atol=1e-9)
    assert res.ra_over_la == pytest.approx(bs.actuator.Ra / bs.actuator.La)
    with pytest.raises(ParameterError, match="ballscrew"):
        bs.state_matrix(pose)  # the compiled Φ has no rotor inertia: refused


def test_hydraulic_eigen_analysis_names_the_actuator_cluster():
    m = hd.BondGraphModel(hd.preset("hydraulic66"))
    res = eigen.eigen_analysis(m, m.platform.home)
    assert res.phi.shape == (18, 18) and res.full.shape == (24, 24)
    assert res.actuator == "hydraulic" and np.isnan(res.ra_over_la)
    # valve closed: six oil-column oscillations (±iω) and twelve conserved oil volumes (0)
    fev = res.full_eigenvalues
    assert np.sum(np.abs(fev) < 1e-6) == 12
    assert np.all(np.abs(fev.real) < 1e-2 * np.abs(fev).max())
    text = res.summary()
    assert "Φ actuator cluster" in text and "constant holding inputs" in text
    assert "24×24" in text
