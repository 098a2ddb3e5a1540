"""Running studies (hexadyn.studies.runner): in this process, on a real LocalCluster of two
worker processes, resuming from the Parquet batches, refusing another study's folder."""

import numpy as np
import pandas as pd
import pytest

import hexadyn as hd
from hexadyn.errors import ConfigError
from hexadyn.studies.store import BATCH_DIR, batch_path, load_study


def _quiet(text):
    pass


def test_synchronous_run_and_resume(tmp_path, write_study):
    f = write_study(tmp_path, samples=6, top="batch_size = 2")
    out = tmp_path / "out"
    df = hd.run_study(f, out=out, workers=1, progress=False, log=_quiet)
    assert list(df.index) == list(range(6)) and df.index.name == "sample"
    assert list(df.columns) == ["m_p", "Kt", "max_error", "peak_voltage", "saturation_fraction",
                                "status", "message"]  # fmt: skip
    assert set(df["status"]) == {"ok"} and df.attrs["complete"]
    assert len(list((out / BATCH_DIR).glob("batch-*.parquet"))) == 3
    lost = batch_path(out, 1)
    lost.unlink()  # a batch that was in flight when the run stopped
    untouched = batch_path(out, 0).stat().st_mtime_ns
    notes = []
    again = hd.run_study(f, out=out, workers=1, progress=False, log=notes.append)
    assert "2 done already" in notes[-1]
    assert batch_path(out, 0).stat().st_mtime_ns == untouched  # skipped, not rewritten
    pd.testing.assert_frame_equal(df, again)
    pd.testing.assert_frame_equal(df, load_study(out))


def test_in_memory_run_matches_the_folder(tmp_path, write_study):
    f = write_study(tmp_path, samples=3, top="batch_size = 2")
    a = hd.run_study(f, workers=1, progress=False, log=_quiet)
    b = hd.run_study(f, out=tmp_path / "o", workers=1, progress=False, log=_quiet)
    pd.testing.assert_frame_equal(a, b)


def test_another_study_in_the_same_folder_refused(tmp_path, write_study):
    out = tmp_path / "out"
    hd.run_study(write_study(tmp_path, samples=2), out=out, workers=1, progress=False,
                 log=_quiet)  # fmt: skip
    other = write_study(tmp_path, samples=3)
    with pytest.raises(ConfigError, match="holds the results of another study"):
        hd.run_study(other, out=out, workers=1, progress=False, log=_quiet)
    df = hd.run_study(other, out=out, workers=1, progress=False, force=True, log=_quiet)
    assert len(df) == 3


def test_local_cluster_of_two_processes(tmp_path, write_study, local_client, monkeypatch):
    """The same results through a real LocalCluster (2 worker processes) as in-process, by
    client and by DASK_SCHEDULER_ADDRESS."""
    f = write_study(tmp_path, samples=8, top="batch_size = 2")
    ref = hd.run_study(f, out=tmp_path / "ref", workers=1, progress=False, log=_quiet)
    df = hd.run_study(f, local_client, out=tmp_path / "dask", progress=False, log=_quiet)
    pd.testing.assert_frame_equal(ref, df)
    monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", local_client.scheduler.address)
    notes = []
    by_env = hd.run_study(f, out=tmp_path / "env", progress=False, log=notes.append)
    assert notes[0].startswith(f"dask scheduler {local_client.scheduler.address}")
    pd.testing.assert_frame_equal(ref, by_env)
    workers = local_client.run(lambda: __import__("os").getpid())
    assert len(set(workers.values())) == 2


def test_pilot_chooses_the_batch_size(tmp_path, write_study):
    f = write_study(tmp_path, samples=40)
    notes = []
    df = hd.run_study(f, out=tmp_path / "o", workers=1, progress=False, log=notes.append,
                      batch_seconds=0.05)  # fmt: skip
    size = df.attrs["study"]["batch_size"]
    assert 1 <= size <= 10 and f"in {int(np.ceil(40 / size))} batches of {size}" in notes[-1]


def test_resume_keeps_the_recorded_batch_size(tmp_path, write_study):
    out = tmp_path / "out"
    hd.run_study(write_study(tmp_path, samples=4, top="batch_size = 2"), out=out, workers=1,
                 progress=False, log=_quiet)  # fmt: skip
    with pytest.raises(ConfigError, match="written in batches of 2"):
        hd.run_study(write_study(tmp_path, samples=4, top="batch_size = 3"), out=out,
                     workers=1, progress=False, log=_quiet)  # fmt: skip
