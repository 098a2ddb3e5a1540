"""Fuzzed command lines of the commands that write a picture, an animation, a rig file, a
table or a results folder (show, animate, new-rig, design ..., study): numbers of every
size and sign, non-numbers, unknown choices, output paths that exist, are folders, lie in a
missing folder or have the wrong suffix, damaged input CSV and TOML files, stray
arguments; run in-process. The contract: tests/fuzz/harness.py, and here also: an existing
file is never changed without ``--force``, no new folder after a failure; the files of a
successful run are checked (picture signatures, the rig file read back against the
reference kinematics, the CSV tables, the study folder)."""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

import hexadyn as hd
from fuzz.harness import FUZZ, check_contract, files_in, reference_coordinates, run_cli
from fuzz.test_fuzz_cli import NUMBER_TEXT, near

#: the first bytes of each picture or animation type
SIGNATURES = {
    ".png": b"\x89png",
    ".pdf": b"%pdf",
    ".svg": b"<?xml",
    ".gif": b"gif8",
    ".html": b"<!doctype html",  # compared in lower case
}
OLD = "old contents\n"  # what a pre-existing output file holds


def folders_in(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_dir())


def _stray(draw, argv: list[str]) -> list[str]:
    """Sometimes a stray or repeated argument somewhere after the command."""
    if draw(st.sampled_from([False] * 9 + [True])):
        argv = list(argv)
        argv.insert(
            draw(st.integers(1, len(argv))),
            draw(st.sampled_from(["--bogus", "-x", "extra", "--out", "--force"])),
        )
    return argv


@st.composite
def output_path(draw, suffixes: list[str]):
    """(argument text, relative name or None, whether it exists before the run): a new
    file, an existing one, a folder, a file in a missing folder, a wrong suffix."""
    suffix = draw(st.sampled_from(suffixes))
    kind = draw(st.sampled_from(["new"] * 8 + ["existing"] * 2 + ["folder", "missing_dir"]))
    name = {"new": f"out{suffix}", "existing": f"old{suffix}", "folder": "sub",
            "missing_dir": f"nowhere/out{suffix}"}[kind]  # fmt: skip
    return name, kind


def _prepare(folder: Path, out_kind: str, out_name: str) -> None:
    (folder / "sub").mkdir()
    if out_kind == "existing":
        (folder / out_name).write_text(OLD)


def _check_outputs(r, folder: Path, before, argv, out_name: str, out_kind: str, names=()):
    """The harness contract plus: an existing output changed only with --force, and no new
    folder after a failure."""
    check_contract(r, folder, before, argv=argv, names=list(names))
    if out_kind == "existing" and "--force" not in argv:
        assert (folder / out_name).read_text() == OLD, argv
        assert r.code == 2, argv


# --------------------------------------------------------------------------------- show
def _pose(z: float, spread: float = 0.05):
    return st.lists(near(0.0, spread), min_size=6, max_size=6).map(
        lambda v: [*v[:2], repr(z + float(v[2])), *v[3:]]
    )


SHOW = {  # option: (good values, bad values); None: the option left out
    "platform": (st.sampled_from(["yildiz2012", "generic66", "liu2012", "rig.toml"]),
                 st.sampled_from(["nope", "bad.toml", "missing.toml", "sub"])),
    "--pose": (st.one_of(st.none(), _pose(0.4)),
               st.lists(st.one_of(near(0.0, 0.05), NUMBER_TEXT), min_size=6, max_size=6)),
    "--convention": (st.sampled_from(["xyz", "zyx", "paper"]), st.just("rpy")),
    "--dpi": (st.sampled_from([None, "40", "10"]), st.one_of(NUMBER_TEXT, st.just("1200.1"))),
    "--out": (output_path([".png", ".pdf", ".svg", ".PNG"]), output_path([".jpg", "", ".png"])),
}  # fmt: skip


