"""QA fix: no docs suggest ``import hexadyn.<name> as ...`` where ``hexadyn.<name>`` is not the
module (``hd.simulate`` and ``hd.presets`` are functions that hide their modules' names)."""

from __future__ import annotations

import importlib
import pkgutil
import re
import types
from pathlib import Path

import hexadyn as hd

ROOT = Path(__file__).resolve().parents[1]


def _shadowed() -> set[str]:
    return {
        m.name
        for m in pkgutil.iter_modules(hd.__path__)
        if not isinstance(getattr(hd, m.name, None), types.ModuleType | type(None))
    }


def test_simulate_is_shadowed_and_the_module_is_reachable():
    assert "simulate" in _shadowed()
    import hexadyn.simulate as m  # the trap itself: binds the function

    assert m is hd.simulate and callable(m)
    assert isinstance(importlib.import_module("hexadyn.simulate"), types.ModuleType)


def test_no_doc_suggests_importing_a_shadowed_module_as_a_name():
    names = "|".join(sorted(_shadowed()))
    pat = re.compile(rf"import hexadyn\.({names}) as")
    files = [ROOT / "README.md", *sorted((ROOT / "src" / "hexadyn").rglob("*.py"))]
    bad = []
    for f in files:
        for ln, line in enumerate(f.read_text(encoding="utf-8").splitlines(), 1):
            if pat.search(line) and "binds the *function*" not in line:
                bad.append(f"{f.relative_to(ROOT)}:{ln}: {line.strip()}")
    assert not bad, bad
