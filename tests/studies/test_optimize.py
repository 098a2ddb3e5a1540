"""The design-optimisation driver: differential evolution in this process and with the Dask
map on a real LocalCluster, and a study's task as the objective."""

import functools

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.studies.optimize import (
    PENALTY,
    DaskMap,
    StudyObjective,
    optimize_design,
    optimize_study,
)


def shifted_sphere(x, centre):
    return float(np.sum((np.asarray(x) - centre) ** 2))


def test_in_process_finds_the_minimum():
    f = functools.partial(shifted_sphere, centre=np.array([0.3, -0.2]))
    res = optimize_design(f, [(-1, 1), (-1, 1)], workers=1, maxiter=60, seed=1, tol=1e-8)
    np.testing.assert_allclose(res.x, [0.3, -0.2], atol=1e-3)


def test_dask_map_keeps_order_and_gives_the_same_optimum(local_client):
    f = functools.partial(shifted_sphere, centre=np.array([0.3, -0.2]))
    xs = [np.array([k, 0.0]) for k in range(7)]
    assert DaskMap(local_client)(f, xs) == [f(x) for x in xs]
    a = optimize_design(f, [(-1, 1), (-1, 1)], workers=1, maxiter=4, seed=4)
    b = optimize_design(f, [(-1, 1), (-1, 1)], client=local_client, maxiter=4, seed=4)
    np.testing.assert_array_equal(a.x, b.x)  # deferred updating: the map changes nothing


def test_study_objective_penalises_broken_limits():
    study = hd.Study(
        rig="yildiz2012", task={"kind": "track", "duration": 0.3}, samples=1,
        vary=[hd.studies.Vary("task.omega_n", low=5.0, high=40.0)],
        metrics=("rms_error", "saturation_fraction"), limits={"saturation_fraction": 0.05},
    )  # fmt: skip
    obj = StudyObjective(study, "rms_error", sense="min")
    ok, broken = obj([10.0]), obj([40.0])
    row = obj.evaluate([40.0])
    assert row["saturation_fraction"] > 0.05  # a stiff loop saturates the motors
    assert ok < 1.0 and broken == pytest.approx(
        PENALTY + (row["saturation_fraction"] - 0.05) / 0.05
    )
    res = optimize_study(study, "rms_error", sense="min", workers=1, maxiter=4, popsize=4)
    assert 5.0 <= res.best["task.omega_n"] <= 40.0 and res.row["saturation_fraction"] <= 0.05
    assert res.fun == pytest.approx(res.row["rms_error"])