@st.composite
def mostly_good(draw, options: dict, most: int = 2) -> tuple[dict, list[str]]:
    """A value per option, at most ``most`` of them from the bad side (often none)."""
    n_bad = draw(st.sampled_from([0, 0, 0, 1, 1, 2][: 3 + 2 * most]))
    bad = draw(st.lists(st.sampled_from(sorted(options)), min_size=n_bad, max_size=n_bad,
                        unique=True))  # fmt: skip
    values = {k: draw(options[k][1] if k in bad else options[k][0]) for k in options}
    return values, bad


@FUZZ
@given(
    case=mostly_good(SHOW),
    deg=st.booleans(),
    flags=st.lists(st.sampled_from(["--no-labels", "--force"]), max_size=2, unique=True),
    data=st.data(),
)
def test_show(case, deg, flags, data, rig_files):
    v, bad = case
    out_name, out_kind = v["--out"]
    argv = ["show", v["platform"], "--out", out_name, "--convention", v["--convention"], *flags]
    if v["--pose"] is not None:
        argv += ["--pose", *v["--pose"]] + ["--deg"] * deg
    argv += ["--dpi", v["--dpi"]] if v["--dpi"] is not None else []
    argv = _stray(data.draw, argv)
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        rig_files(folder)
        _prepare(folder, out_kind, out_name)
        local = (out_name, "rig.toml", "bad.toml", "missing.toml", "sub")
        argv = [str(folder / a) if a in local else a for a in argv]
        before = files_in(folder)
        r = run_cli(argv)
        _check_outputs(r, folder, before, argv, out_name, out_kind, names=v["--pose"] or ())
        if r.code == 0:
            target = folder / out_name
            head = target.read_bytes()[:16].lower()
            assert head.startswith(SIGNATURES[target.suffix.lower()]), (argv, head)
            assert f"wrote {target}" in r.out


# ------------------------------------------------------------------------------ animate
@pytest.fixture(scope="module")
def run_csvs(tmp_path_factory):
    """A short simulation CSV of yildiz2012 and a tracking CSV of liu2012."""
    from hexadyn.control.metrics import TrackingResult

    folder = tmp_path_factory.mktemp("runs")
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    res = hd.simulate(model, model.state(model.platform.home), hd.scenario(2).voltages, 0.1,
                      n_points=11)  # fmt: skip
    res.to_csv(folder / "simulation.csv")
    t = np.linspace(0.0, 0.5, 11)
    q = np.c_[0.01 * t, 0.02 * t, 0.0 * t, 0.05 * t, 0 * t, 0 * t]
    trk = TrackingResult(t=t, q=q, q_des=q, u=np.ones((11, 6)),
                         labels=("X", "Y", "Z", "gamma", "beta", "alpha"), units=("m",) * 6,
                         input_labels=tuple(f"F{i}" for i in range(1, 7)))  # fmt: skip
    trk.to_csv(folder / "tracking.csv")
    return folder


CSV_MUTATIONS = ["cell", "drop_column", "truncate", "header_only", "empty", "short_row", "binary"]


def _mutate_csv(draw, text: str, op: str) -> str:
    """The CSV table with one mutation ``op`` (one of :data:`CSV_MUTATIONS`, or "none")."""
    lines = text.splitlines()
    if op == "cell":
        i = draw(st.integers(1, len(lines) - 1))
        cells = lines[i].split(",")
        j = draw(st.integers(0, len(cells) - 1))
        cells[j] = draw(st.sampled_from(["nan", "inf", "-1e308", "abc", "", "1e999"]))
        lines[i] = ",".join(cells)
    elif op == "drop_column":
        j = draw(st.integers(0, lines[0].count(",")))
        lines = [",".join(c for k, c in enumerate(line.split(",")) if k != j) for line in lines]
    elif op == "truncate":
        keep = draw(st.integers(1, len(lines)))
        text = "\n".join(lines[:keep])
        return text[: draw(st.integers(0, len(text)))]
    elif op == "header_only":
        lines = lines[:1]
    elif op == "empty":
        return ""
    elif op == "short_row":
        i = draw(st.integers(1, len(lines) - 1))
        lines[i] = lines[i].rsplit(",", 1)[0]
    elif op == "binary":
        return "\x00\x01,\x02\n"
    return "\n".join(lines) + "\n"


