"""Step 2: output-error refinement by replaying the runs through the model
(docs/identification.md §6).

The runs are cut into disjoint segments of about ``segment`` seconds. Each segment is
replayed from its own initial state — pose and twist, and the currents where they are
measured, estimated with the parameters (twelve or eighteen local unknowns per segment,
started from the filtered measurement: an error of the filtered state at one sample would
drift the whole segment and bias the parameters) — under the measured inputs (the compiled
Radau IIA of :mod:`hexadyn.identification.replay`). The residuals are the simulated minus
the measured leg lengths and, where measured, currents at every sample of the segment, each
divided by its noise level (estimated from the filter residual).

The Jacobian comes from the same replay: the sensitivities of the states to the parameters
and to the initial states integrated along it (:mod:`hexadyn.identification.sensitivity`),
the length rows through the inverse kinematics. A segment's rows depend only on its own
locals, so the locals are eliminated exactly (the Schur complement of their block of JᵀJ):
:func:`output_error` minimises the residual over the parameters and locals by
Levenberg–Marquardt with each step solved exactly in that way
(:func:`schur_step`). Segments keep the replays short where the open-loop platform is
unstable (the saddle of docs/model.md §11.3). The covariance of the parameters is σ̂² S⁻¹
with S the Schur complement (the locals marginalised out).

Why a Levenberg–Marquardt of our own and not :func:`scipy.optimize.least_squares` (measured,
docs/identification.md §6): ``trf`` with ``tr_solver="lsmr"`` on the same sparse analytic
Jacobian stopped after 30 evaluations on a noise-free 2 s run with R_L 1.25e-5 off (this
loop: 7 Jacobians, every parameter within 4e-11); ``tr_solver="exact"`` needs the dense
Jacobian, 1.4 GB for 20 s of logs (240 000 rows × 728 unknowns). The Schur step keeps the
exact step at the memory of the p × p and per-segment blocks.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexadyn._jit import jit
from hexadyn.identification.replay import replay_segments
from hexadyn.identification.sensitivity import replay_with_sensitivities
from hexadyn.pose import Pose
from hexadyn.rotations import exp_so3, matrix_from_quat_wxyz, quat_wxyz_from_matrix
from hexadyn.simulation import problem_data as pd

__all__ = ["OutputErrorEstimate", "Segments", "output_error", "replay_residuals", "schur_step"]

#: the local unknowns of a segment: its initial position (m), rotation vector (rad, base
#: frame), twist (rad/s, m/s) and, where measured, currents (A), in units of these scales
POSE_TWIST_SCALE = np.array([1e-5] * 6 + [1e-3] * 6)
CURRENT_SCALE = 1e-3
#: forward-difference step of ∂f/∂φ in the data vector, relative to the parameter's scale
PARAM_STEP = 1e-7
#: central-difference steps of the inverse kinematics (m, and quaternion units) and of the
#: rotation of the initial pose (rad)
IK_STEP = 1e-7
ROT_STEP = 1e-7
#: step 2 stops when the Gauss–Newton step would lower |r|² by less than PRED_TOL σ̂²
#: (σ̂² = |r|²/(rows − unknowns): the step then moves the estimate by a few hundredths of
#: its standard errors), or when a step changed every parameter by less than STEP_TOL_REL
#: relative (noise-free data)
PRED_TOL = 1e-3
STEP_TOL_REL = 1e-8
#: noise floors, m and A (noise-free data)
NOISE_FLOOR_L = 1e-9
NOISE_FLOOR_I = 1e-9
#: the residual of a failed replay's samples: 1 m and 1000 A off
FAILED_L, FAILED_I = 1.0, 1e3


@dataclass
class Segments:
    """The segments of one run: sample index ranges [first, last], disjoint (the next
    segment starts one sample after the last one ends); every sample of a segment is a
    residual row."""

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
                k = e + 1
        return cls(np.array(first, np.int64), np.array(last, np.int64))

    def rows(self) -> NDArray[np.int64]:
        """The sample of every residual row, segment after segment."""
        return np.concatenate(
            [np.arange(s, e + 1) for s, e in zip(self.first, self.last, strict=True)]
            or [np.zeros(0, np.int64)]
        )


@dataclass(frozen=True, eq=False)
class OutputErrorEstimate:
    """Step 2's estimate: values and covariance of every parameter (NaN where not
    estimated), residual RMS per leg (m, A), the replays run (with sensitivities:
    ``n_jacobians``), how the iteration ended and the cost |r|² after each iteration."""

    values: NDArray[np.float64]
    covariance: NDArray[np.float64]
    residual_rms: dict[str, NDArray[np.float64]]
    n_replays: int
    status: str
    n_jacobians: int = 0
    history: tuple[float, ...] = ()


def _rotate(q: NDArray, phi: NDArray) -> NDArray:
    """exp(φ) applied in the base frame to unit quaternions q (n, 4), scalar first."""
    return quat_wxyz_from_matrix(exp_so3(phi) @ matrix_from_quat_wxyz(q))


class _Run:
    """One run's segments, noise levels and local unknowns."""

    def __init__(self, run, filt, seg):
        self.run, self.f, self.seg = run, filt, seg
        self.sl = max(filt.noise_L, NOISE_FLOOR_L)
        self.si = None if run.currents is None else max(filt.noise_i, NOISE_FLOOR_I)
        self.fit_currents = run.mode == "voltage" and run.currents is not None
        self.n_loc = 18 if self.fit_currents else 12
        self.scale = np.concatenate(
            [POSE_TWIST_SCALE, np.full(6 if self.fit_currents else 0, CURRENT_SCALE)]
        )
        self.rows = seg.rows()
        self.width = 6 if self.si is None else 12
        self.n_seg = seg.first.size
        sizes = seg.last - seg.first + 1
        self.row_start = np.concatenate([[0], np.cumsum(sizes)])


