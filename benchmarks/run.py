"""Benchmark table runner: ``make bench`` (= ``.venv/bin/python benchmarks/run.py``).

Imports every ``benchmarks/bench_*.py`` module, calls its ``run()`` (a list of rows
``(name, measured value with unit, target, passed)``; ``passed`` is True/False where the
target is a bound the figure must meet, None for figures shown for scale) and prints one
aligned table with a pass/fail column. A module that fails to import or run shows one row
with its error instead of stopping the table. Exit status 1 if any row failed.

Usage: ``python benchmarks/run.py [SUBSTRING ...]`` runs only the modules whose name contains
one of the substrings (e.g. ``kinematics``).
"""

from __future__ import annotations

import importlib.util
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _modules(filters: list[str]) -> list[Path]:
    mods = sorted(HERE.glob("bench_*.py"))
    if filters:
        mods = [m for m in mods if any(f in m.stem for f in filters)]
    return mods


def _run_module(path: Path) -> list[tuple[str, str, str]]:
    spec = importlib.util.spec_from_file_location(path.stem, path)
    mod = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(mod)
        rows = list(mod.run())
    except Exception as exc:  # one failing bench must not hide the others
        return [(path.stem, f"ERROR {type(exc).__name__}: {exc}", "", "FAIL")]
    out = []
    for r in rows:
        ok = r[3] if len(r) > 3 else None
        verdict = "-" if ok is None else ("pass" if ok else "FAIL")
        out.append((str(r[0]), str(r[1]), str(r[2]), verdict))
    return out


def format_table(rows: list[tuple[str, ...]]) -> str:
    """Rows (module, name, value, target, verdict) as an aligned plain-text table."""
    header = ("module", "benchmark", "measured", "target", "result")
    widths = [max(len(r[k]) for r in [header, *rows]) for k in range(5)]
    line = "  ".join("-" * w for w in widths)
    out = ["  ".join(h.ljust(w) for h, w in zip(header, widths, strict=True)), line]
    out += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows]
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    filters = sys.argv[1:] if argv is None else argv
    sys.path.insert(0, str(HERE))
    rows = []
    t0 = time.perf_counter()
    for path in _modules(filters):
        mod = path.stem.removeprefix("bench_")
        rows += [(mod, *r) for r in _run_module(path)]
    if not rows:
        print("no benchmarks found")
        return 1
    print(format_table(rows))
    failed = sum(r[-1] == "FAIL" for r in rows)
    print(
        f"\n({time.perf_counter() - t0:.1f} s; timings depend on the machine and its load; "
        f"{failed} row(s) failed)"
    )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
