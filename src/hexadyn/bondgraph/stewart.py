"""The Stewart platform's vector bond graphs, generated from a Platform's structure.

One builder, :func:`mechanism_graph`, writes the whole mechanism from the platform (its six
UPS legs) and the model's parameters; each of the papers' figures is a **view** of it
(:data:`VIEWS`, :func:`stewart_graph`). Structure of one leg i ([Y08] Figs. 2, 6, 9;
[Y12] Figs. 3, 4, 9), power flowing from the motor to the platform::

    Se:V_i ─⇀ 1(i_i) ─⇀ GY:Kt ─⇀ 1(L̇_i) ─⇀ 0 ─⇀ MTF:K^L_i[1..3] ─⇀ 1(ω)  ─⇀ I:I_P, MGY:EJS
               │ I:La, R:Ra       │ I:m_u, R:R_L, Se:gravity   └⇀ MTF:K^L_i[4..6] ─⇀ 1(ṫ) ─⇀ I:m_p
                                  (θ̇_i side alike: 1(θ̇_i) with I:I_b, R:R_θ, Se:gravity moment,
                                   a 0-junction and MTFs K^θ_i[1..3], K^θ_i[4..6])

The platform's velocity ports are two 3-vector 1-junctions, 1(ω) and 1(ṫ) (ω in the base
frame, docs/model.md). A leg's 0-junction sums the contributions of ω and ṫ to L̇_i (θ̇_i):
L̇_i = K^L_i[1..3] ω + K^L_i[4..6] ṫ ([Y08] eq. 13–14); the 0–1 pair is the papers' "1.0"
port (Figs. 3–5). The leg MTFs are non-square (1×3 and 3×3 blocks of a 4×6 map), so only
platform flow → leg flow is computable: that is what forces the leg inertias into
derivative causality (§IV.1). In the **reduced** graph ([Y08] Fig. 7/9) every inertia is
gathered into the virtual inertia Ĩ = T_Iᵀ I T_I, a two-port I on 1(ω) and 1(ṫ), plus the
gyristor G = T_Iᵀ I Ṫ_I ([Y08] eqs. 19–20); the platform's gyroscopic moment stays the MGY
"EJS" on 1(ω) (hexadyn's ``gyristor()`` is the sum of both; docs/model.md).

Element and bond names are stable across views (``"1_L_3"``, ``"KLw_3->1_w"``), so values
computed on the whole graph annotate any view.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from hexadyn.actuators import from_table
from hexadyn.bondgraph.graph import BondGraph, BondGraphError, Modulation
from hexadyn.bondgraph.laws import add_two_body_legs, annotate, attach_actuator, is_two_body
from hexadyn.legs import UPSLegs


@dataclass(frozen=True)
class View:
    """One of the papers' figures as a view of the mechanism graph."""

    name: str
    figure: str
    description: str
    needs_motor: bool = False


#: the views, in the papers' order, with the figure each corresponds to
VIEWS: dict[str, View] = {
    v.name: v
    for v in (
        View(
            "leg-kinematic",
            "[Y08] Fig. 2 / [Y12] Fig. 3",
            "kinematic vector bond graph of one leg: the MTFs K^L_i, K^θ_i and the 0/1 ports",
        ),
        View(
            "leg",
            "[Y08] Fig. 6 / [Y12] Fig. 4",
            "dynamic graph of one leg, unreduced: inertias m_u, I_b, I_P, m_p, frictions R_L, R_θ",
        ),
        View(
            "leg-motor",
            "[Y08] Fig. 9 / [Y12] Fig. 9",
            "one leg of the reduced graph with its actuator (the model's: DC motor, ball screw, "
            "cylinder, series compliance) and the gravity sources",
            needs_motor=True,
        ),
        View(
            "full",
            "[Y08] Fig. 5 / [Y12] Fig. 3 for all six legs, with Figs. 6 and 9's elements",
            "the whole mechanism, unreduced (every inertia on its own port), motors, gravity",
        ),
        View(
            "reduced",
            "[Y08] Fig. 7 / [Y12] Fig. 5 for all six legs, with the actuation of Fig. 9",
            "the whole mechanism after reducing the inertias to Ĩ and G at the platform ports",
        ),
        View(
            "mgy",
            "[Y08] Fig. 8 / [Y12] Fig. 6",
            "the platform's gyroscopic moments: Euler junction structure, three MGY (H_x, H_y, "
            "H_z) on the principal axes",
        ),
        View(
            "motor",
            "[Y12] Fig. 8",
            "one leg's actuator at its port 1(L̇_i): the linear DC motor (Se:V, I:La, R:Ra, "
            "GY:Kt) or the model's ball screw, cylinder, compliance or force source",
            needs_motor=True,
        ),
    )
}


