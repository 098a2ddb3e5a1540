"""hd.dexterity_map: cond K^L against numpy's condition number of the platform's Jacobian,
the Hadamard ratio against its definition."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.design.dexterity import dexterity_map
from hexadyn.errors import ParameterError


@pytest.mark.pure_python
@pytest.mark.parametrize("name", ["yildiz2012", "liu2012"])
def test_measures_match_definitions(name, tmp_path):
    plat = hd.preset(name)
    bounds = None if plat.stroke is not None else ((-0.03, 0.03), (-0.03, 0.03))
    d = dexterity_map(plat, resolution=15, bounds=bounds)
    assert d.inside.any()
    for i, j in np.argwhere(d.inside)[:: max(1, d.inside.sum() // 10)]:
        t = np.array([d.u[i], d.v[j], d.offset])
        K = plat.jacobian(hd.Pose(t, d.rotation))
        assert d.condition[i, j] == pytest.approx(np.linalg.cond(K), rel=1e-10)
        ratio = abs(np.linalg.det(K)) / np.prod(np.linalg.norm(K, axis=1))
        assert d.hadamard[i, j] == pytest.approx(ratio, rel=1e-10)
    assert np.all(d.singularity_margin[d.inside] > 0)
    assert len(d.to_pandas()) == 15 * 15
    d.plot().savefig(tmp_path / "dex.png")


def test_bad_plane():
    with pytest.raises(ParameterError, match="plane 'xw'"):
        dexterity_map(hd.preset("yildiz2012"), plane="xw")
