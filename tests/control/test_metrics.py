"""Tracking results and their metrics (hexadyn.control.metrics)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.control.metrics import StewartTracking, TrackingResult, tracking_metrics
from hexadyn.tables import read_csv_columns


def test_rms_max_and_settling_time():
    t = np.linspace(0.0, 2.0, 201)
    e = np.c_[np.exp(-5 * t) * 0.1, np.full(t.size, 2e-3), np.zeros(t.size)]
    m = tracking_metrics(t, e, ["a", "b", "c"], t_from=1.0, bands=1e-3)
    late = e[t >= 1.0, 0]
    assert m["a"]["rms"] == pytest.approx(np.sqrt(np.mean(late**2)))
    assert m["a"]["max"] == pytest.approx(late.max())
    # settle: the sample after the last exit from the band, |0.1 e^{−5t}| = 1e-3 at t = 0.921
    assert m["a"]["settle"] == pytest.approx(0.93, abs=1e-12)
    assert np.isnan(m["b"]["settle"])  # never inside
    assert m["c"]["settle"] == 0.0
    with pytest.raises(hd.ParameterError, match="no samples after"):
        tracking_metrics(t, e, ["a", "b", "c"], t_from=5.0)


def _result(**kw):
    t = np.linspace(0.0, 1.0, 11)
    q = np.c_[t, 2 * t]
    return TrackingResult(
        t, q, q + 1e-3, np.c_[np.sin(t), np.cos(t)], ("x", "y"), ("m", "m"), ("F1", "F2"), **kw
    )


def test_tracking_result_summary_and_csv(tmp_path):
    r = _result(status="stopped", message="stop condition reached at t = 1 s")
    np.testing.assert_allclose(r.error, 1e-3)
    s = r.summary()
    assert "RMS error" in s and "peak |input| = 1 N" in s and "run stopped" in s
    r.to_csv(tmp_path / "run.csv")
    a = read_csv_columns(tmp_path / "run.csv", ["t", "x", "y_des", "e_x", "F2"])
    np.testing.assert_array_equal(a[:, 0], r.t)
    np.testing.assert_array_equal(a[:, 2], r.q_des[:, 1])
    np.testing.assert_array_equal(a[:, 3], r.error[:, 0])
    np.testing.assert_array_equal(a[:, 4], r.u[:, 1])


def test_stewart_tracking_saturation_energy_and_peak():
    t = np.array([0.0, 1.0, 2.0, 3.0])
    x = np.zeros((4, 19))
    x[:, 13:] = 2.0  # 2 A in every leg
    u = np.full((4, 6), 5.0)
    u_raw = u.copy()
    u_raw[1, 0] = 12.0  # saturated over [1, 2)
    r = StewartTracking(
        t, np.zeros((4, 6)), np.zeros((4, 6)), u, tuple("abcdef"), ("m",) * 6,
        tuple(f"V{i}" for i in range(1, 7)), "V", x=x, u_raw=u_raw, v_limit=10.0,
    )  # fmt: skip
    np.testing.assert_array_equal(r.saturated, [False, True, False, False])
    assert r.saturation_fraction == pytest.approx(1 / 3)
    assert r.energy_used == pytest.approx(6 * 5.0 * 2.0 * 3.0)  # Σ V i over 3 s
    assert r.peak_voltage == 5.0
    rep = r.report(0.0)
    assert rep["saturation_fraction"] == r.saturation_fraction and rep["status"] == "completed"
    assert "first at t = 1 s" in r.summary(0.0) and "±10 V" in r.summary(0.0)
    unlimited = StewartTracking(**{**r.__dict__, "v_limit": None})
    assert not unlimited.saturated.any() and "voltage limit: none" in unlimited.summary(0.0)


def test_summary_and_report_use_the_band_they_print():
    """The settling band of summary() is the run's own (info["bands"]), named in the table,
    and the same as report()'s; a result without one uses DEFAULT_BAND (1 mm / 1 mrad)."""
    from hexadyn.control.metrics import DEFAULT_BAND, StewartTracking, TrackingResult

    t = np.linspace(0.0, 2.0, 201)
    e = 0.1 * np.exp(-5 * t)[:, None] * np.ones((1, 2))
    kw = dict(t=t, q=-e, q_des=np.zeros_like(e), u=np.zeros((t.size, 6)), labels=("x", "y"),
              units=("m", "m"), input_labels=tuple(f"V{i}" for i in range(1, 7)))  # fmt: skip
    res = StewartTracking(**kw, info={"bands": 1e-4}, x=np.zeros((t.size, 19)))
    # |0.1 e^{-5t}| = 1e-4 at t = 1.38 s, = 1e-3 at t = 0.92 s
    settle = res.report(0.0)["errors"]["x"]["settle"]
    assert settle == pytest.approx(1.39, abs=1e-12)
    text = res.summary(0.0)
    assert "last exit from a 0.1 mm / 0.1 mrad band" in text
    row = next(ln for ln in text.splitlines() if ln.split()[0] == "x")
    assert float(row.split()[-1]) == pytest.approx(settle, abs=1e-3)
    plain = TrackingResult(**kw)
    assert plain.bands == DEFAULT_BAND == 1e-3
    assert "last exit from a 1 mm / 1 mrad band" in plain.summary(0.0)
    assert plain.metrics(0.0)["x"]["settle"] == pytest.approx(0.93, abs=1e-12)
