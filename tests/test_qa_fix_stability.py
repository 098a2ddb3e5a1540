"""QA-audit fixes in hexadyn.stability and ``hexadyn eig`` (one test per finding)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.errors import KinematicsError, ParameterError


@pytest.fixture(scope="module")
def model():
    return hd.BondGraphModel(hd.preset("yildiz2012"))


def test_specific_error_classes_same_messages(model):
    with pytest.raises(ParameterError, match="expected a dynamic model such as hd.BondGraphModel"):
        hd.eigen_analysis(object(), [0, 0, 0.4])
    with pytest.raises(ParameterError, match="chunk must be >= 1, got 0"):
        hd.stability_scan(model, model.platform.home, chunk=0)
    with pytest.raises(ParameterError, match="grid axis z must be a non-empty 1-D array"):
        hd.stability_grid(model, z=[np.nan])
    scan = hd.stability_scan(model, model.platform.home)
    with pytest.raises(ParameterError, match="full=True"):
        _ = scan.open_loop_stable
    with pytest.raises(ParameterError, match="unknown scan quantity 'nope'"):
        scan.quantity("nope")
    with pytest.raises(ParameterError, match="grid_values needs a grid scan"):
        scan.grid_values("max_real_part")
    assert issubclass(KinematicsError, hd.HexadynError)
