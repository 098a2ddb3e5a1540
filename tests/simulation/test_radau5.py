"""The generic compiled RADAU5 (hexadyn.simulation.radau5) against published runs.

Sources of the reference numbers:

* [TS] F. Mazzia, F. Iavernaro, C. Magherini, *Test Set for Initial Value Problem Solvers*,
  University of Bari (releases 2003 and 2.4, 2008). Problem VDPOL §II.8.4.2, the scaled form
  y1' = y2, y2' = ((1 − y1²) y2 − y1)/ε, ε = 1e-6, y(0) = (2, 0), t ∈ [0, 2]: reference
  y(2) of vdpol.f's ``solut`` (y2 = −0.8928097010247975; Table II.8.3 prints it with the
  factor 10⁻³ of the unscaled form y2 = y2_scaled/µ, µ = 1000, of §II.8.4.1). Problem ROBER
  §II.10 (k1 = 0.04, k2 = 3e7, k3 = 1e4, t ∈ [0, 1e11]): reference Table II.10.3. Both with
  the run characteristics of RADAU (Tables II.8.4, II.10.4: rtol, atol = rtol (VDPOL) or
  1e-4 rtol (ROBER), h0 = 1e-2 rtol; scd = −log10 max relative error, mescd =
  −log10 max |err|/(atol/rtol + |ref|)). RADAU (radau.f) runs its order-5 method, RADAU5,
  at rtol 1e-4; at tighter tolerances it switches to orders 9 and 13, so only its
  accuracies (not its counts) are a reference there.
* [R5] radau5.f's own statistics, printed by Hairer's radau5.f and kept in the russell
  project (github.com/cpmech/russell, russell_ode/data/logs/fortran_radau5_van_der_pol.txt:
  the ε = 1e-6 equation above from y(0) = (2, −0.6), rtol = atol = 1e-4, h0 = 1e-6;
  fortran_radau5_robertson.txt: ROBER on [0, 0.3], rtol 1e-2, atol 1e-8, h0 = 1e-6).

With radau5.f's settings (``jac_reuse=0.001, fresh_exit=False``) the integrator reproduces
[R5]'s steps and counts and [TS]'s ROBER row; with the defaults (Jacobian reuse to θ ≤ 0.1)
it takes about the same steps with fewer Jacobians. NSOL is not compared: radau5.f counts
Newton's solves only, this code the error estimate's too.

scipy's Radau is the same method and error estimator but uses rtol as given, while radau5.f
first maps it to 0.1 rtol^(2/3) (so radau5's rtol 1e-10 is a local tolerance of 2.2e-8):
the comparisons with scipy use that map, plus the direct check that both agree to within
radau5's accuracy at rtol 1e-10.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

nb = pytest.importorskip("numba")

from scipy.integrate import solve_ivp  # noqa: E402

from hexadyn.errors import SimulationError, StateError  # noqa: E402
from hexadyn.simulation.radau5 import (  # noqa: E402
    DONE,
    EVENT,
    EVENT_SIG,
    FAILED_RHS,
    FAILED_STEP,
    JAC_SIG,
    MAX_STEPS,
    RHS_SIG,
    radau5,
)
from hexadyn.simulation.radau5_solve import solve_radau5  # noqa: E402

JIT_OFF = os.environ.get("NUMBA_DISABLE_JIT", "0") == "1"
R5F = {"jac_reuse": 0.001, "fresh_exit": False}  # radau5.f's settings
MODES = {"default": {}, "radau5f": R5F}
COUNTS = ("nfev", "njev", "ndec", "naccept", "nreject", "nsteps")


@nb.njit(RHS_SIG, cache=True)
def vdpol(t, y, data, dy):
    dy[0] = y[1]
    dy[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / data[0]
    return 0


@nb.njit(JAC_SIG, cache=True)
def vdpol_jac(t, y, data, J):
    J[0, 1] = 1.0
    J[1, 0] = (-2.0 * y[0] * y[1] - 1.0) / data[0]
    J[1, 1] = (1.0 - y[0] * y[0]) / data[0]
    return 0


@nb.njit(RHS_SIG, cache=True)
def rober(t, y, data, dy):
    dy[0] = -0.04 * y[0] + 1e4 * y[1] * y[2]
    dy[2] = 3e7 * y[1] * y[1]
    dy[1] = -dy[0] - dy[2]
    return 0


@nb.njit(JAC_SIG, cache=True)
def rober_jac(t, y, data, J):
    J[0, 0] = -0.04
    J[0, 1] = 1e4 * y[2]
    J[0, 2] = 1e4 * y[1]
    J[2, 1] = 6e7 * y[1]
    J[1, 0] = 0.04
    J[1, 1] = -1e4 * y[2] - 6e7 * y[1]
    J[1, 2] = -1e4 * y[1]
    return 0


@nb.njit(RHS_SIG, cache=True)
def kaps(t, y, data, dy):
    """Kaps' singularly perturbed problem, exact solution (e^{−2t}, e^{−t}), ε = data[0]."""
    e = data[0]
    dy[0] = -(2.0 + 1.0 / e) * y[0] + y[1] * y[1] / e
    dy[1] = y[0] - y[1] * (1.0 + y[1])
    return 0


