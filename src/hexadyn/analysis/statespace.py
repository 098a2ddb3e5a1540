"""The full linearisation as a state-space model for control design: :func:`to_statespace`
(a python-control ``StateSpace`` with named signals) and :class:`Linearization` (the raw
matrices with the operating point).
"""

from __future__ import annotations

import warnings
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.analysis.eigen import as_pose, holding_linearization, params_of, platform_of
from hexadyn.analysis.operating_point import input_names, linear_state_names
from hexadyn.dynamics.linearize import MINIMAL_STATE_NAMES
from hexadyn.errors import KinematicsError
from hexadyn.pose import Pose
from hexadyn.simulation.derived_problem import uses_derived
from hexadyn.simulation.hold import hold_state

__all__ = ["INPUT_NAMES", "OUTPUT_NAMES", "Linearization", "linearization", "to_statespace"]


class Linearization(NamedTuple):
    """Raw linearisation at an operating point (what :func:`to_statespace` returns with
    ``raw=True`` or without python-control).

    ẋ = A x + B u, y = C x + D u, with x, u, y **deviations** from the operating point
    (x0, u0, y0).

    Attributes
    ----------
    A : (18, 18), B : (18, 6), C : (12, 18), D : (12, 6); for another actuator
        (docs/actuators.md) n − 1 states: the actuator's states after v_z
        (:func:`hexadyn.analysis.operating_point.linear_state_names`), its inputs V_1…,
        x_v_1… or F_1… (:func:`~hexadyn.analysis.operating_point.input_names`), x0 and u0
        its equilibrium (:func:`~hexadyn.simulation.hold.hold_state`)
    states : 18 names [dt_x, dt_y, dt_z, dphi_x, dphi_y, dphi_z, omega_x, omega_y, omega_z,
        v_x, v_y, v_z, i_1…i_6] (m, rad, rad/s, m/s, A; dphi the base-frame rotation vector;
        the names of :data:`hexadyn.dynamics.linearize.MINIMAL_STATE_NAMES`)
    inputs : 6 names V1…V6 (V)
    outputs : 12 names [x, y, z, phi_x, phi_y, phi_z, L1…L6] (m, rad, m)
    x0 : (18,) operating point (zeros except the holding currents)
    u0 : (6,) holding voltages, V
    y0 : (12,) pose (x, y, z, rotation vector of R₀) and leg lengths at the operating point
    """

    A: NDArray[np.float64]
    B: NDArray[np.float64]
    C: NDArray[np.float64]
    D: NDArray[np.float64]
    states: list[str]
    inputs: list[str]
    outputs: list[str]
    x0: NDArray[np.float64]
    u0: NDArray[np.float64]
    y0: NDArray[np.float64]


INPUT_NAMES = [f"V{k}" for k in range(1, 7)]
OUTPUT_NAMES = ["x", "y", "z", "phi_x", "phi_y", "phi_z"] + [f"L{k}" for k in range(1, 7)]


def linearization(model: Any, pose: Pose | ArrayLike) -> Linearization:
    """The full linearisation at the holding equilibrium of ``pose`` with outputs pose and leg
    lengths, as raw matrices (see :class:`Linearization`)."""
    pose = as_pose(pose)
    if pose.is_batch:
        raise KinematicsError("linearization takes one pose")
    p = params_of(model)
    plat = platform_of(model)
    A, B, i0 = holding_linearization(model, pose)
    n = A.shape[0]
    K = plat.jacobian(pose)  # (6, 6) over [ω, ṫ]
    C = np.zeros((12, n))
    C[0:3, 0:3] = np.eye(3)
    C[3:6, 3:6] = np.eye(3)
    C[6:12, 0:3] = K[:, 3:]
    C[6:12, 3:6] = K[:, :3]
    D = np.zeros((12, 6))
    x0 = np.zeros(n)
    x0[12:] = i0
    y0 = np.r_[pose.position, pose.as_rotation().as_rotvec(), plat.actuator_coordinates(pose)]
    if uses_derived(model, "voltage"):  # docs/actuators.md: the actuator's states and inputs
        states, inputs, u0 = (
            linear_state_names(model),
            input_names(model),
            hold_state(model, pose)[1],
        )
    else:
        states, inputs, u0 = MINIMAL_STATE_NAMES, INPUT_NAMES, p.Ra * i0
    return Linearization(A, B, C, D, list(states), list(inputs), list(OUTPUT_NAMES), x0, u0, y0)


def to_statespace(model: Any, pose: Pose | ArrayLike, *, raw: bool | None = None):
    """The full linearisation at the holding equilibrium of ``pose`` as a python-control
    ``StateSpace`` with named signals, for control design.

    States (18) [dt_x, dt_y, dt_z, dphi_x, dphi_y, dphi_z, omega_x, omega_y, omega_z, v_x,
    v_y, v_z, i_1…i_6] (as ``BondGraphModel.linearize``), inputs
    V1…V6, outputs [x, y, z, phi_x, phi_y, phi_z, L1…L6]; all **deviations** from the
    operating point (rest, holding currents, holding voltages). Its poles are
    ``eigen_analysis(model, pose).full_eigenvalues``: the system is open-loop unstable for
    `yildiz2012`.

    Parameters
    ----------
    raw : bool or None
        None (default): a ``control.StateSpace`` when python-control is installed, else the
        raw :class:`Linearization` named tuple (A, B, C, D, names, operating point) with a
        warning. True: always the named tuple. False: require python-control.

    Raises
    ------
    ImportError
        ``raw=False`` and python-control is not installed.

    Examples
    --------
    >>> import hexadyn as hd
    >>> model = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> lin = hd.to_statespace(model, model.platform.home, raw=True)
    >>> lin.A.shape, lin.B.shape, lin.C.shape, lin.inputs[0], lin.outputs[6]
    ((18, 18), (18, 6), (12, 18), 'V1', 'L1')
    >>> float(np.round(lin.u0[0], 3))                          # holding voltage, V
    3.357
    """
    lin = linearization(model, pose)
    if raw:
        return lin
    try:
        import control
    except ImportError as exc:
        if raw is False:
            raise ImportError(
                "to_statespace(raw=False) needs python-control: pip install control"
            ) from exc
        warnings.warn(
            "python-control is not installed: returning the raw Linearization (A, B, C, D)",
            stacklevel=2,
        )
        return lin
    return control.ss(
        lin.A, lin.B, lin.C, lin.D, states=lin.states, inputs=lin.inputs, outputs=lin.outputs
    )
