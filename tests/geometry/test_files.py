"""TOML geometry files (hexadyn.geometry.files): schema validation naming the file, table and
key, range checks of [model] on load, the presets, and Platform.from_toml / from_dict."""

import re
import tomllib

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.geometry import files
from hexadyn.geometry.platform import platform_from_dict
from hexadyn.geometry.presets import preset_path

PRESET = preset_path("yildiz2012")

GOOD = """
version = 1
name = "t66"
[geometry]
base_radius = 0.5
platform_radius = 0.3
base_angles_deg = [-15.0, 15.0, 105.0, 135.0, 225.0, 255.0]
platform_angles_deg = [315.0, 45.0, 75.0, 165.0, 195.0, 285.0]
[stroke]
min = 0.55
max = 0.85
[home]
position = [0.0, 0.0, 0.6]
"""


def _write(tmp_path, text, name="g.toml"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_good_file_equals_generic66(tmp_path):
    plat = hd.Platform.from_toml(_write(tmp_path, GOOD))
    g = hd.preset("generic66")
    np.testing.assert_allclose(plat.base_points, g.base_points, atol=1e-15)
    np.testing.assert_allclose(plat.platform_points, g.platform_points, atol=1e-15)
    assert plat.name == "t66"


def test_explicit_points_file(tmp_path):
    g = hd.preset("generic66")
    text = (
        "version = 1\n[geometry]\n"
        f"base_points = {g.base_points.tolist()}\nplatform_points = {g.platform_points.tolist()}\n"
        "[home]\nposition = [0, 0, 0.6]\nangles_deg = [1, 2, 3]\nconvention = 'zyx'\n"
        "[limits]\nbase_joint_deg = 60\n"
    )
    plat = hd.Platform.from_toml(_write(tmp_path, text))
    np.testing.assert_allclose(plat.base_points, g.base_points)
    np.testing.assert_allclose(plat.home.angles("zyx", degrees=True), [1, 2, 3], atol=1e-12)
    np.testing.assert_allclose(plat.joint_limits, np.deg2rad([60, 180]))
    assert plat.name == "g"


@pytest.mark.parametrize("name", hd.presets())
def test_presets_load_and_round_trip(name):
    plat = hd.preset(name)
    data = tomllib.loads(preset_path(name).read_text())
    assert data["version"] in (1, 2)  # version 2 where a preset needs its tables
    L = plat.inverse_kinematics(plat.home, strict=True).coordinates
    np.testing.assert_allclose(plat.forward_kinematics(L).position, plat.home.position, atol=1e-12)


@pytest.mark.parametrize(
    "edit, match",
    [
        (("version = 1", ""), "missing key 'version'"),
        (("version = 1", "version = 3"), "key .version. = 3; this hexadyn reads versions 1 and 2"),
        (("version = 1", "version = 1.0"), "key .version. = 1.0; this hexadyn reads versions"),
        (("version = 1", 'version = "1"'), "key 'version' = '1'"),
        (("version = 1", "version = 1\ncolour = 'red'"), "unknown key 'colour'"),
        (("base_radius = 0.5", "base_radius = 0.5\nradius = 1"), r"\[geometry\]: unknown key 'radius'"),
        (("base_radius = 0.5\n", ""), "missing key 'base_radius'"),
        (("base_radius = 0.5", 'base_radius = "big"'), "key 'base_radius' must be a number, got str"),
        (("base_radius = 0.5", "base_radius = true"), "key 'base_radius' must be a number, got bool"),
        (("base_radius = 0.5", "base_radius = -0.5"), "key 'base_radius' = -0.5 m must be > 0"),
        (("max = 0.85", ""), r"\[stroke\]: missing key 'max'"),
        (("max = 0.85", "max = 0.85\nmid = 0.7"), r"\[stroke\]: unknown key 'mid'"),
        (("max = 0.85", "max = 0.45"), "stroke of leg 1 is empty or inverted: min 0.55 m >= max 0.45 m"),
        (("max = 0.85", "max = [0.85, 0.85]"), "key 'max' must have 6 entries, got 2"),
        (("position = [0.0, 0.0, 0.6]", "position = [0.0, 0.6]"), "key 'position' must have 3 entries"),
        (("position = [0.0, 0.0, 0.6]", "position = [0.0, 'a', 0.6]"), r"key 'position\[1\]' must be a number"),
        (("position = [0.0, 0.0, 0.6]", "pos = [0.0, 0.0, 0.6]"), r"\[home\]: unknown key 'pos'"),
        (("[home]", "[home]\nconvention = 'rpy'"), "key 'convention' = 'rpy'"),
        (
            ("platform_angles_deg = [315.0, 45.0, 75.0, 165.0, 195.0, 285.0]", ""),
            "missing key 'platform_angles_deg'",
        ),
        (("[geometry]", "[geometry]\nlegs = 'rps'"), "key 'legs' = 'rps'; expected 'ups' or 'pss'"),
        (("[geometry]", "[geometry]\nrod_length = 0.3"), "key 'rod_length' is only for legs = 'pss'"),
        (("[geometry]", "[geometry]\nlegs = 'pss'"), "missing key 'axes'"),
        (("[home]", "[model]\nmass = 1.0\n[home]"), r"\[model\]: unknown key 'mass'"),
        (("[home]", "[model]\nm_p = 'heavy'\n[home]"), "key 'm_p' must be a number"),
    ],
)  # fmt: skip
def test_bad_files_name_the_key(tmp_path, edit, match):
    old, new = edit
    assert old in GOOD
    with pytest.raises(hd.ConfigError, match=match):
        hd.Platform.from_toml(_write(tmp_path, GOOD.replace(old, new, 1)))


def test_missing_geometry_table_and_bad_toml(tmp_path):
    with pytest.raises(hd.ConfigError, match=r"missing table \[geometry\]"):
        hd.Platform.from_toml(_write(tmp_path, "version = 1\n"))
    with pytest.raises(hd.ConfigError, match="not valid TOML"):
        hd.Platform.from_toml(_write(tmp_path, "version = = 1\n"))
    with pytest.raises(hd.ConfigError, match="cannot read geometry file"):
        hd.Platform.from_toml(tmp_path / "absent.toml")


def test_geometry_errors_become_config_errors_with_path(tmp_path):
    text = GOOD.replace(
        "base_angles_deg = [-15.0, 15.0, 105.0, 135.0, 225.0, 255.0]",
        "base_angles_deg = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
    )
    p = _write(tmp_path, text)
    with pytest.raises(hd.ConfigError, match=rf"{p}: .*collinear"):
        hd.Platform.from_toml(p)


def test_pair_chord_description(tmp_path):
    text = GOOD.replace(
        "base_angles_deg = [-15.0, 15.0, 105.0, 135.0, 225.0, 255.0]",
        "base_pair_centres_deg = [0, 120, 240]\nbase_pair_chord = 0.2",
    )
    plat = hd.Platform.from_toml(_write(tmp_path, text))
    np.testing.assert_allclose(np.linalg.norm(plat.base_points[0] - plat.base_points[1]), 0.2)
    bad = text.replace("base_pair_chord = 0.2", "base_pair_chord = 1.2")
    with pytest.raises(hd.ConfigError, match=r"'base_pair_chord' = 1.2 m must be in \[0, 2"):
        hd.Platform.from_toml(_write(tmp_path, bad))


def test_platform_from_dict_and_plain_arguments():
    """files.platform_arguments gives the keyword arguments of Platform.from_points (plain
    arrays, a leg object, a Pose); Platform.from_dict builds from them and wraps geometry
    errors into ConfigErrors naming the source."""
    data = tomllib.loads(GOOD)
    kw = files.platform_arguments(data, "mem")
    assert set(kw) == {
        "base_points", "platform_points", "legs", "stroke", "home", "joint_limits", "name",
        "description", "params", "com",
    }  # fmt: skip
    assert kw["base_points"].shape == (6, 3) and isinstance(kw["legs"], hd.UPSLegs)
    assert isinstance(kw["home"], hd.Pose) and kw["stroke"].shape == (6, 2)
    assert hd.Platform.from_points(**kw).name == "t66"
    assert hd.Platform.from_dict(data, "mem").name == "t66"
    assert platform_from_dict(data).name == "t66"
    bad = tomllib.loads(GOOD.replace("max = 0.85", "max = 0.45"))
    with pytest.raises(hd.ConfigError, match=r"^mem: stroke of leg 1 is empty"):
        hd.Platform.from_dict(bad, "mem")
    with pytest.raises(hd.ConfigError, match=r"^mem \[stroke\]: missing key 'max'"):
        files.platform_arguments(tomllib.loads(GOOD.replace("max = 0.85", "")), "mem")


@pytest.mark.parametrize(
    ("old", "new", "needle"),
    [
        ("m_p = 1.387 ", "m_p = -1 ", "[model]: model parameter m_p = -1 kg must be > 0"),
        ("La = 0.0015 ", "La = 0 ", "model parameter La = 0 H must be > 0"),
        ("R_L = 0.0571 ", "R_L = -1 ", "model parameter R_L = -1 N s/m must be >= 0"),
        ("c_g = 0.6666666666666666 ", "c_g = 1.5 ", "c_g = 1.5 must lie in [0, 1]"),
        ("I_P = [0.01856,", "I_P = [-0.01856,", "is not positive definite"),
    ],
)
def test_model_ranges_checked_on_load(tmp_path, old, new, needle):
    text = PRESET.read_text()
    assert old in text
    f = tmp_path / "rig.toml"
    f.write_text(text.replace(old, new, 1))
    with pytest.raises(hd.ConfigError) as info:
        hd.Platform.from_toml(f)
    assert needle in str(info.value) and "rig.toml" in str(info.value)


def test_partial_model_table_still_loads(tmp_path):
    text = PRESET.read_text()
    head = text[: text.index("[model]")]
    f = tmp_path / "partial.toml"
    f.write_text(head + "[model]\nm_p = 2.0\n")
    assert hd.Platform.from_toml(f).name


def test_negative_joint_limit_in_degrees(tmp_path):
    text = PRESET.read_text()
    head = text[: text.index("[model]")]
    f = tmp_path / "lim.toml"
    f.write_text(head + "[limits]\nbase_joint_deg = -45\n")
    with pytest.raises(
        hd.ConfigError, match=r"\[limits\]: key 'base_joint_deg' = -45 deg must be > 0"
    ):
        hd.Platform.from_toml(f)


def _toml_value(value: object) -> str:
    return (
        "[" + ", ".join(repr(float(v)) for v in value) + "]"
        if isinstance(value, list)
        else repr(value)
    )


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("m_p", 1e-300), ("m_p", 1e300), ("I_P", [1e-300, 0.02, 0.02]),
        ("I_P", [1e300, 1e300, 1e300]),
        ("m_u", -1e-9), ("m_u", 2e5), ("I_b", -1e-9), ("I_b", 2e6),
        ("m_g", -1e-9), ("m_g", 2e5), ("c_g", -1e-9), ("c_g", 1.5),
        ("R_L", -1e-9), ("R_L", 2e7), ("R_theta", -1e-9), ("R_theta", 2e5),
        ("La", 1e-300), ("La", 11.0), ("Ra", 1e-5), ("Ra", 2e4),
        ("Kt", 1e-5), ("Kt", 1e300), ("g", -1e-9), ("g", 1e300),
    ],
)  # fmt: skip
def test_model_values_outside_their_physical_range_name_file_and_key(tmp_path, key, value):
    text = PRESET.read_text()
    bad, n = re.subn(rf"(?m)^{key} = [^#\n]*", f"{key} = {_toml_value(value)} ", text, count=1)
    assert n == 1
    f = tmp_path / "rig.toml"
    f.write_text(bad)
    with pytest.raises(hd.ConfigError) as info:
        hd.Platform.from_toml(f)
    msg = str(info.value)
    assert "rig.toml [model]: model parameter " + key in msg, msg
    assert "physical range" in msg or "must lie in [0, 1]" in msg, msg


