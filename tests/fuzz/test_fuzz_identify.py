"""Fuzzed ``hexadyn identify`` command lines and measurement CSVs: a good 0.25 s log of the
``yildiz2012_damped`` rig with one mutation (a missing, renamed or repeated column, a NaN,
infinite or non-numeric field, a row too short, times that repeat, go back or jump, a file
too short, empty, not UTF-8 or with a BOM) and fuzzed options (parameter names, --cutoff,
--segment, --method, --hold). The contract: tests/fuzz/harness.py (exit 0 with the three
output files, or exit 2 with one line and no file written); a good case must recover m_p."""

from __future__ import annotations

import functools
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

import hexadyn as hd
from fuzz.harness import FUZZ, check_contract, files_in, run_cli
from reference.synthetic_runs import multisine

RIG = "yildiz2012_damped"
OPS = [
    "none",
    "drop_column",
    "rename_column",
    "repeat_column",
    "nan",
    "inf",
    "text",
    "short_row",
    "repeat_time",
    "time_back",
    "time_gap",
    "few_rows",
    "empty",
    "header_only",
    "latin1",
    "bom",
]
PARAMS = st.one_of(
    st.just(["m_p"]),
    st.lists(
        st.sampled_from(["m_p", "R_L", "I_zz", "Kt", "m_g", "c_g", "g", "mass", "", "I_P",
                         "cyl_mass", "m_p"]),
        min_size=1, max_size=3,
    ),
)  # fmt: skip
NUMBER = st.sampled_from(["20", "5", "0", "-1", "nan", "inf", "abc", "1e9", "600", "", "1e-300"])


@functools.cache
def good_log() -> tuple[list[str], list[list[str]]]:
    """(header, rows) of a 0.25 s log at 1 kHz of the rig under multisine voltages."""
    model = hd.BondGraphModel(hd.preset(RIG))
    t = np.arange(251) * 1e-3
    res = hd.simulate(
        model, model.state(model.platform.home), hd.TimeSeries(t, multisine(model, t)), t[-1],
        t_eval=t, fixed_step=1e-3,
    )  # fmt: skip
    run = hd.Measurement(res.t, res.leg_lengths, voltages=res.voltages, currents=res.currents)
    header = ["t", *(f"L{i}" for i in range(1, 7)), *(f"V{i}" for i in range(1, 7))]
    header += [f"i{i}" for i in range(1, 7)]
    data = np.hstack([run.t[:, None], run.leg_lengths, run.voltages, run.currents])
    return header, [[repr(float(v)) for v in row] for row in data]


@st.composite
def logs(draw) -> tuple[bytes, str]:
    header, rows = good_log()
    header, rows = list(header), [list(r) for r in rows]
    op = draw(st.sampled_from(OPS))
    j = draw(st.integers(0, len(header) - 1))
    k = draw(st.integers(1, len(rows) - 2))
    if op == "drop_column":
        header.pop(j)
        rows = [r[:j] + r[j + 1 :] for r in rows]
    elif op == "rename_column":
        header[j] = draw(st.sampled_from(["X", header[j].lower() + "x", "", header[j] + "_"]))
    elif op == "repeat_column":
        header[j] = header[(j + 1) % len(header)]
    elif op in ("nan", "inf", "text"):
        rows[k][j] = {"nan": "nan", "inf": "-inf", "text": "abc"}[op]
    elif op == "short_row":
        rows[k] = rows[k][: draw(st.integers(0, len(header) - 1))]
    elif op == "repeat_time":
        rows[k][0] = rows[k - 1][0]
    elif op == "time_back":
        rows[k][0], rows[k + 1][0] = rows[k + 1][0], rows[k][0]
    elif op == "time_gap":
        for r in rows[k:]:
            r[0] = repr(float(r[0]) + 5e-4)
    elif op == "few_rows":
        rows = rows[: draw(st.integers(1, 60))]
    elif op == "header_only":
        rows = []
    lines = [",".join(header)] + [",".join(r) for r in rows]
    data = ("\n".join(lines) + "\n").encode("utf-8")
    if op == "empty":
        data = b""
    elif op == "latin1":
        data = data.replace(b"\n", b"\n\xe9", 1)
    elif op == "bom":
        data = b"\xef\xbb\xbf" + data
    return data, op


@FUZZ
@given(
    log=logs(),
    params=PARAMS,
    cutoff=st.one_of(st.none(), NUMBER),
    segment=st.one_of(st.none(), NUMBER),
    hold=st.sampled_from([None, "auto", "linear", "zoh", "held"]),
)
def test_identify_cli(log, params, cutoff, segment, hold):
    data, op = log
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        src, out = folder / "run.csv", folder / "id"
        src.write_bytes(data)
        argv = ["identify", RIG, str(src), "--params", *params, "--out", str(out)]
        argv += ["--method", "inverse-dynamics"]  # step 2 is exercised in tests/cli
        argv += [] if cutoff is None else [f"--cutoff={cutoff}"]
        argv += [] if segment is None else [f"--segment={segment}"]
        argv += [] if hold is None else ["--hold", hold]
        before = files_in(folder)
        r = run_cli(argv)
        check_contract(r, folder, before, argv=argv, names=[str(src), *params])
        bad_name = [p for p in params if p not in ("m_p", "R_L", "I_zz", "Kt", "m_g", "c_g", "I_P")]
        if op not in ("none", "bom", "rename_column") or bad_name:
            assert r.code == 2, (op, params, r.out[-500:])
        if r.code == 0:
            names = {p.name for p in out.iterdir()}
            assert names == {"estimates.csv", "identification.png", f"{RIG}_identified.toml"}
            if "m_p" in params:
                model = hd.BondGraphModel(hd.Platform.from_toml(out / f"{RIG}_identified.toml"))
                assert (
                    abs(model.params.m_p / hd.BondGraphModel(hd.preset(RIG)).params.m_p - 1) < 1e-3
                )


def test_each_bad_log_is_one_line_exit_2(tmp_path):
    """Every mutation once (the fuzz budget above draws only a few)."""
    header, rows = good_log()
    cases = {
        "no L3": (
            [h for h in header if h != "L3"],
            [r[:3] + r[4:] for r in rows],
            "missing column(s) L3",
        ),
        "nan": (header, [*rows[:9], ["nan", *rows[9][1:]], *rows[10:]], "not finite"),
        "back": (header, [*rows[:9], rows[10], rows[9], *rows[11:]], "increase strictly"),
        "gap": (
            header,
            rows[:100] + [[repr(float(r[0]) + 5e-4), *r[1:]] for r in rows[100:]],
            "uniform sampling",
        ),
    }
    for name, (h, rr, match) in cases.items():
        src = tmp_path / f"{name}.csv"
        src.write_text("\n".join([",".join(h)] + [",".join(r) for r in rr]) + "\n")
        out = tmp_path / f"out_{name}"
        argv = ["identify", RIG, str(src), "--params", "m_p", "--out", str(out)]
        argv += ["--method", "inverse-dynamics"]
        r = run_cli(argv)
        assert r.code == 2 and match in r.err and len(r.err.strip().splitlines()) == 1, (
            name,
            r.err,
        )
        assert not out.exists()
    r = run_cli(["identify", RIG, str(tmp_path / "gap.csv"), "--params", "m_q", "--out", "x"])
    assert r.code == 2 and "unknown parameter 'm_q'" in r.err
