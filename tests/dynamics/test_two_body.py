"""Two-body legs (docs/two-body-leg.md): the leg terms' invariants, the kernels against an
independent per-body Kane reference, energy, the zero-mass limit, presets/files, the TOML key
list and bad input."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

import hexadyn as hd
from hexadyn import parameters as keys
from hexadyn.dynamics import leg_motion as bg
from hexadyn.dynamics import model_batch_kernels as KB
from hexadyn.dynamics.model import N_STATE, QUAT, TWIST
from hexadyn.dynamics.two_body import TwoBodyLegs, default_ujoint_axes
from hexadyn.geometry.platform import platform_from_dict
from reference.numpy_model import platform_bias, platform_virtual_inertia
from reference.two_body_numpy import TwoBodyNumpy

H = 1e-30  # complex step
G = 9.81

RIG = dict(
    cyl_mass=0.44,
    cyl_com=0.12,
    cyl_inertia_perp=3.4e-3,
    cyl_inertia_axial=1.4e-4,
    pis_mass=0.135,
    pis_com=0.125,
    pis_inertia_perp=7.1e-4,
    pis_inertia_axial=4.3e-6,
)


def per_leg_legs(seed: int = 0, **kw) -> TwoBodyLegs:
    """Different parameters on every leg and a large axial inertia (exercises the spin)."""
    rng = np.random.default_rng(seed)
    return TwoBodyLegs(
        cyl_mass=rng.uniform(0.2, 0.6, 6),
        cyl_com=rng.uniform(0.05, 0.2, 6),
        cyl_inertia_perp=rng.uniform(1e-3, 5e-3, 6),
        cyl_inertia_axial=rng.uniform(1e-3, 2e-3, 6),
        pis_mass=rng.uniform(0.05, 0.2, 6),
        pis_com=rng.uniform(0.05, 0.2, 6),
        pis_inertia_perp=rng.uniform(1e-4, 1e-3, 6),
        pis_inertia_axial=rng.uniform(1e-4, 5e-4, 6),
        **kw,
    )


@pytest.fixture(scope="module")
def plat():
    return hd.preset("yildiz2012")


def random_pose(plat, rng):
    h = plat.home
    R = hd.Pose.from_angles(np.zeros(3), rng.uniform(-0.08, 0.08, 3)).rotation @ h.rotation
    return hd.Pose.from_matrix(h.position + rng.uniform(-0.015, 0.015, 3), R)


def exp_so3(w, h):
    """exp(h [w]×) for complex h (Rodrigues; analytic in h)."""
    th = np.sqrt(w @ w)
    if th == 0.0:
        return np.eye(3) + 0j * h
    K = bg.skew(w / th)
    return np.eye(3) + np.sin(h * th) * K + (1 - np.cos(h * th)) * K @ K


def moved(pose, v, h):
    """(position, rotation) after moving along the twist v for a (complex) time h."""
    return pose.position + h * v[3:], exp_so3(v[:3], h) @ pose.rotation


def models(plat):
    rng = np.random.default_rng(5)
    axes = default_ujoint_axes(plat.home.position + plat.platform_points - plat.base_points)
    tilted = axes + 0.3 * rng.normal(size=(6, 3))  # not perpendicular to the leg
    return {
        "rig": hd.BondGraphModel(plat, legs=TwoBodyLegs(**RIG)),
        "per_leg": hd.BondGraphModel(plat, legs=per_leg_legs()),
        "tilted_axes": hd.BondGraphModel(plat, legs=per_leg_legs(1, ujoint_axis=tilted)),
        "no_spin": hd.BondGraphModel(plat, legs=per_leg_legs(2, spin=False)),
    }


def kernel_terms(model, pos, R, v=None):
    """(Ĩ, Q_free) from the model kernel at a (possibly complex) pose and twist."""
    dt = np.result_type(pos, R, np.float64 if v is None else v)
    T = np.asarray(pos, dtype=dt)[None]
    Rs = np.asarray(R, dtype=dt)[None]
    V = np.zeros((1, 6), dtype=dt) if v is None else np.asarray(v, dtype=dt)[None]
    M, Q = np.empty((1, 6, 6), dtype=dt), np.empty((1, 6), dtype=dt)
    KL, Ld = np.empty((1, 6, 6), dtype=dt), np.empty((1, 6), dtype=dt)
    st = np.zeros(1, dtype=np.int64)
    KB.terms_batch(T, Rs, V, model.kernel_data, M, Q, KL, Ld, st)
    assert st[0] == 0
    return M[0], Q[0]


def kernel_leg_terms(model, pose, v):
    """The legs' Ĩ_legs and h_legs = G_legs v − Q_grav,legs from the kernel (no friction)."""
    m = model.with_params(R_L=0.0, R_theta=0.0)
    p = m.params
    M, Q = kernel_terms(m, pose.position, pose.rotation, v)
    M_legs = M - platform_virtual_inertia(pose.rotation, p.I_P, p.m_p)
    h = -Q - platform_bias(pose.rotation, p.I_P, v[:3])
    h[5] -= p.m_p * p.g
    return M_legs, h


