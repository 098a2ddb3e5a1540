"""The rigid body the kernels see: COM offset, payload and gravity vector.

Checked against independent descriptions of the same physical rig: the platform frame moved
to the COM (every joint shifted by hand), the base frame rotated so that gravity points along
−z, a payload merged by hand into the platform's mass and inertia; and against the power
balance and finite differences of the rhs.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.errors import ParameterError
from hexadyn.rotations import exp_so3

COM = np.array([0.012, -0.021, 0.034])  # m, platform frame
I_P = np.array([[0.02, 0.001, -0.002], [0.001, 0.015, 0.0005], [-0.002, 0.0005, 0.01]])


def _cases(rng, home, n):
    """n (pose, twist, leg forces) near home."""
    out = []
    for _ in range(n):
        pose = hd.Pose.from_matrix(
            home.position + rng.uniform(-0.03, 0.03, 3), exp_so3(rng.uniform(-0.1, 0.1, 3))
        )
        out.append((pose, rng.normal(0, 1, 6) * [1, 1, 1, 0.2, 0.2, 0.2], rng.normal(5, 3, 6)))
    return out


def _offset_and_shifted(preset: str):
    """The same rig twice: platform frame off the COM (com = COM), and at the COM (joints
    p_i − COM, com = 0), with the home pose mapped t_B = t_A + R c."""
    base = hd.preset(preset)
    a = base.replace(com=COM)
    home_b = hd.Pose.from_matrix(base.home.position + base.home.rotation @ COM, base.home.rotation)
    b = base.replace(platform_points=base.platform_points - COM, home=home_b)
    return (
        hd.BondGraphModel(a, I_P=I_P, R_L=0.7, R_theta=0.002),
        hd.BondGraphModel(b, I_P=I_P, R_L=0.7, R_theta=0.002),
    )


@pytest.mark.parametrize("preset", ["yildiz2012_damped", "yildiz2012_twobody"])
def test_com_offset_equals_shifted_joints(preset):
    """Pose map A -> B: R_B = R, t_B = t + r, ω_B = ω, ṫ_B = ṫ + ω × r (r = R c); the
    accelerations: ẗ_B = ẗ + ω̇ × r + ω × (ω × r). Forward and inverse dynamics, energies,
    the 19-state rhs and the holding forces agree to 1e-12."""
    ma, mb = _offset_and_shifted(preset)
    for pose, v, F in _cases(np.random.default_rng(3), ma.platform.home, 6):
        R, t = pose.rotation, pose.position
        w, td = v[:3], v[3:]
        r = R @ COM
        pose_b = hd.Pose.from_matrix(t + r, R)
        v_b = np.r_[w, td + np.cross(w, r)]
        acc_a = ma.forward_dynamics(pose, v, F)
        acc_b = mb.forward_dynamics(pose_b, v_b, F)
        wd = acc_a[:3]
        mapped = np.r_[wd, acc_a[3:] + np.cross(wd, r) + np.cross(w, np.cross(w, r))]
        np.testing.assert_allclose(mapped, acc_b, rtol=0, atol=1e-12 * np.abs(acc_b).max())
        np.testing.assert_allclose(
            ma.inverse_dynamics(pose, v, acc_a), mb.inverse_dynamics(pose_b, v_b, acc_b),
            rtol=1e-12, atol=1e-12 * np.abs(F).max(),
        )  # fmt: skip
        np.testing.assert_allclose(
            ma.holding_forces(pose), mb.holding_forces(pose_b), rtol=1e-12, atol=1e-12
        )
        cur = ma.holding_currents(pose) + 0.1
        xa, xb = ma.state(pose, v, cur), mb.state(pose_b, v_b, cur)
        Ea, Eb = ma.energy(xa), mb.energy(xb)
        assert abs(Ea.total - Eb.total) <= 1e-12 * abs(Eb.total)
        assert abs(Ea.kinetic - Eb.kinetic) <= 1e-12 * Eb.kinetic
        V = ma.holding_voltages(pose) + 0.3
        fa, fb = ma.rhs(0.0, xa, V), mb.rhs(0.0, xb, V)
        np.testing.assert_allclose(fa[3:7], fb[3:7], rtol=0, atol=1e-12)  # q̇
        np.testing.assert_allclose(fa[13:], fb[13:], rtol=0, atol=1e-12 * np.abs(fb[13:]).max())


def _rotated_rig(Q):
    """yildiz2012_damped in a base frame B' = Qᵀ B: points b' = Qᵀ b, gravity Qᵀ(0, 0, −g)."""
    base = hd.preset("yildiz2012_damped")
    h = base.home
    plat = base.replace(
        base_points=base.base_points @ Q,
        home=hd.Pose.from_matrix(Q.T @ h.position, Q.T @ h.rotation),
    )
    return hd.BondGraphModel(plat, I_P=I_P, gravity=Q.T @ [0.0, 0.0, -9.81])


def test_tilted_gravity_equals_rotated_rig():
    """The rig in a base frame rotated by Q, gravity Qᵀ(0, 0, −g): every vector maps by Qᵀ,
    the leg forces, energies and holding forces are the same."""
    m0 = hd.BondGraphModel(hd.preset("yildiz2012_damped"), I_P=I_P)
    Q = exp_so3(np.array([0.3, -0.5, 0.8]))
    m1 = _rotated_rig(Q)
    assert abs(m1.params.g - 9.81) < 1e-12
    for pose, v, F in _cases(np.random.default_rng(5), m0.platform.home, 5):
        pose1 = hd.Pose.from_matrix(Q.T @ pose.position, Q.T @ pose.rotation)
        v1 = np.r_[Q.T @ v[:3], Q.T @ v[3:]]
        a0, a1 = m0.forward_dynamics(pose, v, F), m1.forward_dynamics(pose1, v1, F)
        np.testing.assert_allclose(np.r_[Q.T @ a0[:3], Q.T @ a0[3:]], a1, atol=1e-12 * 30)
        np.testing.assert_allclose(m0.holding_forces(pose), m1.holding_forces(pose1), atol=1e-11)
        x0, x1 = m0.state(pose, v), m1.state(pose1, v1)
        E0, E1 = m0.energy(x0), m1.energy(x1)
        assert abs(E0.potential - E1.potential) < 1e-12 and abs(E0.kinetic - E1.kinetic) < 1e-12


def _general_model():
    """COM offset, a payload and a tilted gravity vector on the damped rig."""
    plat = hd.preset("yildiz2012_damped").replace(com=COM)
    m = hd.BondGraphModel(plat, I_P=I_P, R_L=0.7, R_theta=0.002, gravity=[1.2, -0.7, -9.6])
    return m.with_payload(hd.Payload(0.4, [0.02, 0.01, 0.05], [2e-4, 3e-4, 4e-4]))


def test_power_balance_and_jacobian_with_offset_payload_and_tilt():
    m = _general_model()
    rng = np.random.default_rng(8)
    for pose, v, _ in _cases(rng, m.platform.home, 4):
        x = m.state(pose, v, m.holding_currents(pose) + rng.normal(0, 0.2, 6))
        V = m.holding_voltages(pose) + rng.normal(0, 1, 6)
        f = m.rhs(0.0, x, V)
        h = 1e-6
        dE = (m.energy(x + h * f).total - m.energy(x - h * f).total) / (2 * h)
        P = m.power(x, V)
        assert abs(dE - (P.input - P.dissipation)) <= 1e-7 * max(abs(P.input), P.dissipation)
        J = m.jacobian(0.0, x, V)
        fd = np.empty((19, 19))
        for k in range(19):
            e = np.zeros(19)
            e[k] = 1e-6 * max(1.0, abs(x[k]))
            fd[:, k] = (m.rhs(0, x + e, V) - m.rhs(0, x - e, V)) / (2 * e[k])
        scale = np.abs(fd).max(axis=1, keepdims=True)
        assert np.all(np.abs(J - fd) <= 1e-7 * scale + 1e-9)


def test_gyristor_is_the_rate_of_the_virtual_inertia():
    """dĨ/dt = G_full + G_fullᵀ with the COM offset and the payload (finite differences)."""
    m = _general_model()
    pose, v, _ = _cases(np.random.default_rng(9), m.platform.home, 1)[0]
    h = 1e-6
    Rp = exp_so3(h * v[:3]) @ pose.rotation
    Rm = exp_so3(-h * v[:3]) @ pose.rotation
    Ip = m.virtual_inertia(hd.Pose.from_matrix(pose.position + h * v[3:], Rp))
    Im = m.virtual_inertia(hd.Pose.from_matrix(pose.position - h * v[3:], Rm))
    G = m.gyristor(pose, v)
    np.testing.assert_allclose((Ip - Im) / (2 * h), G + G.T, atol=1e-8)
    # and Ĩ = T_Iᵀ I T_I of the papers' 30-entry layer (the COM rows of T_I)
    T = m.inertial_velocity_matrix(pose)
    np.testing.assert_allclose(
        T.T @ m.inertia_matrix(pose) @ T, m.virtual_inertia(pose), atol=1e-13
    )


def test_payload_equals_merged_platform():
    """A payload equals a platform whose mass, COM and inertia were merged by hand."""
    plat = hd.preset("yildiz2012").replace(com=COM)
    base = hd.BondGraphModel(plat)
    pl = hd.Payload(0.8, [0.03, -0.01, 0.06], [[4e-4, 1e-5, 0], [1e-5, 5e-4, 0], [0, 0, 6e-4]])
    with_pl = base.with_payload(pl)
    m1, m2 = base.params.m_p, pl.mass
    c = (m1 * COM + m2 * pl.com) / (m1 + m2)
    inertia = base.params.I_P + pl.inertia
    for mk, ck in ((m1, COM), (m2, pl.com)):
        d = ck - c  # Steiner, written out
        inertia = inertia + mk * np.array(
            [[d[1] ** 2 + d[2] ** 2, -d[0] * d[1], -d[0] * d[2]],
             [-d[0] * d[1], d[0] ** 2 + d[2] ** 2, -d[1] * d[2]],
             [-d[0] * d[2], -d[1] * d[2], d[0] ** 2 + d[1] ** 2]]
        )  # fmt: skip
    merged = hd.BondGraphModel(plat.replace(com=c), m_p=m1 + m2, I_P=inertia)
    home = plat.home
    np.testing.assert_allclose(with_pl.holding_voltages(home), merged.holding_voltages(home))
    np.testing.assert_allclose(
        with_pl.virtual_inertia(home), merged.virtual_inertia(home), rtol=1e-13, atol=1e-15
    )
    assert with_pl.params is base.params and with_pl.platform is plat
    assert with_pl.with_payload(None).kernel_data.tolist() == base.kernel_data.tolist()
    assert with_pl.with_params(R_L=0.1).payload is pl


def test_scalar_g_and_gravity_vector():
    m = hd.BondGraphModel(hd.preset("yildiz2012"))
    np.testing.assert_array_equal(m.params.gravity, [0.0, 0.0, -9.81])
    tilted = m.with_params(gravity=[0.0, 9.81 * np.sin(0.2), -9.81 * np.cos(0.2)])
    assert abs(tilted.params.g - 9.81) < 1e-12
    moon = tilted.with_params(g=1.62)  # keeps the direction
    np.testing.assert_allclose(moon.params.gravity, 1.62 / 9.81 * tilted.params.gravity)
    with pytest.raises(ParameterError, match="disagree"):
        hd.BondGraphModel(hd.preset("yildiz2012")).params.__class__(
            **{**m.params.as_dict(), "gravity": [0, 0, -5.0]}
        )
    with pytest.raises(ParameterError, match=r"\|gravity\| = 173.2"):
        m.with_params(gravity=[100.0, 100.0, 100.0])


def test_payload_validation():
    with pytest.raises(ParameterError, match="payload mass = -1 kg"):
        hd.Payload(-1.0, [0, 0, 0])
    with pytest.raises(ParameterError, match="triangle inequality"):
        hd.Payload(1.0, [0, 0, 0], [1e-3, 1e-3, 5e-3])
    with pytest.raises(ParameterError, match="payload com must be three"):
        hd.Payload(1.0, [0, 0])
    with pytest.raises(ParameterError, match="triangle inequality"):
        hd.BondGraphModel(hd.preset("yildiz2012"), I_P=[0.01, 0.01, 0.05])
    point = hd.Payload(2.0, [0.0, 0.0, 0.1])
    assert np.all(point.inertia == 0.0)
    with pytest.raises(ParameterError, match="hexadyn.Payload"):
        hd.BondGraphModel(hd.preset("yildiz2012")).with_payload(2.0)


def test_bond_graph_values_refuse_a_general_rig():
    """The papers' bond graph is drawn with the COM at the frame origin and gravity along
    −z; its values are refused (one line) for a rig that has neither."""
    from hexadyn.bondgraph.bond_values import context

    m = _general_model()
    x = m.state(m.platform.home)
    with pytest.raises(ParameterError, match="the bond graph is drawn for the papers' rig"):
        context(m, x, m.holding_voltages(m.platform.home))
    plain = hd.BondGraphModel(hd.preset("yildiz2012"))
    assert context(plain, plain.state(plain.platform.home)).model is plain


def test_force_mode_without_motor_constants_on_the_command_line(tmp_path, capsys):
    """A rig file without La, Ra, Kt (two-body legs: no m_u, I_b, m_g, c_g either) simulates
    in force mode: without an input option its holding forces hold home."""
    from hexadyn.cli import main

    text = (Path(__file__).parents[1] / "data" / "rigs" / "irregular_6-6.toml").read_text()
    for key in ("La", "Ra", "Kt"):
        text = "\n".join(ln for ln in text.splitlines() if not ln.startswith(f"{key} ="))
    rig = tmp_path / "no_motor.toml"
    rig.write_text(text, encoding="utf-8")
    out = tmp_path / "sim"
    assert main(["simulate", str(rig), "--duration", "0.3", "--out", str(out)]) == 0
    assert "holding forces on irregular_6-6" in capsys.readouterr().out
    assert main(["eig", str(rig)]) == 2
    assert "La (H; typical" in capsys.readouterr().err
