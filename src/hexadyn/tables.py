"""Numeric tables in CSV files with named columns: read named columns, write lossless rows.

Used by the trajectory and tracking-result files of :mod:`hexadyn.control` and by the
command-line tools (``hexadyn ik/fk --csv``, ``hexadyn track --out``).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hexadyn.errors import ConfigError
from hexadyn.output_files import atomic_open


def read_csv_columns(path: str | Path, columns: list[str]) -> NDArray[np.float64]:
    """Read named numeric columns of a CSV file.

    Parameters
    ----------
    path : str or Path
        CSV file with a header row; other columns are ignored.
    columns : list of str
        The column names to read, in the order wanted.

    Returns
    -------
    ndarray, shape (N, len(columns))
        The values (units as the columns name them), all finite.

    Raises
    ------
    ConfigError
        Unreadable or empty file, missing columns, a row with more or fewer values than the
        header, a value that is not a number, or a non-finite value; the message names the
        file, line and column.
    """
    p = Path(path)
    try:
        with p.open(newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            header = reader.fieldnames or []
            if not header:
                raise ConfigError(f"{path}: empty file (expected a header {','.join(columns)})")
            missing = [c for c in columns if c not in header]
            if missing:
                raise ConfigError(
                    f"{path}: missing column(s) {', '.join(missing)} (header: {', '.join(header)})"
                )
            rows = []
            for k, row in enumerate(reader, start=2):
                n = sum(v is not None for v in row.values() if not isinstance(v, list))
                n += len(row.get(None) or [])  # values beyond the header
                if n != len(header):
                    raise ConfigError(
                        f"{path}, line {k}: {n} values, but the header has {len(header)} columns"
                    )
                vals = []
                for c in columns:
                    try:
                        vals.append(float(row[c]))
                    except ValueError as exc:
                        raise ConfigError(
                            f"{path}, line {k}: not a number in column {c} ({row[c]!r})"
                        ) from exc
                rows.append(vals)
    except OSError as exc:
        raise ConfigError(f"cannot read {path!r}: {exc.strerror}") from exc
    if not rows:
        raise ConfigError(f"{path}: no data rows")
    a = np.array(rows)
    bad = np.argwhere(~np.isfinite(a))
    if bad.size:
        r, c = bad[0]
        raise ConfigError(f"{path}, line {r + 2}, column {columns[c]}: {a[r, c]} is not finite")
    return a


def format_value(v: float) -> str:
    """A float as the shortest text that reads back to the same double (lossless CSV)."""
    return repr(float(v))


def write_csv(path: str | Path, header: list[str], rows: NDArray[np.float64]) -> None:
    """Write ``rows`` (N, len(header)) under ``header`` to ``path``, losslessly and
    atomically (:func:`hexadyn.output_files.atomic_open`: the file is whole or untouched).

    Raises
    ------
    ConfigError
        The file cannot be written (the message names the path).
    """
    with atomic_open(path) as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for r in rows:
            w.writerow([format_value(v) for v in r])


__all__ = ["format_value", "read_csv_columns", "write_csv"]
