"""Stability analysis (issue 5): Table 1, Φ against the model and finite differences, the full
linearisation's open-loop instability, scans, python-control export.

Reference values: the papers' Table 1 (spec yildiz-model.md §7, errata "Stability") and the
spec's independent reference implementation (§7 full table, §5 Hessian).
"""

from __future__ import annotations

import csv
import sys

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.analysis import stability as st
from hexadyn.errors import HexadynError, KinematicsError, SingularityError, WorkspaceError


@pytest.fixture(scope="module")
def comparison(model):
    return st.table1_comparison(model)


# spec §7 full table, reference implementation of `yildiz2012` (2 decimals / 1 decimal)
REF_MECH = {
    "P1": [-2.64, -2.75, -12.42, -26.67, -26.80, -29.91],
    "P2": [-2.66, -2.73, -12.43, -26.35, -27.11, -29.91],
    "P3": [-2.68, -2.71, -12.43, -26.20, -27.27, -29.91],
    "P5": [-2.28, -2.28, -11.14, -27.40, -27.40, -30.62],
    "P6": [-3.37, -3.37, -14.90, -25.72, -25.72, -28.62],
    "P7": [-2.37, -2.40, -11.45, -26.96, -27.48, -30.44],
    "P8": [-2.36, -2.41, -11.45, -27.11, -27.33, -30.44],
    "P11": [-3.10, -3.15, -13.97, -25.74, -26.41, -29.10],
    "P12": [-3.09, -3.17, -13.97, -25.94, -26.22, -29.10],
}
REF_ELEC = {
    "P1": [-6636.9, -6640.0, -6640.1, -6654.3, -6663.9, -6664.0],
    "P5": [-6636.2, -6639.4, -6639.4, -6655.6, -6664.4, -6664.4],
    "P6": [-6638.2, -6641.1, -6641.1, -6651.8, -6663.3, -6663.3],
    "P11": [-6637.7, -6640.4, -6641.0, -6652.8, -6663.5, -6663.6],
}
REF_FULL_TOP4 = {
    "P1": [4.49, 4.42, 2.92, 0.14],
    "P5": [4.38, 4.38, 3.12, 0.08],
    "P6": [4.42, 4.42, 2.52, 0.19],
    "P7": [4.42, 4.40, 3.07, 0.09],
    "P11": [4.47, 4.43, 2.68, 0.16],
    "P12": [4.48, 4.42, 2.68, 0.16],
}


def _random_poses(n, seed=1):
    rng = np.random.default_rng(seed)
    pos = np.c_[rng.uniform(-0.03, 0.03, (n, 2)), rng.uniform(0.37, 0.43, n)]
    return hd.Pose.from_angles(pos, rng.uniform(-0.12, 0.12, (n, 3)))


# --------------------------------------------------------------------------- Table 1 data


def test_table1_points_geometry():
    P = hd.table1_points()
    assert P.shape == (14, 3)
    np.testing.assert_array_equal(P[4], [0.0, 0.0, 0.45])
    np.testing.assert_array_equal(P[10], [0.025, 0.025, 0.365])
    r = np.linalg.norm(P - [0.0, 0.0, 0.4], axis=1)
    np.testing.assert_allclose(r[:6], 0.05, atol=1e-15)  # P1–P6 on the 50 mm sphere
    np.testing.assert_allclose(r[6:], 0.0497, atol=1e-4)  # P7–P14 at 49.7 mm
    rows = st.table1_rows()
    assert [r.name for r in rows] == list(st.TABLE1_NAMES)
    # the paper's mirror symmetry y -> -y: P7 = P10, P8 = P9, P11 = P14, P12 = P13
    for a, b in ((7, 10), (8, 9), (11, 14), (12, 13)):
        assert rows[a - 1].mechanical == rows[b - 1].mechanical
        np.testing.assert_allclose(P[a - 1] * [1, -1, 1], P[b - 1])
    assert sum(r.electrical is not None for r in rows) == 7


