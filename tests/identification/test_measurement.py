"""Measured runs: construction checks, the CSV layouts (hexadyn simulate's included), flags."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.identification.measurement import as_measurement


def _arrays(n=50):
    t = np.arange(n) * 1e-3
    L = np.full((n, 6), 0.4) + 1e-3 * np.sin(t)[:, None]
    V = np.full((n, 6), 3.0) + np.cos(7 * t)[:, None]
    i = np.full((n, 6), 0.3)
    return t, L, V, i


def test_csv_round_trip(tmp_path):
    t, L, V, i = _arrays()
    m = hd.Measurement(t, L, voltages=V, currents=i)
    back = as_measurement(m.to_csv(tmp_path / "run.csv"))
    assert back.mode == "voltage" and back.currents is not None
    assert np.array_equal(back.leg_lengths, L) and np.array_equal(back.voltages, V)
    f = hd.Measurement(t, L, forces=V)
    back = hd.Measurement.from_csv(f.to_csv(tmp_path / "force.csv"))
    assert back.mode == "force" and back.currents is None


def test_simulate_csv_is_a_measurement(tmp_path):
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    res = hd.simulate(model, model.state(model.platform.home), hd.scenario(1).voltages, 0.05,
                      t_eval=np.arange(51) * 1e-3)  # fmt: skip
    m = hd.Measurement.from_csv(res.to_csv(tmp_path / "sim.csv"))
    assert m.mode == "voltage"  # V and F columns: the voltages are the input
    assert np.allclose(m.leg_lengths, res.leg_lengths, rtol=0, atol=0)
    assert np.allclose(m.currents, res.currents, rtol=0, atol=0)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"voltages": None}, "exactly one"),
        ({"forces": np.zeros((50, 6))}, "exactly one"),
        ({"currents": np.zeros((49, 6))}, r"shape \(50, 6\)"),
    ],
)
def test_bad_measurements_are_refused(kw, match):
    t, L, V, i = _arrays()
    args = {"voltages": V, "currents": i} | kw
    with pytest.raises(hd.StateError, match=match):
        hd.Measurement(t, L, **args)


def test_times_and_files_are_checked(tmp_path):
    t, L, V, _ = _arrays()
    t2 = t.copy()
    t2[10] = t2[9]
    with pytest.raises(hd.StateError, match="increase strictly"):
        hd.Measurement(t2, L, voltages=V)
    L2 = L.copy()
    L2[3, 2] = np.nan
    with pytest.raises(hd.StateError, match="not finite"):
        hd.Measurement(t, L2, voltages=V)
    p = tmp_path / "bad.csv"
    p.write_text("t,L1,L2,L3,L4,L5,L6\n0,1,1,1,1,1,1\n")
    with pytest.raises(hd.StateError, match="V1..V6 or F1..F6"):
        hd.Measurement.from_csv(p)
    with pytest.raises(hd.StateError, match="cannot read"):
        hd.Measurement.from_csv(tmp_path / "missing.csv")


def test_flags_name_the_stroke_and_the_saturation():
    t, L, V, _ = _arrays(100)
    L = L.copy()
    L[40:45, 2] = 0.46
    V = V.copy()
    V[60:70, 4] = 10.0
    flags = hd.Measurement(t, L, voltages=V).flags(np.tile([0.35, 0.45], (6, 1)))
    assert any("leg 3 leaves its stroke" in f and "5 samples" in f for f in flags)
    assert any("leg 5" in f and "saturated" in f for f in flags)
    assert hd.Measurement(*_arrays(100)[:2], voltages=_arrays(100)[2]).flags(None) == []
