"""The papers' Table 1 ([Y12] Table 1; docs/model.md §11.1, §13 item 19) and the model's
roots beside it (hexadyn.analysis.table1).

Reference values: the papers' Table 1 and an independent reference implementation of
`yildiz2012` (the full table below, 2 decimals / 1 decimal).
"""

from __future__ import annotations

import csv

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.analysis import table1 as t1
from reference.phi_numpy import phi_matrices as reference_phi


@pytest.fixture(scope="module")
def comparison(model):
    return t1.table1_comparison(model)


REF_MECH = {
    "P1": [-2.64, -2.75, -12.42, -26.67, -26.80, -29.91],
    "P2": [-2.66, -2.73, -12.43, -26.35, -27.11, -29.91],
    "P3": [-2.68, -2.71, -12.43, -26.20, -27.27, -29.91],
    "P5": [-2.28, -2.28, -11.14, -27.40, -27.40, -30.62],
    "P6": [-3.37, -3.37, -14.90, -25.72, -25.72, -28.62],
    "P7": [-2.37, -2.40, -11.45, -26.96, -27.48, -30.44],
    "P8": [-2.36, -2.41, -11.45, -27.11, -27.33, -30.44],
    "P11": [-3.10, -3.15, -13.97, -25.74, -26.41, -29.10],
    "P12": [-3.09, -3.17, -13.97, -25.94, -26.22, -29.10],
}
REF_ELEC = {
    "P1": [-6636.9, -6640.0, -6640.1, -6654.3, -6663.9, -6664.0],
    "P5": [-6636.2, -6639.4, -6639.4, -6655.6, -6664.4, -6664.4],
    "P6": [-6638.2, -6641.1, -6641.1, -6651.8, -6663.3, -6663.3],
    "P11": [-6637.7, -6640.4, -6641.0, -6652.8, -6663.5, -6663.6],
}
REF_FULL_TOP4 = {
    "P1": [4.49, 4.42, 2.92, 0.14],
    "P5": [4.38, 4.38, 3.12, 0.08],
    "P6": [4.42, 4.42, 2.52, 0.19],
    "P7": [4.42, 4.40, 3.07, 0.09],
    "P11": [4.47, 4.43, 2.68, 0.16],
    "P12": [4.48, 4.42, 2.68, 0.16],
}


def test_table1_points_geometry():
    P = hd.table1_points()
    assert P.shape == (14, 3)
    np.testing.assert_array_equal(P[4], [0.0, 0.0, 0.45])
    np.testing.assert_array_equal(P[10], [0.025, 0.025, 0.365])
    r = np.linalg.norm(P - [0.0, 0.0, 0.4], axis=1)
    np.testing.assert_allclose(r[:6], 0.05, atol=1e-15)  # P1–P6 on the 50 mm sphere
    np.testing.assert_allclose(r[6:], 0.0497, atol=1e-4)  # P7–P14 at 49.7 mm
    rows = t1.table1_rows()
    assert [r.name for r in rows] == list(t1.TABLE1_NAMES)
    # the paper's mirror symmetry y -> -y: P7 = P10, P8 = P9, P11 = P14, P12 = P13
    for a, b in ((7, 10), (8, 9), (11, 14), (12, 13)):
        assert rows[a - 1].mechanical == rows[b - 1].mechanical
        np.testing.assert_allclose(P[a - 1] * [1, -1, 1], P[b - 1])
    assert sum(r.electrical is not None for r in rows) == 7
    np.testing.assert_array_equal(t1.table1_poses().position, P)


def test_table1_twelve_real_eigenvalues(model):
    """12 real eigenvalues counted with multiplicity (exact doublets at P5, P6), in the
    numpy reference Φ too."""
    raw = np.linalg.eigvals(reference_phi(model, t1.table1_poses()))
    assert np.all(np.abs(raw.imag) <= 1e-9 * np.abs(raw))
    scan = hd.stability_scan(model, hd.table1_points())
    assert scan.all_real.all() and scan.stable.all()
    # clusters: six electrical near -Ra/La, six mechanical
    assert np.all(np.abs(scan.electrical_eigenvalues + 6666.67) < 40)
    assert np.all(scan.mechanical_eigenvalues.real > -40)


def test_table1_mechanical_against_paper(comparison):
    lr = comparison.log_ratio
    assert lr.shape == (14, 6)
    assert np.abs(lr).max() <= 0.08, np.abs(lr).max()
    assert comparison.rms_log_ratio <= 0.035, comparison.rms_log_ratio
    # and not trivially: a 10 % error in every root would fail the rms criterion
    assert np.sqrt(np.mean((lr + np.log(1.1)) ** 2)) > 0.035
    assert comparison.max_abs_log_ratio == pytest.approx(0.0692, abs=1e-4)
    assert comparison.rms_log_ratio == pytest.approx(0.0320, abs=1e-4)


def test_table1_electrical_against_paper(comparison):
    err = comparison.electrical_rel_error()
    assert err.count() == 42
    assert float(err.max()) <= 0.01
    assert float(err.max()) <= 5e-4  # in fact far better than the 1 % criterion


def test_table1_against_reference_implementation(comparison):
    names = list(t1.TABLE1_NAMES)
    for nm, ref in REF_MECH.items():
        np.testing.assert_allclose(comparison.mechanical[names.index(nm)], ref, atol=0.0051)
    for nm, ref in REF_ELEC.items():
        np.testing.assert_allclose(comparison.electrical[names.index(nm)], ref, atol=0.051)
    fev = comparison.scan.full_eigenvalues
    for nm, ref in REF_FULL_TOP4.items():
        np.testing.assert_allclose(fev[names.index(nm), :4].real, ref, atol=0.0051)


def test_table1_outputs(comparison, tmp_path):
    text = comparison.table()
    assert "P14" in text and "saddle" in text and "rms log" in text
    path = comparison.to_csv(tmp_path / "t1.csv")
    rows = list(csv.DictReader(path.open()))
    assert len(rows) == 14 * 12
    mech = [r for r in rows if r["cluster"] == "mechanical"]
    lr = np.array([float(r["log_ratio"]) for r in mech])
    np.testing.assert_allclose(lr, comparison.log_ratio.ravel(), atol=1e-6)
