"""What ``hexadyn info`` derives from a rig file beyond its geometry: :func:`rig_summary`
(docs/rig.md, "hexadyn info").

At the home pose: the rigid body the model integrates (platform and payload), the gravity
vector, the leg lengths and their stroke margins, the holding forces, currents and voltages
(with their share of the ``[actuator]`` limits), and the modes of the linearised model at
the holding equilibrium (:func:`hexadyn.eigen_analysis`): the papers' pose-frozen Φ and the
full 18-state linearisation, each mode as its natural frequency |λ|/2π (Hz) and damping
ratio −Re λ/|λ|. (Frequencies of the platform on stiff legs belong to the stiffness
analysis.)
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hexadyn.analysis.eigen import eigen_analysis
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.dynamics.two_body import TwoBodyLegs


def _row(values: NDArray, fmt: str = "{:+.5g}") -> str:
    return " ".join(fmt.format(float(v)) for v in values)


def _modes(ev: NDArray[np.complex128], n: int) -> list[str]:
    """The n slowest eigenvalues (smallest |λ|) as 'f Hz (ζ, kind)' entries, a complex pair
    once."""
    ev = ev[np.argsort(np.abs(ev), kind="stable")]
    out = []
    for lam in ev[ev.imag >= 0.0]:  # a complex pair once
        f = abs(lam) / (2 * np.pi)
        zeta = -lam.real / abs(lam) if abs(lam) > 0 else 1.0
        kind = "unstable" if lam.real > 0 else ("oscillatory" if lam.imag > 0 else "real")
        out.append(f"{f:.4g} Hz (ζ {zeta:+.3f}, {kind})")
    return out[:n]


def _limits(name: str, values: NDArray, limit: NDArray | None, unit: str) -> str:
    line = f"  {name:<22}{_row(values)} {unit}"
    if limit is not None:
        share = np.abs(values) / limit
        line += f"  ({100 * share.max():.1f} % of the limit {limit.min():g} {unit})"
    return line


def rig_summary(model: BondGraphModel) -> str:
    """The derived quantities of a rig at its home pose (module docstring), as text."""
    plat = model.platform
    home = plat.home
    p = model.params
    limits = plat.params.get("actuator", {})
    m, c, inertia = model.rigid_body
    legs = "two-body legs" if isinstance(model.legs, TwoBodyLegs) else "the papers' legs"
    lines = [f"dynamics ({legs}, {'voltage and force' if p.has_motor else 'force'} mode):"]
    pl = model.payload
    lines.append(
        f"  rigid body: {m:.6g} kg"
        + (f" (platform {p.m_p:g} kg + payload {pl.mass:g} kg)" if pl is not None else "")
        + f", COM {np.array2string(c, precision=5)} m (platform frame), principal moments "
        f"{np.array2string(np.linalg.eigvalsh(inertia), precision=5)} kg m^2"
    )
    tilt = np.degrees(np.arccos(np.clip(-p.gravity[2] / p.g, -1, 1))) if p.g > 0 else 0.0
    lines.append(
        f"  gravity: {np.array2string(p.gravity, precision=5)} m/s^2, |g| = {p.g:.6g} m/s^2, "
        f"{tilt:.3g} deg from -z"
    )
    if home is None:
        lines.append("  (no home pose: nothing derived at home)")
        return "\n".join(lines)
    L = plat.inverse_kinematics(home).lengths
    lines.append(f"  home leg lengths (m):  {_row(L, '{:.5f}')}")
    if plat.stroke is not None:
        margin = np.minimum(L - plat.stroke[:, 0], plat.stroke[:, 1] - L)
        lines.append(f"  stroke margins (m):    {_row(margin, '{:.5f}')}")
    F = model.holding_forces(home)
    lines.append(_limits("holding forces", F, limits.get("force_max"), "N"))
    if not p.has_motor:
        lines.append("  no motor constants (La, Ra, Kt): holding currents, voltages and the")
        lines.append("  linearised modes need them")
        return "\n".join(lines)
    lines.append(_limits("holding currents", F / p.Kt, limits.get("current_max"), "A"))
    lines.append(_limits("holding voltages", p.Ra * F / p.Kt, limits.get("voltage_max"), "V"))
    ea = eigen_analysis(model, home)
    lines.append(
        "  linearised at the holding equilibrium (natural frequency |λ|/2π, damping ratio):"
    )
    lines.append(
        "    Φ (pose frozen), mechanical: " + "; ".join(_modes(ea.mechanical_eigenvalues, 6))
    )
    mech = ea.full_eigenvalues[np.argsort(np.abs(ea.full_eigenvalues))[:12]]
    lines.append("    full linearisation, slowest: " + "; ".join(_modes(mech, 6)))
    lines.append(f"    {ea.statement()}")
    return "\n".join(lines)
