"""Compiled single-pose forward kinematics (hexadyn.kinematics.fk_kernels) against its numpy twin
(hexadyn.kinematics.ik.newton_fk, backend="numpy"): same poses, iterations, errors and messages;
the backend switch; the polishing step; no numba at import time (issue "Foundation":
one FK solve ≤ 50 µs)."""

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import hexadyn as hd
from hexadyn.dynamics.compiled import BackendError, numba_available
from hexadyn.kinematics import ik as kin
from hexadyn.pose import Pose

needs_numba = pytest.mark.skipif(not numba_available(), reason="numba is not installed")

Y12 = hd.preset("yildiz2012")
G66 = hd.preset("generic66")
EPS = np.finfo(float).eps

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "external-kinematics-vectors.json"


def _solve(plat, L, guess, backend, **kw):
    """(pose, iterations, residual), or (error type, message)."""
    try:
        return kin.newton_fk(
            plat.legs, plat.base_points, plat.platform_points, L, guess, backend=backend, **kw
        )
    except hd.HexadynError as exc:
        return type(exc), str(exc)


def _pose_diff(a, b):
    return max(np.abs(a.position - b.position).max(), np.abs(a.rotation - b.rotation).max())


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


@needs_numba
@pytest.mark.parametrize(("plat", "dr"), [(Y12, 0.04), (G66, 0.1)], ids=["yildiz2012", "generic66"])
@pytest.mark.parametrize("polish", [True, False], ids=["polish", "no-polish"])
def test_compiled_equals_numpy_on_workspace_poses(plat, dr, polish):
    """250 random poses inside the strokes, FK from home: the same iterations, poses equal to
    ≤ 1e-12 (in fact ~1e-15), residuals below tol, and with polish the poses equal the IK
    input to ≤ 1e-14 (≈ cond(K^L)·ε; both presets have cond(K^L) < 20 here)."""
    for pose in _workspace_poses(plat, 250, 7, dr):
        L = plat.inverse_kinematics(pose).lengths
        a = _solve(plat, L, plat.home, "numba", polish=polish)
        b = _solve(plat, L, plat.home, "numpy", polish=polish)
        assert isinstance(a[0], Pose) and isinstance(b[0], Pose), (a, b)
        assert a[1] == b[1]
        assert _pose_diff(a[0], b[0]) <= 1e-12
        assert a[2] < 1e-12 and b[2] < 1e-12
        if polish:
            assert _pose_diff(a[0], pose) <= 1e-14
            assert _pose_diff(b[0], pose) <= 1e-14
        else:
            assert _pose_diff(a[0], pose) <= 1e-10
        R = a[0].rotation
        assert np.abs(R.T @ R - np.eye(3)).max() <= 4 * EPS


@needs_numba
def test_compiled_batch_and_continuation_equal_numpy():
    poses = _workspace_poses(Y12, 6, 3, 0.04)
    L = np.array([Y12.inverse_kinematics(p).lengths for p in poses])
    a = Y12.forward_kinematics(L, backend="numba")
    b = Y12.forward_kinematics(L, backend="numpy")
    assert np.abs(a.position - b.position).max() <= 1e-12
    assert np.abs(a.rotation - b.rotation).max() <= 1e-12
    for k in range(len(poses)):
        pa = Y12.forward_kinematics(L[k], continuation=True, backend="numba")
        pb = Y12.forward_kinematics(L[k], continuation=True, backend="numpy")
        assert _pose_diff(pa, pb) <= 1e-12 and _pose_diff(pa, poses[k]) <= 1e-14


@needs_numba
def test_compiled_accepts_any_array_layout():
    """Fortran-ordered, strided, read-only or integer inputs reach the kernel's single
    signature as fresh C-ordered float64 copies (and give the numpy twin's pose)."""
    pose = hd.Pose.from_angles([0.01, -0.02, 0.42], [0.05, -0.03, 0.1])
    L = Y12.inverse_kinematics(pose).lengths
    guess = hd.Pose.from_matrix([0, 0, 0.41], np.asfortranarray(np.eye(3)))
    L_strided = np.repeat(L, 2)[::2]
    L_strided.setflags(write=False)
    b = np.asfortranarray(Y12.base_points)
    a = kin.newton_fk(Y12.legs, b, Y12.platform_points, L_strided, guess, backend="numba")
    n = kin.newton_fk(Y12.legs, b, Y12.platform_points, L_strided, guess, backend="numpy")
    assert a[1] == n[1] and _pose_diff(a[0], n[0]) <= 1e-12 and _pose_diff(a[0], pose) <= 1e-14
    bi = np.round(G66.base_points * 1000).astype(int)  # integer joints (mm as m: a big rig)
    pi = np.round(G66.platform_points * 1000).astype(int)
    big = hd.Pose.identity([0, 0, 600])
    Lb = np.linalg.norm(pi + big.position - bi, axis=1)
    a = kin.newton_fk(G66.legs, bi, pi, Lb, hd.Pose.identity([1, 2, 590]), backend="numba")
    assert _pose_diff(a[0], big) <= 1e-10


