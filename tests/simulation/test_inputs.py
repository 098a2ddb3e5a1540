"""Input schedules (hexadyn.simulation.inputs): values, breakpoints, the piece of each
segment that the compiled path evaluates, batched values at output samples, CSV files and
the errors of bad schedules."""

from __future__ import annotations

import numpy as np
import pytest

from hexadyn.errors import StateError
from hexadyn.simulation.inputs import (
    Constant,
    InputSchedule,
    Piecewise,
    Ramp,
    Step,
    TimeSeries,
    as_input,
    linear_piece,
    six_values,
    values_at,
)


def test_schedule_values_and_breakpoints():
    r = Ramp(1.0, 2.0, np.zeros(6), np.full(6, 4.0))
    np.testing.assert_allclose(r(0.0, None), 0.0)
    np.testing.assert_allclose(r(1.5, None), 2.0)
    np.testing.assert_allclose(r(3.0, None), 4.0)
    assert r.breakpoints == (1.0, 2.0)
    p = Piecewise([0.0, 1.0, 2.0], [np.zeros(6), np.ones(6), 2 * np.ones(6)])
    assert p.breakpoints == (1.0, 2.0)
    np.testing.assert_allclose(p(1.5, None), 1.0)
    np.testing.assert_allclose(p(-1.0, None), 0.0)  # before the first time: the first row
    ts = TimeSeries([0.0, 1.0, 3.0], [np.zeros(6), np.full(6, 2.0), np.full(6, 4.0)])
    np.testing.assert_allclose(ts(0.25, None), 0.5)
    np.testing.assert_allclose(ts(2.0, None), 3.0)
    assert ts.breakpoints == (1.0,)
    held = TimeSeries([0.5, 1.0], [np.zeros(6), np.ones(6)], hold=True)
    assert held.breakpoints == (0.5, 1.0)  # the kinks to the held values too
    step = Step(0.1, np.full(6, 3.0), np.full(6, 3.5))
    assert step.breakpoints == (0.1,)
    np.testing.assert_array_equal(step(0.05, None), 3.0)
    np.testing.assert_array_equal(step(0.1, None), 3.5)
    assert "constant 3.662" in Constant([3.662] * 6).describe()


def test_as_input_normalises():
    assert isinstance(as_input([1.0] * 6), Constant)
    cb = as_input(lambda t, x: np.zeros(6), kind="force")
    assert isinstance(cb, InputSchedule) and cb.kind == "force"
    assert cb(0.0, None).shape == (6,)
    s = Step(0.2, np.zeros(6), np.ones(6))
    assert as_input(s) is s


@pytest.mark.parametrize(
    "schedule",
    [
        Constant(np.arange(6.0)),
        Step(0.3, np.arange(6.0), np.arange(6.0) + 1.0),
        Piecewise([0.0, 0.2, 0.5], [np.zeros(6), np.ones(6), np.full(6, 2.0)]),
        Ramp(0.1, 0.4, np.zeros(6), np.arange(6.0)),
        TimeSeries([0.0, 0.25, 0.6, 1.0], np.random.default_rng(1).normal(size=(4, 6))),
    ],
)
def test_linear_piece_equals_the_schedule_on_each_segment(schedule):
    """The piece of every segment between breakpoints gives the schedule's values there
    (what the compiled rhs evaluates), to rounding."""
    t0, t1 = 0.0, 1.0
    bps = sorted(b for b in schedule.breakpoints if t0 < b < t1)
    for a, b in zip([t0, *bps], [*bps, t1], strict=True):
        piece = linear_piece(schedule, a, b)
        assert piece is not None
        for t in np.linspace(a, b, 7)[1:-1]:
            w = (t - piece.ta) / (piece.tb - piece.ta) if piece.linear else 0.0
            u = (1.0 - w) * piece.va + w * piece.vb if piece.linear else piece.va
            np.testing.assert_allclose(u, schedule(t, None), rtol=0, atol=1e-14)


