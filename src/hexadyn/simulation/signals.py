"""The recorded signals of a run: from the output samples (t, y) to a
:class:`~hexadyn.simulation.result.SimulationResult`.

At every sample: the pose (position and xyz angles), the twist, the leg lengths and rates
([Y08] eqs. (4)–(11)), the currents, the inputs, the motor forces, the stored energies
(kinetic, potential, magnetic) and the power flows (input, resistive, friction). The two
integrated energy states give ``energy["input"]`` and ``energy["dissipated"]``, so that
every result carries its power balance (docs/model.md, "Energy and power"). Models with
compiled kernels evaluate the energies and powers of all samples in one compiled call
(``BondGraphModel.energy_power_batch``); other models sample by sample through their
``energy`` and ``power`` methods.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hexadyn.dynamics.model import CURRENT, N_STATE, POS, QUAT, TWIST
from hexadyn.kinematics import ik as kin
from hexadyn.rotations import angles_from_matrix, matrix_from_quat_wxyz
from hexadyn.simulation import problem_data as pd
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
) -> SimulationResult:
    """The result of a run from its output samples T (N,), Y (N, 21); ``counts`` are
    (nfev, njev, nlu)."""
    plat = model.platform
    Y = np.array(Y, dtype=float)
    q = Y[:, QUAT]
    q /= np.linalg.norm(q, axis=1, keepdims=True)  # renormalise at output
    Y[:, QUAT] = q
    X = Y[:, :N_STATE]
    R = matrix_from_quat_wxyz(q)
    st = kin.leg_state(plat.legs, plat.base_points, plat.platform_points, X[:, POS], R)
    K = kin.jacobian_rows(st)
    twist = X[:, TWIST]
    rates = np.einsum("nij,nj->ni", K, twist)
    U = values_at(schedule, T, X)
    pose = np.column_stack([X[:, POS], angles_from_matrix(R, "xyz")])
    if has_kernels(model) and np.all(np.isfinite(X)):
        energy, power = _compiled_energy_power(model, X, U, mode)
    else:
        energy, power = _sampled_energy_power(model, X, U, mode)
    energy["input"] = Y[:, pd.E_IN].copy()
    energy["dissipated"] = Y[:, pd.E_DISS].copy()
    if mode == "voltage":
        forces, voltages = float(model.params.Kt) * X[:, CURRENT], U
    else:
        forces, voltages = U, None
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
        currents=X[:, CURRENT].copy(),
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
    )
