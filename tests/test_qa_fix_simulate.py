"""QA-audit fixes in hexadyn.simulate and ``hexadyn simulate`` (one test per finding)."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.dynamics import model as dyn_model

sim = importlib.import_module("hexadyn.simulate")  # the module (hd.simulate is the function)


def test_state_slices_come_from_the_dynamics_model():
    for name in ("POS", "QUAT", "OMEGA", "VEL", "TWIST", "CURRENT", "N_STATE"):
        assert getattr(sim, name) is getattr(dyn_model, name), name
