"""hd.identify on synthetic runs of a rig whose parameters differ from every preset."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import hexadyn as hd
from reference.synthetic_runs import start_model, synthetic_run, true_value

#: the slow checks below take about a minute each on two loaded cores (make test-slow)
PARAMS = ["m_p", "I_xx", "I_yy", "I_zz", "I_b", "R_L", "La", "Ra", "Kt"]


@pytest.fixture(scope="module")
def short_run():
    return synthetic_run(1.0)


def test_step1_recovers_the_parameters_closely(short_run):
    run, truth = short_run
    res = hd.identify(start_model(), run, PARAMS, method="inverse-dynamics")
    for n in PARAMS:
        tv = true_value(truth, n)
        # the filter's derivatives limit step 1 (La weakest: τ = La/Ra is below 1 ms)
        assert res.estimates[n] == pytest.approx(tv, rel=0.2 if n == "La" else 0.02)
    assert res.unidentifiable == [] and all(res.identifiable.values())
    df = res.to_pandas()
    assert list(df.index) == PARAMS and set(df.columns) >= {"estimate", "low_95", "high_95"}


def _run_differing_in(duration=1.0, **values):
    """A run of the start model with only ``values`` changed (the others then fit exactly)."""
    return synthetic_run(duration, model=start_model().with_params(**values))


def test_only_the_product_m_g_c_g_is_named_unidentifiable():
    run, truth = _run_differing_in(m_p=1.52, m_g=0.19)
    res = hd.identify(start_model(), run, ["m_p", "m_g", "c_g"], method="inverse-dynamics")
    assert res.identifiable == {"m_p": True, "m_g": False, "c_g": False}
    assert len(res.unidentifiable) == 1 and "m_g, c_g" in res.unidentifiable[0]
    assert res.intervals["m_g"] == (-np.inf, np.inf) and res.intervals["c_g"] == (-np.inf, np.inf)
    m = res.model  # the estimates stay on the manifold the data fix: m_g·c_g is right
    assert m.params.m_g * m.params.c_g == pytest.approx(
        truth.params.m_g * truth.params.c_g, rel=1e-2
    )


def test_force_mode_leaves_the_motor_unidentifiable(short_run):
    run, truth = short_run
    forces = truth.params.Kt * run.currents
    frun = hd.Measurement(run.t, run.leg_lengths, forces=forces)
    res = hd.identify(start_model(), frun, ["m_p", "I_zz", "Ra"], method="inverse-dynamics")
    assert res.unidentifiable == ["Ra"] and res.intervals["Ra"] == (-np.inf, np.inf)
    assert res.estimates["m_p"] == pytest.approx(truth.params.m_p, rel=1e-3)


def test_output_error_refines_two_parameters():
    run, truth = _run_differing_in(0.6, m_p=1.52, R_L=0.09)
    res = hd.identify(start_model(), run, ["m_p", "R_L"])
    assert res.step2 is not None and res.step2.status.startswith("converged")
    for n in ("m_p", "R_L"):
        assert res.estimates[n] == pytest.approx(true_value(truth, n), rel=1e-6)
    assert res.residuals["L"].max() < 1e-8
    assert isinstance(res.model, hd.BondGraphModel)


def test_bad_requests_are_refused(short_run):
    run, _ = short_run
    with pytest.raises(hd.ParameterError, match="g is not identified"):
        hd.identify(start_model(), run, ["g"])
    with pytest.raises(hd.ParameterError, match="two-body"):
        hd.identify(start_model(), run, ["cyl_mass"])
    with pytest.raises(hd.ParameterError, match="method"):
        hd.identify(start_model(), run, ["m_p"], method="magic")
    with pytest.raises(hd.StateError, match="Measurement or a CSV"):
        hd.identify(start_model(), [42], ["m_p"])


def test_a_run_leaving_the_stroke_is_flagged(short_run):
    run, _ = short_run
    L = run.leg_lengths.copy()
    L[500:520, 0] = 0.451
    bad = hd.Measurement(run.t, L, voltages=run.voltages, currents=run.currents, name="bad")
    with pytest.warns(UserWarning, match="leg 1 leaves its stroke"):
        res = hd.identify(start_model(), bad, ["m_p"], method="inverse-dynamics")
    assert any("leaves its stroke" in f for f in res.flags)


@pytest.mark.slow
def test_noise_free_recovery_to_1e_6():
    run, truth = synthetic_run(2.0)
    res = hd.identify(start_model(), run, PARAMS)
    for n in PARAMS:
        assert res.estimates[n] == pytest.approx(true_value(truth, n), rel=1e-6)


@pytest.mark.slow
def test_noisy_runs_inside_the_intervals_which_shrink_with_length():
    widths = {}
    for duration in (1.5, 3.0):
        run, truth = synthetic_run(duration, noise=True, seed=1)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            res = hd.identify(start_model(), run, PARAMS)
        for n in PARAMS:
            lo, hi = res.intervals[n]
            assert lo <= true_value(truth, n) <= hi, (duration, n, lo, hi)
        widths[duration] = {n: res.intervals[n][1] - res.intervals[n][0] for n in PARAMS}
        assert res.unidentifiable == []
    assert all(widths[3.0][n] < widths[1.5][n] for n in PARAMS)


@pytest.mark.slow
def test_validation_on_a_held_out_run():
    truth = start_model().with_params(m_p=1.52, R_L=0.09, Kt=10.6)
    run, _ = synthetic_run(1.0, noise=True, seed=2, model=truth)
    held, _ = synthetic_run(1.0, noise=True, seed=3, model=truth)
    res = hd.identify(start_model(), run, ["m_p", "R_L", "Kt"], validation=held)
    e, s = res.validation["estimated"], res.validation["start"]
    assert np.sqrt(np.mean(e["L"] ** 2)) < np.sqrt(np.mean(s["L"] ** 2))
    assert np.all(e["L"] < 3e-5)
    assert truth.params.Kt == pytest.approx(res.estimates["Kt"], rel=1e-2)


@pytest.mark.slow
def test_noise_free_closed_loop_log_with_held_inputs():
    from hexadyn.simulation.compiled_run import closed_loop

    truth = start_model().with_params(m_p=1.52, R_L=0.09, La=0.0018, Kt=10.6)
    plat = truth.platform
    L0 = plat.inverse_kinematics(plat.home).lengths
    Vh = truth.holding_voltages(plat.home)

    def controller(t, x):
        pose = hd.Pose.from_quaternion(x[:3], x[3:7], scalar_first=True)
        L = plat.inverse_kinematics(pose).lengths
        return (
            Vh
            + 0.15 * np.sin(2 * np.pi * np.array([0.7, 1.9, 3.1, 0.9, 2.3, 3.7]) * t)
            - 300.0 * (L - L0)
        )

    run = closed_loop(
        truth, truth.state(plat.home), controller, 1000.0, 2.0, rtol=1e-10, atol=1e-12
    )
    x = run.x
    L = plat.inverse_kinematics(hd.Pose.from_quaternion(x[:, :3], x[:, 3:7], scalar_first=True))
    log = hd.Measurement(run.t, L.lengths, voltages=np.vstack([run.u, run.u[-1:]]),
                         currents=x[:, 13:], hold="zoh")  # fmt: skip
    res = hd.identify(start_model(), log, ["m_p", "R_L", "La", "Kt"])
    # the four fixed steps per sample leave ~1e-6 (one step: R_L and La off by ~1e-3); La,
    # the weakest (τ = La/Ra below the sample period, and damped by the loop), measured 6e-5
    for n, rel in (("m_p", 1e-5), ("R_L", 1e-5), ("La", 3e-4), ("Kt", 1e-5)):
        assert res.estimates[n] == pytest.approx(true_value(truth, n), rel=rel)


def test_voltages_without_currents_name_the_motor_combination(short_run):
    """With i = F/Kt only the term (La/Kt)·R_L·L̈ separates Kt, Ra and R_L, and only the
    known gravity terms fix the scale of Ra against the inertias: both reported as nearly
    open combinations, without intervals (the estimates stay on the valley: m_p close)."""
    run, truth = short_run
    bare = hd.Measurement(run.t, run.leg_lengths, voltages=run.voltages)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the free members may leave their ranges
        res = hd.identify(start_model(), bare, PARAMS, method="inverse-dynamics")
    text = " ".join(res.unidentifiable)
    assert "nearly" in text and all(n in text for n in ("R_L", "Ra", "Kt"))
    for n in ("R_L", "Ra", "Kt"):
        assert res.intervals[n] == (-np.inf, np.inf) and not res.identifiable[n]
    assert res.estimates["m_p"] == pytest.approx(truth.params.m_p, rel=1e-3)


def test_platform_com_is_recovered():
    com = np.array([0.004, -0.003, 0.01])
    truth = hd.BondGraphModel(start_model().platform.replace(com=com))
    run, _ = synthetic_run(0.5, model=truth)
    res = hd.identify(start_model(), run, ["c_x", "c_y", "c_z", "m_p"])
    got = np.array([res.estimates[n] for n in ("c_x", "c_y", "c_z")])
    assert np.abs(got - com).max() < 1e-8  # m (measured 4e-10)
    assert res.unidentifiable == [] and np.array_equal(res.model.platform.com, got)


def _force_rig(**values):
    return hd.BondGraphModel(hd.preset("hydraulic66"), actuator=hd.IdealForce(), **values)


def test_force_driven_rig_without_motor_constants():
    """A rig without La, Ra, Kt (hydraulic66 as a force source), logged with its leg forces."""
    truth = _force_rig(m_p=1100.0, R_L=260.0, I_P=np.diag([800.0, 800.0, 1250.0]))
    home = truth.platform.home
    t = np.arange(401) * 1e-3
    w = 2 * np.pi * np.array([1.1, 2.3, 3.7, 1.7, 2.9, 4.1])
    F = truth.holding_forces(home) * (1 + 0.03 * np.sin(np.outer(t, w) + np.arange(6)))
    sim = hd.simulate(truth, truth.state(home), hd.TimeSeries(t, F, kind="force"), t[-1],
                      t_eval=t, mode="force", rtol=1e-11, atol=1e-13)  # fmt: skip
    run = hd.Measurement(sim.t, sim.leg_lengths, forces=F)
    names = ["m_p", "I_zz", "R_L"]
    res = hd.identify(_force_rig(), run, names)
    for n in names:
        assert res.estimates[n] == pytest.approx(true_value(truth, n), rel=1e-7)
    with pytest.raises(hd.ParameterError, match="no DC motor constants"):
        hd.identify(_force_rig(), run, ["m_p", "La"])
    volt = hd.Measurement(sim.t, sim.leg_lengths, voltages=F / 100.0)
    with pytest.raises(hd.StateError, match="give the leg forces"):
        hd.identify(_force_rig(), volt, ["m_p"])


def _two_body(**values):
    model = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    if not values:
        return model
    par = model.legs.parameters()
    par.update({k: np.full(6, v) for k, v in values.items()})
    return model.with_legs(hd.TwoBodyLegs(**par))


def test_two_body_inertias_that_only_add_are_named_as_their_combination():
    run, _ = synthetic_run(0.4, model=_two_body(cyl_inertia_perp=0.004))
    res = hd.identify(
        _two_body(), run, ["m_p", "cyl_inertia_perp", "pis_inertia_perp"],
        method="inverse-dynamics",
    )  # fmt: skip
    assert len(res.unidentifiable) == 1
    assert res.unidentifiable[0].startswith("cyl_inertia_perp, pis_inertia_perp (only")
    assert res.identifiable["m_p"] and not res.identifiable["cyl_inertia_perp"]
    m = res.model.legs.parameters()  # the sum, the one thing the data fix, is right
    total = m["cyl_inertia_perp"][0] + m["pis_inertia_perp"][0]
    assert total == pytest.approx(0.004 + 0.000705285, rel=2e-2)


@pytest.mark.slow
def test_two_body_leg_parameters_are_recovered_by_step_2():
    truth = _two_body(cyl_mass=0.5, pis_com=0.11, cyl_inertia_perp=0.004).with_params(m_p=1.45)
    run, _ = synthetic_run(0.6, model=truth)
    names = ["m_p", "cyl_mass", "pis_com", "cyl_inertia_perp"]
    res = hd.identify(_two_body(), run, names)
    for n in names:  # measured: within 1e-9
        assert res.estimates[n] == pytest.approx(true_value(truth, n), rel=1e-6)


def test_open_directions_get_a_sparse_basis():
    """An SVD mixes two independent open directions; the basis names each pair apart."""
    from hexadyn.identification.inverse_ls import canonical_directions, identifiable_sets

    a = np.array([1.0, -1.0, 0.0, 0.0, 0.0])  # φ0 − φ1 open
    b = np.array([0.0, 0.0, 1.0, 0.0, -2.0])  # φ2 − 2 φ4 open
    mixed = [(a + b) / np.sqrt(7), (a - 0.5 * b) / np.sqrt(3.5)]
    basis = canonical_directions(mixed)
    supports = sorted(tuple(np.flatnonzero(np.abs(v) > 1e-12)) for v in basis)
    assert supports == [(0, 1), (2, 4)]
    ident, est = identifiable_sets(basis, 5)
    assert ident.tolist() == [False, False, False, True, False]
    assert est.sum() == 3 and est[3]  # one member of each pair fixed
