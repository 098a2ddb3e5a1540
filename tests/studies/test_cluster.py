"""A study on a separately started Dask cluster (``dask scheduler`` + two ``dask worker``
processes on 127.0.0.1, addressed by ``--scheduler``), one worker killed mid-study, and a
study interrupted and resumed: the Parquet results equal an uninterrupted run's, with no
sample lost or duplicated."""

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

import hexadyn as hd
from hexadyn.cli import main
from hexadyn.studies.store import BATCH_DIR, load_study

BIN = Path(sys.executable).parent
SRC = str(Path(hd.__file__).resolve().parents[1])


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _env():
    return {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", "")}


def _start(*args):
    return subprocess.Popen([str(BIN / "dask"), *args], env=_env(), start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip


def _stop(proc):
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)


def _wait_for_workers(address, n, timeout=120):
    from distributed import Client

    with Client(address, timeout=timeout) as c:
        c.wait_for_workers(n, timeout=timeout)


def _batches(out):
    return len(list((out / BATCH_DIR).glob("batch-*.parquet")))


@pytest.fixture
def cluster():
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    sched = _start("scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard")
    workers = [
        _start(
            "worker",
            address,
            "--nthreads",
            "1",
            "--nworkers",
            "1",
            "--no-dashboard",
            "--name",
            f"w{k}",
            "--host",
            "127.0.0.1",
        )  # fmt: skip
        for k in range(2)
    ]
    try:
        _wait_for_workers(address, 2)
        yield address, workers
    finally:
        for p in [*workers, sched]:
            _stop(p)


@pytest.mark.slow
def test_scheduler_address_and_a_killed_worker(tmp_path, write_study, cluster):
    address, workers = cluster
    f = write_study(tmp_path, samples=400, duration=0.5, top="batch_size = 20")
    ref = hd.run_study(f, out=tmp_path / "ref", workers=1, progress=False, log=print)
    out = tmp_path / "dask"
    cmd = [str(BIN / "hexadyn"), "study", str(f), "--out", str(out), "--scheduler", address,
           "--no-progress"]  # fmt: skip
    run = subprocess.Popen(cmd, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    deadline = time.monotonic() + 300
    while _batches(out) < 4 and time.monotonic() < deadline and run.poll() is None:
        time.sleep(0.2)
    assert run.poll() is None, "the study ended before a worker could be killed"
    _stop(workers[0])  # one worker dies with its batch in flight
    text = run.communicate(timeout=600)[0].decode()
    if run.returncode != 0:  # its batches failed for good: rerunning resumes
        assert "rerun" in text, text
        assert subprocess.run(cmd, env=_env(), timeout=600).returncode == 0
    df = load_study(out)
    assert list(df.index) == list(range(400))  # none lost, none twice
    pd.testing.assert_frame_equal(ref, df)
    assert (ref["status"] == "ok").all()


@pytest.mark.slow
def test_interrupted_study_resumes(tmp_path, write_study):
    f = write_study(tmp_path, samples=60, duration=0.5, top="batch_size = 4")
    out = tmp_path / "out"
    cmd = [str(BIN / "hexadyn"), "study", str(f), "--out", str(out), "--workers", "1",
           "--no-progress"]  # fmt: skip
    run = subprocess.Popen(cmd, env=_env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    while _batches(out) < 3 and run.poll() is None:
        time.sleep(0.1)
    run.send_signal(signal.SIGINT)  # Ctrl-C
    err = run.communicate(timeout=120)[1].decode()
    assert run.returncode == 130, err
    partial = _batches(out)
    assert 3 <= partial < 15
    assert main(["study", str(f), "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    ref = hd.run_study(f, workers=1, progress=False, log=print)
    pd.testing.assert_frame_equal(ref, load_study(out))


@pytest.mark.slow
def test_contract_monte_carlo_on_a_local_cluster(tmp_path, write_study):
    """The contract's 2 000-sample Monte Carlo of 1 s tracking on a LocalCluster of 2 worker
    processes: every sample once, every run "ok"."""
    f = write_study(tmp_path, samples=2000, duration=1.0)
    df = hd.run_study(f, out=tmp_path / "out", workers=2, progress=False, log=print)
    assert list(df.index) == list(range(2000))
    assert (df["status"] == "ok").all() and df["max_error"].notna().all()
