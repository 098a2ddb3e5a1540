"""What the design analyses need from a dynamic model, for both mechanisms the toolkit
models: the Stewart platform's :class:`~hexadyn.BondGraphModel` (UPS legs) and the 3-2-1
platform's :class:`~hexadyn.OrthogonalModel` (PSS legs, massless rods and drives).

Every number comes from the models' own methods (inverse dynamics, holding forces, the
actuator Jacobian); this module only picks the method of the mechanism at hand, adds a
payload (:func:`with_payload`, the one place where a payload enters a model) and reads the
actuator limits (:func:`actuator_limits`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.dynamics.model import BondGraphModel
from hexadyn.dynamics.orthogonal.model import OrthogonalModel
from hexadyn.errors import ParameterError, StateError
from hexadyn.geometry.platform import Platform
from hexadyn.pose import Pose

Model = BondGraphModel | OrthogonalModel
_ZERO6 = np.zeros(6)


def check_model(model: Any) -> Model:
    """``model`` if it is a BondGraphModel or an OrthogonalModel; ParameterError else."""
    if not isinstance(model, BondGraphModel | OrthogonalModel):
        raise ParameterError(
            "expected a hexadyn.BondGraphModel or hexadyn.OrthogonalModel, got "
            f"{type(model).__name__}"
        )
    return model


def platform_of(model: Model) -> Platform:
    """The geometry of a model."""
    return model.platform


def is_rigid_payload(payload: Any) -> bool:
    """True for a rigid payload object (mass, COM and inertia: ``hexadyn.Payload``)."""
    return all(hasattr(payload, a) for a in ("mass", "com", "inertia"))


def payload_mass(payload: Any) -> float:
    """The mass (kg) of a payload: None → 0, a rigid payload → its mass, a number (a point
    mass added to the platform body) → itself; ParameterError for a negative or non-finite
    mass."""
    if payload is None:
        return 0.0
    if is_rigid_payload(payload):
        return float(payload.mass)
    try:
        m = float(payload)
    except (TypeError, ValueError) as exc:
        raise ParameterError(
            f"payload must be a mass in kg or a hexadyn.Payload, got {payload!r}"
        ) from exc
    if not (np.isfinite(m) and m >= 0):
        raise ParameterError(f"payload mass {m} kg must be finite and >= 0")
    return m


def with_payload(model: Model, payload: Any) -> Model:
    """The model carrying ``payload`` — the one place where a payload enters a model.

    * a number m (kg): a point mass added to the platform body (m_p + m, BondGraphModel;
      M + m, OrthogonalModel), at the platform's COM, so the inertia about it is unchanged;
    * a rigid payload (``hexadyn.Payload``: mass, COM, inertia) on a model that takes one
      (``model.with_payload``): that payload, in place of any the model had.
    """
    if payload is None:
        return model
    if is_rigid_payload(payload):
        if not hasattr(model, "with_payload"):
            raise ParameterError(
                f"{type(model).__name__} takes a payload as a mass (kg) at the platform COM only"
            )
        return model.with_payload(payload)
    m = payload_mass(payload)
    if m == 0.0:
        return model
    if isinstance(model, BondGraphModel):
        return model.with_params(m_p=model.params.m_p + m)
    return model.with_params(mass=model.mass + m)


def spring_leg_model(model: Model, payload: Any = None) -> Model:
    """The platform (with its payload) on massless legs: the model whose holding forces and
    inertia the stiffness analysis uses. BondGraphModel: the papers' legs with m_u = I_b =
    m_g = 0 (two-body legs replaced); OrthogonalModel: its rods are massless already."""
    model = with_payload(check_model(model), payload)
    if isinstance(model, BondGraphModel):  # zero leg masses first: two-body rigs need none
        return model.with_params(m_u=0.0, I_b=0.0, m_g=0.0, c_g=0.5).with_legs(None)
    return model


def gravity_vector(model: Model) -> NDArray[np.float64]:
    """Gravity (3,), m/s², base frame: the model's gravity vector where it has one, else
    −g e_z."""
    params = model.params if isinstance(model, BondGraphModel) else model
    vec = getattr(params, "gravity", None)
    if vec is not None and np.ndim(vec) == 1:
        return np.array(vec, dtype=float)
    return np.array([0.0, 0.0, -float(params.g)])


def rigid_body(model: Model) -> tuple[float, NDArray[np.float64]]:
    """(mass, kg; COM (3,), m, platform frame) of the platform body with its payload."""
    rb = getattr(model, "rigid_body", None)
    if rb is not None and not callable(rb):
        return float(rb[0]), np.array(rb[1], dtype=float)
    m = model.params.m_p if isinstance(model, BondGraphModel) else model.mass
    return float(m), np.zeros(3)


#: the actuator limits the analyses compare with, and their units
LIMIT_UNITS = {"force": "N", "speed": "m/s", "current": "A", "voltage": "V", "power": "W"}


def actuator_limits(model: Model, **given: Any) -> dict[str, NDArray[np.float64] | None]:
    """The symmetric actuator limits (6,) per quantity of :data:`LIMIT_UNITS` (None where
    not known): the keywords given (None: not given), else the platform's ``[actuator]``
    table (``force_max`` N, ``speed_max`` m/s, ``current_max`` A, ``voltage_max`` V,
    ``power_max`` W).

    Raises
    ------
    ParameterError
        An unknown quantity, or a limit that is not finite and > 0.
    """
    table = dict(model.platform.params.get("actuator", {}) or {})
    bad = set(given) - set(LIMIT_UNITS)
    if bad:
        raise ParameterError(f"unknown actuator limit(s) {sorted(bad)}; known: {list(LIMIT_UNITS)}")
    out: dict[str, NDArray[np.float64] | None] = {}
    for name, unit in LIMIT_UNITS.items():
        v = given.get(name)
        v = table.get(f"{name}_max") if v is None else v
        if v is None:
            out[name] = None
            continue
        a = np.broadcast_to(np.asarray(v, dtype=float), (6,)).copy()
        for i, x in enumerate(a):
            if not (np.isfinite(x) and x > 0):
                raise ParameterError(
                    f"{name} limit of leg {i + 1} = {x} {unit} must be finite and > 0"
                )
        out[name] = a
    return out


def single_pose(pose: Any, what: str = "pose") -> Pose:
    """``pose`` if it is a single hexadyn.Pose; StateError else."""
    if not isinstance(pose, Pose):
        raise StateError(f"{what} must be a hexadyn.Pose, got {type(pose).__name__}")
    if pose.is_batch:
        raise StateError(f"{what} must be a single pose, got a batch of {len(pose)}")
    return pose


def inverse_dynamics(model: Model, pose: Pose, twist: ArrayLike, accel: ArrayLike) -> NDArray:
    """Actuator forces (6,), N, of the model's inverse dynamics."""
    return model.inverse_dynamics(pose, np.asarray(twist, float), np.asarray(accel, float))


