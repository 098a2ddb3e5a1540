"""The compiled segment replays against hd.simulate."""

from __future__ import annotations

import numpy as np

import hexadyn as hd
from hexadyn.identification.replay import replay_segments
from reference.synthetic_runs import multisine, true_model


def test_replay_equals_simulate_adaptive_and_fixed():
    model = true_model()
    t = np.arange(301) * 1e-3
    V = multisine(model, t)
    x0 = model.state(model.platform.home)
    ts = hd.TimeSeries(t, V, kind="voltage")
    ref = hd.simulate(model, x0, ts, t[-1], t_eval=t, rtol=1e-11, atol=1e-13)
    x, st = replay_segments(model, t, V, np.array([0]), np.array([300]), x0[None], rtol=1e-10,
                            atol=1e-12)  # fmt: skip
    assert st.tolist() == [0]
    assert np.abs(x[:, :13] - ref.x[:, :13]).max() < 1e-10
    assert np.abs(x[:, 13:] - ref.currents).max() < 1e-8
    fix = hd.simulate(model, x0, ts, t[-1], t_eval=t, fixed_step=1e-3)
    xf, _ = replay_segments(model, t, V, np.array([0]), np.array([300]), x0[None], fixed=True)
    assert np.abs(xf[:, :13] - fix.x[:, :13]).max() < 1e-12
    assert np.abs(xf[:, 13:] - fix.currents).max() < 1e-10


def test_segments_restart_from_their_own_states():
    model = true_model()
    t = np.arange(201) * 1e-3
    V = multisine(model, t)
    x0 = model.state(model.platform.home)
    whole, _ = replay_segments(model, t, V, np.array([0]), np.array([200]), x0[None], fixed=True)
    parts, st = replay_segments(
        model, t, V, np.array([0, 100]), np.array([100, 200]), np.stack([x0, whole[100]]),
        fixed=True,
    )  # fmt: skip
    assert st.tolist() == [0, 0]
    assert np.abs(parts - whole).max() < 1e-12
    kd = model.with_params(m_p=2.0).kernel_data
    other, _ = replay_segments(model, t, V, np.array([0]), np.array([200]), x0[None], fixed=True,
                               kernel_data=kd)  # fmt: skip
    direct, _ = replay_segments(model.with_params(m_p=2.0), t, V, np.array([0]), np.array([200]),
                                x0[None], fixed=True)  # fmt: skip
    assert np.array_equal(other, direct)


def test_held_inputs_equal_a_closed_loop_run():
    from hexadyn.simulation.compiled_run import closed_loop

    model = true_model()
    x0 = model.state(model.platform.home)
    Vh = model.holding_voltages(model.platform.home)

    def controller(t, x):
        return Vh + 0.2 * np.sin(2 * np.pi * 3.0 * t + np.arange(6)) - 50.0 * x[10:13].sum()

    run = closed_loop(model, x0, controller, 1000.0, 0.2, rtol=1e-11, atol=1e-13)
    U = np.vstack([run.u, run.u[-1:]])
    n = len(run.t) - 1
    x, st = replay_segments(model, run.t, U, np.array([0]), np.array([n]), x0[None],
                            rtol=1e-10, atol=1e-12, hold="zoh")  # fmt: skip
    assert st.tolist() == [0]
    assert np.abs(x[:, :13] - run.x[:, :13]).max() < 1e-10


def test_fixed_step_replay_of_held_inputs_resolves_the_current_transients():
    from hexadyn.simulation.compiled_run import closed_loop

    model = true_model()
    x0 = model.state(model.platform.home)
    Vh = model.holding_voltages(model.platform.home)

    def controller(t, x):
        return Vh + 0.2 * np.sin(2 * np.pi * 3.0 * t + np.arange(6))

    run = closed_loop(model, x0, controller, 1000.0, 0.2, rtol=1e-11, atol=1e-13)
    U = np.vstack([run.u, run.u[-1:]])
    n = len(run.t) - 1
    err = {}
    for sub in (1, 4):
        x, _ = replay_segments(model, run.t, U, np.array([0]), np.array([n]), x0[None],
                               fixed=True, hold="zoh", substeps=sub)  # fmt: skip
        err[sub] = np.abs(x[:, 13:] - run.x[:, 13:]).max()
    # one step per sample damps each 0.15 ms transient with R(-6.7) = 0.034 (exact 0.0012)
    assert err[4] < 0.05 * err[1] and err[4] < 1e-6
