"""Every ```python block of README.md and of every docs/*.md page runs as written.

Each block runs in a fresh namespace, in a temporary working directory (blocks may write
files), so it must be self-contained: its own imports, no names from an earlier block. A
result quoted in a comment after a print, ``print(x)  # "text"``, must appear in what the
block prints.
"""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib.pyplot as plt
import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
_BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)
_QUOTED = re.compile(r'^\s*print\(.*#\s*"([^"]+)"', re.M)


def _blocks() -> list[tuple[str, int, str]]:
    """(page relative to the repository, line of the opening fence, code) of every block."""
    out = []
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        name = page.relative_to(ROOT).as_posix()
        for m in _BLOCK.finditer(text):
            out.append((name, text.count("\n", 0, m.start()) + 1, m.group(1)))
    return out


BLOCKS = _blocks()


def test_readme_and_guide_have_python_blocks():
    pages = {name for name, _, _ in BLOCKS}
    assert "README.md" in pages
    assert "docs/guide.md" in pages
    assert len(BLOCKS) >= 10


def test_quoted_prints_are_found():
    """The pattern that checks quoted results sees indented prints too."""
    code = 'for k in range(1):\n    print("a b")  # "a b"\nprint(1)  # "1"\n'
    assert _QUOTED.findall(code) == ["a b", "1"]


@pytest.mark.parametrize(
    ("page", "line", "code"), BLOCKS, ids=[f"{name}:{line}" for name, line, _ in BLOCKS]
)
def test_python_block_runs(page, line, code, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    try:
        exec(compile(code, f"{page}:{line}", "exec"), {"__name__": "__docs__"})
    finally:
        plt.close("all")
    out = capsys.readouterr().out
    for quoted in _QUOTED.findall(code):
        assert quoted in out, f"{page}:{line}: the comment says {quoted!r}; printed:\n{out}"


def _slug(heading: str) -> str:
    """GitHub's anchor of a Markdown heading: lower case, punctuation dropped, spaces → -."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def _anchors(page: Path) -> set[str]:
    text = re.sub(r"^```.*?^```", "", page.read_text(encoding="utf-8"), flags=re.S | re.M)
    return {_slug(m.group(1)) for m in re.finditer(r"^#+ (.*)$", text, re.M)}


@pytest.mark.parametrize("page", PAGES, ids=[p.relative_to(ROOT).as_posix() for p in PAGES])
def test_relative_links_resolve(page):
    """Every relative link of the page names an existing file and, for a Markdown page, an
    existing heading."""
    bad = []
    for m in re.finditer(r"\]\(([^)#\s]*)(#[^)\s]*)?\)", page.read_text(encoding="utf-8")):
        path, anchor = m.group(1), m.group(2)
        if path.startswith(("http://", "https://", "mailto:")):
            continue
        target = (page.parent / path).resolve() if path else page.resolve()
        if not target.exists():
            bad.append(f"{path}: no such file")
        elif anchor and target.suffix == ".md" and anchor[1:] not in _anchors(target):
            bad.append(f"{path}{anchor}: no such heading")
    assert not bad, f"{page.relative_to(ROOT)}: " + "; ".join(bad)
