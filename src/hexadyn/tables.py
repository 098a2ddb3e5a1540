"""Numeric tables in CSV files with named columns: read named columns, write lossless rows.

Used by the trajectory and tracking-result files of :mod:`hexadyn.control` and by the
command-line tools (``hexadyn ik/fk --csv``, ``hexadyn track --out``).
"""

from __future__ import annotations

import csv
import io
import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hexadyn.errors import ConfigError, HexadynError
from hexadyn.output_files import atomic_open

_SKIPPED = re.compile(r"[ \t]*(#.*)?")  # a blank or comment line


def _is_data(line: str) -> bool:
    """A line that holds a record: not blank, and not a comment (first character ``#``)."""
    return _SKIPPED.fullmatch(line) is None


def _read_text(path: str | Path, error: type[HexadynError], what: str) -> str:
    """A UTF-8 text file with ``\\n`` line ends (a byte-order mark is dropped); ``error``
    naming the file if it cannot be read or is not UTF-8."""
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise error(f"cannot read {what}{str(path)!r}: {exc.strerror}") from exc
    except UnicodeDecodeError as exc:
        raise error(
            f"{path}: not UTF-8 text (byte {exc.object[exc.start]:#04x} at offset {exc.start})"
        ) from exc
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    return text


def _split_records(text: str) -> tuple[int, str, str, list[str] | None, NDArray[np.int64]]:
    """(header line number, header line, body text, body lines or None, record line numbers).

    The body lines are split out (``list``) only when blank or comment lines sit among the
    records; otherwise the body is one text for the vectorised parse and the records are the
    consecutive lines after the header.
    """
    pos, k = 0, 1
    while pos < len(text):  # the header: the first line that is neither blank nor a comment
        end = text.find("\n", pos)
        end = len(text) if end < 0 else end
        if _is_data(text[pos:end]):
            break
        pos, k = end + 1, k + 1
    else:
        return 0, "", "", None, np.zeros(0, np.int64)
    header = text[pos:end]
    body = text[end + 1 :]
    body_core = body[:-1] if body.endswith("\n") else body
    if body_core and "#" not in body_core and "\n\n" not in body_core and body_core[0] != "\n":
        # no comment or empty line (a line of spaces is found when the parse fails)
        n = body_core.count("\n") + 1
        return k, header, body_core, None, np.arange(k + 1, k + 1 + n, dtype=np.int64)
    return _filtered(k, header, body_core)


def _filtered(k: int, header: str, body_core: str):
    """:func:`_split_records` with the blank and comment lines removed from the body."""
    lines = body_core.split("\n") if body_core else []
    numbers = [j for j, line in enumerate(lines, start=k + 1) if _is_data(line)]
    data = [lines[j - k - 1] for j in numbers]
    return k, header, "\n".join(data), data, np.array(numbers, dtype=np.int64)


def _ignored(field: str) -> float:
    """The value of a column that is not read (any text)."""
    return 0.0


def _first_bad_row(
    path, lines: list[str], numbers: NDArray, header: list[str], columns: list[str], error
) -> None:
    """Scan the records one by one and raise ``error`` for the first bad one (the slow path,
    run only after the vectorised parse failed): the message names file, line and column."""
    idx = [header.index(c) for c in columns]
    for line, k in zip(lines, numbers, strict=True):
        row = next(csv.reader([line]))
        if len(row) != len(header):
            raise error(
                f"{path}, line {k}: {len(row)} values, but the header has {len(header)} columns"
            )
        for c, j in zip(columns, idx, strict=True):
            try:
                v = float(row[j])
            except ValueError as exc:
                raise error(f"{path}, line {k}: not a number in column {c} ({row[j]!r})") from exc
            if not np.isfinite(v):
                raise error(f"{path}, line {k}, column {c}: {v} is not finite")


