"""Simulation: input schedules (:mod:`.inputs`), the integration driver :func:`hexadyn.simulate`
(:mod:`.driver`; its paths :mod:`.compiled_path` and :mod:`.stepwise`), stop events
(:mod:`.events`), results (:mod:`.result`, :mod:`.signals`, :mod:`.result_plot`), the generic
compiled Radau IIA integrator (:mod:`.radau5`) and the papers' model as its problem
(:mod:`.model_problem`, :mod:`.problem_data`, :mod:`.compiled_run`), and the papers' voltage
scenarios (:mod:`.scenarios`)."""