@nb.njit(JAC_SIG, cache=True)
def kaps_jac(t, y, data, J):
    e = data[0]
    J[0, 0] = -(2.0 + 1.0 / e)
    J[0, 1] = 2.0 * y[1] / e
    J[1, 0] = 1.0
    J[1, 1] = -1.0 - 2.0 * y[1]
    return 0


@nb.njit(EVENT_SIG, cache=True)
def kaps_half(t, y, data, g):
    g[0] = y[1] - 0.5  # t = ln 2
    g[1] = y[0] - 0.5  # t = ln 2 / 2
    g[2] = y[0] - 2.0  # never
    return 0


@nb.njit(RHS_SIG, cache=True)
def osc(t, y, data, dy):
    dy[0] = y[1]
    dy[1] = -y[0]
    return 0


@nb.njit(JAC_SIG, cache=True)
def osc_jac(t, y, data, J):
    J[0, 1] = 1.0
    J[1, 0] = -1.0
    return 0


@nb.njit(EVENT_SIG, cache=True)
def osc_zero(t, y, data, g):
    g[0] = y[0]  # cos t = 0
    return 0


@nb.njit(RHS_SIG, cache=True)
def fails_late(t, y, data, dy):
    if t > data[0]:
        return 7
    dy[0] = -y[0]
    return 0


def kaps_exact(t):
    t = np.asarray(t, dtype=float)
    return np.stack([np.exp(-2.0 * t), np.exp(-t)], axis=-1)


def mixed(y, ref, ratio=1.0):
    """max |y − ref| / (ratio + |ref|): [TS]'s mescd measure (ratio = atol/rtol)."""
    return float(np.max(np.abs(y - ref) / (ratio + np.abs(ref))))


VDPOL_REF = np.array([0.1706167732170483e01, -0.8928097010247975e00])
ROBER_REF = np.array([0.2083340149701255e-07, 0.8333360770334713e-13, 0.9999999791665050e00])
EPS = np.array([1e-6])


def run_vdpol(tol, mode, **kw):
    kw = {"rtol": tol, "atol": tol, "first_step": 1e-2 * tol} | MODES[mode] | kw
    return solve_radau5(vdpol, vdpol_jac, (0.0, 2.0), [2.0, 0.0], EPS, **kw)


def run_rober(tol, mode, **kw):
    kw = {"rtol": tol, "atol": 1e-4 * tol, "first_step": 1e-2 * tol} | MODES[mode] | kw
    return solve_radau5(rober, rober_jac, (0.0, 1e11), [1.0, 0.0, 0.0], None, **kw)


# ---- radau5.f's own runs [R5] and the test set's RADAU rows [TS]


def test_reproduces_radau5f_on_van_der_pol():
    r = solve_radau5(
        vdpol, vdpol_jac, (0.0, 2.0), [2.0, -0.6], EPS, rtol=1e-4, atol=1e-4, first_step=1e-6,
        **R5F,
    )  # fmt: skip
    assert r.status == DONE
    assert r.y[-1] == pytest.approx([1.706163410178079, -0.8927971289301175], rel=1e-9)
    fortran = {"nfev": 2248, "njev": 162, "ndec": 252, "naccept": 242, "nreject": 8, "nsteps": 280}
    for k, v in fortran.items():
        assert abs(r.stats[k] - v) <= 2, (k, r.stats[k], v)


