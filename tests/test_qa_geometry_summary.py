"""QA: ``Platform.summary()`` (``hexadyn info``) warns when the home pose breaks a limit
and prints no negative zeros."""

import hexadyn as hd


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
    from hexadyn.geometry.platform import Violation

    v = Violation(1, "stroke_min", 0.35 - 1e-16, 0.35)
    assert str(v) == "leg 1 coordinate 0.3499999999999999 m < stroke minimum 0.35 m"
    assert str(Violation(2, "stroke_max", 0.880497, 0.45)) == (
        "leg 2 coordinate 0.880497 m > stroke maximum 0.45 m"
    )
    assert "joint angle 0.69591 rad > limit 0.174533 rad" in str(
        Violation(3, "base_joint", 0.69591, 0.17453292519943295)
    )
