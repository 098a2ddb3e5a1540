"""Atomic output files (hexadyn.output_files): whole or untouched, never a partial file."""

from __future__ import annotations

import errno
import os

import numpy as np
import pytest

from hexadyn.errors import ConfigError
from hexadyn.output_files import atomic_open, atomic_path, write_text
from hexadyn.tables import write_csv


def test_failure_mid_write_keeps_the_previous_file_and_no_temporary(tmp_path):
    target = tmp_path / "legs.csv"
    target.write_text("old content\n")
    with pytest.raises(RuntimeError), atomic_open(target) as fh:
        fh.write("t,x\n0,")
        raise RuntimeError("disk full half-way")
    assert target.read_text() == "old content\n"
    assert [p.name for p in tmp_path.iterdir()] == ["legs.csv"]


def test_full_disk_in_write_csv_names_the_file_and_keeps_the_old_one(tmp_path, monkeypatch):
    target = tmp_path / "out.csv"
    target.write_text("x\n1\n")
    calls = {"n": 0}
    real_writer = __import__("csv").writer

    class FullDisk:
        def __init__(self, fh):
            self.w = real_writer(fh)

        def writerow(self, row):
            calls["n"] += 1
            if calls["n"] > 3:
                raise OSError(errno.ENOSPC, "No space left on device")
            self.w.writerow(row)

    monkeypatch.setattr("hexadyn.tables.csv.writer", FullDisk)
    with pytest.raises(ConfigError, match=r"cannot write '.*out\.csv': No space left on device"):
        write_csv(target, ["x"], np.arange(10.0)[:, None])
    assert target.read_text() == "x\n1\n"
    assert [p.name for p in tmp_path.iterdir()] == ["out.csv"]


def test_missing_folder_is_reported_with_the_file_name(tmp_path):
    target = tmp_path / "nope" / "a.csv"
    with pytest.raises(ConfigError, match=r"cannot write '.*a\.csv': No such file"):
        write_text(target, "x")


def test_temporary_keeps_the_suffix_and_final_file_has_umask_permissions(tmp_path):
    target = tmp_path / "fig.png"
    with atomic_path(target) as tmp:
        assert tmp.parent == tmp_path and tmp.suffix == ".png" and tmp.exists()
        tmp.write_bytes(b"png")
    assert target.read_bytes() == b"png"
    mask = os.umask(0o022)
    os.umask(mask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~mask