# ---------------------------------------------------------------------- interface invariants
@pytest.mark.parametrize("which", ["rig", "per_leg", "tilted_axes", "no_spin"])
def test_interface_invariants(plat, which):
    """The reference leg terms: Ĩ_legs PSD, G v = bias, dĨ/dt = G + Gᵀ with the product's
    gyristor matrix, gravity = −∇V, T = ½ vᵀĨv; and the kernel equals them."""
    model = models(plat)[which]
    gyr = model.legs.gyristor
    legs = TwoBodyNumpy(model.legs)
    rng = np.random.default_rng(11)
    b, p = model._b, model._p
    for _ in range(5):
        pose = random_pose(plat, rng)
        v = rng.normal(0, 1.0, 6)
        kin = model.leg_kinematics(pose, v)
        M = legs.virtual_inertia(kin)
        Gm = gyr(kin)
        bias = legs.bias(kin)
        Mk, hk = kernel_leg_terms(model, pose, v)
        assert np.abs(Mk - M).max() <= 1e-13 * np.abs(M).max()
        hr = bias - legs.gravity(kin, model.params.g)
        assert np.abs(hk - hr).max() <= 1e-13 * np.abs(hr).max()
        # symmetric positive semi-definite
        assert np.abs(M - M.T).max() <= 1e-16 * np.abs(M).max() + 1e-18
        assert np.linalg.eigvalsh(M).min() >= -1e-15
        # G v = bias
        assert np.abs(Gm @ v - bias).max() <= 1e-14 * np.abs(bias).max()
        # dĨ/dt = G + Gᵀ (complex step along the motion)
        pos, R = moved(pose, v, 1j * H)
        dM = legs.virtual_inertia(bg.leg_kinematics(b, p, pos, R)).imag / H
        assert np.abs(dM - (Gm + Gm.T)).max() <= 1e-13 * np.abs(dM).max()
        # gravity = −∇V on the twist (complex step of the potential along each direction)
        Q = legs.gravity(kin, G)
        grad = np.array(
            [
                legs.potential_energy(bg.leg_kinematics(b, p, *moved(pose, e, 1j * H)), G).imag / H
                for e in np.eye(6)
            ]
        )
        assert np.abs(Q + grad).max() <= 1e-13 * np.abs(Q).max()
        # kinetic energy = ½ vᵀ Ĩ v
        T = legs.kinetic_energy(kin)
        assert abs(T - 0.5 * v @ M @ v) <= 1e-15 * T


