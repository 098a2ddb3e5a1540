"""Linearisations of a model with any actuator (docs/actuators.md, "Linearisation,
stability and control").

* :func:`linearize` — (A, B) over the minimal coordinates [δt, δφ, ω, ṫ, the actuator
  states] (R = exp([δφ]×) R₀), the derived model's exact (complex-step) Jacobian
  (:func:`hexadyn.simulation.derived_problem.derived_of`) mapped by the chain rule of
  :func:`hexadyn.dynamics.linearize_kernels.minimal_state_matrix`; for the linear DC motor
  (and a force-driven model) it is ``model.linearize`` (the compiled 19-state model, the
  numbers of docs/model.md §11);
* :func:`linear_state_names`, :func:`input_names` — the names of its states and inputs.

The operating point is :func:`hexadyn.simulation.hold.hold_state` (the state at rest at a
pose and the inputs that hold it, for every actuator) and the actuator test
:func:`hexadyn.simulation.derived_problem.uses_derived` in voltage mode.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.dynamics.linearize import MINIMAL_STATE_NAMES
from hexadyn.dynamics.linearize_kernels import minimal_state_matrix
from hexadyn.dynamics.state import INPUT_NAMES
from hexadyn.errors import StateError
from hexadyn.simulation.derived_problem import derived_of, uses_derived

__all__ = ["input_names", "linear_state_names", "linearize"]


def linear_state_names(model: Any) -> tuple[str, ...]:
    """Names of the minimal-coordinate states of :func:`linearize`: dt_x…dphi_z, omega_x…,
    v_x…, then the actuator states of ``model.state_names`` (i_1…i_6 by default)."""
    return MINIMAL_STATE_NAMES[:12] + tuple(model.state_names[13:])


def input_names(model: Any) -> tuple[str, ...]:
    """Names of the model's inputs: V_1…V_6 (motors, V), x_v_1… (valve commands, 1) or
    F_1… (leg forces, N)."""
    return derived_of(model).input_names if uses_derived(model, "voltage") else INPUT_NAMES


def linearize(model: Any, x: ArrayLike, u: ArrayLike) -> tuple[NDArray, NDArray]:
    """(A (n − 1, n − 1), B (n − 1, 6)) at (x (n,), u (6,)) over the minimal coordinates
    :func:`linear_state_names` (module docstring), for any actuator.

    The linear motor (and force mode): ``model.linearize`` (18 states). Otherwise the
    derived model's exact Jacobians ∂f/∂x, ∂f/∂u (:meth:`DerivedModel.linearize`) at x
    with its quaternion normalised, the pose columns mapped to [δt, δφ]. A hydraulic valve's
    flow is not differentiable at x_v = 0 (its gain k√Δp differs on the two sides of
    null): there B is the derivative on the side of the sign of x_v; |x_v| < 1e-12 (a hold's
    round-off) counts as +0, opening towards chamber a.

    Examples
    --------
    >>> import hexadyn as hd
    >>> m = hd.BondGraphModel(hd.preset("hydraulic66"))
    >>> x, u = hd.hold_state(m)
    >>> A, B = linearize(m, x, u)
    >>> A.shape, B.shape, linear_state_names(m)[12]
    ((24, 24), (24, 6), 'p_a_1')
    """
    if not uses_derived(model, "voltage"):
        return model.linearize(x, u)
    d = derived_of(model)
    xn = np.array(x, dtype=float)
    if xn.shape != (d.n_state,):
        raise StateError(f"state x has shape {xn.shape}; this model needs ({d.n_state},)")
    nq = float(np.sqrt(xn[3:7] @ xn[3:7]))
    if not nq > 1e-12:
        raise StateError(f"state quaternion {xn[3:7].tolist()} is zero")
    xn[3:7] /= nq
    un = np.array(u, dtype=float)
    un[np.abs(un) < 1e-12] = 0.0  # a hold's round-off (±1e-17) must not pick a valve's side
    J, Bx = d.linearize(xn, un)
    A = np.empty((d.n_state - 1, d.n_state - 1))
    minimal_state_matrix(np.ascontiguousarray(J), xn, A)
    B = np.zeros((d.n_state - 1, d.n_input))
    B[6:] = Bx[7:]
    return A, B
