"""Outside kinematics test vectors (tests/data/external-kinematics-vectors.json; sources,
commits, licences and conventions in tests/data/external-kinematics-vectors.md).

Four sources (conroy-cheers/hexapod_kinematics, LinuxCNC genhexkins, Flamisell's notebook,
martyushev/fkSGP with Dietmaier's 40-posture 6-6 platform), normalised to L_i = |t + R p_i − b_i|
with angles (roll, pitch, yaw), R = Rz(yaw) Ry(pitch) Rx(roll): hexadyn's ``"zyx"``.
"""

import json
import re
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import hexadyn as hd
from hexadyn import rotations as rot
from hexadyn.kinematics import fk
from reference import kinematics_numpy as ref

DATA = Path(__file__).resolve().parents[1] / "data" / "external-kinematics-vectors.json"
SOURCES = {s["id"]: s for s in json.loads(DATA.read_text(encoding="utf-8"))["sources"]}
EPS = np.finfo(float).eps


def _platform(src):
    return hd.Platform.from_points(src["base_points"], src["platform_points"], name=src["id"])


def _angles(case):
    a = np.asarray(case["angles"], dtype=float)
    return np.deg2rad(a) if case.get("angles_unit") == "deg" else a


def _pose(case):
    if "rotation_matrix" in case:
        return hd.Pose.from_matrix(case["position"], case["rotation_matrix"])
    return hd.Pose.from_angles(case["position"], _angles(case), "zyx")


def _tolerance(case):
    if case.get("status") == "approximate":
        return max(5e-4, case.get("source_tolerance", 0.0))
    return case.get("source_tolerance", 1e-6)


def _ik_cases():
    return [
        pytest.param(sid, k, id=f"{sid}-{k}")
        for sid, s in SOURCES.items()
        for k in range(len(s["ik_cases"]))
    ]


@pytest.mark.parametrize("sid, k", _ik_cases())
def test_ik_cases(sid, k):
    src = SOURCES[sid]
    case = src["ik_cases"][k]
    plat = _platform(src)
    st = plat.inverse_kinematics(_pose(case))
    tol = _tolerance(case)
    np.testing.assert_allclose(st.lengths, case["lengths"], rtol=0, atol=tol)
    if "leg_vectors" in case:
        np.testing.assert_allclose(st.leg_vectors, case["leg_vectors"], rtol=0, atol=1e-6)
    if "computed_lengths_from_geometry" in case:  # LinuxCNC: the un-rounded true legs
        np.testing.assert_allclose(
            st.lengths, case["computed_lengths_from_geometry"], rtol=0, atol=1e-5
        )
    if "rotation_matrix" in case and "angles" in case:  # derived zyx angles, same matrix
        R = rot.matrix_from_angles(_angles(case), "zyx")
        np.testing.assert_allclose(R, case["rotation_matrix"], atol=1e-12)


def test_rotation_checks_quaternions_wxyz():
    checks = SOURCES["conroy-cheers-hexapod_kinematics"]["rotation_checks"]
    assert len(checks) == 8
    for c in checks:
        pose = hd.Pose.from_angles([0, 0, 0], c["angles"], "zyx")
        q = pose.quaternion(scalar_first=True)
        q = q * np.sign(q[0])
        np.testing.assert_allclose(q, c["quaternion_wxyz"], rtol=0, atol=c["source_tolerance"])
        np.testing.assert_allclose(rot.quat_wxyz_from_matrix(pose.rotation), q, rtol=0, atol=1e-15)
        # and the default convention is a different matrix once two angles are combined
        if np.count_nonzero(c["angles"]) >= 2:
            other = rot.matrix_from_angles(c["angles"], "xyz")
            assert np.abs(other - pose.rotation).max() > 1e-3


def test_flamisell_fk():
    src = SOURCES["flamisell-stewartplatformclass-py"]
    plat = _platform(src)
    case = src["fk_cases"][0]
    sol = case["solutions"][0]
    seed = hd.Pose.from_angles(case["seed"]["position"], _angles(case["seed"]), "zyx")
    pose = plat.forward_kinematics(case["lengths"], guess=seed)
    # lengths are printed to 8 decimals: the pose matches the ground truth to ~1e-7
    np.testing.assert_allclose(pose.position, sol["position"], rtol=0, atol=1e-6)
    np.testing.assert_allclose(pose.angles("zyx"), _angles(sol), rtol=0, atol=1e-6)
    np.testing.assert_allclose(plat.inverse_kinematics(pose).lengths, case["lengths"], atol=1e-12)
    # the source's own estimate is flagged approximate (~5e-4 off); ours is much closer
    est = case["source_fk_estimate"]
    assert np.abs(np.asarray(est["position"]) - sol["position"]).max() < 1e-3
    assert np.abs(pose.position - sol["position"]).max() < 1e-2 * 5.4e-4


def _dietmaier():
    src = SOURCES["martyushev-fkSGP-dietmaier"]
    return _platform(src), src["fk_cases"][0]


def _perturbed(sol, size, rng):
    R = Rotation.from_rotvec(rng.normal(size=3) * size).as_matrix() @ np.asarray(
        sol["rotation_matrix"]
    )
    return hd.Pose.from_matrix(np.asarray(sol["position"]) + rng.normal(size=3) * size, R)


def _same(pose, sol, tol):
    np.testing.assert_allclose(pose.position, sol["position"], rtol=0, atol=tol)
    np.testing.assert_allclose(pose.rotation, sol["rotation_matrix"], rtol=0, atol=tol)


