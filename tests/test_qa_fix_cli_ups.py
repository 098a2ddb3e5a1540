"""QA fix: simulate / eig / verify on a 3-2-1 platform say which commands serve it."""

from __future__ import annotations

import pytest

from hexadyn.cli import main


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
