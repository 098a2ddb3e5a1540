"""Operating points and linearisations of a model with any actuator (docs/actuators.md,
"Linearisation, stability and control").

* :func:`derived_model` — the model's state equations derived from its bond graph
  (:func:`hexadyn.bondgraph.derive` of ``stewart_graph(model, "full")``), once per model;
* :func:`equilibrium` — the state and the constant input that hold the platform at rest at
  a pose: the holding leg forces F = K^L⁻ᵀ(−Q_grav) (``model.holding_forces``) carried by
  the actuator (:func:`actuator_hold`), then a Gauss–Newton polish of the actuator states
  and inputs on the derived equations (exact Jacobians) so that dx/dt = 0 to round-off;
* :func:`linearize` — (A, B) over the minimal coordinates [δt, δφ, ω, ṫ, the actuator
  states] (R = exp([δφ]×) R₀), the derived model's exact (complex-step) Jacobian mapped by
  the chain rule of :func:`hexadyn.dynamics.linearize_kernels.minimal_state_matrix`; for
  the default linear DC motor it is ``model.linearize`` (the compiled 19-state model, the
  numbers of docs/model.md §11).

How each actuator holds a leg force F at rest (:func:`actuator_hold`):

=============== ================================================================
linear-dc       i = F/Kt, V = Ra i
ballscrew       i = F/(n Km) (n = 2π·gear_ratio/lead), ω_m = 0, V = Ra i
hydraulic       x_v = 0 (valve closed), A_a p_a − A_b p_b = F with equal pressure
                drops on the two lands, p_s − p_a = p_b − p_r (an assumed split: a
                critically centred valve without leakage leaves it free)
force           F
compliance      F_s = F (spring deflection F/k), ẋ_a = 0, the inner actuator holds F
=============== ================================================================
"""

from __future__ import annotations

import weakref
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.bondgraph.derivation import DerivedModel, derive
from hexadyn.bondgraph.stewart import stewart_graph
from hexadyn.dynamics.linearize import MINIMAL_STATE_NAMES
from hexadyn.dynamics.linearize_kernels import minimal_state_matrix
from hexadyn.dynamics.state import INPUT_NAMES
from hexadyn.errors import ParameterError, SingularityError, StateError
from hexadyn.pose import Pose

__all__ = [
    "actuator_hold",
    "derived_model",
    "equilibrium",
    "input_names",
    "linear_state_names",
    "linearize",
    "uses_derived",
]

#: the derived equations of each model seen so far (a model is immutable: ``with_*`` copy)
_DERIVED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
#: Gauss–Newton iterations of the equilibrium polish, and its relative step tolerance
_POLISH_ITER, _POLISH_TOL = 8, 1e-13


def uses_derived(model: Any) -> bool:
    """True where the model's actuator is not the compiled linear DC motor: its equations
    (and so its linearisation) come from :func:`derived_model`."""
    return getattr(getattr(model, "actuator", None), "kind", "linear-dc") != "linear-dc"


def derived_model(model: Any) -> DerivedModel:
    """The model's derived state equations (``derive(stewart_graph(model, "full"))``),
    computed once per model object (about 0.1 s)."""
    d = _DERIVED.get(model)
    if d is None:
        d = derive(stewart_graph(model, view="full"))
        _DERIVED[model] = d
    return d


def linear_state_names(model: Any) -> tuple[str, ...]:
    """Names of the minimal-coordinate states of :func:`linearize`: dt_x…dphi_z, omega_x…,
    v_x…, then the actuator states of ``model.state_names`` (i_1…i_6 by default)."""
    return MINIMAL_STATE_NAMES[:12] + tuple(model.state_names[13:])


def input_names(model: Any) -> tuple[str, ...]:
    """Names of the model's inputs: V_1…V_6 (motors, V), x_v_1… (valve commands, 1) or
    F_1… (leg forces, N)."""
    return derived_model(model).input_names if uses_derived(model) else INPUT_NAMES


def _leg_hold(act: Any, i: int, F: float) -> tuple[dict[str, float], list[float]]:
    """(state values by name, inputs) with which actuator ``act`` of leg i (1-based) holds
    the leg force F (N) at rest (module table)."""
    kind = act.kind
    if kind == "linear-dc":
        cur = F / act.Kt
        return {f"i_{i}": cur}, [act.Ra * cur]
    if kind == "ballscrew":
        cur = F / (act.ratio * act.Km)
        return {f"i_{i}": cur, f"omega_m_{i}": 0.0}, [act.Ra * cur]
    if kind == "hydraulic":
        Aa, Ab = act.piston_area_a, act.piston_area_b
        ps, pr = act.supply_pressure, act.return_pressure
        pa = (F + Ab * (ps + pr)) / (Aa + Ab)
        pb = ps + pr - pa
        if not (pr < pa < ps and pr < pb < ps):
            lo, hi = Aa * pr - Ab * ps, Aa * ps - Ab * pr
            raise ParameterError(
                f"leg {i}: holding force {F:.6g} N is outside what the cylinder can hold "
                f"between return and supply pressure ({lo:.6g} N … {hi:.6g} N)"
            )
        return {f"p_a_{i}": pa, f"p_b_{i}": pb}, [0.0]
    if kind == "force":
        return {}, [F]
    if kind == "compliance":
        states, u = _leg_hold(act.actuator, i, F)
        return {**states, f"F_s_{i}": F, f"xdot_a_{i}": 0.0, f"omega_m_{i}": 0.0}, u
    raise ParameterError(f"no holding rule for actuator kind {kind!r}")  # pragma: no cover