ANIMATE = {  # option: (good values, bad values)
    "csv": (st.sampled_from(["simulation.csv", "tracking.csv"]),
            st.sampled_from(["missing.csv", "sub", "simulation.csv", "tracking.csv"])),
    "mutation": (st.just("none"), st.sampled_from(CSV_MUTATIONS)),
    "--platform": (st.just("match"), st.sampled_from(["liu2012", "generic66", "nope", "bad.toml"])),
    "--out": (output_path([".gif", ".html", ".gif", ".html", ".mp4"]),
              output_path([".png", "", ".gif"])),
    "--frames": (st.sampled_from(["2", "3"]), st.sampled_from(["1", "0", "-4", "5001", "x", "2.5"])),
    "--fps": (st.sampled_from([None, "10", "0.1", "100"]),
              st.one_of(st.sampled_from(["0.09", "101"]), NUMBER_TEXT)),
    "--color-by": (st.sampled_from(["auto", "stroke", "force", "none"]), st.just("rainbow")),
}  # fmt: skip


@FUZZ
@given(case=mostly_good(ANIMATE), force=st.booleans(), data=st.data())
def test_animate(case, force, data, run_csvs, rig_files):
    v, bad = case
    out_name, out_kind = v["--out"]
    source, plat = v["csv"], v["--platform"]
    if plat == "match":
        plat = "liu2012" if source == "tracking.csv" else "yildiz2012"
    argv = ["animate", source, "--platform", plat, "--out", out_name, "--color-by",
            v["--color-by"], "--frames", v["--frames"]]  # fmt: skip
    argv += (["--fps", v["--fps"]] if v["--fps"] else []) + ["--force"] * force
    argv = _stray(data.draw, argv)
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        rig_files(folder)
        _prepare(folder, out_kind, out_name)
        if source in ("simulation.csv", "tracking.csv"):
            text = (run_csvs / source).read_text()
            (folder / source).write_text(_mutate_csv(data.draw, text, v["mutation"]))
        local = (out_name, source, "bad.toml")
        argv = [str(folder / a) if a in local else a for a in argv]
        before = files_in(folder)
        r = run_cli(argv)
        _check_outputs(r, folder, before, argv, out_name, out_kind)
        if r.code == 0:
            target = folder / out_name
            if target.suffix in SIGNATURES:
                assert target.read_bytes().lower().startswith(SIGNATURES[target.suffix]), argv
            assert f"wrote {target}" in r.out


# ------------------------------------------------------------------------------ new-rig
def _number(value: float, spread: float):
    """(good: near ``value``, bad: anything a person may type) for one number option."""
    return (near(value, spread), st.one_of(near(value, 100 * spread), NUMBER_TEXT))


NEW_RIG = {  # option: (good values, bad values); the layout's separations are added below
    "--layout": (st.sampled_from(["6-6", "6-3", "3-3"]), st.sampled_from(["4-4", "6"])),
    "--base-radius": _number(0.5, 0.1),
    "--platform-radius": _number(0.3, 0.1),
    "--height": _number(0.6, 0.2),
    "--stroke": _number(0.2, 0.1),
    "--platform-mass": _number(20.0, 15.0),
    "--base-z": (st.sampled_from([None, "0", "0.01"]), NUMBER_TEXT),
    "--platform-z": (st.sampled_from([None, "0", "-0.01"]), NUMBER_TEXT),
    "--motor": (st.sampled_from([None, "small", "compact", "medium"]),
                st.sampled_from(["huge", "micro", "large"])),
    "--name": (st.sampled_from([None, "rig A", 'the "B" rig', "C:\\b"]),
               st.text(max_size=8)),
    "--out": (output_path([".toml"]), output_path([".toml", ".txt"])),
}  # fmt: skip
SEPARATIONS = {"6-6": ("--base-separation", "--platform-separation"),
               "6-3": ("--base-separation",), "3-3": ()}  # fmt: skip


