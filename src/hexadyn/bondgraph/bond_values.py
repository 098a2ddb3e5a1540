"""Numbers on the bonds: every bond's effort and flow at a state and input, from the model.

:func:`evaluate` takes a graph built by :mod:`hexadyn.bondgraph.stewart`, a
:class:`hexadyn.BondGraphModel`, a state x (19,) and an input u (6,) (voltages, or leg
forces for a force-driven graph) and returns :class:`BondValues`. The flows come from the
kinematics (v = [ω, ṫ], L̇_i = K^L_i v, θ̇_i = K^θ_i v, currents i); the efforts from the
model's accelerations (``model.rhs``): the I elements' efforts are the momentum rates
(m_u L̈_i with L̈_i = K^L_i v̇ + K̇^L_i v, I_b θ̈_i, R I_P Rᵀ ω̇, m_p ẗ, La di/dt, Ĩ v̇), the
R elements' R·flow, the sources' gravity ([Y12] eq. (29); docs/model.md) and V_i.
Nothing in the junction structure is solved for, so every junction law is a check of the model:

* 1-junctions: Σ±e = 0 (the equations of motion at 1(ω), 1(ṫ), the leg and motor loops);
* 0-junctions: Σ±f = 0 (the velocity composition L̇_i = K^L_i[1..3] ω + K^L_i[4..6] ṫ);
* every junction and two-port: power in = power out;
* Σ element powers: supplied = stored + dissipated, and each term equals the model's
  (``model.power``: Σ V i, Ra Σ i², friction; gravity −dU/dt = Q_grav·v; stored
  dT/dt + dE_mag/dt = vᵀĨv̇ + vᵀG v + La Σ i di/dt).

Relative residuals divide by the largest term of the same law (a norm for vectors).

A model with another actuator (ball screw, cylinder, compliance; docs/actuators.md) takes x in
``model.state_names`` layout and u its six inputs; the twist rate and the actuator's bond
values come from its derived equations (:mod:`hexadyn.bondgraph.actuator_values`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.bondgraph.actuator_values import (
    actuator_bond_values,
    actuator_state,
    has_foreign_actuator,
)
from hexadyn.bondgraph.graph import BondGraph, BondGraphError
from hexadyn.errors import ParameterError, StateError

#: default tolerance of :meth:`BondValues.check` (relative)
TOLERANCE = 1e-12


@dataclass
class Context:
    """What the modulated elements and the bond values read at one state.

    SI units; leg arrays along the first axis, legs 0-based.

    Attributes
    ----------
    pose : Pose
    x : (19,) state; u : (6,) input; dx : (19,) the model's dx/dt
    v, vdot : (6,) twist [ω, ṫ] and its rate
    KL : (6, 6); Kth : (6, 3, 6); KLdot_v : (6,); Kthdot_v : (6, 3)  (K̇ v terms)
    Ldot, Lddot : (6,); thd, thdd : (6, 3)
    Iw : (3, 3) R I_P Rᵀ; Itilde : (6, 6) Ĩ; G_full, G_legs : (6, 6)
    ejs_modulus : (3, 3) −[H]× (M_ω = ω × H = −[H]× ω)
    grav_L : (6,) F_gL,i = −m_g g c_g s_iz (N); grav_th : (6, 3) M_gθ,i (N·m)
    Ip : (3,) principal platform inertias; Rp : (3, 3) base ← principal axes
    wp, wpdot, Hp : (3,) ω, ω̇ and H on the principal axes
    """

    model: Any
    pose: Any
    x: NDArray
    u: NDArray
    dx: NDArray
    drive: str
    v: NDArray = field(init=False)
    vdot: NDArray = field(init=False)

    def __post_init__(self) -> None:
        #: another actuator's bond values, its derived state, legs with m_u on its side
        self.actuator_values: dict[str, tuple[NDArray, NDArray]] = {}
        self.actuator_state: Any = None
        self.mu_moved: set[int] = set()
        m = self.model
        p = m.params
        mass, com, _ = m.rigid_body
        vertical = np.allclose(p.gravity, [0.0, 0.0, -p.g], rtol=0.0, atol=1e-12 * max(p.g, 1.0))
        if np.any(com != 0.0) or mass != p.m_p or not vertical:
            raise ParameterError(
                "the bond graph is drawn for the papers' rig: platform COM at the frame origin "
                f"(got {com.tolist()} m), no payload and gravity along -z (got "
                f"{p.gravity.tolist()} m/s^2); the model's own methods cover the general rig"
            )
        x, dx = self.x, self.dx
        self.v = x[7:13].copy()
        self.vdot = dx[7:13].copy()
        self.i = x[13:19].copy()
        self.didt = dx[13:19].copy()
        kin = m.leg_kinematics(self.pose, self.v)
        self.kin = kin
        self.KL = np.asarray(kin.KL, dtype=float)
        self.Kth = np.asarray(kin.Ktheta, dtype=float)
        self.KLdot_v = np.asarray(kin.KL_dot_v(), dtype=float)
        self.Kthdot_v = np.asarray(kin.Ktheta_dot_v(), dtype=float)
        self.Ldot = self.KL @ self.v
        self.thd = self.Kth @ self.v
        self.Lddot = self.KL @ self.vdot + self.KLdot_v
        self.thdd = self.Kth @ self.vdot + self.Kthdot_v
        R = self.pose.rotation
        self.Iw = R @ p.I_P @ R.T
        w = self.v[:3]
        H = self.Iw @ w
        self.ejs_modulus = np.array([[0.0, H[2], -H[1]], [-H[2], 0.0, H[0]], [H[1], -H[0], 0.0]])
        self.Itilde = m.virtual_inertia(self.pose)
        self.G_full = m.gyristor(self.pose, self.v)
        self.G_legs = self.G_full.copy()
        self.G_legs[:3, :3] -= (
            np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]]) @ self.Iw
        )
        s, L = np.asarray(kin.s, float), np.asarray(kin.L, float)
        wg = p.m_g * p.g * p.c_g
        self.grav_L = -wg * s[:, 2]
        self.grav_th = -wg * L[:, None] * np.stack([s[:, 1], -s[:, 0], np.zeros(6)], axis=-1)
        I_P = np.asarray(p.I_P, dtype=float)
        if np.count_nonzero(I_P - np.diag(np.diag(I_P))) == 0:
            Ip, Q = np.diag(I_P).copy(), np.eye(3)  # already principal: keep x, y, z
        else:
            Ip, Q = np.linalg.eigh(I_P)
            if np.linalg.det(Q) < 0:  # a right-handed principal frame (ω × H needs it)
                Q[:, 2] = -Q[:, 2]
        self.Ip, self.Rp = Ip, R @ Q
        self.wp = self.Rp.T @ w
        self.wpdot = self.Rp.T @ self.vdot[:3]
        self.Hp = Ip * self.wp
        if self.drive == "force":
            self.force = self.u
        elif self.drive == "voltage":
            self.force = p.Kt * self.i
        else:  # another actuator: its force on 1(L̇_i), set by hexadyn.bondgraph.actuator_values
            self.force = np.zeros(6)


def _state_input(model: Any, x: ArrayLike, u: ArrayLike | None, drive: str):
    x = np.asarray(x, dtype=float) if not isinstance(x, np.ndarray) else x.astype(float)
    if x.shape != (19,):
        raise StateError(f"state x must have shape (19,) ([t | q | ω | ṫ | i]), got {x.shape}")
    if u is None:
        pose = model.pose_of(x)
        u = model.holding_forces(pose) if drive == "force" else model.holding_voltages(pose)
    u = np.asarray(u, dtype=float)
    if u.shape != (6,):
        raise StateError(f"input u must have shape (6,), got {u.shape}")
    dx = model.rhs_force(0.0, x, u) if drive == "force" else model.rhs(0.0, x, u)
    if not np.all(np.isfinite(dx)):
        raise StateError("the model's dx/dt is not finite at this state")
    return x, u, dx


def context(model: Any, x: ArrayLike, u: ArrayLike | None = None, *, drive: str = "voltage"):
    """The :class:`Context` at state x (19,) and input u (6,) (default: holding input)."""
    from hexadyn.dynamics import PaperLegs

    if not isinstance(getattr(model, "legs", None), PaperLegs):
        raise BondGraphError(
            "the Stewart bond graph draws the papers' leg (m_u on L̇, I_b on θ̇); this model "
            f"uses {type(getattr(model, 'legs', None)).__name__}"
        )
    if has_foreign_actuator(model) and drive != "force":
        st = actuator_state(model, x, u)
        x19 = np.concatenate([st.x[:13], np.zeros(6)])
        dx19 = np.concatenate([st.dx[:13], np.zeros(6)])
        c = Context(model, model.pose_of(x19), x19, st.u, dx19, "actuator")
        c.actuator_values, c.force, c.mu_moved = actuator_bond_values(st)
        c.actuator_state = st
        return c
    x, u, dx = _state_input(model, x, u, drive)
    return Context(model, model.pose_of(x), x, u, dx, drive)


def _mechanism_values(c: Context, reduced: bool) -> dict[str, tuple[NDArray, NDArray]]:
    p = c.model.params
    w, td = c.v[:3], c.v[3:]
    out: dict[str, tuple[NDArray, NDArray]] = {}

    def put(name: str, e: Any, f: Any) -> None:
        out[name] = (np.atleast_1d(np.asarray(e, dtype=float)), np.atleast_1d(np.asarray(f, float)))

    for k in range(6):
        i = k + 1
        Ld, thd = c.Ldot[k], c.thd[k]
        FL = c.force[k] + c.grav_L[k] - p.R_L * Ld
        Mth = c.grav_th[k] - p.R_theta * thd
        if not reduced:
            if k not in c.mu_moved:  # (behind a massless compliance m_u is the actuator's)
                FL = FL - p.m_u * c.Lddot[k]
                put(f"1_L_{i}->mu_{i}", p.m_u * c.Lddot[k], Ld)
            Mth = Mth - p.I_b * c.thdd[k]
            put(f"1_th_{i}->Ib_{i}", p.I_b * c.thdd[k], thd)
        put(f"1_L_{i}->RL_{i}", p.R_L * Ld, Ld)
        put(f"1_th_{i}->Rth_{i}", p.R_theta * thd, thd)
        put(f"SeL_{i}->1_L_{i}", c.grav_L[k], Ld)
        put(f"Seth_{i}->1_th_{i}", c.grav_th[k], thd)
        put(f"1_L_{i}->0_L_{i}", FL, Ld)
        put(f"1_th_{i}->0_th_{i}", Mth, thd)
        for part, sl, junction, fl in (("w", slice(0, 3), "1_w", w), ("t", slice(3, 6), "1_t", td)):
            ML = c.KL[k, sl]
            Mt = c.Kth[k][:, sl]
            put(f"0_L_{i}->KL{part}_{i}", FL, ML @ fl)
            put(f"KL{part}_{i}->{junction}", ML * FL, fl)
            put(f"0_th_{i}->Kth{part}_{i}", Mth, Mt @ fl)
            put(f"Kth{part}_{i}->{junction}", Mt.T @ Mth, fl)
        ii = c.i[k]
        if c.drive == "actuator":
            continue
        if c.drive == "force":
            put(f"F_{i}->1_L_{i}", c.u[k], Ld)
        else:
            put(f"GY_{i}->1_L_{i}", p.Kt * ii, Ld)
            put(f"1_i_{i}->GY_{i}", p.Kt * Ld, ii)
            put(f"V_{i}->1_i_{i}", c.u[k], ii)
            put(f"1_i_{i}->La_{i}", p.La * c.didt[k], ii)
            put(f"1_i_{i}->Ra_{i}", p.Ra * ii, ii)
    put("1_w->EJS", np.cross(w, c.Iw @ w), w)
    put("Se_gp->1_t", [0.0, 0.0, -p.m_p * p.g], td)
    if reduced:
        a = c.Itilde @ c.vdot
        b = c.G_legs @ c.v
        put("1_w->I~", a[:3], w)
        put("1_t->I~", a[3:], td)
        put("1_w->G", b[:3], w)
        put("1_t->G", b[3:], td)
    else:
        put("1_w->I_P", c.Iw @ c.vdot[:3], w)
        put("1_t->m_p", p.m_p * c.vdot[3:], td)
    out.update(c.actuator_values)
    return out


def _mgy_values(c: Context) -> dict[str, tuple[NDArray, NDArray]]:
    full = _mechanism_values(c, reduced=False)
    # the resultant moment the legs apply at 1(ω), on the principal axes
    M = sum(e for n, (e, _) in full.items() if n.endswith("->1_w"))
    Mp = c.Rp.T @ M
    out: dict[str, tuple[NDArray, NDArray]] = {}
    ax = "xyz"
    for k, a in enumerate(ax):
        out[f"M_{a}->1_w{a}"] = (np.array([Mp[k]]), np.array([c.wp[k]]))
        out[f"1_w{a}->I_{a}"] = (np.array([c.Ip[k] * c.wpdot[k]]), np.array([c.wp[k]]))
    for a, b, h in (("x", "y", "z"), ("y", "z", "x"), ("z", "x", "y")):
        ka, kb, kh = ax.index(a), ax.index(b), ax.index(h)
        H = c.Hp[kh]
        out[f"1_w{a}->MGY_H{h}"] = (np.array([H * c.wp[kb]]), np.array([c.wp[ka]]))
        out[f"MGY_H{h}->1_w{b}"] = (np.array([H * c.wp[ka]]), np.array([c.wp[kb]]))
    return out


def _rel(res: float, scale: float) -> float:
    return 0.0 if scale == 0.0 else abs(res) / scale


@dataclass
class BondValues:
    """Efforts and flows on every bond of a graph at one state, and the checks on them.

    Attributes
    ----------
    graph : BondGraph
    effort, flow : dict
        Bond name → (dim,) arrays (N, N·m, V | m/s, rad/s, A).
    context : Context
    """

    graph: BondGraph
    effort: dict[str, NDArray]
    flow: dict[str, NDArray]
    context: Context

    def power(self, bond: str) -> float:
        """e·f on a bond (W), positive along its half arrow."""
        return float(self.effort[bond] @ self.flow[bond])

    # ------------------------------------------------------------------ junction laws
    def junction_residuals(self) -> dict[str, dict[str, float]]:
        """Per complete junction: relative residual of its law and of its power balance.

        Returns ``{name: {"law": r, "power": r}}``; partial junctions (cut by a view) are
        left out. 1-junction law: ‖Σ±e‖ / max‖e‖ and the flows' spread max‖f − f₀‖ / max‖f‖
        (reported as ``"common"``); 0-junction law: ‖Σ±f‖ / max‖f‖ and the efforts' spread.
        """
        out: dict[str, dict[str, float]] = {}
        g = self.graph
        for el in g.junctions():
            if el.partial:
                continue
            bs = g.bonds_of(el.name)
            sgn = [b.sign_at(el.name) for b in bs]
            summed = self.effort if el.kind == "1" else self.flow
            common = self.flow if el.kind == "1" else self.effort
            tot = sum(s * summed[b.name] for s, b in zip(sgn, bs, strict=True))
            scale = max(float(np.linalg.norm(summed[b.name])) for b in bs)
            c0 = common[bs[0].name]
            cscale = max(float(np.linalg.norm(common[b.name])) for b in bs)
            spread = max(float(np.linalg.norm(common[b.name] - c0)) for b in bs)
            pw = [s * self.power(b.name) for s, b in zip(sgn, bs, strict=True)]
            out[el.name] = {
                "law": _rel(float(np.linalg.norm(tot)), scale),
                "common": _rel(spread, cscale),
                "power": _rel(sum(pw), max(abs(q) for q in pw)),
            }
        return out

    def two_port_residuals(self) -> dict[str, float]:
        """Per two-port, the relative loss |P_in − P_out| / max |P| (TF/MTF also their laws
        f_out = M f_in, e_in = Mᵀ e_out); the EJS |ω·(ω × H)| / (‖e‖ ‖f‖); the MGY ring alike.
        """
        out: dict[str, float] = {}
        g = self.graph
        for el in g.of_kind("TF", "MTF", "GY"):
            bs = g.bonds_of(el.name)
            pw = [b.sign_at(el.name) * self.power(b.name) for b in bs]
            r = _rel(sum(pw), max(abs(q) for q in pw))
            if el.kind in ("TF", "MTF") and el.modulation is not None:
                M = np.atleast_2d(el.modulation.func(self.context))
                fi, fo = self.flow[el.flow_in], self.flow[el.flow_out]
                ei, eo = self.effort[el.flow_in], self.effort[el.flow_out]
                r = max(
                    r,
                    _rel(float(np.linalg.norm(fo - M @ fi)), float(np.linalg.norm(fo)) or 1.0),
                    _rel(float(np.linalg.norm(ei - M.T @ eo)), float(np.linalg.norm(ei)) or 1.0),
                )
            out[el.name] = r
        for el in g.of_kind("MGY"):
            if el.role == "gyristor":
                continue  # G is not power conserving: it is part of dT/dt (stored power)
            bs = g.bonds_of(el.name)
            pw = [b.sign_at(el.name) * self.power(b.name) for b in bs]
            if len(bs) == 1:  # EJS: ω · (ω × H) = 0, relative to ‖e‖ ‖f‖
                b = bs[0]
                scale = float(
                    np.linalg.norm(self.effort[b.name]) * np.linalg.norm(self.flow[b.name])
                )
                out[el.name] = _rel(pw[0], scale)
            else:
                out[el.name] = _rel(sum(pw), max(abs(q) for q in pw))
        return out

    # ------------------------------------------------------------------ element powers
    def element_powers(self) -> dict[str, float]:
        """Power into each non-junction element, W (sources: negative when supplying)."""
        g = self.graph
        out: dict[str, float] = {}
        for el in g.elements.values():
            if el.is_junction:
                continue
            out[el.name] = sum(b.sign_at(el.name) * self.power(b.name) for b in g.bonds_of(el.name))
        return out

    def power_summary(self) -> dict[str, float]:
        """Σ element powers by role, W, and the graph's own balance residual (relative).

        ``supplied`` (sources: voltages/forces + gravity), ``input`` (voltage or force
        sources only), ``gravity``, ``stored`` (I and C elements, the gyristor G: dT/dt +
        dE_mag/dt), ``dissipated`` (R elements), ``converters`` (TF/MTF/GY/EJS, ideally 0)
        ``boundary`` (power entering a view through the junctions it cuts; 0 for a whole
        graph) and ``residual`` = |supplied + boundary − stored − dissipated − converters| /
        max term.
        """
        g = self.graph
        P = self.element_powers()
        s = dict.fromkeys(("input", "gravity", "stored", "dissipated", "converters"), 0.0)
        for n, pw in P.items():
            el = g.elements[n]
            if el.kind in ("Se", "Sf"):
                s["gravity" if el.role == "gravity" else "input"] -= pw
            elif el.kind in ("I", "C") or el.role == "gyristor":
                s["stored"] += pw
            elif el.kind == "R":
                s["dissipated"] += pw
            else:
                s["converters"] += pw
        # power entering a view through the junctions it cuts (0 for a whole graph)
        s["boundary"] = 0.0
        for el in g.junctions():
            if el.partial:
                s["boundary"] -= sum(
                    b.sign_at(el.name) * self.power(b.name) for b in g.bonds_of(el.name)
                )
        s["supplied"] = s["input"] + s["gravity"]
        terms = [abs(s[k]) for k in ("supplied", "boundary", "stored", "dissipated", "converters")]
        res = s["supplied"] + s["boundary"] - s["stored"] - s["dissipated"] - s["converters"]
        # scale: the largest term, or the largest bond power (views with only converters)
        scale = max(max(terms), max((abs(self.power(b)) for b in g.bonds), default=0.0))
        s["residual"] = _rel(res, scale)
        return s

    def model_balance(self) -> dict[str, float]:
        """The graph's power terms against the model's, relative differences.

        Returns ``input``, ``dissipated``, ``gravity``, ``stored`` (each |graph − model| /
        max of the model's terms) and ``balance`` (the model's own dE/dt = P_in − P_diss,
        with dE/dt from the graph's storage and gravity powers). Whole-mechanism graphs
        (all six legs) only.
        """
        g, c = self.graph, self.context
        if g.meta.get("kind") != "mechanism" or len(g.meta.get("legs", ())) != 6:
            raise BondGraphError("model_balance needs a whole-mechanism graph (full or reduced)")
        m = c.model
        p = m.params
        s = self.power_summary()
        if c.drive == "actuator":  # the derived equations' [E, P_sources, P_diss, dE/dt]
            _, P_in, P_res, dE = c.actuator_state.derived.energy_rate(c.actuator_state.x, c.u)
            fr = 0.0
        elif c.drive == "force":
            P_in, P_res = float(c.u @ c.Ldot), 0.0
            fr = p.R_L * float(c.Ldot @ c.Ldot) + p.R_theta * float(np.sum(c.thd**2))
        else:
            pw = m.power(c.x, c.u)
            P_in, P_res, fr = pw.input, pw.resistive, pw.friction
        P_grav = float(m.generalized_gravity(c.pose) @ c.v)
        if c.drive == "actuator":  # stored = dE/dt − dU/dt, dU/dt = −P_grav
            stored = float(dE) + P_grav
        else:
            dT = float(c.v @ c.Itilde @ c.vdot + c.v @ c.G_full @ c.v)
            stored = dT + (0.0 if c.drive == "force" else float(p.La * c.i @ c.didt))
        model = {"input": P_in, "dissipated": P_res + fr, "gravity": P_grav, "stored": stored}
        scale = max(abs(v) for v in model.values()) or 1.0
        out = {k: abs(s[k] - model[k]) / scale for k in model}
        # the model's balance: d(T + U + E_mag)/dt = P_in − P_diss, with dU/dt = −P_grav
        out["balance"] = abs(s["stored"] - s["gravity"] - (P_in - P_res - fr)) / scale
        return out

    def check(self, tol: float = TOLERANCE) -> None:
        """Raise :class:`BondGraphError` naming the first law broken by more than ``tol``."""
        for n, r in self.junction_residuals().items():
            for law, val in r.items():
                if val > tol:
                    raise BondGraphError(f"junction {n}: {law} residual {val:.3e} > {tol:.1e}")
        for n, val in self.two_port_residuals().items():
            if val > tol:
                raise BondGraphError(f"two-port {n}: residual {val:.3e} > {tol:.1e}")
        r = self.power_summary()["residual"]
        if r > tol:
            raise BondGraphError(f"element power balance: residual {r:.3e} > {tol:.1e}")

    def worst(self) -> float:
        """The largest relative residual of every law of :meth:`check`."""
        vals = [v for r in self.junction_residuals().values() for v in r.values()]
        vals += list(self.two_port_residuals().values())
        vals.append(self.power_summary()["residual"])
        return max(vals)


def evaluate(graph: BondGraph, model: Any, x: ArrayLike, u: ArrayLike | None = None) -> BondValues:
    """Every bond's effort and flow on ``graph`` at state x (19,) and input u (6,).

    Parameters
    ----------
    graph : BondGraph
        A view from :func:`hexadyn.bondgraph.stewart.stewart_graph` (any view).
    model : BondGraphModel
        The papers' leg model (PaperLegs), any actuator; its parameters give the numbers.
    x : (19,) state [t | quaternion wxyz | ω | ṫ | i] (SI); for another actuator (n,) in
        ``model.state_names`` layout (e.g. ``hexadyn.hold_state(model).x``).
    u : (6,) input, V (or N for a force-driven graph; valve commands for a cylinder);
        default the holding input (required for another actuator).

    Raises
    ------
    StateError, SingularityError
        A state or input that fails the model's checks (shape, finiteness, singular K^L).
    BondGraphError
        A graph not built by the Stewart builders, or a model with another leg model.
    """
    kind = graph.meta.get("kind")
    if kind not in ("mechanism", "mgy"):
        raise BondGraphError(
            f"evaluate needs a Stewart graph from hexadyn.bondgraph.stewart (view "
            f"{graph.view!r} has no builder facts)"
        )
    name = graph.meta.get("platform")
    mname = getattr(getattr(model, "platform", None), "name", None)
    if name is not None and mname is not None and name != mname:
        raise BondGraphError(
            f"the graph was built for platform {name!r}, the model is of {mname!r}"
        )
    drive = graph.meta.get("drive", "voltage")
    c = context(model, x, u, drive="force" if drive == "force" else "voltage")
    vals = _mgy_values(c) if kind == "mgy" else _mechanism_values(c, graph.meta["reduced"])
    missing = [b for b in graph.bonds if b not in vals]
    if missing:
        raise BondGraphError(f"no values for bonds {missing[:5]} of view {graph.view!r}")
    effort = {b: vals[b][0] for b in graph.bonds}
    flow = {b: vals[b][1] for b in graph.bonds}
    return BondValues(graph, effort, flow, c)
