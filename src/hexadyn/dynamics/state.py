"""The 19-entry state of :class:`hexadyn.BondGraphModel` and the results of its energy and
inverse-dynamics methods (docs/model.md §2, §9).

State layout (``x``; use the slice constants)::

    x = [ t (3) | quaternion (w, x, y, z) (4) | ω (3) | ṫ (3) | i (6) ]
          POS      QUAT  (scalar first!)        OMEGA   VEL     CURRENT
                                                 └── TWIST ──┘
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.errors import StateError

#: slices of the 19-entry state
POS = slice(0, 3)
QUAT = slice(3, 7)
OMEGA = slice(7, 10)
VEL = slice(10, 13)
TWIST = slice(7, 13)
CURRENT = slice(13, 19)
N_STATE = 19
#: number of inputs (armature voltages, V)
N_INPUT = 6

#: labels of the 19 states and of the 6 inputs
STATE_NAMES: tuple[str, ...] = (
    "t_x",
    "t_y",
    "t_z",
    "q_w",
    "q_x",
    "q_y",
    "q_z",
    "omega_x",
    "omega_y",
    "omega_z",
    "v_x",
    "v_y",
    "v_z",
    *(f"i_{k}" for k in range(1, 7)),
)
INPUT_NAMES: tuple[str, ...] = tuple(f"V_{k}" for k in range(1, 7))


@dataclass(frozen=True)
class Energy:
    """Stored energies at a state, J."""

    kinetic: float
    potential: float
    magnetic: float

    @property
    def total(self) -> float:
        """kinetic + potential + magnetic, J."""
        return self.kinetic + self.potential + self.magnetic

    def as_dict(self) -> dict[str, float]:
        return {
            "kinetic": self.kinetic,
            "potential": self.potential,
            "magnetic": self.magnetic,
            "total": self.total,
        }


@dataclass(frozen=True)
class Power:
    """Power flows at a state and input, W.

    ``input`` = Σ V_i i_i; ``resistive`` = Ra Σ i²; ``friction`` = R_L Σ L̇² + R_θ Σ |θ̇|²;
    ``dissipation`` = resistive + friction. d(Energy.total)/dt = input − dissipation.
    """

    input: float
    resistive: float
    friction: float

    @property
    def dissipation(self) -> float:
        """resistive + friction, W."""
        return self.resistive + self.friction

    def as_dict(self) -> dict[str, float]:
        return {
            "input": self.input,
            "resistive": self.resistive,
            "friction": self.friction,
            "dissipation": self.dissipation,
        }


@dataclass(frozen=True, eq=False)
class InverseDynamics:
    """Leg forces (N), motor currents (A) and armature voltages (V) that realise an
    acceleration at a state, each (6,)."""

    forces: NDArray[np.float64]
    currents: NDArray[np.float64]
    voltages: NDArray[np.float64]


def vector(name: str, value: ArrayLike, n: int) -> NDArray[np.float64]:
    """``value`` as a C-contiguous float64 (n,) vector; StateError naming ``name`` for a
    non-numeric, mis-shaped or non-finite value."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise StateError(f"{name} must be numeric with shape ({n},): {exc}") from exc
    if a.shape != (n,):
        raise StateError(f"{name} must have shape ({n},), got {a.shape}")
    if not np.all(np.isfinite(a)):
        k = int(np.flatnonzero(~np.isfinite(a))[0])
        raise StateError(f"{name}[{k}] = {a[k]} is not finite")
    return np.ascontiguousarray(a)


def contiguous(name: str, value: ArrayLike, shape: tuple[int, ...]) -> NDArray[np.float64]:
    """A C-contiguous float64 array of ``shape`` (values unchecked: the kernels check)."""
    try:
        a = np.ascontiguousarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise StateError(f"{name} must be numeric with shape {shape}: {exc}") from exc
    if a.shape != shape:
        raise StateError(f"{name} must have shape {shape}, got {a.shape}")
    return a