def holding_forces(model: Model, pose: Pose) -> NDArray[np.float64]:
    """Static actuator forces (6,), N, holding ``pose`` at rest."""
    if isinstance(model, BondGraphModel):
        return model.holding_forces(pose)
    return model.equilibrium_forces(pose)


def actuator_jacobian(model: Model, pose: Pose) -> NDArray[np.float64]:
    """K (6, 6) (or (N, 6, 6)) with ρ̇ = K [ω; ṫ] (the platform's kinematics)."""
    return model.platform.jacobian(pose)


def mass_matrix(model: Model, pose: Pose) -> NDArray[np.float64]:
    """The generalised inertia (6, 6) on [ω; ṫ] at ``pose``: the model's virtual inertia Ĩ
    (BondGraphModel), or Kᵀ (F(e_j) − F(0)) column by column from the inverse dynamics at
    rest (OrthogonalModel: Kᵀ F = M v̇ + gravity, exactly linear in v̇)."""
    if isinstance(model, BondGraphModel):
        return model.virtual_inertia(pose)
    K = actuator_jacobian(model, pose)
    F0 = inverse_dynamics(model, pose, _ZERO6, _ZERO6)
    cols = [inverse_dynamics(model, pose, _ZERO6, np.eye(6)[j]) - F0 for j in range(6)]
    M = K.T @ np.stack(cols, axis=1)
    return 0.5 * (M + M.T)
