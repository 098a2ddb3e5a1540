"""Fuzzed command lines of every command on main (presets, info, ik, fk, simulate, track,
eig, bondgraph, verify, reproduce): numbers of every size and sign, non-numbers, missing
and repeated options, unknown choices; run in-process. The contract: tests/fuzz/harness.py;
ik and fk answers are checked against the reference kinematics."""

from __future__ import annotations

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

PLATFORMS = ["yildiz2012", "generic66", "liu2012", "yildiz2012_twobody", "nope", "missing.toml"]
STEWART = ["yildiz2012", "generic66", "yildiz2012_damped"]

#: numbers as a person types them, with their edge cases
NUMBER_TEXT = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=64).map(repr),
    st.integers(-(2**80), 2**80).map(str),
    st.sampled_from(
        [
            "0",
            "-0",
            "1e-10",
            "-1e-10",
            "1e308",
            "-1e308",
            "1e999",
            "nan",
            "-inf",
            "inf",
            "abc",
            "",
            "1,2",
            "0x1",
            "1e",
            "--",
            "-",
            "1_000",
            "٣",
            "0.5",
            "2",
            "-1",
            "1e9",
            "1e-300",
        ]
    ),  # fmt: skip
)


def near(value: float, spread: float):
    return st.floats(value - spread, value + spread).map(repr)


@FUZZ
@given(
    plat=st.sampled_from(STEWART + ["liu2012"]),
    pose=st.lists(st.one_of(near(0.0, 0.05), NUMBER_TEXT), min_size=6, max_size=6),
    z=near(0.40, 0.08),
    deg=st.booleans(),
    convention=st.sampled_from(["xyz", "zyx", "paper", "rpy"]),
    strict=st.booleans(),
)
def test_ik_single_poses(plat, pose, z, deg, convention, strict):
    pose = [*pose[:2], z if plat != "liu2012" else pose[2], *pose[3:]]
    argv = ["ik", plat, "--pose", *pose, "--convention", convention]
    argv += ["--deg"] * deg + ["--strict"] * strict
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        r = run_cli(argv)
        check_contract(r, folder, files_in(folder), argv=argv, names=pose)
        if r.code == 0:
            p = hd.preset(plat)
            vals = [float(v) for v in pose]
            coords, ok = reference_coordinates(p, vals[:3], vals[3:], convention, deg)
            got = np.array([float(line.split()[1]) for line in r.out.splitlines()[1:7]])
            if np.isfinite(coords).all() and ok.all():
                np.testing.assert_allclose(got, coords, atol=2e-9, rtol=1e-12, err_msg=r.out)
            if outside_stroke(p, coords, ok):  # flagged, or refused with --strict
                assert "warning:" in r.out and not strict, r.out


@FUZZ
@given(
    plat=st.sampled_from(STEWART + ["liu2012"]),
    lengths=st.lists(st.one_of(near(0.40, 0.06), NUMBER_TEXT), min_size=6, max_size=6),
    continuation=st.booleans(),
    max_condition=st.one_of(st.none(), NUMBER_TEXT),
)
def test_fk_single_lengths(plat, lengths, continuation, max_condition):
    p = hd.preset(plat)
    if plat == "liu2012":  # slider coordinates about its home
        home = p.inverse_kinematics(p.home).coordinates
        lengths = [
            repr(float(home[i]) + float(v) - 0.4) if _is_float(v) else v
            for i, v in enumerate(lengths)
        ]
    argv = ["fk", plat, "--lengths", *lengths] + ["--continuation"] * continuation
    if max_condition is not None:
        argv += ["--max-condition", max_condition]
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        r = run_cli(argv)
        check_contract(r, folder, files_in(folder), argv=argv, names=lengths)
        if r.code == 0:  # the printed pose reproduces the lengths (reference IK)
            pos = [float(s.split("=")[1]) for s in r.out.splitlines()[0].split(":")[1].split(",")]
            ang = [float(v) for v in r.out.splitlines()[1].split(":")[1].split()]
            coords, ok = reference_coordinates(p, pos, ang)
            assert ok.all()
            np.testing.assert_allclose(
                coords, [float(v) for v in lengths], atol=5e-8, err_msg=r.out
            )
            assert "cond(K^L) = " in r.out