class _Problem:
    """The residuals of the replays, and their Jacobian, as a function of
    x = (parameters / scale, each run's locals / their scales)."""

    def __init__(self, space, model, runs, filtered, segs, free, phi_fixed, *, fixed, rtol,
                 workers=1):  # fmt: skip
        self.space, self.model = space, model
        self.free, self.phi_fixed, self.fixed, self.rtol = free, phi_fixed, fixed, rtol
        self.scale = space.scales(phi_fixed)[free]
        self.runs = [_Run(r, f, s) for r, f, s in zip(runs, filtered, segs, strict=True)]
        self.p = int(free.sum())
        self.n_local = sum(r.n_seg * r.n_loc for r in self.runs)
        self.workers = max(int(workers), 1)
        self.n_replays = 0
        self.n_jacobians = 0

    def phi(self, xg):
        phi = self.phi_fixed.copy()
        phi[self.free] = xg * self.scale
        return phi

    def split(self, x):
        """The locals of each run, (n_seg, n_loc) in physical units."""
        out, off = [], self.p
        for r in self.runs:
            n = r.n_seg * r.n_loc
            out.append(x[off : off + n].reshape(r.n_seg, r.n_loc) * r.scale)
            off += n
        return out

    def _x0(self, r, phi, loc, quat=None):
        """The segments' initial states (n_seg, 19) for the parameters phi and locals loc."""
        f, a = r.f, r.seg.first
        x0 = np.zeros((r.n_seg, 19))
        x0[:, :3] = f.pose.position[a] + loc[:, :3]
        x0[:, 3:7] = _rotate(f.quaternion[a], loc[:, 3:6]) if quat is None else quat
        x0[:, 7:13] = f.twist[a] + loc[:, 6:12]
        if r.run.mode == "voltage":
            if r.fit_currents:
                x0[:, 13:] = f.currents[a] + loc[:, 12:18]
            elif f.currents is not None:
                x0[:, 13:] = f.currents[a]
            else:
                _, Ra, Kt = self.space.motor(phi)
                x0[:, 13:] = (f.inputs[a] - Kt * f.Ld[a]) / Ra
        return x0

    def _dx0(self, r, phi, loc, x0):
        """∂x0/∂(parameter columns, local columns) (n_seg, 19, p + n_loc), x units."""
        p = self.p
        S0 = np.zeros((r.n_seg, 19, p + r.n_loc))
        for k in range(3):
            S0[:, k, p + k] = r.scale[k]
            S0[:, 7 + k, p + 6 + k] = r.scale[6 + k]
            S0[:, 10 + k, p + 9 + k] = r.scale[9 + k]
        q = r.f.quaternion[r.seg.first]
        for k in range(3):
            d = np.zeros(3)
            d[k] = ROT_STEP
            dq = (_rotate(q, loc[:, 3:6] + d) - _rotate(q, loc[:, 3:6] - d)) / (2 * ROT_STEP)
            S0[:, 3:7, p + 3 + k] = dq * r.scale[3 + k]
        if r.fit_currents:
            for k in range(6):
                S0[:, 13 + k, p + 12 + k] = r.scale[12 + k]
        elif r.run.mode == "voltage" and r.f.currents is None:
            for j in range(p):  # the currents (V − Kt L̇)/Ra depend on Kt, Ra
                ph = phi.copy()
                ph[np.flatnonzero(self.free)[j]] += PARAM_STEP * self.scale[j]
                S0[:, 13:, j] = (self._x0(r, ph, loc, x0[:, 3:7])[:, 13:] - x0[:, 13:]) / PARAM_STEP
        return S0

    def _chunks(self, r):
        """The run's segments split into about ``workers`` contiguous groups."""
        n = max(min(self.workers, r.n_seg), 1)
        return [c for c in np.array_split(np.arange(r.n_seg), n) if c.size]

    def _replay(self, r, data_kernel, x0, S0=None, data=None, data_p=None):
        """States (n, 19) and, with S0, sensitivities (n, 19, n_col) of the run's segments,
        the segment groups replayed in threads (the compiled loop releases the GIL)."""
        run, seg = r.run, r.seg

        def one(c):
            a, b = int(seg.first[c[0]]), int(seg.last[c[-1]])
            t, U = run.t[a : b + 1], run.inputs[a : b + 1]
            fi, la = seg.first[c] - a, seg.last[c] - a
            if S0 is None:
                xs, _ = replay_segments(
                    self.model, t, U, fi, la, x0[c], mode=run.mode, rtol=self.rtol,
                    atol=self.rtol * 1e-2, fixed=self.fixed, hold=run.hold,
                    kernel_data=data_kernel,
                )  # fmt: skip
                return a, b, xs, None
            xs, S, _ = replay_with_sensitivities(
                self.model, t, U, fi, la, x0[c], S0[c], data, data_p,
                np.full(data_p.shape[0], PARAM_STEP), mode=run.mode, hold=run.hold,
            )  # fmt: skip
            return a, b, xs, S

        groups = self._chunks(r)
        if len(groups) > 1:
            with ThreadPoolExecutor(max_workers=len(groups)) as ex:
                parts = list(ex.map(one, groups))
        else:
            parts = [one(groups[0])] if groups else []
        n = run.t.size
        X = np.full((n, 19), np.nan)
        S = None if S0 is None else np.full((n, 19, S0.shape[2]), np.nan)
        for a, b, xs, Ss in parts:
            X[a : b + 1] = xs
            if S is not None:
                S[a : b + 1] = Ss
        return X, S

    def _lengths(self, xr):
        pose = Pose.from_quaternion(xr[:, :3], xr[:, 3:7], scalar_first=True)
        return self.model.platform.inverse_kinematics(pose).lengths

    def evaluate(self, x, jac=False):
        """Per run (residuals (rows, width), and with ``jac`` the Jacobian
        (rows, width, p + n_loc): parameter columns, then the row's own segment's locals)."""
        phi = self.phi(x[: self.p])
        kdata = self.space.kernel_data(phi)
        data = data_p = None
        if jac:
            self.n_jacobians += 1
            mode = self.runs[0].run.mode if self.runs else "voltage"
            idx = np.flatnonzero(self.free)
            data_p = np.zeros((self.p, pd.KERNEL + kdata.size))
            for j in range(self.p):
                ph = phi.copy()
                ph[idx[j]] += PARAM_STEP * self.scale[j]
                data_p[j] = pd.pack(self.model.platform, mode, stroke=None, cond_limit=1e300,
                                    kernel_data=self.space.kernel_data(ph))  # fmt: skip
        out = []
        for r, loc in zip(self.runs, self.split(x), strict=True):
            x0 = self._x0(r, phi, loc)
            self.n_replays += 1
            if jac:
                data = pd.pack(self.model.platform, r.run.mode, stroke=None, cond_limit=1e300,
                               kernel_data=kdata)  # fmt: skip
                data_p[:, : pd.KERNEL] = data[: pd.KERNEL]
                X, S = self._replay(r, kdata, x0, self._dx0(r, phi, loc, x0), data, data_p)
            else:
                X, S = self._replay(r, kdata, x0)
            xr = X[r.rows]
            ok = np.all(np.isfinite(xr), axis=1)
            L = np.full((r.rows.size, 6), FAILED_L)
            if ok.any():
                L[ok] = self._lengths(xr[ok])
            res = [(L - r.run.leg_lengths[r.rows]) / r.sl]
            if r.si is not None:
                cur = np.where(ok[:, None], xr[:, 13:], FAILED_I)
                res.append((cur - r.run.currents[r.rows]) / r.si)
            res = np.hstack(res)
            if not jac:
                out.append((res, None))
                continue
            Sr = np.where(ok[:, None, None], S[r.rows], 0.0)
            dL = np.zeros((r.rows.size, 6, Sr.shape[2]))
            xo = xr[ok]
            for k in range(7):  # ∂L/∂(position, quaternion) by central differences
                e = np.zeros(19)
                e[k] = IK_STEP
                dk = (self._lengths(xo + e) - self._lengths(xo - e)) / (2 * IK_STEP)
                dL[ok] += dk[:, :, None] * Sr[ok, k, None, :]
            Jr = [dL / r.sl]
            if r.si is not None:
                Jr.append(Sr[:, 13:, :] / r.si)
            out.append((res, np.concatenate(Jr, axis=1)))
        return out

    def fun(self, x):
        return np.concatenate([res.ravel() for res, _ in self.evaluate(x)])