def _parse(body: str, n: int, header: list[str], columns: list[str]) -> NDArray[np.float64]:
    """The (n, len(columns)) values of the records ``body`` in one vectorised parse;
    ValueError for any bad record (a field count other than the header's, a field that is
    not a number, a non-finite value)."""
    idx = [header.index(c) for c in columns]
    last = len(header) - 1
    if '"' in body:  # quoted fields: count them with the csv reader
        if {len(r) for r in csv.reader(io.StringIO(body))} != {len(header)}:
            raise ValueError("field count")
    elif body.count(",") != n * last:
        raise ValueError("field count")
    # reading the last column too makes a record with fewer fields fail; with the comma
    # total above no record then has more
    use = idx if last in idx else [*idx, last]
    values = np.loadtxt(
        io.StringIO(body), delimiter=",", usecols=use, dtype=np.float64, ndmin=2,
        comments=None, quotechar='"', converters=None if last in idx else {last: _ignored},
    )[:, : len(idx)]  # fmt: skip
    if values.shape != (n, len(idx)) or not np.isfinite(values).all():
        raise ValueError("non-finite value")
    return values


def read_csv_table(
    path: str | Path,
    choose: Callable[[list[str]], list[str]],
    *,
    error: type[HexadynError] = ConfigError,
    what: str = "",
    expected: str = "",
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Read the numeric columns ``choose(header)`` of a CSV file, vectorised.

    One record per line; blank lines and comment lines (first character ``#``) are skipped
    and do not shift the line numbers in the messages; a UTF-8 byte-order mark is accepted;
    header names are stripped of spaces. The values are parsed in one call
    (:func:`numpy.loadtxt`); only when that fails are the records scanned one by one, to
    name the first bad one.

    Parameters
    ----------
    path : str or Path
    choose : callable
        ``choose(header) -> columns``: the column names to read, in order; it raises its
        own error for missing columns.
    error : HexadynError subclass
        The class of the errors raised (default :class:`ConfigError`).
    what : str
        Words before the file name in "cannot read ..." (e.g. ``"input file "``).
    expected : str
        The header expected, named when the file is empty.

    Returns
    -------
    values : ndarray, shape (N, len(columns))
        All finite (units as the columns name them).
    line_numbers : ndarray of int, shape (N,)
        The file line (from 1) of each row.

    Raises
    ------
    HexadynError (``error``)
        Unreadable, non-UTF-8 or empty file, missing columns, a record with more or fewer
        values than the header, a value that is not a number or not finite; the message
        names the file, the line and the column.
    """
    text = _read_text(path, error, what)
    k_header, header_line, body, data, numbers = _split_records(text)
    if not k_header:
        raise error(f"{path}: empty {what or 'file '}(expected a header {expected or 'row'})")
    header = [h.strip() for h in next(csv.reader([header_line]))]
    columns = choose(header)
    if numbers.size == 0:
        raise error(f"{path}: no data rows")
    try:
        values = _parse(body, numbers.size, header, columns)
    except ValueError as exc:
        if data is None:  # the fast path's body held lines of spaces, or a bad record
            _, _, body, data, numbers = _filtered(k_header, header_line, body)
            if numbers.size == 0:
                raise error(f"{path}: no data rows") from exc
            try:
                return _parse(body, numbers.size, header, columns), numbers
            except ValueError:
                pass
        _first_bad_row(path, data, numbers, header, columns, error)
        raise error(f"{path}: cannot parse the table ({exc})") from exc
    return values, numbers


def read_csv_columns(
    path: str | Path, columns: list[str], *, line_numbers: bool = False
) -> NDArray[np.float64] | tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Read named numeric columns of a CSV file (:func:`read_csv_table`).

    Parameters
    ----------
    path : str or Path
        CSV file with a header row; other columns are ignored; blank and ``#`` comment
        lines are skipped.
    columns : list of str
        The column names to read, in the order wanted.
    line_numbers : bool
        Return the file line of each row too.

    Returns
    -------
    ndarray, shape (N, len(columns))
        The values (units as the columns name them), all finite; with ``line_numbers``
        ``(values, lines)``, lines (N,) int from 1.

    Raises
    ------
    ConfigError
        Unreadable or empty file, missing columns, a row with more or fewer values than the
        header, a value that is not a number, or a non-finite value; the message names the
        file, line and column.
    """

    def choose(header: list[str]) -> list[str]:
        missing = [c for c in columns if c not in header]
        if missing:
            raise ConfigError(
                f"{path}: missing column(s) {', '.join(missing)} (header: {', '.join(header)})"
            )
        return list(columns)

    values, lines = read_csv_table(path, choose, expected=",".join(columns))
    return (values, lines) if line_numbers else values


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


__all__ = ["format_value", "read_csv_columns", "read_csv_table", "write_csv"]
