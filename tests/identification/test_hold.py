"""Telling held from linear inputs by the currents' response (hexadyn.identification.hold)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.identification.hold import detect_hold
from reference.synthetic_runs import synthetic_run, true_model

FREQ = 2 * np.pi * np.array([0.7, 1.9, 3.1, 0.9, 2.3, 3.7])


@pytest.fixture(scope="module")
def held_log():
    """A closed loop on encoder readings with 10 µm noise (the command jitters from sample to
    sample, as on a rig), its voltages held between samples (compiled closed loop)."""
    from hexadyn.simulation.compiled_run import closed_loop

    model = true_model()
    plat = model.platform
    L0 = plat.inverse_kinematics(plat.home).lengths
    Vh = model.holding_voltages(plat.home)
    rng = np.random.default_rng(1)

    def controller(t, x):
        pose = hd.Pose.from_quaternion(x[:3], x[3:7], scalar_first=True)
        L = plat.inverse_kinematics(pose).lengths + rng.normal(0.0, 1e-5, 6)
        return Vh + 0.15 * np.sin(FREQ * t) - 1000.0 * (L - L0)

    run = closed_loop(model, model.state(plat.home), controller, 1000.0, 0.5, rtol=1e-10,
                      atol=1e-12)  # fmt: skip
    x = run.x
    pose = hd.Pose.from_quaternion(x[:, :3], x[:, 3:7], scalar_first=True)
    return (
        model,
        run.t,
        plat.inverse_kinematics(pose).lengths,
        np.vstack([run.u, run.u[-1:]]),
        x[:, 13:],
    )


def _noisy(L, i, seed=5):
    rng = np.random.default_rng(seed)
    return L + rng.normal(0, 1e-5, L.shape), i + rng.normal(0, 1e-3, i.shape)


def test_held_voltages_are_told_from_the_same_voltages_interpolated(held_log):
    model, t, L, V, i = held_log
    Ln, i_n = _noisy(L, i)
    held = detect_hold(t, Ln, V, i_n)
    assert held.hold == "zoh" and "held" in held.note
    # the same voltage samples, now interpolated linearly between samples
    sim = hd.simulate(model, model.state(model.platform.home), hd.TimeSeries(t, V), t[-1],
                      t_eval=t, fixed_step=1e-3)  # fmt: skip
    Ln, i_n = _noisy(sim.leg_lengths, sim.currents)
    lin = detect_hold(t, Ln, sim.voltages, i_n)
    assert lin.hold == "linear" and lin.evidence < -100.0 < held.evidence
    m = hd.Measurement(t, Ln, voltages=sim.voltages, currents=i_n)  # hold="auto"
    assert m.hold == "linear" and m.hold_note == lin.note


def test_what_cannot_be_told_stays_linear_with_a_reason():
    run, _ = synthetic_run(0.3)
    bare = hd.Measurement(run.t, run.leg_lengths, voltages=run.voltages)
    assert bare.hold == "linear" and "without currents" in bare.hold_note
    assert "linear assumed" in bare.hold_note
    forced = hd.Measurement(run.t, run.leg_lengths, forces=run.voltages)
    assert forced.hold == "linear" and "force inputs" in forced.hold_note
    given = hd.Measurement(run.t, run.leg_lengths, voltages=run.voltages, hold="zoh")
    assert given.hold == "zoh" and "given" in given.hold_note
    with pytest.raises(hd.StateError, match="'auto', 'linear' or 'zoh'"):
        hd.Measurement(run.t, run.leg_lengths, voltages=run.voltages, hold="held")


def test_smooth_voltages_leave_the_hold_undetermined():
    """A smooth multisine (V_{k+1} ≈ V_k against 1 mA of current noise) over 0.3 s decides
    nothing (over 1 s it shows the linear hold)."""
    run, _ = synthetic_run(0.3, noise=True)
    out = detect_hold(run.t, run.leg_lengths, run.voltages, run.currents)
    assert out.hold is None and "undetermined" in out.note
    assert abs(out.evidence) < 100.0
