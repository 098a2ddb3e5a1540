"""How :func:`hexadyn.simulation.driver` picks the model that evaluates the rhs (its ``backend=`` and
``method="compiled"`` options; issue 10).

Kept here so that simulate.py needs one call: :func:`solver_model`.
"""

from __future__ import annotations

import warnings

from hexadyn.dynamics.compiled import (
    BackendError,
    _Delegating,
    compile_model,
    numba_available,
    supports,
    supports_two_body,
)
from hexadyn.errors import SimulationError

BACKENDS = ("auto", "numpy", "numba")


def solver_model(model, backend: str, method: str, schedule, fixed_step):
    """The object whose ``rhs`` / ``rhs_aug`` / ``jacobian`` / ``power`` simulate calls.

    Parameters
    ----------
    model : the model given to simulate (a BondGraphModel, a FastModel/NumpyModel, or any
        duck-typed model)
    backend : "auto" | "numpy" | "numba"
    method : simulate's method ("compiled" needs the compiled twin)
    schedule : simulate's InputSchedule
    fixed_step : simulate's fixed_step (None for adaptive runs)

    Raises
    ------
    SimulationError
        An unknown backend; backend="numba" or method="compiled" where the compiled twin is
        not available; method="compiled" with inputs that are not piecewise constant.
    """
    if backend not in BACKENDS:
        raise SimulationError(f"backend must be one of {', '.join(BACKENDS)}, got {backend!r}")
    base = model.model if isinstance(model, _Delegating) else model
    if method == "compiled" and fixed_step is None:
        from hexadyn.simulation.driver import Constant, Piecewise

        if not isinstance(schedule, (Constant, Piecewise)):
            raise SimulationError(
                "method='compiled' integrates piecewise-constant inputs (Constant, Step, "
                f"Piecewise); got {schedule.describe()}: use method='Radau'"
            )
        if backend == "numpy":
            raise SimulationError("method='compiled' needs backend='auto' or 'numba'")
        if not supports(base):
            raise SimulationError(
                "method='compiled' covers the papers' model (BondGraphModel with PaperLegs); "
                f"got {type(base).__name__}: use method='Radau'"
            )
        backend = "numba"
    if backend == "numpy":
        return base
    if backend == "numba":
        try:
            return compile_model(base, backend="numba")
        except BackendError as exc:
            raise SimulationError(f"backend='numba': {exc}") from exc
    # auto
    if getattr(model, "backend", None) == "numba":
        return model
    if not (numba_available() and (supports(base) or supports_two_body(base))):
        return model
    try:
        return compile_model(base, backend="numba")
    except Exception as exc:  # a broken numba install must not break simulate
        warnings.warn(
            f"hexadyn.dynamics.compiled: the compiled model failed ({type(exc).__name__}: {exc}); "
            "simulating with the numpy model",
            UserWarning,
            stacklevel=3,
        )
        return model
