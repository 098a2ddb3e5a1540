"""Running a study on Dask: local by default, any cluster by address; resumable Parquet output.

:func:`run_study` splits the samples into batches (one Dask task each), sends every batch the
study's JSON spec and its rows (:mod:`hexadyn.studies.tasks`), and writes each finished batch
as one Parquet file ``DIR/batches/batch-NNNNNN.parquet`` (atomically: a file is there
complete or not at all). ``DIR/study.json`` records the study and the batch size; rerunning
the same study on the same folder skips the batches already written, so a killed worker, a
lost connection or Ctrl-C costs at most the batches in flight.

Where the work runs:

* ``client`` given (a ``distributed.Client`` or a scheduler address): that cluster, unchanged;
* else ``DASK_SCHEDULER_ADDRESS`` if set;
* else ``workers == 1``: in this process, no Dask at all;
* else a ``distributed.LocalCluster`` of ``workers`` single-threaded processes (default one
  per core), started and closed here.

The batch size: the study's ``batch_size``, else the one recorded in ``DIR/study.json``, else
chosen from a timed pilot of a few samples so that a batch takes about ``batch_seconds``
(default 2 s: the scheduler's few milliseconds per task are then well under 1 % of the run),
and no larger than a quarter of each worker's share (so the batches spread over every worker).
"""

from __future__ import annotations

import json
import logging
import math
import os
import shutil
import sys
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from hexadyn.errors import ConfigError, SimulationError
from hexadyn.output_files import write_text
from hexadyn.studies.description import Study, load_study_file
from hexadyn.studies.store import BATCH_DIR, MANIFEST, batch_path, load_study, write_batch
from hexadyn.studies.tasks import run_batch, spec_of, task_for

__all__ = ["cluster", "run_study"]


def _as_study(study: Study | str | Path | Mapping[str, Any]) -> Study:
    if isinstance(study, Study):
        return study
    if isinstance(study, str | Path):
        return load_study_file(study)
    if isinstance(study, Mapping):
        return Study.from_dict(study)
    raise ConfigError(f"study must be a Study, a study.toml path or a mapping, got {study!r}")


def _timed_pilot(spec: str, samples: np.ndarray, columns: dict) -> float:
    """Seconds per sample of a warm batch (one sample first, to load the kernels)."""
    run_batch(spec, samples[:1], {k: v[:1] for k, v in columns.items()})
    t0 = time.perf_counter()
    run_batch(spec, samples, columns)
    return (time.perf_counter() - t0) / len(samples)


@contextmanager
def cluster(client: Any, workers: int | None, log: Callable[[str], None]) -> Iterator[Any]:
    """The Dask client to use (None: run in this process)."""
    address = client if isinstance(client, str) else os.environ.get("DASK_SCHEDULER_ADDRESS")
    if client is not None and not isinstance(client, str):
        yield client
        return
    if workers is not None and (isinstance(workers, bool) or workers < 1):
        raise ConfigError(f"workers = {workers!r} must be an integer >= 1")
    try:
        from distributed import Client, LocalCluster
    except ImportError:  # pragma: no cover - the optional dependency
        if address or workers != 1:
            raise ConfigError(
                "running a study on Dask needs dask[distributed]: pip install 'hexadyn[studies]' "
                "(or run it in this process: --workers 1)"
            ) from None
        yield None
        return
    if address:
        with Client(address) as c:
            log(f"dask scheduler {address}; dashboard {c.dashboard_link}")
            yield c
        return
    if workers == 1:
        yield None
        return
    n = workers or os.cpu_count() or 1
    with (
        LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",
            silence_logs=logging.CRITICAL,  # no heartbeat and nanny chatter at shutdown
        ) as cluster,  # fmt: skip
        Client(cluster) as c,
    ):
        log(f"dask LocalCluster: {n} worker processes; dashboard {c.dashboard_link}")
        yield c


def _n_workers(client: Any) -> int:
    if client is None:
        return 1
    return max(1, len(client.scheduler_info().get("workers", {})))