def actuator_hold(model: Any, forces: ArrayLike) -> tuple[NDArray, NDArray]:
    """(actuator states (n_state − 13,), inputs (6,)) with which the model's actuators hold
    the leg forces ``forces`` (6,), N, at rest (module table), in the layout of
    ``model.state_names[13:]`` and of :func:`input_names`."""
    F = np.asarray(forces, dtype=float)
    if F.shape != (6,) or not np.all(np.isfinite(F)):
        raise StateError(f"forces must be 6 finite values in N, got {F!r}")
    values: dict[str, float] = {}
    u = []
    for i in range(1, 7):
        s, ui = _leg_hold(model.actuator, i, float(F[i - 1]))
        values.update(s)
        u.extend(ui)
    names = model.state_names[13:]
    return np.array([values[n] for n in names], dtype=float), np.array(u, dtype=float)


def _polish(d: DerivedModel, x: NDArray, u: NDArray) -> tuple[NDArray, NDArray]:
    """Gauss–Newton on (actuator states, inputs) for dx/dt[7:] = 0 at the fixed pose and
    zero twist, columns scaled by their magnitude (least-norm steps)."""
    n_act = x.size - 13
    for _ in range(_POLISH_ITER):
        r = d.rhs(0.0, x, u)[7:]
        A, B = d.linearize(x, u)
        J = np.c_[A[7:, 13:], B[7:]]
        z = np.r_[x[13:], u]
        scale = np.maximum(np.abs(z), 1.0)
        step = np.linalg.lstsq(J * scale, -r, rcond=None)[0] * scale
        x[13:] += step[:n_act]
        u = u + step[n_act:]
        if np.all(np.abs(step) <= _POLISH_TOL * scale):
            break
    return x, u


def equilibrium(model: Any, pose: Pose) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(x (n_state,), u (6,)): the state at rest at ``pose`` and the constant input that holds
    it there, for the model's actuator (module docstring), in the layout of
    ``model.state_names`` and :func:`input_names`.

    The default linear motor gives ``(model.state(pose), model.holding_voltages(pose))``
    (the compiled model: 3.35704 V per leg at home on `yildiz2012`).

    Raises
    ------
    ParameterError
        A holding force the actuator cannot produce (a cylinder beyond its pressures).
    SingularityError
        No holding forces (K^L singular), or no equilibrium of the derived equations.

    Examples
    --------
    >>> import hexadyn as hd
    >>> m = hd.BondGraphModel(hd.preset("yildiz2012_ballscrew"))
    >>> x, u = equilibrium(m, m.platform.home)
    >>> float(np.round(u[0], 4))     # Ra F/(n Km), n Km = 10.99997 N/A: the motor's 3.357 V
    3.357
    """
    if not isinstance(pose, Pose) or pose.is_batch:
        raise StateError(f"equilibrium takes one hexadyn.Pose, got {pose!r}")
    if not uses_derived(model):
        return model.state(pose), model.holding_voltages(pose)
    F = np.asarray(model.holding_forces(pose), dtype=float)
    act, u = actuator_hold(model, F)
    x = np.zeros(len(model.state_names))
    x[0:3] = pose.position
    x[3:7] = pose.quaternion(scalar_first=True)
    x[13:] = act
    d = derived_model(model)
    x, u = _polish(d, x, u)
    acc = d.rhs(0.0, x, u)[7:13]
    if not np.all(np.abs(acc) < 1e-9 * (1.0 + np.abs(model.params.g))):
        raise SingularityError(
            f"no equilibrium at this pose: residual acceleration {np.abs(acc).max():.3g} "
            "(m/s², rad/s²) after the polish"
        )
    return x, u


def linearize(model: Any, x: ArrayLike, u: ArrayLike) -> tuple[NDArray, NDArray]:
    """(A (n − 1, n − 1), B (n − 1, 6)) at (x (n,), u (6,)) over the minimal coordinates
    :func:`linear_state_names` (module docstring), for any actuator.

    The default linear motor: ``model.linearize`` (18 states). Otherwise the derived model's
    exact Jacobians ∂f/∂x, ∂f/∂u (:meth:`DerivedModel.linearize`) at x with its quaternion
    normalised, the pose columns mapped to [δt, δφ]. A hydraulic valve's flow is not
    differentiable at x_v = 0 (its gain k√Δp differs on the two sides of null): B holds the
    derivative for x_v → 0⁺.

    Examples
    --------
    >>> import hexadyn as hd
    >>> m = hd.BondGraphModel(hd.preset("hydraulic66"))
    >>> x, u = equilibrium(m, m.platform.home)
    >>> A, B = linearize(m, x, u)
    >>> A.shape, B.shape, linear_state_names(m)[12]
    ((24, 24), (24, 6), 'p_a_1')
    """
    if not uses_derived(model):
        return model.linearize(x, u)
    d = derived_model(model)
    xn = np.array(x, dtype=float)
    if xn.shape != (d.n_state,):
        raise StateError(f"state x has shape {xn.shape}; this model needs ({d.n_state},)")
    nq = float(np.sqrt(xn[3:7] @ xn[3:7]))
    if not nq > 1e-12:
        raise StateError(f"state quaternion {xn[3:7].tolist()} is zero")
    xn[3:7] /= nq
    J, Bx = d.linearize(xn, u)
    A = np.empty((d.n_state - 1, d.n_state - 1))
    minimal_state_matrix(np.ascontiguousarray(J), xn, A)
    B = np.zeros((d.n_state - 1, d.n_input))
    B[6:] = Bx[7:]
    return A, B
