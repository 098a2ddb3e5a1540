"""Gains from ω_n and ζ, the analytic PD error response, and the Python closed-loop runner
(hexadyn.control.tracking)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.control.metrics import tracking_metrics
from hexadyn.control.tracking import (
    ZeroOrderHold,
    design_gains,
    gaussian_noise,
    pd_error_response,
    simulate_closed_loop,
)


def test_design_gains():
    g = design_gains(10.0, 1.0)
    assert (g.kp, g.kd, g.ki) == (100.0, 20.0, 0.0) and not g.integral
    g = design_gains(10.0, 1.0, integral=True)
    assert (g.kp, g.kd, g.ki) == (300.0, 30.0, 1000.0) and g.integral
    # the PID error polynomial s³ + K_D s² + K_P s + K_I has a triple root at −ω_n
    np.testing.assert_allclose(np.roots([1, g.kd, g.kp, g.ki]).real, -10.0, atol=1e-3)
    assert "PID" in g.describe() and "omega_n = 10" in g.describe()
    for bad in ((0.0, 1.0), (10.0, -1.0), (np.nan, 1.0)):
        with pytest.raises(hd.ParameterError):
            design_gains(*bad)


@pytest.mark.parametrize("zeta", [0.4, 1.0, 2.5])
def test_pd_error_response_solves_the_ode(zeta):
    wn, h = 7.0, 1e-4
    t = np.linspace(0.01, 1.0, 100)
    e0, ed0 = np.array([0.1, -0.2]), np.array([0.5, 0.3])
    e = pd_error_response(t, e0, ed0, wn, zeta)
    ep = pd_error_response(t + h, e0, ed0, wn, zeta)
    em = pd_error_response(t - h, e0, ed0, wn, zeta)
    ed = (ep - em) / (2 * h)
    edd = (ep - 2 * e + em) / h**2
    assert np.abs(edd + 2 * zeta * wn * ed + wn**2 * e).max() < 1e-4
    s0 = pd_error_response(np.array([0.0, h, 2 * h]), e0, ed0, wn, zeta)
    np.testing.assert_allclose(s0[0], e0, atol=1e-15)
    np.testing.assert_allclose((-3 * s0[0] + 4 * s0[1] - s0[2]) / (2 * h), ed0, atol=1e-5)


def _rhs(t, x, u):  # ẍ = u
    return np.array([x[1], u[0]])


def _pd(t, y):
    return np.array([-100.0 * y[0] - 20.0 * y[1]])


def test_sampled_runner_approaches_the_continuous_one():
    """A linear plant ẍ = u with u = −k x − d ẋ: ZOH at a high rate ≈ continuous."""
    c = simulate_closed_loop(_rhs, _pd, [1.0, 0.0], 1.0, dt_out=0.01)
    s = simulate_closed_loop(_rhs, ZeroOrderHold(_pd, 10000.0), [1.0, 0.0], 1.0)
    an = pd_error_response(c.t, [1.0], [0.0], 10.0, 1.0)[:, 0]
    np.testing.assert_allclose(c.x[:, 0], an, atol=1e-10)
    np.testing.assert_allclose(s.x[::100, 0], an, atol=2e-3)
    m = tracking_metrics(c.t, c.x[:, :1], ["x"], bands=1e-3)
    assert 0.8 < m["x"]["settle"] < 1.0


def test_sampled_runner_stops_and_noise_is_seeded():
    stop = simulate_closed_loop(
        _rhs, ZeroOrderHold(_pd, 100.0), [1.0, 0.0], 1.0, stop=lambda t, x: x[0] - 0.5
    )
    assert stop.status == "stopped" and stop.x[-1, 0] < 0.5 and "t = " in stop.message
    noisy = ZeroOrderHold(_pd, 100.0, gaussian_noise(1e-3, [0]), seed=2)
    a = simulate_closed_loop(_rhs, noisy, [1.0, 0.0], 0.2)
    b = simulate_closed_loop(_rhs, noisy, [1.0, 0.0], 0.2)
    clean = simulate_closed_loop(_rhs, ZeroOrderHold(_pd, 100.0), [1.0, 0.0], 0.2)
    np.testing.assert_array_equal(a.u, b.u)
    assert not np.allclose(a.u, clean.u)
    with pytest.raises(hd.ParameterError, match="sampling rate"):
        ZeroOrderHold(_pd, 0.0)
    with pytest.raises(hd.ParameterError, match="duration"):
        simulate_closed_loop(_rhs, _pd, [1.0, 0.0], 0.0)