def _fmt(params: Mapping[str, Any] | None, key: str, unit: str) -> str:
    if not params or key not in params:
        return key
    v = np.asarray(params[key], dtype=float)
    if v.ndim == 0:
        return f"{key} = {float(v):.4g} {unit}".rstrip()
    if v.ndim == 2 and np.count_nonzero(v - np.diag(np.diag(v))) == 0:
        v = np.diag(v)
    if v.ndim == 1:
        return f"{key} = diag({', '.join(f'{x:.4g}' for x in v)}) {unit}"
    return f"{key} (full 3×3) {unit}"


def _check_platform(plat: Any) -> None:
    legs = getattr(plat, "legs", None)
    if not isinstance(legs, UPSLegs):
        kind = getattr(legs, "kind", type(legs).__name__)
        raise BondGraphError(
            f"the Stewart bond graph ([Y08] Figs. 2–9) needs six extensible UPS legs with leg "
            f"angular velocities θ̇_i; platform {getattr(plat, 'name', '?')!r} has {kind!r} legs"
        )


def _params_of(source: Any) -> tuple[Any, Mapping[str, Any] | None]:
    """(platform, parameter mapping or None) from a Platform or a model."""
    if hasattr(source, "base_points") and hasattr(source, "legs"):
        plat = source
        params = dict(plat.params.get("model", {})) or None
        return plat, params
    for attr in ("platform", "plat"):
        plat = getattr(source, attr, None)
        if plat is not None:
            p = getattr(source, "params", None)
            if p is not None and hasattr(p, "as_dict"):
                return plat, p.as_dict()
            return plat, dict(plat.params.get("model", {})) or None
    raise BondGraphError(
        f"expected a hexadyn.Platform or a BondGraphModel, got {type(source).__name__}"
    )


def actuator_of_source(source: Any) -> Any:
    """The actuator a graph draws: the model's, or a Platform's ``[actuator]`` table
    (docs/actuators.md); None for the papers' linear DC motor of the ``[model]`` table."""
    if hasattr(source, "base_points") and hasattr(source, "legs"):
        table = source.params.get("actuator", {})
        return from_table(table) if "type" in table else None
    return getattr(source, "actuator", None)