@jit
def segment_grams(J, r, starts, G, g):
    """Per segment s the Gram matrix G[s] = J_sᵀ J_s (n_col, n_col) and g[s] = J_sᵀ r_s of
    the rows starts[s] ≤ k < starts[s + 1] of J (rows, width, n_col), r (rows, width)."""
    n_col = J.shape[2]
    for s in range(starts.shape[0] - 1):
        for a in range(n_col):
            g[s, a] = 0.0
            for b in range(n_col):
                G[s, a, b] = 0.0
        for k in range(starts[s], starts[s + 1]):
            for w in range(J.shape[1]):
                for a in range(n_col):
                    ja = J[k, w, a]
                    if ja == 0.0:
                        continue
                    g[s, a] += ja * r[k, w]
                    for b in range(a, n_col):
                        G[s, a, b] += ja * J[k, w, b]
        for a in range(n_col):
            for b in range(a):
                G[s, a, b] = G[s, b, a]


def schur_step(blocks, p, lam):
    """The Levenberg–Marquardt step (JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr for
    J = [A | blockdiag(B_s)], the segments' locals eliminated by the Schur complement.

    Parameters
    ----------
    blocks : per segment (G_s, g_s): [A_s B_s]ᵀ[A_s B_s] (p + n_s, p + n_s) and
        [A_s B_s]ᵀ r_s (p + n_s,)
    p : the parameter columns; lam : λ ≥ 0

    Returns
    -------
    (δ_params (p,), [δ_locals_s (n_s,)], S (p, p) the Schur complement of the locals'
    blocks, the decrease of |r|² the linearised model predicts for the step (at lam = 0:
    rᵀJ (JᵀJ)⁺ Jᵀr))
    """
    S = np.zeros((p, p))
    g = np.zeros(p)
    AtA = np.zeros((p, p))
    pred = 0.0
    parts = []
    for G, gs in blocks:
        BtB = G[p:, p:]
        W = np.linalg.pinv(BtB + lam * np.diag(np.diag(BtB)))
        BtA = G[p:, :p]
        Btr = gs[p:]
        AtA += G[:p, :p]
        S += G[:p, :p] - BtA.T @ W @ BtA
        g += gs[:p] - BtA.T @ W @ Btr
        parts.append((W, BtA, Btr))
        pred += float(Btr @ W @ Btr)
    dg = -np.linalg.solve(S + lam * np.diag(np.diag(AtA)), g) if p else np.zeros(0)
    dl = [-(W @ (Btr + BtA @ dg)) for W, BtA, Btr in parts]
    pred -= float(g @ dg)
    return dg, dl, S, pred


