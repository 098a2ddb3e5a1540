"""Step 1: weighted least squares on the inverse dynamics (docs/identification.md).

With the filtered motion (:mod:`hexadyn.identification.filtering`) every sample k and leg j
gives the mechanical equation (leg-force space, [Y12] eq. (35) in the regressor form of
:mod:`hexadyn.dynamics.regressor`) and, in voltage mode, the motor equation
([Y12] eq. (36), docs/model.md §7)::

    mechanical:   (Y_k θ(φ))_j − F_kj = 0,    F = Kt i (measured currents) or the measured F
    electrical:   Ra i_kj + La i̇_kj + Kt L̇_kj − V_kj = 0

and, in voltage mode without currents, the motor equation with i = Y θ / Kt. The unknowns φ
are the chosen parameters (θ(φ) and the motor constants through
:class:`~hexadyn.identification.parameters.ParameterSpace`); the others keep the model's
values. The problem is linear in θ, Ra, La, Kt (products only where a parameter multiplies
another, Kt·i, m_g·c_g), solved by :func:`scipy.optimize.least_squares` with the exact
Jacobian, each equation group and leg weighted by 1/σ, σ its residual RMS (two passes).
Identifiability comes from the singular values of the column-normalised weighted Jacobian:
a direction with σ_i/σ_max below :data:`RANK_TOL` is not determined by the data, one below
:data:`WEAK_TOL` only through effects smaller than the filter's own errors (relative 1e-4 to
1e-3 on the derivatives): both are reported as unidentifiable, never as a number with an
interval. The case that needs the second tier: voltages without currents, where the motor
equation with i = F/Kt fixes Ra/Kt·θ and Kt + (Ra/Kt)·R_L, and only the term (La/Kt)·R_L·L̈
(La/Ra = 0.15 ms) separates Kt, Ra, La and R_L (relative singular value 5e-6 on a 1 s run).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import qr
from scipy.optimize import least_squares

from hexadyn.errors import ParameterError, StateError

__all__ = [
    "RANK_TOL",
    "WEAK_TOL",
    "LinearEstimate",
    "inverse_dynamics_ls",
    "null_directions",
    "weak_directions",
]

#: relative singular value below which a parameter direction is not determined (round-off)
RANK_TOL = 1e-7
#: relative singular value below which a direction is determined only through effects below
#: the filter's errors: reported as unidentifiable too (module docstring)
WEAK_TOL = 1e-4
#: the sandwich covariance's lag window in filter half-widths M (:func:`hac_covariance`)
HAC_LAG_FACTOR = 2
#: the weight (relative units, of the direction's largest) that makes a parameter a member of
#: an open direction
MEMBER_WEIGHT = 1e-3


@dataclass(frozen=True, eq=False)
class LinearEstimate:
    """Step 1's estimate (φ in the order of the parameter space's names; the open directions
    ``null`` in relative units δφ_k / s_k, s the space's scales, so that a weight compares
    across units; ``null_strength`` their relative singular values)."""

    values: NDArray[np.float64]
    covariance: NDArray[np.float64]
    covariance_white: NDArray[np.float64]
    identifiable: NDArray[np.bool_]
    estimable: NDArray[np.bool_]
    null: list[NDArray[np.float64]]
    null_strength: list[float]
    residual_rms: dict[str, NDArray[np.float64]]
    n_samples: int


def _equations(model, run, filt, mask):
    """(Y (n, 6, n_θ), arrays of the equations) of one filtered run on its masked samples."""
    Y = model.regressor(filt.pose[mask], filt.twist[mask], filt.accel[mask])
    eq = {"Y": Y, "Ld": filt.Ld[mask], "u": filt.inputs[mask], "mode": run.mode}
    if filt.currents is not None:
        eq["i"] = filt.currents[mask]
        eq["di"] = filt.current_rates[mask]
    elif run.mode == "voltage":
        dt = run.sample_period
        Yfull = model.regressor(filt.pose, filt.twist, filt.accel)
        eq["dY"] = np.gradient(Yfull, dt, axis=0)[mask]
    return eq


def null_directions(J: NDArray, tol: float = WEAK_TOL) -> tuple[list[NDArray], list[float]]:
    """(unit null directions in φ of the weighted Jacobian J (rows, p) after column
    normalisation, the relative singular value σ_i/σ_max of each; 0 for a parameter that does
    not enter at all)."""
    norms = np.linalg.norm(J, axis=0)
    norms = np.where(norms > 0, norms, 1.0)
    _, s, Vt = np.linalg.svd(J / norms, full_matrices=False)
    top = s[0] if s.size and s[0] > 0 else 1.0
    null, strength = [], []
    for k in range(s.size):
        if s[k] < tol * top:
            null.append(Vt[k] / norms / np.linalg.norm(Vt[k] / norms))
            strength.append(float(s[k] / top))
    absent = np.flatnonzero(np.linalg.norm(J, axis=0) == 0.0)
    for k in absent:  # a parameter that does not enter at all
        e = np.zeros(J.shape[1])
        e[k] = 1.0
        if not any(abs(v[k]) > 0.99 for v in null):
            null.append(e)
            strength.append(0.0)
    return null, strength


def _dependents(null: list[NDArray]) -> NDArray[np.int64]:
    """Indices of k parameters, one per direction of the k-dimensional span of ``null``,
    whose values fixed remove every direction (pivoted QR of the basis: the best-conditioned
    choice)."""
    if not null:
        return np.zeros(0, dtype=np.int64)
    N = np.array(null).T  # (p, k)
    Q, _ = np.linalg.qr(N)
    _, _, piv = qr(Q.T, pivoting=True, mode="economic")
    return np.asarray(piv[: N.shape[1]], dtype=np.int64)


def canonical_directions(null: list[NDArray]) -> list[NDArray]:
    """The same span as ``null`` in a basis that is sparse where it can be: direction i has
    weight 1 at its own dependent parameter (:func:`_dependents`) and 0 at the others', each
    scaled to a largest weight of 1 (a basis from an SVD mixes independent directions)."""
    if len(null) < 2:
        return [v / np.abs(v).max() for v in null]
    dep = _dependents(null)
    N = np.array(null).T
    V = N @ np.linalg.inv(N[dep, :])
    return [V[:, i] / np.abs(V[:, i]).max() for i in range(V.shape[1])]


def identifiable_sets(
    null: list[NDArray], p: int, strength: list[float] | None = None
) -> tuple[NDArray, NDArray]:
    """(identifiable, estimable) masks: a parameter with a relative weight ≥
    :data:`MEMBER_WEIGHT` of the largest in an
    open direction is not identifiable. The exact directions (``strength`` ≤
    :data:`RANK_TOL`, default) are removed by fixing one dependent parameter each
    (:func:`_dependents`) at its value, so that the fit keeps the combinations the data
    determine; every member of a nearly open direction stays estimable (fixing one would move
    the others' estimates off the valley the data leave, with intervals that do not show it)."""
    strength = [0.0] * len(null) if strength is None else strength
    ident = np.ones(p, dtype=bool)
    est = np.ones(p, dtype=bool)
    for v in null:
        ident &= ~(np.abs(v) >= MEMBER_WEIGHT * np.abs(v).max())
    exact = [v for v, sv in zip(null, strength, strict=True) if sv <= RANK_TOL]
    est[_dependents(exact)] = False
    return ident, est


def canonical_exact(null: list[NDArray], strength: list[float]) -> list[NDArray]:
    """:func:`canonical_directions` of the exact directions and of the near ones, apart."""
    out = list(null)
    for group in (
        [k for k, sv in enumerate(strength) if sv <= RANK_TOL],
        [k for k, sv in enumerate(strength) if sv > RANK_TOL],
    ):
        for k, v in zip(group, canonical_directions([null[k] for k in group]), strict=True):
            out[k] = v
    return out


def merge_directions(null, strength, more, more_strength):
    """The directions ``null`` with those of ``more`` that do not lie in their span (a
    residual of the projection below 0.1: the same open direction found twice)."""
    null, strength = list(null), list(strength)
    for v, sv in zip(more, more_strength, strict=True):
        if null:
            Q, _ = np.linalg.qr(np.array(null).T)
            if np.linalg.norm(v - Q @ (Q.T @ v)) < 0.1 * np.linalg.norm(v):
                continue
        null.append(v)
        strength.append(sv)
    return null, strength


def weak_directions(cov: NDArray, est: NDArray, tol: float = WEAK_TOL):
    """(directions, relative singular values) of a covariance on the estimable parameters
    that are nearly open: with R the correlation matrix of the estimates (eigenvalues
    λ_min ≤ … ≤ λ_max), a direction whose variance exceeds the best-determined one's by
    1/tol² (sqrt(λ_min/λ_i) < ``tol``): for C = σ̂² (JᵀJ)⁻¹ the test of
    :func:`null_directions` up to the columns' normalisation, read from the covariance alone.
    ``cov`` in relative units (δφ/s)."""
    idx = np.flatnonzero(est)
    if idx.size == 0:
        return [], []
    C = cov[np.ix_(idx, idx)]
    if not np.all(np.isfinite(C)):
        return [], []
    d = np.sqrt(np.diag(C))
    if not np.all(d > 0):
        return [], []
    mu, U = np.linalg.eigh(C / np.outer(d, d))
    if not mu[0] > 0:
        return [], []
    out, strength = [], []
    for k in range(mu.size):
        sv = float(np.sqrt(mu[0] / mu[k]))
        if sv < tol:
            v = np.zeros(cov.shape[0])
            v[idx] = U[:, k] * d  # back to (relative) parameter units
            out.append(v / np.linalg.norm(v))
            strength.append(sv)
    return out, strength


def covariance(J: NDArray, r: NDArray, est: NDArray) -> NDArray:
    """σ̂² (J_eᵀ J_e)⁻¹ on the estimable columns (NaN elsewhere), σ̂² = |r|²/(rows − p_e)."""
    p = J.shape[1]
    cov = np.full((p, p), np.nan)
    if est.any():
        Je = J[:, est]
        norms = np.linalg.norm(Je, axis=0)
        norms = np.where(norms > 0, norms, 1.0)
        Jn = Je / norms
        dof = max(r.size - int(est.sum()), 1)
        inv = np.linalg.pinv(Jn.T @ Jn) / np.outer(norms, norms)
        cov[np.ix_(est, est)] = inv * (float(r @ r) / dof)
    return cov


def hac_covariance(
    J: NDArray, scores: list[NDArray], lags: list[int], est: NDArray
) -> NDArray[np.float64]:
    """The sandwich (heteroscedasticity- and autocorrelation-consistent) covariance
    A⁻¹ Ω A⁻¹ on the estimable columns (NaN elsewhere): A = J_eᵀ J_e and
    Ω = Σ_runs Σ_|l|≤L Σ_k g_k g_{k+l}ᵀ with g_k (p_e,) the score of sample k (Σ over its
    rows of J_rowᵀ r_row, weighted). The filter correlates the residuals of samples up to 2M
    apart (its window convolved with itself), which σ̂² (JᵀJ)⁻¹ ignores; a correlation of
    finite support is summed exactly by the truncated (flat) window L = 2M, where the
    Bartlett window of Newey and West would weight it down (to 2/3 for a moving average);
    the flat window does not guarantee Ω ⪰ 0, so its eigenvalues are raised to at least the
    smallest eigenvalue of the lag-0 term.

    Parameters
    ----------
    J : (rows, p) weighted Jacobian; scores : per run (n_e, p_e) on the estimable columns;
    lags : L per run (samples); est : (p,) bool
    """
    p = J.shape[1]
    cov = np.full((p, p), np.nan)
    if not est.any():
        return cov
    Je = J[:, est]
    norms = np.linalg.norm(Je, axis=0)
    norms = np.where(norms > 0, norms, 1.0)
    omega = np.zeros((int(est.sum()),) * 2)
    lag0 = np.zeros_like(omega)
    for S, L in zip(scores, lags, strict=True):
        Sn = S / norms
        lag0 += Sn.T @ Sn
        for lag in range(1, min(L, Sn.shape[0] - 1) + 1):
            G = Sn[lag:].T @ Sn[:-lag]
            omega += G + G.T
    omega += lag0
    # the truncated window can leave Ω indefinite: its eigenvalues are raised to at least
    # the smallest of the lag-0 term (no direction gets less variance than white noise gives)
    floor = max(float(np.linalg.eigvalsh(lag0).min()), 0.0)
    mu, U = np.linalg.eigh(omega)
    omega = (U * np.maximum(mu, floor)) @ U.T
    Ainv = np.linalg.pinv((Je / norms).T @ (Je / norms))
    cov[np.ix_(est, est)] = (Ainv @ omega @ Ainv) / np.outer(norms, norms)
    return cov


def inverse_dynamics_ls(space, model, runs, filtered, masks) -> LinearEstimate:
    """Step 1 (module docstring) on the masked samples of the runs.

    Raises
    ------
    StateError
        No usable sample.
    """
    used = [(r, f, m) for r, f, m in zip(runs, filtered, masks, strict=True) if m.any()]
    eqs = [_equations(model, r, f, m) for r, f, m in used]
    #: the sandwich's lag window per run: the filter correlates samples up to 2M apart
    lags = [HAC_LAG_FACTOR * f.half_width for _, f, _ in used]
    n = sum(e["Ld"].shape[0] for e in eqs)
    if n == 0:
        raise StateError("no usable sample: every run is too short or outside the strokes")
    phi0 = space.start()
    scale = space.scales(phi0)

    def blocks(phi):
        """The residual blocks r (list of (n, 6)) and their Jacobians (n, 6, p)."""
        th = space.theta(phi)
        La, Ra, Kt = space.motor(phi)
        dth, dm = space.derivatives(phi)
        out = []
        for e in eqs:
            Y = e["Y"]
            f = Y @ th
            df = Y @ dth  # (n, 6, p)
            if e["mode"] == "force":
                out.append(("mech", f - e["u"], df))
                continue
            if "i" in e:
                i, di = e["i"], e["di"]
                out.append(("mech", f - Kt * i, df - i[..., None] * dm[2]))
                r = Ra * i + La * di + Kt * e["Ld"] - e["u"]
                J = i[..., None] * dm[1] + di[..., None] * dm[0] + e["Ld"][..., None] * dm[2]
                out.append(("elec", r, J))
            else:  # i = Y θ / Kt
                fd = e["dY"] @ th
                dfd = e["dY"] @ dth
                r = (Ra * f + La * fd) / Kt + Kt * e["Ld"] - e["u"]
                J = (
                    (Ra * df + La * dfd) / Kt
                    + (f[..., None] * dm[1] + fd[..., None] * dm[0]) / Kt
                    - ((Ra * f + La * fd) / Kt**2)[..., None] * dm[2]
                    + e["Ld"][..., None] * dm[2]
                )
                out.append(("elec", r, J))
        return out

    def sigmas(bl):
        s = {}
        for kind, r, _ in bl:
            s.setdefault(kind, []).append(r)
        return {
            k: np.maximum(np.sqrt(np.mean(np.vstack(v) ** 2, axis=0)), 1e-14) for k, v in s.items()
        }

    def solve(phi_start, sig, free):
        def full(x):
            phi = phi_start.copy()
            phi[free] = x * scale[free]
            return phi

        def fun(x):
            try:
                bl = blocks(full(x))
            except ParameterError:  # outside a physical range (a two-body leg's): a wall
                return np.full(n_rows, 1e6)
            return np.concatenate([(r / sig[k]).ravel() for k, r, _ in bl])

        def jac(x):
            bl = blocks(full(x))
            return np.vstack(
                [
                    (J[..., free] / sig[k][None, :, None]).reshape(-1, int(free.sum()))
                    * scale[free]
                    for k, _, J in bl
                ]
            )

        x0 = phi_start[free] / scale[free]
        sol = least_squares(fun, x0, jac=jac, method="lm", xtol=1e-14, ftol=1e-14)
        return full(sol.x)

    # structurally open directions (θ and the motor constants do not change along them, for
    # any data) are fixed before the fit, one member free, so that the solver does not
    # wander along them out of the parameters' physical ranges
    n_rows = sum(r.size for _, r, _ in blocks(phi0))
    dth0, dm0 = space.derivatives(phi0)
    struct, _ = null_directions(np.vstack([dth0, dm0]) * scale, RANK_TOL)
    struct = canonical_directions(struct)
    free = identifiable_sets(struct, phi0.size)[1]
    sig = sigmas(blocks(phi0))
    phi = solve(phi0, sig, free)
    sig = sigmas(blocks(phi))
    phi = solve(phi, sig, free)
    bl = blocks(phi)
    J = np.vstack([(Jb / sig[k][None, :, None]).reshape(-1, Jb.shape[-1]) for k, _, Jb in bl])
    more, more_sv = null_directions(J * scale)
    null, strength = merge_directions(struct, [0.0] * len(struct), more, more_sv)
    null = canonical_exact(null, strength)
    ident, est = identifiable_sets(null, phi.size, strength)
    r = np.concatenate([(rb / sig[k]).ravel() for k, rb, _ in bl])
    cov_white = covariance(J, r, est)
    # per-sample scores of each run (its one or two equation blocks), for the sandwich
    scores, b = [], 0
    for e in eqs:
        nb = 2 if (e["mode"] == "voltage" and "i" in e) else 1
        S = 0.0
        for kind, rb, Jb in bl[b : b + nb]:
            S = S + np.einsum("nj,njp->np", rb / sig[kind], Jb[..., est] / sig[kind][None, :, None])
        scores.append(np.asarray(S))
        b += nb
    cov = hac_covariance(J, scores, lags, est)
    rms = {}
    for kind, rb, _ in bl:
        rms.setdefault(kind, []).append(rb)
    rms = {k: np.sqrt(np.mean(np.vstack(v) ** 2, axis=0)) for k, v in rms.items()}
    return LinearEstimate(phi, cov, cov_white, ident, est, null, strength, rms, n)