def _is_float(text: str) -> bool:
    try:
        return np.isfinite(float(text))
    except ValueError:
        return False


OPTION_VALUES = {
    "simulate": {
        "--scenario": st.sampled_from(["1", "2", "3", "4", "5", "0", "x"]),
        "--voltages": st.lists(st.one_of(near(3.357, 0.3), NUMBER_TEXT), min_size=5, max_size=7),
        "--forces": st.lists(st.one_of(near(4.0, 5.0), NUMBER_TEXT), min_size=6, max_size=6),
        "--duration": st.one_of(near(0.01, 0.01), NUMBER_TEXT),
        "--dt": st.one_of(near(0.005, 0.004), NUMBER_TEXT),
        "--rtol": st.one_of(st.sampled_from(["1e-6", "1e-8"]), NUMBER_TEXT),
        "--atol": st.one_of(st.sampled_from(["1e-8", "-1e-10"]), NUMBER_TEXT),
        "--fixed-step": st.one_of(st.sampled_from(["1e-4", "1e-3", "1e-9"]), NUMBER_TEXT),
        "--fixed-method": st.sampled_from(["radau5", "rk4", "euler"]),
        "--method": st.sampled_from(["compiled", "LSODA", "Radau", "RK45", "nope"]),
        "--start": st.sampled_from(["home", "minimum", "max"]),
        "--max-memory": NUMBER_TEXT,
        "--max-steps": NUMBER_TEXT,
        "--convention": st.sampled_from(["xyz", "paper", "zyx", "abc"]),
    },
    "track": {
        "--trajectory": st.sampled_from(["circle", "sine", "step", "ellipse", "spiral"]),
        "--controller": st.sampled_from(["pd", "ctc", "lqr", "pid"]),
        "--duration": st.one_of(near(0.02, 0.02), NUMBER_TEXT),
        "--rate": st.one_of(st.sampled_from(["1000", "200", "1e9"]), NUMBER_TEXT),
        "--scale": st.one_of(near(1.0, 1.0), NUMBER_TEXT),
        "--omega-n": st.one_of(near(20.0, 10.0), NUMBER_TEXT),
        "--zeta": st.one_of(near(1.0, 0.5), NUMBER_TEXT),
        "--noise": st.one_of(st.sampled_from(["0", "1e-6"]), NUMBER_TEXT),
        "--max-memory": NUMBER_TEXT,
        "--max-steps": NUMBER_TEXT,
        "--plant-error": st.one_of(near(0.0, 0.3), NUMBER_TEXT),
    },
    "eig": {
        "--pose": st.lists(st.one_of(near(0.0, 0.03), NUMBER_TEXT), min_size=1, max_size=7).map(
            lambda v: ",".join(["0", "0", "0.4"][: max(0, 3 - len(v))] + v)
        ),
        "--grid": st.sampled_from(
            [
                "z=0.38:0.42:3",
                "x=-0.01:0.01:2,z=0.4:0.4:1",
                "z=1.0",
                "q=1:2:3",
                "z=0.4:0.38:-2",
                "z=0.38:0.42:100000000",
                "x=a",
                "gamma=-5:5:3,z=0.4:0.4:1",
            ]
        ),  # fmt: skip
        "--convention": st.sampled_from(["xyz", "paper", "zyx", "abc"]),
    },
    "bondgraph": {
        "--view": st.sampled_from(["leg", "full", "reduced", "mgy", "motor", "leg-kinematic", "x"]),
        "--state": st.sampled_from(["rest", "random", "random:3", "random:x", "1,2,3", "nope.npy"]),
        "--input": st.sampled_from(["hold", "3,3,3,3,3,3", "1,2", "a,b,c,d,e,f"]),
        "--leg": st.sampled_from(["1", "6", "0", "7", "x"]),
        "--drive": st.sampled_from(["voltage", "force", "current"]),
    },
    "verify": {
        "--states": st.sampled_from(["1", "2", "0", "-3", "1e8", "x", "100000000"]),
        "--max-states": st.sampled_from(["10", "0", "-1", "x"]),
        "--seed": st.sampled_from(["0", "-1", "x", "99999999999999999999"]),
        "--duration": st.one_of(st.sampled_from(["0.01", "inf", "nan", "11"]), NUMBER_TEXT),
    },
    "reproduce": {},
}
FLAGS = {
    "simulate": ["--no-stop", "--quiet", "--force"],
    "track": ["--pid", "--force"],
    "eig": ["--phi-only", "--quiet", "--force"],
    "bondgraph": ["--png", "--no-causality", "--force"],
    "verify": ["--no-mujoco", "--quiet"],
    "reproduce": ["--quiet"],
}
#: options each command is refused without (or given a cheap value): the fuzzer mutates
#: the others; the run commands are kept short unless a mutation says otherwise
DEFAULTS = {
    "simulate": {"--scenario": "1", "--duration": "0.01"},
    "track": {"--duration": "0.02"},
    "eig": {"--pose": "0,0,0.4"},
    "bondgraph": {"--view": "leg"},
    "verify": {"--states": "2", "--duration": "0.01"},
}


