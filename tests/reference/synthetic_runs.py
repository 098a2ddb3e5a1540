"""Synthetic measured runs for the identification tests: a model whose parameters differ from
every preset, driven open loop by multisine voltages around its holding voltages and
simulated by hd.simulate; optional encoder and current noise."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd

#: the "true" rig: yildiz2012_damped with every identified parameter changed
TRUE_VALUES = {
    "m_p": 1.52,
    "I_P": np.diag([0.0205, 0.0198, 0.0101]),
    "I_b": 0.0066,
    "R_L": 0.09,
    "La": 0.0018,
    "Ra": 9.4,
    "Kt": 10.6,
}
FREQUENCIES = np.array(
    [[0.7, 1.9, 3.1], [0.9, 2.3, 3.7], [1.1, 2.9, 4.3], [1.3, 1.7, 4.9], [0.8, 2.1, 3.3],
     [1.2, 2.7, 4.1]]
)  # fmt: skip


def true_model():
    return hd.BondGraphModel(hd.preset("yildiz2012_damped")).with_params(**TRUE_VALUES)


def start_model():
    return hd.BondGraphModel(hd.preset("yildiz2012_damped"))


def multisine(model, t, amplitude=0.12, seed=0):
    ph = np.random.default_rng(seed).uniform(0, 2 * np.pi, FREQUENCIES.shape)
    s = np.sin(2 * np.pi * FREQUENCIES[None] * t[:, None, None] + ph[None]).sum(axis=2)
    return model.holding_voltages(model.platform.home) + amplitude * s


def synthetic_run(duration, *, noise=False, seed=0, fixed=True, dt=1e-3, model=None):
    """(Measurement, the true model) of an open-loop multisine run from home at rest."""
    model = model or true_model()
    t = np.arange(int(round(duration / dt)) + 1) * dt
    V = multisine(model, t, seed=seed)
    kw = {"fixed_step": dt} if fixed else {"rtol": 1e-11, "atol": 1e-13}
    res = hd.simulate(
        model, model.state(model.platform.home), hd.TimeSeries(t, V, kind="voltage"), t[-1],
        t_eval=t, **kw,
    )  # fmt: skip
    assert res.t[-1] == pytest.approx(t[-1])
    rng = np.random.default_rng(100 + seed)
    L, i = res.leg_lengths, res.currents
    if noise:
        L = L + rng.normal(0.0, 1e-5, L.shape)
        i = i + rng.normal(0.0, 1e-3, i.shape)
    return hd.Measurement(res.t, L, voltages=res.voltages, currents=i, name=f"run{seed}"), model


def true_value(model, name):
    from hexadyn.identification.parameters import ParameterSpace

    return float(ParameterSpace(model, [name]).start()[0])
