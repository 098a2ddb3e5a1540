"""CSV input tables: reading a 10⁶-row ``t, V1..V6`` series (``simulate --inputs``,
:meth:`hexadyn.TimeSeries.from_csv`, vectorised by :func:`hexadyn.tables.read_csv_table`)
and a 10⁵-row pose table (``ik --csv``, :func:`hexadyn.tables.read_csv_columns`).

Rates are rows per CPU second of this process (``time.process_time``; the wall time, which
also counts the other processes of a loaded machine, is shown beside it).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from hexadyn.simulation.inputs import TimeSeries
from hexadyn.tables import read_csv_columns, write_csv

TARGET_ROWS_PER_S = 2e5  # 10⁶ rows in 5 s


def _best(fn, repeat: int = 2) -> tuple[float, float]:
    """(CPU s, wall s) of the fastest of ``repeat`` calls."""
    best = (np.inf, np.inf)
    for _ in range(repeat):
        c0, w0 = time.process_time(), time.perf_counter()
        fn()
        best = min(best, (time.process_time() - c0, time.perf_counter() - w0))
    return best


def _row(name: str, n: int, fn) -> tuple:
    cpu, wall = _best(fn)
    rate = n / cpu
    measured = f"{rate:.3g} rows/s ({cpu:.2f} s CPU, {wall:.2f} s wall)"
    return (name, measured, f"≥ {TARGET_ROWS_PER_S:.0e} rows/s", rate >= TARGET_ROWS_PER_S)


def run() -> list[tuple]:
    rng = np.random.default_rng(0)
    with tempfile.TemporaryDirectory() as folder:
        series, poses = Path(folder) / "inputs.csv", Path(folder) / "poses.csv"
        n, m = 1_000_000, 100_000
        volts = 3.357 + rng.normal(0, 0.01, (n, 6))
        names = ["t", "V1", "V2", "V3", "V4", "V5", "V6"]
        write_csv(series, names, np.c_[np.arange(n) * 1e-5, volts])
        pose = rng.normal(0, 0.01, (m, 6)) + [0, 0, 0.4, 0, 0, 0]
        write_csv(poses, ["x", "y", "z", "a", "b", "c"], pose)
        return [
            _row("TimeSeries.from_csv, 10⁶ rows × 7", n, lambda: TimeSeries.from_csv(series)),
            _row("read_csv_columns, 10⁵ × 6", m, lambda: read_csv_columns(poses, list("xyzabc"))),
        ]


if __name__ == "__main__":
    for r in run():
        print(r)
