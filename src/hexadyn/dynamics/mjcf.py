"""MJCF export of a Stewart platform model, :func:`to_mjcf`, and the MuJoCo state of a hexadyn
state, :func:`mujoco_state` (docs/two-body-leg.md §5).

The mechanism written for MuJoCo (https://mujoco.readthedocs.io, "XML reference")::

    worldbody
    ├── platform        <freejoint>; the rigid body of the platform and its payload: mass,
    │                   COM (inertial pos) and inertia in the platform frame; sites p1..p6
    │                   at the platform joints; placed at the home pose
    ├── cyl1 (at b_1)   hinge u1_1 (axis e₁, fixed in the base), hinge u1_2 (axis e₂ =
    │   │               normalize(u_home × e₁), turns with the first): the universal joint
    │   └── pis1        slide s1 along the leg (qpos = L − L_home), site a1 at the platform
    │                   joint; motor F1 on the slide (force input, N, positive extends)
    ├── … legs 2..6
    equality: connect a_i ↔ p_i (the spherical joints closing the six loops)

Two-body legs (:class:`~hexadyn.TwoBodyLegs`): the cylinder and piston bodies carry the legs'
masses, COM offsets and slender-body inertias. The papers' lumped leg
(:class:`~hexadyn.PaperLegs`, T = ½ m_u L̇² + ½ I_b |ω_⊥|², V = −c_g m_g γ·(L u)) is written
as an equivalent mechanism with the same energies:

* the cylinder has its COM on the universal-joint centre (no translation, no weight) and the
  inertia I_b (E − u uᵀ) + ε uu ᵀ: kinetic energy ½ I_b |ω_⊥|² (+ ½ ε σ² of the spin);
* the slide carries m_u as joint *armature*: ½ m_u L̇² and nothing else; the piston body has
  a negligible mass ε (MuJoCo needs a positive mass on every moving body);
* the legs' weight c_g m_g γ (γ the model's gravity vector) acts at the upper joint ([Y12]
  eq. 17; docs/model.md §5): a constant world-frame force at site a_i, written as actuator
  ``G_i`` with a fixed bias (no control input), less the piston's own weight ε γ.

ε = :data:`NEGLIGIBLE` × the platform's (with payload) mass or mean principal inertia: its
effect on the accelerations is of that relative order (tests/dynamics/test_mjcf.py measures it).

Gravity is the model's gravity vector γ; the bodies are written in their home configuration
(qpos0 = home; a keyframe ``hold`` adds the model's holding forces as ctrl). Friction: R_L
becomes the slides' damping (the same force −R_L L̇, exact); R_θ becomes the hinges' damping,
an approximation (MuJoCo damps the two joint rates, |ω_L|² = |ω_⊥|² + σ², where the model
damps ω_⊥ only): compare with R_θ = 0. The DC motors' electrics are not exported: the motors
take forces. Geoms are visual only (no contacts).

``mujoco`` is optional: exporting needs only this module; loading the text needs mujoco.
"""

from __future__ import annotations

from xml.sax.saxutils import escape

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.dynamics.leg_inertia import PaperLegs
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.dynamics.state import N_STATE, POS, QUAT, TWIST
from hexadyn.dynamics.two_body import TwoBodyLegs
from hexadyn.errors import HexadynError, ParameterError, StateError

__all__ = ["NEGLIGIBLE", "to_mjcf", "leg_joint_names", "leg_hinge_axes", "mujoco_state"]

#: relative size of the stand-in masses and inertias of the lumped-leg export (see above)
NEGLIGIBLE = 1e-12
#: the smallest stand-in inertia written (kg m²), 1000 × MuJoCo's mjMINVAL
MIN_INERTIA = 1e-12
#: MuJoCo qpos / qvel sizes of an exported model (free joint + 6 × (2 hinges + slide))
NQ, NV = 25, 24


def _f(x: float) -> str:
    return repr(float(x))


def _vec(v) -> str:
    return " ".join(_f(x) for x in np.ravel(v))


def _fullinertia(I: NDArray) -> str:
    return _vec([I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]])


def leg_joint_names(i: int) -> tuple[str, str, str]:
    """MJCF names of leg ``i``'s (0-based) joints: (first hinge, second hinge, slide)."""
    return (f"u{i + 1}_1", f"u{i + 1}_2", f"s{i + 1}")


