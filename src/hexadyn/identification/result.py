"""The result of :func:`hexadyn.identify`: estimates, intervals, identifiability, residuals,
validation, the fitted model, tables, a plot and the updated rig file."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.errors import ConfigError
from hexadyn.identification.inverse_ls import MEMBER_WEIGHT, RANK_TOL, WEAK_TOL
from hexadyn.identification.parameters import unit_of
from hexadyn.identification.rig_file import updated_rig_text
from hexadyn.output_files import atomic_open

__all__ = ["IdentificationResult", "describe_null"]


def describe_null(v: NDArray, names: list[str], values: NDArray, strength: float = 0.0) -> str:
    """A sentence for a direction v (relative units δφ_k/|φ_k|, a typical size where φ_k = 0)
    the data do not determine;
    ``strength`` its relative singular value (above round-off: "nearly")."""
    members = [k for k in range(v.size) if abs(v[k]) >= MEMBER_WEIGHT * np.abs(v).max()]
    nearly = strength > RANK_TOL
    if len(members) == 1:
        if nearly:
            return (
                f"{names[members[0]]} (nearly: relative singular value {strength:.2g} < "
                f"{WEAK_TOL:g})"
            )
        return names[members[0]]
    rel = [v[k] for k in members]  # v is in relative units already (δφ/|φ_start|)
    top = max(abs(r) for r in rel)
    terms = " ".join(
        f"{r / top:+.3g}·δ{names[k]}{'/' + names[k] if values[k] != 0 else ''}"
        for k, r in zip(members, rel, strict=True)
    )
    if nearly:
        return (
            f"{', '.join(names[k] for k in members)} (nearly only a combination is determined: "
            f"the data change along {terms} with relative singular value {strength:.2g} < "
            f"{WEAK_TOL:g}, below the filter's errors)"
        )
    return (
        f"{', '.join(names[k] for k in members)} (only a combination is determined: the data "
        f"do not change along {terms})"
    )


@dataclass(frozen=True, eq=False)
class IdentificationResult:
    """What :func:`hexadyn.identify` found.

    Attributes
    ----------
    estimates : dict name → value (SI). An unidentifiable parameter keeps a value on the
        manifold the data allow (its interval says it is not determined).
    intervals : dict name → (low, high), 95 % (normal approximation of the final step's
        covariance); (−inf, inf) for an unidentifiable parameter
    unidentifiable : list of str — names, or combinations the data leave free
    identifiable : dict name → bool
    covariance, correlation : (p, p) in the order of ``names`` (NaN rows: not estimated)
    residuals : RMS per leg (6,): step 2 "L" (m) and "i" (A); step 1 only: "force" (N) and
        "voltage" (V) equation residuals
    validation : None, or {"estimated": {"L", "i"}, "start": {...}}: RMS per leg of the
        held-out runs replayed with the estimates and with the starting values
    flags : sentences on runs that leave the stroke or saturate
    model : the model with the estimates (None where they leave a physical range)
    step1, step2 : the two steps' own estimates
    """

    names: list[str]
    start: NDArray[np.float64]
    values: NDArray[np.float64]
    covariance: NDArray[np.float64]
    correlation: NDArray[np.float64]
    estimates: dict[str, float]
    intervals: dict[str, tuple[float, float]]
    identifiable: dict[str, bool]
    unidentifiable: list[str]
    unidentifiable_names: list[str]
    step1: Any
    step2: Any
    residuals: dict[str, NDArray[np.float64]]
    validation: dict | None
    flags: list[str]
    model: Any
    runs: list = field(repr=False)
    filtered: list = field(repr=False)
    masks: list = field(repr=False)
    method: str = "output-error"

    def standard_errors(self) -> dict[str, float]:
        """Standard errors (SI); inf for an unidentifiable parameter."""
        out = {}
        for k, n in enumerate(self.names):
            s = self.covariance[k, k]
            out[n] = float(math.sqrt(s)) if self.identifiable[n] and np.isfinite(s) else math.inf
        return out

    def to_pandas(self):
        """One row per parameter: start, estimate, standard error, 95 % interval, unit,
        identifiable (a :class:`pandas.DataFrame` indexed by name)."""
        import pandas as pd

        se = self.standard_errors()
        rows = []
        for k, n in enumerate(self.names):
            lo, hi = self.intervals[n]
            rows.append(
                {
                    "parameter": n,
                    "unit": unit_of(n),
                    "start": float(self.start[k]),
                    "estimate": self.estimates[n],
                    "std_error": se[n],
                    "low_95": lo,
                    "high_95": hi,
                    "identifiable": self.identifiable[n],
                }
            )
        return pd.DataFrame(rows).set_index("parameter")

    def summary(self) -> str:
        """A text table of the estimates, the unidentifiable combinations and the flags."""
        lines = [f"identification ({self.method}): {len(self.runs)} run(s)"]
        lines.append(f"{'parameter':<12} {'estimate':>14} {'95 % interval':>33}  unit")
        for n in self.names:
            lo, hi = self.intervals[n]
            iv = f"[{lo:.6g}, {hi:.6g}]" if np.isfinite(lo) else "not identifiable"
            lines.append(f"{n:<12} {self.estimates[n]:>14.7g} {iv:>33}  {unit_of(n)}")
        for u in self.unidentifiable:
            lines.append(f"unidentifiable: {u}")
        if "L" in self.residuals:
            lines.append(
                "replay residual RMS per leg: L "
                + " ".join(f"{v:.3g}" for v in self.residuals["L"])
                + " m; i "
                + " ".join(f"{v:.3g}" for v in self.residuals["i"])
                + " A"
            )
        if self.validation is not None:
            e, s = self.validation["estimated"], self.validation["start"]
            lines.append(
                f"validation (held out): RMS L {np.sqrt(np.mean(e['L'] ** 2)):.3g} m with the "
                f"estimates, {np.sqrt(np.mean(s['L'] ** 2)):.3g} m with the start values"
            )
        lines += [f"flag: {f}" for f in self.flags]
        return "\n".join(lines)

    def plot(self, *, fig=None):
        """Estimates with their 95 % intervals relative to the start values, and the replay
        residual RMS per leg; returns the Figure."""
        import matplotlib.pyplot as plt

        fig = fig or plt.figure(figsize=(10, 4.2))
        ax1, ax2 = fig.subplots(1, 2)
        y = np.arange(len(self.names))
        ref = np.where(self.start != 0, self.start, 1.0)
        est = np.array([self.estimates[n] for n in self.names]) / ref
        lo = np.array([self.intervals[n][0] for n in self.names]) / ref
        hi = np.array([self.intervals[n][1] for n in self.names]) / ref
        ok = np.isfinite(lo)
        ax1.errorbar(
            est[ok], y[ok], xerr=[est[ok] - lo[ok], hi[ok] - est[ok]], fmt="o", capsize=3,
            label="estimate, 95 %",
        )  # fmt: skip
        if (~ok).any():
            ax1.plot(est[~ok], y[~ok], "x", color="tab:red", label="not identifiable")
        ax1.axvline(1.0, color="0.6", lw=0.8)
        ax1.set_yticks(y, self.names)
        ax1.set_xlabel("estimate / start value")
        ax1.set_title("parameters")
        ax1.legend(fontsize=8, loc="best")
        legs = np.arange(1, 7)
        if "L" in self.residuals:
            ax2.bar(legs - 0.2, 1e6 * self.residuals["L"], 0.4, label="L (µm)")
            if np.all(np.isfinite(self.residuals["i"])):
                ax2.bar(legs + 0.2, 1e3 * self.residuals["i"], 0.4, label="i (mA)")
            ax2.set_title("replay residual RMS per leg")
        else:
            ax2.bar(legs, self.residuals.get("force", np.zeros(6)), 0.5, label="force (N)")
            ax2.set_title("inverse-dynamics residual RMS per leg")
        ax2.set_xlabel("leg")
        top = max((b.get_height() for b in ax2.patches), default=1.0)
        ax2.set_ylim(0.0, 1.35 * top if top > 0 else 1.0)
        ax2.legend(fontsize=8, loc="upper right", ncol=2)
        fig.tight_layout()
        return fig

    # ------------------------------------------------------------------ files
    def write_toml(self, path: str | Path, source: str | Path, *, overwrite: bool = False) -> Path:
        """A copy of the rig file ``source`` with the estimated values in place, written
        atomically to ``path``: comments, key order and every other table are kept
        (:func:`hexadyn.identification.rig_file.updated_rig_text`).

        Raises
        ------
        ConfigError
            ``path`` exists and ``overwrite`` is False; no fitted model; ``source`` unreadable.
        """
        path = Path(path)
        if path.exists() and not overwrite:
            raise ConfigError(f"{path} exists; pass overwrite=True (CLI: --force) to replace it")
        if self.model is None:
            raise ConfigError("the estimates leave a physical range: no rig file is written")
        text = updated_rig_text(source, self.names, self.model)
        with atomic_open(path) as fh:
            fh.write(text)
        return path
