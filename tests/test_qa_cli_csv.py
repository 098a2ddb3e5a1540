"""QA: CSV input/output of ``hexadyn ik``/``fk`` — ragged rows, empty files, unwritable
outputs give one line naming the file and line; batch output is lossless (IK → FK → IK)."""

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
