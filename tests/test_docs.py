"""Every ```python block of README.md runs as written, each in a fresh namespace.

The blocks must be self-contained (their own imports, no names from an earlier block); the
printed results quoted in their comments must be what the code prints.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
_BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def _blocks() -> list[tuple[int, str]]:
    text = README.read_text(encoding="utf-8")
    return [(text.count("\n", 0, m.start()) + 1, m.group(1)) for m in _BLOCK.finditer(text)]


BLOCKS = _blocks()


def test_readme_has_python_blocks():
    assert len(BLOCKS) >= 5


@pytest.mark.parametrize(("line", "code"), BLOCKS, ids=[f"line{ln}" for ln, _ in BLOCKS])
def test_readme_python_block_runs(line, code, tmp_path, monkeypatch, capsys):
    import matplotlib.pyplot as plt

    monkeypatch.chdir(tmp_path)  # blocks may write files (run.csv)
    try:
        exec(compile(code, f"README.md:{line}", "exec"), {"__name__": "__readme__"})
    finally:
        plt.close("all")
    out = capsys.readouterr().out
    # a quoted result in a print(...) comment is what that print shows
    for quoted in re.findall(r'^print\(.*#\s*"([^"]+)"', code, re.M):
        assert quoted in out, f"README.md:{line}: the comment says {quoted!r}; printed:\n{out}"