@pytest.mark.parametrize(("key", "value"), [("cyl_mass", 1e300), ("pis_com", -1e3)])
def test_two_body_ranges_are_checked_on_load_naming_the_file(tmp_path, key, value):
    """An absurd [two_body_legs] value is refused when the file is read (ConfigError naming
    the file, the table and the leg), not later when a model is built."""
    text = preset_path("yildiz2012_twobody").read_text(encoding="utf-8")
    text = re.sub(rf"(?m)^{key}\s*=.*$", f"{key} = {value!r}", text)
    path = tmp_path / "rig.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(hd.ConfigError, match=rf"rig.toml \[two_body_legs\]: leg parameter {key}"):
        hd.Platform.from_toml(str(path))


@pytest.mark.parametrize(
    "edit, match",
    [
        (("version = 1", "version = 1.0"), r"key 'version' = 1.0; this hexadyn reads versions 1 and 2 \(an integer\)"),
        (("version = 1", "version = 0.4_0"), "key 'version' = 0.4;"),
        (("version = 1", 'version = "0.4_0"'), "key 'version' = '0.4_0';"),
        (("base_radius = 0.5", "base_radius = 99999999999999999999"), r"\[geometry\]: key 'base_radius' = 99999999999999999999 is an integer beyond ±2\*\*53"),
        (("base_radius = 0.5", "base_radius = -99999999999999999999"), "key 'base_radius' = -99999999999999999999 is an integer"),
        (("position = [0.0, 0.0, 0.6]", "position = [0, 0, 18446744073709551615]"), r"\[home\]: key 'position\[2\]' = 18446744073709551615 is an integer"),
        (("[home]", "[model]\nm_p = 99999999999999999999\n[home]"), r"\[model\]: key 'm_p' = 99999999999999999999 is an integer"),
    ],
)  # fmt: skip
def test_versions_and_integers_beyond_a_float_are_one_line_errors(tmp_path, edit, match):
    old, new = edit
    with pytest.raises(hd.ConfigError, match=match) as info:
        hd.Platform.from_toml(_write(tmp_path, GOOD.replace(old, new, 1)))
    assert "\n" not in str(info.value)


