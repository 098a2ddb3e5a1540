"""A payload on the platform, and the one rigid body the model kernels see.

The platform (mass m_p, COM c_p, inertia I_P about c_p, all in the platform frame) and a
payload rigidly fixed to it (mass m_l, COM c_l, inertia I_l about c_l) move as one rigid
body with (docs/rig.md, "Payload"; the parallel-axis theorem)::

    m = m_p + m_l,     c = (m_p c_p + m_l c_l) / m,
    I = Σ_k I_k + m_k (|d_k|² E₃ − d_k d_kᵀ),     d_k = c_k − c.

:func:`rigid_body` computes it; :func:`hexadyn.dynamics.params.pack` stores (m, c, I) in the
kernels' ``M_P``, ``COM`` and ``I_P`` slots, so a payload changes the data vector only, never
the platform or its parameters.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.errors import ParameterError
from hexadyn.parameters import check_realisable

__all__ = ["Payload", "rigid_body"]


def _vector3(name: str, value: ArrayLike) -> NDArray[np.float64]:
    try:
        a = np.array(value, dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"{name} = {value!r} is not three numbers (m)") from exc
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ParameterError(f"{name} must be three finite numbers (m), got {a.tolist()}")
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Payload:
    """A rigid payload fixed to the platform.

    Parameters
    ----------
    mass : float
        kg, ≥ 0 (at most 1e5 kg).
    com : (3,) array_like
        Its centre of mass in the platform frame (the frame of the platform points), m.
    inertia : (3,) or (3, 3) array_like, optional
        Its inertia about its own COM in the platform frame, kg m² (three principal values
        or a symmetric matrix; positive semi-definite, principal moments obeying the
        triangle inequality). Default 0: a point mass.

    Examples
    --------
    >>> import hexadyn as hd
    >>> model = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> heavy = model.with_payload(hd.Payload(0.5, [0.0, 0.0, 0.05], [1e-4, 1e-4, 1e-4]))
    >>> bool(heavy.holding_voltages(heavy.platform.home)[0] > 3.357)
    True
    """

    mass: float
    com: NDArray[np.float64]
    inertia: NDArray[np.float64] | float = 0.0

    def __post_init__(self) -> None:
        try:
            m = float(self.mass)
        except (TypeError, ValueError) as exc:
            raise ParameterError(f"payload mass = {self.mass!r} is not a number (kg)") from exc
        if not (np.isfinite(m) and 0.0 <= m <= 1e5):
            raise ParameterError(f"payload mass = {m:g} kg is outside its range [0, 100000] kg")
        object.__setattr__(self, "mass", m)
        object.__setattr__(self, "com", _vector3("payload com", self.com))
        I = np.array(self.inertia, dtype=float)
        if I.ndim == 0:
            I = np.full(3, float(I))
        if I.shape == (3,):
            I = np.diag(I)
        if I.shape != (3, 3) or not np.all(np.isfinite(I)):
            raise ParameterError(
                f"payload inertia must be 3 principal values or a 3×3 matrix (kg m^2), got "
                f"{np.asarray(self.inertia).tolist()}"
            )
        I = check_realisable("payload inertia", I, semidefinite=True)
        object.__setattr__(self, "inertia", I)


def rigid_body(
    m_p: float,
    c_p: ArrayLike,
    I_p: ArrayLike,
    payload: Payload | None = None,
) -> tuple[float, NDArray[np.float64], NDArray[np.float64]]:
    """(mass kg, COM (3,) m, inertia about the COM (3, 3) kg m²) of the platform with its
    payload (module docstring); the platform's own values where ``payload`` is None."""
    c_p = np.asarray(c_p, dtype=float)
    I_p = np.asarray(I_p, dtype=float)
    if payload is None or payload.mass == 0.0 and not np.any(payload.inertia):
        return float(m_p), c_p.copy(), I_p.copy()
    m = m_p + payload.mass
    c = (m_p * c_p + payload.mass * payload.com) / m
    inertia = I_p + payload.inertia
    for mk, ck in ((m_p, c_p), (payload.mass, payload.com)):
        d = ck - c
        inertia = inertia + mk * (float(d @ d) * np.eye(3) - np.outer(d, d))
    return float(m), c, 0.5 * (inertia + inertia.T)
