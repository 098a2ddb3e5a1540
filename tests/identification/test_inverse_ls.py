"""Step 1's pieces: the sandwich covariance against the spread of estimates under
filter-correlated noise (Monte Carlo on a linear model, independent of the rig)."""

from __future__ import annotations

import numpy as np

from hexadyn.identification.inverse_ls import covariance, hac_covariance


def test_sandwich_covariance_matches_the_spread_under_correlated_noise():
    rng = np.random.default_rng(0)
    n, m = 1500, 6  # samples, the noise filter's half-width (window 13)
    t = np.arange(n) * 1e-3
    X = np.column_stack([np.sin(2 * np.pi * 1.3 * t), np.cos(2 * np.pi * 0.7 * t) + 0.3])
    kernel = np.ones(2 * m + 1) / (2 * m + 1)
    est = np.ones(2, dtype=bool)
    betas, hac, white = [], [], []
    for _ in range(200):
        e = np.convolve(rng.normal(size=n + 2 * m), kernel, mode="valid")
        y = X @ np.array([1.0, -2.0]) + e
        b, *_ = np.linalg.lstsq(X, y, rcond=None)
        r = y - X @ b  # rows = samples, one equation each: the score is X_k r_k
        betas.append(b)
        hac.append(np.diag(hac_covariance(X, [X * r[:, None]], [2 * m], est)))
        white.append(np.diag(covariance(X, r, est)))
    spread = np.var(np.array(betas), axis=0)
    ratio_hac = np.mean(hac, axis=0) / spread
    ratio_white = np.mean(white, axis=0) / spread
    assert np.all((ratio_hac > 0.75) & (ratio_hac < 1.25)), ratio_hac
    assert np.all(ratio_white < 0.2), ratio_white  # σ̂² (XᵀX)⁻¹ is 10x optimistic here
