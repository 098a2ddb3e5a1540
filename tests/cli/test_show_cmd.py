"""``hexadyn show``: writes the view, refuses to overwrite, bad poses and suffixes are one line."""

from __future__ import annotations

from PIL import Image

from hexadyn.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_show_writes_a_png_and_refuses_to_overwrite(capsys, tmp_path):
    out = tmp_path / "v.png"
    code, text, _ = run(capsys, "show", "liu2012", "--out", str(out), "--dpi", "60")
    assert code == 0 and f"wrote {out}" in text
    w, h = Image.open(out).size
    assert (w, h) == (round(6.4 * 60), round(5.6 * 60))
    before = out.read_bytes()
    code, _, err = run(capsys, "show", "yildiz2012", "--out", str(out))
    assert code == 2 and "exists; pass --force" in err and err.count("\n") == 1
    assert out.read_bytes() == before
    code, _, _ = run(
        capsys, "show", "yildiz2012", "--pose", "0.02", "0", "0.42", "5", "-3", "10", "--deg",
        "--out", str(out), "--force", "--dpi", "60",
    )  # fmt: skip
    assert code == 0 and out.read_bytes() != before


def test_show_errors(capsys, tmp_path):
    code, _, err = run(capsys, "show", "yildiz2012", "--out", str(tmp_path / "v.jpg"))
    assert code == 2 and "must end in .png, .pdf, .svg" in err
    code, _, err = run(
        capsys, "show", "liu2012", "--pose", "0", "0", "0.5", "0", "0", "0",
        "--out", str(tmp_path / "v.png"),
    )  # fmt: skip
    assert code == 2 and "cannot reach its platform joint" in err
    assert not (tmp_path / "v.png").exists()
    code, _, err = run(capsys, "show", "nosuch", "--out", str(tmp_path / "v.png"))
    assert code == 2 and "unknown preset" in err


def test_show_notes_a_pose_outside_the_stroke(capsys, tmp_path):
    code, text, _ = run(
        capsys, "show", "yildiz2012", "--pose", "0", "0", "0.47", "0", "0", "0",
        "--out", str(tmp_path / "v.png"), "--dpi", "40",
    )  # fmt: skip
    assert code == 0 and "outside the workspace" in text and "stroke maximum" in text
