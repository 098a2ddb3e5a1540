"""Liu321Dimensions (the 3-2-1 layout of docs/orthogonal.md §1) and the rigid-body parameters."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.dynamics.orthogonal.dimensions import (
    DRIVE_AXES,
    Liu321Dimensions,
    rigid_body_params,
)


@pytest.fixture(scope="module")
def plat():
    return hd.preset("liu2012")


def test_dimensions_of_the_preset(plat):
    dims = Liu321Dimensions.from_platform(plat)
    assert (dims.a, dims.b, dims.h, dims.c, dims.m, dims.n, dims.e) == pytest.approx(
        (0.38, 0.35, 0.02, 0.30, 0.129, 0.241, 0.20), abs=1e-15
    )
    assert dims.d == pytest.approx(np.sqrt(dims.n**2 - dims.m**2), abs=1e-4)
    np.testing.assert_array_equal(dims.platform_points(), plat.platform_points)


def test_platform_round_trip(plat):
    dims = Liu321Dimensions.from_platform(plat)
    again = dims.platform()
    np.testing.assert_allclose(again.platform_points, plat.platform_points, atol=1e-15)
    np.testing.assert_allclose(again.base_points, plat.base_points, atol=1e-15)
    np.testing.assert_array_equal(again.legs.axes, DRIVE_AXES)
    # default inertia: the uniform 2a × 2b × 2h cuboid, as the preset's
    M, inertia, g = rigid_body_params(again)
    M0, inertia0, g0 = rigid_body_params(plat)
    assert (M, g) == (M0, g0)
    np.testing.assert_allclose(inertia, inertia0, rtol=1e-4)
    wide = dataclasses.replace(dims, d=0.38).platform()
    assert Liu321Dimensions.from_platform(wide).d == 0.38


def test_other_layouts_are_refused(plat):
    with pytest.raises(hd.GeometryError, match="PSS"):
        Liu321Dimensions.from_platform(hd.preset("yildiz2012"))
    moved = plat.replace(platform_points=plat.platform_points + [0.0, 0.0, 0.001])
    with pytest.raises(hd.GeometryError, match="3-2-1"):
        Liu321Dimensions.from_platform(moved)


def test_rigid_body_params(plat):
    M, inertia, g = rigid_body_params(plat, mass=2.0, inertia=[1.0, 2.0, 3.0], g=0.0)
    assert (M, g) == (2.0, 0.0)
    np.testing.assert_array_equal(inertia, np.diag([1.0, 2.0, 3.0]))
    for kw, match in (
        ({"mass": -1.0}, "mass"),
        ({"inertia": [1.0, -1.0, 1.0]}, "positive definite"),
        ({"inertia": [[1.0, 0.5, 0], [0, 1, 0], [0, 0, 1]]}, "symmetric"),
        ({"inertia": [1.0, 2.0]}, "3 principal"),
        ({"g": -9.81}, "gravity"),
    ):
        with pytest.raises(hd.ParameterError, match=match):
            rigid_body_params(plat, **kw)
    bare = plat.replace(params={})
    with pytest.raises(hd.ParameterError, match="rigid_body"):
        rigid_body_params(bare)
