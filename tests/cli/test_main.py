"""The command line's error handling: every failure is one ``hexadyn: error`` line with exit
code 2 (memory, OS errors naming the path, broken pipes), never a traceback."""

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


def test_os_error_names_the_path(capsys, tmp_path):
    out = tmp_path / "no_such_dir" / "x" / "run"
    blocker = tmp_path / "no_such_dir"
    blocker.write_text("a file where a folder should be")
    code = cli.main(["reproduce", "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "[Errno" not in err
    assert str(blocker) in err or str(out) in err


def test_describe():
    e = FileNotFoundError(2, "No such file or directory", "/x/y.csv")
    assert cli._describe(e) == "'/x/y.csv': No such file or directory"
    assert cli._describe(ValueError("bad value 3")) == "bad value 3"


def test_broken_pipe_is_quiet(capsys, monkeypatch):
    def gone(args):
        raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(geometry_cmds, "_presets", gone)
    assert cli.main(["presets"]) == 141
    assert capsys.readouterr().err == ""
