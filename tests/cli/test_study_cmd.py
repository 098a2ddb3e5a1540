"""``hexadyn study FILE --out DIR``: runs, resumes, one-line errors with exit 2."""

import pytest

from hexadyn.cli import main
from hexadyn.studies.store import load_study

STUDY = """version = 1
rig = "yildiz2012"
samples = 4
seed = 1
method = "lhs"
batch_size = 2
[task]
kind = "track"
duration = 0.2
[vary.m_p]
distribution = "normal"
mean = 1.387
std = 0.1
[metrics]
keep = ["max_error", "peak_voltage"]
[limits]
max_error = 1e-3
"""


def test_runs_resumes_and_summarises(tmp_path, capsys):
    f = tmp_path / "s.toml"
    f.write_text(STUDY)
    args = ["study", str(f), "--out", str(tmp_path / "o"), "--workers", "1", "--no-progress"]
    assert main(args) == 0
    out = capsys.readouterr()
    assert "4 samples" in out.out and "max_error" in out.out and "failure probability" in out.out
    assert "in 2 batches of 2" in out.err
    assert main(args) == 0
    assert "2 done already" in capsys.readouterr().err
    df = load_study(tmp_path / "o")
    assert len(df) == 4 and df["passed"].dtype == bool


@pytest.mark.parametrize(
    "text, extra, words",
    [
        (STUDY.replace('"lhs"', '"magic"'), [], "method = 'magic'"),
        (STUDY, ["--workers", "0"], "--workers 0 must be >= 1"),
        (STUDY, ["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "no effect with"),
        ("version = 1\n[task", [], "not valid TOML"),
    ],
)
def test_bad_input_one_line_exit_2(tmp_path, capsys, text, extra, words):
    f = tmp_path / "s.toml"
    f.write_text(text)
    assert main(["study", str(f), "--out", str(tmp_path / "o"), *extra]) == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1


def test_no_results_folder_after_a_refused_start(tmp_path, capsys):
    """The results folder is made once the cluster is up: a bad scheduler address leaves
    none; an --out that is a file is named as such."""
    f = tmp_path / "s.toml"
    f.write_text(STUDY)
    out = tmp_path / "new" / "o"
    assert main(["study", str(f), "--out", str(out), "--scheduler", "nonsense"]) == 2
    err = capsys.readouterr().err
    assert "nonsense" in err and err.count("\n") == 1
    assert not (tmp_path / "new").exists()
    assert main(["study", str(f), "--out", str(f), "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert f"results folder {str(f)!r} is a file" in err and err.count("\n") == 1
    assert f.read_text() == STUDY
