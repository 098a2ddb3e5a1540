"""Fuzzed CSV inputs of ``ik --csv``, ``fk --csv`` and ``simulate --inputs``: good tables
(checked row by row against the reference kinematics; infeasible rows must be flagged) and
tables with one mutation (a bad or non-finite number, a field too many or too few, a missing
or renamed column, comments and blank lines, a BOM, a byte that is not UTF-8, quotes,
truncation). The contract: tests/fuzz/harness.py; the output file is whole or absent."""

from __future__ import annotations

import csv
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

import hexadyn as hd
from fuzz.harness import (
    FUZZ,
    check_contract,
    files_in,
    outside_stroke,
    reference_coordinates,
    run_cli,
)

POSE = ["x", "y", "z", "a", "b", "c"]
LEGS = [f"L{i}" for i in range(1, 7)]
BAD_FIELDS = ["abc", "", "nan", "inf", "-inf", "1e999", "1,5", '"1"', "0x10", " ", "1e", "--1"]


@st.composite
def tables(draw, header: list[str], rows):
    data = draw(rows)
    lines = [",".join(header)] + [",".join(repr(float(v)) for v in r) for r in data]
    op = draw(
        st.sampled_from(
            ["none"] * 4
            + [
                "field",
                "extra",
                "fewer",
                "header",
                "comment",
                "bom",
                "latin1",
                "quote",
                "truncate",
                "empty",
            ]
        )
    )
    k = draw(st.integers(1, len(lines) - 1))
    fields = lines[k].split(",")
    j = draw(st.integers(0, len(fields) - 1))
    if op == "field":
        fields[j] = draw(st.sampled_from(BAD_FIELDS))
        lines[k] = ",".join(fields)
    elif op == "extra":
        lines[k] += ",1"
    elif op == "fewer":
        lines[k] = ",".join(fields[:-1])
    elif op == "header":
        h = list(header)
        h[j] = draw(st.sampled_from(["", "X", h[j] + " ", "\ufeff" + h[j], h[(j + 1) % len(h)]]))
        lines[0] = ",".join(h)
    elif op == "comment":
        lines.insert(k, draw(st.sampled_from(["# a comment", "", "   ", "  # indented"])))
    elif op == "quote":
        fields[j] = f'"{fields[j]}"'
        lines[k] = ",".join(fields)
    text = "\n".join(lines) + "\n"
    data_bytes = text.encode("utf-8")
    if op == "bom":
        data_bytes = b"\xef\xbb\xbf" + data_bytes
    elif op == "latin1":
        data_bytes = data_bytes.replace(b"\n", b"\n\xe9", 1)
    elif op == "truncate":
        data_bytes = data_bytes[: draw(st.integers(0, len(data_bytes)))]
    elif op == "empty":
        data_bytes = b""
    return data_bytes, op


def _read_out(path: Path):
    with path.open(newline="") as fh:
        r = list(csv.reader(fh))
    return r[0], r[1:]


POSE_ROWS = st.lists(
    st.tuples(
        st.floats(-0.06, 0.06), st.floats(-0.06, 0.06), st.floats(0.30, 0.50),
        st.floats(-0.3, 0.3), st.floats(-0.3, 0.3), st.floats(-0.3, 0.3),
    ),
    min_size=1, max_size=8,
)  # fmt: skip


@FUZZ
@given(
    plat=st.sampled_from(["yildiz2012", "generic66"]),
    table=tables(POSE, POSE_ROWS),
    allow=st.booleans(),
    to_stdout=st.booleans(),
)
def test_ik_csv(plat, table, allow, to_stdout):
    data, op = table
    p = hd.preset(plat)
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        src, out = folder / "poses.csv", folder / "legs.csv"
        src.write_bytes(data)
        argv = ["ik", plat, "--csv", str(src)] + ["--allow-infeasible"] * allow
        argv += [] if to_stdout else ["--out", str(out)]
        before = files_in(folder)
        r = run_cli(argv)
        check_contract(r, folder, before, argv=argv, allow_1=True, names=[str(src)])
        if r.code == 2:
            assert str(src) in r.err  # the file is named
            return
        if to_stdout:
            rows_text = list(csv.reader(r.out.splitlines()))
            header, rows = rows_text[0], rows_text[1:]
        else:
            header, rows = _read_out(out)
        assert header == POSE + LEGS + ["feasible", "violation"]
        bad_rows = 0
        for row in rows:
            vals = np.array([float(v) for v in row[:12]])
            coords, ok = reference_coordinates(p, vals[:3], vals[3:6])
            np.testing.assert_allclose(vals[6:12], coords, atol=1e-12, rtol=1e-12)
            if outside_stroke(p, coords, ok):  # never silently infeasible
                assert row[12] == "0" and row[13], row
            bad_rows += row[12] == "0"
        assert r.code == (1 if bad_rows and not allow else 0), r.err
        if bad_rows:
            assert "outside the workspace" in r.err


LEG_ROWS = st.lists(st.lists(st.floats(0.36, 0.44), min_size=6, max_size=6), min_size=1, max_size=5)


@FUZZ
@given(table=tables(LEGS, LEG_ROWS), plat=st.sampled_from(["yildiz2012", "generic66"]))
def test_fk_csv(table, plat):
    data, op = table
    p = hd.preset(plat)
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        src, out = folder / "legs.csv", folder / "poses.csv"
        src.write_bytes(data)
        argv = ["fk", plat, "--csv", str(src), "--out", str(out)]
        before = files_in(folder)
        r = run_cli(argv)
        check_contract(r, folder, before, argv=argv, names=[str(src)])
        if r.code == 0:  # every pose reproduces its row's lengths (reference IK)
            header, rows = _read_out(out)
            assert header == LEGS + POSE + ["condition"]
            for row in rows:
                v = np.array([float(x) for x in row])
                coords, ok = reference_coordinates(p, v[6:9], v[9:12])
                assert ok.all() and v[12] >= 1.0
                np.testing.assert_allclose(coords, v[:6], atol=1e-11)


INPUT_ROWS = (
    st.integers(2, 6)
    .flatmap(
        lambda n: st.lists(
            st.lists(st.floats(3.2, 3.5), min_size=6, max_size=6), min_size=n, max_size=n
        )
    )
    .map(lambda rows: [[k * 0.002, *r] for k, r in enumerate(rows)])
)


@FUZZ
@given(table=tables(["t", *[f"V{i}" for i in range(1, 7)]], INPUT_ROWS))
def test_simulate_inputs(table):
    data, op = table
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        src = folder / "inputs.csv"
        src.write_bytes(data)
        argv = [
            "simulate",
            "yildiz2012",
            "--inputs",
            str(src),
            "--out",
            str(folder / "run"),
            "--dt",
            "0.002",
        ]
        before = files_in(folder)
        r = run_cli(argv)
        check_contract(r, folder, before, argv=argv, allow_1=True, names=[str(src)])
        if r.code in (0, 1):
            assert (folder / "run" / "simulation.csv").stat().st_size > 0
            assert (folder / "run" / "simulation.png").stat().st_size > 0
