"""The full linearisation exported for control design (hexadyn.analysis.statespace)."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import hexadyn as hd
from hexadyn.analysis import statespace as ss
from hexadyn.errors import KinematicsError


def test_statespace_round_trip(model):
    control = pytest.importorskip("control")
    pose = hd.Pose.from_angles([0.01, -0.02, 0.41], [0.05, -0.03, 0.1])
    sys_ = hd.to_statespace(model, pose)
    assert isinstance(sys_, control.StateSpace)
    assert sys_.input_labels == [f"V{k}" for k in range(1, 7)]
    assert sys_.output_labels[:3] == ["x", "y", "z"] and sys_.output_labels[-1] == "L6"
    assert sys_.state_labels[12] == "i_1" and len(sys_.state_labels) == 18
    assert sys_.state_labels[:4] == ["dt_x", "dt_y", "dt_z", "dphi_x"]
    poles = np.sort_complex(sys_.poles())
    ev = np.sort_complex(hd.eigen_analysis(model, pose).full_eigenvalues)
    np.testing.assert_allclose(poles, ev, rtol=1e-9, atol=1e-9)


def test_leg_length_outputs_and_operating_point(model):
    pose = hd.Pose.from_angles([0.01, -0.02, 0.41], [0.05, -0.03, 0.1])
    lin = ss.to_statespace(model, pose, raw=True)
    dxi = np.array([1e-6, -2e-6, 1.5e-6, 2e-6, 1e-6, -3e-6])  # [δt, δφ]

    def lengths(sign):
        R = Rotation.from_rotvec(sign * dxi[3:]).as_matrix() @ pose.rotation
        return model.platform.actuator_coordinates(hd.Pose(pose.position + sign * dxi[:3], R))

    dL = 0.5 * (lengths(1.0) - lengths(-1.0))  # central: no second-order term
    np.testing.assert_allclose(lin.y0[6:], model.platform.actuator_coordinates(pose))
    x = np.zeros(18)
    x[:6] = dxi
    np.testing.assert_allclose(lin.C[6:] @ x, dL, rtol=1e-8, atol=1e-16)
    np.testing.assert_allclose(lin.u0, model.holding_voltages(pose), rtol=1e-12)
    np.testing.assert_allclose(lin.x0[12:], model.holding_currents(pose), rtol=1e-12)
    A, B = model.linearize(model.state(pose), model.holding_voltages(pose))
    np.testing.assert_allclose(lin.A, A, rtol=0, atol=1e-14 * np.abs(A).max())
    np.testing.assert_array_equal(lin.B, B)
    with pytest.raises(KinematicsError, match="one pose"):
        ss.linearization(model, hd.Pose.identity(hd.table1_points()))


def test_statespace_without_control(model, monkeypatch):
    monkeypatch.setitem(sys.modules, "control", None)
    with pytest.warns(UserWarning, match="python-control"):
        lin = ss.to_statespace(model, model.platform.home)
    assert isinstance(lin, ss.Linearization)
    A, B, C, D = lin[:4]
    assert A.shape == (18, 18) and B.shape == (18, 6) and C.shape == (12, 18) and D.shape == (12, 6)
    with pytest.raises(ImportError, match="python-control"):
        ss.to_statespace(model, model.platform.home, raw=False)
    assert float(np.round(lin.u0[0], 3)) == 3.357


def test_statespace_of_a_hydraulic_rig_is_named_from_the_state():
    m = hd.BondGraphModel(hd.preset("hydraulic66"))
    home = m.platform.home
    lin = ss.to_statespace(m, home, raw=True)
    assert lin.A.shape == (24, 24) and lin.B.shape == (24, 6) and lin.C.shape == (12, 24)
    assert lin.states[12:14] == ["p_a_1", "p_b_1"] and lin.inputs[0] == "x_v_1"
    np.testing.assert_allclose(lin.u0, 0.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(lin.B[12::2] / lin.B[12::2].max(), np.eye(6))  # one side, all
    act = m.actuator
    F = act.piston_area_a * lin.x0[12::2] - act.piston_area_b * lin.x0[13::2]
    np.testing.assert_allclose(F, m.holding_forces(home), rtol=1e-12)
    # the leg-length rows of C through the kinematic rows of A: dL/dt = K^L [ω, ṫ]
    K = m.platform.jacobian(home)
    np.testing.assert_allclose(lin.C[6:, :6] @ lin.A[:6, 6:12], K, rtol=0, atol=1e-12)
