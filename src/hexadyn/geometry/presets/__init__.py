"""Named presets: TOML files shipped beside this module.

``hd.presets()`` lists them; ``hd.preset(name)`` loads one as a :class:`~hexadyn.Platform`.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

from hexadyn.errors import ConfigError
from hexadyn.geometry.platform import Platform

_DIR = Path(__file__).parent


def presets() -> list[str]:
    """Names of the shipped presets, sorted."""
    return sorted(p.stem for p in _DIR.glob("*.toml"))


def preset_path(name: str) -> Path:
    """Path of a preset's TOML file; :class:`ConfigError` for an unknown name."""
    path = _DIR / f"{name}.toml"
    if not isinstance(name, str) or not path.is_file():
        raise ConfigError(f"unknown preset {name!r}; available: {', '.join(presets())}")
    return path


@cache
def _load(name: str) -> Platform:
    return Platform.from_toml(preset_path(name))


def preset(name: str) -> Platform:
    """The preset platform ``name`` (e.g. ``"yildiz2012"``), a :class:`~hexadyn.Platform`.

    Examples
    --------
    >>> import hexadyn as hd
    >>> hd.preset("yildiz2012").inverse_kinematics(hd.preset("yildiz2012").home).lengths.round(5)
    array([0.39658, 0.39658, 0.39658, 0.39658, 0.39658, 0.39658])
    """
    return _load(name)
