"""The PSS leg of the orthogonal 3-2-1 platform (liu321.md §1.3–§3).

::

      C_i⁰ ──Δl_i e_i──► C_i ─────── rod, length c ─────── B_i = t + R r_i
      (slider hinge at Δl = 0)   (spherical)              (spherical, on the platform)

A linear drive moves the slider hinge C_i = C_i⁰ + Δl_i e_i along a fixed unit axis e_i;
a rigid massless rod of length c joins it to the platform joint B_i.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.errors import GeometryError


@dataclass(frozen=True, eq=False)
class PSSLegs:
    """Six slider–rod legs.

    Parameters
    ----------
    axes : array_like, (6, 3)
        Drive axes e_i in the base frame (normalised on construction).
    rod_lengths : float or array_like (6,)
        Rod length c_i, m.

    The platform's ``base_points`` are the slider hinges at zero drive coordinate, C_i⁰.
    IK (liu321.md §2): w_i = B_i − C_i⁰, Δl_i = e_i·w_i − √(c² − (|w_i|² − (e_i·w_i)²)), the
    branch with the slider on its home side (e_i·(B_i − C_i) > 0). Gradient vector
    (errata, liu321.md §3): a_i = u_i / (u_i · e_i), u_i = (B_i − C_i)/c.
    """

    axes: NDArray[np.float64]
    rod_lengths: NDArray[np.float64] = field(default_factory=lambda: np.full(6, 0.3))
    kind: str = "pss"

    def __post_init__(self) -> None:
        e = np.array(self.axes, dtype=float)
        if e.shape != (6, 3) or not np.all(np.isfinite(e)):
            raise GeometryError(f"PSS drive axes must be a finite (6, 3) array, got {e.shape}")
        n = np.linalg.norm(e, axis=1)
        if np.any(n < 1e-12):
            raise GeometryError(f"PSS drive axis of leg {int(np.argmin(n)) + 1} is zero")
        e = e / n[:, None]
        c = np.broadcast_to(np.array(self.rod_lengths, dtype=float), (6,)).copy()
        if not np.all(np.isfinite(c)) or np.any(c <= 0):
            raise GeometryError(f"PSS rod lengths must be finite and > 0 m, got {c.tolist()}")
        e.setflags(write=False)
        c.setflags(write=False)
        object.__setattr__(self, "axes", e)
        object.__setattr__(self, "rod_lengths", c)

    @classmethod
    def from_arrays(cls, axes: ArrayLike, rod_lengths: ArrayLike) -> PSSLegs:
        return cls(np.asarray(axes, dtype=float), np.asarray(rod_lengths, dtype=float))

    def actuator(
        self, base_points: NDArray[np.float64], joints: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
        """Drive coordinates Δl_i (m) and gradient vectors at platform joints (..., 6, 3).

        Returns (coords, grad, rod unit vectors u_i, reachable). Where rod i cannot reach
        its joint (discriminant ≤ 0, rod perpendicular to its drive) ``reachable`` is False
        and the outputs there are NaN.
        """
        e = self.axes
        c = self.rod_lengths
        w = joints - base_points
        ew = np.einsum("...ki,ki->...k", w, e)  # e_i · w_i, single (6, 3) or batched (N, 6, 3)
        D = c**2 - (np.einsum("...i,...i->...", w, w) - ew**2)
        ok = D > 0
        root = np.sqrt(np.where(ok, D, np.nan))
        dl = ew - root
        u = (w - dl[..., None] * e) / c[:, None]
        ue = root / c  # u·e = √D / c
        grad = u / ue[..., None]
        return dl, grad, u, ok

    def describe(self) -> str:
        return "PSS (slider on a fixed axis + rod of fixed length; coordinate = slider Δl, m)"
