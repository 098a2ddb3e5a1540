"""QA: ``BondGraphModel.from_params`` with a mapping instead of ModelParams gives a
ParameterError saying what to pass (was AttributeError: 'dict' object has no attribute)."""

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.errors import ParameterError


def test_from_params_rejects_mapping():
    plat = hd.preset("yildiz2012")
    with pytest.raises(ParameterError, match="params must be a ModelParams, got dict"):
        hd.BondGraphModel.from_params(plat, {"Ra": 10.0})


def test_from_params_accepts_model_params():
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    again = hd.BondGraphModel.from_params(model.platform, model.params.replace(Ra=12.0))
    assert again.params.Ra == 12.0
    home = model.platform.home
    # V_hold = Ra i_hold (at rest): scales with Ra at equal currents
    ratio = again.holding_voltages(home) / model.holding_voltages(home)
    assert np.allclose(ratio, 1.2, rtol=1e-12)


def test_missing_parameters_name_the_platform():
    plat = hd.preset("yildiz2012")
    bare = hd.Platform.from_points(plat.base_points, plat.platform_points, home=plat.home)
    with pytest.raises(ParameterError, match=r"platform '.*': model parameter\(s\) \['m_p'"):
        hd.BondGraphModel(bare)
    with pytest.raises(ParameterError, match="platform 'yildiz2012': model parameter m_p = -1"):
        hd.BondGraphModel(plat, m_p=-1.0)
