"""A complete, commented rig file from a few numbers: :func:`rig_template` (docs/rig.md,
"A new rig"; ``hexadyn new-rig``).

From the layout (6-6, 6-3 or 3-3), the joint circles' radii, the joint-pair separations,
the home height, the stroke and the platform mass it writes a schema-2 TOML file whose
every other value is an estimate from stated assumptions, each marked ``# estimate``:

* the platform: a uniform disc of radius r_p and thickness r_p/10, COM at the platform
  frame's origin: I_xx = I_yy = m (3 r_p² + h²)/12, I_zz = m r_p²/2;
* the legs: uniform bodies of mass ρ L_home (ρ the class's mass per metre, below), the
  papers' leg model: m_g = ρ L, c_g = 1/2 (a uniform leg), I_b = m_g L²/3 (a uniform rod
  about its base joint), m_u = 0.4 m_g (the sliding rod and nut);
* the motors: the smallest of the DC-motor classes of :data:`MOTOR_CLASSES` whose rated
  leg force covers twice the largest static leg force at home (with that class's legs),
  with that class's La, Ra, Kt, viscous leg friction R_L and actuator limits;
* joint-angle limits of 45° at both joints (typical universal and spherical joints).

The file is read back (platform and model built) before it is returned, so a template that
:func:`hexadyn.geometry.files` or the model would refuse is never written.
"""

from __future__ import annotations

import json
import tomllib
from dataclasses import dataclass

import numpy as np

from hexadyn.dynamics.model import BondGraphModel
from hexadyn.errors import ConfigError, HexadynError
from hexadyn.geometry.platform import Platform
from hexadyn.pose import Pose


@dataclass(frozen=True)
class MotorClass:
    """A class of DC-motor leg (motor + screw): constants as the model sees them.

    Attributes
    ----------
    name, description : str
    rated_force : float  N, continuous leg force (its ``force_max``)
    Kt : float  N/A, force per ampere (motor torque constant × 2π / screw lead)
    Ra : float  Ω;  La : float  H
    R_L : float  N s/m, viscous leg friction
    speed_max : float  m/s;  current_max : float  A;  voltage_max : float  V
    mass_per_metre : float  kg/m, leg mass per metre of home length
    """

    name: str
    description: str
    rated_force: float
    Kt: float
    Ra: float
    La: float
    R_L: float
    speed_max: float
    current_max: float
    voltage_max: float
    mass_per_metre: float


#: the named DC-motor classes, smallest first (catalogue-typical values, rounded; each
#: holds its rated force at its top speed within its voltage: Ra F/Kt + Kt v <= V_max)
MOTOR_CLASSES: tuple[MotorClass, ...] = (
    MotorClass(
        "micro",
        "12 V coreless DC motor, 0.5 mm lead screw (precision stages)",
        rated_force=10.0, Kt=20.0, Ra=8.0, La=2e-4, R_L=5.0,
        speed_max=0.005, current_max=1.0, voltage_max=12.0, mass_per_metre=0.6,
    ),
    MotorClass(
        "small",
        "24 V brushed DC linear actuator (the class of the papers' rig)",
        rated_force=25.0, Kt=11.0, Ra=10.0, La=1.5e-3, R_L=0.06,
        speed_max=0.1, current_max=2.5, voltage_max=24.0, mass_per_metre=1.0,
    ),
    MotorClass(
        "compact",
        "24 V brushed DC motor, 2 mm lead screw",
        rated_force=300.0, Kt=94.0, Ra=1.0, La=5e-4, R_L=20.0,
        speed_max=0.05, current_max=5.0, voltage_max=24.0, mass_per_metre=3.0,
    ),
    MotorClass(
        "medium",
        "48 V brushed DC servo motor, 5 mm lead ball screw",
        rated_force=3000.0, Kt=125.0, Ra=0.5, La=1e-3, R_L=200.0,
        speed_max=0.2, current_max=40.0, voltage_max=48.0, mass_per_metre=12.0,
    ),
    MotorClass(
        "large",
        "300 V DC servo motor, 10 mm lead ball screw (motion simulators)",
        rated_force=30000.0, Kt=300.0, Ra=0.2, La=2e-3, R_L=2000.0,
        speed_max=0.5, current_max=150.0, voltage_max=300.0, mass_per_metre=60.0,
    ),
)  # fmt: skip

