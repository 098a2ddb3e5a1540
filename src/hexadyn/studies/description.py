"""A study: the rig, the varied quantities and how they vary, the task per sample, the metrics.

A study is written as a TOML file (``study.toml``, schema version 1; docs/studies.md) or built
as a :class:`Study` in Python; both give the same object::

    version = 1
    rig = "yildiz2012"             # a preset name or a geometry TOML path
    samples = 2000
    seed = 1
    method = "random"              # grid | random | lhs | sobol | saltelli
    [task]
    kind = "track"                 # simulate | track | stability | design
    trajectory = "circle"
    [vary.m_p]                     # a model parameter, payload, geometry.KEY, task.KEY, pose
    distribution = "normal"
    mean = 1.387
    std = 0.1
    [metrics]
    keep = ["max_error", "peak_voltage", "saturation_fraction"]
    [limits]                       # pass/fail: metric = upper bound, or {min =, max =}
    max_error = 1e-3

:meth:`Study.design` draws the sample table (one row per sample, one column per varied
quantity) from the seed alone, so every run of the same study sees the same samples.
"""

from __future__ import annotations

import hashlib
import json
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.errors import ConfigError
from hexadyn.geometry.files import read_toml
from hexadyn.geometry.presets import preset_path, presets
from hexadyn.studies.tasks import check_name, check_task

__all__ = [
    "DISTRIBUTIONS",
    "METHODS",
    "SCHEMA_VERSION",
    "Study",
    "Vary",
    "load_study_file",
    "resolve_rig",
]

SCHEMA_VERSION = 1
#: how the samples are drawn: a full factorial grid, independent random draws, a Latin
#: hypercube, a scrambled Sobol sequence (scipy.stats.qmc), Saltelli's design for Sobol
#: indices (SALib: ``samples`` is its base N, the study has N (2D + 2) rows)
METHODS = ("grid", "random", "lhs", "sobol", "saltelli")
#: the distributions of a varied quantity
DISTRIBUTIONS = ("uniform", "normal", "values")
_TOP_KEYS = {
    "version",
    "name",
    "description",
    "rig",
    "samples",
    "seed",
    "method",
    "batch_size",
    "task",
    "vary",
    "metrics",
    "limits",
}


def _err(msg: str) -> ConfigError:
    return ConfigError(f"study: {msg}")


