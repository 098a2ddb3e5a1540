"""The ``hexadyn`` command line: argument parsing and one-line errors; no physics here.

Each sub-command lives in a module of this package that defines ``register(subparsers)``;
:data:`COMMAND_MODULES` lists them. Errors are printed as one line and exit with code 2
(``--traceback`` shows the Python traceback for bug reports).
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from collections.abc import Sequence

from hexadyn.errors import HexadynError

#: sub-command modules, in help order; each has ``register(subparsers)``
COMMAND_MODULES = [
    "hexadyn.cli.geometry_cmds",
    "hexadyn.cli.reproduce_cmd",
    "hexadyn.cli.simulate_cmd",
    "hexadyn.cli.track_cmd",
    "hexadyn.cli.eig_cmd",
    "hexadyn.cli.bondgraph_cmd",
    "hexadyn.cli.verify_cmd",
    "hexadyn.cli.show_cmd",
    "hexadyn.cli.animate_cmd",
    "hexadyn.cli.study_cmd",
    "hexadyn.cli.new_rig_cmd",
    "hexadyn.cli.design_cmd",
]


#: an argument that starts as a negative number does (``-1e-10``, ``-.5``, ``-0.01,0,0.4``,
#: ``-inf``): a value, never an option (no hexadyn option starts so). argparse's own pattern,
#: ``-\d+|-\d*\.\d+``, takes ``--atol -1e-10`` for an option; a value that is no
#: number after all is then named by the option's own check ("invalid float value: '-1x'")
NEGATIVE_NUMBER = re.compile(r"^-(\d|\.\d|inf|nan)", re.IGNORECASE)


class _Parser(argparse.ArgumentParser):
    """argparse with one-line usage errors (exit 2) and negative numbers, exponents
    included, read as values (``--atol -1e-10``, ``--pose 0 0 0.4 -1e-3 0 0``)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def error(self, message: str):  # argparse's own usage errors: one line, exit 2
        self.exit(2, f"hexadyn: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="hexadyn",
        description="Dynamics of Stewart-Gough platforms and six-legged parallel mechanisms.",
    )
    parser.add_argument("--traceback", action="store_true", help="show tracebacks on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def _describe(exc: BaseException) -> str:
    """One line for an OS or value error: ``'path': No such file or directory`` rather than
    ``[Errno 2] No such file or directory: 'path'``."""
    if isinstance(exc, OSError) and exc.strerror:
        name = exc.filename if exc.filename is not None else ""
        return f"{name!r}: {exc.strerror}" if name != "" else exc.strerror
    return str(exc)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``hexadyn`` script; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except HexadynError as exc:
        if args.traceback:
            raise
        print(f"hexadyn: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # ``hexadyn ... | head``: the reader left; stop quietly
        import os

        try:  # no "Exception ignored ... BrokenPipeError" when Python flushes at exit
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError):  # stdout without a file descriptor (tests)
            pass
        return 141
    except (OSError, ValueError) as exc:
        if args.traceback:
            raise
        print(f"hexadyn: error: {_describe(exc)}", file=sys.stderr)
        return 2
    except MemoryError as exc:  # a request too large for this machine (duration, grid size)
        if args.traceback:
            raise
        print(
            f"hexadyn: error: out of memory ({exc}); ask for fewer samples or grid points "
            "(--duration, --dt, --grid)",
            file=sys.stderr,
        )
        return 2
    except KeyboardInterrupt:
        print("hexadyn: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # a bug: still one line, with a hint
        if args.traceback:
            raise
        print(
            f"hexadyn: internal error: {type(exc).__name__}: {exc} (rerun with --traceback)",
            file=sys.stderr,
        )
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
