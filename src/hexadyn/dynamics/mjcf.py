"""MJCF export of a model with two-body legs: :func:`to_mjcf` (docs/two-body-leg.md).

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

Masses, COM offsets and slender-body inertias are those of :class:`~hexadyn.TwoBodyLegs`;
gravity is the model's g along −z; the bodies are written in their home configuration
(qpos0 = home; a keyframe ``hold`` adds the two-body model's holding forces as ctrl).
Friction: R_L becomes the slides' damping (the same force −R_L L̇, exact); R_θ becomes the
hinges' damping, an approximation (MuJoCo damps the two joint rates, |ω_L|² = |ω_⊥|² + σ²,
where the model damps ω_⊥ only): compare with R_θ = 0. The DC motors' electrics are not
exported: the motors take forces. Geoms are visual only (no contacts).

``mujoco`` is optional: exporting needs only this module; loading the text needs mujoco.
"""

from __future__ import annotations

from xml.sax.saxutils import escape

import numpy as np
from numpy.typing import NDArray

from hexadyn.dynamics.model import BondGraphModel
from hexadyn.dynamics.two_body import TwoBodyLegs
from hexadyn.errors import HexadynError, ParameterError

__all__ = ["to_mjcf", "leg_joint_names"]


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


def to_mjcf(model, *, name: str | None = None, timestep: float = 1e-4) -> str:
    """The mechanism of ``model`` as MJCF text (module docstring for the layout).

    Parameters
    ----------
    model : hexadyn.BondGraphModel
        A model with :class:`~hexadyn.TwoBodyLegs` and a platform with a home pose.
    name : str, optional
        The MJCF model name (default: the platform's name).
    timestep : float
        MuJoCo's time step, s (> 0); the equality constraints get solref 20·timestep.

    Returns
    -------
    str
        MJCF XML (load with ``mujoco.MjModel.from_xml_string``).

    Raises
    ------
    ParameterError
        Legs that are not two-body legs, a leg body with zero mass (MuJoCo cannot move a
        massless body), an unphysical inertia, no home pose, a bad timestep.

    Examples
    --------
    >>> import hexadyn as hd
    >>> xml = hd.to_mjcf(hd.BondGraphModel(hd.preset("yildiz2012_twobody")))
    >>> xml.count("<connect")
    6
    """
    if not isinstance(model, BondGraphModel):
        raise ParameterError(f"to_mjcf needs a hexadyn.BondGraphModel, got {type(model).__name__}")
    legs = model.legs
    if not isinstance(legs, TwoBodyLegs):
        raise ParameterError(
            f"to_mjcf exports rigid-body legs; this model has {type(legs).__name__} (the papers' "
            "sliding-mass leg has no rigid-body equivalent): use hd.TwoBodyLegs, e.g. the "
            "preset 'yildiz2012_twobody'"
        )
    if not (np.isfinite(timestep) and timestep > 0):
        raise ParameterError(f"timestep = {timestep} s must be > 0")
    plat = model.platform
    home = plat.home
    if home is None:
        raise ParameterError("to_mjcf writes the home configuration; the platform has no home")
    p = model.params
    lp = legs.parameters()
    e1 = legs.ujoint_axis
    b = np.asarray(plat.base_points, dtype=float)
    pp = np.asarray(plat.platform_points, dtype=float)
    a = home.position + pp @ home.rotation.T
    lvec = a - b
    Lh = np.linalg.norm(lvec, axis=1)
    uh = lvec / Lh[:, None]
    for k in range(6):
        for body in ("cyl", "pis"):
            if not lp[f"{body}_mass"][k] > 0.0:
                raise ParameterError(
                    f"{body}_mass of leg {k + 1} is {lp[f'{body}_mass'][k]:g} kg: MuJoCo needs "
                    "a positive mass for every moving body"
                )
            _check_inertia(body, k, lp[f"{body}_inertia_perp"][k], lp[f"{body}_inertia_axial"][k])
    if not legs.spin:
        raise ParameterError(
            "to_mjcf writes universal joints, which impose the leg spin: use spin=True"
        )
    m_body, c_body, I_body = model.rigid_body  # platform + payload, platform frame
    lam = np.linalg.eigvalsh(I_body)
    if lam[2] > (lam[0] + lam[1]) * (1 + 1e-12):
        raise ParameterError(
            f"platform inertia I_P (principal {lam.tolist()} kg m^2) breaks the triangle "
            "inequality; MuJoCo rejects it"
        )
    nm = escape(name if name is not None else plat.name, {'"': "&quot;"})
    R_th, R_L = p.R_theta, p.R_L
    out: list[str] = []
    w = out.append
    w(f'<mujoco model="{nm}">')
    w("  <!-- written by hexadyn.to_mjcf: platform on a free joint, two-body UPS legs")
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
    # platform
    R0 = home.rotation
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
    del R0
    for k in range(6):
        u = uh[k]
        e2 = np.cross(u, e1[k])
        e2 = e2 / np.linalg.norm(e2)
        P = np.eye(3) - np.outer(u, u)
        j1, j2, js = leg_joint_names(k)
        Ic = lp["cyl_inertia_perp"][k] * P + lp["cyl_inertia_axial"][k] * np.outer(u, u)
        Ip = lp["pis_inertia_perp"][k] * P + lp["pis_inertia_axial"][k] * np.outer(u, u)
        cl = lp["cyl_length"][k] if lp["cyl_length"] is not None else 0.6 * Lh[k]
        pl = lp["pis_length"][k] if lp["pis_length"] is not None else 0.6 * Lh[k]
        w(f'    <body name="cyl{k + 1}" pos="{_vec(b[k])}">')
        w(f'      <joint name="{j1}" type="hinge" axis="{_vec(e1[k])}" damping="{_f(R_th)}"/>')
        w(f'      <joint name="{j2}" type="hinge" axis="{_vec(e2)}" damping="{_f(R_th)}"/>')
        w(
            f'      <inertial pos="{_vec(lp["cyl_com"][k] * u)}" mass="{_f(lp["cyl_mass"][k])}" '
            f'fullinertia="{_fullinertia(Ic)}"/>'
        )
        w(
            f'      <geom type="capsule" fromto="0 0 0 {_vec(cl * u)}" size="0.02" '
            'rgba=".6 .6 .6 1"/>'
        )
        w(f'      <body name="pis{k + 1}" pos="{_vec(Lh[k] * u)}">')
        w(f'        <joint name="{js}" type="slide" axis="{_vec(u)}" damping="{_f(R_L)}"/>')
        w(
            f'        <inertial pos="{_vec(-lp["pis_com"][k] * u)}" '
            f'mass="{_f(lp["pis_mass"][k])}" fullinertia="{_fullinertia(Ip)}"/>'
        )
        w(
            f'        <geom type="capsule" fromto="0 0 0 {_vec(-pl * u)}" size="0.008" '
            'rgba=".9 .6 .2 1"/>'
        )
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
    w("  </actuator>")
    try:
        F_hold = model.holding_forces(home)
        qpos = np.concatenate([home.position, home.quaternion(scalar_first=True), np.zeros(18)])
        w("  <keyframe>")
        w(f'    <key name="hold" qpos="{_vec(qpos)}" ctrl="{_vec(F_hold)}"/>')
        w("  </keyframe>")
    except HexadynError:  # a singular home only loses the keyframe
        pass
    w("</mujoco>")
    return "\n".join(out) + "\n"