def mechanism_graph(
    source: Any,
    *,
    legs: Sequence[int] = (1, 2, 3, 4, 5, 6),
    reduced: bool = False,
    inertia: bool = True,
    friction: bool = True,
    gravity: bool = True,
    drive: str = "voltage",
    name: str = "Stewart platform",
    view: str = "",
    figure: str = "",
) -> BondGraph:
    """The mechanism's vector bond graph (module docstring), generated from its structure.

    Parameters
    ----------
    source : Platform or BondGraphModel
        Six UPS legs; parameters (labels) from the model or the platform's ``[model]``.
    legs : sequence of int
        1-based legs to include (the platform junctions are ``partial`` unless all six).
    reduced : bool
        Gather the inertias into Ĩ and G at the platform ports ([Y08] Fig. 7).
    inertia, friction, gravity : bool
        Include the I elements (unreduced), the R_L/R_θ elements, the gravity sources.
    drive : {"voltage", "force", "none"}
        DC motors with voltage sources Se:V_i ([Y12] Fig. 8), leg-force sources Se:F_i
        (force mode), or nothing.
    """
    plat, P = _params_of(source)
    _check_platform(plat)
    actuator = actuator_of_source(source)
    act_kind = getattr(actuator, "kind", "linear-dc")
    if act_kind == "force" and drive == "voltage":
        drive = "force"
    if drive not in ("voltage", "force", "none"):
        raise BondGraphError(f"drive must be 'voltage', 'force' or 'none', got {drive!r}")
    legs = list(legs)
    bad = [i for i in legs if i not in range(1, 7)]
    if bad or not legs or len(set(legs)) != len(legs):
        raise BondGraphError(f"legs must be distinct numbers 1…6, got {legs}")
    g = BondGraph(name, view=view, figure=figure)
    g.meta.update(
        drive=drive, reduced=reduced, legs=tuple(legs), kind="mechanism", platform=plat.name
    )
    all_legs = len(legs) == 6
    ncol = len(legs)
    width = 7.0
    xw, xt = (
        width * (ncol - 1) / 2 - width * max(ncol, 2) / 4,
        width * (ncol - 1) / 2 + width * max(ncol, 2) / 4,
    )
    if ncol == 1:
        xw, xt = -1.6, 1.6
    xm = 0.5 * (xw + xt)
    yp = 1.2
    partial = {} if all_legs else {"partial": True}

    # ---------------------------------------------------------------- platform
    g.add("1", "1_w", dim=3, label="1 (ω)", group="platform", pos=(xw, yp), meta=dict(partial))
    g.add("1", "1_t", dim=3, label="1 (ṫ)", group="platform", pos=(xt, yp), meta=dict(partial))
    g.add(
        "MGY",
        "EJS",
        dim=3,
        label="MGY: EJS (ω × H)",
        role="ejs",
        fixed_causality=True,
        group="platform",
        modulation=Modulation(
            "−[H]×, H = R I_P Rᵀ ω ([Y08] eqs. 21–23)", ("pose", "twist"), lambda c: c.ejs_modulus
        ),
        pos=(xw - 0.4, yp + 1.8),
    )
    g.connect("1_w", "EJS", effort="M_ω", flow="ω")
    if reduced:
        g.add(
            "I",
            "I~",
            label="I: Ĩ = T_Iᵀ I T_I",
            group="platform",
            role="virtual inertia",
            parameter="I~",
            modulation=Modulation("Ĩ(pose) ([Y08] eq. 19)", ("pose",), lambda c: c.Itilde),
            pos=(xm, yp + 1.2),
        )
        g.add(
            "MGY",
            "G",
            label="MGY: G = T_Iᵀ I Ṫ_I",
            group="platform",
            role="gyristor",
            fixed_causality=True,
            parameter="G",
            modulation=Modulation(
                "G(pose, twist) ([Y08] eq. 20)", ("pose", "twist"), lambda c: c.G_legs
            ),
            pos=(xm, yp + 2.4),
        )
        g.connect("1_w", "I~", dim=3, effort="M_I", flow="ω")
        g.connect("1_t", "I~", dim=3, effort="F_I", flow="ṫ")
        g.connect("1_w", "G", dim=3, effort="M_G", flow="ω")
        g.connect("1_t", "G", dim=3, effort="F_G", flow="ṫ")
    elif inertia:
        g.add(
            "I",
            "I_P",
            dim=3,
            label="I: " + _fmt(P, "I_P", "kg m²") + " (R I_P Rᵀ)",
            parameter="I_P",
            group="platform",
            modulation=Modulation("R I_P Rᵀ (pose)", ("pose",), lambda c: c.Iw),
            pos=(xw - 1.4, yp + 0.9),
        )
        g.add(
            "I",
            "m_p",
            dim=3,
            label="I: " + _fmt(P, "m_p", "kg"),
            parameter="m_p",
            group="platform",
            pos=(xt + 0.4, yp + 1.8),
        )
        g.connect("1_w", "I_P", effort="I_P ω̇", flow="ω")
        g.connect("1_t", "m_p", effort="m_p ẗ", flow="ṫ")
    if gravity:
        g.add(
            "Se",
            "Se_gp",
            dim=3,
            label="Se: −m_p g e_z",
            role="gravity",
            parameter="m_p",
            group="platform",
            pos=(xt + 1.4, yp + 0.9),
        )
        g.connect("Se_gp", "1_t", effort="−m_p g e_z", flow="ṫ")

    # ---------------------------------------------------------------- legs
    for col, i in enumerate(legs):
        k = i - 1
        x0 = width * col if ncol > 1 else 0.0
        grp = f"leg {i}"

        def at(dx: float, dy: float, x0: float = x0) -> tuple[float, float]:
            return (x0 + dx, dy)

        for side, dim, sym, xs in (("L", 1, "L", 1.3), ("th", 3, "θ", -1.3)):
            Kname = "K^L" if side == "L" else "K^θ"
            for part, junction, cols, dx in (("w", "1_w", "1..3", -0.6), ("t", "1_t", "4..6", 0.6)):
                mtf = f"K{side}{part}_{i}"
                sl = slice(0, 3) if part == "w" else slice(3, 6)
                if side == "L":
                    fn: Callable = lambda c, k=k, sl=sl: c.KL[k, None, sl]  # noqa: E731
                else:
                    fn = lambda c, k=k, sl=sl: c.Kth[k][:, sl]  # noqa: E731
                g.add(
                    "MTF",
                    mtf,
                    label=f"MTF: {Kname}_{i}[{cols}]",
                    group=grp,
                    fixed_causality=True,
                    flow_in=f"{mtf}->{junction}",
                    flow_out=f"0_{side}_{i}->{mtf}",
                    modulation=Modulation(
                        f"{Kname}_{i}[{cols}](pose) ([Y08] eqs. 11–14)", ("pose",), fn
                    ),
                    pos=at(xs + dx, -1.2),
                )
            # the leg's 1-junction is complete only with everything that acts on it
            complete = gravity and friction and (inertia or reduced)
            complete = complete and (drive != "none" or side == "th")
            g.add("0", f"0_{side}_{i}", dim=dim, label="0", group=grp, pos=at(xs, -2.3))
            g.add(
                "1",
                f"1_{side}_{i}",
                dim=dim,
                label=f"1 ({sym}̇_{i})",
                group=grp,
                pos=at(xs, -3.4),
                meta={} if complete else {"partial": True},
            )
            eff = f"F_L{i}" if side == "L" else f"M_θ{i}"
            fl = f"L̇_{i}" if side == "L" else f"θ̇_{i}"
            g.connect(f"1_{side}_{i}", f"0_{side}_{i}", effort=eff, flow=fl)
            for part, junction in (("w", "1_w"), ("t", "1_t")):
                mtf = f"K{side}{part}_{i}"
                g.connect(f"0_{side}_{i}", mtf, dim=dim, effort=eff, flow=f"{fl}|{part}")
                g.connect(
                    mtf, junction, dim=3, effort=f"{Kname}ᵀ {eff}", flow="ω" if part == "w" else "ṫ"
                )
            sgn = 1.0 if side == "L" else -1.0
            if inertia and not reduced:
                key = "m_u" if side == "L" else "I_b"
                unit = "kg" if side == "L" else "kg m²"
                nm = f"mu_{i}" if side == "L" else f"Ib_{i}"
                g.add(
                    "I",
                    nm,
                    dim=dim,
                    label="I: " + _fmt(P, key, unit),
                    parameter=key,
                    group=grp,
                    pos=at(sgn * 2.5, -2.8),
                )
                g.connect(f"1_{side}_{i}", nm, effort=f"{key} {sym}̈_{i}", flow=fl)
            if friction:
                key = "R_L" if side == "L" else "R_theta"
                unit = "N s/m" if side == "L" else "N m s/rad"
                nm = f"RL_{i}" if side == "L" else f"Rth_{i}"
                g.add(
                    "R",
                    nm,
                    dim=dim,
                    label="R: " + _fmt(P, key, unit),
                    parameter=key,
                    group=grp,
                    pos=at(sgn * 2.6, -3.6),
                )
                g.connect(f"1_{side}_{i}", nm, effort=f"{key} {fl}", flow=fl)
            if gravity:
                nm = f"SeL_{i}" if side == "L" else f"Seth_{i}"
                if side == "L":
                    lab, desc = "Se: −m_g g c_g s_z", f"−m_g g c_g s_{i}z(pose)"
                    fn = lambda c, k=k: c.grav_L[k, None]  # noqa: E731
                else:
                    lab, desc = "Se: −m_g g c_g L (s × e_z)", f"−m_g g c_g L_{i} s_{i} × e_z(pose)"
                    fn = lambda c, k=k: c.grav_th[k]  # noqa: E731
                g.add(
                    "Se",
                    nm,
                    dim=dim,
                    label=lab,
                    role="gravity",
                    parameter="m_g",
                    group=grp,
                    modulation=Modulation(desc + " ([Y12] eq. (29))", ("pose",), fn),
                    pos=at(sgn * 2.3, -4.4),
                )
                g.connect(nm, f"1_{side}_{i}", effort=desc.split("(")[0], flow=fl)

        # ------------------------------------------------------------ actuation
        if drive == "voltage" and act_kind not in ("linear-dc", "force"):
            attach_actuator(g, actuator, i, x0)
        elif drive == "voltage":
            mg = f"motor {i}"
            g.add(
                "GY",
                f"GY_{i}",
                label="GY: " + _fmt(P, "Kt", "N/A"),
                parameter="Kt",
                group=mg,
                pos=at(1.3, -4.7),
            )
            g.add("1", f"1_i_{i}", dim=1, label=f"1 (i_{i})", group=mg, pos=at(1.3, -5.8))
            g.add(
                "I",
                f"La_{i}",
                dim=1,
                label="I: " + _fmt(P, "La", "H"),
                parameter="La",
                group=mg,
                pos=at(0.2, -6.5),
            )
            g.add(
                "R",
                f"Ra_{i}",
                dim=1,
                label="R: " + _fmt(P, "Ra", "Ω"),
                parameter="Ra",
                group=mg,
                pos=at(1.3, -6.9),
            )
            g.add(
                "Se",
                f"V_{i}",
                dim=1,
                label=f"Se: V_{i}",
                role="voltage",
                group=mg,
                pos=at(2.4, -6.5),
            )
            g.connect(f"V_{i}", f"1_i_{i}", effort=f"V_{i}", flow=f"i_{i}")
            g.connect(f"1_i_{i}", f"La_{i}", effort=f"La di_{i}/dt", flow=f"i_{i}")
            g.connect(f"1_i_{i}", f"Ra_{i}", effort=f"Ra i_{i}", flow=f"i_{i}")
            g.connect(f"1_i_{i}", f"GY_{i}", effort=f"Kt L̇_{i}", flow=f"i_{i}")
            g.connect(f"GY_{i}", f"1_L_{i}", effort=f"Kt i_{i}", flow=f"L̇_{i}")
        elif drive == "force":
            g.add(
                "Se",
                f"F_{i}",
                dim=1,
                label=f"Se: F_{i}",
                role="force",
                group=grp,
                pos=at(1.3, -4.7),
            )
            g.connect(f"F_{i}", f"1_L_{i}", effort=f"F_{i}", flow=f"L̇_{i}")
    if is_two_body(source) and (gravity or (inertia and not reduced)):
        add_two_body_legs(g, tuple(legs), gravity, inertia and not reduced)
    annotate(g, source)
    g.validate()
    return g