@FUZZ
@given(case=mostly_good(NEW_RIG), force=st.booleans(), data=st.data())
def test_new_rig(case, force, data):
    v, bad = case
    out_name, out_kind = v["--out"]
    argv = ["new-rig", "--out", out_name] + ["--force"] * force
    for k, val in v.items():
        if k != "--out" and val is not None:
            argv += [f"{k}={val}"]  # "=": a value that starts with "-" is no option
    for k in SEPARATIONS.get(v["--layout"], ()):
        good, wrong = _number(0.04, 0.02)
        argv += [f"{k}={data.draw(wrong if data.draw(st.integers(0, 5)) == 0 else good)}"]
    if data.draw(st.integers(0, 9)) == 0:  # a required option left out
        argv = [a for a in argv if not a.startswith(data.draw(st.sampled_from(sorted(NEW_RIG))))]
    argv = _stray(data.draw, argv)
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        _prepare(folder, out_kind, out_name)
        argv = [str(folder / a) if a == out_name else a for a in argv]
        before = files_in(folder)
        r = run_cli(argv)
        names = [str(x) for x in v.values() if isinstance(x, str)]
        _check_outputs(r, folder, before, argv, out_name, out_kind, names=names)
        if r.code == 0:  # the file reads back; home inside the stated stroke (reference IK)
            plat = hd.Platform.from_toml(folder / out_name)
            if v["--name"] is not None:
                assert plat.name == v["--name"]
            lo, hi = plat.stroke[:, 0], plat.stroke[:, 1]
            coords, ok = reference_coordinates(
                plat, plat.home.position, plat.home.angles(), "xyz", False
            )
            assert ok.all() and np.all(coords > lo) and np.all(coords < hi), r.out
            # the file's numbers have six significant digits
            np.testing.assert_allclose(hi - lo, float(v["--stroke"]), rtol=2e-5)
            np.testing.assert_allclose(plat.home.position[2], float(v["--height"]), rtol=2e-5)


# ------------------------------------------------------------------------------- design
DESIGN = {  # analysis: {option: (good values, bad values)}; None: the option left out
    "stiffness": {
        "--leg-stiffness": (st.sampled_from(["1e6", "1e8", "1e13"]),
                            st.one_of(st.sampled_from(["1e14", "0"]), NUMBER_TEXT)),
        "--pose": (st.sampled_from([None, "0,0,0.4", "0.01,0,0.41,2,0,1"]),
                   st.lists(st.one_of(near(0.0, 0.05), NUMBER_TEXT), min_size=1,
                            max_size=7).map(",".join)),
        "--payload": (st.sampled_from([None, "0", "1"]), NUMBER_TEXT),
    },
    "workspace": {
        "--orientation": (st.sampled_from([None, "0,0,0", "5,0,0"]),
                          st.sampled_from(["0,0", "a,b,c", "1e300,0,0", "nan,0,0"])),
        "--resolution": (st.sampled_from(["4", "5"]), st.sampled_from(["3", "0", "-1", "1001", "x"])),
        "--max-condition": (st.sampled_from([None, "1e3", "10"]), NUMBER_TEXT),
        "--bounds": (st.sampled_from([None, "-.02,.02,-.02,.02,.3,.5"]),
                     st.sampled_from(["1,0,0,1,0,1", "0,0,0,0,0,0", "nan,1,0,1,0,1", "1,2"])),
        "--orientation-at": (st.sampled_from([None, "0,0,0.4"]),
                             st.sampled_from(["0,0,10", "0,0,nan", "0,0"])),
    },
    "load": {
        "--force-limit": (st.sampled_from(["200", "50"]), NUMBER_TEXT),
        "--resolution": (st.sampled_from(["5", "7"]), st.sampled_from(["0", "4", "x", "1001"])),
        "--bounds": (st.sampled_from([None, "-.01,.01,-.01,.01,.39,.41"]),
                     st.sampled_from(["1,0,0,1,0,1", "nan,1,0,1,0,1", "1,2"])),
        "--circle": (st.sampled_from([None, "0.005,1"]),
                     st.sampled_from(["0,1", "10,1", "0.01,0", "0.01,1e-6", "0.01", "a,b"])),
    },
    "requirements": {
        "--circle": (st.sampled_from(["0.01,1", "0.005,2"]),
                     st.sampled_from(["0,1", "0.01,1e6", "0.01,1e-6", "x", "10,1"])),
        "--duration": (st.sampled_from(["0.1", "0.2"]),
                       st.one_of(st.sampled_from(["1e5", "0"]), NUMBER_TEXT)),
        "--force-limit": (st.sampled_from([None, "100"]), NUMBER_TEXT),
        "--speed-limit": (st.sampled_from([None, "1"]), NUMBER_TEXT),
        "--current-limit": (st.sampled_from([None, "5"]), NUMBER_TEXT),
        "--voltage-limit": (st.sampled_from([None, "24"]), NUMBER_TEXT),
        "--power-limit": (st.sampled_from([None, "100"]), NUMBER_TEXT),
    },
    "dexterity": {
        "--plane": (st.sampled_from(["xy", "xz", "yz"]), st.just("zz")),
        "--resolution": (st.sampled_from(["4", "5"]), st.sampled_from(["3", "0", "1001", "x"])),
        "--bounds": (st.sampled_from([None, "-.02,.02,-.02,.02"]),
                     st.sampled_from(["1,0,0,1", "5,6,5,6", "nan,1,0,1", "1"])),
    },
}  # fmt: skip


