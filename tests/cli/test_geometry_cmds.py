"""``hexadyn presets | info | ik | fk`` run in-process, plus one console-script subprocess."""

from __future__ import annotations

import csv
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_presets_and_info(capsys):
    code, out, _ = run(capsys, "presets")
    assert code == 0
    for name in hd.presets():
        assert name in out
    code, out, _ = run(capsys, "info", "yildiz2012")
    assert code == 0 and "yildiz2012" in out and "stroke: [0.3500, 0.4500] m" in out


def test_info_from_toml_file(capsys, tmp_path):
    from hexadyn.geometry.presets import preset_path

    p = tmp_path / "rig.toml"
    shutil.copy(preset_path("generic66"), p)
    code, out, _ = run(capsys, "info", str(p))
    assert code == 0 and "generic66" in out


def _lengths(out):
    return np.array([float(line.split()[1]) for line in out.splitlines()[1:7]])


def test_ik_single_rad_and_deg(capsys):
    plat = hd.preset("yildiz2012")
    pose = hd.Pose.from_angles([0.01, 0.0, 0.42], np.deg2rad([2.0, -1.0, 3.0]))
    L = plat.inverse_kinematics(pose).lengths
    code, out, _ = run(
        capsys, "ik", "yildiz2012", "--pose", "0.01", "0", "0.42", "2", "-1", "3", "--deg"
    )
    assert code == 0
    np.testing.assert_allclose(_lengths(out), L, atol=1e-9)
    a = np.deg2rad([2.0, -1.0, 3.0])
    code, out, _ = run(capsys, "ik", "yildiz2012", "--pose", "0.01", "0", "0.42", *map(str, a))
    np.testing.assert_allclose(_lengths(out), L, atol=1e-9)
    # paper convention is a different matrix
    code, out, _ = run(
        capsys, "ik", "yildiz2012", "--pose", "0.01", "0", "0.42", "2", "-1", "3", "--deg",
        "--convention", "paper",
    )  # fmt: skip
    Lp = plat.inverse_kinematics(
        hd.Pose.from_angles([0.01, 0, 0.42], [2.0, -1.0, 3.0], "paper", degrees=True)
    ).lengths
    np.testing.assert_allclose(_lengths(out), Lp, atol=1e-9)


def test_ik_warns_outside_workspace_and_strict_fails(capsys):
    code, out, _ = run(capsys, "ik", "yildiz2012", "--pose", "0", "0", "0.3", "0", "0", "0")
    assert code == 0 and "warning: leg 1 coordinate" in out and "stroke minimum 0.35" in out
    code, out, err = run(
        capsys, "ik", "yildiz2012", "--pose", "0", "0", "0.3", "0", "0", "0", "--strict"
    )
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith("hexadyn: error: pose outside the workspace") and "leg 1" in err


def _write_csv(path, header, rows):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)


def _read_csv(path):
    """(header, numeric columns): the text column ``violation`` (last, if any) left out."""
    with open(path, newline="") as fh:
        r = list(csv.reader(fh))
    n = len(r[0]) - (r[0][-1] == "violation")
    return r[0], np.array([row[:n] for row in r[1:]], dtype=float)