def test_reproduces_radau5f_on_robertson():
    r = solve_radau5(
        rober, rober_jac, (0.0, 0.3), [1.0, 0.0, 0.0], None, rtol=1e-2, atol=1e-8,
        first_step=1e-6, **R5F,
    )  # fmt: skip
    assert r.status == DONE
    ref = [9.886740138499884e-01, 3.447720471782070e-05, 1.129150894529390e-02]
    assert r.y[-1] == pytest.approx(ref, rel=1e-9)
    fortran = {"nfev": 88, "njev": 8, "ndec": 15, "naccept": 15, "nreject": 1, "nsteps": 17}
    for k, v in fortran.items():
        assert abs(r.stats[k] - v) <= 1, (k, r.stats[k], v)


def test_rober_row_of_the_test_set():
    """[TS] Table II.10.4, RADAU at rtol 1e-4 (its order-5 method: RADAU5): steps 114,
    accept 112, #f 811, #Jac 108, #LU 113, mescd 6.74, scd 3.06."""
    r = run_rober(1e-4, "radau5f")
    assert r.status == DONE
    row = {"nsteps": 114, "naccept": 112, "nfev": 811, "njev": 108, "ndec": 113}
    for k, v in row.items():
        assert abs(r.stats[k] - v) <= 2, (k, r.stats[k], v)
    assert -math.log10(mixed(r.y[-1], ROBER_REF, 1e-4)) == pytest.approx(6.74, abs=0.05)
    assert -math.log10(np.max(np.abs(r.y[-1] / ROBER_REF - 1))) == pytest.approx(3.06, abs=0.05)


@pytest.mark.parametrize("mode", MODES)
def test_vdpol_work_against_the_test_set_row(mode):
    """[TS] Table II.8.4, RADAU at rtol 1e-4: steps 242, accept 207, #f 2214, #Jac 165,
    #LU 231: within 0.5–2× (the default reuses the Jacobian: fewer)."""
    r = run_vdpol(1e-4, mode)
    row = {"nsteps": 242, "naccept": 207, "nfev": 2214, "njev": 165, "ndec": 231}
    for k, v in row.items():
        lo = 0.0 if (mode == "default" and k == "njev") else 0.5
        assert lo * v <= r.stats[k] <= 2.0 * v, (k, r.stats[k], v)


# ---- accuracy at rtol 1e-6, 1e-8, 1e-10 and work against radau5.f's settings


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("tol", [1e-6, 1e-8, 1e-10])
def test_vdpol_accuracy(tol, mode):
    r = run_vdpol(tol, mode)
    assert r.status == DONE and r.t[-1] == 2.0
    assert np.max(np.abs(r.y[-1] / VDPOL_REF - 1.0)) <= 10 * tol


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("tol", [1e-6, 1e-8, 1e-10])
def test_rober_accuracy(tol, mode):
    """Mixed error (mescd) ≤ rtol at t = 1e11; y2 ≈ 8e-14 lies below atol there."""
    r = run_rober(tol, mode)
    assert r.status == DONE and r.t[-1] == 1e11
    assert mixed(r.y[-1], ROBER_REF, 1e-4) <= tol
    assert np.all(r.y[:, 1] >= 0.0)


@pytest.mark.parametrize(
    ("problem", "published"),
    [
        ("vdpol", {1e-4: 4.44, 1e-7: 7.95, 1e-10: 11.14}),
        ("rober", {1e-4: 6.74, 1e-7: 9.35, 1e-10: 11.21}),
    ],
)
def test_accuracy_against_radau_in_the_test_set(problem, published):
    """scd (VDPOL) and mescd (ROBER) of [TS]'s RADAU runs, within 1.5 digits (RADAU uses
    orders 9 and 13 at the tighter tolerances)."""
    for tol, digits in published.items():
        for mode in MODES:
            if problem == "vdpol":
                r = run_vdpol(tol, mode)
                got = -math.log10(np.max(np.abs(r.y[-1] / VDPOL_REF - 1.0)))
            else:
                got = -math.log10(mixed(run_rober(tol, mode).y[-1], ROBER_REF, 1e-4))
            assert got >= digits - 1.5, (tol, mode, got, digits)


