"""Study machinery benchmark (:mod:`hexadyn.studies`): a Monte Carlo of the computed-torque
loop (the README's study, 0.5 s of the 20 mm circle at 1 kHz per sample, m_p and Kt varied).

* per-sample overhead: ``run_study`` in this process (``workers=1``: the design, the JSON
  spec, the timed pilot that picks the batch size, the per-batch Parquet files, the reload
  into one DataFrame) against the same samples as plain ``track()`` calls in a loop; target
  < 5 % of the task time;
* the scheduler's cost per task: the round trip of a no-op task on the LocalCluster,
  against the runner's default batch of 2 s of work; target < 5 %;
* throughput with 2 LocalCluster worker processes against 1 (both clusters started and
  warmed before the timed study, so the ratio is the machinery's, not the start-up's);
  target ≥ 1.7× on a 2-core machine. On a machine shared with other work the ratio falls
  with the load: the row shows the measured figure.

Run alone: ``.venv/bin/python benchmarks/bench_studies.py``.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

from hexadyn.control.closed_loop import default_circle, track
from hexadyn.control.tracking import design_gains
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.geometry.presets import preset
from hexadyn.studies.description import Study, Vary
from hexadyn.studies.runner import run_study
from hexadyn.studies.tasks import Task

OVERHEAD_TARGET = 0.05
SPEEDUP_TARGET = 1.7
DURATION = 0.5  # s of tracking per sample
BATCH_SECONDS = 2.0  # the runner's default batch length


def _study(samples: int, seed: int = 1) -> Study:
    return Study(
        rig="yildiz2012", task={"kind": "track", "duration": DURATION}, samples=samples,
        seed=seed, vary=[Vary("m_p", distribution="normal", mean=1.387, std=0.1),
                         Vary("Kt", low=10.0, high=12.0)],
        metrics=("max_error", "peak_voltage", "saturation_fraction"),
    )  # fmt: skip


def _bare(study: Study) -> float:
    """The same samples as plain track() calls (what a user's own loop would do), s."""
    model = BondGraphModel(preset("yildiz2012"))
    traj, gains = default_circle(model), design_gains(20.0, 1.0)
    d = study.design()
    t0 = time.perf_counter()
    for m_p, kt in zip(d["m_p"], d["Kt"], strict=True):
        plant = model.with_params(m_p=float(m_p), Kt=float(kt))
        res = track(model, traj, "ctc", plant=plant, duration=DURATION, rate=1000.0, gains=gains)
        res.metrics()
    return time.perf_counter() - t0


def _noop(k: int) -> int:
    return k


def _on_cluster(n_workers: int, study: Study, out: Path) -> tuple[float, float]:
    """(wall time of the study on a warm LocalCluster, s; the round trip of one no-op task
    submitted and gathered one after another, s: the scheduler's cost per task)."""
    from distributed import Client, LocalCluster

    with (
        LocalCluster(n_workers=n_workers, threads_per_worker=1, dashboard_address=":0") as lc,
        Client(lc) as c,
    ):
        run_study(_study(4 * n_workers, seed=9), c, progress=False, log=lambda t: None)  # warm
        t0 = time.perf_counter()
        run_study(study, c, out=out, progress=False, log=lambda t: None)
        wall = time.perf_counter() - t0
        t0 = time.perf_counter()
        for k in range(50):
            c.submit(_noop, k, pure=False).result()
        return wall, (time.perf_counter() - t0) / 50


def _timed_study(study: Study, out: Path) -> tuple[float, float]:
    """(wall time of run_study in this process, time spent inside the task's own batch
    loop outside the pilot), s: both from the same run, so the machine's varying load
    cancels out of their difference. The track task uses the base class's batch loop."""
    calls: list[float] = []
    original = Task.run_batch

    def timed(self, columns, samples):
        t0 = time.perf_counter()
        try:
            return original(self, columns, samples)
        finally:
            calls.append(time.perf_counter() - t0)

    Task.run_batch = timed
    try:
        t0 = time.perf_counter()
        run_study(study, workers=1, out=out, progress=False, log=lambda t: None)
        wall = time.perf_counter() - t0
    finally:
        Task.run_batch = original
    return wall, sum(calls[2:])  # calls 0 and 1: the pilot (one sample, then a few)


def run():
    n = 200
    study = _study(n)
    with tempfile.TemporaryDirectory() as tmp:
        run_study(_study(2, seed=5), workers=1, progress=False, log=lambda t: None)  # warm
        bare = _bare(study)
        wall, inside = _timed_study(study, Path(tmp) / "sync")
        overhead = (wall - inside) / inside
        big = _study(400, seed=2)
        t1, _ = _on_cluster(1, big, Path(tmp) / "one")
        t2, per_task = _on_cluster(2, big, Path(tmp) / "two")
    load = os.getloadavg()[0]
    return [
        (f"track task, {DURATION:g} s at 1 kHz, plain loop", f"{1e3 * bare / n:.1f} ms/sample",
         "-", None),
        ("study machinery overhead per sample (workers=1)",
         f"{100 * overhead:.1f} % ({1e3 * (wall - inside) / n:.2f} ms)",
         f"< {100 * OVERHEAD_TARGET:g} %", overhead < OVERHEAD_TARGET),
        ("Dask cost per task (no-op round trip) / 2 s batch",
         f"{1e3 * per_task:.1f} ms = {100 * per_task / BATCH_SECONDS:.2f} %",
         f"< {100 * OVERHEAD_TARGET:g} %", per_task / BATCH_SECONDS < OVERHEAD_TARGET),
        ("throughput, LocalCluster 1 worker", f"{400 / t1:.1f} samples/s", "-", None),
        (f"throughput 2 workers / 1 (load avg {load:.1f} on {os.cpu_count()} cores)",
         f"{t1 / t2:.2f}x", f">= {SPEEDUP_TARGET}x", t1 / t2 >= SPEEDUP_TARGET),
    ]  # fmt: skip


if __name__ == "__main__":
    for row in run():
        print(row)