# --------------------------------------------------------------------------- Table 1 checks


def test_table1_twelve_real_eigenvalues(model):
    """12 real eigenvalues counted with multiplicity (errata: exact doublets at P5, P6)."""
    phi = st.phi_matrices(model, st.table1_poses())
    raw = np.linalg.eigvals(phi)
    assert np.all(np.abs(raw.imag) <= 1e-9 * np.abs(raw))
    scan = hd.stability_scan(model, hd.table1_points())
    assert scan.all_real.all() and scan.stable.all()
    # clusters: six electrical near -Ra/La, six mechanical
    assert np.all(np.abs(scan.electrical_eigenvalues + 6666.67) < 40)
    assert np.all(scan.mechanical_eigenvalues.real > -40)


def test_table1_mechanical_against_paper(comparison):
    lr = comparison.log_ratio
    assert lr.shape == (14, 6)
    assert np.abs(lr).max() <= 0.08, np.abs(lr).max()
    assert comparison.rms_log_ratio <= 0.035, comparison.rms_log_ratio
    # and not trivially: a 10 % error in every root would fail the rms criterion
    assert np.sqrt(np.mean((lr + np.log(1.1)) ** 2)) > 0.035


def test_table1_electrical_against_paper(comparison):
    err = comparison.electrical_rel_error()
    assert err.count() == 42
    assert float(err.max()) <= 0.01
    assert float(err.max()) <= 5e-4  # in fact far better than the 1 % criterion


def test_table1_against_reference_implementation(comparison):
    names = list(st.TABLE1_NAMES)
    for nm, ref in REF_MECH.items():
        np.testing.assert_allclose(comparison.mechanical[names.index(nm)], ref, atol=0.0051)
    for nm, ref in REF_ELEC.items():
        np.testing.assert_allclose(comparison.electrical[names.index(nm)], ref, atol=0.051)
    fev = comparison.scan.full_eigenvalues
    for nm, ref in REF_FULL_TOP4.items():
        np.testing.assert_allclose(fev[names.index(nm), :4].real, ref, atol=0.0051)


def test_table1_outputs(comparison, tmp_path):
    text = comparison.table()
    assert "P14" in text and "saddle" in text and "rms log" in text
    path = comparison.to_csv(tmp_path / "t1.csv")
    rows = list(csv.DictReader(path.open()))
    assert len(rows) == 14 * 12
    mech = [r for r in rows if r["cluster"] == "mechanical"]
    lr = np.array([float(r["log_ratio"]) for r in mech])
    np.testing.assert_allclose(lr, comparison.log_ratio.ravel(), atol=1e-6)


# --------------------------------------------------------------------------- Φ identities


def test_batched_phi_equals_model_state_matrix(model, damped):
    """The batched assembly against the model's own Φ to 1e-12 (relative to max |Φ|)."""
    poses = _random_poses(12)
    for m in (model, damped.with_params(I_P=[[0.02, 0.001, 0.0], [0.001, 0.015, 0.0],
                                              [0.0, 0.0, 0.009]])):  # fmt: skip
        phi = st.phi_matrices(m, poses)
        ref = np.stack([m.state_matrix(p) for p in poses])
        assert np.abs(phi - ref).max() <= 1e-12 * np.abs(ref).max()
        np.testing.assert_allclose(
            st.holding_currents(m, poses),
            np.stack([m.holding_currents(p) for p in poses]),
            rtol=1e-12,
            atol=1e-14,
        )


def test_batched_full_equals_model_linearize(model, damped):
    """Analytic Hessian form of the full linearisation against the model's complex step."""
    poses = _random_poses(6, seed=2)
    for m in (model, damped):
        A, B = st.full_matrices(m, poses)
        for k, p in enumerate(poses):
            Ar, Br = m.linearize(m.state(p), m.holding_voltages(p))
            assert np.abs(A[k] - Ar).max() <= 1e-12 * np.abs(Ar).max()
            np.testing.assert_array_equal(B, Br)


