"""Helpers shared by the CLI commands."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Iterable
from pathlib import Path

from hexadyn.errors import ConfigError, GeometryError
from hexadyn.geometry.platform import Platform
from hexadyn.geometry.presets import preset, presets


def load_platform_arg(spec: str) -> Platform:
    """A preset name or a path to a TOML geometry file."""
    if spec in presets():
        return preset(spec)
    path = Path(spec)
    if path.suffix == ".toml" or path.exists():
        return Platform.from_toml(path)
    raise ConfigError(
        f"unknown preset or file {spec!r}; presets: {', '.join(presets())}; or give a .toml path"
    )


def add_progress_arguments(parser: argparse.ArgumentParser) -> None:
    """``--quiet`` / ``--no-progress`` (the same flag) of every command with a progress bar."""
    parser.add_argument(
        "--quiet",
        "--no-progress",
        dest="no_progress",
        action="store_true",
        help="no progress bar (there is none either when stderr is not a terminal)",
    )


def show_progress(args: argparse.Namespace) -> bool:
    """Whether to draw progress bars: stderr is a terminal and neither ``--quiet`` nor
    ``--no-progress`` was given (pipes, logs and tests get no bar)."""
    if getattr(args, "no_progress", False):
        return False
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):  # a closed or replaced stderr
        return False


def add_force_argument(parser: argparse.ArgumentParser) -> None:
    """The ``--force`` flag of every command that writes files."""
    parser.add_argument("--force", action="store_true", help="overwrite existing output files")


def _same_file(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return a.resolve() == b.resolve()


def check_outputs(
    outputs: Iterable[str | Path], *, force: bool, inputs: Iterable[str | Path | None] = ()
) -> None:
    """Refuse to write over an input file, or over an existing file unless ``force``.

    Run before any work, so that a refused command costs nothing. The files themselves are
    then written atomically (:mod:`hexadyn.output_files`).

    Raises
    ------
    ConfigError
        An output is one of the ``inputs``, is an existing folder, or exists and ``force``
        is False; the message names the file (and ``--force``).
    """
    ins = [Path(p) for p in inputs if p is not None]
    for out in map(Path, outputs):
        for src in ins:
            if _same_file(out, src):
                raise ConfigError(
                    f"output {str(out)!r} is the input file; write the output elsewhere"
                )
        if out.is_dir():
            raise ConfigError(f"output {str(out)!r} is a folder; give a file name")
        if out.exists() and not force:
            raise ConfigError(f"output {str(out)!r} exists; pass --force to overwrite it")


def require_ups_legs(plat: Platform, command: str) -> None:
    """Refuse a platform the bond-graph model cannot take, saying which commands can.

    ``hexadyn simulate``, ``eig`` and ``verify`` run :class:`~hexadyn.BondGraphModel`, which
    models extensible (UPS) legs; a 3-2-1 (PSS) platform such as ``liu2012`` is served by
    ``hexadyn track`` (closed-loop tracking) and ``hexadyn ik/fk/info``.

    Raises
    ------
    GeometryError
        The platform's legs are not UPS legs.
    """
    from hexadyn.legs import UPSLegs

    if isinstance(plat.legs, UPSLegs):
        return
    raise GeometryError(
        f"hexadyn {command} needs extensible (UPS) legs (the bond-graph model); "
        f"{plat.name} has {plat.legs.describe()}. For this platform use "
        f"`hexadyn track {plat.name}` (closed-loop tracking) or "
        f"`hexadyn ik/fk/info {plat.name}`"
    )