def test_deep_nesting_is_a_clear_error_not_a_recursion_error(tmp_path):
    deep = GOOD + "[limits]\nbase_joint_deg = " + "[" * 5000 + "]" * 5000 + "\n"
    with pytest.raises(hd.ConfigError, match="nested too deeply") as info:
        hd.Platform.from_toml(_write(tmp_path, deep))
    assert "\n" not in str(info.value)
    # nested, but within the reader's reach: the key's type error, in one short line
    mid = GOOD.replace("max = 0.85", "max = " + "[" * 200 + "]" * 200)
    with pytest.raises(
        hd.ConfigError, match=r"\[stroke\]: key 'max\[0\]' must be a number, got list"
    ) as info:
        hd.Platform.from_toml(_write(tmp_path, mid))
    assert len(str(info.value)) < 200


def test_utf8_errors_name_the_file_and_a_bom_is_accepted(tmp_path):
    bom = tmp_path / "bom.toml"
    bom.write_bytes(b"\xef\xbb\xbf" + GOOD.encode())
    assert hd.Platform.from_toml(bom).name == "t66"
    latin = tmp_path / "latin.toml"
    latin.write_bytes(GOOD.replace('"t66"', '"caf\xe9"').encode("latin-1"))
    with pytest.raises(hd.ConfigError, match=rf"{latin}: not UTF-8 text \(byte 0xe9 at offset"):
        hd.Platform.from_toml(latin)