def mgy_graph(source: Any) -> BondGraph:
    """The Euler junction structure of the platform ([Y08] Fig. 8 / [Y12] Fig. 6).

    Three scalar 1-junctions carry the platform's angular velocity on its principal axes
    (ω_p = (R Q)ᵀ ω with I_P = Q diag(I_x, I_y, I_z) Qᵀ; Q = E for the presets' diagonal
    I_P); each holds its principal inertia and the external moment (Se: the rest of the
    mechanism). Three MGYs with moduli H_x, H_y, H_z (H = diag(I) ω_p) close the ring:
    M_x = I_x ω̇_x + H_z ω_y − H_y ω_z and cyclically ([Y08] eqs. 21–23).
    """
    plat, P = _params_of(source)
    _check_platform(plat)
    g = BondGraph("Euler junction structure", view="mgy", figure=VIEWS["mgy"].figure)
    g.meta.update(kind="mgy", reduced=False, drive="voltage", legs=(), platform=plat.name)
    pos = {"x": (0.0, 0.0), "y": (4.0, 0.0), "z": (2.0, -3.2)}
    # offsets of (I, Se) from their junction
    out = {
        "x": ((-1.4, 0.7), (-1.4, -0.7)),
        "y": ((1.4, 0.7), (1.4, -0.7)),
        "z": ((-1.1, -1.0), (1.1, -1.0)),
    }
    for a in "xyz":
        x, y = pos[a]
        (ix, iy), (sx, sy) = out[a]
        k = "xyz".index(a)
        g.add("1", f"1_w{a}", dim=1, label=f"1 (ω_{a})", group="platform", pos=(x, y))
        g.add(
            "I",
            f"I_{a}",
            dim=1,
            label=f"I: I_{a}",
            parameter="I_P",
            group="platform",
            modulation=Modulation(f"principal inertia I_{a}", (), lambda c, k=k: c.Ip[k]),
            pos=(x + ix, y + iy),
        )
        g.add(
            "Se",
            f"M_{a}",
            dim=1,
            label=f"Se: M_{a} (legs)",
            role="moment",
            group="platform",
            pos=(x + sx, y + sy),
        )
        g.connect(f"M_{a}", f"1_w{a}", effort=f"M_{a}", flow=f"ω_{a}")
        g.connect(f"1_w{a}", f"I_{a}", effort=f"I_{a} ω̇_{a}", flow=f"ω_{a}")
    # ring x→y (H_z), y→z (H_x), z→x (H_y)
    for a, b, h in (("x", "y", "z"), ("y", "z", "x"), ("z", "x", "y")):
        (xa, ya), (xb, yb) = pos[a], pos[b]
        k = "xyz".index(h)
        nm = f"MGY_H{h}"
        g.add(
            "MGY",
            nm,
            label=f"MGY: H_{h}",
            role="ejs ring",
            group="platform",
            modulation=Modulation(
                f"H_{h} = I_{h} ω_{h}", ("pose", "twist"), lambda c, k=k: c.Hp[k]
            ),
            pos=(
                0.5 * (xa + xb) + (0.0 if h == "z" else (0.6 if h == "x" else -0.6)),
                0.5 * (ya + yb) + (0.6 if h == "z" else 0.0),
            ),
        )
        g.connect(f"1_w{a}", nm, effort=f"H_{h} ω_{b}", flow=f"ω_{a}")
        g.connect(nm, f"1_w{b}", effort=f"H_{h} ω_{a}", flow=f"ω_{b}")
    g.validate()
    return g


