"""The papers' four open-loop voltage scenarios ([Y12] §3.1, Fig. 13).

==========  ==========================  ==========================================
scenario    legs at 3.662 V (extend)    the others at 3.357 V (the paper's hold)
==========  ==========================  ==========================================
1           1, 2, 3, 4, 5, 6            –                       (Fig. 13a, Fig. 14)
2           1, 6                        2, 3, 4, 5              (Fig. 13b, Fig. 15)
3           2, 3                        1, 4, 5, 6              (Fig. 13c, Fig. 16)
4           4, 5                        1, 2, 3, 6              (Fig. 13d, Fig. 17)
==========  ==========================  ==========================================

Each pair shares one platform joint (legs 1–6 at 300°, 2–3 at 60°, 4–5 at 180°;
docs/model.md §13).
Runs start at home, at rest, with the holding currents of the start pose
(:func:`initial_state`). Scenario 3 is scenario 2 mirrored in the x–z plane: y, A_x and A_z
change sign and legs 1…6 map to 2, 1, 6, 5, 4, 3 (:data:`MIRROR_Y`).

The paper's reported responses (Figs. 14–17, text of [Y12] §3.1) are in :data:`PAPER`, with
the tilts in the papers' printed-matrix angle convention (``"paper"``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexadyn.errors import SimulationError
from hexadyn.pose import Pose
from hexadyn.simulation.derived_problem import uses_derived
from hexadyn.simulation.driver import simulate
from hexadyn.simulation.hold import hold_state
from hexadyn.simulation.inputs import Constant
from hexadyn.simulation.result import SimulationResult

#: the paper's extension and holding voltages, V ([Y12] §3.1)
V_EXTEND = 3.662
V_HOLD = 3.357

#: legs (1-based) driven at V_EXTEND in each scenario
EXTENDED_LEGS: dict[int, tuple[int, ...]] = {
    1: (1, 2, 3, 4, 5, 6),
    2: (1, 6),
    3: (2, 3),
    4: (4, 5),
}

#: mirror y → −y of the yildiz2012 layout: leg k ↔ MIRROR_Y[k − 1] (1-based)
MIRROR_Y: tuple[int, ...] = (2, 1, 6, 5, 4, 3)

#: the paper's reported responses ([Y12] §3.1, Figs. 14–17): rise in z (m) and tilts (rad)
#: about x and y in the papers' printed-matrix convention; None where the paper gives none
PAPER: dict[int, dict[str, float | None]] = {
    1: {"dz": None, "A_x": 0.0, "A_y": 0.0},  # "pure z": elevates only on the z axis
    2: {"dz": 0.027, "A_x": 0.3, "A_y": 0.2},
    3: {"dz": 0.030, "A_x": -0.4, "A_y": 0.2},
    4: {"dz": 0.038, "A_x": None, "A_y": -0.4},
}

FIGURE = {1: "Fig. 14", 2: "Fig. 15", 3: "Fig. 16", 4: "Fig. 17"}


@dataclass(frozen=True)
class Scenario:
    """One of the papers' scenarios.

    Attributes
    ----------
    number : 1..4
    voltages : (6,) V, constant armature voltages
    extended : the legs (1-based) at 3.662 V
    figure : the paper's figure of the response
    """

    number: int
    voltages: NDArray[np.float64]
    extended: tuple[int, ...]
    figure: str

    @property
    def name(self) -> str:
        return f"scenario {self.number}"

    @property
    def inputs(self) -> Constant:
        """The constant voltage schedule for :func:`~hexadyn.simulate`."""
        return Constant(self.voltages, kind="voltage")

    def describe(self) -> str:
        legs = ", ".join(map(str, self.extended))
        held = [k for k in range(1, 7) if k not in self.extended]
        rest = f", legs {', '.join(map(str, held))} at {V_HOLD} V" if held else ""
        return f"scenario {self.number} ({self.figure}): legs {legs} at {V_EXTEND} V{rest}"


def scenario(n: int) -> Scenario:
    """The papers' scenario ``n`` (1–4) as named constant voltage inputs ([Y12] Fig. 13).

    Examples
    --------
    >>> scenario(2).voltages
    array([3.662, 3.357, 3.357, 3.357, 3.357, 3.662])
    """
    if n not in EXTENDED_LEGS:
        raise SimulationError(f"scenario must be 1, 2, 3 or 4 ([Y12] Fig. 13), got {n!r}")
    v = np.full(6, V_HOLD)
    for k in EXTENDED_LEGS[n]:
        v[k - 1] = V_EXTEND
    v.setflags(write=False)
    return Scenario(n, v, EXTENDED_LEGS[n], FIGURE[n])


START_POSES = ("home", "minimum")


def minimum_length_pose(platform) -> Pose:
    """The pose with every leg at its stroke minimum (forward kinematics from home); for the
    ``yildiz2012`` rig t = (0, 0, 0.349253) m, R = E, the unpowered rest position."""
    if platform.stroke is None:
        raise SimulationError("start='minimum' needs leg strokes; this platform has none")
    return platform.forward_kinematics(platform.stroke[:, 0].copy())


def initial_state(model, start: str = "home", mode: str = "voltage") -> NDArray[np.float64]:
    """The scenarios' start: at rest with the holding currents of the start pose (19,); for
    a model with another actuator in voltage mode its holding state in the layout of
    ``model.state_names`` (:func:`hexadyn.simulation.hold.hold_state`).

    Parameters
    ----------
    start : "home" (default) or "minimum" (every leg at its stroke minimum, the paper's
        probable start, docs/model.md §12)
    mode : "voltage" (default) or "force" (the compiled model's 19 entries, whatever the
        actuator: force mode drives the legs' ports)
    """
    if start == "minimum":
        pose = minimum_length_pose(model.platform)
    elif start != "home":
        raise SimulationError(f"start must be one of {', '.join(START_POSES)}, got {start!r}")
    else:
        pose = model.platform.home
        if pose is None:
            raise SimulationError("the scenarios start at home, but this platform has no home pose")
    if uses_derived(model, mode):
        return hold_state(model, pose).x
    return model.state(pose)


def calibrate_leg_gravity(model, pose: Pose, voltage: float = V_HOLD):
    """A copy of ``model`` whose gravitating leg mass m_g makes ``voltage`` (V, mean over the
    legs) hold ``pose`` at rest, as the ``yildiz2012`` preset is calibrated at home
    (docs/model.md §14). The holding voltage is affine in m_g, so two evaluations solve it
    exactly. At the minimum-length pose of ``yildiz2012`` this gives m_g ≈ 0.1651 kg
    (docs/model.md §12).
    """
    m0 = float(model.params.m_g)
    m1 = m0 + 0.1
    v0 = float(np.mean(model.holding_voltages(pose)))
    v1 = float(np.mean(model.with_params(m_g=m1).holding_voltages(pose)))
    mg = m0 + (voltage - v0) * (m1 - m0) / (v1 - v0)
    if not mg >= 0.0:
        raise SimulationError(
            f"no non-negative leg mass makes {voltage} V hold this pose (m_g would be {mg:.4g} kg)"
        )
    return model.with_params(m_g=mg)


def run_scenario(
    model, n: int, duration: float = 2.0, *, start: str = "home", **kwargs
) -> SimulationResult:
    """Simulate scenario ``n`` from :func:`initial_state` (``start``) for ``duration`` s.

    Keyword arguments go to :func:`~hexadyn.simulate` (method, rtol, stop_at_stroke, ...).

    Examples
    --------
    >>> import hexadyn as hd
    >>> res = run_scenario(hd.BondGraphModel(hd.preset("yildiz2012")), 1, 3.0)
    >>> res.message
    'stopped: legs 1, 2, 3, 4, 5, 6 reached their stroke maximum 0.45 m at t = 1.797789 s'
    """
    sc = scenario(n)
    where = "" if start == "home" else f", from the {start}-length pose"
    kwargs.setdefault("description", f"{sc.describe()} on {model.platform.name}{where}")
    return simulate(model, initial_state(model, start), sc.inputs, duration, **kwargs)


def mirror_y(pose: NDArray[np.float64], legs: NDArray[np.float64] | None = None):
    """Mirror time-first signals y → −y: pose (N, 6) [x, y, z, A_x, A_y, A_z] (xyz or paper
    convention) flips y, A_x and A_z; leg signals (N, 6) are permuted by :data:`MIRROR_Y`.

    Returns the mirrored pose, or (pose, legs) when ``legs`` is given.
    """
    p = np.array(pose, dtype=float)
    p[..., [1, 3, 5]] *= -1.0
    if legs is None:
        return p
    perm = [k - 1 for k in MIRROR_Y]
    return p, np.asarray(legs)[..., perm]
