"""Helpers shared by the CLI commands."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..errors import ConfigError
from ..geometry import Platform
from ..presets import preset, presets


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


def read_csv_columns(path: str, columns: list[str]) -> np.ndarray:
    """Read named numeric columns of a CSV file into an (N, len(columns)) array."""
    p = Path(path)
    try:
        with p.open(newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            header = reader.fieldnames or []
            missing = [c for c in columns if c not in header]
            if missing:
                raise ConfigError(
                    f"{path}: missing column(s) {', '.join(missing)} (header: {', '.join(header)})"
                )
            rows = []
            for k, row in enumerate(reader, start=2):
                try:
                    rows.append([float(row[c]) for c in columns])
                except (TypeError, ValueError) as exc:
                    raise ConfigError(f"{path}, line {k}: not a number ({exc})") from exc
    except OSError as exc:
        raise ConfigError(f"cannot read {path!r}: {exc.strerror}") from exc
    if not rows:
        raise ConfigError(f"{path}: no data rows")
    a = np.array(rows)
    if not np.all(np.isfinite(a)):
        raise ConfigError(f"{path}: non-finite values")
    return a


def write_csv(path: str, header: list[str], rows: np.ndarray) -> None:
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for r in rows:
            w.writerow([f"{v:.12g}" for v in r])
