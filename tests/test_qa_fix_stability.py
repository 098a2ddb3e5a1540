"""QA-audit fixes in hexadyn.analysis.stability and ``hexadyn eig`` (one test per finding)."""

from __future__ import annotations

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.errors import KinematicsError, ParameterError


def test_specific_error_classes_same_messages(model):
    with pytest.raises(ParameterError, match="expected a dynamic model such as hd.BondGraphModel"):
        hd.eigen_analysis(object(), [0, 0, 0.4])
    with pytest.raises(ParameterError, match="chunk must be >= 1, got 0"):
        hd.stability_scan(model, model.platform.home, chunk=0)
    with pytest.raises(ParameterError, match="grid axis z must be a non-empty 1-D array"):
        hd.stability_grid(model, z=[np.nan])
    scan = hd.stability_scan(model, model.platform.home)
    with pytest.raises(ParameterError, match="full=True"):
        _ = scan.open_loop_stable
    with pytest.raises(ParameterError, match="unknown scan quantity 'nope'"):
        scan.quantity("nope")
    with pytest.raises(ParameterError, match="grid_values needs a grid scan"):
        scan.grid_values("max_real_part")
    assert issubclass(KinematicsError, hd.HexadynError)


def test_eig_pose_echo_in_degrees_without_negative_zero(capsys):
    from hexadyn.cli import main

    assert main(["eig", "yildiz2012", "--pose", "0.01,0,0.42,0,0,0"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert (
        first == "pose t = (0.0100, 0.0000, 0.4200) m, angles (xyz) = (0.0000, 0.0000, 0.0000) deg"
    )
    assert main(["eig", "yildiz2012", "--pose", "0,0,0.42,5,-3,10", "--convention", "paper"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first.endswith("angles (paper) = (5.0000, -3.0000, 10.0000) deg")
    assert "-0.0000" not in first


def test_eig_pose_outside_the_workspace_warns_per_violation(capsys):
    from hexadyn.cli import main

    assert main(["eig", "yildiz2012", "--pose", "0,0,5"]) == 0
    cap = capsys.readouterr()
    warn = [ln for ln in cap.err.splitlines() if ln.startswith("warning: --pose")]
    assert len(warn) == 6, cap.err
    assert "leg 1 coordinate 4.9702 m > stroke maximum 0.45 m" in warn[0]
    assert "pose t = (0.0000, 0.0000, 5.0000) m" in cap.out  # still analysed
    assert main(["eig", "yildiz2012", "--pose", "0,0,0.42"]) == 0
    assert "warning" not in capsys.readouterr().err


def test_huge_grid_is_refused_before_allocating(model, capsys):
    from hexadyn.cli import main

    big = np.linspace(-0.1, 0.1, 100_000)
    with pytest.raises(ParameterError, match=r"100000×100000×1×1×1×1 grid has 1e\+10 poses"):
        hd.stability_grid(model, x=big, y=big)
    assert main(["eig", "yildiz2012", "--grid", "x=-0.1:0.1:100000,y=-0.1:0.1:100000"]) == 2
    assert "more than the limit of 1e+07" in capsys.readouterr().err


def test_stability_plots_raise_specific_error_classes(model):
    from hexadyn.errors import StateError
    from hexadyn.plotting.stability import plot_roots, plot_stability_map

    with pytest.raises(StateError, match=r"plot_roots takes .* got \(1, 5\)"):
        plot_roots(np.zeros(5, dtype=complex))
    scan = hd.stability_scan(model, model.platform.home)
    with pytest.raises(ParameterError, match="plot_stability_map needs a grid scan"):
        plot_stability_map(scan, "slowest_mechanical")
