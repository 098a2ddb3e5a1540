"""CSV tables (hexadyn.tables): the vectorised reader against Python's csv module and float(),
and its messages naming file, line and column for every kind of bad record."""

from __future__ import annotations

import csv

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hexadyn.errors import ConfigError, StateError
from hexadyn.tables import read_csv_columns, read_csv_table, write_csv


def _csv(tmp_path, text: str, name="t.csv"):
    p = tmp_path / name
    p.write_bytes(text.encode("utf-8"))
    return p


@pytest.mark.parametrize(
    "text, expected",
    [
        ("x,y\n1,2\n3,4\n", [[1, 2], [3, 4]]),
        ("x, y\n 1 , 2\n3,4", [[1, 2], [3, 4]]),  # spaces, no final newline
        ("\ufeffx,y\n1,2\n", [[1, 2]]),  # a byte-order mark
        ("# c\nx,y\n# c2\n1,2\n\n3,4\n", [[1, 2], [3, 4]]),  # comments and blank lines
        ("x,y\r\n1,2\r\n3,4\r\n", [[1, 2], [3, 4]]),  # Windows line ends
        ('x,y,v\n1,2,"a, b"\n3,4,\n', [[1, 2], [3, 4]]),  # a quoted text column
        ("x,y,v\n1,2,hello\n3,4,\n", [[1, 2], [3, 4]]),
        ("y,x\n1,2\n   \n3,4\n", [[2, 1], [4, 3]]),  # a line of spaces
    ],
)
def test_tables_read_like_the_csv_module(tmp_path, text, expected):
    np.testing.assert_array_equal(read_csv_columns(_csv(tmp_path, text), ["x", "y"]), expected)


@pytest.mark.parametrize(
    "text, message",
    [
        ("x,y,v\n1,2,3\n3,4,5,6\n", "line 3: 4 values, but the header has 3 columns"),
        ("x,y,v\n1,2,3\n3,4\n", "line 3: 2 values, but the header has 3 columns"),
        (
            "x,y,v\n1,2,3,9\n3,4\n",
            "line 2: 4 values, but the header has 3 columns",
        ),  # sum as header
        ('x,y,v\n1,2,"a,b"\n3,4\n', "line 3: 2 values, but the header has 3 columns"),
        ("# a\nx,y\n1,2\n\n3,nan\n", "line 5, column y: nan is not finite"),
        ("x,y\n1,2\n# c\n3,abc\n", r"line 4: not a number in column y \('abc'\)"),
        ("x,y\n1,\n", r"line 2: not a number in column y \(''\)"),
        ("x,y\n1,1e999\n", "line 2, column y: inf is not finite"),
        ("", r"empty file \(expected a header x,y\)"),
        ("# only\n\n", r"empty file \(expected a header x,y\)"),
        ("x,y\n", "no data rows"),
        ("x,y\n  \n", "no data rows"),
        ("x,z\n1,2\n", r"missing column\(s\) y \(header: x, z\)"),
        ("\ufeffx,z\n1,2\n", r"missing column\(s\) y \(header: x, z\)"),
    ],
)
def test_bad_tables_name_file_line_and_column(tmp_path, text, message):
    p = _csv(tmp_path, text)
    with pytest.raises(ConfigError, match=rf"^{p}.*{message}") as info:
        read_csv_columns(p, ["x", "y"])
    assert "\n" not in str(info.value)


def test_non_utf8_and_unreadable_files_are_named(tmp_path):
    p = tmp_path / "latin.csv"
    p.write_bytes(b"x,y\n1,\xe92\n")
    with pytest.raises(ConfigError, match=rf"{p}: not UTF-8 text \(byte 0xe9 at offset 6\)"):
        read_csv_columns(p, ["x"])
    with pytest.raises(StateError, match="cannot read input file '.*absent.csv'"):
        read_csv_table(tmp_path / "absent.csv", list, error=StateError, what="input file ")


def test_line_numbers_count_the_comment_lines(tmp_path):
    p = _csv(tmp_path, "# one\n# two\nx\n1\n# three\n\n2\n3\n")
    values, lines = read_csv_table(p, lambda header: ["x"])
    np.testing.assert_array_equal(values[:, 0], [1, 2, 3])
    np.testing.assert_array_equal(lines, [4, 7, 8])


finite = st.floats(allow_nan=False, allow_infinity=False)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.lists(finite, min_size=3, max_size=3), min_size=1, max_size=20))
def test_written_tables_read_back_bit_for_bit(tmp_path_factory, rows):
    p = tmp_path_factory.mktemp("t") / "rows.csv"
    write_csv(p, ["a", "b", "c"], np.array(rows))
    with p.open(newline="") as fh:  # the reference: Python's csv module and float()
        ref = [[float(v) for v in r] for r in list(csv.reader(fh))[1:]]
    got = read_csv_columns(p, ["c", "a"])
    np.testing.assert_array_equal(got, np.array(ref)[:, [2, 0]])
    np.testing.assert_array_equal(got, np.array(rows)[:, [2, 0]])
