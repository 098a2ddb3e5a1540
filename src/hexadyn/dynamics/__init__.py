"""The papers' dynamic model (spec yildiz-model.md §3–§5): bond-graph bookkeeping, leg
inertia models, DC motors, :class:`BondGraphModel` and its linearisations."""

from .bondgraph import (
    LegKinematics,
    inertia_matrix,
    inertial_velocity_matrix,
    inertial_velocity_matrix_rate,
    leg_kinematics,
)
from .leg_inertia import LegInertiaModel, PaperLegs
from .model import (
    CURRENT,
    INPUT_NAMES,
    N_STATE,
    OMEGA,
    POS,
    QUAT,
    STATE_NAMES,
    TWIST,
    VEL,
    BondGraphModel,
    Energy,
    InverseDynamics,
    Power,
)
from .params import ModelParams

__all__ = [
    "CURRENT",
    "INPUT_NAMES",
    "N_STATE",
    "OMEGA",
    "POS",
    "QUAT",
    "STATE_NAMES",
    "TWIST",
    "VEL",
    "BondGraphModel",
    "Energy",
    "InverseDynamics",
    "LegInertiaModel",
    "LegKinematics",
    "ModelParams",
    "PaperLegs",
    "Power",
    "inertia_matrix",
    "inertial_velocity_matrix",
    "inertial_velocity_matrix_rate",
    "leg_kinematics",
]