def _check_inertia(name: str, k: int, perp: float, ax: float) -> None:
    # a rigid body's principal moments obey the triangle inequality: I_ax <= 2 I_perp
    if ax > 2.0 * perp * (1 + 1e-12) + 1e-300:
        raise ParameterError(
            f"{name} inertia of leg {k + 1} is not physical for MuJoCo: axial "
            f"{ax:g} kg m^2 > 2 x perpendicular {perp:g} kg m^2 (triangle inequality)"
        )


def _home_legs(model) -> tuple[NDArray, NDArray]:
    """Home leg lengths L_h (6,), m, and directions u_h (6, 3)."""
    plat = model.platform
    home = plat.home
    if home is None:
        raise ParameterError(
            "the MJCF export writes the home configuration; the platform has no home"
        )
    a = home.position + np.asarray(plat.platform_points, dtype=float) @ home.rotation.T
    lvec = a - np.asarray(plat.base_points, dtype=float)
    Lh = np.linalg.norm(lvec, axis=1)
    return Lh, lvec / Lh[:, None]


def leg_hinge_axes(model) -> tuple[NDArray, NDArray]:
    """The universal-joint axes (e₁, e₂) (6, 3) of the exported legs (base frame, home).

    e₁ is fixed in the base: the two-body legs' ``ujoint_axis``; for the papers' leg (whose
    energy has no spin, so the choice does not enter the dynamics) the horizontal
    normalize(u_h × z), which keeps the joint farthest from its singularity u ∥ e₁.
    e₂ = normalize(u_h × e₁) turns with the first hinge.
    """
    _, uh = _home_legs(model)
    if isinstance(model.legs, TwoBodyLegs):
        e1 = np.array(model.legs.ujoint_axis, dtype=float)
    else:
        e1 = np.cross(uh, [0.0, 0.0, 1.0])
        vertical = np.linalg.norm(e1, axis=1) < 1e-9
        e1[vertical] = np.cross(uh[vertical], [1.0, 0.0, 0.0])
        e1 /= np.linalg.norm(e1, axis=1)[:, None]
    e2 = np.cross(uh, e1)
    return e1, e2 / np.linalg.norm(e2, axis=1)[:, None]


def _checked(model, timestep: float):
    if not isinstance(model, BondGraphModel):
        raise ParameterError(f"to_mjcf needs a hexadyn.BondGraphModel, got {type(model).__name__}")
    if not (np.isfinite(timestep) and timestep > 0):
        raise ParameterError(f"timestep = {timestep} s must be > 0")
    legs = model.legs
    if isinstance(legs, TwoBodyLegs):
        lp = legs.parameters()
        for k in range(6):
            for body in ("cyl", "pis"):
                if not lp[f"{body}_mass"][k] > 0.0:
                    raise ParameterError(
                        f"{body}_mass of leg {k + 1} is {lp[f'{body}_mass'][k]:g} kg: MuJoCo "
                        "needs a positive mass for every moving body"
                    )
                perp, ax = lp[f"{body}_inertia_perp"][k], lp[f"{body}_inertia_axial"][k]
                _check_inertia(body, k, perp, ax)
        if not legs.spin:
            raise ParameterError(
                "to_mjcf writes universal joints, which impose the leg spin: use spin=True"
            )
    elif isinstance(legs, PaperLegs):
        for nm, unit in (("m_u", "kg"), ("I_b", "kg m^2")):
            if not getattr(legs, nm) > 0.0:
                raise ParameterError(
                    f"{nm} = {getattr(legs, nm):g} {unit}: MuJoCo cannot move a joint "
                    "without inertia (the slide needs m_u > 0, the hinges I_b > 0)"
                )
    else:
        raise ParameterError(f"to_mjcf cannot export legs of type {type(legs).__name__}")
    lam = np.linalg.eigvalsh(model.rigid_body[2])  # platform + payload
    if lam[2] > (lam[0] + lam[1]) * (1 + 1e-12):
        raise ParameterError(
            f"platform inertia I_P (principal {lam.tolist()} kg m^2) breaks the triangle "
            "inequality; MuJoCo rejects it"
        )
    _home_legs(model)


