"""Whether a run's voltages were held between samples or vary linearly (docs/identification.md).

The logged samples alone look the same either way; the currents tell. Over one sample
period h the motor equation La di/dt + Ra i = V − Kt L̇ ([Y12] eq. (36)) gives exactly

    i_{k+1} = a i_k + (b₀ V_k + b₁ V_{k+1})/Ra − (back-EMF terms),   a = e^{−h/τ}, τ = La/Ra

with b₀ = 1 − a, b₁ = 0 for a held input (zero-order hold) and, for a linear one,
b₁ = 1 − (τ/h)(1 − a), b₀ = 1 − a − b₁. Each hypothesis is fitted per leg by linear least
squares of i_{k+1} − a i_k on (b₀ V_k + b₁ V_{k+1}, L̇_k, L̇_{k+1}, 1) (L̇ from the zero-phase
filter) over a grid of τ/h, which needs no model parameter; the one with the smaller
residual sum of squares wins where the difference exceeds :data:`EVIDENCE` times the
residual variance (a log-likelihood ratio of EVIDENCE/2). Smooth voltages (V_{k+1} ≈ V_k
against the current noise) leave it undetermined; without currents, or with force inputs,
there is nothing to test: the hold stays "linear" unless the user says otherwise, and the
note says why.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexadyn.identification.filtering import (
    UNIFORM_TOL,
    savgol_half_width,
    smooth,
)

__all__ = ["EVIDENCE", "HoldDetection", "detect_hold"]

#: the residual-sum-of-squares difference, in residual variances, that decides (module doc)
EVIDENCE = 100.0
#: the filter cutoff for L̇ and L̈ as a fraction of the sample rate
CUTOFF_FRACTION = 0.1
#: the grid of τ/h = La/(Ra h) both hypotheses are fitted over
_TAU = np.geomspace(1e-2, 1e2, 41)


@dataclass(frozen=True)
class HoldDetection:
    """The outcome of :func:`detect_hold`.

    Attributes
    ----------
    hold : "zoh", "linear", or None (undetermined)
    evidence : (RSS_linear − RSS_zoh) / σ̂² summed over the legs (> 0 favours zoh; NaN where
        nothing was tested)
    note : one sentence for people
    """

    hold: str | None
    evidence: float
    note: str


def _rss(y, i0, v0, v1, back):
    """The smallest residual sum of squares over the τ grid, per hypothesis (zoh, linear)."""
    out = []
    for linear in (False, True):
        best = np.inf
        for tau in _TAU:
            a = np.exp(-1.0 / tau)
            b1 = 1.0 - tau * (1.0 - a) if linear else 0.0
            b0 = 1.0 - a - b1
            X = np.column_stack([b0 * v0 + b1 * v1, back])
            z = y - a * i0
            coef, *_ = np.linalg.lstsq(X, z, rcond=None)
            r = z - X @ coef
            best = min(best, float(r @ r))
        out.append(best)
    return out


def detect_hold(
    t: NDArray[np.float64],
    leg_lengths: NDArray[np.float64],
    voltages: NDArray[np.float64] | None,
    currents: NDArray[np.float64] | None,
) -> HoldDetection:
    """Tell a held from a linear input from the currents' response (module docstring).

    Parameters
    ----------
    t : (N,) s; leg_lengths : (N, 6) m; voltages : (N, 6) V or None; currents : (N, 6) A or
        None
    """
    if voltages is None or currents is None:
        what = "force inputs" if voltages is None else "voltages without currents"
        return HoldDetection(None, np.nan, f"{what}: the hold cannot be told from the samples")
    dts = np.diff(t)
    h = float(np.median(dts))
    m = savgol_half_width(1.0 / h, CUTOFF_FRACTION / h)
    n = t.size
    if n < 4 * m + 8 or np.abs(dts - h).max() > UNIFORM_TOL * h:
        return HoldDetection(
            None, np.nan, "too few or uneven samples to tell the hold from the currents"
        )
    Ld = smooth(leg_lengths, m, h, 1)
    Ldd = smooth(leg_lengths, m, h, 2)
    k = np.arange(m, n - m - 1)
    evidence = 0.0
    for j in range(leg_lengths.shape[1]):
        back = np.column_stack([Ld[k, j], Ld[k + 1, j], Ldd[k, j], Ldd[k + 1, j], np.ones(k.size)])
        zoh, lin = _rss(
            currents[k + 1, j], currents[k, j], voltages[k, j], voltages[k + 1, j], back
        )
        var = max(min(zoh, lin) / max(k.size - 5, 1), 1e-300)
        evidence += (lin - zoh) / var
    what = f"residual difference {evidence:.3g} residual variances, limit {EVIDENCE:g}"
    if evidence > EVIDENCE:
        return HoldDetection("zoh", evidence, f"inputs held between samples ({what})")
    if evidence < -EVIDENCE:
        return HoldDetection("linear", evidence, f"inputs linear between samples ({what})")
    return HoldDetection(
        None, evidence, f"hold undetermined ({what}): the voltages vary too smoothly"
    )