def test_batched_kinematics_match_single(plat):
    model = models(plat)["per_leg"]
    rng = np.random.default_rng(3)
    poses = [random_pose(plat, rng) for _ in range(4)]
    batch = hd.Pose.stack(poses)
    Mb = model.virtual_inertia(batch)
    for k, ps in enumerate(poses):
        assert np.abs(Mb[k] - model.virtual_inertia(ps)).max() <= 1e-14 * np.abs(Mb[k]).max()
    Qb = model.generalized_gravity(batch)
    for k, ps in enumerate(poses):
        assert np.abs(Qb[k] - model.generalized_gravity(ps)).max() <= 1e-14


# ---------------------------------------------------------------------- independent Kane form
def _leg_velocities(nu, q, u, L, e1, dc, dp, spin):
    """docs/two-body-leg.md "Per-leg kinematics" and "Body COM velocities", one leg at nu."""
    ad = nu[3:] + np.cross(nu[:3], q)
    Ld = u @ ad
    ud = (ad - Ld * u) / L
    wp = np.cross(u, ud)
    c = u @ e1
    sig = c * (wp @ e1) / (1 - c**2) if spin else 0.0
    wL = wp + sig * u
    return ad, Ld, ud, wp, sig, wL, dc * ud, ad - dp * ud


def kane_reference(legs: TwoBodyLegs, kin, g: float):
    """M_legs and h_legs (incl. gravity) from the per-body formulas, body by body.

    Written from docs/two-body-leg.md directly (partial velocities by evaluating the velocity
    formulas at unit twists; bias accelerations from its second derivatives), sharing
    nothing with the implementation but the leg kinematics.
    """
    par = legs.parameters()
    e1s = legs.ujoint_axis
    spin = legs.spin
    gvec = np.array([0.0, 0.0, -g])
    M = np.zeros((6, 6))
    h = np.zeros(6)
    nu = kin.v
    for i in range(6):
        q, u, L = kin.q[i], kin.s[i], kin.L[i]
        e1 = e1s[i]
        dc, dp = par["cyl_com"][i], par["pis_com"][i]
        mc, mp = par["cyl_mass"][i], par["pis_mass"][i]
        P = np.eye(3) - np.outer(u, u)

        args = (q, u, L, e1, dc, dp, spin)
        cols = [_leg_velocities(e, *args) for e in np.eye(6)]
        Vc = np.array([c[6] for c in cols]).T
        Vp = np.array([c[7] for c in cols]).T
        W = np.array([c[5] for c in cols]).T
        ad, Ld, ud, wp, sig, wL, vc, vp = _leg_velocities(nu, *args)
        w = nu[:3]
        # bias accelerations (ν̇ = 0), "Second derivatives"
        add = np.cross(w, np.cross(w, q))
        Ldd = u @ add + L * (ud @ ud)
        udd = (add - Ldd * u - 2 * Ld * ud) / L
        wpd = np.cross(u, udd)
        c = u @ e1
        cd = ud @ e1
        ww = wp @ e1
        wwd = wpd @ e1
        sigd = ((cd * ww + c * wwd) * (1 - c**2) + 2 * c**2 * cd * ww) / (1 - c**2) ** 2
        if not spin:
            sigd = 0.0
        wLd = wpd + sigd * u + sig * ud
        ac = dc * udd
        ap = add - dp * udd
        Ic = par["cyl_inertia_perp"][i] * P + par["cyl_inertia_axial"][i] * np.outer(u, u)
        Ip = par["pis_inertia_perp"][i] * P + par["pis_inertia_axial"][i] * np.outer(u, u)
        if not spin:  # ω_L = ω_⊥: the axial inertia never spins up
            Ic = par["cyl_inertia_perp"][i] * P
            Ip = par["pis_inertia_perp"][i] * P
        Ib = Ic + Ip
        M += mc * Vc.T @ Vc + mp * Vp.T @ Vp + W.T @ Ib @ W
        h += mc * Vc.T @ (ac - gvec) + mp * Vp.T @ (ap - gvec)
        h += W.T @ (Ib @ wLd + np.cross(wL, Ib @ wL))
    return M, h