def _two_body_leg(w, k, lp, u, e1, e2, Lh, R_th, R_L) -> None:
    P = np.eye(3) - np.outer(u, u)
    j1, j2, js = leg_joint_names(k)
    Ic = lp["cyl_inertia_perp"][k] * P + lp["cyl_inertia_axial"][k] * np.outer(u, u)
    Ip = lp["pis_inertia_perp"][k] * P + lp["pis_inertia_axial"][k] * np.outer(u, u)
    cl = lp["cyl_length"][k] if lp["cyl_length"] is not None else 0.6 * Lh
    pl = lp["pis_length"][k] if lp["pis_length"] is not None else 0.6 * Lh
    w(f'      <joint name="{j1}" type="hinge" axis="{_vec(e1)}" damping="{_f(R_th)}"/>')
    w(f'      <joint name="{j2}" type="hinge" axis="{_vec(e2)}" damping="{_f(R_th)}"/>')
    w(
        f'      <inertial pos="{_vec(lp["cyl_com"][k] * u)}" mass="{_f(lp["cyl_mass"][k])}" '
        f'fullinertia="{_fullinertia(Ic)}"/>'
    )
    w(f'      <geom type="capsule" fromto="0 0 0 {_vec(cl * u)}" size="0.02" rgba=".6 .6 .6 1"/>')
    w(f'      <body name="pis{k + 1}" pos="{_vec(Lh * u)}">')
    w(f'        <joint name="{js}" type="slide" axis="{_vec(u)}" damping="{_f(R_L)}"/>')
    w(
        f'        <inertial pos="{_vec(-lp["pis_com"][k] * u)}" '
        f'mass="{_f(lp["pis_mass"][k])}" fullinertia="{_fullinertia(Ip)}"/>'
    )
    w(
        f'        <geom type="capsule" fromto="0 0 0 {_vec(-pl * u)}" size="0.008" '
        'rgba=".9 .6 .2 1"/>'
    )


def _paper_leg(w, k, legs, eps_m, eps_I, u, e1, e2, Lh, R_th, R_L) -> None:
    j1, j2, js = leg_joint_names(k)
    # the stand-in axial inertia stays well above MuJoCo's smallest accepted eigenvalue
    # (mjMINVAL = 1e-15 kg m²), which a 2.5 kg stage's ε alone would not
    axial = max(NEGLIGIBLE * legs.I_b, eps_I, MIN_INERTIA)
    Ic = legs.I_b * (np.eye(3) - np.outer(u, u)) + axial * np.outer(u, u)
    w(f'      <joint name="{j1}" type="hinge" axis="{_vec(e1)}" damping="{_f(R_th)}"/>')
    w(f'      <joint name="{j2}" type="hinge" axis="{_vec(e2)}" damping="{_f(R_th)}"/>')
    # COM on the joint centre: neither kinetic energy of translation nor weight
    w(f'      <inertial pos="0 0 0" mass="{_f(eps_m)}" fullinertia="{_fullinertia(Ic)}"/>')
    w(
        f'      <geom type="capsule" fromto="0 0 0 {_vec(0.6 * Lh * u)}" size="0.02" '
        'rgba=".6 .6 .6 1"/>'
    )
    w(f'      <body name="pis{k + 1}" pos="{_vec(Lh * u)}">')
    w(
        f'        <joint name="{js}" type="slide" axis="{_vec(u)}" damping="{_f(R_L)}" '
        f'armature="{_f(legs.m_u)}"/>'
    )
    w(f'        <inertial pos="0 0 0" mass="{_f(eps_m)}" diaginertia="{_vec([eps_I] * 3)}"/>')
    w(
        f'        <geom type="capsule" fromto="0 0 0 {_vec(-0.5 * Lh * u)}" size="0.008" '
        'rgba=".9 .6 .2 1"/>'
    )


