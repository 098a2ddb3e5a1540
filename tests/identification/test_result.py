"""The result's table, plot and the updated rig file (written, read back, same model)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.geometry.files import read_toml
from hexadyn.geometry.presets import preset_path
from hexadyn.identification.result import toml_text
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


def test_two_body_rig_file_keeps_its_leg_table(result, tmp_path):
    res, _ = result
    src = preset_path("yildiz2012_twobody")
    text = toml_text(read_toml(src))
    p = tmp_path / "copy.toml"
    p.write_text(text)
    assert read_toml(p) == read_toml(src)


def test_table_and_plot(result, tmp_path):
    res, truth = result
    df = res.to_pandas()
    assert df.loc["m_p", "unit"] == "kg" and df.loc["I_zz", "identifiable"]
    assert df.loc["m_p", "low_95"] < df.loc["m_p", "estimate"] < df.loc["m_p", "high_95"]
    assert "m_p" in res.summary()
    fig = res.plot()
    fig.savefig(tmp_path / "id.png")
    assert (tmp_path / "id.png").stat().st_size > 10_000