@pytest.mark.parametrize("which", ["rig", "per_leg", "tilted_axes", "no_spin"])
def test_against_kane_reference(plat, which):
    model = models(plat)[which]
    legs = model.legs
    ref = TwoBodyNumpy(legs)
    rng = np.random.default_rng(21)
    for _ in range(5):
        pose = random_pose(plat, rng)
        v = rng.normal(0, 1.5, 6)
        kin = model.leg_kinematics(pose, v)
        Mr, hr = kane_reference(legs, kin, G)
        M, hm = kernel_leg_terms(model, pose, v)
        assert np.abs(M - Mr).max() <= 1e-13 * np.abs(Mr).max()
        assert np.abs(hm - hr).max() <= 1e-13 * np.abs(hr).max()
        # the numpy reference too
        assert np.abs(ref.virtual_inertia(kin) - Mr).max() <= 1e-14 * np.abs(Mr).max()
        hn = ref.bias(kin) - ref.gravity(kin, G)
        assert np.abs(hn - hr).max() <= 1e-13 * np.abs(hr).max()


def test_spin_off_equals_spin_without_axial_inertia(plat):
    base = dict(RIG, cyl_inertia_axial=0.0, pis_inertia_axial=0.0)
    a = hd.BondGraphModel(plat, legs=TwoBodyLegs(**base, spin=True))
    b = hd.BondGraphModel(plat, legs=TwoBodyLegs(**base, spin=False))
    c = hd.BondGraphModel(plat, legs=TwoBodyLegs(**RIG, spin=True))
    rng = np.random.default_rng(2)
    pose, v, F = random_pose(plat, rng), rng.normal(0, 1, 6), rng.normal(0, 5, 6)
    assert np.array_equal(a.forward_dynamics(pose, v, F), b.forward_dynamics(pose, v, F))
    # the spin matters once the legs have axial inertia
    assert np.abs(c.forward_dynamics(pose, v, F) - a.forward_dynamics(pose, v, F)).max() > 1e-6


# ---------------------------------------------------------------------- energy
def _energy_cs(model, pose, v, h):
    """(Ĩ from the kernel, V from the reference) along the motion at complex time h."""
    pos, R = moved(pose, v, h)
    kin = bg.leg_kinematics(model._b, model._p, pos, R)
    p = model.params
    V = p.m_p * p.g * pos[2] + TwoBodyNumpy(model.legs).potential_energy(kin, p.g)
    return kernel_terms(model, pos, R)[0], V


@pytest.mark.parametrize("which", ["rig", "per_leg", "tilted_axes", "no_spin"])
def test_power_balance_at_random_states(plat, which):
    """d(KE + PE)/dt = Σ F_i L̇_i (no friction) to ≤ 1e-12 relative at random states."""
    model = models(plat)[which].with_params(R_L=0.0, R_theta=0.0)
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(10):
        pose, v, F = random_pose(plat, rng), rng.normal(0, 1.0, 6), rng.normal(0, 5, 6)
        vd = model.forward_dynamics(pose, v, F)
        M = model.virtual_inertia(pose)
        M_c, Vc = _energy_cs(model, pose, v, 1j * H)
        Mdot = M_c.imag / H
        dT = v @ M @ vd + 0.5 * v @ Mdot @ v
        dV = Vc.imag / H
        PF = F @ model.leg_kinematics(pose, v).Ldot
        scale = max(abs(dT), abs(dV), abs(PF))
        worst = max(worst, abs(dT + dV - PF) / scale)
    assert worst <= 1e-12