def _dietmaier():
    if not DATA.is_file():
        pytest.skip(f"external vectors not found at {DATA} (../shared/data beside the repo)")
    src = {s["id"]: s for s in json.loads(DATA.read_text(encoding="utf-8"))["sources"]}
    src = src["martyushev-fkSGP-dietmaier"]
    plat = hd.Platform.from_points(src["base_points"], src["platform_points"], name=src["id"])
    return plat, src["fk_cases"][0]


def _perturbed(sol, size, rng):
    R = Rotation.from_rotvec(rng.normal(size=3) * size).as_matrix() @ np.asarray(
        sol["rotation_matrix"]
    )
    return hd.Pose.from_matrix(np.asarray(sol["position"]) + rng.normal(size=3) * size, R)


@needs_numba
def test_compiled_equals_numpy_on_the_40_dietmaier_solutions():
    """Dietmaier's 6-6 platform, all 40 postures from guesses 1e-3 away. Both paths reach a
    residual of a few ε; the poses then agree to the round-off floor cond(K^L)·ε, which is
    ≤ 1e-12 except on the ill-conditioned postures (cond(K^L) up to 7.3e4: there the two
    differ by up to ~5e-12 and each differs from the published solution as much)."""
    plat, case = _dietmaier()
    L = np.asarray(case["lengths"])
    rng = np.random.default_rng(40)
    within = 0
    for sol in case["solutions"]:
        guess = _perturbed(sol, 1e-3, rng)
        a = _solve(plat, L, guess, "numba")
        b = _solve(plat, L, guess, "numpy")
        assert isinstance(a[0], Pose) and isinstance(b[0], Pose), (a, b)
        assert a[1] == b[1]
        assert a[2] <= 8 * EPS and b[2] <= 8 * EPS  # residual at round-off (lengths ~1)
        cond = np.linalg.cond(plat.jacobian(a[0]))
        d = _pose_diff(a[0], b[0])
        assert d <= 1e-12 + 2 * EPS * cond, (d, cond)
        within += d <= 1e-12
        exact = hd.Pose.from_matrix(sol["position"], sol["rotation_matrix"])
        assert _pose_diff(a[0], exact) <= 1e-9
    assert within >= 34


@needs_numba
def test_dietmaier_far_guesses_same_outcome():
    """From guesses 0.03 and 0.05 away Newton sometimes fails: both paths fail alike (same
    type and message) or return the same posture."""
    plat, case = _dietmaier()
    L = np.asarray(case["lengths"])
    failures = 0
    for size in (0.03, 0.05):
        rng = np.random.default_rng(40)
        for sol in case["solutions"]:
            guess = _perturbed(sol, size, rng)
            a = _solve(plat, L, guess, "numba")
            b = _solve(plat, L, guess, "numpy")
            if not isinstance(a[0], Pose) or not isinstance(b[0], Pose):
                assert a[0] is b[0], (a, b)
                number = r"\d\.\d+e[-+]\d+"
                assert re.sub(number, "#", a[1]) == re.sub(number, "#", b[1])
                assert "residual" in a[1] and "iterations" in a[1]
                failures += 1
                continue
            assert a[1] == b[1]
            assert _pose_diff(a[0], b[0]) <= 1e-9
    assert failures >= 1  # the error path is exercised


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
            Y12,
            np.array([0.2] * 5 + [1.5]),
            Y12.home,
            {},
            hd.KinematicsError,
            r"residual 9\.752e-01 m after 13 iterations \(line search failed",
            id="line-search",
        ),
        pytest.param(
            Y12,
            L_far,
            Y12.home,
            {"max_iter": 1},
            hd.KinematicsError,
            r"residual \d\.\d{3}e-03 m > 1\.0e-12 m after 1 iterations$",
            id="max-iter-1",
        ),
        pytest.param(
            Y12,
            L_far,
            Y12.home,
            {"max_iter": 0},
            hd.KinematicsError,
            r"residual \d\.\d{3}e-02 m > 1\.0e-12 m after 0 iterations$",
            id="max-iter-0",
        ),
        pytest.param(
            G66,  # the flat posture t = 0: every s_i horizontal, the t_z column of K^L is 0
            L66,
            hd.Pose.identity([0.0, 0.0, 0.0]),
            {},
            hd.SingularityError,
            r"^forward kinematics hit a singular leg Jacobian after 0 iterations "
            r"\(residual 9\.315e-01 m\)$",
            id="singular",
        ),
        pytest.param(
            G66,
            L66,
            Pose._trusted(np.array([0.0, 0.0, np.nan]), np.eye(3)),
            {},
            hd.KinematicsError,
            r"^forward kinematics: the initial guess is not reachable by every leg$",
            id="nan-guess",
        ),
        pytest.param(
            zero,
            L66,
            hd.Pose.identity([0.25, 0.0, 0.0]),
            {},
            hd.KinematicsError,
            r"^forward kinematics: the initial guess is not reachable by every leg$",
            id="zero-leg-guess",
        ),
    ]


