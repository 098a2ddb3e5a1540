"""Parameters: names, units and ranges (hexadyn.parameters), ModelParams, the kernels' packed
data layout (hexadyn.dynamics.params) and how a model takes its parameters."""

from __future__ import annotations

import doctest

import numpy as np
import pytest

import hexadyn as hd
from hexadyn import parameters
from hexadyn.dynamics import params as kp
from hexadyn.dynamics.params import ModelParams, pack
from hexadyn.errors import ParameterError


def test_names_units_and_ranges_cover_every_parameter():
    assert set(parameters.PARAM_UNITS) == set(parameters.PARAM_NAMES)
    ranged = set(parameters.POSITIVE) | set(parameters.NONNEGATIVE) | set(parameters.UNIT_INTERVAL)
    assert ranged | {"I_P"} == set(parameters.PARAM_NAMES)
    assert set(parameters.TWO_BODY_UNITS) == set(parameters.PARAMETER_NAMES) | set(
        parameters.LENGTH_NAMES
    )
    assert set(parameters.TOML_KINDS) == {
        *parameters.PARAMETER_NAMES,
        *parameters.LENGTH_NAMES,
        "spin",
        "ujoint_axis",
    }
    # the fields of ModelParams are the [model] names, in order
    import dataclasses

    assert tuple(f.name for f in dataclasses.fields(ModelParams)) == parameters.PARAM_NAMES


def test_check_values_validates_partial_tables():
    parameters.check_values({"m_p": 1.0, "c_g": 0.0, "I_P": [1e-3, 1e-3, 2e-3]})
    for table, word in [
        ({"m_p": 0.0}, "m_p = 0 kg must be > 0"),
        ({"R_L": -1.0}, "R_L = -1 N s/m must be >= 0"),
        ({"c_g": 1.5}, r"c_g = 1.5 must lie in \[0, 1\]"),
        ({"I_P": [1, -1, 1]}, "not positive definite"),
        ({"mass": 1.0}, "unknown model parameter"),
        ({"La": "x"}, "not a number"),
    ]:
        with pytest.raises(ParameterError, match=word):
            parameters.check_values(table)


def test_parameters_module_needs_no_dynamics():
    """hexadyn.parameters imports nothing of hexadyn but the errors (the TOML reader uses it)."""
    import ast
    from pathlib import Path

    tree = ast.parse(Path(parameters.__file__).read_text(encoding="utf-8"))
    mods = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert {m for m in mods if m and m.startswith("hexadyn")} == {"hexadyn.errors"}


def test_pack_lays_out_points_parameters_and_leg_table():
    model = hd.BondGraphModel(hd.preset("yildiz2012_damped"))
    p, plat = model.params, model.platform
    data = pack(plat.base_points, plat.platform_points, p)
    assert data.shape == (kp.N_DATA,) and data.flags.c_contiguous
    np.testing.assert_array_equal(data[kp.DATA_BASE : kp.DATA_PLATFORM], plat.base_points.ravel())
    np.testing.assert_array_equal(
        data[kp.DATA_PLATFORM : kp.DATA_PRM], plat.platform_points.ravel()
    )
    prm = data[kp.DATA_PRM :]
    for name, slot in kp.PRM_SLOTS.items():
        if name == "I_P":
            np.testing.assert_array_equal(prm[slot : slot + 9], p.I_P.ravel())
        else:
            assert prm[slot] == getattr(p, name), name
    assert set(kp.PRM_SLOTS) == set(parameters.PARAM_NAMES)
    np.testing.assert_array_equal(model.kernel_data, data)
    # two-body legs: the leg table follows prm
    two = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    d2 = two.kernel_data
    assert d2.shape == (kp.N_DATA + 6 * kp.N_LEG,)
    table = d2[kp.DATA_LEGS :].reshape(6, kp.N_LEG)
    np.testing.assert_array_equal(table, two.legs.leg_table())
    par = two.legs.parameters()
    np.testing.assert_allclose(table[:, kp.LEG_MASS], par["cyl_mass"] + par["pis_mass"])
    np.testing.assert_allclose(table[:, kp.LEG_E1 : kp.LEG_E1 + 3], two.legs.ujoint_axis)
    b, pp, prm2 = two.kernel_args
    assert prm2.shape == (kp.N_PRM + 6 * kp.N_LEG,) and b.shape == pp.shape == (6, 3)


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


def test_bad_params(damped):
    plat = damped.platform
    for kw, word in [
        ({"m_p": 0.0}, "m_p"),
        ({"La": -1.0}, "La"),
        ({"Ra": 0.0}, "Ra"),
        ({"Kt": 0.0}, "Kt"),
        ({"m_u": -0.1}, "m_u"),
        ({"I_b": -1e-3}, "I_b"),
        ({"m_g": -1.0}, "m_g"),
        ({"R_L": -1.0}, "R_L"),
        ({"R_theta": -1.0}, "R_theta"),
        ({"c_g": 1.5}, "c_g"),
        ({"m_p": float("nan")}, "m_p"),
        ({"I_P": [0.01, -0.01, 0.01]}, "I_P"),
        ({"I_P": [[0.01, 0.002, 0], [0, 0.01, 0], [0, 0, 0.01]]}, "symmetric"),
        ({"I_P": [0.01, 0.01]}, "I_P"),
        ({"mass": 1.0}, "mass"),
    ]:
        with pytest.raises(hd.ParameterError, match=word):
            hd.BondGraphModel(plat, **kw)
    with pytest.raises(hd.ParameterError, match="La"):
        damped.with_params(La=0.0)
    with pytest.raises(hd.ParameterError, match="unknown"):
        damped.params.replace(mass=1.0)
    # zero masses are legal (the massless-leg limit)
    hd.BondGraphModel(plat, m_u=0.0, I_b=0.0, m_g=0.0, R_L=0.0, R_theta=0.0, c_g=0.0)
    # a platform without a [model] table: names the missing keys
    bare = plat.replace(params={})
    with pytest.raises(hd.ParameterError, match="missing"):
        hd.BondGraphModel(bare)


def test_as_dict_and_repr_round_trip(model):
    d = model.params.as_dict()
    assert list(d) == list(parameters.PARAM_NAMES)
    assert ModelParams(**d).as_dict().keys() == d.keys()
    assert "m_p=" in repr(model.params)


@pytest.mark.parametrize("mod", [parameters, kp])
def test_doctests(mod):
    res = doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS)
    assert res.failed == 0
