"""A derived bond-graph model (:func:`hexadyn.bondgraph.derive`) as a problem of the
generic compiled Radau IIA integrator: every actuator of docs/actuators.md in
:func:`hexadyn.simulate`.

The augmented state of a run is y (n + 2,) = [x (n) | E_in, E_diss (J)]: the derived
model's n states (``DerivedModel.state_names``: pose, twist, the actuators' states) and the
integrals of the sources' power and of the dissipated power. :func:`derived_rhs`
(``RHS_SIG``) evaluates dy/dt = [ẋ, P_sources, P_dissipated] by the derived program's own
interpreter (:func:`hexadyn.bondgraph.derive_kernels.stored_and_powers`, which runs
:func:`~hexadyn.bondgraph.derive_kernels.run` and sums the power of every source and every
R on its bonds); :func:`derived_jacobian` (``JAC_SIG``) its exact n × n Jacobian by the
complex step through the same interpreter (:func:`hexadyn.bondgraph.derive_kernels.jacobian`),
the energy rows and columns zero (quadratures feed nothing back). Nothing here restates an
equation: the interpreter is the one source. The stop events are
:func:`hexadyn.simulation.events.platform_events`, which read the pose y[0:7] (the derived
layout starts with t (3) and the quaternion (4), as the compiled model's does).

The data vector (:func:`pack`) extends the run header of
:mod:`hexadyn.simulation.problem_data` (mode, input piece, event limits, b and p for the
events, entries [0:66)) by the derived program, its integers stored as exact floats::

    [66:71]    n_x, n_u, n_ops, n_fpar, n_data     (the index, :data:`N_INDEX` entries)
    [71:79]    hdr (N_HDR)                         } DerivedModel.kernel_args, read by
    [79:…]     prog (n_ops × N_COL, row-major)     } hexadyn.bondgraph.derive_kernels
    [… ]       fpar (n_fpar), data (n_data)        }

The input piece holds the six inputs of the derived model in ``input_names`` order (motor
voltages V_i, valve commands x_v_i, ...): :func:`hexadyn.simulation.problem_data.set_piece`
and :func:`~hexadyn.simulation.problem_data.set_input` set them between segments or calls
(a closed loop sets the controller's output with ``set_input``).
"""

from __future__ import annotations

import weakref

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hexadyn.bondgraph.derive_kernels as DK
from hexadyn._jit import ijit, jit, jit_sig
from hexadyn.bondgraph.derivation import DerivedModel, derive
from hexadyn.bondgraph.stewart import stewart_graph
from hexadyn.dynamics import params as P
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.errors import ParameterError
from hexadyn.simulation import problem_data as pd
from hexadyn.simulation.problem_data import input_at
from hexadyn.simulation.radau5_tableau import JAC_SIG, RHS_SIG

__all__ = [
    "N_INDEX",
    "derived_energy_batch",
    "derived_jacobian",
    "derived_of",
    "derived_rhs",
    "pack",
    "status_text",
    "uses_derived",
]

#: where the derived program's index starts: after the run header and b, p of the events
INDEX = pd.PLATFORM.stop
NX, NU, NOPS, NFPAR, NDATA = range(INDEX, INDEX + 5)
N_INDEX = 5
HDR = INDEX + N_INDEX
#: the actuator kinds whose voltage-mode equations the compiled model kernels hold
NATIVE_KINDS = ("linear-dc", "force")

STATUS_TEXT = {
    P.BAD_STATE: "the state became non-finite",
    P.BAD_INPUT: "the input became non-finite",
    P.ZERO_QUAT: "the state's quaternion became zero",
    P.NOT_PD: "the reduced inertia M of the derived equations stopped being positive definite",
    P.ZERO_LEG: "a leg reached zero length",
    P.SPIN: "a two-body leg reached a singular spin",
}

_DERIVED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def uses_derived(model, mode: str) -> bool:
    """True where :func:`hexadyn.simulate` runs ``model`` through its derived equations: a
    :class:`BondGraphModel` in voltage mode whose actuator the compiled model kernels do not
    hold (ball screw, hydraulic cylinder, series compliance). Force mode drives the legs'
    ports by forces, the compiled model's force mode, whatever the actuator."""
    if not isinstance(model, BondGraphModel) or mode != "voltage":
        return False
    return getattr(model.actuator, "kind", "linear-dc") not in NATIVE_KINDS


def derived_of(model: BondGraphModel) -> DerivedModel:
    """The derived equations of ``model`` (``derive(stewart_graph(model, "full"))``),
    built once per model object and kept while it lives."""
    d = _DERIVED.get(model)
    if d is None:
        d = derive(stewart_graph(model, view="full"))
        _DERIVED[model] = d
    return d


