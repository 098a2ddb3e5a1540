"""hexadyn.report.runs: sections' animation requests are collected per block, nested blocks
apart, and ignored outside one."""

from __future__ import annotations

from hexadyn.report.runs import add_run, collecting


def test_runs_are_collected_only_inside_collecting():
    add_run("ignored", "outside", object())  # no collector: nothing happens
    with collecting() as runs:
        add_run("a", "first", 1)
        with collecting() as inner:
            add_run("b", "second", 2)
    assert [r.name for r in runs] == ["a"] and [r.name for r in inner] == ["b"]