def test_energy_conserved_free_motion(plat):
    """g = 0, F = 0, no friction, random initial twist: drift ≤ 1e-9 relative over 1 s."""
    model = hd.BondGraphModel(plat, legs=per_leg_legs(4), g=0.0, R_L=0.0, R_theta=0.0)
    rng = np.random.default_rng(9)
    v0 = np.r_[rng.normal(0, 0.15, 3), rng.normal(0, 0.015, 3)]
    x0 = model.state(plat.home, v0, np.zeros(6))
    F = np.zeros(6)

    def f(t, x):
        return model.rhs_force(t, x, F)

    t_eval = np.linspace(0.0, 1.0, 21)
    sol = solve_ivp(f, (0, 1.0), x0, method="DOP853", rtol=1e-12, atol=1e-14, t_eval=t_eval)
    assert sol.success
    E0 = model.energy(x0).total
    drift = max(abs(model.energy(sol.y[:, k]).total - E0) for k in range(sol.y.shape[1]))
    assert drift <= 1e-9 * E0
    # it really moved and the legs really spun
    x1 = sol.y[:, -1]
    assert np.linalg.norm(x1[:3] - x0[:3]) > 1e-3
    kin = model.leg_kinematics(model.pose_of(x1), x1[TWIST])
    assert np.abs(model.legs.spin_rate(kin)).max() > 1e-3


# ---------------------------------------------------------------------- zero-mass limit
def test_zero_masses_equal_papers_massless_legs(plat):
    base = hd.BondGraphModel(hd.preset("yildiz2012_damped"))  # R_L, R_theta both non-zero
    paper0 = base.with_params(m_u=0.0, I_b=0.0, m_g=0.0)
    two0 = base.with_legs(per_leg_legs().with_masses_scaled(0.0))
    rng = np.random.default_rng(13)
    for _ in range(10):
        pose, v, F = random_pose(plat, rng), rng.normal(0, 1, 6), rng.normal(0, 5, 6)
        a_p = paper0.forward_dynamics(pose, v, F)
        a_t = two0.forward_dynamics(pose, v, F)
        assert np.abs(a_t - a_p).max() <= 1e-12 * np.abs(a_p).max()
        acc = rng.normal(0, 1, 6)
        f_p = paper0.inverse_dynamics(pose, v, acc)
        f_t = two0.inverse_dynamics(pose, v, acc)
        assert np.abs(f_t - f_p).max() <= 1e-12 * np.abs(f_p).max()
        x = paper0.state(pose, v)
        u = rng.normal(3, 1, 6)
        d_p, d_t = paper0.rhs(0, x, u), two0.rhs(0, x, u)
        assert np.abs(d_t - d_p).max() <= 1e-12 * np.abs(d_p).max()
    # and the massless legs leave the rigid-platform Newton–Euler equations
    p = base.params
    pose, v, F = random_pose(plat, rng), rng.normal(0, 1, 6), rng.normal(0, 5, 6)
    m0 = two0.with_params(R_L=0.0, R_theta=0.0)
    kin = m0.leg_kinematics(pose, v)
    Iw = pose.rotation @ p.I_P @ pose.rotation.T
    w = v[:3]
    wrench = kin.KL.T @ F
    wd = np.linalg.solve(Iw, wrench[:3] - np.cross(w, Iw @ w))
    td = wrench[3:] / p.m_p - [0, 0, p.g]
    assert np.allclose(m0.forward_dynamics(pose, v, F), np.r_[wd, td], rtol=1e-13, atol=1e-13)


# ---------------------------------------------------------------------- whole model with it
def test_jacobian_complex_step_matches_fd(plat):
    """The kernel's complex-step Jacobian with two-body legs against finite differences."""
    model = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    rng = np.random.default_rng(1)
    x = model.state(random_pose(plat, rng), rng.normal(0, 0.5, 6))
    u = model.holding_voltages(plat.home)
    J = model.jacobian(0.0, x, u)
    eps = 1e-6
    Jfd = np.empty_like(J)
    for k in range(N_STATE):
        dx = np.zeros(N_STATE)
        dx[k] = eps
        Jfd[:, k] = (model.rhs(0, x + dx, u) - model.rhs(0, x - dx, u)) / (2 * eps)
    assert np.abs(J - Jfd).max() <= 1e-6 * np.abs(J).max()
    A, B = model.linearize(x, u)
    assert A.shape == (18, 18) and np.all(np.isfinite(A))
    Phi = model.state_matrix(plat.home)
    assert np.all(np.isfinite(np.linalg.eigvals(Phi)))