def stewart_graph(source: Any, view: str = "full", *, leg: int = 1, drive: str = "voltage"):
    """The bond graph of one of the papers' views (:data:`VIEWS`) for a platform or model.

    Parameters
    ----------
    source : Platform or BondGraphModel
    view : str
        ``leg-kinematic``, ``leg``, ``leg-motor``, ``full``, ``reduced``, ``mgy`` or ``motor``.
    leg : int
        The leg (1…6) of the one-leg views.
    drive : {"voltage", "force"}
        A force-driven mechanism has no motor: ``motor`` and ``leg-motor`` raise.

    Raises
    ------
    BondGraphError
        Unknown view, a view the mechanism lacks (a motor view on a force-driven model,
        any view of a platform without UPS legs), or a bad leg number.
    """
    if view not in VIEWS:
        raise BondGraphError(f"unknown view {view!r}; views: {', '.join(VIEWS)}")
    plat, _ = _params_of(source)
    _check_platform(plat)
    v = VIEWS[view]
    if v.needs_motor and drive != "voltage":
        raise BondGraphError(
            f"view {view!r} shows the DC motor, but this mechanism is {drive}-driven (no motor)"
        )
    if leg not in range(1, 7):
        raise BondGraphError(f"leg must be 1…6, got {leg}")
    kw = dict(view=view, figure=v.figure, name=f"{plat.name}: {view}")
    if view == "full":
        return mechanism_graph(source, drive=drive, **kw)
    if view == "reduced":
        return mechanism_graph(source, reduced=True, drive=drive, **kw)
    if view == "leg-kinematic":
        return mechanism_graph(
            source, legs=[leg], inertia=False, friction=False, gravity=False, drive="none", **kw
        )
    if view == "leg":
        return mechanism_graph(source, legs=[leg], gravity=False, drive="none", **kw)
    if view == "leg-motor":
        return mechanism_graph(source, legs=[leg], reduced=True, drive=drive, **kw)
    if view == "mgy":
        return mgy_graph(source)
    # motor: the actuation part of the leg-motor graph, with the leg's 1-junction as its port
    full = mechanism_graph(source, legs=[leg], drive=drive, **kw)
    port = f"1_L_{leg}"
    keep = [n for n, el in full.elements.items() if el.group == f"motor {leg}"]
    if not keep:  # a force source sits in the leg's group
        keep = [n for n in (f"F_{leg}",) if n in full.elements]
    # a storage on the actuator's own junction (m_u behind a massless compliance)
    keep += [
        b.head
        for n in keep
        if full.elements[n].is_junction
        for b in full.bonds_of(n)
        if b.head not in keep and b.head != port and not full.elements[b.head].is_junction
    ]
    fig8 = [f"V_{leg}", f"1_i_{leg}", f"La_{leg}", f"Ra_{leg}", f"GY_{leg}"]
    if sorted(keep) == sorted(fig8):  # the papers' linear motor: Fig. 8's layout
        g = full.subgraph([*fig8, port], view=view, figure=v.figure)
        at = ((0, 0), (2, 0), (2, 1.2), (2, -1.2), (4, 0), (6, 0))
        for n, (x, y) in zip((*fig8, port), at, strict=True):
            g.elements[n].pos = (float(x), float(y))
        return g
    g = full.subgraph([*keep, port], view=view, figure="docs/actuators.md")
    g.elements[port].pos = (float(2 * len(keep)), 0.0)
    return g


def all_views(source: Any, *, leg: int = 1, drive: str = "voltage") -> dict[str, BondGraph]:
    """Every view the mechanism has (motor views only when voltage-driven)."""
    out = {}
    for name, v in VIEWS.items():
        if v.needs_motor and drive != "voltage":
            continue
        out[name] = stewart_graph(source, name, leg=leg, drive=drive)
    return out
