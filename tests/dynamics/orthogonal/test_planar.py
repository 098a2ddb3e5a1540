"""PlanarModel ([L12] (40)–(42) with the corrected B, docs/orthogonal.md §5) and the
out-of-plane instability of the planar controller (docs/orthogonal.md §6.3)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.dynamics.orthogonal.planar import PLANAR_SELECTION, out_of_plane_growth_rates


@pytest.fixture(scope="module")
def plat():
    return hd.preset("liu2012")


@pytest.fixture(scope="module")
def models(plat):
    return hd.OrthogonalModel(plat), hd.PlanarModel(plat)


def _planar_points(rng, n):
    return rng.uniform(-1, 1, (n, 3)) * [0.1, 0.1, 0.3]


def test_B_equals_rows_of_JqT_S(models):
    full, planar = models
    rng = np.random.default_rng(10)
    for qp in _planar_points(rng, 50):
        q, _ = planar.embed(qp)
        G = full.coordinate_jacobian(q).T @ PLANAR_SELECTION
        np.testing.assert_allclose(planar.input_matrix(qp), G[[1, 2, 3]], atol=1e-15)
        # out-of-plane generalised forces (X, β, α) vanish: the planar subspace is invariant
        assert np.abs(G[[0, 4, 5]]).max() < 1e-15


def test_planar_dynamics_equal_full_dynamics_on_the_plane(models):
    full, planar = models
    rng = np.random.default_rng(11)
    for qp in _planar_points(rng, 10):
        qpd = rng.normal(size=3) * 0.2
        u = np.array([5.0, 26.0, 14.0]) + rng.normal(size=3)
        q, qd = planar.embed(qp, qpd)
        qdd = full.forward_dynamics_q(q, qd, planar.drive_forces(u))
        np.testing.assert_allclose(qdd[[1, 2, 3]], planar.forward_dynamics(qp, qpd, u), atol=1e-12)
        assert np.abs(qdd[[0, 4, 5]]).max() < 1e-13


def test_printed_gamma0_matrix(models):
    """The paper's matrix form at γ = 0 with its corrections (docs/orthogonal.md §5, §7)."""
    _, planar = models
    Y, Z = 0.06, 0.03
    c, b, m, n, h = 0.3, 0.35, 0.129, 0.241, 0.02
    sy, sz = np.sqrt(c**2 - Y**2), np.sqrt(c**2 - Z**2)
    ref = np.array(
        [
            [1, Y / sy, Y / sy],
            [Z / sz, 1, 1],
            [-b * Z / sz, m + h * Y / sy, -n + h * Y / sy],
        ]
    )
    np.testing.assert_allclose(planar.input_matrix([Y, Z, 0.0]), ref, atol=1e-15)
    np.testing.assert_allclose(planar.printed_input_matrix([Y, Z, 0.2]), ref, atol=1e-15)
    # its relative error grows roughly like γ (1.2 % at 0.01 rad, 23 % at 0.2 rad)
    for g, rel in ((0.01, 0.012), (0.2, 0.23)):
        B = planar.input_matrix([Y, Z, g])
        err = np.abs(ref - B).max() / np.abs(B).max()
        assert err == pytest.approx(rel, rel=0.05)


def test_planar_inverse_forward_and_equilibrium(models):
    _, planar = models
    u = planar.inverse_dynamics([0, 0, 0], [0, 0, 0], [0, 0, 0])
    M, g, m, n = 4.0, 9.81, 0.129, 0.241
    np.testing.assert_allclose(u, [0.0, n * M * g / (m + n), m * M * g / (m + n)], atol=1e-13)
    a = np.array([0.3, -0.2, 1.0])
    u = planar.inverse_dynamics([0.05, -0.02, 0.1], [0, 0, 0], a)
    np.testing.assert_allclose(planar.forward_dynamics([0.05, -0.02, 0.1], [0, 0, 0], u), a)
    np.testing.assert_allclose(planar.mass_matrix, np.diag([4.0, 4.0, planar.J_x]))


def test_planar_rejects_other_layouts(plat):
    bad = plat.replace(platform_points=plat.platform_points + [0.0, 0.0, 0.001])
    with pytest.raises(hd.GeometryError, match="3-2-1"):
        hd.PlanarModel(bad)
    _, planar = hd.OrthogonalModel(plat), hd.PlanarModel(plat)
    with pytest.raises(hd.WorkspaceError, match="BZ"):
        planar.input_matrix([0.0, 0.31, 0.0])


def test_out_of_plane_growth_rates(plat):
    """The planar law on the full plant has out-of-plane eigenvalues ±5.745,
    ±4.620, ±2.007 1/s; closed forms √(g/c) = 5.72 (lateral) and n√(Mg/(cJ_z)) = 4.62 (yaw)."""
    r = out_of_plane_growth_rates(plat)
    assert np.all(r.growth_rates > 0)
    np.testing.assert_allclose(r.growth_rates, [5.745, 4.620, 2.007], rtol=1e-3)
    np.testing.assert_allclose(
        np.sort(r.eigenvalues.real), [-5.745, -4.620, -2.007, 2.007, 4.620, 5.745], rtol=1e-3
    )
    assert r.lateral_estimate == pytest.approx(5.72, abs=0.005)
    assert r.yaw_estimate == pytest.approx(4.62, abs=0.005)
    assert r.coupling < 1e-12
    # the out-of-plane block (docs/orthogonal.md §6.3): Ẍ = 32.70 X − 0.654 β, β̈ = −13.55 X + 4.336 β,
    # α̈ = 21.35 α
    A = r.matrix
    assert A[6, 0] == pytest.approx(32.70, abs=0.01)
    assert A[6, 4] == pytest.approx(-0.654, abs=0.001)
    assert A[10, 0] == pytest.approx(-13.55, abs=0.01)
    assert A[10, 4] == pytest.approx(4.336, abs=0.001)
    assert A[11, 5] == pytest.approx(21.35, abs=0.01)
    assert "UNSTABLE" in r.summary()


def test_planar_rhs_energy_and_errors(models):
    """rhs = [q̇_p, q̈_p], at rest under the equilibrium pair sums; d(T + P)/dt equals the
    input power (B u) · q̇_p; bad states are refused; F = S u."""
    _, planar = models
    u0 = planar.inverse_dynamics([0, 0, 0], [0, 0, 0], [0, 0, 0])
    np.testing.assert_allclose(planar.rhs(0.0, np.zeros(6), u0), 0.0, atol=1e-14)
    x = np.array([0.01, -0.02, 0.05, 0.1, -0.2, 0.3])
    u = u0 + [1.0, -0.5, 0.3]
    dx = planar.rhs(0.0, x, u)
    np.testing.assert_array_equal(dx[:3], x[3:])
    np.testing.assert_array_equal(dx[3:], planar.forward_dynamics(x[:3], x[3:], u))
    # dE/dt = (B u)·q̇_p: the input power of the pair sums
    e = planar.energies(x)
    assert e["total"] == pytest.approx(e["kinetic"] + e["potential"], rel=1e-15)
    h = 1e-6
    dE = (planar.energies(x + h * dx)["total"] - planar.energies(x - h * dx)["total"]) / (2 * h)
    assert dE == pytest.approx((planar.input_matrix(x[:3]) @ u) @ x[3:], rel=1e-8)
    with pytest.raises(hd.StateError):
        planar.rhs(0.0, np.r_[np.nan, x[1:]], u)
    np.testing.assert_array_equal(
        planar.drive_forces([2.0, 4.0, 6.0]), [0.0, 1.0, 1.0, 2.0, 2.0, 6.0]
    )