def _finite(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise _err(f"{what} = {value!r} must be a finite number")
    return float(value)


@dataclass(frozen=True)
class Vary:
    """How one quantity varies.

    Parameters
    ----------
    name : str
        A scalar model parameter (``m_p``, ``Kt``, …; SI), ``payload`` (kg, a point mass on
        the plant's platform), a pose coordinate (``x``, ``y``, ``z`` m; ``gamma``,
        ``beta``, ``alpha`` rad), ``task.KEY`` (a number of the task table) or ``TABLE.KEY``
        of the rig file (``geometry.platform_radius`` m, ``geometry.base_pair_chord`` m, …).
    distribution : "uniform" | "normal" | "values"
        uniform on [low, high]; normal (mean, std); a list of values (grid: each of them;
        random draws: one of them with equal probability).
    low, high, mean, std : float
    values : tuple of float
    points : int
        Grid points on [low, high] of a uniform quantity (method "grid").
    """

    name: str
    distribution: str = "uniform"
    low: float | None = None
    high: float | None = None
    mean: float | None = None
    std: float | None = None
    values: tuple[float, ...] | None = None
    points: int | None = None

    def __post_init__(self) -> None:
        where = f"[vary.{self.name}]"
        d = self.distribution
        if d not in DISTRIBUTIONS:
            raise _err(f"{where} distribution = {d!r}; expected one of {', '.join(DISTRIBUTIONS)}")
        if d == "uniform":
            if self.low is None or self.high is None:
                raise _err(f"{where} a uniform distribution needs low and high")
            lo, hi = _finite(self.low, f"{where} low"), _finite(self.high, f"{where} high")
            if not lo < hi:
                raise _err(f"{where} low = {lo:g} must be < high = {hi:g}")
        elif d == "normal":
            if self.mean is None or self.std is None:
                raise _err(f"{where} a normal distribution needs mean and std")
            _finite(self.mean, f"{where} mean")
            if not _finite(self.std, f"{where} std") > 0:
                raise _err(f"{where} std = {self.std:g} must be > 0")
        else:
            if not self.values:
                raise _err(f"{where} distribution 'values' needs a non-empty list 'values'")
            for v in self.values:
                _finite(v, f"{where} values")
        if self.points is not None and (
            isinstance(self.points, bool) or not isinstance(self.points, int) or self.points < 1
        ):
            raise _err(f"{where} points = {self.points!r} must be an integer >= 1")

    @classmethod
    def from_dict(cls, name: str, table: Mapping[str, Any]) -> Vary:
        if not isinstance(table, Mapping):
            raise _err(f"[vary.{name}] must be a table")
        allowed = {"distribution", "low", "high", "mean", "std", "values", "points"}
        unknown = sorted(set(table) - allowed)
        if unknown:
            raise _err(f"[vary.{name}] unknown key {unknown[0]!r}; allowed: {sorted(allowed)}")
        kw = dict(table)
        if "values" in kw:
            kw["values"] = tuple(kw["values"])
            kw.setdefault("distribution", "values")
        return cls(name=name, **kw)

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"distribution": self.distribution}
        for k in ("low", "high", "mean", "std", "points"):
            v = getattr(self, k)
            if v is not None:
                out[k] = v
        if self.values is not None:
            out["values"] = list(self.values)
        return out

    def from_unit(self, u: NDArray) -> NDArray[np.float64]:
        """Map points u in [0, 1) to this distribution (inverse CDF)."""
        u = np.asarray(u, dtype=float)
        if self.distribution == "uniform":
            return self.low + u * (self.high - self.low)
        if self.distribution == "normal":
            from scipy.stats import norm

            return norm.ppf(u, loc=self.mean, scale=self.std)
        vals = np.asarray(self.values, dtype=float)
        return vals[np.minimum((u * vals.size).astype(int), vals.size - 1)]

    def grid_values(self) -> NDArray[np.float64]:
        """The values of this quantity on a grid study."""
        if self.distribution == "values":
            return np.asarray(self.values, dtype=float)
        if self.distribution == "uniform":
            if self.points is None:
                raise _err(f"[vary.{self.name}] a grid needs 'points' (or a list 'values')")
            return np.linspace(self.low, self.high, self.points)
        raise _err(f"[vary.{self.name}] a normal distribution cannot be gridded; give values")

    def bounds(self) -> tuple[float, float]:
        """(low, high) of a uniform quantity (Saltelli's design and the optimiser)."""
        if self.distribution != "uniform":
            raise _err(f"[vary.{self.name}] needs a uniform distribution (low, high) here")
        return float(self.low), float(self.high)


def resolve_rig(rig: str | Mapping[str, Any], base: Path | None = None) -> dict[str, Any]:
    """The rig as its parsed TOML mapping: a preset name, a geometry TOML path (relative to
    ``base``, the study file's folder) or a mapping already. Tasks carry this mapping, so a
    worker needs neither the file nor the caller's objects."""
    if isinstance(rig, Mapping):
        return json.loads(json.dumps(rig))
    if not isinstance(rig, str):
        raise _err(f"rig = {rig!r} must be a preset name or a TOML path")
    if rig in presets():
        return read_toml(preset_path(rig))
    path = Path(rig)
    if not path.is_absolute() and base is not None:
        path = base / path
    if not path.is_file():
        raise _err(f"rig {rig!r} is neither a preset ({', '.join(presets())}) nor a file")
    return read_toml(path)


