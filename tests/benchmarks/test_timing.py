"""benchmarks/_timing.py: the timing helper every benchmark uses measures what it says."""

from __future__ import annotations

import importlib.util
import time
from pathlib import Path

BENCH = Path(__file__).resolve().parents[2] / "benchmarks"


def _load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_median_us_measures_a_known_delay():
    timing = _load(BENCH / "_timing.py")
    us = timing.median_us(lambda: time.sleep(2e-3), number=3, repeat=3)
    assert 2e3 <= us < 2e4  # ≥ the 2 ms slept, per call, in µs
