"""What ``hexadyn info`` derives (hexadyn.analysis.rig_summary)."""

from __future__ import annotations

import numpy as np

import hexadyn as hd
from hexadyn.analysis.rig_summary import rig_summary


def test_summary_of_the_papers_rig():
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    text = rig_summary(model)
    assert "holding voltages      +3.357 +3.357" in text
    assert "home leg lengths (m):  0.39658" in text and "stroke margins (m):    0.04658" in text
    ea = hd.eigen_analysis(model, model.platform.home)
    f = np.sort(np.abs(ea.mechanical_eigenvalues)) / (2 * np.pi)
    assert f"{f[0]:.4g} Hz" in text  # the slowest mode of Φ, from the eigen-analysis
    assert "saddle" in text


def test_summary_with_payload_tilt_and_limits(tmp_path):
    plat = hd.preset("yildiz2012").replace(com=[0.0, 0.0, 0.01])
    model = hd.BondGraphModel(plat, gravity=[0.0, 9.81 * np.sin(0.1), -9.81 * np.cos(0.1)])
    model = model.with_payload(hd.Payload(0.2, [0.0, 0.0, 0.05]))
    text = rig_summary(model)
    assert "(platform 1.387 kg + payload 0.2 kg)" in text and "5.73 deg from -z" in text
    plat = model.platform.replace(
        params={**model.platform.params, "actuator": {"force_max": np.full(6, 10.0)}}
    )
    F = hd.BondGraphModel(plat).holding_forces(plat.home)
    assert f"({100 * np.abs(F).max() / 10:.1f} % of the limit 10 N)" in rig_summary(
        hd.BondGraphModel(plat)
    )


def test_summary_without_motor():
    plat = hd.preset("yildiz2012_twobody")
    model = hd.BondGraphModel(plat, La=None, Ra=None, Kt=None)
    text = rig_summary(model)
    assert "force mode" in text and "no motor constants" in text and "holding forces" in text
