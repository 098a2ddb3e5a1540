"""MJCF export (hexadyn.dynamics.mjcf): structure, MuJoCo loading, and the model's kernels with
two-body legs against MuJoCo's rigid solve on random workspace states."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest

import hexadyn as hd
import hexadyn.dynamics.mjcf as mjcf
from hexadyn.analysis.verify import MujocoMechanism, compare_with_mujoco, random_states


@pytest.fixture(scope="module")
def model():
    return hd.BondGraphModel(hd.preset("yildiz2012_twobody"))


@pytest.fixture(scope="module")
def papers():
    """The papers' lumped legs (yildiz2012), hinge friction off (exported exactly)."""
    return hd.BondGraphModel(hd.preset("yildiz2012")).with_params(R_theta=0.0)


def per_leg_legs(seed=0):
    rng = np.random.default_rng(seed)
    return hd.TwoBodyLegs(
        cyl_mass=rng.uniform(0.2, 0.6, 6),
        cyl_com=rng.uniform(0.05, 0.2, 6),
        cyl_inertia_perp=rng.uniform(2e-3, 5e-3, 6),
        cyl_inertia_axial=rng.uniform(1e-3, 2e-3, 6),
        pis_mass=rng.uniform(0.05, 0.2, 6),
        pis_com=rng.uniform(0.05, 0.2, 6),
        pis_inertia_perp=rng.uniform(3e-4, 1e-3, 6),
        pis_inertia_axial=rng.uniform(1e-4, 5e-4, 6),
    )


# ---------------------------------------------------------------------- without mujoco
def test_structure(model):
    root = ET.fromstring(hd.to_mjcf(model))
    assert root.tag == "mujoco" and root.get("model") == "yildiz2012_twobody"
    opt = root.find("option")
    assert [float(x) for x in opt.get("gravity").split()] == [0.0, 0.0, -9.81]
    plat = root.find("worldbody/body[@name='platform']")
    assert plat.find("freejoint") is not None
    assert float(plat.find("inertial").get("mass")) == model.params.m_p
    assert np.allclose([float(x) for x in plat.get("pos").split()], model.platform.home.position)
    assert len(plat.findall("site")) == 6
    hinges = root.findall(".//joint[@type='hinge']")
    slides = root.findall(".//joint[@type='slide']")
    assert len(hinges) == 12 and len(slides) == 6
    assert all(float(s.get("damping")) == model.params.R_L for s in slides)
    assert len(root.findall("equality/connect")) == 6
    motors = root.findall("actuator/motor")
    assert [m.get("joint") for m in motors] == [f"s{k}" for k in range(1, 7)]
    cyl = root.find("worldbody/body[@name='cyl1']")
    assert float(cyl.find("inertial").get("mass")) == 0.44
    assert float(cyl.find("body/inertial").get("mass")) == 0.135
    # first hinge axis = the legs' e₁
    e1 = [float(x) for x in cyl.find("joint").get("axis").split()]
    assert np.allclose(e1, model.legs.ujoint_axis[0], atol=0, rtol=1e-15)
    assert root.find("keyframe/key[@name='hold']") is not None


def test_bad_input(model):
    papers = hd.BondGraphModel(hd.preset("yildiz2012"))
    with pytest.raises(hd.ParameterError, match="m_u = 0 kg"):
        hd.to_mjcf(papers.with_legs(hd.PaperLegs(0.0, 0.005, 0.2, 0.5)))
    with pytest.raises(hd.ParameterError, match="I_b = 0 kg m"):
        hd.to_mjcf(papers.with_legs(hd.PaperLegs(0.1, 0.0, 0.2, 0.5)))
    legs = per_leg_legs()
    p = legs.parameters()
    p["pis_mass"] = np.r_[p["pis_mass"][:5], 0.0]
    with pytest.raises(hd.ParameterError, match="pis_mass of leg 6 is 0 kg"):
        hd.to_mjcf(model.with_legs(hd.TwoBodyLegs(**p)))
    p = legs.parameters()
    p["cyl_inertia_axial"] = p["cyl_inertia_perp"] * 3
    with pytest.raises(hd.ParameterError, match="triangle inequality"):
        hd.to_mjcf(model.with_legs(hd.TwoBodyLegs(**p)))
    with pytest.raises(hd.ParameterError, match="spin=True"):
        hd.to_mjcf(model.with_legs(hd.TwoBodyLegs(**dict(legs.parameters(), spin=False))))
    with pytest.raises(hd.ParameterError, match="timestep"):
        hd.to_mjcf(model, timestep=0.0)
    with pytest.raises(hd.ParameterError, match="BondGraphModel"):
        hd.to_mjcf("model")
    with pytest.raises(hd.ParameterError, match="I_P .*triangle"):
        hd.to_mjcf(model.with_params(I_P=[0.01, 0.01, 0.05]))
    # names are escaped
    assert ET.fromstring(hd.to_mjcf(model, name='a "<b>"')).get("model") == 'a "<b>"'