@st.composite
def design_lines(draw):
    analysis = draw(st.sampled_from(sorted(DESIGN) * 5 + ["frobnicate"]))
    v, bad = draw(mostly_good(DESIGN.get(analysis, {}))) if analysis in DESIGN else ({}, [])
    plat = draw(st.sampled_from(["yildiz2012", "liu2012", "generic66"] * 3 + ["nope", "bad.toml"]))
    argv = ["design", analysis, plat] + [f"{k}={x}" for k, x in v.items() if x is not None]
    return argv, [v[k] for k in bad if v[k] is not None]


@FUZZ
@given(
    case=design_lines(),
    csv=st.one_of(st.none(), output_path([".csv"])),
    plot=st.one_of(st.none(), output_path([".png", ".png", ".svg", ".jpg"])),
    force=st.booleans(),
    data=st.data(),
)
def test_design(case, csv, plot, force, data, rig_files):
    argv, names = case
    outs = []
    for flag, o in (("--csv", csv), ("--plot", plot)):
        if o is not None:
            argv += [flag, o[0]]
            outs.append(o)
    argv = _stray(data.draw, argv + ["--force"] * force)
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        rig_files(folder)
        (folder / "sub").mkdir()
        for name, kind in outs:
            if kind == "existing":
                (folder / name).write_text(OLD)
        local = {o[0] for o in outs} | {"bad.toml"}
        argv = [str(folder / a) if a in local else a for a in argv]
        before = files_in(folder)
        r = run_cli(argv)
        check_contract(r, folder, before, argv=argv, names=names)
        for name, kind in outs:
            if kind == "existing" and "--force" not in argv:
                assert (folder / name).read_text() == OLD and r.code == 2, argv
        if r.code == 0:
            if csv is not None:
                assert len(pd.read_csv(folder / csv[0])) > 0
            if plot is not None:
                target = folder / plot[0]
                assert target.read_bytes().lower().startswith(SIGNATURES[target.suffix]), argv


# -------------------------------------------------------------------------------- study
STUDY_KEYS = {  # key: (the good TOML value, mutations)
    "version": ("1", ["2", "0", '"1"']),
    "rig": ('"yildiz2012"', ['"nope"', '"bad.toml"', "3", '"liu2012"']),
    "samples": ("2", ["0", "-1", "1e9", "2.5", '"2"', "100000000000"]),
    "seed": ("1", ["-1", '"x"', "1e400"]),
    "method": ('"random"', ['"lhs"', '"grid"', '"magic"', "1"]),
    "batch_size": ("2", ["0", "-2", "1", '"a"']),
}
VARY = {
    "distribution": ('"normal"', ['"uniform"', '"gamma"', "1"]),
    "mean": ("1.387", ["nan", "-1", "1e308", '"x"']),
    "std": ("0.1", ["0", "-0.1", "inf", "1e308"]),
}
TASK = {
    "kind": ('"simulate"', ['"track"', '"stability"', '"nope"', "3"]),
    "duration": ("0.01", ["0", "-1", "nan", "1e9", '"x"']),
}


