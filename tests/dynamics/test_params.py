"""Parameters: names, units and ranges (hexadyn.parameters), ModelParams, the kernels' packed
data layout (hexadyn.dynamics.params) and how a model takes its parameters."""

from __future__ import annotations

import doctest
import re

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
    assert ranged | {"I_P", "gravity"} == set(parameters.PARAM_NAMES)
    assert set(parameters.PARAM_RANGES) == set(parameters.PARAM_NAMES)
    assert set(parameters.TWO_BODY_RANGES) == set(parameters.TWO_BODY_UNITS)
    for lo, hi in (*parameters.PARAM_RANGES.values(), *parameters.TWO_BODY_RANGES.values()):
        assert np.isfinite(lo) and np.isfinite(hi) and lo < hi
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
        elif name == "gravity":
            np.testing.assert_array_equal(prm[slot : slot + 3], [0.0, 0.0, -p.g])
        else:
            assert prm[slot] == getattr(p, name), name
    assert set(kp.PRM_SLOTS) == set(parameters.PARAM_NAMES) - {"g"}  # g = |gravity|
    np.testing.assert_array_equal(prm[kp.COM : kp.COM + 3], plat.com)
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
    with pytest.raises(ParameterError, match=r"platform '.*': model parameter\(s\) m_p \(kg;"):
        hd.BondGraphModel(bare)
    # the papers' legs need m_u, I_b, m_g, c_g; two-body legs do not; force mode needs no
    # motor constants, voltage mode names them with unit and typical range
    table = dict(plat.params["model"])
    for k in ("m_u", "I_b", "m_g", "c_g", "La", "Ra", "Kt"):
        del table[k]
    two = hd.preset("yildiz2012_twobody")
    bare = plat.replace(params={"model": table})
    with pytest.raises(ParameterError, match=r"model parameter\(s\) m_u \(kg; typical"):
        hd.BondGraphModel(bare)
    m = hd.BondGraphModel(bare.replace(params={**two.params, "model": table}))
    F = m.holding_forces(plat.home)
    assert np.all(F > 0) and np.all(m.state(plat.home)[13:] == 0.0)
    assert np.all(np.isfinite(m.rhs_force(0.0, m.state(plat.home), F)))
    for call in (
        lambda: m.holding_voltages(plat.home),
        lambda: m.rhs(0.0, m.state(plat.home), np.zeros(6)),
        lambda: m.state_matrix(plat.home),
        lambda: hd.simulate(m, m.state(plat.home), np.zeros(6), 0.1),
        lambda: m.rhs_batch(np.array([m.state(plat.home)]), np.zeros(6)),
        lambda: m.energy_power_batch(np.array([m.state(plat.home)]), np.zeros(6)),
    ):
        with pytest.raises(ParameterError, match=r"La \(H; typical .*Kt \(N/A; typical"):
            call()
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


#: (name, a value just too small, a value too large, the too-small value as printed):
#: every [model] parameter has a lower and an upper physical bound (hexadyn.parameters)
OUT_OF_RANGE = [
    ("m_p", 1e-300, 1e300, "m_p = 1e-300 kg is outside its physical range [1e-06, 100000] kg"),
    ("I_P", [1e-300, 0.02, 0.02], [1e300, 1e300, 1e300], "I_P principal moment = 1e-300"),
    ("m_u", -1e-9, 2e5, "m_u = -1e-09 kg must be >= 0 (physical range [0, 100000] kg)"),
    ("I_b", -1e-9, 2e6, "I_b = -1e-09 kg m^2 must be >= 0"),
    ("m_g", -1e-9, 2e5, "m_g = -1e-09 kg must be >= 0"),
    ("c_g", -1e-9, 1.0 + 1e-9, "c_g = -1e-09 must lie in [0, 1]"),
    ("R_L", -1e-9, 2e7, "R_L = -1e-09 N s/m must be >= 0"),
    ("R_theta", -1e-9, 2e5, "R_theta = -1e-09 N m s/rad must be >= 0"),
    ("La", 1e-300, 11.0, "La = 1e-300 H is outside its physical range [1e-07, 10] H"),
    ("Ra", 1e-5, 2e4, "Ra = 1e-05 ohm is outside its physical range [0.0001, 10000] ohm"),
    ("Kt", 1e-5, 1e300, "Kt = 1e-05 N/A is outside its physical range [0.0001, 100000] N/A"),
    ("g", -1e-9, 1e300, "g = -1e-09 m/s^2 must be >= 0 (physical range [0, 100] m/s^2)"),
    ("gravity", [0.0, 0.0], [0.0, 0.0, -101.0], "gravity must be three finite numbers"),
]

