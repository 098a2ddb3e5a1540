"""Compiled hot paths of hexadyn (issue 10; numba, optional: ``pip install 'hexadyn[fast]'``).

* :func:`compile_model` — the compiled twin of a :class:`hexadyn.BondGraphModel` (the
  papers' legs): ``rhs``, ``rhs_force``, ``jacobian`` (exact 19 × 19), ``forward_dynamics``,
  ``power`` and ``rhs_batch``, equal to the numpy model to ≤ 1e-12 relative
  (tests/test_fast.py); everything else delegates to the numpy model.
* :func:`inverse_kinematics_batch`, :func:`phi_batch` — batched, threaded IK / K^L and the
  papers' Φ over N poses.
* :func:`integrate` (:mod:`hexadyn.fast.integrate`) — the compiled stiff integrator.

Without numba every entry point either falls back to the numpy path (``backend="auto"``) or
raises :class:`BackendError` with the install hint (``backend="numba"``); importing this
package never needs numba.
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
