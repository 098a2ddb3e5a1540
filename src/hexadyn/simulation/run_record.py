"""The record of one simulation run while it integrates: accepted steps, output samples,
solver counters, the progress bar, and :class:`RunFailure` (a run that ends early).

Every integration path of :func:`hexadyn.simulate` appends to a :class:`Recorder`: the
accepted steps (t, y), and — when the caller asked for output times ``t_out`` — the
solution at those times from the step's interpolant, so that the result holds either every
step or exactly the requested samples (plus the stop point of a run that ends early).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray


class RunFailure(Exception):
    """A run that cannot go on: ``kind`` ("non-finite", "solver", "error"), the time t (s)
    and a sentence; the result reports it with status −1."""

    def __init__(self, kind: str, t: float, message: str, leg: int | None = None):
        super().__init__(message)
        self.kind, self.t, self.message, self.leg = kind, float(t), message, leg


class Recorder:
    """Accepted steps and output samples of a run.

    Parameters
    ----------
    t0, y0 : the start (s) and the augmented start state (n + 2,): n states, E_in, E_diss
    t_out : (M,) the output times (s), or None for every step
    progress : a tqdm bar counting simulated ms, or None
    """

    def __init__(self, t0: float, y0: NDArray, t_out: NDArray | None, progress=None):
        self.ts: list[float] = [t0]
        self.ys: list[NDArray] = [y0]
        self.t_out = t_out
        self.sample_t: list[NDArray] = []
        self.sample_y: list[NDArray] = []
        self._next = 0  # index of the first output time not yet sampled
        self.t0 = t0
        self.bar = progress
        self.nfev = self.njev = self.nlu = 0

    @property
    def t(self) -> float:
        """The last accepted time, s."""
        return self.ts[-1]

    @property
    def y(self) -> NDArray:
        """The last accepted state (n + 2,)."""
        return self.ys[-1]

    def wants(self, tb: float) -> bool:
        """True if output times are due up to tb."""
        t_out = self.t_out
        return t_out is not None and self._next < t_out.size and t_out[self._next] <= tb

    def sample(self, tb: float, interp: Callable) -> None:
        """The output times up to tb from ``interp`` (s → (n + 2,), or (k,) → (k, n + 2) when
        vectorised): times before or at the current step's end only."""
        if not self.wants(tb):
            return
        t_out = self.t_out
        j = int(np.searchsorted(t_out, tb, side="right"))
        sel = t_out[self._next : j]
        self._next = j
        self.sample_t.append(sel)
        self.sample_y.append(np.atleast_2d(interp(sel)))

    def step(self, t: float, y: NDArray) -> None:
        self.ts.append(t)
        self.ys.append(y)

    def steps(self, T: NDArray, Y: NDArray) -> None:
        """Several accepted steps at once: T (m,), Y (m, n + 2)."""
        self.ts.extend(T.tolist())
        self.ys.extend(Y)
        self.show_progress()

    def show_progress(self) -> None:
        if self.bar is not None:
            done = int(1e3 * (self.ts[-1] - self.t0))
            if done > self.bar.n:
                self.bar.update(done - self.bar.n)

    def arrays(self) -> tuple[NDArray, NDArray]:
        """(T (N,), Y (N, n + 2)): every step, or the output samples (with the last step if
        the run stopped before the last output time)."""
        T, Y = np.array(self.ts), np.array(self.ys)
        if self.t_out is None:
            return T, Y
        if not self.sample_t:
            return T, Y
        Ts = np.concatenate(self.sample_t)
        Ys = np.concatenate(self.sample_y)
        if Ts[-1] < T[-1]:  # keep the stop point
            Ts, Ys = np.append(Ts, T[-1]), np.vstack([Ys, Y[-1]])
        return Ts, Ys