#: the upper-bound messages of the same values
TOO_LARGE_TEXT = {
    "m_p": "m_p = 1e+300 kg is outside its physical range [1e-06, 100000] kg",
    "I_P": "I_P principal moment = 1e+300 kg m^2 is outside its physical range [1e-12, 1e+06]",
    "m_u": "m_u = 200000 kg is outside its physical range [0, 100000] kg",
    "I_b": "I_b = 2e+06 kg m^2 is outside its physical range [0, 1e+06] kg m^2",
    "m_g": "m_g = 200000 kg is outside its physical range [0, 100000] kg",
    "c_g": "c_g = 1 must lie in [0, 1]",
    "R_L": "R_L = 2e+07 N s/m is outside its physical range [0, 1e+07] N s/m",
    "R_theta": "R_theta = 200000 N m s/rad is outside its physical range [0, 100000] N m s/rad",
    "La": "La = 11 H is outside its physical range [1e-07, 10] H",
    "Ra": "Ra = 20000 ohm is outside its physical range [0.0001, 10000] ohm",
    "Kt": "Kt = 1e+300 N/A is outside its physical range [0.0001, 100000] N/A",
    "g": "g = 1e+300 m/s^2 is outside its physical range [0, 100] m/s^2",
    "gravity": "|gravity| = 101 m/s^2 is outside its physical range [0, 100] m/s^2",
}


def test_out_of_range_table_covers_every_parameter():
    assert [row[0] for row in OUT_OF_RANGE] == list(parameters.PARAM_NAMES)
    assert set(TOO_LARGE_TEXT) == set(parameters.PARAM_NAMES)


@pytest.mark.parametrize("size", ["too small", "too large"])
@pytest.mark.parametrize(("name", "small", "large", "small_text"), OUT_OF_RANGE)
def test_every_model_parameter_has_lower_and_upper_bounds(name, small, large, small_text, size):
    value, text = (small, small_text) if size == "too small" else (large, TOO_LARGE_TEXT[name])
    base = ModelParams.from_mapping(hd.preset("yildiz2012").params["model"])
    with pytest.raises(ParameterError) as info:
        base.replace(**{name: value})
    assert text in str(info.value)
    with pytest.raises(ParameterError, match=f"model parameter {name}"):
        ModelParams.from_mapping(hd.preset("yildiz2012").params["model"], **{name: value})
    with pytest.raises(ParameterError, match=f"model parameter {name}"):
        parameters.check_values({name: value})


def test_with_params_validates_like_model_params():
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    for kw, text in [
        ({"Kt": 1e300}, "Kt = 1e+300 N/A is outside its physical range [0.0001, 100000] N/A"),
        ({"La": 1e-300}, "La = 1e-300 H is outside its physical range"),
        ({"m_p": 1e300}, "m_p = 1e+300 kg is outside"),
        ({"g": 1e300}, "g = 1e+300 m/s^2 is outside"),
    ]:
        with pytest.raises(ParameterError, match=re.escape(text)):
            model.with_params(**kw)
        with pytest.raises(ParameterError, match=re.escape(text)):
            hd.BondGraphModel(model.platform, **kw)


def test_range_bounds_themselves_are_accepted():
    base = ModelParams.from_mapping(hd.preset("yildiz2012").params["model"])
    for name, (lo, hi) in parameters.PARAM_RANGES.items():
        for v in (lo, hi):
            if name == "I_P":
                assert base.replace(I_P=[v, v, v]).I_P[0, 0] == v
            elif name == "gravity":
                assert base.replace(gravity=[0.0, v, 0.0]).g == v
            elif v > 0.0 or name not in parameters.POSITIVE:
                assert getattr(base.replace(**{name: v}), name) == v


def test_every_preset_lies_within_the_ranges():
    for name in hd.presets():
        plat = hd.preset(name)
        table = plat.params.get("model")
        if table is not None:
            parameters.check_values(table)
        legs = plat.params.get("two_body_legs")
        if legs is not None:
            hd.TwoBodyLegs.from_table(legs)


def test_an_integer_too_large_for_a_float_is_a_parameter_error():
    with pytest.raises(ParameterError, match=r"m_p = 100000000000… \(401 digits\) is too large"):
        parameters.check_values({"m_p": 10**400})


@pytest.mark.parametrize(
    ("name", "value", "text"),
    [
        (
            "cyl_mass",
            1e300,
            "cyl_mass[0] (leg 1) = 1e+300 kg is outside its physical range [0, 100000] kg",
        ),  # fmt: skip
        ("pis_mass", -1e-9, "pis_mass[0] (leg 1) = -1e-09 kg must be >= 0"),
        ("cyl_com", 1e3, "cyl_com[0] (leg 1) = 1000 m is outside its physical range [-100, 100]"),
        ("pis_com", -1e3, "pis_com[0] (leg 1) = -1000 m is outside its physical range"),
        ("cyl_inertia_perp", 2e6, "cyl_inertia_perp[0] (leg 1) = 2e+06 kg m^2 is outside"),
        ("pis_inertia_axial", -1e-9, "pis_inertia_axial[0] (leg 1) = -1e-09 kg m^2 must be >= 0"),
        (
            "cyl_length",
            1e3,
            "cyl_length[0] (leg 1) = 1000 m is outside its physical range [1e-06, 100] m",
        ),  # fmt: skip
        ("pis_length", 1e-300, "pis_length[0] (leg 1) = 1e-300 m is outside"),
    ],
)
def test_two_body_leg_parameters_have_physical_ranges(name, value, text):
    table = dict(hd.preset("yildiz2012_twobody").params["two_body_legs"])
    table[name] = [*([value] * 1), *([table[name]] * 5)]
    with pytest.raises(ParameterError) as info:
        hd.TwoBodyLegs.from_table(table)
    assert text in str(info.value)
