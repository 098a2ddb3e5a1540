"""Helpers shared by the CLI commands."""

from __future__ import annotations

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