def test_inverse_forward_roundtrip(plat):
    model = models(plat)["per_leg"]
    rng = np.random.default_rng(4)
    pose, v, acc = random_pose(plat, rng), rng.normal(0, 1, 6), rng.normal(0, 1, 6)
    F = model.inverse_dynamics(pose, v, acc)
    assert np.allclose(model.forward_dynamics(pose, v, F), acc, rtol=1e-12, atol=1e-12)


# ---------------------------------------------------------------------- presets and files
def test_preset_picks_two_body_legs():
    plat = hd.preset("yildiz2012_twobody")
    model = hd.BondGraphModel(plat)
    assert isinstance(model.legs, TwoBodyLegs)
    par = model.legs.parameters()
    assert np.all(par["cyl_mass"] == 0.44) and np.all(par["pis_mass"] == 0.135)
    assert isinstance(model.with_params(R_L=0.1).legs, TwoBodyLegs)
    assert isinstance(model.with_legs(None).legs, hd.PaperLegs)
    # default axes: unit, horizontal, perpendicular to the home legs
    e1 = model.legs.ujoint_axis
    h = plat.home
    u = h.position + plat.platform_points @ h.rotation.T - plat.base_points
    u /= np.linalg.norm(u, axis=1)[:, None]
    assert np.allclose(np.linalg.norm(e1, axis=1), 1) and np.allclose(e1[:, 2], 0)
    assert np.abs(np.sum(e1 * u, axis=1)).max() < 1e-15
    assert 3.5 < model.holding_voltages(h)[0] < 3.8


def _rig_dict(**two_body):
    return {
        "version": 1,
        "name": "t",
        "geometry": {
            "base_radius": 0.175,
            "platform_radius": 0.15,
            "base_pair_centres_deg": [0.0, 120.0, 240.0],
            "base_pair_chord": 0.04,
            "platform_pair_centres_deg": [60.0, 180.0, 300.0],
            "platform_pair_chord": 0.04,
        },
        "home": {"position": [0, 0, 0.4]},
        "model": {
            k: (v.tolist() if isinstance(v, np.ndarray) else v)
            for k, v in hd.preset("yildiz2012").params["model"].items()
        },
        "two_body_legs": two_body,
    }


def test_file_section_per_leg_values_and_axes():
    axes = [[1.0, 0.0, 0.0]] * 6
    tb = dict(RIG, cyl_mass=[0.4, 0.41, 0.42, 0.43, 0.44, 0.45], spin=False, ujoint_axis=axes)
    plat = platform_from_dict(_rig_dict(**tb))
    model = hd.BondGraphModel(plat)
    par = model.legs.parameters()
    assert par["cyl_mass"][5] == 0.45 and not par["spin"]
    assert np.array_equal(model.legs.ujoint_axis, np.array(axes))
    with pytest.raises(hd.ConfigError, match="unknown key 'cyl_mas'"):
        platform_from_dict(_rig_dict(**dict(RIG, cyl_mas=1.0)))
    with pytest.raises(hd.ConfigError, match="spin"):
        platform_from_dict(_rig_dict(**dict(RIG, spin="yes")))
    plat = platform_from_dict(_rig_dict(cyl_mass=0.4))
    with pytest.raises(hd.ParameterError, match="missing"):
        hd.BondGraphModel(plat)


