"""Forward kinematics (hexadyn.kinematics.fk, kernel hexadyn.kinematics.fk_kernels):
IK → FK round trips (hypothesis), the kernel against the independent numpy Newton solver
(tests/reference/kinematics_numpy.py: same iterations, poses to round-off, same outcome on
the error paths), the polishing step, continuation on one assembly branch, and the input
checks of Platform.forward_kinematics."""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import hexadyn as hd
from hexadyn.errors import KinematicsError
from hexadyn.kinematics import fk
from hexadyn.pose import Pose
from reference import kinematics_numpy as ref

Y12 = hd.preset("yildiz2012")
G66 = hd.preset("generic66")
LIU = hd.preset("liu2012")
EPS = np.finfo(float).eps


def _ball(radius):
    c = st.floats(-radius, radius, allow_nan=False)
    return st.tuples(c, c, c).filter(lambda v: np.linalg.norm(v) <= radius)


angle = st.floats(-0.15, 0.15, allow_nan=False)
angles = st.tuples(angle, angle, angle)


def _round_trip(plat, dt, a):
    pose = hd.Pose.from_angles(plat.home.position + np.asarray(dt), a)
    assume(bool(plat.in_workspace(pose)))  # strokes respected
    L = plat.inverse_kinematics(pose, strict=True).lengths
    back = plat.forward_kinematics(L)
    np.testing.assert_allclose(back.position, pose.position, rtol=0, atol=1e-10)
    dR = Rotation.from_matrix(back.rotation @ pose.rotation.T).magnitude()
    assert dR <= 1e-10
    np.testing.assert_allclose(back.angles(), a, rtol=0, atol=1e-10)
    np.testing.assert_allclose(plat.inverse_kinematics(back).lengths, L, rtol=0, atol=1e-12)


@given(_ball(0.05), angles)
def test_ik_fk_round_trip_yildiz2012(dt, a):
    """The workspace of [Y12] §2.1: a 50 mm sphere about home, angles up to 0.15 rad, within
    the strokes."""
    _round_trip(Y12, dt, a)


@given(_ball(0.08), angles)
def test_ik_fk_round_trip_generic66(dt, a):
    _round_trip(G66, dt, a)


def _solve(plat, L, guess, **kw):
    """(pose, iterations, residual), or (error type, message)."""
    try:
        return fk.newton_fk(plat.legs, plat.base_points, plat.platform_points, L, guess, **kw)
    except hd.HexadynError as exc:
        return type(exc), str(exc)


def _reference(plat, L, guess, **kw):
    return ref.newton_fk(
        plat.legs, plat.base_points, plat.platform_points, np.asarray(L, dtype=float),
        guess.position, guess.rotation, **kw,
    )  # fmt: skip


def _pose_diff(a, b):
    ta, Ra = (a.position, a.rotation) if isinstance(a, Pose) else a
    tb, Rb = (b.position, b.rotation) if isinstance(b, Pose) else b
    return max(np.abs(ta - tb).max(), np.abs(Ra - Rb).max())


def _workspace_poses(plat, n, seed, dr, da=0.15):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        pose = hd.Pose.from_angles(
            plat.home.position + rng.uniform(-dr, dr, 3), rng.uniform(-da, da, 3)
        )
        if plat.in_workspace(pose):
            out.append(pose)
    return out


@pytest.mark.parametrize(
    ("plat", "dr", "da"),
    [(Y12, 0.04, 0.15), (G66, 0.1, 0.15), (LIU, 0.03, 0.08)],
    ids=["yildiz2012", "generic66", "liu2012"],
)
@pytest.mark.parametrize("polish", [True, False], ids=["polish", "no-polish"])
def test_kernel_equals_reference_on_workspace_poses(plat, dr, da, polish):
    """200 random poses inside the strokes, FK from home: the same iterations as the numpy
    reference, poses equal to ≤ 1e-12 (in fact ~1e-15), residuals below tol, and with polish
    the poses equal the IK input to ≤ 1e-14 (≈ cond(K)·ε; cond(K) < 20 here)."""
    for pose in _workspace_poses(plat, 200, 7, dr, da):
        L = plat.inverse_kinematics(pose).coordinates
        a = _solve(plat, L, plat.home, polish=polish)
        code, it, res, t, R = _reference(plat, L, plat.home, polish=polish)
        assert isinstance(a[0], Pose) and code == ref.FK_OK, (a, code)
        assert a[1] == it
        assert _pose_diff(a[0], (t, R)) <= 1e-12
        assert a[2] < 1e-12 and res < 1e-12
        assert _pose_diff(a[0], pose) <= (1e-14 if polish else 1e-10)
        R = a[0].rotation
        assert np.abs(R.T @ R - np.eye(3)).max() <= 4 * EPS


