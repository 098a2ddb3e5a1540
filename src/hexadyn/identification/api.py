"""The public names of the identification package (re-exported as ``hd.*``)."""

from hexadyn.identification.excitation import ExcitationTrajectory, excitation_trajectory
from hexadyn.identification.identify import identify
from hexadyn.identification.measurement import Measurement
from hexadyn.identification.result import IdentificationResult

__all__ = [
    "ExcitationTrajectory",
    "IdentificationResult",
    "Measurement",
    "excitation_trajectory",
    "identify",
]
