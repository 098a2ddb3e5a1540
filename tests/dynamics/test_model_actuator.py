"""The actuator side of BondGraphModel (hexadyn.dynamics.model_actuator): the state layout
``state_names`` is the one the model's methods take, for every actuator."""

from __future__ import annotations

import numpy as np

import hexadyn as hd
from hexadyn.actuators import BallScrew, IdealForce
from hexadyn.bondgraph import derive, stewart_graph
from hexadyn.dynamics.state import STATE_NAMES

BASE = hd.BondGraphModel(hd.preset("yildiz2012_damped"))


def test_a_force_source_keeps_the_compiled_19_entry_layout():
    forced = BASE.with_actuator(IdealForce())
    no_motor = BASE.with_params(La=None, Ra=None, Kt=None)  # force mode by default
    assert isinstance(no_motor.actuator, IdealForce)
    home = BASE.platform.home
    F = BASE.holding_forces(home)
    for model in (forced, no_motor):
        x = model.state(home, np.full(6, 0.1))
        names = model.state_names
        assert names == STATE_NAMES
        assert len(x) == len(names) == len(model.rhs_force(0.0, x, F))
        assert model.jacobian_force(0.0, x, F).shape == (len(names), len(names))
        # the currents are inert in force mode
        assert np.all(model.rhs_force(0.0, x, F)[13:] == 0.0)
    # the derived force graph has no current states: the first 13 of the model's layout
    d = derive(stewart_graph(forced, view="full", drive="force"))
    assert d.state_names == forced.state_names[:13]


def test_a_foreign_actuator_gives_its_derived_layout():
    model = BASE.with_actuator(BallScrew(0.005, 2e-6, 0.05, BASE.params.Ra, BASE.params.La))
    d = derive(stewart_graph(model, "full"))
    assert model.state_names == d.state_names
    assert BASE.state_names == STATE_NAMES == derive(stewart_graph(BASE, "full")).state_names
