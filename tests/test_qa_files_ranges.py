"""QA: geometry files are range-checked on load (``hexadyn info`` used to accept
``m_p = -1`` and report it only when a model was built), and joint limits in degrees."""

from pathlib import Path

import pytest

import hexadyn as hd
from hexadyn.errors import ConfigError

PRESET = Path(hd.__file__).parent / "geometry" / "presets" / "yildiz2012.toml"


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
    with pytest.raises(ConfigError) as info:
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
        ConfigError, match=r"\[limits\]: key 'base_joint_deg' = -45 deg must be > 0"
    ):
        hd.Platform.from_toml(f)
