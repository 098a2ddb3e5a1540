"""Closed-loop runs of models with any actuator (control.actuated): a held step converges
for the ball screw, the cylinder and the compliant ball screw with the joint PID and the
LQR; unsupported combinations are refused with one-line errors."""

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.actuators import BallScrew, SeriesCompliance
from hexadyn.control.actuated import actuator_lqr, rk4_substeps_derived, screw_as_motor
from hexadyn.control.closed_loop import default_circle, track
from hexadyn.control.trajectories import StepReference
from hexadyn.errors import ParameterError
from hexadyn.simulation.hold import hold_state

SCREW = BallScrew(lead=0.005, rotor_inertia=1e-6, Km=0.0087535, Ra=10.0, La=0.0015)
MODELS = {
    "ballscrew": hd.BondGraphModel(hd.preset("yildiz2012_ballscrew")),
    "hydraulic": hd.BondGraphModel(hd.preset("hydraulic66")),
    "compliant screw": hd.BondGraphModel(
        hd.preset("yildiz2012"), actuator=SeriesCompliance(2e5, 20.0, SCREW)
    ),
}


def _step(m, dz):
    home = m.platform.home
    q0 = np.r_[home.position, home.angles()]
    return StepReference(q0, q0 + [0, 0, dz, 0, 0, 0], t0=0.05, rise=0.3)


@pytest.mark.parametrize("controller", ["pid", "lqr"])
@pytest.mark.parametrize("name", list(MODELS))
def test_held_step_converges(name, controller):
    m = MODELS[name]
    dz = 0.005 if name != "hydraulic" else 0.02
    res = track(m, _step(m, dz), controller, rate=1000.0, duration=1.5)
    assert res.status == "completed" and res.info["actuator"] == m.actuator.kind
    assert res.x.shape[1] == len(m.state_names)
    err = np.abs(res.q - res.q_des)[res.t > 1.2]
    # settles to a small fraction of the step (the LQR regulates about home: a small
    # steady offset at the new pose; the PID's integral removes it)
    tol = 0.02 if controller == "pid" else 0.1
    assert err[:, :3].max() < tol * dz, err[:, :3].max() / dz


def test_ballscrew_ctc_equals_the_equivalent_motor_rig():
    """The derived plant in the derived loop against the compiled motor model in the
    compiled loop: the same physics (Kt = n Km, m_u + J n²), two implementations."""
    m = MODELS["ballscrew"]
    traj = default_circle(m)
    run = track(m, traj, "ctc", rate=1000.0, duration=0.5)
    ref = track(screw_as_motor(m), traj, "ctc", rate=1000.0, duration=0.5)
    assert ref.info["loop"] == "compiled" and run.info["loop"].startswith("compiled (derived")
    np.testing.assert_allclose(run.x, ref.x, rtol=0, atol=1e-12)
    np.testing.assert_allclose(run.u, ref.u, rtol=0, atol=1e-9)


def test_lqr_closes_the_loop_stably():
    m = MODELS["hydraulic"]
    from hexadyn.analysis.operating_point import linearize

    A, B = linearize(m, *hold_state(m, m.platform.home))
    K = actuator_lqr(m).params[1 + 6 + A.shape[0] - 12 :].reshape(6, -1)
    ev = np.linalg.eigvals(A - B @ K)
    # six pressure levels stay (zero eigenvalues); every other pole is stable
    assert np.sum(np.abs(ev) < 1e-6) == 6
    assert np.all(ev[np.abs(ev) >= 1e-6].real < 0)


def test_substeps_follow_the_eigenvalues():
    m = MODELS["ballscrew"]  # Ra/La = 6667 s⁻¹: 4 sub-steps at 1 kHz, like the motor rig
    assert rk4_substeps_derived(m, 1000.0, 10.0) == 4


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"controller": "ctc", "rate": 1000.0}, "computed torque"),
        ({"controller": "lqr", "rate": 1000.0, "sensors": object()}, "sensors"),
        ({"controller": "pid"}, "continuous"),
        ({"controller": "pid", "rate": 1000.0, "noise": 1e-6}, "noise"),
    ],
)
def test_unsupported_combinations_are_refused(kw, match):
    m = MODELS["hydraulic"]
    with pytest.raises(ParameterError, match=match):
        track(m, _step(m, 0.01), duration=0.1, **kw)


@pytest.mark.pure_python
def test_ten_samples_of_each_law_run_as_plain_python_too():
    """The loop, the steps and the inversion kernels as plain Python (NUMBA_DISABLE_JIT=1,
    the pure_python marker): a 10 ms run of each law completes with finite states."""
    for name, law in (("ballscrew", "pid"), ("hydraulic", "lqr"), ("ballscrew", "ctc")):
        m = MODELS[name]
        res = track(m, _step(m, 0.005), law, rate=1000.0, duration=0.01)
        assert res.status == "completed" and res.t.size == 11
        assert np.all(np.isfinite(res.x))


def test_motor_model_on_a_ballscrew_plant_runs_the_derived_plant():
    """A robustness run: the controller designed on the papers' motor model (no rotor
    inertia) drives the ball-screw plant; the matched model tracks better."""
    bs = MODELS["ballscrew"]
    lm = hd.BondGraphModel(hd.preset("yildiz2012"))
    traj = default_circle(lm)
    mismatched = track(lm, traj, "ctc", plant=bs, rate=1000.0, duration=1.2)
    matched = track(bs, traj, "ctc", rate=1000.0, duration=1.2)
    assert mismatched.info["loop"].startswith("compiled (derived")
    late = mismatched.t > 0.9
    e_mis = np.abs(mismatched.q - mismatched.q_des)[late, :3].max()
    e_mat = np.abs(matched.q - matched.q_des)[late, :3].max()
    assert e_mat < 0.2 * e_mis