# ---------------------------------------------------------------------- with mujoco
def test_loads_home_and_hold(model):
    mujoco = pytest.importorskip("mujoco")
    m = mujoco.MjModel.from_xml_string(hd.to_mjcf(model))
    assert (m.nq, m.nv, m.neq, m.nu) == (25, 24, 6, 6)
    assert np.isclose(m.body("platform").mass[0], model.params.m_p)
    assert np.allclose(m.opt.gravity, [0, 0, -model.params.g])
    mech = MujocoMechanism(model.with_params(R_theta=0.0))
    home = model.platform.home
    F = model.holding_forces(home)
    mech.set_state(home, np.zeros(6), F)
    pos_err, vel_err = mech.closure()
    assert pos_err < 1e-15 and vel_err == 0.0
    rigid, soft = mech.accelerations()
    assert np.abs(rigid).max() < 1e-12  # the model's holding forces hold MuJoCo's mechanism
    # the keyframe carries the same holding forces
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    assert np.allclose(d.ctrl, F, rtol=1e-12)


@pytest.mark.parametrize("which", ["preset", "per_leg"])
def test_rigid_solve_agrees(model, which):
    """≥ 50 random workspace states: forward dynamics = MuJoCo's rigid solve to ≤ 1e-9 rel."""
    pytest.importorskip("mujoco")
    m = model if which == "preset" else model.with_legs(per_leg_legs(3))
    m = m.with_params(R_theta=0.0)  # R_L maps exactly to slide damping, R_θ does not
    states = random_states(m.platform, 50, seed=1, twist_scale=2.0)
    res = compare_with_mujoco(m, states)
    assert res["rigid"] <= 1e-9
    assert res["closure_pos"] <= 1e-14 and res["closure_vel"] <= 1e-14
    # plain mj_forward (soft constraints) agrees only to its softness: for scale
    assert 1e-7 < res["soft"] < 1e-3


def test_leg_spin_matches_mujoco(model):
    """ω_L = ω_⊥ + σ u (docs/two-body-leg.md "Leg spin") equals MuJoCo's cylinder angular
    velocity."""
    pytest.importorskip("mujoco")
    m = model.with_legs(per_leg_legs(5))
    mech = MujocoMechanism(m)
    for pose, tw, F in random_states(m.platform, 10, seed=2, twist_scale=3.0):
        mech.set_state(pose, tw, F)
        wl = m.legs.leg_angular_velocity(m.leg_kinematics(pose, tw))
        assert np.abs(wl - mech.leg_angular_velocities()).max() <= 1e-13 * np.abs(wl).max()
        sig = m.legs.spin_rate(m.leg_kinematics(pose, tw))
        assert np.abs(sig).max() > 1e-3  # the spin is really exercised
        # both bodies turn together; COM velocities v_c, v_p
        wp, vp_mj = mech.body_velocities("pis")
        _, vc_mj = mech.body_velocities("cyl")
        vc, vp = m.legs.body_com_velocities(m.leg_kinematics(pose, tw))
        assert np.abs(wp - wl).max() <= 1e-13 * np.abs(wl).max()
        assert np.abs(vc - vc_mj).max() <= 1e-13 * np.abs(vc).max()
        assert np.abs(vp - vp_mj).max() <= 1e-13 * np.abs(vp).max()