def pack(
    derived: DerivedModel,
    platform,
    *,
    stroke: ArrayLike | None = None,
    cond_limit: float = 1e6,
) -> NDArray[np.float64]:
    """The data vector of a run of ``derived`` (module docstring).

    Parameters
    ----------
    derived : DerivedModel with six inputs (one per leg)
    platform : hexadyn.Platform (UPS legs): base and platform joints of the stop events
    stroke : (6, 2) m, the limits of the stroke event, or None (no stroke event)
    cond_limit : the condition-number limit of the singularity event (> 1)
    """
    if derived.n_input != 6:
        raise ParameterError(
            f"the derived model has {derived.n_input} inputs; a run needs six (one per leg)"
        )
    prog, fpar, hdr, data = derived.kernel_args
    head = pd.pack(platform, "voltage", stroke=stroke, cond_limit=cond_limit)
    index = [derived.n_state, derived.n_input, prog.shape[0], fpar.size, data.size]
    parts = [head, index, hdr, prog.reshape(-1), fpar, data]
    return np.concatenate([np.asarray(a, dtype=float).reshape(-1) for a in parts])


@ijit
def unpack(data):
    """(n_x, prog, fpar, hdr, model data) of a data vector built by :func:`pack`."""
    nx, nops, nf, nd = int(data[NX]), int(data[NOPS]), int(data[NFPAR]), int(data[NDATA])
    o = HDR
    hdr = data[o : o + DK.N_HDR].astype(np.int64)
    o += DK.N_HDR
    prog = data[o : o + nops * DK.N_COL].astype(np.int64).reshape((nops, DK.N_COL))
    o += nops * DK.N_COL
    fpar = data[o : o + nf]
    o += nf
    return nx, prog, fpar, hdr, data[o : o + nd]


@ijit
def _state_and_powers(x, u, prog, fpar, hdr, mdata, dx, out):
    """dx (n_x,) and out (3,) = [E (J), P_sources, P_dissipated (W)] at (x, u) by the
    derived interpreter; returns its status."""
    st = DK._checked(x, u)
    if st != P.OK:
        return st
    nf, nr = hdr[DK.H_NF], hdr[DK.H_NROWS]
    return DK.stored_and_powers(
        x, u, prog, fpar, hdr, mdata, dx, np.empty((nr, nf)), np.empty(nr), np.empty(nr),
        np.empty((nf, nf)), np.empty(nf), np.empty(nf), np.empty(DK.N_SCR), out,
    )  # fmt: skip


@jit_sig(RHS_SIG)
def derived_rhs(t, y, data, dydt):
    """dy/dt (n + 2,) = [ẋ (n), P_sources, P_dissipated (W)] at (t, y); the input from the
    data vector's piece. Returns the interpreter's status (0: ok)."""
    nx, prog, fpar, hdr, mdata = unpack(data)
    u = np.empty(6)
    input_at(t, data, u)
    dx = np.empty(nx)
    out = np.empty(3)
    st = _state_and_powers(y[:nx].copy(), u, prog, fpar, hdr, mdata, dx, out)
    for i in range(nx):
        dydt[i] = dx[i]
    dydt[nx] = out[1]
    dydt[nx + 1] = out[2]
    return st


@jit_sig(JAC_SIG)
def derived_jacobian(t, y, data, J):
    """∂(dy/dt)/∂y (n + 2, n + 2) into J (zeroed by the caller): the derived model's exact
    n × n block and the energy rows ∂(P_sources, P_dissipated)/∂x, both by the complex step
    (:func:`hexadyn.bondgraph.derive_kernels.jacobian_with_powers`; the energy columns stay
    zero: E_in and E_diss feed nothing back). Without the energy rows the Newton iteration
    of a fixed step sees the energy states lag the motion by one iteration and judges a
    large power flow divergent. Returns the status of the real evaluation."""
    nx, prog, fpar, hdr, mdata = unpack(data)
    u = np.empty(6)
    input_at(t, data, u)
    Jx = np.zeros((nx + 2, nx))
    st = DK.jacobian_with_powers(y[:nx].copy(), u, prog, fpar, hdr, mdata, Jx)
    for i in range(nx + 2):
        for j in range(nx):
            J[i, j] = Jx[i, j]
    return st


@jit
def derived_energy_batch(X, U, data, out, dX):
    """out (N, 3) = [stored energy E (J), P_sources, P_dissipated (W)] and dX (N, n) = dx/dt
    at the samples X (N, n), U (N, 6); returns the first nonzero status (0: all ok; a
    failed sample's rows NaN)."""
    nx, prog, fpar, hdr, mdata = unpack(data)
    dx = np.empty(nx)
    o = np.empty(3)
    first = 0
    for k in range(X.shape[0]):
        st = _state_and_powers(X[k].copy(), U[k].copy(), prog, fpar, hdr, mdata, dx, o)
        if st != P.OK:
            if first == 0:
                first = st
            out[k, 0] = out[k, 1] = out[k, 2] = np.nan
            dX[k, :] = np.nan
        else:
            out[k, 0], out[k, 1], out[k, 2] = o[0], o[1], o[2]
            dX[k, :] = dx
    return first


def status_text(status: int) -> str:
    """A sentence for an interpreter status (0: ok)."""
    return STATUS_TEXT.get(int(status), f"the derived equations failed with status {int(status)}")
