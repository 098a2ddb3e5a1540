"""The compiled two-body kernels against the numpy formulas (the reference), issue 8."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.dynamics.two_body import CompiledForwardDynamics, TwoBodyLegs

pytest.importorskip("numba")


def legs_params(seed=0):
    rng = np.random.default_rng(seed)
    return dict(
        cyl_mass=rng.uniform(0.2, 0.6, 6),
        cyl_com=rng.uniform(0.05, 0.2, 6),
        cyl_inertia_perp=rng.uniform(1e-3, 5e-3, 6),
        cyl_inertia_axial=rng.uniform(1e-3, 2e-3, 6),
        pis_mass=rng.uniform(0.05, 0.2, 6),
        pis_com=rng.uniform(0.05, 0.2, 6),
        pis_inertia_perp=rng.uniform(1e-4, 1e-3, 6),
        pis_inertia_axial=rng.uniform(1e-4, 5e-4, 6),
    )


def random_pose(plat, rng):
    h = plat.home
    R = hd.Pose.from_angles(np.zeros(3), rng.uniform(-0.08, 0.08, 3)).rotation @ h.rotation
    return hd.Pose.from_matrix(h.position + rng.uniform(-0.015, 0.015, 3), R)


@pytest.mark.parametrize("spin", [True, False])
def test_kernel_terms_equal_numpy(spin):
    plat = hd.preset("yildiz2012_damped")
    fast = hd.BondGraphModel(plat, legs=TwoBodyLegs(**legs_params(1), spin=spin, backend="numba"))
    ref = hd.BondGraphModel(plat, legs=TwoBodyLegs(**legs_params(1), spin=spin, backend="numpy"))
    rng = np.random.default_rng(0)
    for _ in range(20):
        pose, v, F = random_pose(plat, rng), rng.normal(0, 1.5, 6), rng.normal(0, 5, 6)
        kf, kr = fast.leg_kinematics(pose, v), ref.leg_kinematics(pose, v)
        for name, args in (("virtual_inertia", ()), ("bias", ()), ("gravity", (9.81,))):
            a = getattr(fast.legs, name)(kf, *args)
            b = getattr(ref.legs, name)(kr, *args)
            assert np.abs(a - b).max() <= 1e-13 * np.abs(b).max(), name
        a_f = fast.forward_dynamics(pose, v, F)
        a_r = ref.forward_dynamics(pose, v, F)
        assert np.abs(a_f - a_r).max() <= 1e-13 * np.abs(a_r).max()
        cfd = CompiledForwardDynamics(ref)
        a_c = cfd(pose, v, F)
        assert np.abs(a_c - a_r).max() <= 1e-13 * np.abs(a_r).max()
    # the kernel's pose-only path (no twist) too
    pose = random_pose(plat, rng)
    assert np.allclose(fast.virtual_inertia(pose), ref.virtual_inertia(pose), rtol=1e-13, atol=0)


def test_kernel_cache_is_per_state():
    plat = hd.preset("yildiz2012")
    model = hd.BondGraphModel(plat, legs=TwoBodyLegs(**legs_params(2), backend="numba"))
    rng = np.random.default_rng(1)
    k1 = model.leg_kinematics(random_pose(plat, rng), rng.normal(0, 1, 6))
    k2 = model.leg_kinematics(random_pose(plat, rng), rng.normal(0, 1, 6))
    b1 = model.legs.bias(k1)
    b2 = model.legs.bias(k2)
    assert not np.allclose(b1, b2)
    assert np.array_equal(model.legs.bias(k1), b1)
    b1[:] = 0.0  # callers get copies
    assert not np.array_equal(model.legs.bias(k1), b1)


def test_kernel_errors():
    plat = hd.preset("yildiz2012")
    h = plat.home
    lv = h.position + plat.platform_points @ h.rotation.T - plat.base_points
    from hexadyn.dynamics.two_body import default_ujoint_axes

    axes = default_ujoint_axes(lv)
    pose = hd.Pose.from_matrix(h.position + [0.01, 0.0, 0.0], h.rotation)
    lv2 = pose.position + plat.platform_points @ pose.rotation.T - plat.base_points
    axes[3] = lv2[3]
    model = hd.BondGraphModel(
        plat, legs=TwoBodyLegs(**legs_params(3), ujoint_axis=axes, backend="numba")
    )
    with pytest.raises(hd.SingularityError, match="leg 4 is .*parallel"):
        model.forward_dynamics(pose, np.zeros(6), np.zeros(6))
    with pytest.raises(hd.SingularityError, match="leg 4 is .*parallel"):
        CompiledForwardDynamics(model)(pose, np.zeros(6), np.zeros(6))
    with pytest.raises(hd.ParameterError, match="backend"):
        TwoBodyLegs(**legs_params(), backend="gpu")
    with pytest.raises(hd.ParameterError, match="needs TwoBodyLegs"):
        CompiledForwardDynamics(hd.BondGraphModel(plat))
