"""Design optimisation on Dask: scipy's ``differential_evolution`` with the cluster as its map.

:func:`optimize_design` minimises any picklable objective ``f(x) -> float`` over box bounds;
each generation's population is evaluated on the cluster through :class:`DaskMap` (the
``workers=`` map of ``differential_evolution``, with ``updating="deferred"``), a chunk of
candidates per task. :class:`StudyObjective` turns a study (its task, its varied quantities
with uniform bounds, its ``[limits]``) into such an objective: one sample per call, the chosen
metric (maximised or minimised), and a penalty above every feasible value where a limit is
broken or the run fails, graded by how far the limits are broken so that the search is led
back to the feasible set.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from hexadyn.errors import ConfigError
from hexadyn.studies.description import Study
from hexadyn.studies.runner import cluster
from hexadyn.studies.tasks import run_batch, spec_of, task_for

__all__ = ["PENALTY", "DaskMap", "StudyObjective", "optimize_design", "optimize_study"]

#: the objective value of an infeasible or failed candidate starts here (above any feasible
#: value of a normalised objective); the relative limit violation is added to it
PENALTY = 1e6


def _apply_chunk(func: Callable[[Any], float], chunk: Sequence[Any]) -> list[float]:
    return [func(x) for x in chunk]


class DaskMap:
    """A ``map(func, iterable)`` on a Dask client: the iterable split into ``chunks_per_worker``
    chunks per worker, one task each, results in order (``differential_evolution``'s
    ``workers=``)."""

    def __init__(self, client: Any, chunks_per_worker: int = 2) -> None:
        self.client = client
        self.chunks_per_worker = int(chunks_per_worker)

    def __call__(self, func: Callable[[Any], float], iterable: Any) -> list[float]:
        items = list(iterable)
        if not items:
            return []
        workers = max(1, len(self.client.scheduler_info().get("workers", {})))
        k = min(len(items), workers * self.chunks_per_worker)
        chunks = [list(c) for c in np.array_split(np.arange(len(items)), k)]
        futures = [
            self.client.submit(_apply_chunk, func, [items[i] for i in c], pure=False)
            for c in chunks
        ]
        out: list[float] = []
        for part in self.client.gather(futures):
            out.extend(part)
        return out


class StudyObjective:
    """The objective of a study's task for ``differential_evolution``: ``f(x)`` runs one
    sample with the varied quantities set to ``x`` (in the study's [vary] order).

    Returns −metric (``sense="max"``) or metric (``"min"``) when the run ended "ok" and every
    limit holds; else :data:`PENALTY` + the summed relative violation of the limits (+1 for a
    failed run).
    """

    def __init__(self, study: Study, metric: str, sense: str = "max") -> None:
        if sense not in ("max", "min"):
            raise ConfigError(f"sense = {sense!r}; expected 'max' or 'min'")
        self.spec = spec_of(study)
        task = task_for(self.spec)
        if metric not in task.metrics:
            raise ConfigError(
                f"objective {metric!r} is not a metric of a {task.kind} task; "
                f"available: {', '.join(task.metrics)}"
            )
        if metric not in task.keep:
            raise ConfigError(f"objective {metric!r} must be kept: add it to [metrics] keep")
        for name in study.limits:
            if name not in task.keep:
                raise ConfigError(f"limited metric {name!r} must be kept: add it to keep")
        self.names = study.names
        self.bounds = [v.bounds() for v in study.vary]
        self.metric, self.sense = metric, sense
        self.limits = dict(study.limits)

    def evaluate(self, x: Sequence[float]) -> dict[str, Any]:
        """The sample's row (varied values, kept metrics, passed, status, message)."""
        cols = {n: np.asarray([float(v)]) for n, v in zip(self.names, x, strict=True)}
        row = run_batch(self.spec, np.zeros(1, dtype=np.int64), cols)
        return {k: v[0] for k, v in row.items()}

    def violation(self, row: dict[str, Any]) -> float:
        """Summed relative violation of the limits (0 when all hold)."""
        total = 0.0
        for name, lim in self.limits.items():
            v = float(row[name])
            lo, hi = (lim.get("min"), lim.get("max")) if isinstance(lim, dict) else (None, lim)
            if not math.isfinite(v):
                total += 1.0
                continue
            for bound, sign in ((lo, -1.0), (hi, 1.0)):
                if bound is not None and sign * (v - bound) > 0:
                    total += abs(v - bound) / max(abs(bound), 1e-12)
        return total

    def __call__(self, x: Sequence[float]) -> float:
        row = self.evaluate(x)
        bad = self.violation(row) + (0.0 if row["status"] == "ok" else 1.0)
        value = float(row[self.metric])
        if bad > 0 or not math.isfinite(value):
            return PENALTY + bad
        return -value if self.sense == "max" else value


def optimize_design(
    objective: Callable[[Any], float],
    bounds: Sequence[tuple[float, float]],
    *,
    client: Any = None,
    workers: int | None = None,
    seed: int = 0,
    maxiter: int = 30,
    popsize: int = 10,
    tol: float = 0.01,
    **options: Any,
):
    """Minimise ``objective`` over ``bounds`` by ``scipy.optimize.differential_evolution``,
    the population evaluated on Dask.

    Parameters
    ----------
    objective : picklable callable x -> float
        A module-level function, a ``functools.partial`` of one, or a :class:`StudyObjective`.
    bounds : sequence of (low, high)
    client, workers
        As :func:`~hexadyn.studies.runner.run_study`: a client or scheduler address;
        otherwise ``DASK_SCHEDULER_ADDRESS``, a LocalCluster of ``workers`` processes, or
        (``workers == 1``) this process.
    seed, maxiter, popsize, tol, **options
        Passed to ``differential_evolution`` (``polish`` defaults to False: the penalty is
        not smooth).

    Returns
    -------
    scipy.optimize.OptimizeResult
    """
    from scipy.optimize import differential_evolution

    options.setdefault("polish", False)
    with cluster(client, workers, lambda text: None) as c:
        return differential_evolution(
            objective, bounds, seed=seed, maxiter=maxiter, popsize=popsize, tol=tol,
            updating="deferred", workers=1 if c is None else DaskMap(c), **options,
        )  # fmt: skip


def optimize_study(study: Study, metric: str, sense: str = "max", **options: Any):
    """:func:`optimize_design` of a :class:`StudyObjective` over the study's uniform bounds;
    the result gets ``best`` ({name: value}) and ``row`` (the best sample's metrics)."""
    obj = StudyObjective(study, metric, sense)
    res = optimize_design(obj, obj.bounds, **options)
    res.best = dict(zip(obj.names, map(float, res.x), strict=True))
    res.row = obj.evaluate(res.x)
    return res