@pytest.mark.parametrize("tol", [1e-6, 1e-8, 1e-10])
@pytest.mark.parametrize("run", [run_vdpol, run_rober])
def test_work_against_radau5f_settings(run, tol):
    """The defaults take 0.5–2× the steps and rhs calls of radau5.f's settings (verified
    against radau5.f above) and no more Jacobians or LU decompositions."""
    d, f = run(tol, "default").stats, run(tol, "radau5f").stats
    for k in ("nsteps", "naccept", "nfev"):
        assert 0.5 * f[k] <= d[k] <= 2.0 * f[k], (k, d[k], f[k])
    assert d["njev"] <= f["njev"] and d["ndec"] <= f["ndec"]


def test_forward_difference_jacobian():
    """jac=None: radau5.f's difference quotients; the same accuracy as the exact one."""
    r = solve_radau5(vdpol, None, (0.0, 2.0), [2.0, 0.0], EPS, rtol=1e-6, atol=1e-6)
    assert r.status == DONE
    assert np.max(np.abs(r.y[-1] / VDPOL_REF - 1.0)) <= 1e-5
    assert r.stats["nfev"] >= 2 * r.stats["njev"]


# ---- scipy's Radau, events, dense output


@pytest.mark.parametrize("tol", [1e-8, 1e-10])
def test_agrees_with_scipy_radau(tol):
    d = np.array([1e-3])

    def f(t, y):
        out = np.empty(2)
        kaps(t, y, d, out)
        return out

    def jac(t, y):
        J = np.zeros((2, 2))
        kaps_jac(t, np.ascontiguousarray(y), d, J)
        return J

    ours = solve_radau5(kaps, kaps_jac, (0.0, 3.0), [1.0, 1.0], d, rtol=tol, atol=tol)
    assert ours.status == DONE
    err = mixed(ours.y, kaps_exact(ours.t))
    tt = 0.1 * tol ** (2.0 / 3.0)  # radau5.f's map of the tolerance
    same = solve_ivp(f, (0, 3), [1.0, 1.0], method="Radau", jac=jac, rtol=tt, atol=tt)
    err_s = mixed(same.y.T, kaps_exact(same.t))
    assert 0.5 <= err / err_s <= 2.0
    assert 0.5 <= len(ours.t) / len(same.t) <= 2.0
    direct = solve_ivp(f, (0, 3), [1.0, 1.0], method="Radau", jac=jac, rtol=tol, atol=tol)
    assert mixed(ours.y[-1], direct.y[:, -1]) <= 100 * tol
    assert err <= 100 * tol


def test_dense_output():
    d = np.array([1e-3])
    tol = 1e-8
    r = solve_radau5(kaps, kaps_jac, (0.0, 3.0), [1.0, 1.0], d, rtol=tol, atol=tol)
    assert np.array_equal(r.sol(r.t), r.y)  # each polynomial ends on its step's state
    mid = 0.5 * (r.t[1:] + r.t[:-1])
    ends = mixed(r.y, kaps_exact(r.t))
    inner = mixed(r.sol(mid), kaps_exact(mid))
    assert inner <= 10 * ends  # order 3 inside the step, 5 at its end
    tt = 0.1 * tol ** (2.0 / 3.0)
    s = solve_ivp(
        lambda t, y: np.array([-(2 + 1e3) * y[0] + 1e3 * y[1] ** 2, y[0] - y[1] * (1 + y[1])]),
        (0.0, 3.0), [1.0, 1.0], method="Radau", rtol=tt, atol=tt, dense_output=True,
    )  # fmt: skip
    ts = np.linspace(0.0, 3.0, 901)
    ours, theirs = mixed(r.sol(ts), kaps_exact(ts)), mixed(s.sol(ts).T, kaps_exact(ts))
    assert 0.5 <= ours / theirs <= 2.0
    assert r.sol(1.5).shape == (2,) and np.all(np.isnan(r.sol([-1.0, 4.0])))


