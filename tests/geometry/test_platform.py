"""Platform: construction, immutability, the presets' layout, every bad-geometry error, the
summary that ``hexadyn info`` prints and the messages of broken limits."""

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.geometry.platform import Violation

A = np.deg2rad([-15, 15, 105, 135, 225, 255])
a = np.deg2rad([315, 45, 75, 165, 195, 285])
B = 0.5 * np.c_[np.cos(A), np.sin(A), np.zeros(6)]
P = 0.3 * np.c_[np.cos(a), np.sin(a), np.zeros(6)]
HOME = hd.Pose.identity([0, 0, 0.6])


def test_from_points_basic_and_immutable():
    plat = hd.Platform.from_points(B, P, stroke=(0.5, 0.9), home=HOME)
    assert plat.base_points.shape == (6, 3) and plat.platform_points.shape == (6, 3)
    np.testing.assert_array_equal(plat.base_points, B)
    assert plat.stroke.shape == (6, 2) and np.all(plat.stroke == [0.5, 0.9])
    with pytest.raises(ValueError):
        plat.base_points[0, 0] = 1.0
    with pytest.raises(AttributeError):
        plat.home = None
    # stroke and home optional
    bare = hd.Platform.from_points(B, P)
    assert bare.stroke is None and bare.home is None
    assert bool(bare.in_workspace(HOME))


def test_from_radial_matches_points_and_preset():
    plat = hd.Platform.from_radial(0.5, 0.3, A, a, home=HOME)
    np.testing.assert_allclose(plat.base_points, B, atol=1e-15)
    g = hd.preset("generic66")
    np.testing.assert_allclose(g.base_points, B, atol=1e-15)
    np.testing.assert_allclose(g.platform_points, P, atol=1e-15)


def test_yildiz2012_preset_layout():
    """docs/model.md §14: r_B 0.175, r_P 0.150, chord 40 mm, b_z 32 mm, strokes 0.35–0.45 m,
    home z = 0.4 m with L = 0.39658 m; platform joints shared pairwise (6-3)."""
    y = hd.preset("yildiz2012")
    b, p = y.base_points, y.platform_points
    np.testing.assert_allclose(np.hypot(b[:, 0], b[:, 1]), 0.175, rtol=1e-14)
    np.testing.assert_allclose(b[:, 2], 0.032)
    np.testing.assert_allclose(np.linalg.norm(b[0] - b[1]), 0.040, rtol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(p, axis=1), 0.150, rtol=1e-14)
    for i, j in ((0, 5), (1, 2), (3, 4)):
        np.testing.assert_allclose(p[i], p[j], atol=1e-15)
    np.testing.assert_allclose(y.stroke, np.tile([0.35, 0.45], (6, 1)))
    np.testing.assert_allclose(y.home.position, [0, 0, 0.4])
    np.testing.assert_allclose(y.inverse_kinematics(y.home).lengths, 0.39658, atol=5e-6)
    assert hd.presets() == sorted(hd.presets()) and "generic66" in hd.presets()


def test_shared_joints_are_legal_3_3():
    """A 3-3 layout (base and platform joints both shared pairwise) builds."""
    Ab = np.deg2rad([0, 0, 120, 120, 240, 240])
    ap = np.deg2rad([60, 300, 180, 60, 300, 180])
    plat = hd.Platform.from_radial(0.4, 0.2, Ab, ap, home=hd.Pose.identity([0, 0, 0.5]))
    assert plat.singularity(plat.home)[0] < 1e3
    L = plat.inverse_kinematics(hd.Pose.from_angles([0.01, 0, 0.5], [0.02, 0, 0])).lengths
    back = plat.forward_kinematics(L)
    np.testing.assert_allclose(back.position, [0.01, 0, 0.5], atol=1e-10)


@pytest.mark.parametrize(
    "bad, match",
    [
        (np.zeros((5, 3)), r"base_points must have shape \(6, 3\).*got \(5, 3\)"),
        (np.zeros(18), r"base_points must have shape \(6, 3\).*got \(18,\)"),
        ("abc", "base_points must be numeric"),
    ],
)
def test_wrongly_shaped_points(bad, match):
    with pytest.raises(hd.GeometryError, match=match):
        hd.Platform.from_points(bad, P)


def test_non_finite_points_name_the_entry():
    b = B.copy()
    b[2, 1] = np.nan
    with pytest.raises(hd.GeometryError, match=r"base_points\[2\]\[1\] = nan is not finite"):
        hd.Platform.from_points(b, P)
    p = P.copy()
    p[4, 0] = np.inf
    with pytest.raises(hd.GeometryError, match=r"platform_points\[4\]\[0\] = inf is not finite"):
        hd.Platform.from_points(B, p)


def test_leg_with_coincident_joints_at_home():
    p = P.copy()
    p[3] = B[3] - [0, 0, 0.6]  # leg 4's platform joint lands on its base joint at home
    with pytest.raises(hd.GeometryError, match=r"leg 4: base and platform joints coincide"):
        hd.Platform.from_points(B, p, home=HOME)


