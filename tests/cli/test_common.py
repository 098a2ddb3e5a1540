"""Output safety of every writing command (hexadyn.cli.common.check_outputs): an existing
output is refused unless --force, an input is never an output, files are written whole."""

from __future__ import annotations

import sys

import pytest

from hexadyn.cli import main


def _run(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def poses(tmp_path):
    p = tmp_path / "poses.csv"
    p.write_text("x,y,z,a,b,c\n0,0,0.42,0,0,0\n")
    return p


def test_ik_out_refuses_an_existing_file_unless_force(capsys, tmp_path, poses):
    legs = tmp_path / "legs.csv"
    legs.write_text("keep me\n")
    argv = ["ik", "yildiz2012", "--csv", str(poses), "--out", str(legs)]
    code, _, err = _run(capsys, argv)
    assert code == 2 and err.count("\n") == 1
    assert f"output {str(legs)!r} exists; pass --force to overwrite it" in err
    assert legs.read_text() == "keep me\n"
    code, out, _ = _run(capsys, [*argv, "--force"])
    assert code == 0 and legs.read_text().startswith("x,y,z,a,b,c,L1")


@pytest.mark.parametrize("command", ["ik", "fk"])
def test_out_equal_to_the_input_is_refused_even_with_force(capsys, tmp_path, command):
    src = tmp_path / "in.csv"
    text = (
        "x,y,z,a,b,c\n0,0,0.42,0,0,0\n"
        if command == "ik"
        else "L1,L2,L3,L4,L5,L6\n0.4,0.4,0.4,0.4,0.4,0.4\n"
    )
    src.write_text(text)
    for out in (src, tmp_path / "." / "in.csv"):
        argv = [command, "yildiz2012", "--csv", str(src), "--out", str(out), "--force"]
        code, _, err = _run(capsys, argv)
        assert code == 2 and "is the input file" in err and str(out) in err
    assert src.read_text() == text


def test_simulate_refuses_to_overwrite_its_files_unless_force(capsys, tmp_path):
    (tmp_path / "simulation.png").write_bytes(b"old")
    argv = ["simulate", "yildiz2012", "--voltages", *["3.357"] * 6, "--duration", "0.01"]
    argv += ["--out", str(tmp_path), "--no-progress"]
    code, _, err = _run(capsys, argv)
    assert code == 2 and "simulation.png' exists; pass --force" in err
    assert not (tmp_path / "simulation.csv").exists()
    code, out, _ = _run(capsys, [*argv, "--force"])
    assert code == 0 and (tmp_path / "simulation.png").stat().st_size > 1000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["simulation.csv", "simulation.png"]


def test_simulate_input_series_cannot_be_its_own_output(capsys, tmp_path):
    series = tmp_path / "simulation.csv"
    series.write_text("t,V1,V2,V3,V4,V5,V6\n0,3,3,3,3,3,3\n0.1,3,3,3,3,3,3\n")
    argv = ["simulate", "yildiz2012", "--inputs", str(series), "--out", str(tmp_path)]
    code, _, err = _run(capsys, [*argv, "--force"])
    assert code == 2 and "is the input file" in err


def test_simulate_write_failure_leaves_the_old_csv_whole(capsys, tmp_path, monkeypatch):
    import errno

    old = "t,x\n0,1\n"
    (tmp_path / "simulation.csv").write_text(old)
    real = __import__("csv").writer

    class FullDisk:
        def __init__(self, fh):
            self.w, self.n = real(fh), 0

        def writerow(self, row):
            self.n += 1
            if self.n > 2:
                raise OSError(errno.ENOSPC, "No space left on device")
            self.w.writerow(row)

    monkeypatch.setattr("hexadyn.simulation.result.csv.writer", FullDisk)
    argv = ["simulate", "yildiz2012", "--voltages", *["3.357"] * 6, "--duration", "0.01"]
    code, _, err = _run(capsys, [*argv, "--out", str(tmp_path), "--force"])
    assert code == 2 and "simulation.csv': No space left on device" in err
    assert (tmp_path / "simulation.csv").read_text() == old
    assert [p.name for p in tmp_path.iterdir()] == ["simulation.csv"]


def test_eig_refuses_existing_outputs_before_any_work(capsys, tmp_path):
    (tmp_path / "table1.csv").write_text("keep\n")
    code, out, err = _run(capsys, ["eig", "yildiz2012", "--out", str(tmp_path)])
    assert code == 2 and "table1.csv' exists; pass --force" in err and out == ""
    assert (tmp_path / "table1.csv").read_text() == "keep\n"


def test_bondgraph_refuses_an_existing_drawing_unless_force(capsys, tmp_path):
    svg = tmp_path / "g.svg"
    svg.write_text("old")
    argv = ["bondgraph", "yildiz2012", "--view", "leg", "--out", str(svg)]
    code, _, err = _run(capsys, argv)
    assert code == 2 and "g.svg' exists; pass --force" in err and svg.read_text() == "old"
    code, out, _ = _run(capsys, [*argv, "--force"])
    assert code == 0 and svg.read_text().startswith("<?xml")
    assert [p.name for p in tmp_path.iterdir()] == ["g.svg"]


class _Terminal:
    """A stand-in stderr that says it is a terminal."""

    def __init__(self, tty: bool):
        self.tty = tty

    def isatty(self) -> bool:
        return self.tty

    def write(self, text: str) -> int:
        return len(text)

    def flush(self) -> None:
        pass


@pytest.mark.parametrize(
    "argv, tty, shown",
    [
        (["verify", "yildiz2012"], True, True),
        (["verify", "yildiz2012"], False, False),  # a pipe or a log: no bar
        (["verify", "yildiz2012", "--quiet"], True, False),
        (["simulate", "yildiz2012", "--scenario", "1", "--no-progress"], True, False),
        (["eig", "yildiz2012", "--quiet"], True, False),
        (["eig", "yildiz2012"], True, True),
    ],
)
def test_progress_bars_only_on_a_terminal_and_without_quiet(monkeypatch, argv, tty, shown):
    from hexadyn.cli import build_parser
    from hexadyn.cli.common import show_progress

    monkeypatch.setattr(sys, "stderr", _Terminal(tty))
    assert show_progress(build_parser().parse_args(argv)) is shown
