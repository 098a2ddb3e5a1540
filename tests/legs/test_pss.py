"""PSS legs (hexadyn.legs.pss) and the liu2012 preset: IK against the written-out equations
of [L12] (as corrected in docs/orthogonal.md), the Jacobian, FK, the TOML table."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.kinematics import fk
from hexadyn.rotations import exp_so3, matrix_from_angles

A_, B_, H_, C_ = 0.38, 0.35, 0.02, 0.30
M_, N_ = 0.129, 0.241
D_ = np.sqrt(N_**2 - M_**2)
E_ = 0.20


@pytest.fixture(scope="module")
def plat():
    return hd.preset("liu2012")


def _poses(rng, n, dpos, dang):
    q = rng.uniform(-1, 1, (n, 6)) * np.r_[[dpos] * 3, [dang] * 3]
    return q


def explicit_ik(q):
    """[L12] eqs. (1)–(6), as corrected in docs/orthogonal.md, written out entry by entry."""
    X, Y, Z = q[:3]
    A = matrix_from_angles(q[3:])
    a11, a12, a13 = A[0]
    a21, a22, a23 = A[1]
    a31, a32, a33 = A[2]
    a, b, c, d, e, h, m, n = A_, B_, C_, D_, E_, H_, M_, N_
    s = np.sqrt
    return np.array(
        [
            X - a * a11 + a + c - s(c**2 - (Y - a * a21) ** 2 - (Z - a * a31) ** 2),
            Y
            - e * a21
            - b * a22
            + b
            + c
            - s(c**2 - (X - e * a11 - b * a12 + e) ** 2 - (Z - e * a31 - b * a32) ** 2),
            Y
            + e * a21
            - b * a22
            + b
            + c
            - s(c**2 - (X + e * a11 - b * a12 - e) ** 2 - (Z + e * a31 - b * a32) ** 2),
            Z
            + d * a31
            + m * a32
            - h * a33
            + h
            + c
            - s(
                c**2
                - (X + d * a11 + m * a12 - h * a13 - d) ** 2
                - (Y + d * a21 + m * a22 - h * a23 - m) ** 2
            ),
            Z
            - d * a31
            + m * a32
            - h * a33
            + h
            + c
            - s(
                c**2
                - (X - d * a11 + m * a12 - h * a13 + d) ** 2
                - (Y - d * a21 + m * a22 - h * a23 - m) ** 2
            ),
            Z
            - n * a32
            - h * a33
            + h
            + c
            - s(c**2 - (X - n * a12 - h * a13) ** 2 - (Y - n * a22 - h * a23 + n) ** 2),
        ]
    )


def test_preset_geometry(plat):
    assert isinstance(plat.legs, hd.PSSLegs)
    np.testing.assert_allclose(plat.legs.rod_lengths, C_)
    assert np.abs(plat.actuator_coordinates(plat.home)).max() < 1e-15
    rb = plat.params["rigid_body"]
    assert rb["mass"] == 4.0 and rb["g"] == 9.81
    np.testing.assert_allclose(
        np.diag(rb["inertia"]), [0.16387, 0.19307, 0.35587], atol=5e-6, rtol=0
    )
    np.testing.assert_allclose(plat.platform_points[3], [D_, M_, -H_], atol=1e-15)


def test_ik_matches_explicit_equations(plat):
    rng = np.random.default_rng(1)
    qs = _poses(rng, 200, 0.1, 0.2)
    poses = hd.Pose(qs[:, :3], matrix_from_angles(qs[:, 3:]))
    batch = plat.actuator_coordinates(poses)
    for q, row in zip(qs, batch, strict=True):
        ref = explicit_ik(q)
        single = plat.actuator_coordinates(hd.Pose(q[:3], matrix_from_angles(q[3:])))
        assert np.abs(single - ref).max() < 1e-15
        assert np.abs(row - single).max() < 1e-16


def test_home_jacobian_is_the_written_out_matrix(plat):
    K = plat.jacobian(plat.home)
    Jq = np.concatenate([K[:, 3:], K[:, :3]], axis=1)  # E(0) = I
    ref = np.array(
        [
            [1, 0, 0, 0, 0, 0],
            [0, 1, 0, 0, 0, -E_],
            [0, 1, 0, 0, 0, E_],
            [0, 0, 1, M_, -D_, 0],
            [0, 0, 1, M_, D_, 0],
            [0, 0, 1, -N_, 0, 0],
        ]
    )
    np.testing.assert_allclose(Jq, ref, atol=1e-15)
    assert np.linalg.det(Jq) == pytest.approx(-4 * D_ * E_ * (M_ + N_), rel=1e-12)
    assert np.linalg.cond(Jq) == pytest.approx(6.12, abs=0.005)


def test_jacobian_against_finite_differences(plat):
    rng = np.random.default_rng(2)
    h = 1e-6
    worst = 0.0
    for q in _poses(rng, 100, 0.1, 0.2):
        R = matrix_from_angles(q[3:])
        t = q[:3]
        K = plat.jacobian(hd.Pose(t, R))
        fd = np.empty((6, 6))
        for k in range(6):
            d = np.zeros(6)
            d[k] = h
            pp = hd.Pose(t + d[3:], exp_so3(d[:3]) @ R)
            pm = hd.Pose(t - d[3:], exp_so3(-d[:3]) @ R)
            fd[:, k] = (plat.actuator_coordinates(pp) - plat.actuator_coordinates(pm)) / (2 * h)
        worst = max(worst, np.abs(fd - K).max())
    assert worst < 1e-8


def test_slider_rate_formula(plat):
    """l̇_i = u_i·V_B / (u_i·e_i) (docs/orthogonal.md) from the rod vectors, against K v."""
    pose = hd.Pose([0.02, -0.03, 0.01], matrix_from_angles([0.1, -0.05, 0.08]))
    v = np.array([0.3, -0.2, 0.1, 0.05, -0.04, 0.02])
    st = plat.inverse_kinematics(pose)
    VB = np.cross(v[:3], st.arms) + v[3:]
    u, e = st.unit_vectors, plat.legs.axes
    ref = np.einsum("ki,ki->k", u, VB) / np.einsum("ki,ki->k", u, e)
    np.testing.assert_allclose(plat.jacobian(pose) @ v, ref, atol=1e-15)


def _same_branch(plat, q, n=20):
    """No sign change of det K on the straight coordinate path from home to q."""
    s0 = np.sign(np.linalg.det(plat.jacobian(plat.home)))
    for k in range(1, n + 1):
        qk = q * k / n
        K = plat.jacobian(hd.Pose(qk[:3], matrix_from_angles(qk[3:])))
        if np.sign(np.linalg.det(K)) != s0:
            return False
    return True


@pytest.mark.parametrize(
    ("dpos", "dang", "continuation", "tilt"),
    [(0.05, 0.1, False, None), (0.10, 0.2, True, None), (0.15, 0.35, True, 45.0)],
)
def test_fk_round_trip(plat, dpos, dang, continuation, tilt):
    rng = np.random.default_rng(3)
    model = hd.OrthogonalModel(plat)
    worst, n = 0.0, 0
    for q in _poses(rng, 120, dpos, dang):
        pose = hd.Pose(q[:3], matrix_from_angles(q[3:]))
        if not plat.in_workspace(pose):
            continue
        if tilt is not None and np.rad2deg(model.rod_tilt(pose)).max() >= tilt:
            continue
        if not _same_branch(plat, q):
            continue
        # tol is the coordinate residual (m); the pose error is up to cond(J_q) × tol, so ask
        # for 1e-13 m to certify a pose error <= 1e-12
        back = plat.forward_kinematics(
            plat.actuator_coordinates(pose), continuation=continuation, tol=1e-13
        )
        worst = max(
            worst,
            np.abs(back.position - pose.position).max(),
            np.abs(back.rotation - pose.rotation).max(),
        )
        n += 1
    assert n >= 70  # the widest box keeps ~60 % (tilt < 45°, home branch)
    assert worst <= 1e-12


def test_tracking_mode_fk_from_nearby_guess(plat):
    q = np.array([0.08, -0.06, 0.05, 0.2, -0.15, 0.25])
    pose = hd.Pose(q[:3], matrix_from_angles(q[3:]))
    qg = q + 1e-3
    guess = hd.Pose(qg[:3], matrix_from_angles(qg[3:]))
    back, it, res = fk.newton_fk(
        plat.legs,
        plat.base_points,
        plat.platform_points,
        plat.actuator_coordinates(pose),
        guess,
    )
    assert it <= 4 and res < 1e-12
    assert np.abs(back.position - pose.position).max() < 1e-12


def test_unreachable_pose_is_reported(plat):
    far = hd.Pose.identity([0.0, 0.35, 0.0])  # |Y| > c: rods 1 and 4–6 cannot reach
    assert not plat.in_workspace(far)
    with pytest.raises(hd.WorkspaceError, match="leg 1"):
        plat.actuator_coordinates(far)
    v = plat.violations(far)
    assert [x.leg for x in v] == [1, 4, 5, 6]
    # the tricylinder slice X = 0, angles 0 is the disc Y² + Z² < c²
    assert plat.in_workspace(hd.Pose.identity([0.0, 0.2, 0.2]))
    assert not plat.in_workspace(hd.Pose.identity([0.0, 0.22, 0.21]))


def test_pss_single_and_batched_actuator_agree():
    rng = np.random.default_rng(4)
    e = rng.normal(size=(6, 3))
    legs = hd.PSSLegs(e, rng.uniform(0.2, 0.4, 6))
    b = rng.normal(size=(6, 3))
    joints = b + 0.1 * rng.normal(size=(6, 3)) + 0.3 * legs.axes
    one = legs.actuator(b, joints)
    two = legs.actuator(b, np.stack([joints, joints]))
    for x, y in zip(one, two, strict=True):
        np.testing.assert_array_equal(np.broadcast_to(x, y.shape[1:]), y[1])
    dl, grad, u, ok = one
    # slider hinge C = b + Δl e at rod distance c; slider on the home side (e·(B − C) > 0)
    C = b + dl[:, None] * legs.axes
    np.testing.assert_allclose(np.linalg.norm(joints - C, axis=1)[ok], legs.rod_lengths[ok])
    assert np.all(np.einsum("ki,ki->k", joints - C, legs.axes)[ok] > 0)


def test_pss_validation():
    with pytest.raises(hd.GeometryError, match="rod lengths"):
        hd.PSSLegs(np.eye(3).repeat(2, axis=0), -0.3)
    with pytest.raises(hd.GeometryError, match="zero"):
        hd.PSSLegs(np.zeros((6, 3)), 0.3)


def test_toml_pss_platform(tmp_path):
    from hexadyn.geometry.presets import preset_path

    text = preset_path("liu2012").read_text()
    p = tmp_path / "x.toml"
    p.write_text(text.replace("g = 9.81", "g = 9.80"))
    plat = hd.Platform.from_toml(p)
    assert plat.params["rigid_body"]["g"] == 9.80
    p.write_text(text.replace("mass = 4.0", "mass = 4.0\nbogus = 1"))
    with pytest.raises(hd.ConfigError, match="bogus"):
        hd.Platform.from_toml(p)


def test_cli_info_ik_fk_for_liu2012(capsys):
    from hexadyn.cli import main

    assert main(["info", "liu2012"]) == 0
    assert "PSS" in capsys.readouterr().out
    assert main(["ik", "liu2012", "--pose", "0.01", "0.02", "0.03", "0.05", "0.04", "0.03"]) == 0
    out = capsys.readouterr().out
    dl = [float(line.split()[1]) for line in out.splitlines()[1:7]]
    plat = hd.preset("liu2012")
    pose = hd.Pose.from_angles([0.01, 0.02, 0.03], [0.05, 0.04, 0.03])
    np.testing.assert_allclose(dl, plat.actuator_coordinates(pose), atol=1e-9)
    args = ["fk", "liu2012", "--continuation", "--lengths", *[f"{v:.15g}" for v in dl]]
    assert main(args) == 0
    assert "0.01" in capsys.readouterr().out
    assert main(["ik", "liu2012", "--pose", "0", "0.4", "0", "0", "0", "0"]) == 2
    assert "cannot reach" in capsys.readouterr().err