@needs_numba
@pytest.mark.parametrize(("plat", "L", "guess", "kw", "exc", "match"), _error_cases())
def test_error_paths_same_type_and_message(plat, L, guess, kw, exc, match):
    msgs = []
    for backend in ("numba", "numpy"):
        with pytest.raises(exc, match=match) as info:
            kin.newton_fk(
                plat.legs, plat.base_points, plat.platform_points, L, guess, backend=backend, **kw
            )
        assert type(info.value) is exc
        msgs.append(str(info.value))
    assert msgs[0] == msgs[1]


@pytest.mark.parametrize(("plat", "L", "guess", "kw", "exc", "match"), _error_cases())
def test_error_paths_numpy(plat, L, guess, kw, exc, match):
    """The numpy path alone (runs without numba too)."""
    with pytest.raises(exc, match=match):
        kin.newton_fk(
            plat.legs, plat.base_points, plat.platform_points, L, guess, backend="numpy", **kw
        )


def test_numpy_path_round_trip_and_polish():
    """The numpy twin on its own: round trip to ≤ 1e-14 with the polishing step, and the
    stopping rule (|ΔL|₂ < tol) unchanged by it: same iterations, residual no larger."""
    for pose in _workspace_poses(Y12, 20, 5, 0.04):
        L = Y12.inverse_kinematics(pose).lengths
        p1, it1, r1 = _solve(Y12, L, Y12.home, "numpy")
        p0, it0, r0 = _solve(Y12, L, Y12.home, "numpy", polish=False)
        assert it1 == it0 and r1 <= r0 < 1e-12
        assert _pose_diff(p1, pose) <= 1e-14 and _pose_diff(p0, pose) <= 1e-10
        p = Y12.forward_kinematics(L, backend="numpy")
        assert _pose_diff(p, p1) == 0.0


@needs_numba
def test_polish_tightens_the_pose_with_loose_tol():
    """At tol = 1e-6 the stop leaves a pose error ~1e-7 (quadratic convergence: the polished
    step's error is the square of that); the polishing step brings it to ~1e-14 in both."""
    pose = hd.Pose.from_angles([0.03, 0.02, 0.43], [0.1, 0.1, 0.1])
    L = Y12.inverse_kinematics(pose).lengths
    for backend in ("numba", "numpy"):
        p0, it0, r0 = _solve(Y12, L, Y12.home, backend, tol=1e-6, polish=False)
        p1, it1, r1 = _solve(Y12, L, Y12.home, backend, tol=1e-6)
        assert it0 == it1 and r0 < 1e-6 and r1 < 1e-12
        assert _pose_diff(p1, pose) <= 1e-13 < _pose_diff(p0, pose)


def test_backend_switch_errors(monkeypatch):
    L = Y12.inverse_kinematics(Y12.home).lengths
    with pytest.raises(BackendError, match="backend must be 'auto', 'numba' or 'numpy', got 'gpu'"):
        Y12.forward_kinematics(L, backend="gpu")
    liu = hd.preset("liu2012")  # PSS legs: the numpy path under "auto", refused under "numba"
    rho = liu.inverse_kinematics(liu.home).coordinates
    p = liu.forward_kinematics(rho)
    assert _pose_diff(p, liu.home) <= 1e-12
    if numba_available():
        with pytest.raises(BackendError, match="no compiled forward kinematics for PSSLegs"):
            liu.forward_kinematics(rho, backend="numba")
    # without numba (simulated): "auto" falls back to numpy, "numba" names the install
    monkeypatch.setattr(kin, "_FK_KERNEL", False)
    assert _pose_diff(Y12.forward_kinematics(L), Y12.home) <= 1e-15
    with pytest.raises(BackendError, match=r"needs numba: pip install 'hexadyn\[fast\]'"):
        Y12.forward_kinematics(L, backend="numba")


@needs_numba
def test_auto_uses_the_kernel_for_ups_legs(monkeypatch):
    calls = []
    kin._compiled_fk(Y12.legs, "auto")  # load
    real = kin._FK_KERNEL

    def spy(*args):
        calls.append(1)
        return real(*args)

    monkeypatch.setattr(kin, "_FK_KERNEL", spy)
    L = Y12.inverse_kinematics(Y12.home).lengths
    Y12.forward_kinematics(L)
    Y12.forward_kinematics(L, backend="numpy")
    assert len(calls) == 1


def test_import_does_not_load_numba():
    """numba (and the kernel) load on the first compiled FK call, not at import; the numpy
    backend never loads them."""
    code = (
        "import sys, hexadyn as hd\n"
        "p = hd.preset('yildiz2012')\n"
        "p.forward_kinematics(p.inverse_kinematics(p.home).lengths, backend='numpy')\n"
        "assert 'numba' not in sys.modules and 'hexadyn.kinematics.fk_kernels' not in sys.modules\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)
