"""The result's table, plot and the updated rig file (written, read back, same model)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.geometry.files import read_toml
from hexadyn.geometry.presets import preset_path
from reference.synthetic_runs import start_model, synthetic_run


@pytest.fixture(scope="module")
def result():
    run, truth = synthetic_run(0.8, model=start_model().with_params(m_p=1.52, I_b=0.0066))
    return hd.identify(start_model(), run, ["m_p", "I_b", "I_zz"], method="inverse-dynamics"), truth


def test_written_rig_file_reads_back_to_the_fitted_model(result, tmp_path):
    res, _ = result
    path = res.write_toml(tmp_path / "rig.toml", preset_path("yildiz2012_damped"))
    plat = hd.Platform.from_toml(path)
    back = hd.BondGraphModel(plat)
    assert back.params.m_p == res.estimates["m_p"] and back.params.I_b == res.estimates["I_b"]
    assert back.params.I_P[2, 2] == res.estimates["I_zz"]
    assert np.array_equal(back.kernel_data, res.model.kernel_data)
    orig = read_toml(preset_path("yildiz2012_damped"))
    assert read_toml(path)["geometry"] == orig["geometry"]
    with pytest.raises(hd.ConfigError, match="exists"):
        res.write_toml(path, preset_path("yildiz2012_damped"))
    res.write_toml(path, preset_path("yildiz2012_damped"), overwrite=True)


RIG_WITH_COMMENTS = """# a rig of our lab
version = 1
name = "lab"   # the name

[geometry]
legs = "ups"
base_radius = 0.175          # m
platform_radius = 0.150      # m
base_pair_centres_deg = [0.0, 120.0, 240.0]
base_pair_chord = 0.040
platform_angles_deg = [300.0, 60.0, 60.0, 180.0, 180.0, 300.0]
base_z = 0.032
platform_z = 0.0

[stroke]
min = 0.350
max = 0.450

[home]
position = [0.0, 0.0, 0.400]
angles_deg = [0.0, 0.0, 0.0]

[model]
m_p = 1.387                  # kg, datasheet
I_P = [0.01856, 0.01856, 0.00934]
I_b = 0.00593                # kg m^2, a guess
R_L = 0.0571
Ra = 10.0
Kt = 11.0

[limits.extra]               # a nested table this writer does not know
note = "kept"
"""


def test_only_the_estimated_values_change_comments_and_tables_are_kept(result, tmp_path):
    res, _ = result
    src = tmp_path / "lab.toml"
    src.write_text(RIG_WITH_COMMENTS)
    out = res.write_toml(tmp_path / "lab_identified.toml", src)
    text = out.read_text()
    old_lines, new_lines = RIG_WITH_COMMENTS.splitlines(), text.splitlines()
    assert len(old_lines) == len(new_lines)
    changed = [(a, b) for a, b in zip(old_lines, new_lines, strict=True) if a != b]
    keys = sorted(b.split("=")[0].strip() for _, b in changed)
    assert keys == ["I_P", "I_b", "m_p"]  # I_zz lives in I_P
    assert "# kg, datasheet" in text and "# kg m^2, a guess" in text and "[limits.extra]" in text
    data = read_toml(out)
    assert data["model"]["m_p"] == res.estimates["m_p"]
    assert data["model"]["I_P"][2] == res.estimates["I_zz"]  # still three principal values
    assert data["limits"]["extra"] == {"note": "kept"}


def test_the_com_goes_to_geometry_of_a_version_2_file(tmp_path):
    truth = start_model()
    truth = hd.BondGraphModel(truth.platform.replace(com=np.array([0.004, -0.003, 0.01])))
    run, _ = synthetic_run(0.5, model=truth)
    res = hd.identify(start_model(), run, ["c_x", "c_y", "c_z"], method="inverse-dynamics")
    path = res.write_toml(tmp_path / "com.toml", preset_path("yildiz2012_damped"))
    data = read_toml(path)
    assert data["version"] == 2 and data["geometry"]["com"] == list(res.model.platform.com)
    back = hd.BondGraphModel(hd.Platform.from_toml(path))
    assert np.array_equal(back.kernel_data, res.model.kernel_data)
    assert "# m, r_b (Table 2)" in path.read_text()


def test_table_and_plot(result, tmp_path):
    res, truth = result
    df = res.to_pandas()
    assert df.loc["m_p", "unit"] == "kg" and df.loc["I_zz", "identifiable"]
    assert df.loc["m_p", "low_95"] < df.loc["m_p", "estimate"] < df.loc["m_p", "high_95"]
    assert "m_p" in res.summary()
    fig = res.plot()
    fig.savefig(tmp_path / "id.png")
    assert (tmp_path / "id.png").stat().st_size > 10_000