@pytest.mark.parametrize("name", ["P1", "P5", "P6", "P11"])
def test_phi_eigenvalues_against_fd_jacobian_of_rhs(model, name):
    """Eigenvalues of Φ vs those of a central-difference Jacobian of rhs over [ω, ṫ, i] at
    rest at the holding currents: ≤ 1e-6 relative."""
    pose = hd.Pose.identity(hd.table1_points()[st.TABLE1_NAMES.index(name)])
    x0 = model.state(pose)
    u0 = model.holding_voltages(pose)
    J = np.empty((12, 12))
    for j in range(12):
        h = 1e-6
        xp, xm = x0.copy(), x0.copy()
        xp[7 + j] += h
        xm[7 + j] -= h
        J[:, j] = (model.rhs(0.0, xp, u0)[7:] - model.rhs(0.0, xm, u0)[7:]) / (2 * h)
    ev_fd = np.sort_complex(np.linalg.eigvals(J))
    res = hd.eigen_analysis(model, pose)
    ev = np.sort_complex(res.phi_eigenvalues)
    assert np.max(np.abs(ev_fd - ev) / np.abs(ev)) <= 1e-6


# --------------------------------------------------------------------------- full linearisation


def test_full_linearisation_at_home_is_a_saddle(model):
    res = hd.eigen_analysis(model, model.platform.home)
    assert res.stable and not res.open_loop_stable
    ev = res.full_eigenvalues.real
    assert ev.shape == (18,) and res.phi_eigenvalues.shape == (12,)
    # spec §5: +4.4 (×2, sway), +2.8 (yaw), +0.12 (heave), −0.15 (×2, tilt)
    np.testing.assert_allclose(ev[:4], [4.42, 4.42, 2.84, 0.12], atol=0.01)
    np.testing.assert_allclose(ev[4:6], [-0.15, -0.15], atol=0.01)
    labels = [lab for _, lab in res.unstable_modes]
    assert sorted(labels) == ["rz", "x", "y", "z"]
    text = res.statement()
    assert "pose is frozen" in text and "saddle" in text and "NOT stable" in text
    # the 12 remaining roots are Φ's, shifted only slightly
    assert res.max_real_part < 0 < res.full_max_real_part


def test_potential_hessian(model):
    """Spec §5: the Hessian of U = V_grav − Σ F_i L_i at home (−52 ×2, −7.8, −0.72, +0.11 ×2),
    and against a second-difference Hessian of U computed from inverse kinematics alone."""
    home = model.platform.home
    H = st.potential_hessian(model, home)
    np.testing.assert_allclose(H, H.T, atol=1e-12)
    ev = np.linalg.eigvalsh(H)
    np.testing.assert_allclose(ev, [-51.99, -51.99, -7.76, -0.716, 0.108, 0.108], atol=0.01)
    p, plat = model.params, model.platform
    F = model.holding_forces(home)

    def U(xi):
        R = hd.Pose.from_rotation([0, 0, 0], __import__("scipy").spatial.transform.Rotation
                                  .from_rotvec(xi[:3])).rotation @ home.rotation  # fmt: skip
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
    """Spec §5: R_θ = 1.719 slows the divergence (+0.78 sway, +0.48 yaw, +0.11 heave)."""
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


# --------------------------------------------------------------------------- scans


