"""Start-up costs: numba's compile of the model kernels into an empty cache (a subprocess
with its own ``NUMBA_CACHE_DIR``) and the warm start from that cache; with
``HEXADYN_BENCH_REPRODUCE=1`` also ``hexadyn reproduce`` (= ``make demo``) from an empty
numba cache and warm (a minute or two).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

_START = r"""
import time
t0 = time.perf_counter()
import numpy as np, hexadyn as hd
m = hd.BondGraphModel(hd.preset("yildiz2012"))
x0 = m.state(m.platform.home)
m.rhs(0.0, x0, np.ones(6)); m.jacobian(0.0, x0, np.ones(6))
res = hd.simulate(m, x0, hd.scenario(1).voltages, 0.01)
print(time.perf_counter() - t0)
"""


def _start_s(cache: str) -> float:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
    out = subprocess.run(
        [sys.executable, "-c", _START], env=env, capture_output=True, text=True, timeout=600,
        check=True,
    )  # fmt: skip
    return float(out.stdout.split()[-1])


def run() -> list[tuple]:
    rows = []
    with tempfile.TemporaryDirectory() as cache:
        cold = _start_s(cache)
        warm = _start_s(cache)
    rows.append(("import + model + rhs/jacobian + simulate, empty numba cache",
                 f"{cold:.1f} s", "(for scale)", None))  # fmt: skip
    rows.append(("the same, warm numba cache", f"{warm:.2f} s", "≤ 2 s", warm <= 2.0))
    if os.environ.get("HEXADYN_BENCH_REPRODUCE") != "1":
        rows.append(("hexadyn reproduce", "set HEXADYN_BENCH_REPRODUCE=1 (minutes)", "-", None))
        return rows
    exe = str(Path(sys.executable).with_name("hexadyn"))
    with tempfile.TemporaryDirectory() as out_dir, tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label, bound in (("empty numba cache", 90.0), ("warm", 15.0)):
            t0 = time.perf_counter()
            done = subprocess.run([exe, "reproduce", "--out", out_dir, "--quiet"],
                                  capture_output=True, timeout=1200, env=env)  # fmt: skip
            w = time.perf_counter() - t0
            ok = done.returncode == 0 and w <= bound
            value = f"{w:.1f} s" if done.returncode == 0 else f"failed (exit {done.returncode})"
            rows.append((f"hexadyn reproduce, {label}", value, f"≤ {bound:g} s", ok))
    return rows


if __name__ == "__main__":
    for row in run():
        print(" | ".join(str(c) for c in row))
