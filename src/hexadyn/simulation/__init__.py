"""Simulation: input schedules, results, the integration driver (:func:`hexadyn.simulate`),
the compiled Radau IIA integrator and the papers' voltage scenarios."""