def to_mjcf(model, *, name: str | None = None, timestep: float = 1e-4) -> str:
    """The mechanism of ``model`` as MJCF text (module docstring for the layout).

    Parameters
    ----------
    model : hexadyn.BondGraphModel
        A model with :class:`~hexadyn.TwoBodyLegs` or the papers' :class:`~hexadyn.PaperLegs`
        and a platform with a home pose.
    name : str, optional
        The MJCF model name (default: the platform's name).
    timestep : float
        MuJoCo's time step, s (> 0); the equality constraints get solref 20·timestep.

    Returns
    -------
    str
        MJCF XML (load with ``mujoco.MjModel.from_xml_string``). Actuators: the motors
        F1..F6 (ctrl = leg force, N) first; with the papers' legs then the six constant
        leg-weight loads G1..G6 (no control input: their ctrl is ignored).

    Raises
    ------
    ParameterError
        A leg body with zero mass or a joint without inertia (m_u = 0 or I_b = 0), an
        unphysical inertia, no home pose, a bad timestep.

    Examples
    --------
    >>> import hexadyn as hd
    >>> xml = hd.to_mjcf(hd.BondGraphModel(hd.preset("yildiz2012_twobody")))
    >>> xml.count("<connect")
    6
    >>> hd.to_mjcf(hd.BondGraphModel(hd.preset("yildiz2012"))).count('armature="0.135"')
    6
    """
    _checked(model, timestep)
    legs, p, plat = model.legs, model.params, model.platform
    paper = isinstance(legs, PaperLegs)
    home = plat.home
    b = np.asarray(plat.base_points, dtype=float)
    pp = np.asarray(plat.platform_points, dtype=float)
    Lh, uh = _home_legs(model)
    e1, e2 = leg_hinge_axes(model)
    m_body, c_body, I_body = model.rigid_body  # platform + payload, platform frame
    eps_m = NEGLIGIBLE * m_body
    eps_I = NEGLIGIBLE * float(np.trace(I_body)) / 3.0
    nm = escape(name if name is not None else plat.name, {'"': "&quot;"})
    R_th, R_L = p.R_theta, p.R_L
    out: list[str] = []
    w = out.append
    w(f'<mujoco model="{nm}">')
    kind = "the papers' lumped legs" if paper else "two-body UPS legs"
    w(f"  <!-- written by hexadyn.to_mjcf: platform on a free joint, {kind}")
    w("       (cylinder: universal joint = two hinges; piston: slide), spherical joints as")
    w("       equality connects, force motors on the slides. SI units. -->")
    w('  <compiler angle="radian" autolimits="true"/>')
    w(f'  <option timestep="{_f(timestep)}" gravity="{_vec(p.gravity)}" integrator="implicitfast">')
    w('    <flag contact="disable"/>')
    w("  </option>")
    w("  <default>")
    w(f'    <equality solref="{_f(20 * timestep)} 1" solimp="0.9999 0.9999 0.001"/>')
    w('    <geom contype="0" conaffinity="0" group="1"/>')
    w("  </default>")
    w("  <worldbody>")
    w('    <light pos="0 0 2" dir="0 0 -1"/>')
    w('    <geom name="floor" type="plane" size="0.5 0.5 0.01" rgba=".8 .8 .8 1"/>')
    w('    <site name="world" pos="0 0 0" size="0.005"/>')
    quat = home.quaternion(scalar_first=True)
    w(f'    <body name="platform" pos="{_vec(home.position)}" quat="{_vec(quat)}">')
    w("      <freejoint/>")
    w(
        f'      <inertial pos="{_vec(c_body)}" mass="{_f(m_body)}" '
        f'fullinertia="{_fullinertia(I_body)}"/>'
    )
    rad = 1.05 * float(np.max(np.linalg.norm(pp[:, :2], axis=1)))
    w(f'      <geom type="cylinder" size="{_f(rad)} 0.005" rgba=".3 .5 .8 .6"/>')
    for k in range(6):
        w(f'      <site name="p{k + 1}" pos="{_vec(pp[k])}" size="0.008"/>')
    w("    </body>")
    lp = None if paper else legs.parameters()
    for k in range(6):
        w(f'    <body name="cyl{k + 1}" pos="{_vec(b[k])}">')
        if paper:
            _paper_leg(w, k, legs, eps_m, eps_I, uh[k], e1[k], e2[k], Lh[k], R_th, R_L)
        else:
            _two_body_leg(w, k, lp, uh[k], e1[k], e2[k], Lh[k], R_th, R_L)
        w(f'        <site name="a{k + 1}" pos="0 0 0" size="0.008"/>')
        w("      </body>")
        w("    </body>")
    w("  </worldbody>")
    w("  <equality>")
    for k in range(6):
        w(f'    <connect name="ball{k + 1}" site1="a{k + 1}" site2="p{k + 1}"/>')
    w("  </equality>")
    w("  <actuator>")
    for k in range(6):
        w(f'    <motor name="F{k + 1}" joint="s{k + 1}" gear="1"/>')
    if paper:  # the legs' weight c_g m_g γ at the upper joints, less the stand-in piston's
        g_abs = float(np.linalg.norm(p.gravity))
        gear = np.r_[np.asarray(p.gravity, dtype=float) / (g_abs or 1.0), np.zeros(3)]
        load = (legs.c_g * legs.m_g - eps_m) * g_abs
        for k in range(6):
            w(
                f'    <general name="G{k + 1}" site="a{k + 1}" refsite="world" '
                f'gear="{_vec(gear)}" gainprm="0" biastype="affine" biasprm="{_f(load)} 0 0"/>'
            )
    w("  </actuator>")
    try:
        F_hold = model.holding_forces(home)
        qpos = np.concatenate([home.position, quat, np.zeros(18)])
        ctrl = np.r_[F_hold, np.zeros(6)] if paper else F_hold
        w("  <keyframe>")
        w(f'    <key name="hold" qpos="{_vec(qpos)}" ctrl="{_vec(ctrl)}"/>')
        w("  </keyframe>")
    except HexadynError:  # a singular home only loses the keyframe
        pass
    w("</mujoco>")
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------------- states
def _hinge_angles(u: NDArray, uh: NDArray, e1: NDArray, e2: NDArray) -> tuple[NDArray, NDArray]:
    """Universal-joint angles (θ₁, θ₂) (6,) that turn u_h into u (6, 3).

    R(e₁, θ₁) R(e₂, θ₂) u_h = u with u_h = cos ψ e₁ + sin ψ e₃ (e₃ = e₁ × e₂) gives
    u = cos(ψ − θ₂) e₁ + sin(ψ − θ₂)(cos θ₁ e₃ − sin θ₁ e₂).
    """
    e3 = np.cross(e1, e2)
    u1, u2, u3 = (np.sum(u * e, axis=1) for e in (e1, e2, e3))
    psi = np.arctan2(np.sum(uh * e3, 1), np.sum(uh * e1, 1))
    th1 = np.arctan2(-u2, u3)
    th2 = psi - np.arctan2(np.hypot(u2, u3), u1)
    return th1, th2


