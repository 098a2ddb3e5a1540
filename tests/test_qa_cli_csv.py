"""QA: CSV input/output of ``hexadyn ik``/``fk`` — ragged rows, empty files, unwritable
outputs give one line naming the file and line; batch output is lossless (IK → FK → IK)."""

from pathlib import Path

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.cli import main


def _run(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("x,y,z,a,b,c\n0,0,0.42,0,0,0,5\n", "line 2: 7 values, but the header has 6 columns"),
        ("x,y,z,a,b,c\n0,0,0.42,0,0\n", "line 2: 5 values, but the header has 6 columns"),
        ("", "empty file (expected a header x,y,z,a,b,c)"),
        ("x,y,z,a,b,c\n0,0,abc,0,0,0\n", "line 2: not a number in column z ('abc')"),
        ("x,y,z,a,b,c\n0,0,0.42,0,0,0\n0,0,nan,0,0,0\n", "line 3, column z: nan is not finite"),
    ],
)
def test_bad_pose_csv(capsys, tmp_path, text, needle):
    p = tmp_path / "poses.csv"
    p.write_text(text)
    code, _, err = _run(capsys, ["ik", "yildiz2012", "--csv", str(p)])
    assert code == 2
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err


def test_unwritable_output(capsys, tmp_path):
    p = tmp_path / "poses.csv"
    p.write_text("x,y,z,a,b,c\n0,0,0.42,0,0,0\n")
    out = tmp_path / "no_such_dir" / "legs.csv"
    code, _, err = _run(capsys, ["ik", "yildiz2012", "--csv", str(p), "--out", str(out)])
    assert code == 2 and f"cannot write {str(out)!r}: No such file or directory" in err


def test_csv_round_trip_is_lossless(capsys, tmp_path):
    poses, legs, back = (tmp_path / n for n in ("p.csv", "l.csv", "b.csv"))
    poses.write_text("x,y,z,a,b,c\n0.01,-0.005,0.41,0.02,-0.01,0.03\n0,0,0.42,0,0,0\n")
    assert _run(capsys, ["ik", "yildiz2012", "--csv", str(poses), "--out", str(legs)])[0] == 0
    assert _run(capsys, ["fk", "yildiz2012", "--csv", str(legs), "--out", str(back)])[0] == 0
    a = np.loadtxt(poses, delimiter=",", skiprows=1)
    L = np.loadtxt(legs, delimiter=",", skiprows=1)[:, 6:]
    plat = hd.preset("yildiz2012")
    exact = plat.inverse_kinematics(hd.Pose.from_angles(a[:, :3], a[:, 3:])).lengths
    assert np.array_equal(L, exact)  # bit-exact: no 12-significant-digit rounding
    b = np.loadtxt(back, delimiter=",", skiprows=1)[:, 6:]
    assert np.max(np.abs(a - b)) < 1e-12  # FK's own tolerance (1e-12 m in leg lengths)


def test_fk_single_pose_output(capsys, tmp_path):
    argv = ["fk", "yildiz2012", "--lengths", "0.35", "0.45", "0.35", "0.45", "0.35", "0.45"]
    code, out, _ = _run(capsys, argv)
    assert code == 0 and "-0.000000000" not in out and "warning" not in out
    # a file with a 10° base-joint limit: FK warns about the joint angles it found
    text = (Path(hd.__file__).parent / "geometry" / "presets" / "yildiz2012.toml").read_text()
    head = text[: text.index("[model]")]
    f = tmp_path / "lim.toml"
    f.write_text(head + "[limits]\nbase_joint_deg = 10\n")
    code, out, _ = _run(capsys, [argv[0], str(f), *argv[2:]])
    assert code == 0
    assert (
        out.count("warning: leg") == 3
        and "base joint angle 0.69591 rad > limit 0.174533 rad" in out
    )