def test_no_spin_model_disagrees_with_mujoco(model):
    """The rigid comparison can fail: the no-spin leg with axial inertia is not MuJoCo's."""
    pytest.importorskip("mujoco")
    legs = per_leg_legs(6)
    m = model.with_legs(legs).with_params(R_theta=0.0)
    states = random_states(m.platform, 5, seed=4, twist_scale=3.0)
    mech = MujocoMechanism(m)
    nospin = m.with_legs(hd.TwoBodyLegs(**dict(legs.parameters(), spin=False)))
    worst = 0.0
    for pose, tw, F in states:
        mech.set_state(pose, tw, F)
        ref, _ = mech.accelerations()
        a = nospin.forward_dynamics(pose, tw, F)
        worst = max(worst, np.abs(a - ref).max() / np.abs(ref).max())
    assert worst > 1e-6


# ---------------------------------------------------------------------- the papers' legs
def test_lumped_structure(papers):
    root = ET.fromstring(hd.to_mjcf(papers))
    legs = papers.legs
    slides = root.findall(".//joint[@type='slide']")
    assert [float(j.get("armature")) for j in slides] == [legs.m_u] * 6
    cyl = root.find("worldbody/body[@name='cyl1']")
    assert [float(v) for v in cyl.find("inertial").get("pos").split()] == [0.0, 0.0, 0.0]
    # the stand-in masses are negligible next to the platform
    for body in root.iter("body"):
        if body.get("name", "").startswith(("cyl", "pis")):
            assert float(body.find("inertial").get("mass")) <= 1e-11 * papers.params.m_p
    loads = root.findall("actuator/general")
    assert [g.get("site") for g in loads] == [f"a{k}" for k in range(1, 7)]
    w = float(loads[0].get("biasprm").split()[0])  # along the gear, the gravity direction
    assert np.isclose(w, legs.c_g * legs.m_g * papers.params.g, rtol=1e-9)
    assert [float(v) for v in loads[0].get("gear").split()] == [0, 0, -1, 0, 0, 0]


@pytest.mark.parametrize("preset", ["yildiz2012", "generic66"])
def test_lumped_rigid_solve_agrees(preset):
    """≥ 50 random workspace states: forward dynamics of the papers' legs = MuJoCo's rigid
    solve of the lumped export; the residual is the stand-in masses' (∝ NEGLIGIBLE)."""
    pytest.importorskip("mujoco")
    m = hd.BondGraphModel(hd.preset(preset)).with_params(R_theta=0.0)
    states = random_states(m.platform, 50, seed=1, twist_scale=2.0)
    res = compare_with_mujoco(m, states)
    assert res["rigid"] <= 100 * mjcf.NEGLIGIBLE
    assert res["closure_pos"] <= 1e-14 and res["closure_vel"] <= 1e-14
    assert 1e-7 < res["soft"] < 1e-2


def test_lumped_tilted_gravity_and_payload_agree(papers):
    """A gravity vector off −z and a payload off the platform's COM export too: the leg
    weight loads follow γ, the platform body is the combined rigid body."""
    pytest.importorskip("mujoco")
    m = papers.with_params(gravity=[1.2, -0.7, -9.6]).with_payload(
        hd.Payload(mass=0.8, com=[0.03, -0.02, 0.05], inertia=[2e-3, 3e-3, 4e-3])
    )
    res = compare_with_mujoco(m, random_states(m.platform, 20, seed=5, twist_scale=2.0))
    assert res["rigid"] <= 100 * mjcf.NEGLIGIBLE


def test_lumped_residual_scales_with_the_stand_in(papers, monkeypatch):
    """The only modelling error of the lumped export is ε: 100 × ε gives ~100 × residual."""
    pytest.importorskip("mujoco")
    states = random_states(papers.platform, 10, seed=2, twist_scale=2.0)
    r12 = compare_with_mujoco(papers, states)["rigid"]
    monkeypatch.setattr(mjcf, "NEGLIGIBLE", 1e-10)
    r10 = compare_with_mujoco(papers, states)["rigid"]
    assert 50 < r10 / r12 < 200


