"""Parameter identification from measured runs (docs/identification.md).

* :class:`Measurement` — a measured run (leg lengths, voltages or leg forces, currents);
* :func:`identify` — weighted least squares on the inverse dynamics, then output-error
  refinement through the compiled model; :class:`IdentificationResult`;
* :func:`excitation_trajectory` — a periodic task-space trajectory that keeps the stacked
  base regressor well conditioned.

The regressor form itself is :mod:`hexadyn.dynamics.regressor` (``model.regressor``).
"""