LAYOUTS = ("6-6", "6-3", "3-3")
#: pair centres (deg) of the base and platform joints, and which legs share a platform
#: joint in the 6-3 and 3-3 layouts (legs 1 and 6 meet at 300°, as in [Y12] Fig. 2)
BASE_CENTRES = (0.0, 120.0, 240.0)
PLATFORM_CENTRES = (300.0, 60.0, 180.0)
SHARED_PLATFORM = [[1, 6], [2, 3], [4, 5]]
SHARED_BASE = [[1, 2], [3, 4], [5, 6]]


def _angles(centres, half: float, order) -> list[float]:
    return [float((centres[c] + s * half) % 360.0) for c, s in order]


def joint_angles(layout: str, rb: float, rp: float, sb: float, sp: float):
    """(base angles, platform angles) (6,) in degrees of a layout with pair separations
    (chords) sb, sp (m) on circles of radii rb, rp (m)."""
    hb = np.rad2deg(np.arcsin(sb / (2 * rb)))
    hp = np.rad2deg(np.arcsin(sp / (2 * rp)))
    base = _angles(BASE_CENTRES, hb, [(0, -1), (0, 1), (1, -1), (1, 1), (2, -1), (2, 1)])
    # leg 1 (base 0° − h) and leg 6 (base 240° + h) reach towards the platform pair at 300°
    plat = _angles(PLATFORM_CENTRES, hp, [(0, 1), (1, -1), (1, 1), (2, -1), (2, 1), (0, -1)])
    return base, plat


def _f(v: float) -> str:
    return f"{float(v):.6g}"


def _vec(v) -> str:
    return "[" + ", ".join(_f(x) for x in v) + "]"


def _check(name: str, value: float, lo: float, hi: float, unit: str) -> float:
    if not (np.isfinite(value) and lo < value < hi):
        raise ConfigError(f"{name} = {value:g} {unit} must lie in ({lo:g}, {hi:g}) {unit}")
    return float(value)