def _prepare_out(out: Path, study: Study, force: bool) -> dict[str, Any] | None:
    """The recorded manifest of ``out`` (None for a new folder); refuses another study's
    folder unless ``force`` (which clears it)."""
    manifest = out / MANIFEST
    if not manifest.exists():
        if (out / BATCH_DIR).exists() and any((out / BATCH_DIR).iterdir()):
            if not force:
                raise ConfigError(f"{out} holds batch files but no {MANIFEST}; use --force")
            shutil.rmtree(out / BATCH_DIR)
        return None
    try:
        rec = json.loads(manifest.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise ConfigError(f"{manifest}: unreadable study record ({exc})") from exc
    if rec.get("fingerprint") == study.fingerprint:
        return rec
    if not force:
        raise ConfigError(
            f"{out} holds the results of another study ({rec.get('name', '?')}, "
            f"fingerprint {rec.get('fingerprint')} != {study.fingerprint}); "
            "use another --out or --force to replace them"
        )
    shutil.rmtree(out / BATCH_DIR, ignore_errors=True)
    manifest.unlink()
    return None


def run_study(
    study: Study | str | Path | Mapping[str, Any],
    client: Any = None,
    *,
    out: str | Path | None = None,
    workers: int | None = None,
    progress: bool = True,
    force: bool = False,
    batch_seconds: float = 2.0,
    log: Callable[[str], None] | None = None,
):
    """Run every sample of a study; returns the results (:func:`load_study`'s DataFrame).

    Parameters
    ----------
    study : Study, a study.toml path or its mapping
    client : distributed.Client, a scheduler address ("tcp://host:8786") or None
        None: ``DASK_SCHEDULER_ADDRESS`` if set, else a LocalCluster of ``workers``
        processes (``workers == 1``: in this process).
    out : folder, optional
        Results folder (``study.json`` + one Parquet file per batch); rerunning on it
        resumes. None: the results are only returned.
    workers : int, optional
        Worker processes of the LocalCluster (default one per core).
    progress : bool
        A tqdm bar: samples done, rate, ETA.
    force : bool
        Replace the results of another study in ``out``.
    batch_seconds : float, s
        The target run time of one batch when the batch size is chosen by a pilot.
    log : callable, optional
        Receives the one-line notes (dashboard address, batch plan); default stderr.

    Returns
    -------
    pandas.DataFrame
        One row per sample (index ``sample``): the varied values, the kept metrics,
        ``passed`` (with limits), ``status``, ``message``.

    Raises
    ------
    SimulationError
        When batches failed at the cluster level (a worker killed too often): the other
        batches are written; rerun to complete the study.
    """
    import pandas as pd

    study = _as_study(study)
    say = log or (lambda text: print(text, file=sys.stderr))
    if not (math.isfinite(batch_seconds) and batch_seconds > 0):
        raise ConfigError(f"batch_seconds = {batch_seconds} must be > 0")
    spec = spec_of(study)
    task_for(spec)  # checks the task before any cluster starts
    outp = Path(out) if out is not None else None
    record = None
    if outp is not None:  # the folder is made once the cluster is up: none after a failure
        if outp.exists() and not outp.is_dir():
            raise ConfigError(f"results folder {str(outp)!r} is a file; give a folder")
        record = _prepare_out(outp, study, force)
    n = study.size
    design = study.design()
    samples = np.arange(n, dtype=np.int64)
    frames: list[pd.DataFrame] = []
    with cluster(client, workers, say) as c:
        size = study.batch_size or (record or {}).get("batch_size")
        if record is not None and size != record.get("batch_size"):
            raise ConfigError(
                f"batch_size = {size} but {outp} was written in batches of "
                f"{record.get('batch_size')}; keep it, or use another --out (or --force)"
            )
        if size is None:
            k = min(n, task_for(spec).pilot_size)
            cols = {name: v[:k] for name, v in design.items()}
            if c is None:
                per_sample = _timed_pilot(spec, samples[:k], cols)
            else:
                per_sample = c.submit(_timed_pilot, spec, samples[:k], cols, pure=False).result()
            share = math.ceil(n / (4 * _n_workers(c)))
            size = int(max(1, min(share, round(batch_seconds / max(per_sample, 1e-9)))))
        size = int(size)
        if outp is not None and record is None:
            rec = {**study.to_dict(), "fingerprint": study.fingerprint, "batch_size": size,
                   "size": n}  # fmt: skip
            outp.mkdir(parents=True, exist_ok=True)
            write_text(outp / MANIFEST, json.dumps(rec, indent=1, default=str))
            (outp / BATCH_DIR).mkdir(exist_ok=True)
        n_batches = math.ceil(n / size)
        todo = [
            i for i in range(n_batches) if outp is None or not batch_path(outp, i).exists()
        ]  # fmt: skip
        done = sum(min(size, n - i * size) for i in range(n_batches)) - sum(
            min(size, n - i * size) for i in todo
        )
        say(
            f"{study.name}: {n} samples in {n_batches} batches of {size}"
            + (f"; {n_batches - len(todo)} done already" if len(todo) < n_batches else "")
        )

        def rows(i: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
            a, b = i * size, min(n, (i + 1) * size)
            return samples[a:b], {k: v[a:b] for k, v in design.items()}

        def finish(i: int, columns: Mapping[str, Any]) -> None:
            if outp is not None:
                write_batch(batch_path(outp, i), columns)
            else:
                frames.append(pd.DataFrame(dict(columns)))

        failed: list[str] = []
        bar = _bar(n, done, study.name, progress)
        try:
            if c is None:
                for i in todo:
                    s, cols = rows(i)
                    finish(i, run_batch(spec, s, cols))
                    bar.update(len(s))
            else:
                failed = _run_on_cluster(c, spec, study.fingerprint, todo, rows, finish, bar)
        finally:
            bar.close()
    if failed:
        raise SimulationError(
            f"study incomplete: {len(failed)} of {n_batches} batches failed ({failed[0]}); "
            "rerun the same command to run the missing batches"
        )
    if outp is not None:
        return load_study(outp)
    if not frames:
        return pd.DataFrame()
    return pd.concat(frames).sort_values("sample").set_index("sample")


def _run_on_cluster(c, spec, fingerprint, todo, rows, finish, bar) -> list[str]:
    """Submit the batches, write each as it finishes; the descriptions of failed batches."""
    from distributed import as_completed

    futures = {}
    for i in todo:
        s, cols = rows(i)
        fut = c.submit(run_batch, spec, s, cols, key=f"hexadyn-study-{fingerprint}-{i:06d}")
        futures[fut] = (i, len(s))
    failed: list[str] = []
    try:
        for fut in as_completed(list(futures)):
            i, count = futures[fut]
            try:
                columns = fut.result()
            except Exception as exc:  # a killed worker (KilledWorker), a lost connection
                failed.append(f"batch {i}: {type(exc).__name__}: {exc}".replace("\n", " "))
                continue
            finish(i, columns)
            fut.release()
            bar.update(count)
    except BaseException:
        c.cancel(list(futures))
        raise
    return failed


class _NoBar:
    def update(self, n: int) -> None:
        pass

    def close(self) -> None:
        pass


def _bar(total: int, initial: int, desc: str, enabled: bool):
    if not enabled:
        return _NoBar()
    try:
        from tqdm import tqdm
    except ImportError:  # the bar is optional: hexadyn[progress]
        return _NoBar()
    return tqdm(total=total, initial=initial, desc=desc, unit="sample", smoothing=0.1)
