"""The PSS leg of the orthogonal 3-2-1 platform ([L12]; docs/orthogonal.md).

::

      C_i⁰ ──Δl_i e_i──► C_i ─────── rod, length c ─────── B_i = t + R r_i
      (slider hinge at Δl = 0)   (spherical)              (spherical, on the platform)

A linear drive moves the slider hinge C_i = C_i⁰ + Δl_i e_i along a fixed unit axis e_i;
a rigid massless rod of length c joins it to the platform joint B_i. The leg equation is
written once, as the numba kernel :func:`pss_leg_kernel`; the kinematics
(:mod:`hexadyn.kinematics.ik_kernels`) and :meth:`PSSLegs.actuator` loop over it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn._jit import ijit, jit
from hexadyn.errors import GeometryError


@ijit
def pss_leg_kernel(b, e, c, P, u, grad, i):
    """Slider–rod leg i (arrays (6, 3), c (6,)): slider hinge at zero stroke b[i] = C_i⁰,
    unit drive axis e[i], rod length c[i] (m), platform joint P[i], base frame.

    w = P_i − C_i⁰, Δl_i = e_i·w − √D with D = c_i² − (|w|² − (e_i·w)²): the branch with
    the slider on its home side, e_i·(P_i − C_i) > 0, C_i = C_i⁰ + Δl_i e_i. Writes the rod
    unit vector u_i = (P_i − C_i)/c_i into u[i] and the gradient vector a_i = u_i / (u_i·e_i)
    (Δl̇_i = a_i·Ṗ_i) into grad[i]; returns (Δl_i (m), reachable). Where the rod cannot reach
    its joint (D ≤ 0: the rod would be perpendicular to its drive) the outputs are NaN and
    reachable is False.
    """
    ex, ey, ez, ci = e[i, 0], e[i, 1], e[i, 2], c[i]
    wx, wy, wz = P[i, 0] - b[i, 0], P[i, 1] - b[i, 1], P[i, 2] - b[i, 2]
    ew = ex * wx + ey * wy + ez * wz
    D = ci * ci - ((wx * wx + wy * wy + wz * wz) - ew * ew)
    ok = D > 0.0
    root = np.sqrt(D) if ok else np.nan
    dl = ew - root
    ux, uy, uz = (wx - dl * ex) / ci, (wy - dl * ey) / ci, (wz - dl * ez) / ci
    u[i, 0], u[i, 1], u[i, 2] = ux, uy, uz
    ue = root / ci  # u·e = √D / c
    grad[i, 0], grad[i, 1], grad[i, 2] = ux / ue, uy / ue, uz / ue
    return dl, ok


@jit
def _pss_rows(b, e, c, P, dl, u, grad, ok):
    """The kernel over rows: b, e (6, 3), c (6,), platform joints P (M, 6, 3)."""
    for n in range(P.shape[0]):
        for i in range(6):
            dl[n, i], ok[n, i] = pss_leg_kernel(b, e, c, P[n], u[n], grad[n], i)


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
    Inverse kinematics and the gradient vector a_i = u_i / (u_i · e_i), u_i = (B_i − C_i)/c:
    :func:`pss_leg_kernel` (docs/orthogonal.md).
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
        P = np.asarray(joints, dtype=float)
        rows = np.ascontiguousarray(P).reshape(-1, 6, 3)
        dl = np.empty(rows.shape[:2])
        u = np.empty(rows.shape)
        grad = np.empty(rows.shape)
        ok = np.empty(rows.shape[:2], dtype=np.bool_)
        _pss_rows(
            np.array(base_points, dtype=float, order="C"),
            np.array(self.axes),
            np.array(self.rod_lengths),
            rows,
            dl,
            u,
            grad,
            ok,
        )
        shape = P.shape[:-1]
        return dl.reshape(shape), grad.reshape(P.shape), u.reshape(P.shape), ok.reshape(shape)

    def describe(self) -> str:
        return "PSS (slider on a fixed axis + rod of fixed length; coordinate = slider Δl, m)"
