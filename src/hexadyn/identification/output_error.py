"""Step 2: output-error refinement by replaying the runs through the model
(docs/identification.md).

The runs are cut into segments of about ``segment`` seconds. Each segment is replayed from
its own initial state — the currents from the filtered measurement, the pose and twist
estimated with the parameters (twelve local unknowns per segment, started from the filtered
measurement: an error of the filtered state at one sample would drift the whole segment and
bias the parameters) —
under the measured inputs (:func:`hexadyn.identification.replay.replay_segments`, the
compiled Radau IIA). The residuals are the simulated minus the measured leg lengths and, where
measured, currents, each divided by its noise level (estimated from the filter residual). They
are minimised over the chosen parameters and the local twists by Levenberg–Marquardt with
each step solved exactly, the twists eliminated by the Schur complement (the Jacobian by
forward differences, every segment's twist columns from six replays). Segments
keep the replays short where the open-loop platform is unstable (the saddle of
docs/model.md §11.3). The covariance of the parameters is σ̂² S⁻¹ with S the Schur complement
of the local block of JᵀJ (the locals marginalised out).
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexadyn.identification.replay import replay_segments
from hexadyn.pose import Pose
from hexadyn.rotations import exp_so3, matrix_from_quat_wxyz, quat_wxyz_from_matrix

__all__ = ["OutputErrorEstimate", "Segments", "output_error", "replay_residuals"]

#: the local unknowns of a segment: its initial position (m), rotation vector (rad, base
#: frame) and twist (rad/s, m/s), in units of LOCAL_SCALE
N_LOCAL = 12
LOCAL_SCALE = np.array([1e-5] * 6 + [1e-3] * 6)
#: forward-difference step of the parameters, relative to their scale (the locals: 1e-2
#: of LOCAL_SCALE)
FD_STEP = 1e-4
#: noise floors, m and A (noise-free data)
NOISE_FLOOR_L = 1e-9
NOISE_FLOOR_I = 1e-9


@dataclass
class Segments:
    """The segments of one run: sample index ranges [first, last], and the samples'
    residual rows."""

    first: NDArray[np.int64]
    last: NDArray[np.int64]

    @classmethod
    def cut(cls, mask: NDArray[np.bool_], n_seg: int) -> Segments:
        first, last = [], []
        idx = np.flatnonzero(mask)
        if idx.size == 0:
            return cls(np.zeros(0, np.int64), np.zeros(0, np.int64))
        breaks = np.flatnonzero(np.diff(idx) > 1)
        starts = np.concatenate([[idx[0]], idx[breaks + 1]])
        ends = np.concatenate([idx[breaks], [idx[-1]]])
        for a, b in zip(starts, ends, strict=True):
            k = a
            while b - k >= 10:
                e = min(k + n_seg, b)
                if b - e < n_seg // 2:
                    e = b
                first.append(k)
                last.append(e)
                k = e
        return cls(np.array(first, np.int64), np.array(last, np.int64))


@dataclass(frozen=True, eq=False)
class OutputErrorEstimate:
    """Step 2's estimate."""

    values: NDArray[np.float64]
    covariance: NDArray[np.float64]
    residual_rms: dict[str, NDArray[np.float64]]
    n_replays: int
    status: str


def _rotate(q: NDArray, phi: NDArray) -> NDArray:
    """exp(φ) applied in the base frame to unit quaternions q (n, 4), scalar first."""
    return quat_wxyz_from_matrix(exp_so3(phi) @ matrix_from_quat_wxyz(q))