def test_ik_then_fk_batch_csv(capsys, tmp_path):
    plat = hd.preset("yildiz2012")
    rng = np.random.default_rng(5)
    rows = np.c_[
        rng.uniform(-0.02, 0.02, (6, 2)), rng.uniform(0.38, 0.42, 6), rng.uniform(-3, 3, (6, 3))
    ]
    poses = tmp_path / "poses.csv"
    _write_csv(poses, ["x", "y", "z", "a", "b", "c"], rows)
    legs = tmp_path / "legs.csv"
    code, out, _ = run(capsys, "ik", "yildiz2012", "--csv", str(poses), "--deg", "--out", str(legs))
    assert code == 0 and "wrote 6 rows" in out
    header, data = _read_csv(legs)
    assert header[:12] == ["x", "y", "z", "a", "b", "c", "L1", "L2", "L3", "L4", "L5", "L6"]
    assert header[12:] == ["feasible", "violation"]
    ref = plat.inverse_kinematics(hd.Pose.from_angles(rows[:, :3], rows[:, 3:], degrees=True))
    np.testing.assert_allclose(data[:, 6:12], ref.lengths, rtol=1e-11)
    assert np.all(data[:, 12] == 1)
    # stdout variant is CSV too
    code, out, _ = run(capsys, "ik", "yildiz2012", "--csv", str(poses), "--deg")
    assert out.splitlines()[0] == ",".join(header) and len(out.splitlines()) == 7
    # fk batch back (reads L1..L6, ignores the other columns)
    back = tmp_path / "back.csv"
    code, out, _ = run(capsys, "fk", "yildiz2012", "--csv", str(legs), "--deg", "--out", str(back))
    assert code == 0
    header2, data2 = _read_csv(back)
    assert header2 == [
        "L1",
        "L2",
        "L3",
        "L4",
        "L5",
        "L6",
        "x",
        "y",
        "z",
        "a",
        "b",
        "c",
        "condition",
    ]
    _, info = plat.forward_kinematics(data[:, 6:12], return_info=True)
    np.testing.assert_allclose(data2[:, 12], info.condition, rtol=1e-9)  # cond(K^L) per row
    np.testing.assert_allclose(data2[:, 6:9], rows[:, :3], atol=1e-10)
    np.testing.assert_allclose(data2[:, 9:12], rows[:, 3:], atol=1e-8)


def test_fk_single(capsys):
    plat = hd.preset("yildiz2012")
    pose = hd.Pose.from_angles([0.01, -0.005, 0.41], [0.02, 0.03, -0.04])
    L = plat.inverse_kinematics(pose).lengths
    code, out, _ = run(capsys, "fk", "yildiz2012", "--lengths", *[f"{v:.15g}" for v in L])
    assert code == 0
    pos_line, ang_line, cond_line = out.splitlines()
    _, info = plat.forward_kinematics(L, return_info=True)
    assert cond_line.startswith(f"cond(K^L) = {info.condition:.4g} (refused above 1e+06)")
    xyz = [float(s.split("=")[1]) for s in pos_line.split(":")[1].split(",")]
    np.testing.assert_allclose(xyz, pose.position, atol=1e-9)
    np.testing.assert_allclose(
        [float(v) for v in ang_line.split(":")[1].split()], pose.angles(), atol=1e-9
    )
    code, out, _ = run(capsys, "fk", "yildiz2012", "--lengths", *map(str, L), "--continuation")
    assert code == 0 and "angles (xyz, rad)" in out


@pytest.mark.parametrize(
    "argv, match",
    [
        (["info", "nope"], "unknown preset or file 'nope'"),
        (["info", "missing.toml"], "cannot read geometry file 'missing.toml'"),
        (["fk", "yildiz2012", "--lengths", "0.3", "0.4", "0.4", "0.4", "0.4", "0.4"],
         r"leg 1 coordinate 0.3 m is outside its stroke \[0.35, 0.45\] m"),
        (["ik", "yildiz2012", "--pose", "0", "0", "nan", "0", "0", "0"], "pose must be finite"),
        (["ik", "yildiz2012", "--pose", "0", "0"], "expected 6 arguments"),
        (["frobnicate"], "invalid choice"),
        (["ik", "yildiz2012", "--pose", "0", "0", "0.4", "0", "0", "0", "--out", "o.csv"],
         "--out o.csv needs --csv INPUT"),
        (["fk", "yildiz2012", "--lengths", *["0.4"] * 6, "--out", "o.csv"], "needs --csv"),
    ],
)  # fmt: skip
def test_errors_one_line_exit_2(capsys, argv, match):
    import re

    code, out, err = run_exit(capsys, argv)
    assert code == 2
    assert err.count("\n") == 1 and "Traceback" not in err
    assert re.search(match, err), err


