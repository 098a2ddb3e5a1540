"""The augmented state of a run and the data vector it hands its compiled functions.

The generic Radau IIA integrator (:mod:`hexadyn.simulation.radau5`) passes one float64
vector ``data`` to every function of the problem, untouched. A simulation packs into it
the input of the current segment, the limits of its stop events, the platform geometry and
the model's parameters::

    [0]        mode: 0 voltages (V), 1 leg forces (N)
    [1:4]      ta, tb (s), linear (0/1): the input piece of the segment
    [4:10]     va (6,)   u(t) = (1 − w) va + w vb, w = (t − ta)/(tb − ta) if linear,
    [10:16]    vb (6,)   else u(t) = va (V or N)
    [16]       1 if the stroke event is on, else 0
    [17]       log10 of the condition-number limit of the singularity event
    [18:30]    stroke (6, 2) row-major: [L_min, L_max] per leg, m
    [30:48]    base joints b (6, 3), m        } the model's kernel data
    [48:66]    platform joints p (6, 3), m    } (BondGraphModel.kernel_data, read by
    [66:]      model parameters prm           } hexadyn.dynamics.model_kernels)

:func:`input_at` evaluates the input inside compiled code; :func:`pack` builds the vector
and :func:`set_piece` / :func:`set_input` change the input between segments or calls.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn._jit import ijit
from hexadyn.simulation.inputs import LinearPiece

#: the augmented state y (21,) = [x (19) | E_in, E_diss]: the model's states and the two
#: energy states, the integrals of the input and of the dissipated power (J)
N_AUG = 21
E_IN, E_DISS = 19, 20

MODE = 0
PIECE_TA, PIECE_TB, PIECE_LINEAR = 1, 2, 3
PIECE_VA = slice(4, 10)
PIECE_VB = slice(10, 16)
STROKE_ON = 16
LOG_COND_LIMIT = 17
STROKE_FIRST = 18  # [L_min, L_max] of leg i at STROKE_FIRST + 2i, + 2i + 1
STROKE = slice(STROKE_FIRST, STROKE_FIRST + 12)
KERNEL = 30  # the model's kernel data from here on
BASE = slice(30, 48)
PLATFORM = slice(48, 66)

#: the integer mode codes of the kernels
MODE_CODE = {"voltage": 0, "force": 1}


@ijit
def input_at(t, data, u):
    """u (6,) ← the input of the segment at time t (s), from ``data``'s piece."""
    if data[PIECE_LINEAR] != 0.0:
        ta = data[PIECE_TA]
        w = (t - ta) / (data[PIECE_TB] - ta)
        for i in range(6):
            u[i] = (1.0 - w) * data[4 + i] + w * data[10 + i]
    else:
        for i in range(6):
            u[i] = data[4 + i]


def pack(
    platform,
    mode: str,
    *,
    stroke: ArrayLike | None,
    cond_limit: float,
    kernel_data: ArrayLike | None = None,
) -> NDArray[np.float64]:
    """The data vector of a run.

    Parameters
    ----------
    platform : hexadyn.Platform (UPS legs): base and platform joints
    mode : "voltage" or "force"
    stroke : (6, 2) m, the limits of the stroke event, or None (no stroke event)
    cond_limit : the condition-number limit of the singularity event (> 1)
    kernel_data : (k,) the model's kernel data (``BondGraphModel.kernel_data``: b, p, prm),
        or None for models run from Python (then b and p from the platform, no prm)
    """
    n = KERNEL + (36 if kernel_data is None else np.size(kernel_data))
    data = np.zeros(n)
    data[MODE] = MODE_CODE[mode]
    if stroke is not None:
        data[STROKE_ON] = 1.0
        data[STROKE] = np.asarray(stroke, dtype=float).reshape(12)
    data[LOG_COND_LIMIT] = math.log10(cond_limit)
    if kernel_data is not None:
        data[KERNEL:] = np.asarray(kernel_data, dtype=float).reshape(-1)
    else:
        data[BASE] = np.asarray(platform.base_points, dtype=float).reshape(18)
        data[PLATFORM] = np.asarray(platform.platform_points, dtype=float).reshape(18)
    return data


def set_piece(data: NDArray[np.float64], piece: LinearPiece) -> None:
    """Put the input piece of a segment into ``data``."""
    data[PIECE_TA], data[PIECE_TB] = piece.ta, piece.tb
    data[PIECE_LINEAR] = 1.0 if piece.linear else 0.0
    data[PIECE_VA] = piece.va
    data[PIECE_VB] = piece.vb


def set_input(data: NDArray[np.float64], u: NDArray[np.float64]) -> None:
    """Hold the input u (6,) (a callable's value at the current call) in ``data``."""
    data[PIECE_LINEAR] = 0.0
    data[PIECE_VA] = u
