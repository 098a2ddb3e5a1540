"""hd.load_capacity: at the capacity the limiting leg force sits on its limit (checked with
the model's holding forces of the heavier model), the worst-direction force capacity against
a brute-force search over directions, and the trajectory payload against inverse dynamics."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.control.trajectories import circle
from hexadyn.design.load import load_capacity
from hexadyn.errors import ParameterError, WorkspaceError


@pytest.fixture(scope="module")
def stewart():
    return hd.BondGraphModel(hd.preset("yildiz2012"))


def _poses(model):
    home = model.platform.home
    return hd.Pose.from_angles(
        home.position + [[0, 0, 0], [0.05, -0.03, 0.01], [-0.08, 0.02, -0.01]],
        [[0, 0, 0], [0.05, 0, 0.1], [0, -0.06, 0]],
    )


def test_payload_capacity_puts_a_leg_on_its_limit(stewart):
    poses = _poses(stewart)
    res = load_capacity(stewart, poses, force_limit=150.0)
    for k in range(3):
        m = res.payload_capacity[k]
        heavy = stewart.with_params(m_p=stewart.params.m_p + m)
        F = heavy.holding_forces(poses[k])
        assert np.max(np.abs(F)) == pytest.approx(150.0, rel=1e-9)
        assert np.argmax(np.abs(F)) == res.payload_leg[k]
        lighter = stewart.with_params(m_p=stewart.params.m_p + 0.99 * m)
        assert np.max(np.abs(lighter.holding_forces(poses[k]))) < 150.0
    assert res.max_payload == res.payload_capacity.min()


def test_force_capacity_is_the_worst_over_directions(stewart):
    poses = _poses(stewart)
    res = load_capacity(stewart, poses, force_limit=150.0)
    rng = np.random.default_rng(0)
    d = rng.normal(size=(20000, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    for k in range(3):
        K = stewart.platform.jacobian(poses[k])
        F0 = stewart.holding_forces(poses[k])
        per_unit = np.linalg.solve(K.T, np.vstack([np.zeros((3, 20000)), d.T])).T  # (D, 6)
        # bisection-free: the largest f with |F0 + f per_unit| <= limit, per direction
        with np.errstate(divide="ignore"):
            f = np.min(
                np.where(per_unit > 0, (150 - F0) / per_unit, (150 + F0) / -per_unit), axis=1
            )
        assert res.force_capacity[k] <= f.min() * (1 + 1e-12)
        assert res.force_capacity[k] >= 0.995 * f.min()
        w = res.worst_direction[k]
        Fw = F0 + res.force_capacity[k] * np.linalg.solve(K.T, np.r_[0, 0, 0, w])
        assert np.max(np.abs(Fw)) == pytest.approx(150.0, rel=1e-9)


def test_trajectory_payload(stewart):
    home = stewart.platform.home
    tr = circle(np.r_[home.position, 0, 0, 0], 0.02, 1.0)
    t = np.linspace(0, 1, 101)
    res = load_capacity(stewart, home, force_limit=100.0, trajectory=tr, times=t)
    m = res.trajectory_payload
    heavy = stewart.with_params(m_p=stewart.params.m_p + m)
    F = np.array([heavy.inverse_dynamics(tr.pose(s), tr.twist(s), tr.accel(s)) for s in t])
    assert np.max(np.abs(F)) == pytest.approx(100.0, rel=1e-9)
    assert res.trajectory_time == pytest.approx(t[np.argmax(np.max(np.abs(F), axis=1))])
    assert "along the trajectory" in res.summary()


def test_orthogonal_platform():
    model = hd.OrthogonalModel(hd.preset("liu2012"))
    res = load_capacity(model, model.platform.home, force_limit=100.0)
    # at home F6 = m M g/(m + n) carries the largest share: M_max from F6 = 100 N
    heavy = model.with_params(mass=model.mass + res.max_payload)
    assert np.max(np.abs(heavy.equilibrium_forces(heavy.platform.home))) == pytest.approx(100.0)
    assert res.max_force == pytest.approx(100.0)  # drive 1 alone takes a force along x
    np.testing.assert_allclose(np.abs(res.max_force_direction), [1, 0, 0], atol=1e-12)


def test_table_plot_and_errors(stewart, tmp_path):
    res = load_capacity(stewart, force_limit=200.0, resolution=5)
    df = res.to_pandas()
    assert len(df) == len(res.poses) and "payload_capacity_kg" in df
    res.plot().savefig(tmp_path / "load.png")
    with pytest.raises(ParameterError, match="give force_limit"):
        load_capacity(stewart)
    with pytest.raises(ParameterError, match="force limit of leg 1 = -5.0 N"):
        load_capacity(stewart, force_limit=-5.0)
    with pytest.raises(WorkspaceError, match="exceeds the 1 N force limit"):
        load_capacity(stewart, stewart.platform.home, force_limit=1.0)


def test_payload_shape_and_file_limits(stewart):
    """A payload shape (hd.Payload, scaled in mass and inertia) and the force limit of the rig
    file's [actuator] table."""
    plat = stewart.platform
    plat = plat.replace(params={**plat.params, "actuator": {"force_max": np.full(6, 150.0)}})
    model = hd.BondGraphModel(plat).with_params(gravity=[0.5, 0.0, -9.8])
    shape = hd.Payload(2.0, [0.03, 0.0, 0.04], [0.01, 0.02, 0.03])
    poses = _poses(model)
    res = load_capacity(model, poses, payload=shape)
    np.testing.assert_array_equal(res.force_limit, 150.0)
    for k in range(3):
        s = res.payload_capacity[k] / shape.mass
        scaled = hd.Payload(shape.mass * s, shape.com, shape.inertia * s)
        F = model.with_payload(scaled).holding_forces(poses[k])
        assert np.max(np.abs(F)) == pytest.approx(150.0, rel=1e-9)