def test_batch_and_continuation_equal_reference():
    poses = _workspace_poses(Y12, 6, 3, 0.04)
    L = np.array([Y12.inverse_kinematics(p).lengths for p in poses])
    batch = Y12.forward_kinematics(L)
    for k, pose in enumerate(poses):
        guess = Y12.home if k == 0 else batch[k - 1]  # a batch: each from the previous one
        code, _, _, t, R = _reference(Y12, L[k], guess)
        assert code == ref.FK_OK and _pose_diff(batch[k], (t, R)) <= 1e-12
        pc = Y12.forward_kinematics(L[k], continuation=True)
        assert _pose_diff(pc, pose) <= 1e-14


def test_any_array_layout():
    """Fortran-ordered, strided, read-only or integer inputs reach the kernel as fresh
    C-ordered float64 copies (and give the reference's pose)."""
    pose = hd.Pose.from_angles([0.01, -0.02, 0.42], [0.05, -0.03, 0.1])
    L = Y12.inverse_kinematics(pose).lengths
    guess = hd.Pose.from_matrix([0, 0, 0.41], np.asfortranarray(np.eye(3)))
    L_strided = np.repeat(L, 2)[::2]
    L_strided.setflags(write=False)
    b = np.asfortranarray(Y12.base_points)
    a = fk.newton_fk(Y12.legs, b, Y12.platform_points, L_strided, guess)
    code, it, _, t, R = _reference(Y12, L, guess)
    assert a[1] == it and _pose_diff(a[0], (t, R)) <= 1e-12 and _pose_diff(a[0], pose) <= 1e-14
    bi = np.round(G66.base_points * 1000).astype(int)  # integer joints (mm as m: a big rig)
    pi = np.round(G66.platform_points * 1000).astype(int)
    big = hd.Pose.identity([0, 0, 600])
    Lb = np.linalg.norm(pi + big.position - bi, axis=1)
    a = fk.newton_fk(G66.legs, bi, pi, Lb, hd.Pose.identity([1, 2, 590]))
    assert _pose_diff(a[0], big) <= 1e-10


def _error_cases():
    far_pose = hd.Pose.from_angles([0.03, 0.02, 0.43], [0.1, 0.1, 0.1])
    L_far = Y12.inverse_kinematics(far_pose).lengths
    L66 = G66.inverse_kinematics(G66.home).lengths
    # leg 1 of zero length at the guess, exactly: b_1 = (0.5, 0, 0), p_1 = (0.25, 0, 0)
    zero = hd.Platform.from_points(
        np.r_[[[0.5, 0.0, 0.0]], G66.base_points[1:]],
        np.r_[[[0.25, 0.0, 0.0]], G66.platform_points[1:]],
    )
    return [
        pytest.param(
            Y12, np.array([0.2] * 5 + [1.5]), Y12.home, {}, hd.KinematicsError,
            r"residual 9\.752e-01 m after 13 iterations \(line search failed", ref.FK_LINE_SEARCH,
            id="line-search",
        ),
        pytest.param(
            Y12, L_far, Y12.home, {"max_iter": 1}, hd.KinematicsError,
            r"residual \d\.\d{3}e-03 m > 1\.0e-12 m after 1 iterations$", ref.FK_MAX_ITER,
            id="max-iter-1",
        ),
        pytest.param(
            Y12, L_far, Y12.home, {"max_iter": 0}, hd.KinematicsError,
            r"residual \d\.\d{3}e-02 m > 1\.0e-12 m after 0 iterations$", ref.FK_MAX_ITER,
            id="max-iter-0",
        ),
        pytest.param(
            G66,  # the flat posture t = 0: every s_i horizontal, the t_z column of K^L is 0
            L66, hd.Pose.identity([0.0, 0.0, 0.0]), {}, hd.SingularityError,
            r"^forward kinematics hit a singular leg Jacobian after 0 iterations "
            r"\(residual 9\.315e-01 m\)$", ref.FK_SINGULAR,
            id="singular",
        ),
        pytest.param(
            G66, L66, Pose._trusted(np.array([0.0, 0.0, np.nan]), np.eye(3)), {},
            hd.KinematicsError,
            r"^forward kinematics: the initial guess is not reachable by every leg$",
            ref.FK_UNREACHABLE_GUESS,
            id="nan-guess",
        ),
        pytest.param(
            zero, L66, hd.Pose.identity([0.25, 0.0, 0.0]), {}, hd.KinematicsError,
            r"^forward kinematics: the initial guess is not reachable by every leg$",
            ref.FK_UNREACHABLE_GUESS,
            id="zero-leg-guess",
        ),
    ]  # fmt: skip


