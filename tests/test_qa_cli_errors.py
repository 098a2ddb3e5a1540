"""QA: a request too large for memory (e.g. ``--duration 1e9``) is one ``hexadyn: error``
line with exit code 2, not an "internal error"."""

from hexadyn import cli
from hexadyn.cli import geometry_cmds


def test_memory_error_is_one_line(capsys, monkeypatch):
    def huge(args):
        raise MemoryError("Unable to allocate 745. GiB for an array with shape (100000000001,)")

    monkeypatch.setattr(geometry_cmds, "_presets", huge)  # looked up when the parser is built
    code = cli.main(["presets"])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("hexadyn: error: out of memory") and err.count("\n") == 1
    assert "745. GiB" in err and "internal error" not in err
