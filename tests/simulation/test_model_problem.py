"""The compiled problem of a simulation (hexadyn.simulation.model_problem and
problem_data): the augmented rhs and Jacobian equal the model's own methods for both leg
models and both modes; the input piece inside the data vector; which models it covers."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.actuators import IdealForce
from hexadyn.simulation import problem_data as pd
from hexadyn.simulation.inputs import LinearPiece
from hexadyn.simulation.model_problem import has_kernels, model_jacobian, model_rhs, run_data
from hexadyn.simulation.scenarios import initial_state, scenario


@pytest.fixture(scope="module", params=["yildiz2012", "yildiz2012_twobody"])
def any_model(request):
    return hd.BondGraphModel(hd.preset(request.param))


def _states(model, n=20, seed=0):
    rng = np.random.default_rng(seed)
    home = model.platform.home
    Y = np.zeros((n, 21))
    for k in range(n):
        pose = hd.Pose.from_angles(
            home.position + rng.uniform(-0.02, 0.02, 3), rng.uniform(-0.1, 0.1, 3)
        )
        Y[k, :19] = model.state(pose, twist=rng.normal(0, 0.2, 6))
        Y[k, 13:19] += rng.normal(0, 0.3, 6)
    return Y


@pytest.mark.parametrize("mode", ["voltage", "force"])
def test_rhs_and_jacobian_equal_the_model(any_model, mode):
    m = any_model
    data = run_data(m, mode, stroke=m.platform.stroke, cond_limit=1e6)
    rng = np.random.default_rng(1)
    for y in _states(m):
        u = rng.normal(3.4, 0.5, 6) if mode == "voltage" else rng.normal(4.0, 0.5, 6)
        pd.set_input(data, u)
        dy = np.empty(21)
        assert model_rhs(0.3, y, data, dy) == 0
        code = pd.MODE_CODE[mode]
        np.testing.assert_array_equal(dy, m.rhs_aug(y[:19], u, code))
        J = np.zeros((21, 21))
        assert model_jacobian(0.3, y, data, J) == 0
        ref = m.jacobian(0.0, y[:19], u) if mode == "voltage" else m.jacobian_force(0.0, y[:19], u)
        np.testing.assert_allclose(J[:19, :19], ref, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(J[19:], _energy_rows_fd(y, data), rtol=1e-6, atol=1e-6)
        assert not np.any(J[:, 19:])


def _energy_rows_fd(y, data, eps=1e-6):
    """∂(P_in, P_diss)/∂y (2, 21) by central differences of model_rhs."""
    out = np.zeros((2, 21))
    for j in range(21):
        yp, ym = y.copy(), y.copy()
        yp[j] += eps
        ym[j] -= eps
        fp, fm = np.empty(21), np.empty(21)
        assert model_rhs(0.3, yp, data, fp) == model_rhs(0.3, ym, data, fm) == 0
        out[:, j] = (fp[19:] - fm[19:]) / (2 * eps)
    return out


def test_energy_rows_of_a_force_driven_rig_without_motor_constants():
    """hydraulic66 with IdealForce (La, Ra, Kt unset): the energy rows ∂(Σ F L̇, P_fric)/∂x
    are large (~1e4 W s/m at 2 kN leg forces) and must be in the Newton matrix."""
    m = hd.BondGraphModel(hd.preset("hydraulic66"), actuator=IdealForce())
    x0, f0 = hd.hold_state(m)
    data = run_data(m, "force", stroke=None, cond_limit=1e6)
    pd.set_input(data, 1.001 * f0)
    y = np.r_[x0, 0.0, 0.0]
    y[7:13] = [0.003, -0.002, 0.01, 0.001, 0.002, 0.02]
    J = np.zeros((21, 21))
    assert model_jacobian(0.0, y, data, J) == 0
    fd = _energy_rows_fd(y, data)
    assert np.max(np.abs(fd[0])) > 1e3
    np.testing.assert_allclose(J[19:], fd, rtol=1e-7, atol=1e-5)


def test_linear_input_piece_inside_the_rhs(model):
    data = run_data(model, "voltage", stroke=None, cond_limit=1e6)
    va, vb = np.full(6, 3.0), np.full(6, 4.0)
    pd.set_piece(data, LinearPiece(1.0, 2.0, True, va, vb))
    y = np.r_[initial_state(model), 0.0, 0.0]
    dy = np.empty(21)
    model_rhs(1.25, y, data, dy)
    np.testing.assert_allclose(dy, model.rhs_aug(y[:19], np.full(6, 3.25), 0), rtol=1e-15)
    pd.set_piece(data, LinearPiece(1.0, 2.0, False, va, vb))
    model_rhs(1.25, y, data, dy)
    np.testing.assert_array_equal(dy, model.rhs_aug(y[:19], va, 0))


def test_data_layout(model):
    plat = model.platform
    data = run_data(model, "force", stroke=plat.stroke, cond_limit=1e4)
    assert data[pd.MODE] == 1 and data[pd.STROKE_ON] == 1 and data[pd.LOG_COND_LIMIT] == 4.0
    np.testing.assert_array_equal(data[pd.STROKE].reshape(6, 2), plat.stroke)
    np.testing.assert_array_equal(data[pd.KERNEL :], model.kernel_data)
    np.testing.assert_array_equal(data[pd.BASE].reshape(6, 3), plat.base_points)
    np.testing.assert_array_equal(data[pd.PLATFORM].reshape(6, 3), plat.platform_points)


def test_which_models_run_compiled(model):
    class Wrapper:
        def __getattr__(self, name):
            return getattr(model, name)

    assert has_kernels(model) and not has_kernels(Wrapper())
    two = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    assert has_kernels(two)
    x0 = initial_state(two)
    grid = np.linspace(0.0, 0.3, 7)
    a = hd.simulate(two, x0, scenario(1).inputs, 0.3, t_eval=grid, rtol=1e-10, atol=1e-12)
    b = hd.simulate(two, x0, scenario(1).inputs, 0.3, t_eval=grid, rtol=1e-10, atol=1e-12,
                    method="Radau")  # fmt: skip
    assert a.method.startswith("compiled") and b.method.startswith("Radau")
    assert np.max(np.abs(a.x[:, :3] - b.x[:, :3])) <= 1e-9
    assert a.energy_balance() <= 1e-8
