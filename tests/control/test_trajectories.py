"""Reference trajectories (hexadyn.control.trajectories): derivatives, twist and
acceleration against finite differences, sampled trajectories and CSV files."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.control.liu321 import scaled_ellipse
from hexadyn.control.trajectories import (
    Ellipse,
    Hold,
    Sampled,
    Sinusoid,
    StepReference,
    angular_rates,
    circle,
)
from hexadyn.rotations import angle_rate_matrix, matrix_from_angles, skew


# --------------------------------------------------------------------------- trajectories
@pytest.mark.parametrize(
    "traj",
    [
        scaled_ellipse(0.05),
        Sinusoid(
            [0.01, 0.02, 0, 0.1, -0.05, 0.2], [1.0, 2.0, 0, 3.0, 1.5, 0.5], [0, 1, 0, 2, 0, 1]
        ),
        circle(np.zeros(6), 0.02, 0.5),
        StepReference(np.zeros(6), [0.01, 0, 0.02, 0.1, 0.2, -0.1], t0=0.2, rise=0.8),
        Ellipse(np.zeros(6), [0, 0, 0, 0.2, 0.1, 0.3], [0, 0, 0, 0.1, -0.2, 0.1], 2.0, 0.3),
    ],
)
def test_trajectory_derivatives(traj):
    t = np.linspace(0.05, 2.0, 25)
    h = 1e-5
    q, qd, qdd = traj.evaluate(t)
    np.testing.assert_allclose(
        qd, (traj.coordinates(t + h) - traj.coordinates(t - h)) / (2 * h), atol=1e-8
    )
    np.testing.assert_allclose(
        qdd, (traj.evaluate(t + h)[1] - traj.evaluate(t - h)[1]) / (2 * h), atol=1e-7
    )
    # twist [ω, ṫ]: [ω]× = Ṙ Rᵀ; accel = d(twist)/dt
    tw, ac = traj.twist(t), traj.accel(t)
    for k in (0, 7, 19):
        R = matrix_from_angles(q[k, 3:])
        Rd = (traj.pose(t[k] + h).rotation - traj.pose(t[k] - h).rotation) / (2 * h)
        np.testing.assert_allclose(Rd @ R.T, skew(tw[k, :3]), atol=1e-8)
    np.testing.assert_allclose(ac, (traj.twist(t + h) - traj.twist(t - h)) / (2 * h), atol=1e-7)
    assert traj.pose(t).is_batch and traj.coordinates(0.3).shape == (6,)


def test_sampled_trajectory_and_csv(tmp_path):
    t = np.linspace(0, 2, 41)
    ref = Sinusoid(0.01, 1.0)
    q = ref.coordinates(t)
    s = Sampled(t, q)
    np.testing.assert_allclose(s.coordinates(t), q, atol=1e-15)
    assert np.abs(s.coordinates(0.73) - ref.coordinates(0.73)).max() < 1e-6
    np.testing.assert_array_equal(s.evaluate(5.0)[1], 0.0)
    p = tmp_path / "traj.csv"
    lines = ["t,x,y,z,gamma,beta,alpha"] + [
        ",".join(map(str, [ti, *qi])) for ti, qi in zip(t, q, strict=True)
    ]
    p.write_text("\n".join(lines))
    np.testing.assert_allclose(Sampled.from_csv(p).coordinates(t), q, atol=1e-12)
    with pytest.raises(hd.ParameterError, match="increase"):
        Sampled([0, 1, 1], np.zeros((3, 6)))
    assert Hold([0, 0, 0.4, 0, 0, 0]).coordinates(np.zeros(3)).shape == (3, 6)


def test_sum_of_trajectories_and_hold():
    a = Sinusoid(0.01, 1.0)
    b = Hold([0, 0, 0.4, 0, 0, 0])
    s = a + b
    t = np.linspace(0, 1, 7)
    for k in range(3):
        np.testing.assert_allclose(s.evaluate(t)[k], a.evaluate(t)[k] + b.evaluate(t)[k])
    assert b.twist(0.3).shape == (6,) and not b.accel(t).any()


def test_angular_rates_are_E_theta_dot():
    rng = np.random.default_rng(0)
    th, thd = rng.uniform(-1, 1, (5, 3)), rng.uniform(-1, 1, (5, 3))
    w, _ = angular_rates(th, thd, np.zeros((5, 3)))
    for k in range(5):
        np.testing.assert_allclose(w[k], angle_rate_matrix(th[k]) @ thd[k], atol=1e-14)


def test_bad_trajectory_parameters():
    with pytest.raises(hd.ParameterError, match="rise time"):
        StepReference(np.zeros(6), np.ones(6), rise=0.0)
    with pytest.raises(hd.ParameterError, match="radius"):
        circle(np.zeros(6), -0.1, 1.0)
    with pytest.raises(hd.ParameterError, match="finite"):
        Sinusoid(np.nan, 1.0)
    with pytest.raises(hd.ConfigError, match="missing column"):
        Sampled.from_csv(__file__)
