"""The recorded signals of a run: from the output samples (t, y) to a
:class:`~hexadyn.simulation.result.SimulationResult`.

At every sample: the pose (position and xyz angles), the twist, the leg lengths and rates
([Y08] eqs. (4)–(11)), the currents, the inputs, the motor forces, the stored energies
(kinetic, potential, magnetic) and the power flows (input, resistive, friction). The two
integrated energy states give ``energy["input"]`` and ``energy["dissipated"]``, so that
every result carries its power balance (docs/model.md, "Energy and power"). Models with
compiled kernels evaluate the energies and powers of all samples in one compiled call
(``BondGraphModel.energy_power_batch``); other models sample by sample through their
``energy`` and ``power`` methods. A derived model (every actuator of docs/actuators.md,
:mod:`hexadyn.simulation.derived_problem`) records its own state layout (``state_names``),
the stored energy, the sources' and the dissipated power of its interpreter, its currents
where it has them (i_1 … i_6) and its inputs by ``input_names``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hexadyn.dynamics.model import CURRENT, N_STATE, POS, QUAT, TWIST
from hexadyn.dynamics.state import INPUT_NAMES, STATE_NAMES
from hexadyn.kinematics import ik as kin
from hexadyn.rotations import angles_from_matrix, matrix_from_quat_wxyz
from hexadyn.simulation.derived_problem import derived_energy_batch
from hexadyn.simulation.inputs import values_at
from hexadyn.simulation.model_problem import has_kernels
from hexadyn.simulation.result import SimulationResult, StopEvent
from hexadyn.simulation.stepwise import model_parts, model_powers

_ENERGY_NAMES = ("kinetic", "potential", "magnetic", "total")
_POWER_NAMES = ("input", "resistive", "friction", "dissipation")


def _compiled_energy_power(model, X, U, mode):
    E, P = model.energy_power_batch(X, U, mode=mode)
    energy = {"kinetic": E[:, 0], "potential": E[:, 1], "magnetic": E[:, 2]}
    energy["stored"] = E[:, 0] + E[:, 1] + E[:, 2]
    power = {
        "input": P[:, 0],
        "resistive": P[:, 1],
        "friction": P[:, 2],
        "dissipation": P[:, 1] + P[:, 2],
    }
    return energy, power


def _sampled_energy_power(model, X, U, mode):
    n = len(X)
    energy = {k: np.empty(n) for k in ("kinetic", "potential", "magnetic", "stored")}
    power = {k: np.empty(n) for k in _POWER_NAMES}
    for j, (x, u) in enumerate(zip(X, U, strict=True)):
        e = model_parts(model.energy(x), _ENERGY_NAMES)
        energy["kinetic"][j], energy["potential"][j], energy["magnetic"][j] = e[:3]
        energy["stored"][j] = e[3]
        for k, value in enumerate(model_powers(model, x, u, mode)):
            power[_POWER_NAMES[k]][j] = value
    return energy, power


def _derived_energy_power(X, U, data):
    out = np.full((len(X), 3), np.nan)
    if np.all(np.isfinite(X)):
        derived_energy_batch(np.ascontiguousarray(X), np.ascontiguousarray(U), data, out)
    return {"stored": out[:, 0]}, {"input": out[:, 1], "dissipation": out[:, 2]}


def _per_leg(X: NDArray, names: tuple[str, ...], base: str) -> NDArray | None:
    """(N, 6) the states ``base``_1 … ``base``_6 of X, or None if the layout lacks them."""
    cols = [f"{base}_{i}" for i in range(1, 7)]
    if not all(c in names for c in cols):
        return None
    return X[:, [names.index(c) for c in cols]].copy()


def build_result(
    model,
    schedule,
    T: NDArray,
    Y: NDArray,
    mode: str,
    status: int,
    message: str,
    events: list[StopEvent],
    *,
    method: str,
    counts: tuple[int, int, int],
    wall: float,
    description: str,
    derived=None,
    data: NDArray | None = None,
) -> SimulationResult:
    """The result of a run from its output samples T (N,), Y (N, n + 2); ``counts`` are
    (nfev, njev, nlu); ``derived`` the DerivedModel of a derived run and ``data`` its data
    vector (:func:`hexadyn.simulation.derived_problem.pack`), None for the compiled model."""
    plat = model.platform
    Y = np.array(Y, dtype=float)
    q = Y[:, QUAT]
    q /= np.linalg.norm(q, axis=1, keepdims=True)  # renormalise at output
    Y[:, QUAT] = q
    n = N_STATE if derived is None else derived.n_state
    X = Y[:, :n]
    R = matrix_from_quat_wxyz(q)
    st = kin.leg_state(plat.legs, plat.base_points, plat.platform_points, X[:, POS], R)
    K = kin.jacobian_rows(st)
    twist = X[:, TWIST]
    rates = np.einsum("nij,nj->ni", K, twist)
    U = values_at(schedule, T, X)
    pose = np.column_stack([X[:, POS], angles_from_matrix(R, "xyz")])
    state_names, input_names = STATE_NAMES, INPUT_NAMES
    if mode == "force":
        input_names = tuple(f"F_{i}" for i in range(1, 7))
    if derived is not None:
        state_names, input_names = derived.state_names, derived.input_names
        energy, power = _derived_energy_power(X, U, data)
        currents = _per_leg(X, state_names, "i")
        voltages = U if input_names == INPUT_NAMES else None
        forces = None  # the port forces are not outputs of the derived interpreter
    else:
        if has_kernels(model) and np.all(np.isfinite(X)):
            energy, power = _compiled_energy_power(model, X, U, mode)
        else:
            energy, power = _sampled_energy_power(model, X, U, mode)
        currents = X[:, CURRENT].copy()
        if mode == "voltage":
            forces, voltages = float(model.params.Kt) * X[:, CURRENT], U
        else:
            forces, voltages = U, None
    energy["input"] = Y[:, n].copy()
    energy["dissipated"] = Y[:, n + 1].copy()
    nfev, njev, nlu = counts
    return SimulationResult(
        t=np.asarray(T, dtype=float),
        x=X,
        mode=mode,
        inputs=U,
        pose=pose,
        twist=twist.copy(),
        leg_lengths=st.coordinates.copy(),
        leg_rates=rates,
        currents=currents,
        voltages=voltages,
        leg_forces=forces,
        energy=energy,
        power=power,
        status=status,
        message=message,
        events=events,
        method=method,
        nfev=nfev,
        njev=njev,
        nlu=nlu,
        wall_time=wall,
        model=model,
        description=description,
        state_names=tuple(state_names),
        input_names=tuple(input_names),
    )
