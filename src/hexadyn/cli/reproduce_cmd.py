"""``hexadyn reproduce``: the main job (what ``make demo`` runs).

Runs every section of :data:`hexadyn.report.document.REPORT_SECTIONS` (the holding voltage,
Table 1, the papers' four voltage scenarios on ``yildiz2012`` and ``yildiz2012_damped``), writes
``<out>/index.md`` with every figure and the paper-versus-hexadyn tables, and prints the
tables.
"""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("reproduce", help="reproduce the papers' results into a report folder")
    p.add_argument("--out", default="report", help="report folder (default: report)")
    p.add_argument("--quiet", action="store_true", help="print only where the report went")
    p.set_defaults(func=_reproduce)


def _reproduce(args) -> int:
    import matplotlib

    matplotlib.use("Agg")  # the report only writes files
    from hexadyn.report.document import reproduce

    index = reproduce(args.out, echo=None if args.quiet else print)
    print(f"\nreport written to {index}")
    return 0
