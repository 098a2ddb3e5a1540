"""Compiled hot paths of hexadyn (issue 10; numba, optional: ``pip install 'hexadyn[fast]'``).

* :func:`compile_model` — the compiled twin of a model, equal to it to ≤ 1e-12 relative on
  1 000 random states (tests/test_fast*.py), with the same errors; every other attribute
  delegates to the numpy model:

  - :class:`FastModel` for :class:`hexadyn.BondGraphModel` with the papers' legs: ``rhs``,
    ``rhs_force``, exact 19 × 19 ``jacobian`` / ``jacobian_force``, ``forward_dynamics``,
    ``power``, ``energy``, ``rhs_aug`` (rhs + energy rates) and threaded ``rhs_batch``;
  - :class:`FastTwoBodyModel` for two-body legs (issue 8's compiled forward dynamics inside
    a compiled rhs);
  - :class:`FastOrthogonalModel` for the 3-2-1 :class:`hexadyn.OrthogonalModel`;
  - :class:`NumpyModel` (the model itself behind the same interface) otherwise.
* :func:`inverse_kinematics_batch`, :func:`phi_batch` — batched, threaded IK with K^L and
  the papers' Φ over N poses (:func:`hexadyn.stability_scan` uses the latter).
* :mod:`hexadyn.fast._fk` — single-pose Newton forward kinematics of UPS legs, the twin of
  :func:`hexadyn.kinematics.newton_fk`, which (like ``Platform.forward_kinematics``) uses it
  under ``backend="auto"``; imported on the first FK call, never by this package.
* :mod:`hexadyn.fast.integrate` — ``integrate`` (the compiled Radau5, one call per run),
  ``closed_loop`` (fixed control rate); ``hd.simulate(method="compiled")`` uses it, and
  ``hd.simulate(backend="auto")`` (the default) evaluates with the twin.
* :mod:`hexadyn.fast.closed_loop` — ``sampled_tracking``: the whole zero-order-hold loop of
  the Stewart controllers (computed torque, joint PD, LQR; saturation, RK4 plant) in one
  call; ``hexadyn.control.stewart.track(rate=..., backend="auto")`` uses it.

Without numba every entry point either falls back to the numpy path (``backend="auto"``) or
raises :class:`BackendError` with the install hint (``backend="numba"``); importing this
package never needs numba. Kernels compile once per machine (``cache=True``: about 35 s
cold for all of them, well under a second warm).
"""

from __future__ import annotations

from .batch import inverse_kinematics_batch, phi_batch
from .model import (
    BackendError,
    FastModel,
    FastOrthogonalModel,
    FastTwoBodyModel,
    NumpyModel,
    compile_model,
    numba_available,
    supports,
)

__all__ = [
    "BackendError",
    "FastModel",
    "FastOrthogonalModel",
    "FastTwoBodyModel",
    "NumpyModel",
    "compile_model",
    "inverse_kinematics_batch",
    "numba_available",
    "phi_batch",
    "supports",
]
