"""Schema version 2 of the rig files: home pose as quaternion or matrix, shared joints, the
platform COM, gravity vector, payload and actuator limits; version 1 files still read."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.rotations import exp_so3

V2 = """
version = 2
name = "v2"
[geometry]
base_radius = 0.175
platform_radius = 0.150
base_pair_centres_deg = [0, 120, 240]
base_pair_chord = 0.040
platform_angles_deg = [300, 60, 60, 180, 180, 300]
shared_platform_joints = [[1, 6], [2, 3], [4, 5]]
base_z = 0.032
com = [0.001, -0.002, 0.02]
[stroke]
min = 0.350
max = 0.450
[home]
position = [0, 0, 0.400]
HOME
[model]
m_p = 1.387
I_P = [0.01856, 0.01856, 0.00934]
m_u = 0.135
I_b = 0.00593
m_g = 0.1772
c_g = 0.6666666666666666
R_L = 0.0571
R_theta = 0.0
La = 0.0015
Ra = 10.0
Kt = 11.0
gravity = [0.0, 1.0, -9.759]
[actuator]
force_max = 60.0
speed_max = [0.1, 0.1, 0.1, 0.1, 0.1, 0.2]
current_max = 5.0
voltage_max = 24.0
[payload]
mass = 0.5
com = [0.0, 0.0, 0.05]
inertia = [1e-4, 1e-4, 1.5e-4]
"""


def _rig(tmp_path, text, name="rig.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return hd.Platform.from_toml(path)


def test_version_2_file_reads_every_table(tmp_path):
    plat = _rig(tmp_path, V2.replace("HOME", "angles_deg = [0, 0, 10]"))
    np.testing.assert_array_equal(plat.com, [0.001, -0.002, 0.02])
    np.testing.assert_array_equal(plat.params["actuator"]["speed_max"], [0.1] * 5 + [0.2])
    assert plat.params["actuator"]["force_max"].shape == (6,)
    model = hd.BondGraphModel(plat)
    np.testing.assert_allclose(model.params.gravity, [0.0, 1.0, -9.759])
    assert abs(model.params.g - np.hypot(1.0, 9.759)) < 1e-12
    m, c, _ = model.rigid_body
    assert abs(m - 1.887) < 1e-12
    np.testing.assert_allclose(c, (1.387 * plat.com + 0.5 * np.array([0, 0, 0.05])) / 1.887)


def test_home_as_angles_quaternion_or_matrix(tmp_path):
    """The three spellings of one orientation give the same home pose."""
    R = exp_so3(np.array([0.1, -0.05, 0.2]))
    pose = hd.Pose.from_matrix([0, 0, 0.4], R)
    ang = np.rad2deg(pose.angles())
    q = pose.quaternion()  # x, y, z, w
    homes = [
        f"angles_deg = {ang.tolist()}",
        f"quaternion = {q.tolist()}",
        "matrix = " + str(R.tolist()),
    ]
    plats = [_rig(tmp_path, V2.replace("HOME", h), f"r{k}.toml") for k, h in enumerate(homes)]
    for p in plats:
        np.testing.assert_allclose(p.home.rotation, R, atol=1e-12)


@pytest.mark.parametrize(
    ("home", "text"),
    [
        ("quaternion = [0, 0, 0, 1.1]", r"not a unit quaternion \[x, y, z, w\]: \|q\| = 1.1"),
        ("matrix = [[1, 0, 0], [0, 1, 0], [0, 0, -1]]", r"not a rotation: .*det R = -1"),
        ("matrix = [[1, 0.01, 0], [0, 1, 0], [0, 0, 1]]", r"max \|RᵀR − E\| = 0.01"),
        ("quaternion = [0, 0, 0, 1]\nangles_deg = [0, 0, 0]", "give one orientation"),
    ],
)
def test_bad_home_orientation(tmp_path, home, text):
    with pytest.raises(hd.ConfigError, match=text):
        _rig(tmp_path, V2.replace("HOME", home))


@pytest.mark.parametrize(
    ("old", "new", "text"),
    [
        ("shared_platform_joints = [[1, 6], [2, 3], [4, 5]]\n", "",
         r"platform joints of legs 1 and 6 coincide .*declare them in shared_platform_joints"),
        ("[[1, 6], [2, 3], [4, 5]]", "[[1, 2], [3, 6], [4, 5]]",
         r"the platform joints of legs 1 and 2 are 0.259808 m apart, not shared"),
        ("[[1, 6], [2, 3], [4, 5]]", "[[1, 6], [6, 3], [4, 5]]", "leg 6 appears in two groups"),
        ("force_max = 60.0", "force_max = -1.0", r"'force_max' = -1 N \(leg 1\) must be > 0"),
        ("mass = 0.5", "mass = -0.5", r"'mass' = -0.5 kg is outside \[0, 100000\] kg"),
        ("inertia = [1e-4, 1e-4, 1.5e-4]", "inertia = [1e-4, 1e-4, 3e-4]", "triangle inequality"),
        ("I_P = [0.01856, 0.01856, 0.00934]", "I_P = [0.01, 0.01, 0.03]", "triangle inequality"),
        ("min = 0.350", "min = 0.460", "stroke of leg 1 is empty or inverted"),
        ("m_u = 0.135", "m_u = -0.1", "m_u = -0.1 kg must be >= 0"),
        ("gravity = [0.0, 1.0, -9.759]", "gravity = [0.0, 1.0]", "gravity' must have 3 entries"),
    ],
)  # fmt: skip
def test_physical_validation_names_value_and_limit(tmp_path, old, new, text):
    bad = V2.replace("HOME", "").replace(old, new)
    with pytest.raises((hd.ConfigError, hd.ParameterError), match=text):
        hd.BondGraphModel(_rig(tmp_path, bad))


def test_g_and_gravity_disagree(tmp_path):
    bad = V2.replace("HOME", "").replace("Kt = 11.0", "Kt = 11.0\ng = 9.81")
    with pytest.raises(hd.ParameterError, match="disagree"):
        hd.BondGraphModel(_rig(tmp_path, bad))


def test_version_1_reads_and_refuses_the_new_keys(tmp_path):
    v1 = V2.replace("version = 2", "version = 1").replace("HOME", "")
    with pytest.raises(hd.ConfigError, match=r"\[geometry\]: key 'com' needs version = 2"):
        _rig(tmp_path, v1)
    plain = (
        v1.split("[model]")[0]
        .replace("com = [0.001, -0.002, 0.02]\n", "")
        .replace("shared_platform_joints = [[1, 6], [2, 3], [4, 5]]\n", "")
    )
    assert _rig(tmp_path, plain).home is not None  # version 1, coincident joints undeclared
    with pytest.raises(hd.ConfigError, match="key 'quaternion' needs version = 2"):
        _rig(tmp_path, plain + "quaternion = [0, 0, 0, 1]\n")
    with pytest.raises(hd.ConfigError, match=r"table \[payload\] needs version = 2"):
        _rig(tmp_path, plain + "[payload]\nmass = 1.0\ncom = [0, 0, 0]\n")
    # every shipped version-1 preset still reads (coincident joints need no declaration there)
    for name in hd.presets():
        assert hd.preset(name).home is not None
