"""``hexadyn study FILE --out DIR``: run a study (sweep, Monte Carlo, sensitivity) on Dask.

::

    hexadyn study study.toml --out results/ [--workers N] [--scheduler ADDRESS] [--force]

No address: a LocalCluster with one process per core (``--workers 1``: in this process);
``--scheduler tcp://host:8786`` (or ``DASK_SCHEDULER_ADDRESS``): that cluster. Rerunning the
same command on the same ``--out`` resumes (docs/studies.md). Prints a summary table of the
kept metrics at the end; ``--no-progress`` hides the progress bar.
"""

from __future__ import annotations

import argparse

from hexadyn.cli.common import add_force_argument, add_progress_arguments, show_progress
from hexadyn.errors import ConfigError
from hexadyn.studies.analysis import summary_table
from hexadyn.studies.runner import run_study


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "study",
        help="run a study file on Dask (Parquet results, resumable)",
        description=__doc__.split("\n\n")[0],
    )
    p.add_argument("file", help="study.toml")
    p.add_argument("--out", required=True, help="results folder (study.json + batches/)")
    p.add_argument("--workers", type=int, default=None, help="LocalCluster processes (1: none)")
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="an existing Dask scheduler, e.g. tcp://host:8786 (default: "
        "DASK_SCHEDULER_ADDRESS, else a LocalCluster)",
    )
    add_progress_arguments(p)
    add_force_argument(p)
    p.set_defaults(func=_study)


def _study(args) -> int:
    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers {args.workers} must be >= 1")
    if args.workers is not None and args.scheduler:
        raise ConfigError("--workers starts a LocalCluster; it has no effect with --scheduler")
    df = run_study(
        args.file,
        args.scheduler,
        out=args.out,
        workers=args.workers,
        progress=show_progress(args),
        force=args.force,
    )
    print(f"hexadyn study {args.file}: {len(df)} samples -> {args.out}")
    print(summary_table(df))
    return 0
