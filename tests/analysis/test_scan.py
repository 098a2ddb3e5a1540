"""Stability scans over batches and grids of poses (hexadyn.analysis.scan)."""

from __future__ import annotations

import csv

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.analysis import scan as sc
from hexadyn.analysis.eigen import clean_real, potential_hessian, sort_eigenvalues
from hexadyn.errors import HexadynError, ParameterError, SingularityError, WorkspaceError
from reference.phi_numpy import phi_matrices as reference_phi
from reference.phi_numpy import phi_with_inertia


def _random_poses(n, seed=1):
    rng = np.random.default_rng(seed)
    pos = np.c_[rng.uniform(-0.03, 0.03, (n, 2)), rng.uniform(0.37, 0.43, n)]
    return hd.Pose.from_angles(pos, rng.uniform(-0.12, 0.12, (n, 3)))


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


@pytest.mark.parametrize("preset", ["yildiz2012", "yildiz2012_damped"])
def test_threaded_scan_equals_eigenvalues_of_reference_phi(preset):
    """600 poses (threaded chunks) against numpy eigvals of the numpy Φ, ≤ 1e-9 relative;
    the threaded and the one-chunk scan agree exactly."""
    m = hd.BondGraphModel(hd.preset(preset))
    poses = _random_poses(600, seed=11)
    scan = hd.stability_scan(m, poses, chunk=128)
    ref, _ = sort_eigenvalues(clean_real(np.linalg.eigvals(reference_phi(m, poses))))
    assert np.max(np.abs(scan.phi_eigenvalues - ref) / np.abs(ref)) <= 1e-9
    one = hd.stability_scan(m, poses, chunk=10**6)
    np.testing.assert_array_equal(one.phi_eigenvalues, scan.phi_eigenvalues)


def test_chunk_bounds_cover_the_batch_evenly():
    for n, chunk, threads in ((20_000, 4096, 2), (14, 5, 1), (257, 4096, 16), (1, 1, 4)):
        b = sc._chunk_bounds(n, chunk, threads)
        assert b[0][0] == 0 and b[-1][1] == n
        assert all(b0 == a1 for (_, b0), (a1, _) in zip(b[:-1], b[1:], strict=True))
        sizes = [e - s for s, e in b]
        assert max(sizes) <= chunk and max(sizes) - min(sizes) <= 1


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


def test_two_body_legs_scan_like_single_poses():
    """The two-body leg model through the same kernels: the scan against eigen_analysis per
    pose and against numpy eigvals of the numpy assembly on the model's Ĩ."""
    m = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    poses = _random_poses(5, seed=5)
    scan = hd.stability_scan(m, poses, full=True)
    for k in (0, 4):
        r = hd.eigen_analysis(m, poses[k])
        np.testing.assert_allclose(r.phi_eigenvalues, scan.phi_eigenvalues[k], rtol=1e-10)
        np.testing.assert_allclose(r.full_eigenvalues, scan.full_eigenvalues[k], rtol=1e-9,
                                   atol=1e-9)  # fmt: skip
    M = np.stack([m.virtual_inertia(poses[k]) for k in range(5)])
    ref, _ = sort_eigenvalues(clean_real(np.linalg.eigvals(phi_with_inertia(m, poses, M))))
    assert np.max(np.abs(scan.phi_eigenvalues - ref) / np.abs(ref)) <= 1e-9
    assert scan.stable.all() and not scan.open_loop_stable.any()


def test_singular_pose_in_a_batch(model):
    poses = hd.Pose.identity(np.array([[0, 0, 0.4], [0, 0, 0.41], [0, 0, 0.032]]))
    with pytest.raises(SingularityError, match="pose 2 of the batch"):
        hd.stability_scan(model, poses, full=True, chunk=2)
    # Φ alone is defined there: a zero root, so not stable
    np.testing.assert_array_equal(hd.stability_scan(model, poses).stable, [True, True, False])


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
    assert np.abs(potential_hessian(m0, poses)).max() <= 1e-12


def test_argument_errors(model):
    with pytest.raises(ParameterError, match="chunk must be >= 1, got 0"):
        hd.stability_scan(model, model.platform.home, chunk=0)
    with pytest.raises(ParameterError, match="grid axis z must be a non-empty 1-D array"):
        hd.stability_grid(model, z=[np.nan])
    scan = hd.stability_scan(model, model.platform.home)
    with pytest.raises(ParameterError, match="full=True"):
        _ = scan.open_loop_stable
    with pytest.raises(ParameterError, match="unknown scan quantity 'nope'"):
        scan.quantity("nope")
    with pytest.raises(ParameterError, match="grid_values needs a grid scan"):
        scan.grid_values("max_real_part")
    with pytest.raises(ParameterError, match="BondGraphModel"):
        hd.stability_scan(object(), [0.0, 0.0, 0.4])


def test_huge_grid_is_refused_before_allocating(model):
    big = np.linspace(-0.1, 0.1, 100_000)
    with pytest.raises(ParameterError, match=r"100000×100000×1×1×1×1 grid has 1e\+10 poses"):
        hd.stability_grid(model, x=big, y=big)


def test_a_list_of_pose_objects_is_a_batch(model):
    poses = _random_poses(5, seed=4)
    as_list = [poses[k] for k in range(5)]
    np.testing.assert_array_equal(
        hd.stability_scan(model, as_list).phi_eigenvalues,
        hd.stability_scan(model, poses).phi_eigenvalues,
    )
    mixed = hd.stability_scan(model, [poses[0], poses[1:3]])  # single and batched poses
    np.testing.assert_array_equal(
        mixed.phi_eigenvalues, hd.stability_scan(model, poses[:3]).phi_eigenvalues
    )
    with pytest.raises(hd.KinematicsError, match="entry 1 of the pose list is a str, not a Pose"):
        hd.stability_scan(model, [poses[0], "home"])
    with pytest.raises(hd.KinematicsError, match="a list of Pose objects, or positions"):
        hd.stability_scan(model, {"x": 1})


def test_scan_of_a_hydraulic_rig_writes_every_eigenvalue(tmp_path):
    m = hd.BondGraphModel(hd.preset("hydraulic66"))
    home = m.platform.home.position
    res = sc.stability_scan(m, [home, home + [0.05, 0.0, 0.0], home + [0, 0, 0.1]], full=True)
    assert res.phi_eigenvalues.shape == (3, 18) and res.full_eigenvalues.shape == (3, 24)
    assert res.electrical_eigenvalues.shape == (3, 12)
    np.testing.assert_allclose(res[1].full_eigenvalues, res.full_eigenvalues[1], rtol=1e-9)
    path = res.to_csv(tmp_path / "scan.csv")
    header = path.read_text().splitlines()[0].split(",")
    assert header[-1] == "full_im_24" and "phi_re_18" in header