def run_exit(capsys, argv):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse usage errors
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def test_csv_missing_columns_and_bad_values(capsys, tmp_path):
    p = tmp_path / "p.csv"
    _write_csv(p, ["x", "y", "z", "a"], [[0, 0, 0.4, 0]])
    code, _, err = run_exit(capsys, ["ik", "yildiz2012", "--csv", str(p)])
    assert code == 2 and "missing column(s) b, c (header: x, y, z, a)" in err
    _write_csv(p, ["L1", "L2", "L3", "L4", "L5", "L6"], [[0.4, 0.4, "x", 0.4, 0.4, 0.4]])
    code, _, err = run_exit(capsys, ["fk", "yildiz2012", "--csv", str(p)])
    assert code == 2 and "line 2: not a number" in err
    _write_csv(p, ["L1", "L2", "L3", "L4", "L5", "L6"], [])
    code, _, err = run_exit(capsys, ["fk", "yildiz2012", "--csv", str(p)])
    assert code == 2 and "no data rows" in err
    code, _, err = run_exit(capsys, ["fk", "yildiz2012", "--csv", str(tmp_path / "none.csv")])
    assert code == 2 and "cannot read" in err


def test_console_script_subprocess():
    exe = Path(sys.executable).with_name("hexadyn")
    script = "import sys; from hexadyn.cli import main; sys.exit(main())"
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-c", script]
    ok = subprocess.run(cmd + ["ik", "yildiz2012", "--pose", "0", "0", "0.4", "0", "0", "0"],
                        capture_output=True, text=True, timeout=60)  # fmt: skip
    assert ok.returncode == 0 and "0.396578920" in ok.stdout
    bad = subprocess.run(cmd + ["info", "nope"], capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "Traceback" not in bad.stderr
    assert bad.stderr.strip().count("\n") == 0 and "unknown preset or file 'nope'" in bad.stderr


def test_readme_worked_example_runs(capsys):
    """The first ```python block of README.md is executed as written."""
    readme = Path(__file__).resolve().parents[2] / "README.md"
    text = readme.read_text(encoding="utf-8")
    start = text.index("```python\n") + len("```python\n")
    code = text[start : text.index("```", start)]
    assert "hd.preset" in code
    exec(compile(code, str(readme), "exec"), {"__name__": "__readme__"})
    assert capsys.readouterr().out.strip()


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
    L = np.loadtxt(legs, delimiter=",", skiprows=1, usecols=range(6, 12))
    plat = hd.preset("yildiz2012")
    exact = plat.inverse_kinematics(hd.Pose.from_angles(a[:, :3], a[:, 3:])).lengths
    assert np.array_equal(L, exact)  # bit-exact: no 12-significant-digit rounding
    b = np.loadtxt(back, delimiter=",", skiprows=1)[:, 6:12]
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


@pytest.mark.parametrize(
    "argv",
    [["simulate", "liu2012", "--scenario", "1"], ["eig", "liu2012"], ["verify", "liu2012"]],
)
def test_pss_platform_points_to_track_and_ik_fk_info(argv, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2 and len(err.strip().splitlines()) == 1
    assert f"hexadyn {argv[0]} needs extensible (UPS) legs" in err
    assert "`hexadyn track liu2012`" in err and "`hexadyn ik/fk/info liu2012`" in err


def test_batch_ik_flags_infeasible_rows_and_exits_1(capsys, tmp_path):
    poses, legs = tmp_path / "poses.csv", tmp_path / "legs.csv"
    # row 2 at home, row 3 (line 3) far above the strokes (L ≈ 0.88 m > 0.45 m)
    poses.write_text("x,y,z,a,b,c\n0,0,0.42,0,0,0\n0,0,0.9,0,0,0\n")
    argv = ["ik", "yildiz2012", "--csv", str(poses), "--out", str(legs)]
    code, out, err = run(capsys, *argv)
    assert code == 1 and "wrote 2 rows" in out
    assert err.count("\n") == 1
    assert "warning: 1 of 2 poses are outside the workspace" in err
    assert "line 3: leg 1 coordinate" in err and "> stroke maximum 0.45 m" in err
    with open(legs, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["feasible"] for r in rows] == ["1", "0"]
    assert rows[0]["violation"] == ""
    assert rows[1]["violation"].count("stroke maximum 0.45 m") == 6
    code, _, err = run(capsys, *argv, "--force", "--allow-infeasible")
    assert code == 0 and "1 of 2 poses" in err and "exit 1" not in err
    # printed to stdout: the same columns, the same exit code
    code, out, _ = run(capsys, "ik", "yildiz2012", "--csv", str(poses))
    assert code == 1 and out.splitlines()[0].endswith(",L6,feasible,violation")
    assert ",0,leg 1 coordinate " in out.splitlines()[2]


@pytest.mark.parametrize("value", ["1e308", "-1e300"])
def test_batch_ik_rejects_absurd_poses_with_the_line(capsys, tmp_path, value):
    poses = tmp_path / "poses.csv"
    poses.write_text(f"x,y,z,a,b,c\n0,0,0.42,0,0,0\n{value},0,0.42,0,0,0\n")
    code, out, err = run(capsys, "ik", "yildiz2012", "--csv", str(poses), "--out",
                         str(tmp_path / "o.csv"))  # fmt: skip
    assert code == 2 and out == "" and err.count("\n") == 1
    assert f"poses.csv, line 3: pose {float(value):g}, 0, 0.42" in err
    assert not (tmp_path / "o.csv").exists()


def test_single_pose_rejects_an_absurd_angle(capsys):
    code, _, err = run(capsys, "ik", "yildiz2012", "--pose", "0", "0", "0.42", "1e300", "0", "0")
    assert code == 2 and "--pose: pose 0, 0, 0.42, 1e+300" in err


def test_fk_csv_errors_name_the_line_comments_counted(capsys, tmp_path):
    legs = tmp_path / "legs.csv"
    ok = ",".join(["0.39658"] * 6)
    legs.write_text(f"# lengths, m\nL1,L2,L3,L4,L5,L6\n{ok}\n# a comment\n\n{ok[:-7]}0.46\n")
    code, _, err = run_exit(capsys, ["fk", "yildiz2012", "--csv", str(legs)])
    assert code == 2 and err.count("\n") == 1
    assert f"{legs}, line 6: leg 6 coordinate 0.46 m is outside its stroke [0.35, 0.45] m" in err


def test_fk_refuses_near_singular_solutions_naming_the_line(capsys, tmp_path):
    plat = hd.preset("yildiz2012")
    L = plat.inverse_kinematics(plat.home).lengths
    legs = tmp_path / "legs.csv"
    legs.write_text("L1,L2,L3,L4,L5,L6\n" + ",".join(repr(float(v)) for v in L) + "\n")
    _, info = plat.forward_kinematics(L, return_info=True)
    argv = ["fk", "yildiz2012", "--csv", str(legs), "--max-condition", f"{info.condition / 2}"]
    code, _, err = run_exit(capsys, argv)
    assert code == 2 and err.count("\n") == 1
    assert f"{legs}, line 2: the forward-kinematics solution is near-singular" in err
    assert f"cond(K^L) = {info.condition:.3e}" in err


def test_negative_numbers_with_exponents_are_values_not_options(capsys):
    plat = hd.preset("yildiz2012")
    code, out, _ = run(capsys, "ik", "yildiz2012", "--pose", "0", "0", "0.4", "-1e-3", "-2E-3", "0")
    ref = plat.inverse_kinematics(hd.Pose.from_angles([0, 0, 0.4], [-1e-3, -2e-3, 0])).lengths
    got = [float(line.split()[1]) for line in out.splitlines()[1:7]]
    np.testing.assert_allclose(got, ref, atol=1e-9)
