"""The extensible UPS leg of the Stewart platform ([Y08] eqs. 4–12; docs/model.md §3).

The leg equation is written once, as the numba kernel :func:`ups_leg_kernel`; the
kinematics (:mod:`hexadyn.kinematics.ik_kernels`) and :meth:`UPSLegs.actuator` loop over it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexadyn._jit import ijit, jit


@ijit
def ups_leg_kernel(b, P, s, i):
    """Extensible leg i from its base joint b[i] to its platform joint P[i], base frame
    (b, P, s (6, 3)).

    Writes the unit leg vector s_i = S_i / L_i, S_i = P_i − b_i ([Y08] eqs. 5–7), into
    s[i] and returns (L_i, reachable): the leg length L_i = |S_i| (m), the actuator
    coordinate, and L_i > 0. Where L_i = 0 the coordinate has no gradient and s[i] = 0.
    """
    Sx = P[i, 0] - b[i, 0]
    Sy = P[i, 1] - b[i, 1]
    Sz = P[i, 2] - b[i, 2]
    L = np.sqrt(Sx * Sx + Sy * Sy + Sz * Sz)
    ok = L > 0.0
    d = L if ok else 1.0
    s[i, 0] = Sx / d
    s[i, 1] = Sy / d
    s[i, 2] = Sz / d
    return L, ok


@jit
def _ups_rows(b, P, L, s, ok):
    """The kernel over rows: b (6, 3) base joints, P (M, 6, 3) platform joints."""
    for n in range(P.shape[0]):
        for i in range(6):
            L[n, i], ok[n, i] = ups_leg_kernel(b, P[n], s[n], i)


@dataclass(frozen=True)
class UPSLegs:
    """Six extensible legs: base joint b_i to platform joint t + R p_i.

    The actuator coordinate is the leg length L_i = |S_i| (m), S_i = q_i + t − b_i
    ([Y08] eqs. 5–6), and the velocity-gradient vector is s_i = S_i / L_i ([Y08] eq. 7),
    so L̇_i = s_i · Ṗ_i ([Y08] eq. 11).
    """

    kind: str = "ups"

    def actuator(
        self, base_points: NDArray[np.float64], joints: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
        """Coordinates and gradient vectors at platform joints ``joints`` (..., 6, 3), base frame.

        Returns
        -------
        coords : (..., 6)  leg lengths L_i, m
        grad : (..., 6, 3)  s_i, unit leg vectors
        direction : (..., 6, 3)  the leg/rod unit vector (= s_i here)
        reachable : (..., 6)  bool, False where the coordinate is undefined (L_i = 0)
        """
        P = np.asarray(joints, dtype=float)
        rows = np.ascontiguousarray(P).reshape(-1, 6, 3)
        L = np.empty(rows.shape[:2])
        s = np.empty(rows.shape)
        ok = np.empty(rows.shape[:2], dtype=np.bool_)
        _ups_rows(np.array(base_points, dtype=float, order="C"), rows, L, s, ok)
        shape = P.shape[:-1]
        s = s.reshape(P.shape)
        return L.reshape(shape), s, s, ok.reshape(shape)

    def describe(self) -> str:
        return "UPS (extensible legs; actuator coordinate = leg length L, m)"