def test_default_axes_follow_the_platform():
    a, b = hd.preset("yildiz2012"), hd.preset("generic66")
    ma = hd.BondGraphModel(a, legs=TwoBodyLegs(**RIG))
    mb = hd.BondGraphModel(b, legs=ma.legs)  # legs bound to a, reused on b
    for plat, m in ((a, ma), (b, mb)):
        h = plat.home
        lv = h.position + plat.platform_points @ h.rotation.T - plat.base_points
        assert np.allclose(m.legs.ujoint_axis, default_ujoint_axes(lv), rtol=0, atol=1e-15)
    assert not np.allclose(ma.legs.ujoint_axis, mb.legs.ujoint_axis)
    assert ma.legs.parameters()["ujoint_axis"] is None
    given = TwoBodyLegs(**RIG, ujoint_axis=[0.0, 1.0, 0.0])
    assert np.array_equal(hd.BondGraphModel(b, legs=given).legs.ujoint_axis, [[0, 1, 0]] * 6)


def test_default_axis_vertical_leg_falls_back_to_ex():
    lv = np.array(
        [[0, 0, 0.4], [0.1, 0, 0.4], [0, 0.1, 0.4], [0, 0, 1], [-0.1, 0, 0.4], [0, -1, 1]]
    )
    e = default_ujoint_axes(lv)
    assert np.array_equal(e[0], [1, 0, 0]) and np.array_equal(e[3], [1, 0, 0])
    assert np.allclose(e[1], [0, -1, 0]) and np.allclose(np.linalg.norm(e, axis=1), 1)


# ---------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "key", ["cyl_mass", "pis_mass", "cyl_inertia_perp", "pis_inertia_axial", "cyl_inertia_axial"]
)
def test_negative_mass_or_inertia(key):
    with pytest.raises(hd.ParameterError, match=key + r"\[2\] \(leg 3\) = -0.1"):
        TwoBodyLegs(**dict(RIG, **{key: [0.1, 0.1, -0.1, 0.1, 0.1, 0.1]}))


def test_com_outside_body():
    with pytest.raises(hd.ParameterError, match=r"cyl_com\[0\].*0.35 m lies outside the cylinder"):
        TwoBodyLegs(**dict(RIG, cyl_com=0.35), cyl_length=0.30)
    with pytest.raises(hd.ParameterError, match=r"pis_com\[0\].*outside the piston"):
        TwoBodyLegs(**dict(RIG, pis_com=-0.01), pis_length=0.25)
    with pytest.raises(hd.ParameterError, match="cyl_length.*must be > 0"):
        TwoBodyLegs(**RIG, cyl_length=0.0)
    TwoBodyLegs(**RIG, cyl_length=0.30, pis_length=0.25)  # fine


def test_bad_shapes_and_values():
    with pytest.raises(hd.ParameterError, match="scalar or six values"):
        TwoBodyLegs(**dict(RIG, cyl_mass=[1.0, 2.0]))
    with pytest.raises(hd.ParameterError, match="not finite"):
        TwoBodyLegs(**dict(RIG, pis_com=np.nan))
    with pytest.raises(hd.ParameterError, match=r"ujoint_axis\[1\] \(leg 2\).*is zero"):
        TwoBodyLegs(**RIG, ujoint_axis=[[1, 0, 0], [0, 0, 0]] + [[1, 0, 0]] * 4)
    with pytest.raises(hd.ParameterError, match="spin must be True or False"):
        TwoBodyLegs(**RIG, spin="yes")


def test_unbound_and_homeless(plat):
    legs = TwoBodyLegs(**RIG)
    with pytest.raises(hd.ParameterError, match="not bound to a platform"):
        legs.leg_table()
    homeless = hd.Platform.from_points(plat.base_points, plat.platform_points)
    with pytest.raises(hd.ParameterError, match="has none: give ujoint_axis"):
        legs.bind(homeless)


