"""Test configuration: deterministic Hypothesis profile, headless matplotlib, shared fixtures."""

import os
import sys
from pathlib import Path

import matplotlib
import pytest
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")

# the independent formulations the kernels are checked against: `from reference.x import ...`
sys.path.insert(0, str(Path(__file__).resolve().parent))

settings.register_profile(
    "ci",
    derandomize=True,
    max_examples=100,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.register_profile("dev", max_examples=50, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture(scope="module")
def model():
    """The papers' model on the ``yildiz2012`` preset, one per test module (modules that
    test another model define their own ``model``)."""
    import hexadyn as hd

    return hd.BondGraphModel(hd.preset("yildiz2012"))


@pytest.fixture(scope="module")
def damped():
    """The papers' model on the ``yildiz2012_damped`` preset, one per test module."""
    import hexadyn as hd

    return hd.BondGraphModel(hd.preset("yildiz2012_damped"))