def test_dietmaier_all_40_solutions():
    plat, case = _dietmaier()
    sols = case["solutions"]
    assert len(sols) == 40
    L = np.asarray(case["lengths"])
    rng = np.random.default_rng(40)
    for sol in sols:
        exact = hd.Pose.from_matrix(sol["position"], sol["rotation_matrix"])
        np.testing.assert_allclose(plat.inverse_kinematics(exact).lengths, L, atol=1e-12)
        np.testing.assert_allclose(
            rot.matrix_from_angles(sol["angles"], "zyx"), sol["rotation_matrix"], atol=1e-12
        )
        pose = plat.forward_kinematics(L, guess=_perturbed(sol, 1e-3, rng))
        _same(pose, sol, 1e-9)
        np.testing.assert_allclose(plat.inverse_kinematics(pose).lengths, L, rtol=0, atol=1e-12)


def test_dietmaier_from_moderately_far_guess():
    """From a guess about 0.01 away per coordinate (position units and rad; the closest two
    postures are 0.25 apart, some have cond(K^L) up to 7e4), Newton returns one of the 40
    known postures to 1e-9, mostly the one it started near, or raises a KinematicsError that
    names residual and iterations: never a wrong pose."""
    plat, case = _dietmaier()
    sols = case["solutions"]
    rng = np.random.default_rng(41)
    same = 0
    for k, sol in enumerate(sols):
        try:
            pose = plat.forward_kinematics(case["lengths"], guess=_perturbed(sol, 0.01, rng))
        except hd.KinematicsError as exc:
            assert "residual" in str(exc) and "iterations" in str(exc)
            continue
        d = [
            max(
                np.abs(pose.position - np.asarray(s["position"])).max(),
                np.abs(pose.rotation - np.asarray(s["rotation_matrix"])).max(),
            )
            for s in sols
        ]
        assert min(d) <= 1e-9, f"posture {k}: FK returned a pose that is none of the 40"
        same += int(np.argmin(d) == k)
    assert same >= 36, f"only {same} of 40 came back to the posture they started near"


def test_dietmaier_ground_truth_is_index_14():
    plat, case = _dietmaier()
    gt = case["source_given"]
    sol = case["solutions"][14]
    np.testing.assert_allclose(sol["position"], gt["position"], atol=1e-9)
    np.testing.assert_allclose(sol["rotation_matrix"], gt["rotation_matrix"], atol=1e-9)


def _solve(plat, L, guess):
    """(pose, iterations, residual), or (error type, message)."""
    try:
        return fk.newton_fk(plat.legs, plat.base_points, plat.platform_points, L, guess)
    except hd.HexadynError as exc:
        return type(exc), str(exc)


def _pose_diff(a, t, R):
    return max(np.abs(a.position - t).max(), np.abs(a.rotation - R).max())


def test_dietmaier_kernel_equals_reference_on_all_40_solutions():
    """All 40 postures from guesses 1e-3 away, the FK kernel against the numpy reference:
    same iterations, residuals of a few ε; the poses agree to the round-off floor
    cond(K^L)·ε, which is ≤ 1e-12 except on the ill-conditioned postures (cond(K^L) up to
    7.3e4: there the two differ by up to ~5e-12 and each differs from the published solution
    as much)."""
    plat, case = _dietmaier()
    L = np.asarray(case["lengths"])
    rng = np.random.default_rng(40)
    within = 0
    for sol in case["solutions"]:
        guess = _perturbed(sol, 1e-3, rng)
        a = _solve(plat, L, guess)
        code, it, res, t, R = ref.newton_fk(
            plat.legs, plat.base_points, plat.platform_points, L, guess.position, guess.rotation
        )
        assert isinstance(a[0], hd.Pose) and code == ref.FK_OK, (a, code)
        assert a[1] == it
        assert a[2] <= 8 * EPS and res <= 8 * EPS  # residual at round-off (lengths ~1)
        cond = np.linalg.cond(plat.jacobian(a[0]))
        d = _pose_diff(a[0], t, R)
        assert d <= 1e-12 + 2 * EPS * cond, (d, cond)
        within += d <= 1e-12
        _same(a[0], sol, 1e-9)
    assert within >= 34


def test_dietmaier_far_guesses_same_outcome_as_reference():
    """From guesses 0.03 and 0.05 away Newton sometimes fails: the kernel and the numpy
    reference fail alike (same status, iterations named) or return the same posture."""
    plat, case = _dietmaier()
    L = np.asarray(case["lengths"])
    failures = 0
    for size in (0.03, 0.05):
        rng = np.random.default_rng(40)
        for sol in case["solutions"]:
            guess = _perturbed(sol, size, rng)
            a = _solve(plat, L, guess)
            code, it, res, t, R = ref.newton_fk(
                plat.legs, plat.base_points, plat.platform_points, L, guess.position,
                guess.rotation,
            )  # fmt: skip
            if not isinstance(a[0], hd.Pose) or code != ref.FK_OK:
                assert code != ref.FK_OK and not isinstance(a[0], hd.Pose), (a, code)
                assert "residual" in a[1] and f"after {it} iterations" in a[1]
                assert re.search(r"\d\.\d{3}e[-+]\d+ m", a[1])
                failures += 1
                continue
            assert a[1] == it
            assert _pose_diff(a[0], t, R) <= 1e-9
    assert failures >= 1  # the error path is exercised