def _blocks(prob, ev):
    """The (G_s, g_s) of every segment (:func:`schur_step`) from
    :meth:`_Problem.evaluate` with jac."""
    out = []
    for r, (res, J) in zip(prob.runs, ev, strict=True):
        G = np.empty((r.n_seg, J.shape[2], J.shape[2]))
        g = np.empty((r.n_seg, J.shape[2]))
        segment_grams(J, res, r.row_start.astype(np.int64), G, g)
        out += list(zip(G, g, strict=True))
    return out


def _cost(ev):
    c = sum(float(np.sum(res**2)) for res, _ in ev)
    return c if np.isfinite(c) else np.inf


def _apply(prob, x, dg, dl):
    xn = x.copy()
    xn[: prob.p] += dg
    off, k = prob.p, 0
    for r in prob.runs:
        for _ in range(r.n_seg):
            xn[off : off + r.n_loc] += dl[k]
            off += r.n_loc
            k += 1
    return xn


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
    Levenberg–Marquardt on the replay residuals, the Jacobian from the sensitivities,
    each step solved exactly with the segments' locals eliminated; ``max_iterations``
    bounds the iterations; ``workers`` threads replay groups of segments. The replays are
    fixed-step whatever ``fixed`` and ``rtol`` say (the sensitivities follow the fixed
    steps; those two apply to residual-only replays, :func:`replay_residuals`)."""
    segs = [
        Segments.cut(m, max(int(round(segment / r.sample_period)), 10))
        for r, m in zip(runs, masks, strict=True)
    ]
    workers = workers or min(8, os.cpu_count() or 1)
    prob = _Problem(space, model, runs, filtered, segs, free, phi_start, fixed=fixed, rtol=rtol,
                    workers=workers)  # fmt: skip
    p = prob.p
    x = np.concatenate([phi_start[free] / prob.scale, np.zeros(prob.n_local)])
    ev = prob.evaluate(x, jac=True)
    cost = _cost(ev)
    n_rows = sum(res.size for res, _ in ev)
    dof = max(n_rows - p - prob.n_local, 1)
    history = [cost]
    lam = 1e-6
    status = "the most iterations reached"
    for _ in range(max_iterations):
        blocks = _blocks(prob, ev)
        _, _, _, pred = schur_step(blocks, p, 0.0)
        if pred <= PRED_TOL * cost / dof:
            status = (
                f"converged: the Gauss–Newton step would lower |r|² by {pred:.3g}, below "
                f"{PRED_TOL:g} σ̂² (σ̂² = |r|² per degree of freedom)"
            )
            break
        accepted = False
        for _try in range(8):  # raise the damping until the residual decreases
            dg, dl, _, _ = schur_step(blocks, p, lam)
            xn = _apply(prob, x, dg, dl)
            evn = prob.evaluate(xn, jac=True)
            cn = _cost(evn)
            if cn <= cost:
                accepted = True
                break
            lam *= 10.0
        if not accepted:
            status = "converged: no further decrease of the residual"
            break
        rel = (cost - cn) / max(cost, 1e-300)
        x, ev, cost = xn, evn, cn
        history.append(cost)
        lam = max(lam / 10.0, 1e-9)
        if np.all(np.abs(dg) <= STEP_TOL_REL * np.abs(x[:p])) or rel < 1e-12:
            status = "converged: the step and the decrease of the residual are negligible"
            break
    _, _, S, _ = schur_step(_blocks(prob, ev), p, 0.0)
    cov_x = np.linalg.pinv(S) * (cost / dof)
    phi = prob.phi(x[:p])
    cov = np.full((phi.size, phi.size), np.nan)
    cov[np.ix_(free, free)] = cov_x * np.outer(prob.scale, prob.scale)
    return OutputErrorEstimate(
        phi, cov, _rms(prob, ev), prob.n_replays, status, n_jacobians=prob.n_jacobians,
        history=tuple(history),
    )  # fmt: skip


def _rms(prob, ev):
    """RMS per leg of the length (m) and current (A) residuals."""
    rms = {"L": np.zeros(6), "i": np.zeros(6)}
    nL = ni = 0
    for r, (res, _) in zip(prob.runs, ev, strict=True):
        rms["L"] += np.sum((res[:, :6] * r.sl) ** 2, axis=0)
        nL += res.shape[0]
        if r.si is not None:
            rms["i"] += np.sum((res[:, 6:] * r.si) ** 2, axis=0)
            ni += res.shape[0]
    rms["L"] = np.sqrt(rms["L"] / max(nL, 1))
    rms["i"] = np.sqrt(rms["i"] / ni) if ni else np.full(6, np.nan)
    return rms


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
    return _rms(prob, prob.evaluate(np.zeros(prob.n_local)))