@dataclass(frozen=True)
class Study:
    """A study description (see the module docstring for the TOML form).

    Parameters
    ----------
    rig : str or mapping
        Preset name, geometry TOML path or the parsed mapping; kept as the mapping.
    task : mapping
        ``kind`` ("simulate", "track", "stability", "design") and its keys (docs/studies.md).
    vary : sequence of Vary
    samples : int
        Number of samples (grid: omitted or the grid's size; saltelli: the base N).
    seed : int
    method : "grid" | "random" | "lhs" | "sobol" | "saltelli"
    metrics : sequence of str
        The metrics to keep (default: the task's defaults).
    limits : mapping
        Pass/fail bounds: ``{metric: upper}`` or ``{metric: {"min": lo, "max": hi}}``.
    batch_size : int or None
        Samples per task (None: chosen by the runner from a timed pilot).
    """

    rig: Any
    task: Mapping[str, Any]
    vary: tuple[Vary, ...] = ()
    samples: int | None = None
    seed: int = 0
    method: str = "random"
    metrics: tuple[str, ...] = ()
    limits: Mapping[str, Any] = field(default_factory=dict)
    batch_size: int | None = None
    name: str = "study"
    t_from: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "rig", resolve_rig(self.rig))
        object.__setattr__(self, "task", dict(self.task))
        object.__setattr__(self, "vary", tuple(self.vary))
        object.__setattr__(self, "metrics", tuple(self.metrics))
        object.__setattr__(self, "limits", dict(self.limits))
        if self.method not in METHODS:
            raise _err(f"method = {self.method!r}; expected one of {', '.join(METHODS)}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise _err(f"seed = {self.seed!r} must be an integer >= 0")
        names = [v.name for v in self.vary]
        if len(set(names)) != len(names):
            raise _err(f"a quantity is varied twice: {names}")
        for n in names:
            check_name(n)
        for n, v in self.limits.items():
            if isinstance(v, Mapping):
                if not set(v) <= {"min", "max"} or not v:
                    raise _err(f"[limits] {n} = {dict(v)} must have keys min and/or max")
                for k in v:
                    _finite(v[k], f"[limits] {n}.{k}")
            else:
                _finite(v, f"[limits] {n}")
        if self.samples is not None and (
            isinstance(self.samples, bool) or not isinstance(self.samples, int) or self.samples < 1
        ):
            raise _err(f"samples = {self.samples!r} must be an integer >= 1")
        if self.method != "grid" and self.samples is None:
            raise _err(f"method {self.method!r} needs 'samples'")
        if self.method == "grid":
            size = self.size  # checks that every quantity can be gridded
            if self.samples is not None and self.samples != size:
                raise _err(f"samples = {self.samples} but the grid has {size} points")
        if self.method == "saltelli" and not self.vary:
            raise _err("method 'saltelli' needs at least one varied quantity")
        if self.batch_size is not None and (
            isinstance(self.batch_size, bool)
            or not isinstance(self.batch_size, int)
            or self.batch_size < 1
        ):
            raise _err(f"batch_size = {self.batch_size!r} must be an integer >= 1")
        check_task(self)

    # ------------------------------------------------------------------ I/O
    @classmethod
    def from_dict(
        cls, data: Mapping[str, Any], base: Path | None = None, name: str = "study"
    ) -> Study:
        """A study from its parsed TOML mapping (``base``: folder for a relative rig path)."""
        unknown = sorted(set(data) - _TOP_KEYS)
        if unknown:
            raise _err(f"unknown key {unknown[0]!r}; allowed: {sorted(_TOP_KEYS)}")
        if data.get("version") != SCHEMA_VERSION:
            raise _err(f"version = {data.get('version')!r}; this hexadyn reads version 1")
        if "rig" not in data or "task" not in data:
            raise _err("needs 'rig' and a [task] table")
        vary = data.get("vary", {})
        if not isinstance(vary, Mapping):
            raise _err("[vary] must be a table of tables")
        metrics = data.get("metrics", {})
        if not isinstance(metrics, Mapping) or not set(metrics) <= {"keep", "t_from"}:
            raise _err("[metrics] takes 'keep' (a list of metric names) and 't_from' (s)")
        return cls(
            rig=resolve_rig(data["rig"], base),
            task=data["task"],
            vary=tuple(Vary.from_dict(k, v) for k, v in vary.items()),
            samples=data.get("samples"),
            seed=data.get("seed", 0),
            method=data.get("method", "random"),
            metrics=tuple(metrics.get("keep", ())),
            limits=data.get("limits", {}),
            batch_size=data.get("batch_size"),
            name=data.get("name", name),
            t_from=metrics.get("t_from"),
        )

    def to_dict(self) -> dict[str, Any]:
        """The study as a JSON-able mapping (the rig included): what a results folder
        records, and what identifies the study when a run resumes."""
        out: dict[str, Any] = {
            "version": SCHEMA_VERSION,
            "name": self.name,
            "rig": self.rig,
            "samples": self.samples,
            "seed": self.seed,
            "method": self.method,
            "task": dict(self.task),
            "vary": {v.name: v.to_dict() for v in self.vary},
            "metrics": {"keep": list(self.metrics)},
            "limits": dict(self.limits),
        }
        if self.t_from is not None:
            out["metrics"]["t_from"] = self.t_from
        return out

    @property
    def fingerprint(self) -> str:
        """A short hash of :meth:`to_dict` (batch_size excluded)."""
        text = json.dumps(self.to_dict(), sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    # ------------------------------------------------------------------ the samples
    @property
    def names(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.vary)

    @property
    def size(self) -> int:
        """Number of samples (rows of :meth:`design`)."""
        if self.method == "grid":
            return int(np.prod([len(v.grid_values()) for v in self.vary])) if self.vary else 1
        if self.method == "saltelli":
            return int(self.samples) * (2 * len(self.vary) + 2)
        return int(self.samples)

    def salib_problem(self) -> dict[str, Any]:
        """The SALib problem of a Saltelli study (uniform bounds or normal mean/std)."""
        dists, bounds = [], []
        for v in self.vary:
            if v.distribution == "uniform":
                dists.append("unif")
                bounds.append([v.low, v.high])
            elif v.distribution == "normal":
                dists.append("norm")
                bounds.append([v.mean, v.std])
            else:
                raise _err(f"[vary.{v.name}] method 'saltelli' needs uniform or normal")
        return {"num_vars": len(self.vary), "names": list(self.names), "bounds": bounds,
                "dists": dists}  # fmt: skip

    def design(self) -> dict[str, NDArray[np.float64]]:
        """The sample table: {name: (size,) values}, the same for the same study and seed."""
        n, d = self.size, len(self.vary)
        if d == 0:
            return {}
        if self.method == "grid":
            axes = [v.grid_values() for v in self.vary]
            mesh = np.meshgrid(*axes, indexing="ij")
            return {v.name: m.reshape(-1) for v, m in zip(self.vary, mesh, strict=True)}
        if self.method == "saltelli":
            from SALib.sample import sobol as salib_sobol

            x = salib_sobol.sample(self.salib_problem(), int(self.samples), seed=self.seed)
            return {name: np.ascontiguousarray(x[:, j]) for j, name in enumerate(self.names)}
        if self.method == "random":
            rng = np.random.default_rng(self.seed)
            u = rng.random((n, d))
        else:
            from scipy.stats import qmc

            if self.method == "lhs":
                u = qmc.LatinHypercube(d, seed=self.seed).random(n)
            else:
                u = qmc.Sobol(d, scramble=True, seed=self.seed).random(n)
        return {v.name: v.from_unit(u[:, j]) for j, v in enumerate(self.vary)}


def load_study_file(path: str | Path) -> Study:
    """Read a ``study.toml``; :class:`ConfigError` naming the file and the key."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ConfigError(f"cannot read study file {str(path)!r}: {exc.strerror}") from exc
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML: {exc}") from exc
    try:
        return Study.from_dict(data, base=path.parent, name=path.stem)
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from exc