def test_two_identical_legs():
    b, p = B.copy(), P.copy()
    b[4], p[4] = b[1], p[1]
    with pytest.raises(hd.GeometryError, match="legs 2 and 5 are identical"):
        hd.Platform.from_points(b, p)


def test_collinear_base_joints():
    b = np.c_[np.linspace(-0.5, 0.5, 6), np.zeros(6), np.zeros(6)]
    with pytest.raises(hd.GeometryError, match=r"all base joints are collinear.*limit"):
        hd.Platform.from_points(b, P)
    with pytest.raises(hd.GeometryError, match="all platform joints are collinear"):
        hd.Platform.from_points(B, 0.5 * b)


def test_layout_singular_at_home():
    """Base and platform both regular hexagons with radial legs: K^L singular (rotation
    about z is free) at the symmetric home."""
    ang = np.deg2rad(np.arange(6) * 60.0)
    b = 0.5 * np.c_[np.cos(ang), np.sin(ang), np.zeros(6)]
    p = 0.3 * np.c_[np.cos(ang), np.sin(ang), np.zeros(6)]
    with pytest.raises(hd.GeometryError, match=r"singular at home \(condition number"):
        hd.Platform.from_points(b, p, home=HOME)
    hd.Platform.from_points(b, p)  # no home: no check


@pytest.mark.parametrize(
    "stroke, match",
    [
        ((0.9, 0.5), r"stroke of leg 1 is empty or inverted: min 0.9 m >= max 0.5 m"),
        ((0.7, 0.7), r"stroke of leg 1 is empty or inverted: min 0.7 m >= max 0.7 m"),
        ([[0.5, 0.9]] * 5 + [[0.8, 0.6]], r"stroke of leg 6 is empty or inverted"),
        ((0.5, np.inf), r"stroke of leg 1 = \(0.5, inf\) is not finite"),
        ((0.5, 0.6, 0.7), r"stroke must be \(min, max\).*got shape \(3,\)"),
    ],
)
def test_bad_strokes(stroke, match):
    with pytest.raises(hd.GeometryError, match=match):
        hd.Platform.from_points(B, P, stroke=stroke)


def test_unknown_preset():
    with pytest.raises(hd.ConfigError, match=r"unknown preset 'nope'; available: .*yildiz2012"):
        hd.preset("nope")
    with pytest.raises(hd.HexadynError):
        hd.preset("nope")


def test_ik_wrong_argument():
    y = hd.preset("yildiz2012")
    with pytest.raises(hd.KinematicsError, match="expected a hexadyn.Pose, got list"):
        y.inverse_kinematics([0, 0, 0.4])


def test_summary_mentions_geometry():
    s = hd.preset("yildiz2012").summary()
    assert "yildiz2012" in s and "stroke: [0.3500, 0.4500] m" in s and "cond(K^L)" in s
    assert "no limits" in hd.Platform.from_points(B, P).summary()


def test_summary_warns_about_home_outside_stroke():
    plat = hd.preset("yildiz2012")
    far = hd.Platform.from_points(
        plat.base_points, plat.platform_points, stroke=plat.stroke, home=hd.Pose.identity([0, 0, 5])
    )
    text = far.summary()
    assert text.count("warning: home pose outside the workspace") == 6
    assert "leg 1 coordinate 4.9702 m > stroke maximum 0.45 m" in text


def test_summary_of_presets_clean():
    for name in hd.presets():
        text = hd.preset(name).summary()
        assert "warning" not in text
        assert "[-0. " not in text and " -0. " not in text


def test_violation_message_tells_value_from_limit():
    v = Violation(1, "stroke_min", 0.35 - 1e-16, 0.35)
    assert str(v) == "leg 1 coordinate 0.3499999999999999 m < stroke minimum 0.35 m"
    assert str(Violation(2, "stroke_max", 0.880497, 0.45)) == (
        "leg 2 coordinate 0.880497 m > stroke maximum 0.45 m"
    )
    assert "joint angle 0.69591 rad > limit 0.174533 rad" in str(
        Violation(3, "base_joint", 0.69591, 0.17453292519943295)
    )


def test_batch_forward_kinematics_errors_name_the_row():
    plat = hd.preset("yildiz2012")
    L = np.tile(plat.inverse_kinematics(plat.home).lengths, (3, 1))
    L[2, 4] = 0.46
    with pytest.raises(
        hd.WorkspaceError, match=r"^row 2 of 3: leg 5 coordinate 0.46 m is outside its stroke"
    ):
        plat.forward_kinematics(L)
    with pytest.raises(
        hd.SingularityError, match=r"^row 0 of 3: forward kinematics: the solution is near-singular"
    ):
        plat.forward_kinematics(L[:2].tolist() + [L[0].tolist()], max_condition=1.5)
