"""The results folder of a study: ``study.json`` and one Parquet file per batch.

::

    DIR/study.json                     the study (rig included), its fingerprint, batch size
    DIR/batches/batch-000000.parquet   one row per sample: sample, varied values, metrics,
    DIR/batches/batch-000001.parquet   passed (with limits), status, message
    ...

Each batch file is written atomically (:func:`hexadyn.output_files.atomic_path`), so a file
present is complete; :func:`load_study` reads them all into one pandas DataFrame.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from hexadyn.errors import ConfigError
from hexadyn.output_files import atomic_path

__all__ = ["BATCH_DIR", "MANIFEST", "batch_path", "load_study", "read_manifest", "write_batch"]

#: the study record of a results folder, and the folder of the batch files
MANIFEST = "study.json"
BATCH_DIR = "batches"


def batch_path(out: Path, index: int) -> Path:
    """The Parquet file of batch ``index``."""
    return Path(out) / BATCH_DIR / f"batch-{index:06d}.parquet"


def write_batch(path: Path, columns: Mapping[str, Any]) -> None:
    """One batch's columns as a Parquet file, atomically."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.table({k: np.asarray(v) for k, v in columns.items()})
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp)


def read_manifest(out: str | Path) -> dict[str, Any]:
    """The ``study.json`` of a results folder."""
    path = Path(out) / MANIFEST
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ConfigError(f"{out} is not a study results folder (no {MANIFEST})") from None
    except (OSError, json.JSONDecodeError) as exc:
        raise ConfigError(f"{path}: unreadable study record ({exc})") from exc


def load_study(out: str | Path):
    """The results of a study folder as a pandas DataFrame.

    One row per finished sample, indexed by ``sample`` (0 … size − 1): the varied values,
    the kept metrics, ``passed`` (when the study has limits), ``status`` ("ok", "stopped",
    "error") and ``message``. ``df.attrs["study"]`` is the study record, ``df.attrs["size"]``
    the number of samples of the whole study and ``df.attrs["complete"]`` whether every
    sample is there (False while batches are missing: rerun the study to finish it).

    Examples
    --------
    >>> import hexadyn as hd
    >>> hd.load_study("no/such/folder")
    Traceback (most recent call last):
    ...
    hexadyn.errors.ConfigError: no/such/folder is not a study results folder (no study.json)
    """
    import pandas as pd
    import pyarrow.parquet as pq

    rec = read_manifest(out)
    files = sorted((Path(out) / BATCH_DIR).glob("batch-*.parquet"))
    frames = [pq.read_table(f).to_pandas() for f in files]
    if frames:
        df = pd.concat(frames, ignore_index=True).sort_values("sample")
    else:
        df = pd.DataFrame({"sample": np.zeros(0, dtype=np.int64)})
    dup = df["sample"].duplicated()
    if dup.any():
        raise ConfigError(f"{out}: sample {int(df['sample'][dup].iloc[0])} appears twice")
    df = df.set_index("sample")
    df.attrs["study"] = rec
    df.attrs["size"] = int(rec.get("size", len(df)))
    df.attrs["complete"] = len(df) == df.attrs["size"]
    return df