class _Problem:
    """The residuals of the replays as a function of (parameters, local twists)."""

    def __init__(self, space, model, runs, filtered, segs, free, phi_fixed, *, fixed, rtol):
        self.space, self.model, self.runs, self.filt, self.segs = space, model, runs, filtered, segs
        self.free, self.phi_fixed, self.fixed, self.rtol = free, phi_fixed, fixed, rtol
        self.scale = space.scales(phi_fixed)[free]
        self.n_seg = [s.first.size for s in segs]
        self.n_local = N_LOCAL * sum(self.n_seg)
        self.sigma = []
        for r, f in zip(runs, filtered, strict=True):
            sl = max(f.noise_L, NOISE_FLOOR_L)
            si = None if r.currents is None else max(f.noise_i, NOISE_FLOOR_I)
            self.sigma.append((sl, si))
        self.n_replays = 0

    def phi(self, xg):
        phi = self.phi_fixed.copy()
        phi[self.free] = xg * self.scale
        return phi

    def residuals(self, x, which=None):
        """(r (rows,), segment of each row, and the rows per run)."""
        p = int(self.free.sum())
        phi = self.phi(x[:p])
        data = self.space.kernel_data(phi)
        La, Ra, Kt = self.space.motor(phi)
        out = []
        off = p
        for run, f, seg, (sl, si) in zip(self.runs, self.filt, self.segs, self.sigma, strict=True):
            ns = seg.first.size
            loc = x[off : off + N_LOCAL * ns].reshape(ns, N_LOCAL) * LOCAL_SCALE
            off += N_LOCAL * ns
            x0 = np.zeros((ns, 19))
            a = seg.first
            x0[:, :3] = f.pose.position[a] + loc[:, :3]
            x0[:, 3:7] = _rotate(f.quaternion[a], loc[:, 3:6])
            x0[:, 7:13] = f.twist[a] + loc[:, 6:]
            if run.mode == "voltage":
                x0[:, 13:] = (
                    f.currents[a] if f.currents is not None else (f.inputs[a] - Kt * f.Ld[a]) / Ra
                )
            xs, _ = replay_segments(
                self.model, run.t, run.inputs, seg.first, seg.last, x0, mode=run.mode,
                rtol=self.rtol, atol=self.rtol * 1e-2, fixed=self.fixed, hold=run.hold,
                kernel_data=data,
            )  # fmt: skip
            self.n_replays += 1
            rows = np.concatenate(
                [np.arange(s + 1, e + 1) for s, e in zip(seg.first, seg.last, strict=True)]
            )
            xr = xs[rows]
            ok = np.all(np.isfinite(xr), axis=1)
            L = np.full((rows.size, 6), 1.0)
            if ok.any():
                pose = Pose.from_quaternion(xr[ok, :3], xr[ok, 3:7], scalar_first=True)
                L[ok] = self.model.platform.inverse_kinematics(pose).lengths
            res = [(L - run.leg_lengths[rows]) / sl]
            if si is not None:
                cur = np.where(ok[:, None], xr[:, 13:], 1e3)
                res.append((cur - run.currents[rows]) / si)
            out.append(np.hstack(res))
        return out

    def fun(self, x):
        return np.concatenate([r.ravel() for r in self.residuals(x)])


def _segment_rows(prob):
    """Per run, per segment: the rows of that segment in the flat residual vector."""
    rows, start = [], 0
    for run, seg in zip(prob.runs, prob.segs, strict=True):
        width = 12 if run.currents is not None else 6
        for s, e in zip(seg.first, seg.last, strict=True):
            n = (e - s) * width
            rows.append(np.arange(start, start + n))
            start += n
    return rows


def _jacobian(prob, x, r0, workers):
    """(A (rows, p) the parameter columns, B (rows, N_LOCAL) each row's own segment's local
    columns) by forward differences: p + N_LOCAL replays (every segment's local component c
    is perturbed at once: a segment's rows depend only on its own initial state)."""
    p = int(prob.free.sum())
    tasks = []
    for j in range(p):
        xj = x.copy()
        xj[j] += FD_STEP
        tasks.append(xj)
    for c in range(N_LOCAL):
        xc = x.copy()
        xc[p + c :: N_LOCAL] += 1e-2
        tasks.append(xc)
    with ThreadPoolExecutor(max_workers=workers) as ex:
        cols = list(ex.map(prob.fun, tasks))
    A = (
        np.column_stack([(cols[j] - r0) / FD_STEP for j in range(p)])
        if p
        else np.zeros((r0.size, 0))
    )
    B = np.column_stack([(cols[p + c] - r0) / 1e-2 for c in range(N_LOCAL)])
    return A, B


def _solve(A, B, r, seg_rows, lam):
    """The Levenberg–Marquardt step (JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr for J = [A | blockdiag(B_s)],
    the segments' twists eliminated (Schur complement); (δ_params, δ_twists (n_seg, 6), S)."""
    p = A.shape[1]
    S = np.zeros((p, p))
    g = np.zeros(p)
    parts = []
    for rows in seg_rows:
        As, Bs, rs = A[rows], B[rows], r[rows]
        BtB = Bs.T @ Bs
        BtB = BtB + lam * np.diag(np.diag(BtB))
        W = np.linalg.pinv(BtB)
        BtA = Bs.T @ As
        Btr = Bs.T @ rs
        S += As.T @ As - BtA.T @ W @ BtA
        g += As.T @ rs - BtA.T @ W @ Btr
        parts.append((W, BtA, Btr))
    Sd = S + lam * np.diag(np.diag(A.T @ A)) if p else S
    dg = -np.linalg.solve(Sd, g) if p else np.zeros(0)
    dl = np.array([-(W @ (Btr + BtA @ dg)) for W, BtA, Btr in parts])
    return dg, dl, S