def mujoco_state(model, x: ArrayLike) -> tuple[NDArray, NDArray]:
    """MuJoCo ``qpos, qvel`` of the :func:`to_mjcf` export of ``model`` at hexadyn state(s).

    The platform's free joint gets [t, quaternion (w, x, y, z)] and [ṫ, Rᵀω] (MuJoCo's
    free-joint velocity is the world-frame ṫ and the body-frame ω); each leg its hinge
    angles (θ₁, θ₂), slide L − L_h, and the joint rates that move the leg with the
    platform: L̇ and the hinge rates solving (θ̇₁ e₁ + θ̇₂ e₂′) × u = u̇ (e₂′ the turned second
    axis). The currents have no MuJoCo state (the motors take forces Kt·i as ctrl).

    Parameters
    ----------
    model : hexadyn.BondGraphModel
        The model that was exported (its legs and home pose fix the joint axes).
    x : (19,) or (n, 19)
        hexadyn state(s) [t, q, ω, ṫ, i] (docs/model.md §2), e.g. ``result.states``.

    Returns
    -------
    qpos : (25,) or (n, 25)
    qvel : (24,) or (n, 24)

    Examples
    --------
    >>> import hexadyn as hd
    >>> model = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> qpos, qvel = hd.mujoco_state(model, model.state(model.platform.home))
    >>> qpos.shape, qvel.shape, float(abs(qpos[7:]).max()), float(abs(qvel).max())
    ((25,), (24,), 0.0, 0.0)
    """
    _checked(model, 1.0)
    X = np.asarray(x, dtype=float)
    if X.shape[-1:] != (N_STATE,) or X.ndim > 2:
        raise StateError(f"state x has shape {X.shape}; expected ({N_STATE},) or (n, {N_STATE})")
    if not np.all(np.isfinite(X)):
        raise StateError("state x has non-finite entries")
    rows = X.reshape(-1, N_STATE)
    Lh, uh = _home_legs(model)
    e1, e2 = leg_hinge_axes(model)
    qpos = np.empty((len(rows), NQ))
    qvel = np.empty((len(rows), NV))
    for n, xn in enumerate(rows):
        q = xn[QUAT] / np.linalg.norm(xn[QUAT])
        pose = model.pose_of(xn)
        kin = model.leg_kinematics(pose, xn[TWIST])
        u, udot = kin.s, kin.sdot()
        th1, th2 = _hinge_angles(u, uh, e1, e2)
        c, s = np.cos(th1)[:, None], np.sin(th1)[:, None]
        e3 = np.cross(e1, e2)
        e2t = c * e2 + s * e3  # R(e₁, θ₁) e₂
        A = np.stack([np.cross(e1, u), np.cross(e2t, u)], axis=-1)  # (6, 3, 2)
        rhs = np.einsum("kij,ki->kj", A, udot)[..., None]
        rates = np.linalg.solve(np.swapaxes(A, 1, 2) @ A, rhs)[..., 0]
        legq = np.stack([th1, th2, kin.L - Lh], axis=1)
        legv = np.column_stack([rates, kin.Ldot])
        qpos[n] = np.r_[xn[POS], q, legq.ravel()]
        qvel[n] = np.r_[xn[TWIST][3:], pose.rotation.T @ xn[TWIST][:3], legv.ravel()]
    if X.ndim == 1:
        return qpos[0], qvel[0]
    return qpos, qvel
