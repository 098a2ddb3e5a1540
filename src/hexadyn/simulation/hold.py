"""The holding state of a model at a pose, for every actuator: :func:`hold_state`.

A run that should start at rest needs the actuators' states that hold the platform still:
the holding currents of a motor, the chamber pressures of a cylinder, the spring forces of a
compliance. For the linear motor these are ``model.state(pose)`` and
``model.holding_voltages(pose)`` (docs/model.md). For the other actuators
(docs/actuators.md) :func:`hold_state` solves the derived equations themselves
(:func:`hexadyn.bondgraph.derive`) for rest: the rates of the twist and of the actuator
states vanish,

    f_k(x, u) = 0   for every state k after the pose (twist and actuator states),

with the pose fixed and the twist zero, over the unknowns z = (actuator states, inputs), by
Gauss–Newton steps with the exact Jacobians (``DerivedModel.linearize``) and the
least-squares step. Rest leaves one freedom per cylinder: a closed, critically centred valve
without leakage holds any pair of chamber pressures whose force balances the load. The hold
takes equal pressure drops across the two lands, p_s − p_a = p_b − p_r (one more equation
per leg, p_a + p_b = p_s + p_r: the valve then opens symmetrically about the hold); the
force balance itself comes from the derived equations.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from hexadyn.actuators.library import IdealForce
from hexadyn.errors import SimulationError
from hexadyn.pose import Pose
from hexadyn.simulation.derived_problem import derived_of, uses_derived

__all__ = ["Hold", "hold_state"]

#: the most Gauss–Newton steps of :func:`hold_state`
MAX_ITERATIONS = 20


class Hold(NamedTuple):
    """A holding state: x (n,) in the model's ``state_names`` layout and the inputs u (6,)
    (``input_names``: V, valve commands, ...) that keep it at rest."""

    x: NDArray[np.float64]
    u: NDArray[np.float64]


def _pressure_sum(actuator) -> float | None:
    """p_s + p_r of a cylinder (also behind a compliance), Pa; None for other kinds."""
    while actuator is not None:
        if hasattr(actuator, "supply_pressure"):
            return actuator.supply_pressure + actuator.return_pressure
        actuator = getattr(actuator, "actuator", None)
    return None


def hold_state(model, pose: Pose | None = None, *, tol: float = 1e-10) -> Hold:
    """The state at rest at ``pose`` (default the platform's home) and the inputs holding it.

    Parameters
    ----------
    model : BondGraphModel, any actuator (docs/actuators.md)
    pose : Pose, default ``model.platform.home``
    tol : the largest rate left, relative to its scale Σ_j |∂f_k/∂z_j| max(|z_j|, 1)

    Returns
    -------
    Hold
        (x, u): for the linear motor ``model.state(pose)`` and ``model.holding_voltages``
        (a force-driven model — an explicit ``IdealForce()`` or one without motor constants:
        the holding leg forces, N, for force mode);
        else the solution of the derived equations at rest (module docstring).

    Raises
    ------
    SimulationError
        If the Gauss–Newton steps do not reach rest within :data:`MAX_ITERATIONS`.

    Examples
    --------
    >>> import hexadyn as hd
    >>> m = hd.BondGraphModel(hd.preset("yildiz2012_ballscrew"))
    >>> x0, u0 = hold_state(m)
    >>> print(m.state_names[13], f"{x0[13]:.4f} A", f"{u0[0]:.4f} V")  # Ra·i, Km·2π/p ≈ 11 N/A
    i_1 0.3357 A 3.3570 V
    """
    pose = model.platform.home if pose is None else pose
    if not uses_derived(model, "voltage"):
        if isinstance(model.actuator, IdealForce) or not model.params.has_motor:
            # a force-driven model: the holding leg forces
            return Hold(model.state(pose), np.asarray(model.holding_forces(pose), dtype=float))
        return Hold(model.state(pose), np.asarray(model.holding_voltages(pose), dtype=float))
    d = derived_of(model)
    x = np.zeros(d.n_state)
    x[0:3] = pose.position
    x[3:7] = pose.quaternion(scalar_first=True)
    psum = _pressure_sum(model.actuator)
    names = d.state_names
    # the split rows: p_a_i + p_b_i = p_s + p_r (columns of z = x[13:], u)
    pairs = []
    if psum is not None:
        pairs = [(names.index(f"p_a_{i}") - 13, names.index(f"p_b_{i}") - 13) for i in range(1, 7)]
        for a, b in pairs:
            x[13 + a] = x[13 + b] = 0.5 * psum
    u = np.zeros(d.n_input)
    rows = slice(7, d.n_state)  # the twist and actuator rates (the pose rates follow)
    na = d.n_state - 13
    S = np.zeros((len(pairs), na + d.n_input))
    for k, (a, b) in enumerate(pairs):
        S[k, a] = S[k, b] = 1.0
    for _ in range(MAX_ITERATIONS):
        r = d.rhs(0.0, x, u)[rows]
        A, B = d.linearize(x, u)
        J = np.hstack([A[rows, 13:], B[rows]])
        if pairs:
            r = np.concatenate([r, S[:, :na] @ x[13:] - psum])
            J = np.vstack([J, S])
        # each rate's scale: Σ_j |∂f_k/∂z_j| max(|z_j|, 1)
        size = np.abs(J) @ np.maximum(np.abs(np.concatenate([x[13:], u])), 1.0)
        if np.all(np.abs(r) <= tol * size):
            return Hold(x, u)
        # rows and columns scaled to unit size (pressures ~1e7 Pa beside valve commands ~1)
        col = np.maximum(np.abs(np.concatenate([x[13:], u])), 1.0)
        Js = J * col
        w = 1.0 / np.maximum(np.linalg.norm(Js, axis=1), 1e-300)
        dz = np.linalg.lstsq(Js * w[:, None], -r * w, rcond=None)[0] * col
        x[13:] += dz[:na]
        u += dz[na:]
    worst = float(np.max(np.abs(r) / np.maximum(size, 1e-300)))
    raise SimulationError(
        f"hold_state: no rest found at this pose in {MAX_ITERATIONS} Gauss–Newton steps "
        f"(largest relative rate left {worst:.3g}, tolerance {tol:g})"
    )
