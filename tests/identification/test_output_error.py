"""Step 2's pieces: the segments, the Schur-complement step, the Jacobian from the
sensitivities (against finite differences of the residuals)."""

from __future__ import annotations

import numpy as np

from hexadyn.identification.filtering import filter_run
from hexadyn.identification.output_error import Segments, _Problem, schur_step
from hexadyn.identification.parameters import ParameterSpace
from reference.synthetic_runs import start_model, synthetic_run


def test_segments_are_disjoint_and_cover_every_masked_sample():
    mask = np.ones(1300, dtype=bool)
    mask[:20] = mask[-20:] = False
    mask[600:605] = False
    seg = Segments.cut(mask, 250)
    assert np.all(seg.first[1:] > seg.last[:-1])
    rows = seg.rows()
    assert np.array_equal(rows, np.flatnonzero(mask))
    assert np.all(seg.last - seg.first + 1 <= 250 + 125)


def test_schur_step_is_the_dense_levenberg_marquardt_step():
    rng = np.random.default_rng(3)
    p, n_s, m = 3, 4, 30
    A = [rng.normal(size=(m, p)) for _ in range(5)]
    B = [rng.normal(size=(m, n_s)) for _ in range(5)]
    r = [rng.normal(size=m) for _ in range(5)]
    J = np.zeros((5 * m, p + 5 * n_s))
    for s in range(5):
        J[s * m : (s + 1) * m, :p] = A[s]
        J[s * m : (s + 1) * m, p + s * n_s : p + (s + 1) * n_s] = B[s]
    rr = np.concatenate(r)
    blocks = []
    for s in range(5):
        Js = np.hstack([A[s], B[s]])
        blocks.append((Js.T @ Js, Js.T @ r[s]))
    lam = 0.3
    N = J.T @ J
    dense = -np.linalg.solve(N + lam * np.diag(np.diag(N)), J.T @ rr)
    dg, dl, S, _ = schur_step(blocks, p, lam)
    assert np.allclose(dg, dense[:p], rtol=1e-10, atol=1e-12)
    assert np.allclose(np.concatenate(dl), dense[p:], rtol=1e-10, atol=1e-12)
    dg0, _, S0, pred = schur_step(blocks, p, 0.0)
    gn = -np.linalg.lstsq(J, rr, rcond=None)[0]
    assert np.allclose(dg0, gn[:p], rtol=1e-10)
    assert np.allclose(np.linalg.inv(S0), np.linalg.inv(N)[:p, :p], rtol=1e-10)
    assert np.isclose(pred, rr @ rr - np.sum((rr + J @ gn) ** 2), rtol=1e-10)


def test_the_jacobian_matches_differences_of_the_residuals():
    model = start_model()
    run, _ = synthetic_run(0.25, noise=True, seed=4)
    space = ParameterSpace(model, ["m_p", "I_zz", "R_L", "La", "Kt"])
    f = filter_run(model.platform, run, 20.0)
    seg = Segments.cut(f.valid, 60)
    free = np.ones(5, dtype=bool)
    prob = _Problem(space, model, [run], [f], [seg], free, space.start(), fixed=True, rtol=1e-8)
    r0 = prob.runs[0]
    assert r0.n_loc == 18  # pose, twist and the currents (measured) of every segment
    rng = np.random.default_rng(0)
    x = np.concatenate([space.start() / prob.scale, rng.normal(0, 0.5, prob.n_local)])
    ((res, J),) = prob.evaluate(x, jac=True)
    assert J.shape == (res.shape[0], 12, prob.p + 18)
    for c in range(prob.p + 18):
        cols = [c] if c < prob.p else [prob.p + s * 18 + (c - prob.p) for s in range(r0.n_seg)]
        h = 1e-4 if c < prob.p else 1e-2
        up, dn = x.copy(), x.copy()
        up[cols] += h
        dn[cols] -= h
        fd = (prob.evaluate(up)[0][0] - prob.evaluate(dn)[0][0]) / (2 * h)
        scale = np.abs(fd).max()
        # measured: 1e-5 of the column's largest entry (the position columns 1e-3)
        assert np.abs(J[:, :, c] - fd).max() <= 3e-3 * scale, (c, np.abs(J[:, :, c] - fd).max())
