"""The drawn geometry (hexadyn.plotting.scene) against the mechanism's own definition:
platform joints t + R p_i from the rotation matrix, UPS cylinder + piston spanning the leg,
PSS sliders on their drive axes and rods of the rod length."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.errors import WorkspaceError
from hexadyn.plotting.scene import CYLINDER_FRACTION_OF_MIN, platform_scene


def _rot(a, b, c):
    """Rx(a) Ry(b) Rz(c), written out here (independent of hexadyn.rotations)."""
    ca, sa, cb, sb, cc, sc = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(c), np.sin(c)
    Rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    Ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    Rz = np.array([[cc, -sc, 0], [sc, cc, 0], [0, 0, 1]])
    return Rx @ Ry @ Rz


def test_ups_legs_span_base_to_platform_joint():
    plat = hd.preset("yildiz2012")
    ang = [0.05, -0.03, 0.1]
    pos = np.array([0.01, -0.02, 0.42])
    sc = platform_scene(plat, hd.Pose.from_angles(pos, ang))
    P = pos + plat.platform_points @ _rot(*ang).T
    np.testing.assert_allclose(sc.platform_joints[0], P, atol=1e-12)
    np.testing.assert_allclose(sc.base_joints[0], plat.base_points, atol=1e-15)
    cyl, pis = sc.cylinder[0], sc.piston[0]
    np.testing.assert_allclose(cyl[:, 0], plat.base_points, atol=1e-15)
    np.testing.assert_allclose(cyl[:, 1], pis[:, 0], atol=1e-15)  # piston leaves the cylinder
    np.testing.assert_allclose(pis[:, 1], P, atol=1e-12)
    L = np.linalg.norm(P - plat.base_points, axis=1)
    lc = np.linalg.norm(cyl[:, 1] - cyl[:, 0], axis=1)
    np.testing.assert_allclose(lc, CYLINDER_FRACTION_OF_MIN * 0.35, rtol=1e-12)
    lp = np.linalg.norm(pis[:, 1] - pis[:, 0], axis=1)
    np.testing.assert_allclose(lc + lp, L, rtol=1e-12)  # collinear pieces, whole leg
    np.testing.assert_allclose(sc.coordinates[0], L, rtol=1e-12)
    # frame: the columns of R, scaled
    np.testing.assert_allclose(sc.frame_axes[0] / sc.frame_length, _rot(*ang), atol=1e-12)


def test_two_body_preset_draws_its_cylinder_length():
    sc = platform_scene(hd.preset("yildiz2012_twobody"), hd.preset("yildiz2012").home)
    lc = np.linalg.norm(sc.cylinder[0, :, 1] - sc.cylinder[0, :, 0], axis=1)
    np.testing.assert_allclose(lc, 0.30, rtol=1e-12)


def test_pss_sliders_on_their_axes_rods_of_rod_length():
    plat = hd.preset("liu2012")
    ang, pos = [0.02, -0.01, 0.03], np.array([0.01, 0.02, -0.005])
    sc = platform_scene(plat, hd.Pose.from_angles(pos, ang))
    P = pos + plat.platform_points @ _rot(*ang).T
    np.testing.assert_allclose(sc.platform_joints[0], P, atol=1e-12)
    C = sc.base_joints[0]
    e, c0 = plat.legs.axes, plat.base_points
    dl = np.einsum("ij,ij->i", C - c0, e)
    np.testing.assert_allclose(C, c0 + dl[:, None] * e, atol=1e-12)  # on the drive axis
    np.testing.assert_allclose(np.linalg.norm(P - C, axis=1), 0.30, rtol=1e-12)  # rod c
    np.testing.assert_allclose(sc.coordinates[0], dl, atol=1e-12)
    np.testing.assert_allclose(sc.piston[0, :, 0], C)
    np.testing.assert_allclose(sc.piston[0, :, 1], P, atol=1e-12)
    # the rails contain the slider; the plate is the 0.76 x 0.70 m rectangle
    for i in range(6):
        a, b = sc.rails[i]
        s = np.dot(C[i] - a, b - a) / np.dot(b - a, b - a)
        assert 0.0 < s < 1.0
    ol = sc.platform_outline[0]
    np.testing.assert_allclose(np.linalg.norm(ol[1] - ol[0]), 0.76, rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(ol[2] - ol[1]), 0.70, rtol=1e-12)
    assert sc.base_outline is None and sc.stroke_use is None


def test_stroke_use_zero_mid_one_at_limits():
    plat = hd.preset("yildiz2012")
    lo, hi = 0.35, 0.45
    # all legs at the same length by symmetry: a pure z pose; find z for L = mid and L = max
    zs = np.linspace(0.30, 0.50, 2001)
    poses = hd.Pose.from_angles(np.c_[np.zeros((zs.size, 2)), zs], np.zeros((zs.size, 3)))
    sc = platform_scene(plat, poses)
    L = sc.coordinates[:, 0]
    expect = np.abs(2 * (L - lo) / (hi - lo) - 1)
    np.testing.assert_allclose(sc.stroke_use[:, 0], expect, rtol=1e-12)
    k_mid, k_max = np.argmin(np.abs(L - 0.40)), np.argmin(np.abs(L - hi))
    assert sc.stroke_use[k_mid, 0] < 0.01 and abs(sc.stroke_use[k_max, 0] - 1.0) < 0.01


def test_cube_is_equal_span_and_contains_everything():
    sc = platform_scene(hd.preset("liu2012"), hd.preset("liu2012").home)
    cube = sc.cube()
    spans = cube[:, 1] - cube[:, 0]
    np.testing.assert_allclose(spans, spans[0], rtol=1e-12)
    lo, hi = sc.bounds()
    assert np.all(cube[:, 0] <= lo) and np.all(cube[:, 1] >= hi)


def test_unreachable_pose_is_refused_naming_the_leg():
    plat = hd.preset("liu2012")
    with pytest.raises(WorkspaceError, match=r"leg \d cannot reach its platform joint"):
        platform_scene(plat, hd.Pose.from_angles([0.0, 0.0, 0.5], [0, 0, 0]))
