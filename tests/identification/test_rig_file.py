"""The identified values written into a copy of a rig file (tomlkit: the rest is kept)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.geometry.files import read_toml
from hexadyn.geometry.presets import preset_path
from hexadyn.identification.rig_file import updated_rig_text


def test_two_body_values_replace_their_keys_and_keep_the_comments(tmp_path):
    src = preset_path("yildiz2012_twobody")
    model = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    par = model.legs.parameters()
    par.update(cyl_mass=np.full(6, 0.5), pis_com=np.full(6, 0.11))
    fitted = model.with_legs(hd.TwoBodyLegs(**par)).with_params(Kt=10.6)
    text = updated_rig_text(src, ["cyl_mass", "pis_com", "Kt"], fitted)
    old = src.read_text().splitlines()
    new = text.splitlines()
    changed = [b for a, b in zip(old, new, strict=True) if a != b]
    assert [c.split("=")[0].strip() for c in changed] == ["Kt", "cyl_mass", "pis_com"]
    assert "# kg, motor body m_d (Table 2)" in text  # the inline comment stays
    p = tmp_path / "tb.toml"
    p.write_text(text)
    back = hd.BondGraphModel(hd.Platform.from_toml(p))
    assert np.array_equal(back.kernel_data, fitted.kernel_data)


def test_a_missing_key_is_added_and_a_full_inertia_written_as_a_matrix(tmp_path):
    src = tmp_path / "bare.toml"
    text = preset_path("yildiz2012_damped").read_text().replace("R_theta = 1.7188733853924696", "")
    src.write_text(text.replace("I_b = 0.00593", "#I_b removed"))
    model = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    I_P = np.array([[0.0186, 1e-4, 0.0], [1e-4, 0.0185, 0.0], [0.0, 0.0, 0.0093]])
    fitted = model.with_params(I_b=0.0061, I_P=I_P)
    out = updated_rig_text(src, ["I_b", "I_xy"], fitted)
    p = tmp_path / "out.toml"
    p.write_text(out)
    data = read_toml(p)
    assert data["model"]["I_b"] == 0.0061 and np.array_equal(data["model"]["I_P"], I_P)
    assert "R_theta" not in data["model"]  # only the estimated keys are touched


def test_unreadable_files_are_one_line_errors(tmp_path):
    model = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    with pytest.raises(hd.ConfigError, match="cannot read rig file"):
        updated_rig_text(tmp_path / "nope.toml", ["m_p"], model)
    bad = tmp_path / "bad.toml"
    bad.write_text("[model\nm_p = 1")
    with pytest.raises(hd.ConfigError, match="not valid TOML"):
        updated_rig_text(bad, ["m_p"], model)