def test_leg_parallel_to_first_axis_is_singular(plat):
    # e₁ of leg 1 along the leg itself at home: rejected when the model is built
    h = plat.home
    lv = h.position + plat.platform_points @ h.rotation.T - plat.base_points
    axes = default_ujoint_axes(lv)
    bad = axes.copy()
    bad[0] = lv[0]
    with pytest.raises(hd.SingularityError, match="leg 1 is .*parallel to its first universal"):
        hd.BondGraphModel(plat, legs=TwoBodyLegs(**RIG, ujoint_axis=bad))
    # e₁ of leg 4 along the leg at a nearby pose: fine at home, singular there
    pose = hd.Pose.from_matrix(h.position + [0.01, 0.0, 0.0], h.rotation)
    lv2 = pose.position + plat.platform_points @ pose.rotation.T - plat.base_points
    ax2 = axes.copy()
    ax2[3] = lv2[3]
    model = hd.BondGraphModel(plat, legs=TwoBodyLegs(**RIG, ujoint_axis=ax2))
    with pytest.raises(hd.SingularityError, match="leg 4"):
        model.forward_dynamics(pose, np.zeros(6), np.zeros(6))
    x = model.state(plat.home)
    x[:3] = pose.position
    with pytest.raises(hd.SingularityError, match="leg 4"):
        model.rhs(0.0, x, np.zeros(6))
    assert QUAT.start == 3  # layout used above


# ---------------------------------------------------------------------- property test
@settings(max_examples=40)
@given(
    seed=st.integers(0, 2**31 - 1),
    spin=st.booleans(),
    tilt=st.floats(0.0, 0.8),
    twist=st.floats(0.01, 3.0),
)
def test_property_kane_and_power(seed, spin, tilt, twist):
    """Random legs, axes, poses and twists: the model equals the per-body Kane reference and
    d(KE + PE)/dt = Σ F·L̇ (no friction)."""
    plat = hd.preset("yildiz2012")
    rng = np.random.default_rng(seed)
    lv = plat.home.position + plat.platform_points - plat.base_points
    axes = default_ujoint_axes(lv) + tilt * rng.normal(size=(6, 3))
    legs = per_leg_legs(seed % 1000, ujoint_axis=axes, spin=spin)
    try:
        model = hd.BondGraphModel(plat, legs=legs, R_L=0.0, R_theta=0.0)
    except hd.SingularityError:  # a random axis along a home leg: rejected, fine
        return
    pose = random_pose(plat, rng)
    v = twist * rng.normal(size=6)
    F = rng.normal(0, 5, 6)
    kin = model.leg_kinematics(pose, v)
    Mr, hr = kane_reference(model.legs, kin, G)
    M, hm = kernel_leg_terms(model, pose, v)
    assert np.abs(M - Mr).max() <= 1e-12 * np.abs(Mr).max()
    assert np.abs(hm - hr).max() <= 1e-12 * np.abs(hr).max()
    vd = model.forward_dynamics(pose, v, F)
    M_c, Vc = _energy_cs(model, pose, v, 1j * H)
    dT = v @ model.virtual_inertia(pose) @ vd + 0.5 * v @ (M_c.imag / H) @ v
    PF = F @ kin.Ldot
    dV = Vc.imag / H
    assert abs(dT + dV - PF) <= 1e-11 * max(abs(dT), abs(dV), abs(PF))


# ---------------------------------------------------------------------- the TOML key list
def test_from_table_accepts_exactly_the_toml_keys():
    """The [two_body_legs] TOML keys and TwoBodyLegs share one key list."""
    table = dict.fromkeys(keys.PARAMETER_NAMES, 0.1)
    legs = hd.TwoBodyLegs.from_table({**table, "cyl_length": 0.3, "pis_length": 0.25})
    assert isinstance(legs, hd.TwoBodyLegs)
    with pytest.raises(hd.ParameterError, match=r"unknown \[two_body_legs\] key\(s\) \['nope'\]"):
        hd.TwoBodyLegs.from_table({**table, "nope": 1.0})
    with pytest.raises(hd.ParameterError, match="missing"):
        hd.TwoBodyLegs.from_table({"cyl_mass": 0.1})
