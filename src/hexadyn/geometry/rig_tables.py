"""The rig-file tables and keys of schema version 2 (docs/rig.md): the home pose as angles,
a quaternion or a matrix, shared joints, the platform COM, a payload and the actuator limits.

Each reader takes the parsed TOML value and the location string of the messages
(``"rig.toml [home]"``) and returns SI values, or raises :class:`ConfigError` with one line
naming the key, the value and the limit it broke. :mod:`hexadyn.geometry.files` calls them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.errors import ConfigError, HexadynError
from hexadyn.parameters import check_realisable
from hexadyn.pose import Pose

#: two joints closer than this (m) coincide; in a version-2 file they must be declared shared
COINCIDENT = 1e-6
#: a home quaternion's norm may differ from 1 by this much (it is then normalised)
QUAT_NORM_TOL = 1e-6
#: a home matrix must be orthonormal to this (max |RᵀR − E|) with det R > 0
MATRIX_ORTHO_TOL = 1e-9

#: [actuator] keys -> unit: the limits the design analyses check (scalar or six values, > 0)
ACTUATOR_KEYS: dict[str, str] = {
    "force_max": "N",
    "speed_max": "m/s",
    "current_max": "A",
    "voltage_max": "V",
    "power_max": "W",
}

#: [payload] keys and their TOML kinds
PAYLOAD_KEYS: dict[str, str] = {"mass": "scalar", "com": "3", "inertia": "I"}


def _err(where: str, msg: str) -> ConfigError:
    return ConfigError(f"{where}: {msg}")


def home_pose(
    h: Mapping[str, Any], where: str, version: int, vector: Callable[..., NDArray]
) -> Pose:
    """The [home] pose: ``position`` (m) and at most one of ``angles_deg`` (with
    ``convention``), ``quaternion = [x, y, z, w]`` or ``matrix`` (3 rows, platform → base);
    the two last need version 2. ``vector(value, key, where, n)`` reads a list of numbers."""
    if "position" not in h:
        raise _err(where, "missing key 'position'")
    pos = vector(h["position"], "position", where, 3)
    given = [k for k in ("angles_deg", "quaternion", "matrix") if k in h]
    if len(given) > 1:
        raise _err(where, f"give one orientation, not {' and '.join(given)}")
    for k in ("quaternion", "matrix"):
        if k in h and version < 2:
            raise _err(where, f"key {k!r} needs version = 2")
    if "convention" in h and "angles_deg" not in h and given:
        raise _err(where, "key 'convention' belongs to 'angles_deg'")
    if "quaternion" in h:
        q = vector(h["quaternion"], "quaternion", where, 4)
        n = float(np.linalg.norm(q))
        if abs(n - 1.0) > QUAT_NORM_TOL:
            raise _err(
                where,
                f"key 'quaternion' = {q.tolist()} is not a unit quaternion [x, y, z, w]: "
                f"|q| = {n:.9g}, limit |1 − |q|| <= {QUAT_NORM_TOL:g}",
            )
        return Pose.from_quaternion(pos, q / n)
    if "matrix" in h:
        v = h["matrix"]
        if not isinstance(v, list) or len(v) != 3:
            raise _err(where, "key 'matrix' must be three rows of three numbers")
        R = np.array([vector(r, f"matrix[{i}]", where, 3) for i, r in enumerate(v)])
        dev = float(np.abs(R.T @ R - np.eye(3)).max())
        if dev > MATRIX_ORTHO_TOL or np.linalg.det(R) <= 0.0:
            raise _err(
                where,
                f"key 'matrix' is not a rotation: max |RᵀR − E| = {dev:.3g} (limit "
                f"{MATRIX_ORTHO_TOL:g}), det R = {np.linalg.det(R):.9g} (must be +1)",
            )
        return Pose.from_matrix(pos, R)
    ang = vector(h.get("angles_deg", [0.0, 0.0, 0.0]), "angles_deg", where, 3)
    conv = h.get("convention", "xyz")
    if conv not in ("xyz", "paper", "zyx"):
        raise _err(where, f"key 'convention' = {conv!r}; expected 'xyz', 'paper' or 'zyx'")
    return Pose.from_angles(pos, ang, conv, degrees=True)


def _groups(v: Any, key: str, where: str) -> list[list[int]]:
    """Lists of 1-based leg numbers, each group of two or more distinct legs."""
    ok = isinstance(v, list) and all(
        isinstance(g, list) and len(g) >= 2 and all(isinstance(i, int) for i in g) for g in v
    )
    if not ok:
        raise _err(where, f"key {key!r} must be a list of leg groups, e.g. [[1, 6], [2, 3]]")
    seen: set[int] = set()
    for g in v:
        for i in g:
            if isinstance(i, bool) or not 1 <= i <= 6:
                raise _err(where, f"key {key!r}: leg {i!r} is not a leg number 1 … 6")
            if i in seen:
                raise _err(where, f"key {key!r}: leg {i} appears in two groups")
            seen.add(i)
    return v


def check_shared_joints(
    points: NDArray[np.float64], groups: list[list[int]] | None, side: str, where: str
) -> None:
    """Joints of ``side`` ("base" or "platform") that coincide (closer than
    :data:`COINCIDENT`) must be declared in ``shared_<side>_joints`` and the declared ones
    must coincide."""
    key = f"shared_{side}_joints"
    groups = [] if groups is None else _groups(groups, key, where)
    group_of = {i - 1: k for k, g in enumerate(groups) for i in g}
    for g in groups:
        for i in g[1:]:
            d = float(np.linalg.norm(points[i - 1] - points[g[0] - 1]))
            if d >= COINCIDENT:
                raise _err(
                    where,
                    f"{key}: the {side} joints of legs {g[0]} and {i} are {d:.6g} m apart, "
                    f"not shared (limit < {COINCIDENT:g} m)",
                )
    for i in range(6):
        for j in range(i + 1, 6):
            d = float(np.linalg.norm(points[i] - points[j]))
            same = i in group_of and group_of.get(j) == group_of[i]
            if d < COINCIDENT and not same:
                raise _err(
                    where,
                    f"the {side} joints of legs {i + 1} and {j + 1} coincide ({d:.3g} m apart, "
                    f"limit >= {COINCIDENT:g} m): declare them in {key} = [[{i + 1}, {j + 1}], …] "
                    "if they are one shared joint",
                )


def actuator_limits(
    table: Mapping[str, Any], where: str, scalar_or_six: Callable[..., Any]
) -> dict[str, NDArray[np.float64]]:
    """The [actuator] limits as (6,) arrays, SI (:data:`ACTUATOR_KEYS`), each > 0."""
    out = {}
    for k, v in table.items():
        if k not in ACTUATOR_KEYS:
            raise _err(where, f"unknown key {k!r} (allowed: {', '.join(ACTUATOR_KEYS)})")
        a = np.array(np.broadcast_to(scalar_or_six(v, k, where), (6,)), dtype=float)
        if np.any(a <= 0.0):
            i = int(np.argmin(a))
            raise _err(where, f"key {k!r} = {a[i]:g} {ACTUATOR_KEYS[k]} (leg {i + 1}) must be > 0")
        a.setflags(write=False)
        out[k] = a
    return out


def payload_values(values: Mapping[str, Any], where: str) -> dict[str, Any]:
    """The [payload] table (mass kg ≥ 0, com (3,) m, inertia about its COM (3, 3) kg m²,
    default 0), checked as :class:`hexadyn.Payload` checks it."""
    if "mass" not in values or "com" not in values:
        raise _err(where, "needs 'mass' (kg) and 'com' ([x, y, z] m, platform frame)")
    m = float(values["mass"])
    if not 0.0 <= m <= 1e5:
        raise _err(where, f"key 'mass' = {m:g} kg is outside [0, 100000] kg")
    inertia = np.asarray(values.get("inertia", np.zeros((3, 3))), dtype=float)
    try:
        inertia = check_realisable("payload inertia", inertia, semidefinite=True)
    except HexadynError as exc:
        raise ConfigError(f"{where}: {exc}") from exc
    return {"mass": m, "com": np.asarray(values["com"], dtype=float), "inertia": inertia}