@st.composite
def study_files(draw):
    """A study file with up to two mutated values, a dropped key or broken TOML."""
    tables = {"": dict(STUDY_KEYS), "vary.m_p": dict(VARY), "task": dict(TASK)}
    every = [(t, k) for t, keys in tables.items() for k in keys]
    mutate = draw(st.lists(st.sampled_from(every), max_size=1))
    drop = draw(st.sampled_from([None] * 3 * len(every) + every))
    lines, names = [], []
    for table, keys in tables.items():
        if table:
            lines.append(f"[{table}]")
        for key, (good, bad) in keys.items():
            if (table, key) == drop:
                continue
            value = draw(st.sampled_from(bad)) if (table, key) in mutate else good
            if (table, key) in mutate:
                names.append(value.strip('"'))
            lines.append(f"{key} = {value}")
    lines += ["[metrics]", "keep = []"]
    text = "\n".join(lines) + "\n"
    if draw(st.sampled_from([False] * 9 + [True])):
        text = text[: draw(st.integers(0, len(text)))]  # broken (or still whole) TOML
    return text, names


STUDY_ARGS = {  # option: (good values, bad values)
    "--out": (st.sampled_from(["new", "nested/new"]), st.sampled_from(["file", "other"])),
    "--workers": (st.just("1"), st.sampled_from(["0", "-1", "x"])),
    "extra": (st.sampled_from([None, "--force", "--quiet"]), st.just("--scheduler=nonsense")),
}


@FUZZ
@given(study=study_files(), case=mostly_good(STUDY_ARGS, most=1), data=st.data())
def test_study(study, case, data, rig_files):
    text, names = study
    v, _ = case
    out = v["--out"]
    argv = ["study", "s.toml", "--out", out, "--workers", v["--workers"]]
    argv += [v["extra"]] if v["extra"] else []
    argv = _stray(data.draw, argv)
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        rig_files(folder)
        (folder / "s.toml").write_text(text)
        (folder / "file").write_text(OLD)
        other = folder / "other"  # the results of another study
        other.mkdir()
        (other / "study.json").write_text('{"fingerprint": "another"}')
        argv = [str(folder / a) if a in ("s.toml", out) else a for a in argv]
        before, dirs = files_in(folder), folders_in(folder)
        r = run_cli(argv)
        check_contract(r, folder, before, argv=argv, names=names)
        assert (folder / "file").read_text() == OLD
        if r.code == 2:
            assert folders_in(folder) == dirs, argv
        if "--force" not in argv:
            assert (other / "study.json").read_text() == '{"fingerprint": "another"}'
        if r.code == 0:
            assert (folder / out / "study.json").exists()
            assert list((folder / out / "batches").glob("*.parquet"))
            assert " samples -> " in r.out


# ------------------------------------------------------------------------------ fixtures
@pytest.fixture(scope="module")
def rig_files(tmp_path_factory):
    """A function that puts a good rig file (rig.toml) and a broken one (bad.toml) in a
    folder."""
    src = tmp_path_factory.mktemp("rigs")
    assert run_cli(["new-rig", "--layout", "6-3", "--base-radius", "0.5", "--platform-radius",
                    "0.3", "--height", "0.6", "--stroke", "0.2", "--platform-mass", "20",
                    "--base-separation", "0.1", "--out", str(src / "rig.toml")]).code == 0  # fmt: skip
    (src / "bad.toml").write_text("version = 2\n[geometry\nbase_radius = 0.1\n")

    def put(folder: Path) -> None:
        for name in ("rig.toml", "bad.toml"):
            shutil.copy(src / name, folder / name)

    return put