def test_terminal_and_recorded_events():
    """y2 = 1/2 (terminal) at ln 2 after y1 = 1/2 (recorded) at ln 2 / 2; located to
    1e-10 s of the exact times and of scipy's event."""
    d = np.array([1e-3])
    r = solve_radau5(
        kaps, kaps_jac, (0.0, 3.0), [1.0, 1.0], d, rtol=1e-13, atol=1e-13, events=kaps_half,
        n_events=3, direction=-1, terminal=[True, False, True],
    )  # fmt: skip
    assert r.status == EVENT
    assert list(r.i_events) == [1, 0]
    assert np.abs(r.t_events - [math.log(2) / 2, math.log(2)]).max() <= 1e-10
    assert r.t[-1] == r.t_events[-1] and np.array_equal(r.y[-1], r.y_events[-1])
    assert np.diagonal(r.y_events) == pytest.approx([0.5, 0.5], abs=1e-12)

    def g(t, y):
        return y[1] - 0.5

    g.terminal, g.direction = True, -1
    s = solve_ivp(
        lambda t, y: np.array([-(2 + 1e3) * y[0] + 1e3 * y[1] ** 2, y[0] - y[1] * (1 + y[1])]),
        (0.0, 3.0), [1.0, 1.0], method="Radau", rtol=1e-10, atol=1e-10, events=g,
    )  # fmt: skip
    assert abs(r.t_events[-1] - s.t_events[0][0]) <= 1e-10


@pytest.mark.parametrize(
    ("direction", "times"), [(0, [0.5, 1.5, 2.5]), (1, [1.5]), (-1, [0.5, 2.5])]
)
def test_event_directions(direction, times):
    r = solve_radau5(
        osc, osc_jac, (0.0, 10.0), [1.0, 0.0], None, rtol=1e-10, atol=1e-10, events=osc_zero,
        n_events=1, direction=direction, terminal=False,
    )  # fmt: skip
    assert r.status == DONE and r.t[-1] == 10.0
    assert r.t_events == pytest.approx(np.pi * np.array(times), abs=1e-9)


# ---- fixed step, continuation, failures


def test_fixed_step_order_five():
    errs = []
    for h in (0.2, 0.1):
        r = solve_radau5(osc, osc_jac, (0.0, 10.0), [1.0, 0.0], None, rtol=1e-12, atol=1e-12,
                         fixed_step=h)  # fmt: skip
        assert r.status == DONE and r.t[-1] == 10.0
        assert np.allclose(np.diff(r.t), h, rtol=1e-9, atol=0)
        assert r.stats["nreject"] == 0 and r.stats["ndec"] <= 3
        errs.append(np.max(np.abs(r.y[:, 0] - np.cos(r.t))))
    assert 25 <= errs[0] / errs[1] <= 40  # 2⁵ = 32


def test_fixed_step_stiff():
    r = solve_radau5(kaps, kaps_jac, (0.0, 3.0), [1.0, 1.0], np.array([1e-3]), rtol=1e-12,
                     atol=1e-12, fixed_step=0.1)  # fmt: skip
    assert r.status == DONE and len(r.t) == 31
    assert mixed(r.y, kaps_exact(r.t)) <= 1e-6  # stiff order reduction: ~h³


def test_continuation_with_the_last_jacobian():
    d = np.array([1e-3])
    whole = solve_radau5(kaps, kaps_jac, (0.0, 2.0), [1.0, 1.0], d, rtol=1e-8, atol=1e-8)
    a = solve_radau5(kaps, kaps_jac, (0.0, 1.0), [1.0, 1.0], d, rtol=1e-8, atol=1e-8)
    b = solve_radau5(kaps, kaps_jac, (1.0, 2.0), a.y[-1], d, rtol=1e-8, atol=1e-8,
                     first_step=a.h_next, jac0=a.jac)  # fmt: skip
    assert b.stats["njev"] <= 1
    assert mixed(b.y[-1], whole.y[-1]) <= 1e-7


def test_failure_statuses():
    d = np.array([0.5])
    r = solve_radau5(fails_late, None, (0.0, 1.0), [1.0], d)
    assert r.status == FAILED_STEP and r.rhs_status == 7 and r.t[-1] <= 0.5
    r = solve_radau5(fails_late, None, (0.0, 1.0), [1.0], np.array([-1.0]))
    assert r.status == FAILED_RHS and r.rhs_status == 7 and len(r.t) == 1
    r = run_vdpol(1e-6, "default", max_steps=5)
    assert r.status == MAX_STEPS and r.stats["nsteps"] == 6 and not r.success


