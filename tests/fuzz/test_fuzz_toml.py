"""Fuzzed geometry files: the presets' TOML files (geometry/presets/*.toml) with one or two
mutated lines (values of every kind, deleted and unknown keys, broken syntax, deep nesting,
encodings, truncation), read by ``hexadyn info`` and ``hexadyn ik --pose``. The contract:
tests/fuzz/harness.py; a pose that ik answers is checked against the reference kinematics."""

from __future__ import annotations

import re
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
from hexadyn.geometry.presets import preset_path

PRESETS = hd.presets()
TEXTS = {name: preset_path(name).read_text(encoding="utf-8") for name in PRESETS}
ASSIGNMENT = re.compile(r"^(\s*)([A-Za-z_][A-Za-z_0-9]*)(\s*=\s*)(.*?)(\s*#.*)?$")

LITERALS = st.one_of(
    st.sampled_from(
        [
            "99999999999999999999",
            "-99999999999999999999",
            "9223372036854775808",
            "0",
            "-0.0",
            "1e-300",
            "1e300",
            "-1e300",
            "inf",
            "-inf",
            "nan",
            "true",
            '"0.4_0"',
            "'text'",
            "[]",
            "[[]]",
            "{}",
            "{ a = 1 }",
            "1.0",
            "2",
            "0.4_0",
            "-1",
            "1e-12",
            "[1, 2]",
            "[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]",
            '["a", "b", "c"]',
            "[nan, 0, 0]",
            "1979-05-27",
            "0x10",
            "[1, [2]]",
        ]
    ),  # fmt: skip
    st.floats(allow_nan=True, allow_infinity=True).map(
        lambda v: (
            "nan"
            if v != v
            else ("inf" if v == float("inf") else ("-inf" if v == -float("inf") else repr(v)))
        )
    ),
    st.integers(min_value=-(2**70), max_value=2**70).map(str),
    st.integers(min_value=1, max_value=6000).map(lambda d: "[" * d + "]" * d),
    st.lists(st.floats(-2, 2), min_size=0, max_size=8).map(
        lambda v: "[" + ", ".join(map(repr, v)) + "]"
    ),
)


def _scaled(value: str, factor: float) -> str:
    """The numbers of a value (a number or an array of them) times ``factor``."""
    return re.sub(r"-?\d+\.?\d*(e-?\d+)?", lambda m: repr(float(m.group()) * factor), value)


@st.composite
def mutated_files(draw):
    name = draw(st.sampled_from(PRESETS))
    lines = TEXTS[name].split("\n")
    keys = [k for k, line in enumerate(lines) if ASSIGNMENT.match(line)]
    names = []
    for _ in range(draw(st.integers(1, 2))):
        op = draw(
            st.sampled_from(["value", "value", "scale", "delete", "unknown", "syntax", "table"])
        )
        k = draw(st.sampled_from(keys))
        m = ASSIGNMENT.match(lines[k])
        if m is None:  # deleted or replaced by an earlier mutation
            continue
        indent, key, eq, value, _ = m.groups()
        names.append(key)
        if op == "value":
            lines[k] = f"{indent}{key}{eq}{draw(LITERALS)}"
        elif op == "scale":
            factor = draw(st.sampled_from([-1.0, 0.0, 1e-6, 0.5, 1.0001, 2.0, 10.0, 1e6, 1e200]))
            lines[k] = f"{indent}{key}{eq}{_scaled(value, factor)}"
        elif op == "delete":
            lines[k] = ""
        elif op == "unknown":
            lines[k] += f"\n{key}_x = 1"
            names.append(f"{key}_x")
        elif op == "syntax":
            lines[k] = draw(
                st.sampled_from([f"{key} = = 1", f"{key} =", "[[[", f"{key} = 1\n{key} = 2", "= 3"])
            )
        else:  # a table header deleted or duplicated
            heads = [j for j, line in enumerate(lines) if line.startswith("[")]
            j = draw(st.sampled_from(heads))
            lines[j] = draw(
                st.sampled_from(["", lines[j] + "\n" + lines[j], "[nonsense]", "[model"])
            )
    data = "\n".join(lines).encode("utf-8")
    coding = draw(st.sampled_from(["plain"] * 6 + ["bom", "latin1", "truncate"]))
    if coding == "bom":
        data = b"\xef\xbb\xbf" + data
    elif coding == "latin1":
        data = data.replace(b"name", b"n\xe9me", 1)
    elif coding == "truncate":
        data = data[: draw(st.integers(0, len(data)))]
    return name, data, names


@FUZZ
@given(mutated_files())
def test_mutated_geometry_files(case):
    name, data, names = case
    home = hd.preset(name).home
    angles = home.angles()
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        f = folder / f"{name}.toml"
        f.write_bytes(data)
        before = files_in(folder)
        r = run_cli(["info", str(f)])
        check_contract(r, folder, before, argv=["info", str(f)], names=names)
        argv = ["ik", str(f), "--pose", *(repr(float(v)) for v in [*home.position, *angles])]
        r = run_cli(argv)
        check_contract(r, folder, before, argv=argv, names=names)
        if r.code == 0:  # the answer against the reference kinematics of the loaded file
            plat = hd.Platform.from_toml(f)
            coords, ok = reference_coordinates(plat, home.position, angles)
            got = [float(line.split()[1]) for line in r.out.splitlines()[1:7]]
            np.testing.assert_allclose(got, coords, atol=2e-9, err_msg=r.out)
            if outside_stroke(plat, coords, ok):
                assert "warning:" in r.out, r.out  # never silently infeasible
