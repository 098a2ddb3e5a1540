"""Linearisations of models with any actuator (analysis.operating_point): A and B at and
off the hold (simulation.hold) against central finite differences of the derived rhs
through the minimal coordinates, the ball screw against its equivalent linear motor."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import hexadyn as hd
from hexadyn.actuators import BallScrew, LinearDCMotor, SeriesCompliance
from hexadyn.analysis.operating_point import input_names, linear_state_names, linearize
from hexadyn.simulation.derived_problem import derived_of
from hexadyn.simulation.hold import hold_state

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
def test_linearization_matches_finite_differences(name):
    m = MODELS[name]
    d = derived_of(m)
    x, u = hold_state(m, _off_home(m))
    assert d.state_names == m.state_names
    dx = d.rhs(0.0, x, u)
    assert np.abs(dx[7:13]).max() < 1e-10  # rest: no acceleration
    # a state off the hold (moving, actuator states and inputs perturbed): every column
    rng = np.random.default_rng(3)
    x[7:13] = rng.normal(0, 0.05, 6)
    x[13:] *= 1.0 + rng.normal(0, 0.01, x.size - 13)
    u = u + rng.uniform(0.01, 0.02, 6) * np.maximum(np.abs(u), 1.0)  # (a valve: open)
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
    for k in range(6):
        h = 1e-7 * max(1.0, abs(u[k]))
        du = np.zeros(6)
        du[k] = h
        fd = (d.rhs(0.0, x, u + du) - d.rhs(0.0, x, u - du))[7:] / (2 * h)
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
    ev_bs = np.sort_complex(np.linalg.eigvals(linearize(bs, *hold_state(bs, pose))[0]))
    ev_lm = np.sort_complex(np.linalg.eigvals(linearize(lm, *hold_state(lm, pose))[0]))
    np.testing.assert_allclose(ev_bs, ev_lm, rtol=1e-8, atol=1e-8)


def test_linear_motor_is_the_compiled_model():
    m = hd.BondGraphModel(hd.preset("yildiz2012"))
    home = m.platform.home
    x, u = hold_state(m, home)
    np.testing.assert_allclose(u, 3.35704, atol=5e-6)
    A, B = linearize(m, x, u)
    A0, B0 = m.linearize(m.state(home), m.holding_voltages(home))
    np.testing.assert_array_equal(A, A0)
    np.testing.assert_array_equal(B, B0)
