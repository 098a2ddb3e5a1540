"""The rig template of ``hexadyn new-rig`` (hexadyn.analysis.rig_template)."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.analysis.rig_template import MOTOR_CLASSES, joint_angles, rig_template

SIZE = dict(base_radius=0.5, platform_radius=0.3, height=0.6, stroke=0.2, platform_mass=20.0)


@pytest.mark.parametrize(
    ("layout", "seps", "shared"),
    [
        ("6-6", dict(base_separation=0.1, platform_separation=0.08), (6, 6)),
        ("6-3", dict(base_separation=0.1), (6, 3)),
        ("3-3", {}, (3, 3)),
    ],
)
def test_layouts_give_complete_models(layout, seps, shared):
    text = rig_template(layout, **SIZE, **seps)
    plat = hd.Platform.from_dict(tomllib.loads(text))
    for pts, n in zip((plat.base_points, plat.platform_points), shared, strict=True):
        assert len(np.unique(pts.round(9), axis=0)) == n
    model = hd.BondGraphModel(plat)  # every parameter there
    L = plat.inverse_kinematics(plat.home).lengths
    np.testing.assert_allclose(plat.stroke.mean(axis=1), L, atol=1e-6)  # stroke centred
    np.testing.assert_allclose(plat.stroke[:, 1] - plat.stroke[:, 0], 0.2, atol=1e-6)
    # the chosen motor holds home with twice the static force to spare
    F = model.holding_forces(plat.home)
    assert 2.0 * np.abs(F).max() <= plat.params["actuator"]["force_max"].min()
    assert text.count("# estimate") == 0 and text.count("estimate") >= 15
    # the disc estimate of the platform inertia and the uniform legs
    r = 0.3
    np.testing.assert_allclose(
        np.diag(model.params.I_P), [20 * (3 * r**2 + 0.03**2) / 12] * 2 + [20 * r**2 / 2]
    )
    assert (
        model.params.c_g == 0.5 and abs(model.params.I_b - model.params.m_g * L[0] ** 2 / 3) < 1e-6
    )


def test_pair_separation_is_the_chord():
    base, plat = joint_angles("6-6", 0.5, 0.3, 0.1, 0.08)
    for deg, r, chord in ((base, 0.5, 0.1), (plat, 0.3, 0.08)):
        a = np.deg2rad(deg)
        pts = r * np.c_[np.cos(a), np.sin(a)]
        pair = (1, 2) if deg is plat else (0, 1)
        assert abs(np.linalg.norm(pts[pair[0]] - pts[pair[1]]) - chord) < 1e-12


def test_motor_classes_are_consistent():
    """Each class holds its rated force at its top speed within its voltage and current."""
    for mc in MOTOR_CLASSES:
        i = mc.rated_force / mc.Kt
        assert i <= mc.current_max, mc.name
        assert mc.Ra * i + mc.Kt * mc.speed_max <= mc.voltage_max, mc.name
    forces = [mc.rated_force for mc in MOTOR_CLASSES]
    assert forces == sorted(forces)


def test_heavier_platform_picks_a_larger_motor():
    light = rig_template("6-3", **{**SIZE, "platform_mass": 2.0}, base_separation=0.1)
    heavy = rig_template("6-3", **{**SIZE, "platform_mass": 200.0}, base_separation=0.1)
    assert "class 'small'" in light and "class 'medium'" in heavy


@pytest.mark.parametrize(
    ("kw", "text"),
    [
        (dict(layout="6-6", base_separation=0.1), "layout 6-6 needs --platform-separation"),
        (dict(layout="3-3", base_separation=0.1), "shares its base joints: --base-separation 0.1"),
        (dict(layout="6-3", base_separation=1.2), r"base separation = 1.2 m must lie in \(0, 1\)"),
        (dict(layout="6-3", base_separation=0.1, platform_mass=-1.0), "platform mass = -1 kg"),
        (dict(layout="6-3", base_separation=0.1, stroke=5.0), r"stroke = 5 m must lie in"),
        (dict(layout="6-3", base_separation=0.1, motor="huge"), "motor class 'huge' is not one"),
        (dict(layout="6-3", base_separation=0.1, platform_mass=9e4), "needs more than the largest"),
    ],
)
def test_bad_numbers_one_line(kw, text):
    args = {**SIZE, **kw}
    layout = args.pop("layout")
    with pytest.raises(hd.ConfigError, match=text):
        rig_template(layout, **args)
