"""The fuzzing contract of the command line, shared by the tests of this folder.

Every mutated command runs in-process (:func:`hexadyn.cli.main` with stdout and stderr
captured, a fresh folder per case) and must either exit 0 with correct output (checked by
the caller against the independent kinematics of ``tests/reference``), exit 1 where the
command defines it (a flagged infeasible batch, a failed residual, a run that ended early),
or exit 2 with one stderr line ``hexadyn: error: ...``; never a traceback, never an
"internal error", never a partial or new file after a failure, never a temporary file left
behind.

Budget: ``HEXADYN_FUZZ_EXAMPLES`` cases per fuzz test (default 4, a few seconds in
``make test``; ``make fuzz`` runs 200 per test, 1 000 in all). With
``HEXADYN_FUZZ_REPORT=file.jsonl`` every case appends one line (command, exit code, whether
the error names the mutated key or value) for the counts.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, settings

from hexadyn.cli import main
from reference.kinematics_numpy import leg_state

EXAMPLES = int(os.environ.get("HEXADYN_FUZZ_EXAMPLES", "4"))
REPORT = os.environ.get("HEXADYN_FUZZ_REPORT")

#: the fuzz tests' hypothesis settings: the budget above; reproducible in ``make test``,
#: random (new cases every run) with a large budget
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=EXAMPLES <= 20,
    database=None,
    suppress_health_check=list(HealthCheck),
    print_blob=True,
)


@dataclass
class Outcome:
    code: int
    out: str
    err: str


def run_cli(argv: list[str]) -> Outcome:
    """``hexadyn argv`` in this process; argparse's SystemExit becomes its code."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else 2
    return Outcome(int(code), out.getvalue(), err.getvalue())


def files_in(folder: Path) -> dict[str, int]:
    """Every file under ``folder`` with its size."""
    return {str(p.relative_to(folder)): p.stat().st_size for p in folder.rglob("*") if p.is_file()}


def check_contract(
    r: Outcome,
    folder: Path,
    before: dict[str, int],
    *,
    argv: list[str],
    allow_1: bool = False,
    names: list[str] = (),
) -> None:
    """Assert the contract for one run (module doc); ``before`` the files before the run,
    ``names`` the mutated key or values (recorded: does the error name one of them)."""
    text = r.out + r.err
    where = f"hexadyn {' '.join(argv)}\n--- stdout\n{r.out[-2000:]}\n--- stderr\n{r.err[-2000:]}"
    assert "Traceback" not in text, where
    assert "internal error" not in r.err, where
    assert r.code in ((0, 1, 2) if allow_1 else (0, 2)), where
    after = files_in(folder)
    assert not [f for f in after if ".part" in Path(f).name], where  # no temporary file
    if r.code == 2:
        lines = r.err.rstrip("\n").split("\n")
        assert len(lines) == 1 and lines[0].startswith("hexadyn: error: "), where
        assert lines[0].strip() != "hexadyn: error:", where
        assert after == before, where  # nothing new, nothing changed
    if REPORT:
        named = any(n and n in r.err for n in names) if r.code == 2 else None
        with open(REPORT, "a") as fh:
            line = {"cmd": argv[0], "code": r.code, "named": named, "err": r.err[:200]}
            fh.write(json.dumps(line) + "\n")


# ------------------------------------------------------------------- the reference kinematics
def rotation(angles, convention: str, degrees: bool) -> np.ndarray:
    """R from three angles: xyz R = Rx(a) Ry(b) Rz(c); zyx (roll a, pitch b, yaw c)
    R = Rz(c) Ry(b) Rx(a); paper the transpose of xyz (docs/kinematics.md)."""
    a, b, c = (math.radians(v) if degrees else v for v in angles)

    def rx(t):
        return np.array([[1, 0, 0], [0, math.cos(t), -math.sin(t)], [0, math.sin(t), math.cos(t)]])

    def ry(t):
        return np.array([[math.cos(t), 0, math.sin(t)], [0, 1, 0], [-math.sin(t), 0, math.cos(t)]])

    def rz(t):
        return np.array([[math.cos(t), -math.sin(t), 0], [math.sin(t), math.cos(t), 0], [0, 0, 1]])

    if convention == "zyx":
        return rz(c) @ ry(b) @ rx(a)
    R = rx(a) @ ry(b) @ rz(c)
    return R.T if convention == "paper" else R


def reference_coordinates(plat, position, angles, convention="xyz", degrees=False):
    """(coordinates (6,), reachable (6,)) of a pose by tests/reference/kinematics_numpy."""
    R = rotation(angles, convention, degrees)
    st = leg_state(plat.legs, plat.base_points, plat.platform_points, np.asarray(position), R)
    return np.asarray(st.coords, dtype=float), np.asarray(st.ok, dtype=bool)


def outside_stroke(plat, coords, reachable, margin: float = 1e-9) -> bool:
    """The reference's verdict: a leg unreachable or clearly (``margin`` m) off its stroke."""
    if not reachable.all() or not np.isfinite(coords).all():
        return True
    if plat.stroke is None:
        return False
    return bool(
        np.any(coords < plat.stroke[:, 0] - margin) or np.any(coords > plat.stroke[:, 1] + margin)
    )


def inside_stroke(plat, coords, reachable, margin: float = 1e-9) -> bool:
    """The reference's verdict: every leg reachable and clearly inside its stroke."""
    if not reachable.all() or not np.isfinite(coords).all():
        return False
    if plat.stroke is None:
        return True
    return bool(
        np.all(coords > plat.stroke[:, 0] + margin) and np.all(coords < plat.stroke[:, 1] - margin)
    )