@pytest.mark.parametrize(("plat", "L", "guess", "kw", "exc", "match", "code"), _error_cases())
def test_error_paths_type_message_and_reference_status(plat, L, guess, kw, exc, match, code):
    with pytest.raises(exc, match=match) as info:
        fk.newton_fk(plat.legs, plat.base_points, plat.platform_points, L, guess, **kw)
    assert type(info.value) is exc
    status, it, res, _, _ = _reference(plat, L, guess, **kw)
    assert status == code
    if code != ref.FK_UNREACHABLE_GUESS:
        assert f"{res:.3e}" in str(info.value) and f"after {it} iterations" in str(info.value)


@pytest.mark.pure_python
def test_polish_keeps_the_stop_rule_and_tightens_the_pose():
    """The polishing step: same iterations, residual no larger, pose at round-off; at
    tol = 1e-6 the stop leaves a pose error ~1e-7 that the polished step squares away."""
    for pose in _workspace_poses(Y12, 5, 5, 0.04):
        L = Y12.inverse_kinematics(pose).lengths
        p1, it1, r1 = _solve(Y12, L, Y12.home)
        p0, it0, r0 = _solve(Y12, L, Y12.home, polish=False)
        assert it1 == it0 and r1 <= r0 < 1e-12
        assert _pose_diff(p1, pose) <= 1e-14 and _pose_diff(p0, pose) <= 1e-10
        assert _pose_diff(Y12.forward_kinematics(L), p1) == 0.0
    pose = hd.Pose.from_angles([0.03, 0.02, 0.43], [0.1, 0.1, 0.1])
    L = Y12.inverse_kinematics(pose).lengths
    p0, it0, r0 = _solve(Y12, L, Y12.home, tol=1e-6, polish=False)
    p1, it1, r1 = _solve(Y12, L, Y12.home, tol=1e-6)
    assert it0 == it1 and r0 < 1e-6 and r1 < 1e-12
    assert _pose_diff(p1, pose) <= 1e-13 < _pose_diff(p0, pose)


def test_fk_residual_is_machine_precision():
    pose = hd.Pose.from_angles([0.02, 0.01, 0.43], [0.1, -0.05, 0.12])
    L = Y12.inverse_kinematics(pose).lengths
    p, it, res = fk.newton_fk(Y12.legs, Y12.base_points, Y12.platform_points, L, Y12.home)
    assert res < 1e-12 and 1 <= it < 15


def test_pss_fk_through_the_kernel():
    """PSS legs run the same kernel: liu2012 from a nearby guess in a few iterations."""
    q = np.array([0.08, -0.06, 0.05, 0.2, -0.15, 0.25])
    pose = hd.Pose.from_angles(q[:3], q[3:])
    guess = hd.Pose.from_angles(q[:3] + 1e-3, q[3:] + 1e-3)
    rho = LIU.actuator_coordinates(pose)
    back, it, res = fk.newton_fk(LIU.legs, LIU.base_points, LIU.platform_points, rho, guess)
    assert it <= 4 and res < 1e-12
    assert _pose_diff(back, pose) < 1e-12
    code, it_ref, _, t, R = _reference(LIU, rho, guess)
    assert code == ref.FK_OK and it_ref == it and _pose_diff(back, (t, R)) <= 1e-14


def test_fk_batch_and_continuation_keep_branch():
    rng = np.random.default_rng(11)
    poses = hd.Pose.from_angles(
        Y12.home.position + rng.uniform(-0.03, 0.03, (5, 3)), rng.uniform(-0.1, 0.1, (5, 3))
    )
    L = Y12.inverse_kinematics(poses).lengths
    back = Y12.forward_kinematics(L)
    assert back.is_batch and len(back) == 5
    np.testing.assert_allclose(back.position, poses.position, atol=1e-10)
    sign_home = np.sign(np.linalg.det(Y12.jacobian(Y12.home)))
    for k in range(5):
        pc = Y12.forward_kinematics(L[k], continuation=True)
        np.testing.assert_allclose(pc.position, poses[k].position, atol=1e-10)
        assert np.sign(np.linalg.det(Y12.jacobian(pc))) == sign_home