@pytest.mark.skipif(JIT_OFF, reason="numba dispatchers only")
def test_lazy_dispatchers_and_wrong_signatures():
    """A dispatcher without a signature is compiled for RHS_SIG on first use (not cached
    on disk then); one compiled to return a float is refused."""

    @nb.njit
    def decay(t, y, data, dy):
        dy[0] = -y[0]
        return 0

    @nb.njit(nb.float64(*RHS_SIG.args))
    def bad(t, y, data, dy):
        dy[0] = -y[0]
        return 0.0

    r = solve_radau5(decay, None, (0.0, 1.0), [1.0], rtol=1e-8, atol=1e-8)
    assert r.status == DONE and r.y[-1, 0] == pytest.approx(math.exp(-1.0), rel=1e-7)
    with pytest.raises(TypeError, match="signature"):
        solve_radau5(bad, None, (0.0, 1.0), [1.0])


def test_bad_arguments():
    with pytest.raises(StateError):
        solve_radau5(osc, osc_jac, (0.0, 1.0), [np.nan, 0.0])
    with pytest.raises(SimulationError):
        solve_radau5(osc, osc_jac, (1.0, 0.0), [1.0, 0.0])
    with pytest.raises(SimulationError):
        solve_radau5(osc, osc_jac, (0.0, 1.0), [1.0, 0.0], rtol=0.0)
    with pytest.raises(SimulationError):
        solve_radau5(osc, osc_jac, (0.0, 1.0), [1.0, 0.0], n_events=1)
    with pytest.raises(SimulationError):
        solve_radau5(osc, osc_jac, (0.0, 1.0), [1.0, 0.0], events=osc_zero, n_events=1,
                     direction=2)  # fmt: skip
    with pytest.raises(SimulationError):
        solve_radau5(osc, osc_jac, (0.0, 1.0), [1.0, 0.0], fixed_step=-0.1)


# ---- the compiled code: the numba cache, plain Python


@pytest.mark.skipif(JIT_OFF, reason="no compiled code under NUMBA_DISABLE_JIT")
def test_second_process_loads_the_cache():
    assert len(radau5.overloads) == 1  # compiled (or loaded) once, explicit signature
    code = textwrap.dedent(
        """
        import numba as nb, numpy as np
        from hexadyn.simulation import radau5 as R
        from hexadyn.simulation.radau5_solve import solve_radau5
        @nb.njit(R.RHS_SIG)
        def decay(t, y, data, dy):
            dy[0] = -y[0]
            return 0
        r = solve_radau5(decay, None, (0.0, 1.0), [1.0], rtol=1e-8, atol=1e-8)
        print(len(R.radau5.stats.cache_hits), len(R.radau5.stats.cache_misses),
              len(R.dense_eval.stats.cache_hits), r.status, abs(r.y[-1, 0] - np.exp(-1.0)))
        """
    )
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_DISABLE_JIT"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, timeout=300, check=True)  # fmt: skip
    hits, misses, dense_hits, status, err = out.stdout.split()
    assert int(hits) >= 1 and int(misses) == 0 and int(dense_hits) >= 1
    assert int(status) == DONE and float(err) <= 1e-7


def test_runs_as_plain_python():
    """NUMBA_DISABLE_JIT=1: the same code with plain Python functions, same result."""
    code = textwrap.dedent(
        """
        import numpy as np
        from hexadyn.simulation.radau5_solve import solve_radau5
        def kaps(t, y, data, dy):
            e = data[0]
            dy[0] = -(2.0 + 1.0 / e) * y[0] + y[1] * y[1] / e
            dy[1] = y[0] - y[1] * (1.0 + y[1])
            return 0
        def half(t, y, data, g):
            g[0] = y[1] - 0.5
            return 0
        r = solve_radau5(kaps, None, (0.0, 1.0), [1.0, 1.0], [1e-3], rtol=1e-8, atol=1e-8,
                         events=half, n_events=1, direction=-1)
        print(r.status, len(r.t), repr(float(r.t[-1])), repr(float(r.y[-1, 1])))
        """
    )
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, timeout=300, check=True)  # fmt: skip
    status, m, te, y1 = out.stdout.split()
    r = solve_radau5(
        kaps, None, (0.0, 1.0), [1.0, 1.0], np.array([1e-3]), rtol=1e-8, atol=1e-8,
        events=kaps_half, n_events=3, direction=-1, terminal=[True, False, True],
    )  # fmt: skip
    assert int(status) == EVENT and int(m) == len(r.t)
    assert float(te) == pytest.approx(r.t[-1], abs=1e-12)
    assert float(y1) == pytest.approx(0.5, abs=1e-12)
