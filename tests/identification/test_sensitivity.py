"""The sensitivities integrated along a replay against central differences of replays."""

from __future__ import annotations

import numpy as np
import pytest

from hexadyn.identification.parameters import ParameterSpace
from hexadyn.identification.replay import replay_segments
from hexadyn.identification.sensitivity import replay_with_sensitivities
from hexadyn.simulation import problem_data as pd
from reference.synthetic_runs import multisine, true_model

NAMES = ["m_p", "I_xx", "R_L", "La", "Ra", "Kt"]
#: initial-state columns: twist (7, 8, 12), currents (13, 16), position (0)
STATES = [7, 8, 12, 13, 16, 0]


def _pack(model, space, phi):
    return pd.pack(model.platform, "voltage", stroke=None, cond_limit=1e300,
                   kernel_data=space.kernel_data(phi))  # fmt: skip


@pytest.mark.parametrize("hold", ["linear", "zoh"])
def test_sensitivities_match_central_differences_of_replays(hold):
    model = true_model()
    n = 200
    t = np.arange(n + 1) * 1e-3
    V = multisine(model, t)
    x0 = model.state(model.platform.home)
    first, last = np.array([0, 101]), np.array([100, n])
    ref, _ = replay_segments(model, t, V, np.array([0]), np.array([n]), x0[None], fixed=True,
                             hold=hold)  # fmt: skip
    x0s = ref[first].copy()
    x0s[:, 13:] += 0.01  # an electrical transient at each start
    space = ParameterSpace(model, NAMES)
    phi = space.start()
    p = len(NAMES)
    dphi = 1e-7 * np.abs(phi)
    data_p = np.array([_pack(model, space, phi + dphi[j] * np.eye(p)[j]) for j in range(p)])
    S0 = np.zeros((2, 19, p + len(STATES)))
    for c, i in enumerate(STATES):
        S0[:, i, p + c] = 1.0
    x, S, st = replay_with_sensitivities(
        model, t, V, first, last, x0s, S0, _pack(model, space, phi), data_p, dphi, hold=hold
    )
    assert st.tolist() == [0, 0]
    xr, _ = replay_segments(model, t, V, first, last, x0s, fixed=True, hold=hold,
                            kernel_data=space.kernel_data(phi))  # fmt: skip
    assert np.nanmax(np.abs(x - xr)) == 0.0  # the same replay

    def replay(x0v, ph):
        return replay_segments(model, t, V, first, last, x0v, fixed=True, hold=hold,
                               kernel_data=space.kernel_data(ph))[0]  # fmt: skip

    for c in range(p + len(STATES)):
        if c < p:
            h = 1e-5 * abs(phi[c])
            e = np.eye(p)[c] * h
            fd = (replay(x0s, phi + e) - replay(x0s, phi - e)) / (2 * h)
        else:
            i, h = STATES[c - p], 1e-6
            a, b = x0s.copy(), x0s.copy()
            a[:, i] += h
            b[:, i] -= h
            fd = (replay(a, phi) - replay(b, phi)) / (2 * h)
        # J frozen per sample interval: second order in the 1 ms sample period; measured
        # 3e-5 (parameters, twists, currents) and 7e-4 for the position column (there the
        # differences of replays carry the Newton tolerance 1e-13 over the 1e-6 m step)
        tol = 3e-3 if c >= p and STATES[c - p] < 3 else 1e-4
        S_c = S[:, :, c]  # per unit parameter (steps = dphi) or initial state
        for block in (slice(0, 7), slice(7, 13), slice(13, 19)):
            scale = np.nanmax(np.abs(fd[:, block]))
            err = np.nanmax(np.abs(S_c[:, block] - fd[:, block]))
            assert err <= tol * scale, (hold, c, block, err / scale)


@pytest.mark.pure_python
def test_a_short_replay_with_sensitivities_runs_and_matches():
    """The same source without the JIT (make test runs this with NUMBA_DISABLE_JIT=1)."""
    model = true_model()
    t = np.arange(5) * 1e-3
    V = multisine(model, t)
    x0 = model.state(model.platform.home)[None]
    space = ParameterSpace(model, ["m_p"])
    phi = space.start()
    S0 = np.zeros((1, 19, 2))
    S0[0, 7, 1] = 1.0
    one, last = np.array([0]), np.array([4])
    _, S, st = replay_with_sensitivities(
        model, t, V, one, last, x0, S0, _pack(model, space, phi),
        _pack(model, space, phi * (1 + 1e-7))[None], 1e-7 * phi, hold="zoh",
    )  # fmt: skip
    assert st.tolist() == [0]
    h = 1e-6
    a, b = x0.copy(), x0.copy()
    a[0, 7] += h
    b[0, 7] -= h
    xa = replay_segments(model, t, V, one, last, a, fixed=True, hold="zoh")[0]
    xb = replay_segments(model, t, V, one, last, b, fixed=True, hold="zoh")[0]
    fd = (xa - xb) / (2 * h)
    assert np.abs(S[:, :, 1] - fd).max() <= 1e-4 * np.abs(fd).max()
    pa = replay_segments(model, t, V, one, last, x0, fixed=True, hold="zoh",
                         kernel_data=space.kernel_data(phi * (1 + 1e-5)))[0]  # fmt: skip
    pb = replay_segments(model, t, V, one, last, x0, fixed=True, hold="zoh",
                         kernel_data=space.kernel_data(phi * (1 - 1e-5)))[0]  # fmt: skip
    fdp = (pa - pb) / (2e-5 * phi[0])
    assert np.abs(S[:, :, 0] - fdp).max() <= 1e-4 * np.abs(fdp).max()
