"""hd.workspace and hd.orientation_workspace against independent Monte Carlo estimates (the
legs written from their definitions in numpy): each volume lies within 3σ of the estimate."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.design.workspace import orientation_workspace, tilt_torsion_matrix, workspace
from hexadyn.errors import GeometryError, ParameterError

N_MC = 40_000


def _coordinates(plat, t, R):
    """Actuator coordinates (N, 6) of poses t (N, 3), R (N, 3, 3) (complex allowed), from
    the leg definitions: |P − b| (UPS), the slider Δl with |P − C⁰ − Δl e| = c (PSS)."""
    P = t[:, None, :] + np.einsum("nij,kj->nki", R, plat.platform_points)
    w = P - plat.base_points
    if isinstance(plat.legs, hd.UPSLegs):
        return np.sqrt(np.sum(w * w, axis=-1)), w
    e, c = plat.legs.axes, plat.legs.rod_lengths
    ew = np.sum(e * w, axis=-1)
    D = c**2 - np.sum(w * w, axis=-1) + ew**2
    with np.errstate(invalid="ignore"):
        return ew - np.sqrt(np.where(D.real > 0, D, np.nan)), w


def _feasible(plat, t, R, max_condition):
    """Independent test of poses t (N, 3), R (N, 3, 3) or (3, 3): reach, strokes, joint
    angles, cond of ∂ρ/∂x (complex steps in t and in R → (E + i h [e_j]×) R)."""
    t = np.atleast_2d(t)
    R = np.broadcast_to(R, (t.shape[0], 3, 3))
    rho, w = _coordinates(plat, t, R)
    ok = np.all(np.isfinite(rho), axis=1)
    if plat.stroke is not None:
        ok &= np.all((rho >= plat.stroke[:, 0]) & (rho <= plat.stroke[:, 1]), axis=1)
    if plat.joint_limits is not None:
        s = w / np.linalg.norm(w, axis=-1, keepdims=True)
        base = np.arccos(np.clip(np.sum(s * plat.base_axes, axis=-1), -1, 1))
        top_axes = np.einsum("nij,kj->nki", R, plat.platform_axes)
        top = np.arccos(np.clip(np.sum(s * top_axes, axis=-1), -1, 1))
        ok &= np.all(base <= plat.joint_limits[0], axis=1)
        ok &= np.all(top <= plat.joint_limits[1], axis=1)
    h = 1e-30
    J = np.empty(rho.shape + (6,))
    for j in range(6):
        dt = np.zeros(3, dtype=complex)
        dR = np.eye(3, dtype=complex)
        if j < 3:
            a = np.zeros(3)
            a[j] = 1.0
            dR = dR + 1j * h * np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
        else:
            dt[j - 3] = 1j * h
        J[..., j] = _coordinates(plat, t + dt, np.einsum("ij,njk->nik", dR, R))[0].imag / h
    good = ok.copy()
    good[ok] = np.linalg.cond(J[ok]) <= max_condition
    return good


def _on_home_side(plat, t):
    return t[:, 2] > 0  # the mirror image below the base is not the rig's workspace


@pytest.mark.parametrize(
    ("name", "orientation", "limits", "cmax"),
    [
        ("yildiz2012", (0.0, 0.0, 0.0), None, 1e3),
        ("yildiz2012", (0.05, -0.08, 0.2), (0.6, 0.7), 1e3),
        ("yildiz2012", (0.0, 0.0, 0.0), None, 19.0),
    ],
    ids=["home", "tilted-joint-limits", "condition-bound"],
)
def test_translational_volume_within_monte_carlo(name, orientation, limits, cmax):
    plat = hd.preset(name)
    if limits is not None:
        plat = plat.replace(joint_limits=limits)
    res = workspace(plat, orientation, resolution=31, max_condition=cmax)
    box = res.bounds.copy()
    pad = 0.05 * (box[:, 1] - box[:, 0])  # a box wider than the one the result searched
    box[:, 0] -= pad
    box[:, 1] += pad
    rng = np.random.default_rng(1)
    pts = box[:, 0] + rng.random((N_MC, 3)) * (box[:, 1] - box[:, 0])
    R = res.rotation
    hits = _on_home_side(plat, pts) & _feasible(plat, pts, R, cmax)
    V_box = np.prod(box[:, 1] - box[:, 0])
    p = hits.mean()
    mc, sigma = p * V_box, V_box * np.sqrt(p * (1 - p) / N_MC)
    assert 0.02 < p < 0.98
    assert abs(res.volume - mc) <= 3 * sigma, (res.volume, mc, sigma)


def test_joint_limits_and_condition_bound_shrink_the_workspace():
    plat = hd.preset("yildiz2012")
    free = workspace(plat, resolution=21).volume
    assert workspace(plat.replace(joint_limits=(0.45, 0.45)), resolution=21).volume < 0.95 * free
    assert workspace(plat, resolution=21, max_condition=18.0).volume < 0.95 * free


def test_orthogonal_platform_with_bounds():
    plat = hd.preset("liu2012")
    with pytest.raises(GeometryError, match="no stroke limits: give the box to search"):
        workspace(plat)
    plat = plat.replace(stroke=[-0.05, 0.05])
    res = workspace(plat, resolution=21, max_condition=50.0)
    assert res.volume > 0
    ok = res.inside.ravel()
    X, Y, Z = np.meshgrid(*res.axes, indexing="ij")
    k = np.flatnonzero(ok)[:: max(1, ok.sum() // 20)]
    pts = np.stack([X.flat[k], Y.flat[k], Z.flat[k]], axis=1)  # cells said inside are inside
    assert np.all(_feasible(plat, pts, res.rotation, 50.0))


def test_orientation_solid_angle_within_monte_carlo():
    plat = hd.preset("yildiz2012").replace(joint_limits=(0.7, 0.7))
    res = orientation_workspace(plat, resolution=(60, 72))
    rng = np.random.default_rng(2)
    n = 20_000
    # uniform directions on the cap that the result says holds every reachable normal
    top = res.tilt_edges[-1]
    cos_t = 1 - rng.random(n) * (1 - np.cos(top))
    tilt, az = np.arccos(cos_t), rng.uniform(-np.pi, np.pi, n)
    Rs = tilt_torsion_matrix(az, tilt, 0.0)
    hits = _feasible(plat, np.broadcast_to(res.position, (n, 3)), Rs, 1e3)
    cap = 2 * np.pi * (1 - np.cos(top))
    p = hits.mean()
    mc, sigma = p * cap, cap * np.sqrt(p * (1 - p) / n)
    assert 0.05 < p < 0.95
    assert abs(res.solid_angle - mc) <= 3 * sigma, (res.solid_angle, mc, sigma)
    assert res.volume == res.solid_angle


def test_tilt_torsion_normal():
    R = tilt_torsion_matrix(np.array([0.3]), np.array([0.2]), 0.1)[0]
    np.testing.assert_allclose(
        R @ [0, 0, 1], [np.cos(0.3) * np.sin(0.2), np.sin(0.3) * np.sin(0.2), np.cos(0.2)]
    )
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-15)


def test_results_tables_plots_and_bad_input(tmp_path):
    plat = hd.preset("yildiz2012")
    res = workspace(plat, resolution=11)
    df = res.to_pandas()
    assert df["inside"].sum() == res.inside.sum()
    res.plot().savefig(tmp_path / "w.png")
    ores = orientation_workspace(plat, resolution=(20, 24))
    assert len(ores.to_pandas()) == 20 * 24
    ores.plot().savefig(tmp_path / "o.png")
    with pytest.raises(ParameterError, match="max_condition = 0.5 must be >= 1"):
        workspace(plat, max_condition=0.5)
    with pytest.raises(ParameterError, match="resolution = 2 must be an integer in"):
        workspace(plat, resolution=2)
    with pytest.raises(ParameterError, match="bounds of z: max"):
        workspace(plat, bounds=[[0, 1], [0, 1], [1, 0]])
    with pytest.raises(GeometryError):
        workspace("yildiz2012")
