"""Timing helper shared by the ``bench_*.py`` modules (not a benchmark itself).

``benchmarks/run.py`` and ``python benchmarks/bench_<area>.py`` both put this folder on
``sys.path``, so the modules import it as ``from _timing import median_us`` (or ``best_s``).
"""

from __future__ import annotations

import time
import timeit
from collections.abc import Callable

import numpy as np


def median_us(fn: Callable[[], object], number: int, repeat: int = 7) -> float:
    """Median wall time of one call of ``fn``, µs.

    ``repeat`` timings of ``number`` back-to-back calls each (:func:`timeit.repeat`, the
    ``time.perf_counter`` clock); the median of the per-call times of the repeats.
    """
    if number < 1 or repeat < 1:
        raise ValueError(f"number and repeat must be >= 1, got {number}, {repeat}")
    times = timeit.repeat(fn, number=number, repeat=repeat)
    return float(np.median(times)) / number * 1e6


def best_s(fn: Callable[[], object], repeat: int = 3) -> float:
    """Best (shortest) wall time of ``repeat`` single calls of ``fn``, s (``time.perf_counter``)."""
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best