def rig_template(
    layout: str,
    *,
    base_radius: float,
    platform_radius: float,
    height: float,
    stroke: float,
    platform_mass: float,
    base_separation: float | None = None,
    platform_separation: float | None = None,
    base_z: float = 0.0,
    platform_z: float = 0.0,
    motor: str | None = None,
    name: str = "new-rig",
) -> str:
    """The text of a complete, commented schema-2 rig file (module docstring).

    Parameters
    ----------
    layout : "6-6", "6-3" or "3-3"
        Six base and six platform joints, six base joints and three shared platform joints,
        or three shared joints on each side.
    base_radius, platform_radius : float
        Radii of the joint circles, m.
    height : float
        Home height of the platform frame above the base frame, m (> 0).
    stroke : float
        Actuator stroke, m, centred at the home leg length.
    platform_mass : float
        kg.
    base_separation, platform_separation : float or None
        Chord between the two joints of a pair, m: required where the layout has pairs
        (base: 6-6 and 6-3; platform: 6-6), refused where its joints are shared.
    base_z, platform_z : float
        Heights of the joints in their frames, m.
    motor : str or None
        A :data:`MOTOR_CLASSES` name; None picks the smallest class rated for twice the
        largest static leg force at home.
    name : str

    Raises
    ------
    ConfigError
        A value out of range, a separation the layout does not take, or a template the
        reader or the model refuses (the message names it).
    """
    if layout not in LAYOUTS:
        raise ConfigError(f"layout {layout!r} is not one of {', '.join(LAYOUTS)}")
    rb = _check("base radius", base_radius, 0.0, 100.0, "m")
    rp = _check("platform radius", platform_radius, 0.0, 100.0, "m")
    h = _check("height", height, 0.0, 1000.0, "m")
    m_p = _check("platform mass", platform_mass, 1e-6, 1e5, "kg")
    needs = {"6-6": (True, True), "6-3": (True, False), "3-3": (False, False)}[layout]
    seps = []
    for side, r, sep, need in (
        ("base", rb, base_separation, needs[0]),
        ("platform", rp, platform_separation, needs[1]),
    ):
        if need and sep is None:
            raise ConfigError(f"layout {layout} needs --{side}-separation (m, > 0)")
        if not need and sep not in (None, 0.0):
            raise ConfigError(
                f"layout {layout} shares its {side} joints: --{side}-separation {sep:g} m "
                "does not apply (leave it out)"
            )
        seps.append(_check(f"{side} separation", sep, 0.0, 2 * r, "m") if need else 0.0)
    base_deg, plat_deg = joint_angles(layout, rb, rp, *seps)
    if not name.isprintable() or not name.strip():
        raise ConfigError(f"name {name!r} must be one line of printable text")
    classes = {c.name: c for c in MOTOR_CLASSES}
    if motor is not None and motor not in classes:
        raise ConfigError(f"motor class {motor!r} is not one of {', '.join(classes)}")

    # the geometry alone, to size the legs and pick the motor from the static leg forces
    A, a = np.deg2rad(base_deg), np.deg2rad(plat_deg)
    b = np.c_[rb * np.cos(A), rb * np.sin(A), np.full(6, base_z)]
    p = np.c_[rp * np.cos(a), rp * np.sin(a), np.full(6, platform_z)]
    home = Pose.identity([0.0, 0.0, h])
    try:
        plat = Platform.from_points(b, p, home=home)
    except HexadynError as exc:  # a degenerate or singular layout: name the inputs
        raise ConfigError(f"layout {layout} with these numbers is not usable: {exc}") from exc
    L = float(plat.inverse_kinematics(home).lengths.max())
    thick = rp / 10.0
    I_P = [m_p * (3 * rp**2 + thick**2) / 12, m_p * (3 * rp**2 + thick**2) / 12, m_p * rp**2 / 2]

    def static_force(mc: MotorClass) -> float:  # largest holding force with mc's legs
        m_leg = mc.mass_per_metre * L
        model = BondGraphModel(
            plat, m_p=m_p, I_P=I_P, m_u=0.4 * m_leg, I_b=m_leg * L**2 / 3, m_g=m_leg, c_g=0.5,
            R_L=mc.R_L, R_theta=0.0, La=mc.La, Ra=mc.Ra, Kt=mc.Kt, g=9.81,
        )  # fmt: skip
        return float(np.abs(model.holding_forces(home)).max())

    if motor is None:
        fits = [c for c in MOTOR_CLASSES if c.rated_force >= 2.0 * static_force(c)]
        if not fits:
            raise ConfigError(
                f"the static leg force {static_force(MOTOR_CLASSES[-1]):.4g} N at home needs "
                f"more than the largest motor class ({MOTOR_CLASSES[-1].rated_force:g} N "
                "rated, twice the static force); give the motor constants by hand"
            )
        mc = fits[0]
    else:
        mc = classes[motor]
    f_static = static_force(mc)
    m_leg = mc.mass_per_metre * L
    lo, hi = L - stroke / 2.0, L + stroke / 2.0
    _check("stroke", stroke, 0.0, 2.0 * L, "m")

    shared_p = SHARED_PLATFORM if layout in ("6-3", "3-3") else None
    shared_b = SHARED_BASE if layout == "3-3" else None
    w: list[str] = []
    add = w.append

    def kv(entry: str, comment: str = "") -> None:  # a key = value line, comment aligned
        add(f"{entry:<39} # {comment}" if comment else entry)

    est = "estimate"
    add(f"# {name}: a {layout} Stewart platform written by `hexadyn new-rig` (docs/rig.md).")
    add("# Lines marked 'estimate' come from stated assumptions, not from the rig: replace")
    add("# them with measured or catalogue values. SI units; angles in degrees.")
    add("version = 2")
    add(f"name = {json.dumps(name, ensure_ascii=False)}")  # a TOML basic string
    add(f'description = "{layout} template: r_b {_f(rb)} m, r_p {_f(rp)} m, {_f(m_p)} kg"')
    add("")
    add("[geometry]")
    kv('legs = "ups"', "extensible (UPS) legs")
    kv(f"base_radius = {_f(rb)}", "m")
    kv(f"platform_radius = {_f(rp)}", "m")
    kv(f"base_angles_deg = {_vec(base_deg)}", "from the base x axis")
    kv(f"platform_angles_deg = {_vec(plat_deg)}", "from the platform x axis")
    if shared_b:
        kv(f"shared_base_joints = {shared_b}", "legs meeting in one base joint")
    if shared_p:
        kv(f"shared_platform_joints = {shared_p}", "legs meeting in one platform joint")
    kv(f"base_z = {_f(base_z)}", "m, base joints in the base frame")
    kv(f"platform_z = {_f(platform_z)}", "m, platform joints in the platform frame")
    kv("com = [0.0, 0.0, 0.0]", f"m, platform COM in the platform frame; {est}")
    add("")
    add("[stroke]                                # inclusive actuator range, centred at home")
    kv(f"min = {_f(lo)}", "m")
    kv(f"max = {_f(hi)}", "m")
    add("")
    add("[home]")
    kv(f"position = [0.0, 0.0, {_f(h)}]", f"m; every home leg length {_f(L)} m")
    kv("angles_deg = [0.0, 0.0, 0.0]", "or quaternion = [x, y, z, w], or matrix = [...]")
    add("")
    add(f"[limits]                                # joint angles from the joint axes; {est}")
    kv("base_joint_deg = 45.0", "deg")
    kv("platform_joint_deg = 45.0", "deg")
    add("")
    add("[model]")
    kv(f"m_p = {_f(m_p)}", "kg, platform")
    kv(f"I_P = {_vec(I_P)}", f"kg m^2 about the COM; {est}: disc of r_p, r_p/10 thick")
    add(f"# legs: uniform, {_f(mc.mass_per_metre)} kg/m x L_home = {_f(m_leg)} kg each; {est}")
    kv(f"m_u = {_f(0.4 * m_leg)}", f"kg, sliding mass; {est}: 0.4 m_leg")
    kv(f"I_b = {_f(m_leg * L**2 / 3)}", f"kg m^2, transverse; {est}: m_leg L^2/3")
    kv(f"m_g = {_f(m_leg)}", f"kg, gravitating leg mass; {est}: m_leg")
    kv("c_g = 0.5", f"COM fraction from the base joint; {est}: uniform")
    add(f"# motor: class {mc.name!r}, {mc.description}; {est}")
    add(f"#   (largest static leg force at home {f_static:.4g} N, rated {_f(mc.rated_force)} N)")
    kv(f"R_L = {_f(mc.R_L)}", f"N s/m, viscous leg friction; {est}")
    kv("R_theta = 0.0", f"N m s/rad, joint friction; {est}")
    kv(f"La = {_f(mc.La)}", f"H, armature inductance; {est}")
    kv(f"Ra = {_f(mc.Ra)}", f"ohm, armature resistance; {est}")
    kv(f"Kt = {_f(mc.Kt)}", f"N/A, force constant (torque constant x 2 pi / lead); {est}")
    kv("gravity = [0.0, 0.0, -9.81]", "m/s^2 in the base frame (tilt it for a tilted base)")
    add("")
    add(f"[actuator]                              # limits of the motor class; {est}")
    kv(f"force_max = {_f(mc.rated_force)}", "N")
    kv(f"speed_max = {_f(mc.speed_max)}", "m/s")
    kv(f"current_max = {_f(mc.current_max)}", "A")
    kv(f"voltage_max = {_f(mc.voltage_max)}", "V")
    add("")
    add("# [payload]                             # optional: a payload fixed to the platform")
    add("# mass = 1.0                            # kg")
    add("# com = [0.0, 0.0, 0.1]                 # m, platform frame")
    add("# inertia = [0.01, 0.01, 0.01]          # kg m^2 about its own COM")
    text = "\n".join(w) + "\n"
    # read it back: the reader and the model must accept every value
    try:
        BondGraphModel(Platform.from_dict(tomllib.loads(text), f"{name} template"))
    except HexadynError as exc:
        raise ConfigError(f"the {layout} template is refused on reading it back: {exc}") from exc
    return text
