"""The papers' dynamic model (docs/model.md): bond-graph bookkeeping, the leg models
(papers' legs, two-body legs), DC motors, :class:`BondGraphModel` and its linearisations."""

from hexadyn.dynamics.leg_inertia import PaperLegs
from hexadyn.dynamics.leg_motion import (
    LegKinematics,
    inertia_matrix,
    inertial_velocity_matrix,
    inertial_velocity_matrix_rate,
    leg_kinematics,
)
from hexadyn.dynamics.model import (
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
from hexadyn.dynamics.params import ModelParams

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
    "LegKinematics",
    "ModelParams",
    "PaperLegs",
    "Power",
    "inertia_matrix",
    "inertial_velocity_matrix",
    "inertial_velocity_matrix_rate",
    "leg_kinematics",
]
