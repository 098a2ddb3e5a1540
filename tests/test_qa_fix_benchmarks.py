"""QA fix: the benchmarks share one timing helper, benchmarks/_timing.py."""

from __future__ import annotations

import importlib.util
import re
import time
from pathlib import Path

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"


def _load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_median_us_measures_a_known_delay():
    timing = _load(BENCH / "_timing.py")
    us = timing.median_us(lambda: time.sleep(2e-3), number=3, repeat=3)
    assert 2e3 <= us < 2e4  # ≥ the 2 ms slept, per call, in µs


def test_no_bench_module_keeps_its_own_median_us():
    for path in sorted(BENCH.glob("bench_*.py")):
        if path.name == "bench_fast.py":  # the performance engineer's file (not touched here)
            continue
        src = path.read_text(encoding="utf-8")
        assert "def _median_us" not in src, path.name
        if re.search(r"\bmedian_us\(", src):
            assert "from _timing import median_us" in src, path.name
