"""Markdown helpers of the report sections: tables and the terminal view of a section."""

from __future__ import annotations

from collections.abc import Sequence


def plain(markdown: str) -> str:
    """The Markdown without image lines (and the blank lines they leave), for the terminal."""
    out: list[str] = []
    for ln in markdown.splitlines():
        if ln.lstrip().startswith("![") or (not ln.strip() and out and not out[-1].strip()):
            continue
        out.append(ln)
    return "\n".join(out)


def table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A Markdown table of string cells."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)
