"""The runs a report section wants animated in ``index.html``.

A section calls :func:`add_run` with a result it computed; :func:`hexadyn.report.document.
reproduce` collects them per section (:func:`collecting`) and :mod:`hexadyn.report.html`
writes one interactive animation page per run. Outside :func:`collecting` (a section called
on its own) :func:`add_run` does nothing.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from typing import Any

from hexadyn.geometry.platform import Platform


@dataclass(frozen=True)
class ReportRun:
    """One run to animate: file stem ``name`` (letters, digits, ``_``), a title, the result
    (SimulationResult or tracking result), its platform (None: the result's model's)."""

    name: str
    title: str
    result: Any
    platform: Platform | None = None


_RUNS: ContextVar[list[ReportRun] | None] = ContextVar("report_runs", default=None)


@contextmanager
def collecting() -> Iterator[list[ReportRun]]:
    """Collect the :func:`add_run` calls made inside the block into the yielded list."""
    runs: list[ReportRun] = []
    token = _RUNS.set(runs)
    try:
        yield runs
    finally:
        _RUNS.reset(token)


def add_run(name: str, title: str, result: Any, platform: Platform | None = None) -> None:
    """Ask for an animation of ``result`` in the HTML report (no-op outside
    :func:`collecting`)."""
    runs = _RUNS.get()
    if runs is not None:
        runs.append(ReportRun(name, title, result, platform))


__all__ = ["ReportRun", "add_run", "collecting"]
