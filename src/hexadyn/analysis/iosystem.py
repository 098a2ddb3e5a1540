"""The nonlinear plant as a python-control ``NonlinearIOSystem``: :func:`to_iosystem`.

The system is backed by the model's compiled right-hand side (``model.rhs`` in voltage
mode, ``model.rhs_force`` in force mode, docs/model.md §7–§8), so a python-control user can
put the hexapod into ``control.interconnect`` block diagrams and run
``control.input_output_response`` on it (docs/guide.md). Its linearisation at an operating
point is the 19-state counterpart of :func:`hexadyn.analysis.statespace.to_statespace`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.dynamics.state import CURRENT, POS, QUAT, STATE_NAMES
from hexadyn.errors import ParameterError
from hexadyn.kinematics import ik as kin
from hexadyn.rotations import angles_from_matrix, matrix_from_quat_wxyz
from hexadyn.simulation.derived_problem import derived_of, uses_derived

__all__ = ["IOSYSTEM_OUTPUT_NAMES", "to_iosystem"]

#: outputs of :func:`to_iosystem`: position (m), xyz angles (rad), leg lengths (m) and
#: currents (A), named as the columns of :meth:`hexadyn.SimulationResult.columns`
IOSYSTEM_OUTPUT_NAMES: tuple[str, ...] = (
    "x",
    "y",
    "z",
    "A_x",
    "A_y",
    "A_z",
    *(f"L{k}" for k in range(1, 7)),
    *(f"i{k}" for k in range(1, 7)),
)

_INPUT_PREFIX = {"voltage": "V", "force": "F"}


def _signals(platform: Any, x: NDArray[np.float64]) -> NDArray[np.float64]:
    """The 18 outputs of :data:`IOSYSTEM_OUTPUT_NAMES` at a state ``x`` (19,), with the
    rotation from q/|q| and the leg lengths of the same inverse kinematics as
    :class:`hexadyn.SimulationResult`; for a derived model's state (n,) the 12 pose and
    leg signals and then its actuator states x[13:]."""
    R = matrix_from_quat_wxyz(x[QUAT])
    st = kin.leg_state(platform.legs, platform.base_points, platform.platform_points, x[POS], R)
    y = np.empty(12 + x.size - 13)
    y[0:3] = x[POS]
    y[3:6] = angles_from_matrix(R, "xyz")
    y[6:12] = st.coordinates
    y[12:] = x[CURRENT] if x.size == 19 else x[13:]
    return y


def to_iosystem(
    model: Any,
    inputs: str = "voltage",
    *,
    state_outputs: bool = False,
    name: str = "hexapod",
):
    """The nonlinear plant as a python-control ``NonlinearIOSystem``.

    ẋ = f(x, u) is ``model.rhs`` (armature voltages) or ``model.rhs_force`` (leg forces,
    di/dt = 0), the compiled kernels that :func:`hexadyn.simulate` integrates, so
    ``control.input_output_response`` on this system reproduces ``hd.simulate`` (to the
    integrator's tolerance) and ``sys.linearize(x0, u0)`` gives the 19-state Jacobian whose
    eigenvalues are those of :func:`hexadyn.to_statespace` plus a zero (the quaternion's
    norm, which the dynamics ignore). See docs/guide.md for the python-control workflow.

    Parameters
    ----------
    model : BondGraphModel
        Provides ``platform``, ``rhs(t, x, u)`` and ``rhs_force(t, x, F)``.
    inputs : {"voltage", "force"}
        "voltage" (default): inputs V1…V6, armature voltages, V. "force": inputs F1…F6, leg
        forces, N.
    state_outputs : bool
        Also output the 19 states under their state names (after the 18 signals), for
        full-state feedback in ``control.interconnect``.
    name : str
        The system's name in python-control block diagrams.

    Another actuator (docs/actuators.md): the derived equations
    (:func:`hexadyn.simulation.derived_problem.derived_of`), states ``model.state_names``,
    inputs the actuator's (V_1…, x_v_1…, F_1…), outputs the 12 pose and leg signals then
    the actuator states under their state names (``state_outputs`` adds the other 13
    states).

    Returns
    -------
    control.NonlinearIOSystem
        Continuous time. States (19) in the order of ``model.state``:
        :data:`hexadyn.dynamics.state.STATE_NAMES` [t_x, t_y, t_z (m), q_w, q_x, q_y, q_z,
        omega_x, omega_y, omega_z (rad/s, base frame), v_x, v_y, v_z (m/s), i_1…i_6 (A)].
        Outputs (18) :data:`IOSYSTEM_OUTPUT_NAMES` [x, y, z (m), A_x, A_y, A_z (rad, xyz
        angles), L1…L6 (m), i1…i6 (A)], the columns of ``SimulationResult.to_csv``; with
        ``state_outputs`` the 19 states follow (37 outputs).

    Raises
    ------
    ParameterError
        ``inputs`` is neither "voltage" nor "force".
    ImportError
        python-control is not installed.

    Examples
    --------
    >>> import hexadyn as hd
    >>> model = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> sys = hd.to_iosystem(model)
    >>> sys.nstates, sys.ninputs, sys.noutputs
    (19, 6, 18)
    >>> sys.input_labels[0], sys.output_labels[3], sys.output_labels[6], sys.state_labels[3]
    ('V1', 'A_x', 'L1', 'q_w')
    """
    if inputs not in _INPUT_PREFIX:
        raise ParameterError(f"inputs must be 'voltage' or 'force', got {inputs!r}")
    derived = uses_derived(model, "voltage")
    if derived and inputs != "voltage":
        raise ParameterError(
            f"to_iosystem: the inputs of a {model.actuator.kind!r} model are its actuator's "
            f"({', '.join(derived_of(model).input_names[:2])}, …); inputs='force' is the "
            "linear-motor model's force mode"
        )
    try:
        import control
    except ImportError as exc:
        raise ImportError("to_iosystem needs python-control: pip install control") from exc

    rhs = model.rhs if inputs == "voltage" else model.rhs_force
    states, names = list(STATE_NAMES), list(IOSYSTEM_OUTPUT_NAMES)
    in_names = [f"{_INPUT_PREFIX[inputs]}{k}" for k in range(1, 7)]
    if derived:  # docs/actuators.md: the derived equations, named by the model
        d = derived_of(model)
        rhs, states, in_names = d.rhs, list(d.state_names), list(d.input_names)
        names = names[:12] + states[13:]
    platform = model.platform

    def updfcn(t, x, u, params):
        return rhs(t, np.asarray(x, dtype=float), np.asarray(u, dtype=float))

    if state_outputs:

        def outfcn(t, x, u, params):
            x = np.asarray(x, dtype=float)
            return np.concatenate([_signals(platform, x), x if not derived else x[:13]])

        outputs = [*names, *(states if not derived else states[:13])]
    else:

        def outfcn(t, x, u, params):
            return _signals(platform, np.asarray(x, dtype=float))

        outputs = names

    return control.nlsys(
        updfcn,
        outfcn,
        inputs=in_names,
        outputs=outputs,
        states=states,
        dt=0,
        name=name,
    )
