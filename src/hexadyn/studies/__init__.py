"""Studies at scale: sweeps, Monte Carlo, sensitivity and design optimisation on Dask.

* :mod:`~hexadyn.studies.description` — :class:`Study` (``study.toml`` or Python), the sample
  designs (grid, random, Latin hypercube, Sobol, Saltelli);
* :mod:`~hexadyn.studies.tasks` and :mod:`~hexadyn.studies.metrics` — what one sample runs
  (simulate, track, stability at poses) and keeps;
* :mod:`~hexadyn.studies.runner` — :func:`run_study`: a LocalCluster, a scheduler address or
  this process; batches streamed to Parquet, resumable;
* :mod:`~hexadyn.studies.store` — the results folder, :func:`load_study`;
* :mod:`~hexadyn.studies.analysis` — summaries, failure probability, Sobol indices, plots;
* :mod:`~hexadyn.studies.optimize` — differential evolution with a Dask map.

docs/studies.md describes the file format, the metrics and the checks.
"""

from hexadyn.studies.analysis import failure_probability, sobol_indices, summary_table
from hexadyn.studies.description import Study, Vary, load_study_file
from hexadyn.studies.optimize import StudyObjective, optimize_design, optimize_study
from hexadyn.studies.runner import run_study
from hexadyn.studies.store import load_study

__all__ = [
    "Study",
    "StudyObjective",
    "Vary",
    "failure_probability",
    "load_study",
    "load_study_file",
    "optimize_design",
    "optimize_study",
    "run_study",
    "sobol_indices",
    "summary_table",
]
