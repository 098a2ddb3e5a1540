"""Transition shim: the names of the former compiled twins, for callers not yet moved.

:class:`hexadyn.BondGraphModel` itself now evaluates everything with the numba kernels of
:mod:`hexadyn.dynamics.model_kernels` (both leg models), so there is no twin:

* ``compile_model(model)`` returns ``model`` itself;
* ``numba_available()`` is True (numba is a hard dependency);
* ``FastModel`` / ``FastTwoBodyModel`` are isinstance checks for a model with the papers' /
  two-body legs; ``NumpyModel`` matches nothing;
* ``supports(model)``: a model with the papers' legs (what the papers'-legs-only kernels of
  the compiled closed loop and the compiled integrator take); ``_params_vector(model)`` its
  kernel parameters.

This module goes once no caller imports it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

import hexadyn.dynamics.model_kernels as _model_kernels
from hexadyn.dynamics.leg_inertia import PaperLegs
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.dynamics.two_body import TwoBodyLegs
from hexadyn.errors import HexadynError


class BackendError(HexadynError, ImportError):
    """A requested evaluation path does not apply to this model."""


def numba_available() -> bool:
    """True: numba is a hard dependency."""
    return True


def _kernels():
    """The kernels module of the model."""
    return _model_kernels


def supports(model: Any) -> bool:
    """True for a BondGraphModel with the papers' legs (exact type PaperLegs)."""
    return isinstance(model, BondGraphModel) and type(model.legs) is PaperLegs


def supports_two_body(model: Any) -> bool:
    """True for a BondGraphModel with two-body legs."""
    return isinstance(model, BondGraphModel) and isinstance(model.legs, TwoBodyLegs)


def _params_vector(model: Any) -> NDArray[np.float64]:
    """The kernel parameter vector ``prm`` of a model (a copy)."""
    return np.array(model.kernel_args[2])


class _Delegating:
    """No model is wrapped any more; kept for isinstance checks (matches nothing)."""

    model: Any = None


class _Check(type):
    def __instancecheck__(cls, obj: Any) -> bool:
        return cls._check(obj)


class FastModel(metaclass=_Check):
    """isinstance(m, FastModel): m is a BondGraphModel with the papers' legs."""

    _check = staticmethod(supports)


class FastTwoBodyModel(metaclass=_Check):
    """isinstance(m, FastTwoBodyModel): m is a BondGraphModel with two-body legs."""

    _check = staticmethod(supports_two_body)


class NumpyModel(metaclass=_Check):
    """Matches nothing: there is no numpy model any more."""

    _check = staticmethod(lambda obj: False)


def compile_model(model: Any, backend: str = "auto") -> Any:
    """``model`` itself (it is compiled); ``backend`` is ignored."""
    return model