def test_continuation_stays_on_the_start_branch():
    """Same six lengths, two assembly modes (the platform mirrored through the base plane,
    det K^L of opposite sign): continuation from each side returns that side's pose."""
    plat = G66
    home = plat.home
    L = plat.inverse_kinematics(home).lengths
    mirror = hd.Pose.from_angles([0, 0, -0.6], [0, 0, 0])
    np.testing.assert_allclose(plat.inverse_kinematics(mirror).lengths, L, atol=1e-15)
    d_home = np.linalg.det(plat.jacobian(home))
    d_mirror = np.linalg.det(plat.jacobian(mirror))
    assert np.sign(d_home) != np.sign(d_mirror)
    near = hd.Pose.from_angles([0.01, 0.0, -0.58], [0.02, 0.0, 0.0])
    pc = plat.forward_kinematics(L, near, continuation=True, check_stroke=False)
    np.testing.assert_allclose(pc.position, mirror.position, atol=1e-10)
    assert np.sign(np.linalg.det(plat.jacobian(pc))) == np.sign(d_mirror)
    above = hd.Pose.from_angles([0.01, 0.0, 0.58], [0.02, 0.0, 0.0])
    pa = plat.forward_kinematics(L, above, continuation=True)
    np.testing.assert_allclose(pa.position, home.position, atol=1e-10)
    assert np.sign(np.linalg.det(plat.jacobian(pa))) == np.sign(d_home)


def test_continuation_steps_sign_checked(monkeypatch):
    """If every Newton step lands on the other branch, continuation raises, never returns it."""
    mirror = hd.Pose.from_angles([0, 0, -0.6], [0, 0, 0])
    monkeypatch.setattr(fk, "newton_fk", lambda *args, **kw: (mirror, 1, 0.0))
    with pytest.raises(hd.KinematicsError, match="det K changed sign"):
        G66.forward_kinematics(G66.inverse_kinematics(G66.home).lengths, continuation=True)


TABLE1_POINTS = [
    (0.05, 0, 0.40), (0, 0.05, 0.40), (-0.05, 0, 0.40), (0, -0.05, 0.40), (0, 0, 0.45),
    (0, 0, 0.35), (0.025, 0.025, 0.435), (-0.025, 0.025, 0.435), (-0.025, -0.025, 0.435),
    (0.025, -0.025, 0.435), (0.025, 0.025, 0.365), (-0.025, 0.025, 0.365),
    (-0.025, -0.025, 0.365), (0.025, -0.025, 0.365),
]  # fmt: skip


def test_table1_workspace_points_round_trip():
    """The 14 workspace points of [Y12] Table 1 lie inside the strokes at R = E and come back
    from FK to 1e-12 m, also through the batch path."""
    poses = hd.Pose.identity(np.array(TABLE1_POINTS, dtype=float))
    assert np.all(Y12.in_workspace(poses))
    L = Y12.inverse_kinematics(poses, strict=True).lengths
    assert L.min() >= 0.35 and L.max() <= 0.45
    back = Y12.forward_kinematics(L)
    np.testing.assert_allclose(back.position, poses.position, rtol=0, atol=1e-12)
    np.testing.assert_allclose(back.rotation, poses.rotation, rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    ("kw", "needle"),
    [
        ({"tol": -1.0}, "tol = -1.0 m must be > 0"),
        ({"tol": np.nan}, "tol = nan m must be > 0"),
        ({"max_iter": -1}, "max_iter = -1"),
        ({"max_iter": 2.5}, "max_iter = 2.5"),
    ],
)
def test_bad_solver_settings(kw, needle):
    """A KinematicsError (``tol=-1`` must not return the guess as the answer)."""
    with pytest.raises(KinematicsError, match=needle):
        Y12.forward_kinematics([0.4, 0.4, 0.4, 0.4, 0.4, 0.41], **kw)


def test_fk_input_errors():
    y = Y12
    with pytest.raises(KinematicsError, match="actuator coordinates must be numeric"):
        y.forward_kinematics(["a"] * 6)
    L = y.inverse_kinematics(y.home).lengths.copy()
    L[2] = 0.46
    with pytest.raises(
        hd.WorkspaceError, match=r"leg 3 coordinate 0.46 m is outside its stroke \[0.35, 0.45\] m"
    ):
        y.forward_kinematics(L)
    # unreachable lengths (strokes off): no convergence, residual and iterations named
    far = np.array([0.2, 0.2, 0.2, 0.2, 0.2, 1.5])
    with pytest.raises(hd.KinematicsError, match=r"did not converge: residual .* m .*\d+ iter"):
        y.forward_kinematics(far, check_stroke=False)
    L2 = y.inverse_kinematics(hd.Pose.from_angles([0.03, 0.02, 0.43], [0.1, 0.1, 0.1])).lengths
    with pytest.raises(
        hd.KinematicsError, match=r"residual \d\.\d+e[-+]\d+ m > 1\.0e-12 m after 1 iterations"
    ):
        y.forward_kinematics(L2, max_iter=1)
    # neither guess nor home
    bare = hd.Platform.from_points(y.base_points, y.platform_points)
    with pytest.raises(hd.KinematicsError, match="needs a guess: this platform has no home"):
        bare.forward_kinematics(L2)
    p = bare.forward_kinematics(L2, guess=y.home)
    np.testing.assert_allclose(p.position, [0.03, 0.02, 0.43], atol=1e-10)
    with pytest.raises(hd.KinematicsError, match=r"6 coordinates|shape"):
        y.forward_kinematics([0.4] * 5)
    with pytest.raises(hd.KinematicsError, match="finite"):
        y.forward_kinematics([0.4] * 5 + [np.nan])
    with pytest.raises(hd.KinematicsError, match="guess must be a single pose"):
        y.forward_kinematics(L2, guess=hd.Pose.identity([[0, 0, 0.4]] * 2))