def test_scan_matches_single_pose_analysis(model, tmp_path):
    poses = _random_poses(40, seed=3)
    scan = hd.stability_scan(model, poses, full=True)
    assert len(scan) == 40
    for k in (0, 17, 39):
        res = scan[k]
        np.testing.assert_allclose(res.phi_eigenvalues, scan.phi_eigenvalues[k], rtol=1e-10)
        np.testing.assert_allclose(res.full_eigenvalues, scan.full_eigenvalues[k], rtol=1e-9,
                                   atol=1e-9)  # fmt: skip
    assert scan.stable.all() and not scan.open_loop_stable.any()
    # chunking does not change anything
    scan2 = hd.stability_scan(model, poses, chunk=7)
    np.testing.assert_array_equal(scan2.phi_eigenvalues, scan.phi_eigenvalues)
    with pytest.raises(HexadynError, match="full=True"):
        _ = scan2.open_loop_stable
    path = scan.to_csv(tmp_path / "scan.csv")
    rows = list(csv.DictReader(path.open()))
    assert len(rows) == 40
    np.testing.assert_allclose(
        [float(r["phi_re_1"]) for r in rows], scan.phi_eigenvalues[:, 0].real, rtol=1e-10
    )
    np.testing.assert_allclose([float(r["gamma_xyz"]) for r in rows], poses.angles()[:, 0])
    assert "saddle" in scan.statement()
    sub = scan.select([3, 5])
    np.testing.assert_array_equal(sub.phi_eigenvalues, scan.phi_eigenvalues[[3, 5]])
    np.testing.assert_array_equal(sub.poses.position, poses.position[[3, 5]])
    assert len(scan.select(scan.stable)) == 40


def test_scan_progress_bar(model, capsys):
    hd.stability_scan(model, hd.table1_points(), progress=True, chunk=5)
    assert "pose" in capsys.readouterr().err


def test_grid_scan_restricted_to_workspace(model):
    x = np.linspace(-0.08, 0.08, 9)
    z = np.linspace(0.33, 0.47, 8)
    scan = hd.stability_grid(model, x=x, z=z, full=True)
    plat = model.platform
    _, mask = plat.workspace_grid(x, [0.0], z)
    assert len(scan) == mask.sum() < mask.size
    assert scan.in_workspace.all()
    g = scan.grid_values("slowest_mechanical")
    assert g.shape == (9, 1, 8, 1, 1, 1)
    np.testing.assert_array_equal(~np.ma.getmaskarray(g).ravel(), mask)
    assert (g.compressed() < 0).all()
    assert (scan.grid_values("full_max_real_part").compressed() > 0).all()
    with pytest.raises(WorkspaceError):
        hd.stability_grid(model, z=[1.0])
    with pytest.raises(HexadynError, match="unknown scan quantity"):
        scan.quantity("nope")


def test_generic_model_path(model):
    """A leg model other than PaperLegs goes through the model's own methods pose by pose."""

    class Delegate:  # same physics, another class: forces the generic path
        def __init__(self, legs):
            self._l = legs

        def __getattr__(self, name):
            return getattr(self._l, name)

        def virtual_inertia(self, kin):
            return self._l.virtual_inertia(kin)

        def gyristor(self, kin):
            return self._l.gyristor(kin)

        def bias(self, kin):
            return self._l.bias(kin)

        def gravity(self, kin, g):
            return self._l.gravity(kin, g)

        def potential_energy(self, kin, g):
            return self._l.potential_energy(kin, g)

        def kinetic_energy(self, kin):
            return self._l.kinetic_energy(kin)

    other = model.with_legs(Delegate(model.legs))
    assert not st._is_paper_model(other)
    poses = _random_poses(3, seed=5)
    a = hd.stability_scan(model, poses, full=True)
    b = hd.stability_scan(other, poses, full=True)
    np.testing.assert_allclose(b.phi_eigenvalues, a.phi_eigenvalues, rtol=1e-10)
    np.testing.assert_allclose(b.full_eigenvalues, a.full_eigenvalues, rtol=1e-9, atol=1e-9)
    r = hd.eigen_analysis(other, poses[0])
    np.testing.assert_allclose(r.full_eigenvalues, a.full_eigenvalues[0], rtol=1e-9, atol=1e-9)


