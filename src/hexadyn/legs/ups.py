"""The extensible UPS leg of the Stewart platform (seed [Y08] eqs. 4–12, spec §2.1)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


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
        S = joints - base_points
        L = np.sqrt(np.einsum("...i,...i->...", S, S))
        ok = L > 0
        s = S / np.where(ok, L, 1.0)[..., None]
        return L, s, s, ok

    def describe(self) -> str:
        return "UPS (extensible legs; actuator coordinate = leg length L, m)"
