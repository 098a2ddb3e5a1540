"""The stop events of a simulation, for every integration path.

Two event functions g_k(y) ≥ 0 inside, both evaluated by one compiled kernel
(:func:`margins`) from the run's data vector (:mod:`hexadyn.simulation.problem_data`):

* k = 0, **stroke**: min over the legs of min(L_i − L_min,i, L_max,i − L_i), m (the
  inclusive stroke ``platform.stroke``; constant 1 when the platform has none);
* k = 1, **singularity**: log10(limit) − log10(cond K^L), with cond K^L = σ_max/σ_min of
  the leg Jacobian ([Y08] eq. (11)). Far from the limit the kernel takes the cheap bound
  cond K^L ≤ ‖K^L‖_F ‖(K^L)⁻¹‖_F (≤ 6 cond K^L) instead of the singular values: the margin
  it gives is positive and smaller than the exact one, so every sign — all that decides a
  crossing — is exact, and near the limit (where a crossing is located) the value is too.

An event fires where g_k falls from ≥ 0 to < 0 inside a step. The compiled integrator takes
:func:`platform_events` (``EVENT_SIG``) and locates the crossing on its collocation
polynomial; the step-by-step paths call the same kernel once per step (:meth:`Events.values`)
and locate the crossing on their interpolant by Brent's method (:meth:`Events.locate`).
:meth:`Events.add` turns a crossing into a :class:`~hexadyn.simulation.result.StopEvent`
(the leg, every leg at the limit, the condition number) and keeps the bookkeeping: a
terminal event ends the run, a non-terminal one is recorded at its first crossing only.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray
from scipy import optimize

from hexadyn._jit import ijit, jit, jit_sig
from hexadyn.kinematics.ik_kernels import UPS, jacobian_kernel, legs_kernel
from hexadyn.kinematics.workspace import STROKE_ROUNDOFF
from hexadyn.linalg_kernels import singular_value_range
from hexadyn.rotations import matrix_from_quat_wxyz_kernel
from hexadyn.simulation.problem_data import BASE, LOG_COND_LIMIT, PLATFORM, STROKE_FIRST, STROKE_ON
from hexadyn.simulation.radau5_tableau import EVENT_SIG, lu_factor, lu_solve
from hexadyn.simulation.result import StopEvent

#: the event functions, in the order of g
NAMES = ("stroke", "singularity")
STROKE, SINGULARITY = 0, 1
N_EVENTS = 2
#: the event kernels' status where a leg has zero length (no K^L)
ZERO_LEG = 6
#: the margin given to a condition number that is not finite (σ_min = 0)
_LOG_COND_SINGULAR = 400.0
#: legs within this distance (m) of the stop's limit are named with it (symmetric runs)
SAME_LIMIT = 1e-9


@ijit
def condition_bound(K):
    """‖K‖_F ‖K⁻¹‖_F (an upper bound of cond₂ K, at most n times it) of a square matrix by
    one LU factorisation; ∞ if a pivot is zero."""
    n = K.shape[0]
    A = K.copy()
    piv = np.empty(n, dtype=np.int64)
    if not lu_factor(A, piv):
        return math.inf
    fro = 0.0
    for i in range(n):
        for j in range(n):
            fro += K[i, j] * K[i, j]
    inv = 0.0
    e = np.empty(n)
    for j in range(n):
        for i in range(n):
            e[i] = 0.0
        e[j] = 1.0
        lu_solve(A, piv, e)
        for i in range(n):
            inv += e[i] * e[i]
    return math.sqrt(fro * inv)


@ijit
def leg_geometry(y, data, L, K):
    """Leg lengths L (6,) (m) and the leg Jacobian K^L (6, 6) at the state y (pose y[0:7]);
    base and platform joints from ``data``. Returns False if a leg has zero length."""
    R = np.empty((3, 3))
    matrix_from_quat_wxyz_kernel(y[3:7], R)
    b = data[BASE].reshape((6, 3))
    p = data[PLATFORM].reshape((6, 3))
    q = np.empty((6, 3))
    P = np.empty((6, 3))
    unit = np.empty((6, 3))
    grad = np.empty((6, 3))
    ok = np.empty(6, dtype=np.bool_)
    axes, rods = np.zeros((6, 3)), np.zeros(6)  # PSS constants: not read for UPS legs
    ok_all = legs_kernel(UPS, b, p, axes, rods, y[0:3], R, q, P, L, unit, grad, ok)
    jacobian_kernel(q, grad, K)
    return ok_all


@ijit
def margins(y, data, g):
    """g (2,) ← [stroke margin (m), singularity margin] at y; returns 0 or :data:`ZERO_LEG`."""
    L = np.empty(6)
    K = np.empty((6, 6))
    if not leg_geometry(y, data, L, K):
        return ZERO_LEG
    if data[STROKE_ON] != 0.0:
        m = math.inf
        for i in range(6):
            lo = data[STROKE_FIRST + 2 * i]
            hi = data[STROKE_FIRST + 2 * i + 1]
            m = min(m, L[i] - lo, hi - L[i])
        g[0] = m + STROKE_ROUNDOFF
    else:
        g[0] = 1.0
    log_limit = data[LOG_COND_LIMIT]
    bound = condition_bound(K)
    if bound < math.inf and math.log10(bound) < log_limit:
        g[1] = log_limit - math.log10(bound)  # > 0, ≤ the exact margin
        return 0
    smax, smin = singular_value_range(K)
    if smin > 0.0 and smax < math.inf:
        g[1] = log_limit - math.log10(smax / smin)
    else:
        g[1] = log_limit - _LOG_COND_SINGULAR
    return 0


@jit_sig(EVENT_SIG)
def platform_events(t, y, data, g):
    """The event function of a run (``EVENT_SIG``): g = :func:`margins` (y)."""
    return margins(y, data, g)


@jit
def lengths_and_condition(y, data, L):
    """Leg lengths L (6,) (m) at y; returns cond K^L (∞ where singular, NaN where a leg has
    zero length)."""
    K = np.empty((6, 6))
    if not leg_geometry(y, data, L, K):
        return math.nan
    smax, smin = singular_value_range(K)
    return smax / smin if smin > 0.0 else math.inf


class Events:
    """The stroke and singularity events of one run (bookkeeping of the found events).

    Parameters
    ----------
    data : the run's data vector (limits and geometry)
    stroke : (6, 2) m or None, the stroke limits (None: no stroke event)
    stop_at_stroke, stop_at_singularity : whether each event ends the run
    cond_limit : the condition-number limit

    Attributes
    ----------
    terminal, direction : (2,) int64 flags for the compiled integrator
    found : list of StopEvent, in time order
    """

    def __init__(self, data, stroke, stop_at_stroke, stop_at_singularity, cond_limit):
        self.data = data
        self.stroke = None if stroke is None else np.asarray(stroke, dtype=float)
        self.cond_limit = float(cond_limit)
        self.terminal = np.array(
            [int(stop_at_stroke and stroke is not None), int(stop_at_singularity)], np.int64
        )
        self.direction = np.array([-1, -1], np.int64)
        self.found: list[StopEvent] = []
        self._recorded = [False, False]

    def values(self, t: float, y: NDArray[np.float64]) -> NDArray[np.float64]:
        """g (2,) at (t, y); a state with a zero-length leg counts as a singular pose."""
        g = np.empty(N_EVENTS)
        if platform_events(t, y, self.data, g) != 0:
            g[:] = -math.inf
        return g

    @staticmethod
    def crossed(g_old: NDArray, g_new: NDArray) -> list[int]:
        """The events whose g falls from ≥ 0 to < 0 between two states."""
        return [k for k in range(N_EVENTS) if g_old[k] >= 0.0 > g_new[k]]

    def locate(self, k: int, interp: Callable, ta: float, tb: float) -> float:
        """The crossing time of event k in (ta, tb] on the step's interpolant ``interp(s)``
        (g_k(ta) ≥ 0 > g_k(tb)), to ~1e-14 s."""

        def g(s: float) -> float:
            return float(self.values(s, interp(s))[k])

        if g(tb) >= 0.0:
            return tb
        return float(optimize.brentq(g, ta, tb, xtol=1e-14, rtol=4 * np.finfo(float).eps))

    def crossings_in_step(self, g_old, g_new, interp, ta, tb) -> list[tuple[float, int]]:
        """Every crossing of the step (ta, tb], located and in time order (ties by index)."""
        return sorted((self.locate(k, interp, ta, tb), k) for k in self.crossed(g_old, g_new))

    def stop_event(self, k: int, te: float, ye: NDArray[np.float64]) -> StopEvent:
        """The :class:`StopEvent` of event k found at (te, ye)."""
        L = np.empty(6)
        cond = lengths_and_condition(ye, self.data, L)
        terminal = bool(self.terminal[k])
        if k == SINGULARITY:
            return StopEvent("singularity", te, None, self.cond_limit, float(cond), terminal)
        lo, hi = L - self.stroke[:, 0], self.stroke[:, 1] - L
        k_lo, k_hi = int(np.argmin(lo)), int(np.argmin(hi))
        if lo[k_lo] <= hi[k_hi]:
            kind, leg, lim, m = "stroke_min", k_lo, self.stroke[:, 0], lo
        else:
            kind, leg, lim, m = "stroke_max", k_hi, self.stroke[:, 1], hi
        legs = tuple(int(j) + 1 for j in np.flatnonzero(m <= m[leg] + SAME_LIMIT))
        return StopEvent(kind, te, leg + 1, float(lim[leg]), float(L[leg]), terminal, legs)

    def add(self, k: int, te: float, ye: NDArray[np.float64]) -> StopEvent | None:
        """Record the crossing of event k at (te, ye); returns its StopEvent if it ends the
        run (a non-terminal event is recorded at its first crossing only)."""
        if self.terminal[k]:
            ev = self.stop_event(k, te, ye)
            self.found.append(ev)
            return ev
        if not self._recorded[k]:
            self.found.append(self.stop_event(k, te, ye))
            self._recorded[k] = True
        return None
