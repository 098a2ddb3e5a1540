"""TOML geometry files (schema version 2; version 1 still read): read, validate every key,
return the keyword arguments of :meth:`hexadyn.Platform.from_points` (which
:meth:`hexadyn.Platform.from_toml` builds the platform from). docs/rig.md lists every key
with its unit, default and the equations it enters; the version-2 keys and tables are
read by :mod:`hexadyn.geometry.rig_tables`.

Schema (units in the key names or stated; angles in degrees where a person types them;
"v2": needs version = 2)::

    version = 2                       # required, integer schema version (1 or 2)
    name = "my-rig"                   # optional
    description = "..."               # optional

    [geometry]                        # required
    legs = "ups"                      # "ups" (extensible legs, default) or "pss"
    # either explicit joint points, metres:
    base_points = [[x, y, z], ...]    # six base joints b_i, base frame
    platform_points = [[x, y, z], ...]# six platform joints p_i, platform frame (origin at COM)
    # or the radial description of [Y08] Fig. 1:
    base_radius = 0.175               # m
    platform_radius = 0.150           # m
    base_angles_deg = [...]           # six angles Λ_i from x_B, or instead:
    base_pair_centres_deg = [0, 120, 240]
    base_pair_chord = 0.040           # m, distance between the two joints of a pair
    platform_angles_deg = [...]       # six angles λ_i (repeat an angle for a shared joint)
    #   (or platform_pair_centres_deg + platform_pair_chord)
    base_z = 0.032                    # m, height of the base joints in {B}
    platform_z = 0.0                  # m, height of the platform joints in {P}
    com = [0.0, 0.0, 0.02]            # v2: m, platform COM in the platform frame
    shared_platform_joints = [[1, 6], [2, 3], [4, 5]]   # v2: legs meeting in one joint
    shared_base_joints = [...]        # v2: likewise (coincident joints must be declared)
    # PSS legs only:
    axes = [[1, 0, 0], ...]           # drive axes e_i, base frame
    rod_length = 0.30                 # m, scalar or six values

    [stroke]                          # optional: inclusive actuator range, m
    min = 0.350                       # scalar or six values
    max = 0.450

    [home]                            # optional
    position = [0.0, 0.0, 0.400]      # m
    angles_deg = [0.0, 0.0, 0.0]      # optional, default zero
    convention = "xyz"                # "xyz" (default), "paper" or "zyx"
    # v2, instead of angles_deg: quaternion = [x, y, z, w] or matrix = [[...], [...], [...]]

    [limits]                          # optional joint-angle limits, degrees from the joint axis
    base_joint_deg = 45.0
    platform_joint_deg = 45.0

    [model]                           # optional dynamic parameters (SI), see BondGraphModel
    m_p = 1.387                       # keys: see MODEL_KEYS (docs/model.md)
    gravity = [0.0, 0.0, -9.81]       # v2: m/s^2, base frame (or the scalar g)

    [actuator]                        # v2: force_max N, speed_max m/s, current_max A,
    force_max = 100.0                 #     voltage_max V; scalar or six values, > 0

    [payload]                         # v2: mass kg, com m (platform frame), inertia kg m^2
    mass = 0.5
    com = [0.0, 0.0, 0.05]

Unknown, missing or mistyped keys raise :class:`~hexadyn.errors.ConfigError` naming the file,
the table and the key; [model] values are range-checked (:func:`hexadyn.parameters.check_values`).
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from hexadyn.actuators.tables import TOML_KINDS as ACTUATOR_TOML_KINDS
from hexadyn.errors import ConfigError, HexadynError
from hexadyn.geometry import rig_tables
from hexadyn.legs import PSSLegs, UPSLegs
from hexadyn.parameters import PARAM_NAMES, TWO_BODY_RANGES, check_two_body_range, check_values
from hexadyn.parameters import TOML_KINDS as _TWO_BODY_TOML_KINDS

SCHEMA_VERSION = 2
#: the schema versions this reader accepts (version 1 files are still read)
SCHEMA_VERSIONS = (1, 2)

_NUM = (int, float)

#: keys of the optional [model] section (:data:`hexadyn.parameters.PARAM_NAMES`) and their
#: shape: "scalar" or "I" (3 principal values or a 3×3 matrix); ranges are checked on load
#: (:func:`hexadyn.parameters.check_values`).
MODEL_KEYS: dict[str, str] = {
    k: "I" if k == "I_P" else "3" if k == "gravity" else "scalar" for k in PARAM_NAMES
}
#: keys that need ``version = 2``, by table
V2_KEYS: dict[str, set[str]] = {
    "geometry": {"com", "shared_base_joints", "shared_platform_joints"},
    "model": {"gravity"},
    "rigid_body": {"gravity"},
}
#: tables that need ``version = 2``
V2_TABLES = {"actuator", "payload"}

#: further optional sections other layers may register: name -> {key: kind}; a kind is
#: "scalar", "scalar6" (scalar or six values), "2", "3" (vectors), "table" (a table of
#: numbers), "str", "bool", "I" or "points6"
EXTRA_SECTIONS: dict[str, dict[str, str]] = {
    # rigid-platform model of the 3-2-1 PSS platform (hexadyn.dynamics.orthogonal.model,
    # docs/orthogonal.md):
    # mass M (kg), principal central inertia (kg m², 3 values or 3×3), gravity g (m/s²) or
    # the gravity vector (m/s², base frame, version 2)
    "rigid_body": {"mass": "scalar", "inertia": "I", "g": "scalar", "gravity": "3"},
    # two-body UPS legs (hexadyn.TwoBodyLegs, docs/two-body-leg.md): SI, scalar or six values;
    # BondGraphModel(platform) then uses these legs instead of the papers' ones
    # (key list: hexadyn.parameters, shared with TwoBodyLegs.from_table)
    "two_body_legs": dict(_TWO_BODY_TOML_KINDS),
}

_TOP = {
    "version",
    "name",
    "description",
    "geometry",
    "stroke",
    "home",
    "limits",
    "model",
    "actuator",
    "payload",
}
_GEOM = {
    "legs",
    "base_points",
    "platform_points",
    "base_radius",
    "platform_radius",
    "base_angles_deg",
    "platform_angles_deg",
    "base_pair_centres_deg",
    "base_pair_chord",
    "platform_pair_centres_deg",
    "platform_pair_chord",
    "base_z",
    "platform_z",
    "axes",
    "rod_length",
    "com",
    "shared_base_joints",
    "shared_platform_joints",
}


def _err(where: str, msg: str) -> ConfigError:
    return ConfigError(f"{where}: {msg}")


def _check_keys(table: Mapping, allowed: set[str], where: str) -> None:
    for k in table:
        if k not in allowed:
            raise _err(where, f"unknown key {k!r} (allowed: {', '.join(sorted(allowed))})")


#: the largest integer a TOML number may be: beyond 2**53 an integer has no exact float
MAX_EXACT_INT = 2**53


def _short(v: Any, n: int = 60) -> str:
    """``repr(v)``, cut to ``n`` characters (a deeply nested value stays one short line)."""
    text = repr(v)
    return text if len(text) <= n else text[: n - 1] + "…"


def _number(v: Any, key: str, where: str) -> float:
    if isinstance(v, bool) or not isinstance(v, _NUM):
        raise _err(where, f"key {key!r} must be a number, got {type(v).__name__} {_short(v)}")
    if isinstance(v, int) and abs(v) > MAX_EXACT_INT:
        raise _err(
            where,
            f"key {key!r} = {_short(v)} is an integer beyond ±2**53 = ±{MAX_EXACT_INT}, which "
            "a float cannot hold exactly; write it as a float (e.g. 1e20) if it is meant",
        )
    if not np.isfinite(v):
        raise _err(where, f"key {key!r} must be finite, got {v!r}")
    return float(v)


def _vector(v: Any, key: str, where: str, n: int | None = None) -> np.ndarray:
    if not isinstance(v, list):
        raise _err(where, f"key {key!r} must be a list of numbers, got {type(v).__name__}")
    vals = [_number(x, f"{key}[{i}]", where) for i, x in enumerate(v)]
    if n is not None and len(vals) != n:
        raise _err(where, f"key {key!r} must have {n} entries, got {len(vals)}")
    return np.array(vals)


def _scalar_or_six(v: Any, key: str, where: str) -> np.ndarray | float:
    if isinstance(v, list):
        return _vector(v, key, where, 6)
    return _number(v, key, where)


def _points6(v: Any, key: str, where: str) -> np.ndarray:
    if not isinstance(v, list) or len(v) != 6:
        raise _err(where, f"key {key!r} must be a list of six [x, y, z] points (m)")
    return np.array([_vector(row, f"{key}[{i}]", where, 3) for i, row in enumerate(v)])


def _matrix_or_diag(v: Any, key: str, where: str) -> np.ndarray:
    if isinstance(v, list) and v and all(isinstance(r, list) for r in v):
        if len(v) != 3:
            raise _err(where, f"key {key!r} must be 3 numbers or a 3×3 matrix")
        return np.array([_vector(r, f"{key}[{i}]", where, 3) for i, r in enumerate(v)])
    return np.diag(_vector(v, key, where, 3))


def _read_value(kind: str, v: Any, key: str, where: str) -> Any:
    if kind == "scalar":
        return _number(v, key, where)
    if kind == "scalar6":
        return _scalar_or_six(v, key, where)
    if kind == "points6":
        return _points6(v, key, where)
    if kind == "I":
        return _matrix_or_diag(v, key, where)
    if kind in ("2", "3"):
        return _vector(v, key, where, int(kind))
    if kind == "table":  # a table of numbers
        if not isinstance(v, dict):
            raise _err(where, f"key {key!r} must be a table of numbers")
        return {k: _number(x, k, f"{where}.{key}") for k, x in v.items()}
    if kind == "str":
        if not isinstance(v, str):
            raise _err(where, f"key {key!r} must be a string, got {type(v).__name__}")
        return v
    if kind == "bool":
        if not isinstance(v, bool):
            raise _err(where, f"key {key!r} must be true or false, got {v!r}")
        return v
    raise AssertionError(kind)


def _angles6(g: Mapping, prefix: str, radius: float, where: str) -> np.ndarray:
    k_ang, k_cen, k_chd = (
        f"{prefix}_angles_deg",
        f"{prefix}_pair_centres_deg",
        f"{prefix}_pair_chord",
    )
    if k_ang in g:
        if k_cen in g or k_chd in g:
            raise _err(where, f"give either {k_ang!r} or {k_cen!r} + {k_chd!r}, not both")
        return np.deg2rad(_vector(g[k_ang], k_ang, where, 6))
    if k_cen in g and k_chd in g:
        cen = np.deg2rad(_vector(g[k_cen], k_cen, where, 3))
        chord = _number(g[k_chd], k_chd, where)
        if not 0 <= chord < 2 * radius:
            raise _err(
                where, f"key {k_chd!r} = {chord} m must be in [0, 2 × radius = {2 * radius}) m"
            )
        half = np.arcsin(chord / (2 * radius))
        return np.ravel(np.c_[cen - half, cen + half])
    raise _err(where, f"missing key {k_ang!r} (or {k_cen!r} with {k_chd!r})")


def platform_arguments(data: Mapping[str, Any], source: str = "<dict>") -> dict[str, Any]:
    """Validate a parsed TOML mapping (schema above) into the keyword arguments of
    :meth:`hexadyn.Platform.from_points`: ``base_points``, ``platform_points`` (6, 3) m,
    ``legs``, ``stroke`` (6, 2) m or None, ``home`` (a Pose or None), ``joint_limits``
    (2,) rad or None, ``name``, ``description`` and ``params`` (the [model] and further
    sections, SI).

    ``source`` names the mapping in the messages. Raises :class:`ConfigError` naming the
    table and the key; the platform-level checks (layout, reach at home) are left to the
    Platform.
    """
    allowed_top = _TOP | set(EXTRA_SECTIONS)
    _check_keys(data, allowed_top, source)
    if "version" not in data:
        raise _err(source, f"missing key 'version' (schema version, {SCHEMA_VERSION} or 1)")
    version = data["version"]
    if type(version) is not int or version not in SCHEMA_VERSIONS:  # 1.0, true refused
        raise _err(
            source,
            f"key 'version' = {_short(version)}; this hexadyn reads versions 1 and 2 (an integer)",
        )
    for table, keys in V2_KEYS.items():
        for k in sorted(keys):
            if version < 2 and isinstance(data.get(table), dict) and k in data[table]:
                raise _err(f"{source} [{table}]", f"key {k!r} needs version = 2")
    for table in V2_TABLES:
        if version < 2 and table in data:
            raise _err(source, f"table [{table}] needs version = 2")
    name = data.get("name", Path(source).stem)
    desc = data.get("description", "")
    for k, v in (("name", name), ("description", desc)):
        if not isinstance(v, str):
            raise _err(source, f"key {k!r} must be a string")
    if "geometry" not in data or not isinstance(data["geometry"], dict):
        raise _err(source, "missing table [geometry]")
    g = data["geometry"]
    where = f"{source} [geometry]"
    _check_keys(g, _GEOM, where)
    kind = g.get("legs", "ups")
    if kind not in ("ups", "pss"):
        raise _err(where, f"key 'legs' = {kind!r}; expected 'ups' or 'pss'")
    explicit = "base_points" in g or "platform_points" in g
    own = {"legs", "base_points", "platform_points", "axes", "rod_length", "com"}
    own |= {"shared_base_joints", "shared_platform_joints"}
    if explicit:
        for k in ("base_points", "platform_points"):
            if k not in g:
                raise _err(where, f"missing key {k!r}")
        radial = _GEOM - own
        for k in radial:
            if k in g:
                raise _err(where, f"key {k!r} cannot be combined with explicit joint points")
        b = _points6(g["base_points"], "base_points", where)
        p = _points6(g["platform_points"], "platform_points", where)
    else:
        for k in ("base_radius", "platform_radius"):
            if k not in g:
                raise _err(where, f"missing key {k!r} (or give base_points/platform_points)")
        rb = _number(g["base_radius"], "base_radius", where)
        rp = _number(g["platform_radius"], "platform_radius", where)
        for k, r in (("base_radius", rb), ("platform_radius", rp)):
            if r <= 0:
                raise _err(where, f"key {k!r} = {r} m must be > 0")
        A = _angles6(g, "base", rb, where)
        a = _angles6(g, "platform", rp, where)
        bz = _number(g.get("base_z", 0.0), "base_z", where)
        pz = _number(g.get("platform_z", 0.0), "platform_z", where)
        b = np.c_[rb * np.cos(A), rb * np.sin(A), np.full(6, bz)]
        p = np.c_[rp * np.cos(a), rp * np.sin(a), np.full(6, pz)]
    if version >= 2:  # coincident joints only where declared shared
        for side, pts in (("base", b), ("platform", p)):
            rig_tables.check_shared_joints(pts, g.get(f"shared_{side}_joints"), side, where)
    com = _vector(g["com"], "com", where, 3) if "com" in g else None
    if kind == "pss":
        for k in ("axes", "rod_length"):
            if k not in g:
                raise _err(where, f"missing key {k!r} (required for legs = 'pss')")
        legs = PSSLegs(
            _points6(g["axes"], "axes", where), _scalar_or_six(g["rod_length"], "rod_length", where)
        )
    else:
        for k in ("axes", "rod_length"):
            if k in g:
                raise _err(where, f"key {k!r} is only for legs = 'pss'")
        legs = UPSLegs()

    stroke = None
    if "stroke" in data:
        s = data["stroke"]
        w = f"{source} [stroke]"
        if not isinstance(s, dict):
            raise _err(source, "[stroke] must be a table")
        _check_keys(s, {"min", "max"}, w)
        for k in ("min", "max"):
            if k not in s:
                raise _err(w, f"missing key {k!r}")
        lo = np.broadcast_to(_scalar_or_six(s["min"], "min", w), (6,))
        hi = np.broadcast_to(_scalar_or_six(s["max"], "max", w), (6,))
        stroke = np.c_[lo, hi]

    home = None
    if "home" in data:
        h = data["home"]
        w = f"{source} [home]"
        if not isinstance(h, dict):
            raise _err(source, "[home] must be a table")
        _check_keys(h, {"position", "angles_deg", "convention", "quaternion", "matrix"}, w)
        home = rig_tables.home_pose(h, w, version, _vector)

    limits = None
    if "limits" in data:
        lt = data["limits"]
        w = f"{source} [limits]"
        if not isinstance(lt, dict):
            raise _err(source, "[limits] must be a table")
        _check_keys(lt, {"base_joint_deg", "platform_joint_deg"}, w)
        bj = _number(lt.get("base_joint_deg", 180.0), "base_joint_deg", w)
        pj = _number(lt.get("platform_joint_deg", 180.0), "platform_joint_deg", w)
        for key, val in (("base_joint_deg", bj), ("platform_joint_deg", pj)):
            if not val > 0.0:
                raise _err(w, f"key {key!r} = {val:g} deg must be > 0")
        limits = np.deg2rad([bj, pj])

    params: dict[str, Any] = {}
    if "model" in data:
        m = data["model"]
        w = f"{source} [model]"
        if not isinstance(m, dict):
            raise _err(source, "[model] must be a table")
        _check_keys(m, set(MODEL_KEYS), w)
        params["model"] = {k: _read_value(MODEL_KEYS[k], v, k, w) for k, v in m.items()}
        try:
            check_values(params["model"])
        except HexadynError as exc:
            raise ConfigError(f"{w}: {exc}") from exc
    if "actuator" in data:
        if not isinstance(data["actuator"], dict):
            raise _err(source, "[actuator] must be a table")
        w = f"{source} [actuator]"
        table = data["actuator"]  # the design limits and the sub-model (hexadyn.actuators)
        _check_keys(table, set(rig_tables.ACTUATOR_KEYS) | set(ACTUATOR_TOML_KINDS), w)
        bounds = {k: v for k, v in table.items() if k in rig_tables.ACTUATOR_KEYS}
        params["actuator"] = rig_tables.actuator_limits(bounds, w, _scalar_or_six)
        for k, v in table.items():
            if k not in rig_tables.ACTUATOR_KEYS:
                params["actuator"][k] = _read_value(ACTUATOR_TOML_KINDS[k], v, k, w)
    if "payload" in data:
        m = data["payload"]
        w = f"{source} [payload]"
        if not isinstance(m, dict):
            raise _err(source, "[payload] must be a table")
        _check_keys(m, set(rig_tables.PAYLOAD_KEYS), w)
        values = {k: _read_value(rig_tables.PAYLOAD_KEYS[k], v, k, w) for k, v in m.items()}
        params["payload"] = rig_tables.payload_values(values, w)
    for sec, keys in EXTRA_SECTIONS.items():
        if sec in data:
            m = data[sec]
            w = f"{source} [{sec}]"
            if not isinstance(m, dict):
                raise _err(source, f"[{sec}] must be a table")
            _check_keys(m, set(keys), w)
            params[sec] = {k: _read_value(keys[k], v, k, w) for k, v in m.items()}
            if sec == "two_body_legs":
                _check_two_body(params[sec], w)

    return {
        "base_points": b,
        "platform_points": p,
        "legs": legs,
        "stroke": stroke,
        "home": home,
        "joint_limits": limits,
        "name": name,
        "description": desc,
        "params": params,
        "com": com,
    }


def read_toml(path: str | Path) -> dict[str, Any]:
    """The parsed mapping of a TOML file; :class:`ConfigError` naming the file if it cannot
    be read or is not TOML."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")  # a leading byte-order mark is accepted
    except OSError as exc:
        raise ConfigError(f"cannot read geometry file {str(path)!r}: {exc.strerror}") from exc
    except UnicodeDecodeError as exc:
        raise ConfigError(
            f"{path}: not UTF-8 text (byte {exc.object[exc.start]:#04x} at offset {exc.start})"
        ) from exc
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML: {exc}") from exc
    except RecursionError as exc:  # tomllib recurses once per nested array or inline table
        raise ConfigError(
            f"{path}: arrays or inline tables nested too deeply to read (a geometry file "
            "needs at most two levels, e.g. base_points = [[x, y, z], ...])"
        ) from exc
    return data


def _check_two_body(values: Mapping[str, Any], where: str) -> None:
    """The physical ranges of the [two_body_legs] values at load time, naming the file."""
    for key, value in values.items():
        if key in TWO_BODY_RANGES:
            try:
                check_two_body_range(key, np.broadcast_to(np.asarray(value, dtype=float), (6,)))
            except HexadynError as exc:
                raise ConfigError(f"{where}: {exc}") from exc