@st.composite
def command_lines(draw):
    runs = ["simulate", "track", "eig", "bondgraph", "verify"]
    cmd = draw(st.sampled_from(runs * 3 + ["reproduce", "presets", "info", "frobnicate"]))
    plat = draw(st.sampled_from(PLATFORMS if cmd not in ("reproduce", "presets") else [None]))
    argv = [cmd] + ([plat] if plat else [])
    values = OPTION_VALUES.get(cmd, {})
    chosen = dict(DEFAULTS.get(cmd, {}))
    if cmd == "simulate" and values:  # one input source, perhaps replaced
        source = draw(st.sampled_from(["--scenario", "--voltages", "--forces"]))
        if source != "--scenario":
            del chosen["--scenario"]
            chosen[source] = None
    names = []
    for opt in (
        draw(st.lists(st.sampled_from(sorted(values)), max_size=3, unique=True)) if values else []
    ):
        chosen[opt] = None
    if cmd == "eig" and "--grid" in chosen:
        del chosen["--pose"]  # one pose set (the grid) instead of the default one pose
    for opt, val in chosen.items():
        if val is None or opt in names:
            val = draw(values[opt])
            names += val if isinstance(val, list) else [val]
        argv += [opt, *(val if isinstance(val, list) else [val])]
    if cmd in FLAGS:
        argv += draw(st.lists(st.sampled_from(FLAGS[cmd]), max_size=2, unique=True))
    if cmd == "verify" and "--no-mujoco" not in argv and draw(st.integers(0, 3)):
        argv.append("--no-mujoco")  # mostly: the MuJoCo comparisons take seconds
    if cmd == "reproduce":  # argument errors only: a whole report takes minutes
        argv += draw(st.sampled_from([["--out"], ["--bogus"], ["extra"], ["--quiet", "--out"]]))
    if draw(st.sampled_from([False] * 19 + [True])):  # a stray or repeated argument
        argv.insert(
            draw(st.integers(1, len(argv))),
            draw(st.sampled_from(["--bogus", "-x", "extra", "--out"])),
        )
    return argv, names


@FUZZ
@given(command_lines())
def test_command_lines(case):
    argv, names = case
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        if argv[0] in ("simulate", "track", "eig"):
            argv = [*argv, "--out", str(folder / "run")]
        if argv[0] == "bondgraph":
            argv = [*argv, "--out", str(folder / "graph.svg")]
        before = files_in(folder)
        r = run_cli(argv)
        # 1: simulate/track runs that end early, verify's failed residual (all say so)
        check_contract(
            r,
            folder,
            before,
            argv=argv,
            names=names,
            allow_1=argv[0] in ("simulate", "track", "verify"),
        )
        if r.code == 1:
            assert r.out.strip() or r.err.strip()
