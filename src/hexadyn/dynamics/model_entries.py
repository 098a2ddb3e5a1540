"""The compiled entry points of :mod:`hexadyn.dynamics.model_kernels` and
:mod:`hexadyn.dynamics.model_pose_kernels` that :class:`hexadyn.BondGraphModel` calls, and
the hexadyn errors of the kernels' status codes.

An entry point is the compiled function of one kernel for the canonical argument types
(float64 arrays, an int mode; read-only arrays for a Pose's position and rotation): calling
it skips numba's per-call type dispatch. It does not check its arguments' types, so the
model passes it only float64 arrays (a dtype test), and the kernel checks the layout
(strides) and returns BAD_LAYOUT for a strided view; the model then converts the arguments
and calls the kernel itself (non-arrays, e.g. lists, raise TypeError at the entry).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

import hexadyn.dynamics.model_kernels as K
import hexadyn.dynamics.model_pose_kernels as KP
from hexadyn.dynamics.params import (
    BAD_INPUT,
    BAD_SHAPE,
    BAD_STATE,
    DATA_BASE,
    DATA_PLATFORM,
    DATA_PRM,
    I_P,
    KT,
    LA,
    M_P,
    N_DATA,
    NOT_PD,
    RA,
    SINGULAR_KL,
    SPIN,
    ZERO_LEG,
    ZERO_QUAT,
)
from hexadyn.dynamics.state import N_INPUT, N_STATE
from hexadyn.errors import HexadynError, SingularityError, StateError

#: the names of the (x, u) arguments in the model's error messages, voltage and force mode
VOLTAGE_ARGS = ("state x", "input u (voltages)")
FORCE_ARGS = ("state x", "leg forces F")
ZERO6 = np.zeros(6)  # a zero twist, acceleration or input (read, never written)


def entry_point(kernel, args: tuple):
    """The compiled entry of ``kernel`` for the types of ``args`` (C-contiguous float64
    arrays, int mode): calling it skips numba's per-call type dispatch (~0.3 µs). Arguments
    of other types raise TypeError there; the callers then convert and call ``kernel``."""
    kernel(*args)  # compile, or load from the cache
    try:
        import numba

        sig = tuple(numba.typeof(a) for a in args)
        return kernel.overloads[sig].entry_point
    except (AttributeError, KeyError):  # NUMBA_DISABLE_JIT=1: a plain function
        return kernel


def _readonly(a: NDArray[np.float64]) -> NDArray[np.float64]:
    a.setflags(write=False)  # Pose arrays are read-only
    return a


def _example(kind: str) -> tuple:
    """Arguments of the canonical types for an entry point: a regular hexagonal platform
    1 m above its base, unit parameters (the values only need to evaluate cleanly)."""
    ang = np.arange(6) * (np.pi / 3.0)
    ring = np.column_stack([np.cos(ang), np.sin(ang), np.zeros(6)])
    data = np.zeros(N_DATA)
    data[DATA_BASE:DATA_PLATFORM] = ring.ravel()
    data[DATA_PLATFORM:DATA_PRM] = 0.5 * ring.ravel()
    for slot in (M_P, LA, RA, KT):
        data[DATA_PRM + slot] = 1.0
    data[DATA_PRM + I_P : DATA_PRM + I_P + 9] = np.eye(3).ravel()
    x = np.zeros(N_STATE)
    x[2], x[3] = 1.0, 1.0
    u, ws = np.zeros(N_INPUT), np.zeros(K.N_WS)
    if kind == "state":
        return (x, u, data, 0, np.empty(N_STATE), ws)
    if kind == "aug":
        return (x, u, data, 0, np.empty(N_STATE + 2), ws)
    if kind == "jacobian":
        return (x, u, data, 0, np.empty((N_STATE, N_STATE)), ws)
    if kind == "energy":
        return (x, u, data, 0, np.empty(3), np.empty(3), ws)
    t, R = _readonly(np.array([0.0, 0.0, 1.0])), _readonly(np.eye(3))
    if kind == "forward":
        return (t, R, np.zeros(6), np.zeros(6), data, np.empty(6), ws)
    return (t, R, np.zeros(6), np.zeros(6), data, np.empty(6), np.empty(6), ws)  # inverse


class EntryPoints:
    """The kernels' compiled entry points, made on first use and shared by every model."""

    _SPECS = {
        "rhs": (K.rhs_entry, "state"),
        "rhs_aug": (K.rhs_aug_entry, "aug"),
        "jacobian": (K.jacobian_entry, "jacobian"),
        "energy_power": (K.energy_power_entry, "energy"),
        "forward": (KP.forward_dynamics_entry, "forward"),
        "inverse": (KP.inverse_dynamics_entry, "inverse"),
    }

    def __getattr__(self, name: str):
        if name not in self._SPECS:
            raise AttributeError(name)
        kernel, kind = self._SPECS[name]
        ep = entry_point(kernel, _example(kind))
        setattr(self, name, ep)
        return ep

    def kernel(self, name: str):
        """The dispatcher behind an entry point (any argument types)."""
        return self._SPECS[name][0]


#: the entry points (one set per process)
EP = EntryPoints()


def raise_status(st: int, info: float, a, b, names: tuple[str, str], spin=None) -> None:
    """Raise the hexadyn error of kernel status ``st``.

    Parameters
    ----------
    st : a status of :mod:`hexadyn.dynamics.params` (not OK)
    info : ``ws[0]`` of the kernel: the bad index, the Hadamard ratio of K^L
    a, b : the two checked arguments (state and input, twist and forces, ...)
    names : their names in the messages
    spin : callable raising the spin error (status SPIN), or None
    """
    if st == BAD_STATE or st == BAD_INPUT:
        name, arr = (names[0], a) if st == BAD_STATE else (names[1], b)
        k = int(info)
        raise StateError(f"{name}[{k}] = {np.asarray(arr)[k]} is not finite")
    if st == ZERO_QUAT:
        raise StateError(f"state quaternion {np.asarray(a)[3:7].tolist()} is zero")
    if st == BAD_SHAPE:
        n = N_STATE if names[0].startswith("state") else 6
        raise StateError(
            f"{names[0]} and {names[1]} have shapes {np.shape(a)} and {np.shape(b)}; "
            f"expected ({n},) and (6,)"
        )
    if st == SINGULAR_KL:
        raise SingularityError(
            f"leg Jacobian K^L is singular at this state (|det K^L|/Π|K^L_i| = {info:.3e} "
            f"< {K.SINGULAR_HADAMARD:.0e})"
        )
    if st == NOT_PD:
        raise SingularityError(
            "the virtual inertia Ĩ is singular at this state (the leg model's inertia "
            "is not positive definite)"
        )
    if st == ZERO_LEG:
        raise SingularityError("a leg has zero length at this state")
    if st == SPIN and spin is not None:
        spin()
    raise HexadynError(f"compiled kernel failed with status {st}")  # pragma: no cover