def _yawed(deg):
    """yildiz2012 at home height yawed by ``deg`` about the COM (90°: exactly singular)."""
    pose = hd.Pose.from_angles(Y12.home.position, [0.0, 0.0, np.deg2rad(deg)])
    return pose, Y12.inverse_kinematics(pose).lengths


def test_fk_at_an_exactly_singular_pose_raises_or_flags():
    """At the yaw of 90° about the COM (cond K^L ≈ 1e16) Newton from home stops ≈ 1e-6 rad
    away with cond ≈ 1.6e7 at the solution: a SingularityError naming cond and the bound by
    default, the pose with the flag on request, accepted under a raised bound."""
    pose, L = _yawed(90.0)
    assert Y12.singularity(pose)[0] > 1e15
    with pytest.raises(hd.SingularityError, match=r"cond\(K\^L\) = 1\.\d+e\+07 > 1\.0e\+06"):
        Y12.forward_kinematics(L, check_stroke=False)
    with pytest.raises(hd.SingularityError, match=r"> 1\.0e\+06"):
        Y12.forward_kinematics(L, check_stroke=False, continuation=True)
    back, info = Y12.forward_kinematics(L, check_stroke=False, return_info=True)
    assert info.near_singular and info.bound == 1e6 and info.condition > 1e7
    assert info.residual < 1e-12
    err = np.abs(back.rotation - pose.rotation).max()
    assert 1e-8 < err < 1e-5  # the inaccuracy the flag warns of, far above cond·1e-16
    back2, info2 = Y12.forward_kinematics(
        L, check_stroke=False, max_condition=1e8, return_info=True
    )
    assert not info2.near_singular and info2.condition == info.condition
    Y12.forward_kinematics(L, check_stroke=False, max_condition=1e8)  # no raise
    with pytest.raises(KinematicsError, match="max_condition = 0.5 must be >= 1"):
        Y12.forward_kinematics(L, max_condition=0.5)


@pytest.mark.parametrize("deg, cond", [(80.0, 1.0e2), (89.0, 1.0e3), (89.9, 1.0e4)])
def test_fk_error_follows_the_condition_number(deg, cond):
    """Below the bound the pose error is at most about cond(K^L)·1e-16 (m, rad)."""
    pose, L = _yawed(deg)
    back, info = Y12.forward_kinematics(L, check_stroke=False, return_info=True)
    assert not info.near_singular
    assert info.condition == pytest.approx(cond, rel=0.05)
    assert info.condition == pytest.approx(Y12.singularity(pose)[0], rel=1e-6)
    err = max(
        np.abs(back.rotation - pose.rotation).max(), np.abs(back.position - pose.position).max()
    )
    assert err <= info.condition * 1e-16


def test_fk_info_of_a_regular_pose_and_a_batch():
    L = Y12.inverse_kinematics(Y12.home).lengths
    pose, info = Y12.forward_kinematics(L, return_info=True)
    assert isinstance(info, fk.FKInfo)
    assert info.condition == pytest.approx(float(Y12.singularity(Y12.home)[0]), rel=1e-9)
    assert info.condition < 100 and not info.near_singular and info.iterations >= 0
    assert isinstance(pose, Pose) and not pose.is_batch
    rows = np.stack([L, _yawed(89.0)[1], _yawed(90.0)[1]])
    poses, infos = Y12.forward_kinematics(rows, check_stroke=False, return_info=True)
    assert len(poses) == 3 and infos.condition.shape == (3,)
    np.testing.assert_array_equal(infos.near_singular, [False, False, True])
    with pytest.raises(hd.SingularityError):
        Y12.forward_kinematics(rows, check_stroke=False)
    assert isinstance(Y12.forward_kinematics(rows[:2], check_stroke=False), Pose)
