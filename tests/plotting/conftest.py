"""Shared runs of the plotting tests."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.plotting.motion import Motion, Panel


def _rising(n: int = 31) -> Motion:
    """yildiz2012 rising from z = 0.36 to 0.46 m (legs 0.357 → 0.449 m, near the 0.45 m
    maximum at the end) with a small roll."""
    t = np.linspace(0.0, 1.0, n)
    pose = np.zeros((n, 6))
    pose[:, 2] = 0.36 + 0.10 * t
    pose[:, 3] = 0.03 * np.sin(2 * np.pi * t)
    forces = np.c_[[10 + k * t for k in range(6)]].T
    panels = [Panel("height", "mm", {"z": 1e3 * pose[:, 2]})]
    return Motion(t, pose, hd.preset("yildiz2012"), forces, panels, "rising")


@pytest.fixture
def rising() -> Callable[..., Motion]:
    """A factory of the rising-platform run (a fresh Motion per call)."""
    return _rising
