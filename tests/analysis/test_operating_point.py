"""Equilibria and linearisations of models with any actuator (analysis.operating_point):
A and B against central finite differences of the derived rhs through the minimal
coordinates, the ball screw against its equivalent linear motor, the hold conditions."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import hexadyn as hd
from hexadyn.actuators import BallScrew, IdealForce, LinearDCMotor, SeriesCompliance
from hexadyn.analysis.operating_point import (
    derived_model,
    equilibrium,
    input_names,
    linear_state_names,
    linearize,
)
from hexadyn.errors import ParameterError

SCREW = BallScrew(lead=0.005, rotor_inertia=1e-6, Km=0.0087535, Ra=10.0, La=0.0015)


def _models():
    plat = hd.preset("yildiz2012")
    return {
        "ballscrew": hd.BondGraphModel(hd.preset("yildiz2012_ballscrew")),
        "hydraulic": hd.BondGraphModel(hd.preset("hydraulic66")),
        "compliant screw": hd.BondGraphModel(plat, actuator=SeriesCompliance(2e5, 20.0, SCREW)),
        "compliant motor": hd.BondGraphModel(
            plat, actuator=SeriesCompliance(2e5, 20.0, LinearDCMotor(0.0015, 10.0, 11.0))
        ),
        "force": hd.BondGraphModel(plat, actuator=IdealForce()),
    }


MODELS = _models()


def _off_home(m):
    home = m.platform.home
    R = Rotation.from_rotvec([0.02, -0.03, 0.05]).as_matrix()
    return hd.Pose(home.position + np.array([0.004, -0.003, 0.006]), R @ home.rotation)


def _state_of(x0, z):
    """The full state at minimal coordinates z: t + δt, q = exp(δφ) ⊗ q0 (base frame)."""
    x = np.array(x0, dtype=float)
    x[0:3] += z[0:3]
    q0 = x0[3:7]
    r = Rotation.from_rotvec(z[3:6]) * Rotation.from_quat(np.r_[q0[1:], q0[0]])
    qx = r.as_quat()
    x[3:7] = np.r_[qx[3], qx[:3]]
    x[7:] += z[6:]
    return x


@pytest.mark.parametrize("name", list(MODELS))
def test_equilibrium_holds_and_linearization_matches_finite_differences(name):
    m = MODELS[name]
    d = derived_model(m)
    x, u = equilibrium(m, _off_home(m))
    assert d.state_names == m.state_names
    dx = d.rhs(0.0, x, u)
    assert np.abs(dx[7:13]).max() < 1e-10  # rest: no acceleration
    # a state off the equilibrium (moving, actuator states perturbed) checks every column
    rng = np.random.default_rng(3)
    x[7:13] = rng.normal(0, 0.05, 6)
    x[13:] *= 1.0 + rng.normal(0, 0.01, x.size - 13)
    A, B = linearize(m, x, u)
    n = x.size - 1
    assert A.shape == (n, n) and B.shape == (n, 6)
    assert len(linear_state_names(m)) == n and len(input_names(m)) == 6
    zs = np.maximum(np.abs(np.r_[np.zeros(6), x[7:]]), 1.0) * 1e-6
    for j in range(n):
        e = np.zeros(n)
        e[j] = zs[j]
        fd = (d.rhs(0.0, _state_of(x, e), u) - d.rhs(0.0, _state_of(x, -e), u))[7:] / (2 * e[j])
        scale = np.abs(A[6:]).max(axis=1) + 1e-300
        np.testing.assert_array_less(np.abs(A[6:, j] - fd) / scale, 1e-6)
    for k in range(6):  # one-sided in u: a valve's flow has a kink at x_v = 0
        h = 1e-7 * max(1.0, abs(u[k]))
        up = u.copy()
        up[k] += h
        fd = (d.rhs(0.0, x, up) - d.rhs(0.0, x, u))[7:] / h
        np.testing.assert_allclose(B[6:, k], fd, rtol=1e-5, atol=1e-6 * np.abs(B).max())
    np.testing.assert_array_equal(A[0:3, 9:12], np.eye(3))  # δṫ = ṫ


def test_ballscrew_eigenvalues_equal_the_equivalent_linear_motor():
    """Km 2π/p as Kt and m_u + J (2π/p)² as the axial mass ([docs/actuators.md])."""
    bs = MODELS["ballscrew"]
    n = SCREW.ratio
    lm = hd.BondGraphModel(
        hd.preset("yildiz2012"),
        Kt=SCREW.Km * n,
        m_u=bs.params.m_u + SCREW.rotor_inertia * n**2,
        La=SCREW.La,
        Ra=SCREW.Ra,
    )
    pose = _off_home(bs)
    ev_bs = np.sort_complex(np.linalg.eigvals(linearize(bs, *equilibrium(bs, pose))[0]))
    ev_lm = np.sort_complex(np.linalg.eigvals(linearize(lm, *equilibrium(lm, pose))[0]))
    np.testing.assert_allclose(ev_bs, ev_lm, rtol=1e-8, atol=1e-8)


def test_linear_motor_is_the_compiled_model():
    m = hd.BondGraphModel(hd.preset("yildiz2012"))
    home = m.platform.home
    x, u = equilibrium(m, home)
    np.testing.assert_allclose(u, 3.35704, atol=5e-6)
    A, B = linearize(m, x, u)
    A0, B0 = m.linearize(m.state(home), m.holding_voltages(home))
    np.testing.assert_array_equal(A, A0)
    np.testing.assert_array_equal(B, B0)


def test_hydraulic_hold_pressures():
    m = MODELS["hydraulic"]
    act = m.actuator
    home = m.platform.home
    x, u = equilibrium(m, home)
    F = m.holding_forces(home)
    pa, pb = x[13::2], x[14::2]
    np.testing.assert_allclose(act.piston_area_a * pa - act.piston_area_b * pb, F, rtol=1e-12)
    np.testing.assert_allclose(act.supply_pressure - pa, pb - act.return_pressure, rtol=1e-9)
    np.testing.assert_array_equal(u, 0.0)


def test_hold_beyond_the_cylinder_is_refused():
    m = MODELS["hydraulic"].with_params(m_p=9e4)
    with pytest.raises(ParameterError, match="outside what the cylinder can hold"):
        equilibrium(m, m.platform.home)
