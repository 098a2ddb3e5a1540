"""The identified values written into a copy of the user's rig file (docs/identification.md).

The file is parsed by :mod:`tomlkit`, which keeps comments, key order, nested and inline
tables and the number formats; only the keys of the estimated parameters change:

* ``[model]``: m_p, m_u, I_b, m_g, c_g, R_L, R_theta, La, Ra, Kt, and I_P (three principal
  values where the file had three and the fitted I_P is diagonal, else the 3 × 3 matrix);
* ``[geometry] com`` for c_x, c_y, c_z (the platform's COM needs ``version = 2``: a version 1
  file is raised to 2, with the ``shared_base_joints`` / ``shared_platform_joints`` that
  version 1 implies for coincident joints declared);
* ``[two_body_legs]`` for the :class:`hexadyn.TwoBodyLegs` names.

A key the file does not have is added to its table (the table too, where it is missing).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import tomlkit

from hexadyn.dynamics.regressor import INERTIA_ENTRIES
from hexadyn.dynamics.two_body import PARAMETER_NAMES as TWO_BODY_NAMES
from hexadyn.errors import ConfigError
from hexadyn.geometry.rig_tables import COINCIDENT
from hexadyn.identification.parameters import COM_NAMES

__all__ = ["updated_rig_text"]

_MODEL_SCALARS = ("m_p", "m_u", "I_b", "m_g", "c_g", "R_L", "R_theta", "La", "Ra", "Kt")


def _table(doc, name: str):
    if name not in doc:
        doc[name] = tomlkit.table()
    tab = doc[name]
    if not isinstance(tab, dict):
        raise ConfigError(f"[{name}] of the rig file is not a table")
    return tab


def _set(tab, key: str, value) -> None:
    """Replace ``tab[key]`` keeping its trailing comment."""
    old = tab.get(key)
    item = tomlkit.item(value)
    if old is not None and hasattr(old, "trivia") and old.trivia.comment:
        item.comment(old.trivia.comment.lstrip("# ").rstrip())
    tab[key] = item


def _finite(name: str, v: float) -> float:
    v = float(v)
    if not np.isfinite(v):
        raise ConfigError(f"the estimate of {name} is {v}: not written to the rig file")
    return v


def _coincident(points: np.ndarray) -> list[list[int]]:
    """Groups of legs (1-based) whose joints coincide (:data:`COINCIDENT`)."""
    groups: list[list[int]] = []
    for i in range(points.shape[0]):
        for g in groups:
            if np.linalg.norm(points[i] - points[g[0] - 1]) < COINCIDENT:
                g.append(i + 1)
                break
        else:
            groups.append([i + 1])
    return [g for g in groups if len(g) > 1]


def updated_rig_text(source: str | Path, names: list[str], model) -> str:
    """The text of the rig file ``source`` with the values of ``names`` taken from ``model``
    (module docstring).

    Raises
    ------
    ConfigError
        The file cannot be read or is not TOML; a non-finite value.
    """
    path = Path(source)
    try:
        doc = tomlkit.parse(path.read_text(encoding="utf-8-sig"))
    except OSError as exc:
        raise ConfigError(f"cannot read rig file {str(path)!r}: {exc.strerror}") from exc
    except tomlkit.exceptions.ParseError as exc:
        raise ConfigError(f"{path}: not valid TOML: {exc}") from exc
    p = model.params
    for n in names:
        if n in _MODEL_SCALARS:
            _set(_table(doc, "model"), n, _finite(n, getattr(p, n)))
    if any(n in INERTIA_ENTRIES for n in names):
        tab = _table(doc, "model")
        Ip = np.array(p.I_P, dtype=float)
        for n in INERTIA_ENTRIES:
            _finite(n, Ip.reshape(9)[INERTIA_ENTRIES[n][0]])
        old = tab.get("I_P")
        three = old is not None and len(old) == 3 and not isinstance(old[0], list)
        diagonal = np.array_equal(Ip, np.diag(np.diag(Ip)))
        value = (
            [float(v) for v in np.diag(Ip)]
            if three and diagonal
            else [[float(v) for v in row] for row in Ip]
        )
        _set(tab, "I_P", value)
    if any(n in COM_NAMES for n in names):
        com = [_finite("com", v) for v in model.platform.com]
        geo = _table(doc, "geometry")
        if int(doc.get("version", 1)) < 2:
            doc["version"] = 2
            plat = model.platform
            for side, pts in (("base", plat.base_points), ("platform", plat.platform_points)):
                groups = _coincident(np.asarray(pts, dtype=float))
                if groups and f"shared_{side}_joints" not in geo:
                    geo[f"shared_{side}_joints"] = groups  # implicit in version 1
        _set(geo, "com", com)
    legs = [n for n in names if n in TWO_BODY_NAMES]
    if legs:
        par = model.legs.parameters()
        tab = _table(doc, "two_body_legs")
        for n in legs:
            v = np.asarray(par[n], dtype=float)
            _set(tab, n, _finite(n, v[0]) if np.ptp(v) == 0 else [float(x) for x in v])
    return tomlkit.dumps(doc)
