"""Exceptions raised by hexadyn.

Every error hexadyn raises on purpose derives from :class:`HexadynError`, so a caller (and the
CLI) can catch one type. Messages name the offending value and the limit it broke.
"""

from __future__ import annotations


class HexadynError(Exception):
    """Base class of every hexadyn error."""


class GeometryError(HexadynError, ValueError):
    """Malformed or degenerate mechanism geometry (joint points, strokes, layout)."""


class ConfigError(HexadynError, ValueError):
    """A geometry/parameter file or preset is missing, malformed or has bad keys."""


class KinematicsError(HexadynError, ValueError):
    """A pose or leg-length request that cannot be met (unreachable, non-convergent FK)."""


class WorkspaceError(KinematicsError):
    """A pose outside the workspace: a stroke or joint-angle limit is broken."""


class SingularityError(KinematicsError):
    """A configuration at (or too near) a singularity of the leg Jacobian."""


class ParameterError(HexadynError, ValueError):
    """A physical parameter outside its valid range (negative mass, zero inductance, ...)."""


class StateError(HexadynError, ValueError):
    """A state or input vector of the wrong shape or with non-finite entries."""


class SimulationError(HexadynError, RuntimeError):
    """A simulation that could not be started or failed in the solver."""