def test_errors(model):
    with pytest.raises(KinematicsError, match="one pose"):
        hd.eigen_analysis(model, st.table1_poses())
    with pytest.raises(HexadynError, match="BondGraphModel"):
        hd.eigen_analysis(object(), [0, 0, 0.4])
    with pytest.raises(KinematicsError, match="shape"):
        hd.eigen_analysis(model, [0.0, 0.4])
    # the flat singularity: platform joints in the plane of the base joints (z = b_z)
    with pytest.raises(SingularityError, match="cond"):
        hd.eigen_analysis(model, [0.0, 0.0, 0.032])
    poses = hd.Pose.identity(np.array([[0, 0, 0.4], [0, 0, 0.41], [0, 0, 0.032]]))
    with pytest.raises(SingularityError, match="pose 2 of the batch"):
        hd.stability_scan(model, poses, full=True, chunk=2)
    # Φ alone is defined there: a zero root, so not stable
    np.testing.assert_array_equal(hd.stability_scan(model, poses).stable, [True, True, False])


# --------------------------------------------------------------------------- export


def test_statespace_round_trip(model):
    control = pytest.importorskip("control")
    pose = hd.Pose.from_angles([0.01, -0.02, 0.41], [0.05, -0.03, 0.1])
    sys_ = hd.to_statespace(model, pose)
    assert isinstance(sys_, control.StateSpace)
    assert sys_.input_labels == [f"V{k}" for k in range(1, 7)]
    assert sys_.output_labels[:3] == ["x", "y", "z"] and sys_.output_labels[-1] == "L6"
    assert sys_.state_labels[12] == "i_1" and len(sys_.state_labels) == 18
    assert sys_.state_labels[:4] == ["dt_x", "dt_y", "dt_z", "dphi_x"]
    poles = np.sort_complex(sys_.poles())
    ev = np.sort_complex(hd.eigen_analysis(model, pose).full_eigenvalues)
    np.testing.assert_allclose(poles, ev, rtol=1e-9, atol=1e-9)
    # leg-length outputs: C against the leg lengths at a slightly moved pose
    lin = st.to_statespace(model, pose, raw=True)
    dxi = np.array([1e-6, -2e-6, 1.5e-6, 2e-6, 1e-6, -3e-6])  # [δt, δφ]
    from scipy.spatial.transform import Rotation

    def lengths(sign):
        R = Rotation.from_rotvec(sign * dxi[3:]).as_matrix() @ pose.rotation
        return model.platform.actuator_coordinates(hd.Pose(pose.position + sign * dxi[:3], R))

    dL = 0.5 * (lengths(1.0) - lengths(-1.0))  # central: no second-order term
    np.testing.assert_allclose(lin.y0[6:], model.platform.actuator_coordinates(pose))
    x = np.zeros(18)
    x[:6] = dxi
    np.testing.assert_allclose(lin.C[6:] @ x, dL, rtol=1e-8, atol=1e-16)
    np.testing.assert_allclose(lin.u0, model.holding_voltages(pose), rtol=1e-12)


def test_statespace_without_control(model, monkeypatch):
    monkeypatch.setitem(sys.modules, "control", None)
    with pytest.warns(UserWarning, match="python-control"):
        lin = st.to_statespace(model, model.platform.home)
    assert isinstance(lin, st.Linearization)
    A, B, C, D = lin[:4]
    assert A.shape == (18, 18) and B.shape == (18, 6) and C.shape == (12, 18) and D.shape == (12, 6)
    with pytest.raises(ImportError, match="python-control"):
        st.to_statespace(model, model.platform.home, raw=False)


def test_zero_gravity_full_linearisation_is_phi_plus_free_pose(model):
    """With g = 0 nothing loads the legs: H_U = 0 and the full linearisation's spectrum is Φ's
    plus six zeros (the pose is neutrally free), at any pose."""
    m0 = model.with_params(g=0.0)
    poses = _random_poses(4, seed=7)
    scan = hd.stability_scan(m0, poses, full=True)
    for k in range(4):
        fev = scan.full_eigenvalues[k]
        zero = np.abs(fev) < 1e-9
        assert zero.sum() == 6
        np.testing.assert_allclose(
            np.sort_complex(fev[~zero]), np.sort_complex(scan.phi_eigenvalues[k]), rtol=1e-10
        )
    assert np.abs(st.potential_hessian(m0, poses)).max() == 0.0
