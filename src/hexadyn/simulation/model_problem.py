"""The bond-graph model as a problem of the generic compiled Radau IIA integrator.

The augmented state of a simulation is y (21,) = [x (19) | E_in, E_diss (J)]: the model's
states and the two energy states (the integrals of the input power and the dissipated
power). :func:`model_rhs` (``RHS_SIG``) evaluates dy/dt = [ẋ, P_in, P_diss] with the
model's compiled kernel (:func:`hexadyn.dynamics.model_kernels.rhs_aug`) at the input of
the run's data vector (:func:`hexadyn.simulation.problem_data.input_at`);
:func:`model_jacobian` (``JAC_SIG``) its exact 19 × 19 Jacobian
(:func:`hexadyn.dynamics.model_kernels.jacobian`) and the energy rows
(:func:`hexadyn.dynamics.model_kernels.energy_rate_jacobian`), the energy columns zero (the
energy states are quadratures: they feed nothing back). The stop events are
:func:`hexadyn.simulation.events.platform_events`.

:func:`has_kernels` says which models these kernels cover (the bond-graph model, with the
papers' or the two-body legs); :func:`run_data` packs a model's data vector.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn._jit import jit_sig
from hexadyn.dynamics import model_kernels as K
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.simulation import problem_data as pd
from hexadyn.simulation.problem_data import input_at
from hexadyn.simulation.radau5_tableau import JAC_SIG, RHS_SIG

#: what the kernels' status codes mean (hexadyn.dynamics.model_kernels)
STATUS_TEXT = {
    K.BAD_STATE: "the state became non-finite",
    K.BAD_INPUT: "the input became non-finite",
    K.ZERO_QUAT: "the state's quaternion became zero",
    K.SINGULAR_KL: "the leg Jacobian K^L became singular",
    K.NOT_PD: "the virtual inertia Ĩ stopped being positive definite",
    K.ZERO_LEG: "a leg reached zero length",
}


def has_kernels(model) -> bool:
    """True for the models :func:`model_rhs` computes: a :class:`BondGraphModel` (either of
    its leg models; other objects are evaluated through their Python methods)."""
    return isinstance(model, BondGraphModel)


def run_data(
    model, mode: str, *, stroke: ArrayLike | None, cond_limit: float
) -> NDArray[np.float64]:
    """The data vector of a run of ``model`` (:mod:`hexadyn.simulation.problem_data`):
    the model's kernel data where :func:`has_kernels`, else only the platform geometry."""
    kernel = model.kernel_data if has_kernels(model) else None
    return pd.pack(model.platform, mode, stroke=stroke, cond_limit=cond_limit, kernel_data=kernel)


@jit_sig(RHS_SIG)
def model_rhs(t, y, data, dydt):
    """dy/dt (21,) = [ẋ (19), P_in, P_diss (W)] at (t, y); returns the kernel's status."""
    u = np.empty(6)
    input_at(t, data, u)
    b, p, prm = K._unpack(data[30:])
    return K.rhs_aug(y, u, b, p, prm, int(data[0]), dydt, np.empty(K.N_WS))


@jit_sig(JAC_SIG)
def model_jacobian(t, y, data, J):
    """∂(dy/dt)/∂y (21, 21) into J (zeroed by the caller): the model's exact 19 × 19 block
    and the energy rows ∂(P_in, P_diss)/∂x (without them a fixed step's simplified Newton
    sees the energy states' lagging corrections as divergence)."""
    u = np.empty(6)
    input_at(t, data, u)
    b, p, prm = K._unpack(data[30:])
    st = K.jacobian(y, u, b, p, prm, int(data[0]), J, np.empty(K.N_WS))
    if st == 0:
        K.energy_rate_jacobian(y, u, b, p, prm, int(data[0]), J)
    return st


def status_text(status: int) -> str:
    """A sentence for a kernel status (0: ok)."""
    return STATUS_TEXT.get(int(status), f"the model kernel failed with status {int(status)}")