def test_linear_piece_refuses_callables_and_overridden_calls():
    assert linear_piece(as_input(lambda t, x: np.zeros(6)), 0.0, 1.0) is None

    class Noisy(Constant):
        def __call__(self, t, x=None):
            return self.values + np.sin(t)

    assert linear_piece(Noisy(np.zeros(6)), 0.0, 1.0) is None
    ts = TimeSeries([0.0, 1.0, 2.0], np.zeros((3, 6)))
    assert linear_piece(ts, 0.5, 1.5) is None  # spans a sample time


def test_values_at_equals_the_schedule_sample_by_sample():
    T = np.linspace(0.0, 1.0, 23)
    X = np.zeros((23, 19))
    for sched in (
        Constant(np.arange(6.0)),
        Piecewise([0.0, 0.5], [np.zeros(6), np.ones(6)]),
        Ramp(0.2, 0.8, np.zeros(6), np.ones(6)),
    ):
        ref = np.array([sched(t, x) for t, x in zip(T, X, strict=True)])
        np.testing.assert_array_equal(values_at(sched, T, X), ref)


def test_bad_schedules_raise_clear_errors(tmp_path):
    with pytest.raises(StateError, match="entry 2 is inf"):
        Constant([3.0, np.inf, 3, 3, 3, 3])
    with pytest.raises(StateError, match="six entries.*shape \\(5,\\)"):
        six_values("u", [1.0] * 5)
    with pytest.raises(StateError, match="not strictly increasing"):
        Piecewise([0.0, 0.0], np.zeros((2, 6)))
    with pytest.raises(StateError, match="at least two samples"):
        TimeSeries([0.0], np.zeros((1, 6)))
    with pytest.raises(StateError, match="row 2, column 3 is not finite"):
        v = np.zeros((2, 6))
        v[1, 2] = np.nan
        TimeSeries([0.0, 1.0], v)
    with pytest.raises(StateError, match="ramp needs finite t0 < t1"):
        Ramp(1.0, 1.0, np.zeros(6), np.ones(6))
    with pytest.raises(StateError, match="input kind must be 'voltage' or 'force'"):
        Constant(np.zeros(6), kind="current")
    miss = tmp_path / "miss.csv"
    miss.write_text("t,V1,V2,V3,V4,V5\n0,1,1,1,1,1\n1,1,1,1,1,1\n")
    with pytest.raises(StateError, match="missing column\\(s\\) V6"):
        TimeSeries.from_csv(miss)
    nonmono = tmp_path / "nonmono.csv"
    nonmono.write_text("t,V1,V2,V3,V4,V5,V6\n0,1,1,1,1,1,1\n0.5,1,1,1,1,1,1\n0.2,1,1,1,1,1,1\n")
    with pytest.raises(
        StateError,
        match=r"line 4: time is not strictly increasing \(t = 0.2 s after 0.5 s on line 3\)",
    ):
        TimeSeries.from_csv(nonmono)
    with pytest.raises(StateError, match="cannot read input file"):
        TimeSeries.from_csv(tmp_path / "nope.csv")
    empty = tmp_path / "empty.csv"
    empty.write_text("")
    with pytest.raises(StateError, match="empty input file"):
        TimeSeries.from_csv(empty)


def test_csv_picks_voltages_or_forces(tmp_path):
    both = tmp_path / "both.csv"
    both.write_text(
        "# a comment line\nt,V1,V2,V3,V4,V5,V6,F1,F2,F3,F4,F5,F6\n"
        "0,1,1,1,1,1,1,5,5,5,5,5,5\n1,2,2,2,2,2,2,6,6,6,6,6,6\n"
    )
    v = TimeSeries.from_csv(both)
    f = TimeSeries.from_csv(both, kind="force")
    assert v.kind == "voltage" and f.kind == "force"
    np.testing.assert_array_equal(v(0.5, None), 1.5)
    np.testing.assert_array_equal(f(0.5, None), 5.5)
    assert as_input(str(both)).kind == "voltage"
