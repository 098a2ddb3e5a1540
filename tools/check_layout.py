"""Architecture checks run by ``make test``: the import graph of ``src/hexadyn`` has no
cycle (imports inside functions count), nothing outside ``cli/`` imports ``cli``, no source
file is longer than the limit, and no text cites documents the repository does not hold.

Usage: ``python tools/check_layout.py [--max-lines N]``; prints every finding and exits 1
if there is one.
"""

from __future__ import annotations

import argparse
import ast
import re
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "src" / "hexadyn"
#: texts a user of the repository cannot follow: tracker numbers, the private reading notes
PROCESS_REFERENCES = re.compile(
    r"\bissue \d+|\bissues? #?\d+|\berrata\b|\bspec §|\bspec [\w-]+\.md|shared/|\bQA fix\b"
    r"|\bthe spec\b|\bspec's\b|\bspec `|(?<!docs/)\b(yildiz-model|liu321)\.md",
    re.IGNORECASE,
)


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PKG.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def import_graph() -> dict[str, set[str]]:
    """module -> the hexadyn modules it imports (a package import means its __init__)."""
    mods = {module_name(p): p for p in PKG.rglob("*.py")}
    graph: dict[str, set[str]] = defaultdict(set)
    for name, path in mods.items():
        is_pkg = path.name == "__init__.py"
        base = name.split(".") if is_pkg else name.split(".")[:-1]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            targets: list[str] = []
            if isinstance(node, ast.ImportFrom):
                mod = node.module or ""
                if node.level:
                    mod = ".".join(base[: len(base) - node.level + 1] + ([mod] if mod else []))
                targets = [f"{mod}.{a.name}" for a in node.names] + [mod]
            elif isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            for t in targets:
                while t and t not in mods:
                    t = t.rpartition(".")[0]
                if t and t != name and t.startswith("hexadyn"):
                    graph[name].add(t)
                    # importing a submodule runs every enclosing package's __init__
                    parent = t.rpartition(".")[0]
                    while parent and not name.startswith(parent + ".") and parent != name:
                        graph[name].add(parent)
                        parent = parent.rpartition(".")[0]
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []
    counter = [0]
    sys.setrecursionlimit(10_000)

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in list(graph):
        if v not in index:
            visit(v)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-lines", type=int, default=700)
    args = ap.parse_args(argv)
    findings: list[str] = []
    graph = import_graph()
    for comp in cycles(graph):
        findings.append("import cycle: " + " -> ".join(comp))
    for mod, deps in sorted(graph.items()):
        if not mod.startswith("hexadyn.cli") and any(d.startswith("hexadyn.cli") for d in deps):
            findings.append(f"{mod} imports hexadyn.cli (only the CLI may)")
    for path in sorted(PKG.rglob("*.py")):
        n = len(path.read_text(encoding="utf-8").splitlines())
        if n > args.max_lines:
            findings.append(f"{path.relative_to(ROOT)}: {n} lines > {args.max_lines}")
    texts = [*PKG.rglob("*.py"), *PKG.rglob("*.toml"), *(ROOT / "docs").rglob("*.md")]
    texts += [*(ROOT / "benchmarks").rglob("*.py"), ROOT / "README.md"]
    for path in texts:
        for ln, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            m = PROCESS_REFERENCES.search(line)
            if m:
                findings.append(f"{path.relative_to(ROOT)}:{ln}: cites {m.group(0)!r}")
    for f in findings:
        print(f)
    print(f"check_layout: {len(findings)} finding(s)")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