def output_error(
    space,
    model,
    runs,
    filtered,
    masks,
    free: NDArray[np.bool_],
    phi_start: NDArray[np.float64],
    *,
    segment: float = 0.5,
    fixed: bool = True,
    rtol: float = 1e-8,
    max_iterations: int = 20,
    workers: int | None = None,
) -> OutputErrorEstimate:
    """Step 2 (module docstring) of the parameters ``free`` from ``phi_start``:
    Levenberg–Marquardt on the replay residuals, each step solved exactly with the segments'
    twists eliminated; ``max_iterations`` bounds the Jacobians."""
    segs = [
        Segments.cut(m, max(int(round(segment / r.sample_period)), 10))
        for r, m in zip(runs, masks, strict=True)
    ]
    prob = _Problem(space, model, runs, filtered, segs, free, phi_start, fixed=fixed, rtol=rtol)
    p = int(free.sum())
    x = np.concatenate([phi_start[free] / prob.scale, np.zeros(prob.n_local)])
    workers = workers or min(8, os.cpu_count() or 1)
    seg_rows = _segment_rows(prob)
    r = prob.fun(x)
    cost = float(r @ r)
    lam = 1e-6
    status = "the most iterations reached"
    A = B = None
    converged = False
    reuse = False
    for _ in range(max_iterations):
        if not reuse:  # a chord step reuses the Jacobian after a good decrease
            A, B = _jacobian(prob, x, r, workers)
        for _try in range(8):  # raise the damping until the residual decreases
            dg, dl, _ = _solve(A, B, r, seg_rows, lam)
            xn = x.copy()
            xn[:p] += dg
            xn[p:] += dl.reshape(-1)
            rn = prob.fun(xn)
            cn = float(rn @ rn) if np.all(np.isfinite(rn)) else np.inf
            if cn <= cost:
                break
            lam *= 10.0
        if not cn <= cost:
            if reuse:  # the reused Jacobian failed: take a new one
                reuse = False
                continue
            status = "converged: no further decrease of the residual"
            converged = True
            break
        rel = (cost - cn) / max(cost, 1e-300)
        reuse = rel >= 0.5 and not reuse
        x, r, cost = xn, rn, cn
        lam = max(lam / 10.0, 1e-9)
        if np.abs(dg).max(initial=0.0) < 1e-10 or rel < 1e-8:
            status = "converged: the step and the decrease of the residual are negligible"
            converged = True
            break
    if not converged or A is None:  # (converged: the last Jacobian is taken a step ago)
        A, B = _jacobian(prob, x, r, workers)
    _, _, S = _solve(A, B, r, seg_rows, 0.0)
    dof = max(r.size - p - prob.n_local, 1)
    cov_x = np.linalg.pinv(S) * (cost / dof)
    phi = prob.phi(x[:p])
    cov = np.full((phi.size, phi.size), np.nan)
    cov[np.ix_(free, free)] = cov_x * np.outer(prob.scale, prob.scale)
    res = prob.residuals(x)
    rms = {"L": np.zeros(6), "i": np.zeros(6)}
    nL = ni = 0
    for rr, (sl, si) in zip(res, prob.sigma, strict=True):
        rms["L"] += np.sum((rr[:, :6] * sl) ** 2, axis=0)
        nL += rr.shape[0]
        if si is not None:
            rms["i"] += np.sum((rr[:, 6:] * si) ** 2, axis=0)
            ni += rr.shape[0]
    rms["L"] = np.sqrt(rms["L"] / max(nL, 1))
    rms["i"] = np.sqrt(rms["i"] / ni) if ni else np.full(6, np.nan)
    return OutputErrorEstimate(phi, cov, rms, prob.n_replays, status)


def replay_residuals(space, model, runs, filtered, masks, phi, *, segment=0.5, fixed=True):
    """RMS per leg of the replay errors of leg lengths (m) and currents (A) with the
    parameters ``phi`` and the filtered initial states (no local unknowns fitted):
    a validation on held-out runs."""
    segs = [
        Segments.cut(m, max(int(round(segment / r.sample_period)), 10))
        for r, m in zip(runs, masks, strict=True)
    ]
    free = np.zeros(phi.size, dtype=bool)
    prob = _Problem(space, model, runs, filtered, segs, free, phi, fixed=fixed, rtol=1e-8)
    res = prob.residuals(np.zeros(prob.n_local))
    L = np.vstack([rr[:, :6] * s[0] for rr, s in zip(res, prob.sigma, strict=True)])
    cur = [rr[:, 6:] * s[1] for rr, s in zip(res, prob.sigma, strict=True) if s[1] is not None]
    return {
        "L": np.sqrt(np.mean(L**2, axis=0)),
        "i": np.sqrt(np.mean(np.vstack(cur) ** 2, axis=0)) if cur else np.full(6, np.nan),
    }