def test_lumped_comparison_can_fail(papers):
    """MuJoCo's mechanism of yildiz2012 is not that of other leg parameters."""
    pytest.importorskip("mujoco")
    mech = MujocoMechanism(papers)
    legs = papers.legs
    for other in (
        hd.PaperLegs(2 * legs.m_u, legs.I_b, legs.m_g, legs.c_g),
        hd.PaperLegs(legs.m_u, 2 * legs.I_b, legs.m_g, legs.c_g),
        hd.PaperLegs(legs.m_u, legs.I_b, legs.m_g, 0.5 * legs.c_g),
    ):
        worst = 0.0
        for pose, tw, F in random_states(papers.platform, 3, seed=4, twist_scale=3.0):
            mech.set_state(pose, tw, F)
            ref, _ = mech.accelerations()
            a = papers.with_legs(other).forward_dynamics(pose, tw, F)
            worst = max(worst, np.abs(a - ref).max() / np.abs(ref).max())
        assert worst > 1e-4


# ---------------------------------------------------------------------- mujoco_state
@pytest.mark.parametrize("which", ["papers", "two_body"])
def test_mujoco_state_round_trips(which, papers, model):
    """qpos, qvel of mujoco_state put the platform at the state's pose and twist (read back
    from MuJoCo's kinematics), close the six loops and move the legs with the platform."""
    mujoco = pytest.importorskip("mujoco")
    m = papers if which == "papers" else model
    mech = MujocoMechanism(m)
    mm, d = mech.m, mech.d
    res = np.zeros(6)
    for pose, tw, F in random_states(m.platform, 10, seed=7, twist_scale=3.0):
        x = m.state(pose, tw, np.zeros(6))
        qpos, qvel = hd.mujoco_state(m, x)
        d.qpos[:], d.qvel[:] = qpos, qvel
        mujoco.mj_forward(mm, d)
        b = mech._plat_body
        assert np.abs(d.xpos[b] - pose.position).max() <= 1e-15
        R = np.array(d.xmat[b]).reshape(3, 3)
        assert np.abs(R - pose.rotation).max() <= 1e-15
        mujoco.mj_objectVelocity(mm, d, mujoco.mjtObj.mjOBJ_BODY, b, res, 0)
        assert np.abs(res - tw).max() <= 1e-14 * np.abs(tw).max()
        pos_err, vel_err = mech.closure()
        assert pos_err <= 1e-14 and vel_err <= 1e-13
        # the legs' rates are those MuJoCo's constraint Jacobian gives (verify.py's way)
        mech.set_state(pose, tw, F)
        assert np.abs(d.qvel - qvel).max() <= 1e-12 * np.abs(qvel).max()
        assert np.abs(d.qpos - qpos).max() == 0.0


def test_mujoco_state_of_a_run(papers):
    """Rows of a result's states map row by row; shapes; bad shapes refused."""
    home = papers.platform.home
    x0 = papers.state(home)
    res = hd.simulate(papers, x0, hd.Constant(papers.holding_voltages(home) + 0.5), 0.05)
    qpos, qvel = hd.mujoco_state(papers, res.x)
    assert qpos.shape == (len(res.t), 25) and qvel.shape == (len(res.t), 24)
    q1, v1 = hd.mujoco_state(papers, res.x[-1])
    assert np.array_equal(q1, qpos[-1]) and np.array_equal(v1, qvel[-1])
    Lh = np.linalg.norm(
        home.position
        + papers.platform.platform_points @ home.rotation.T
        - papers.platform.base_points,
        axis=1,
    )
    assert np.abs(qpos[:, 9::3] - (res.leg_lengths - Lh)).max() <= 1e-15
    assert np.abs(qvel[:, 8::3] - res.leg_rates).max() <= 1e-14
    assert np.abs(res.leg_lengths - Lh).max() > 1e-4  # the run moved
    with pytest.raises(hd.StateError, match="shape"):
        hd.mujoco_state(papers, np.zeros(18))
    with pytest.raises(hd.StateError, match="non-finite"):
        hd.mujoco_state(papers, np.full(19, np.nan))
