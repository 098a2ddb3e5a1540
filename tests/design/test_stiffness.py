"""hd.stiffness against an independent spring-leg potential (tests/reference/spring_legs.py):
the eigenvalues of K equal those of the finite-difference Hessian to <= 1e-6 relative."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

import hexadyn as hd
from hexadyn.design.stiffness import stiffness
from hexadyn.errors import ParameterError, SingularityError, WorkspaceError
from reference.spring_legs import SpringLegs

K_LEGS = np.array([2e6, 1.5e6, 1e6, 3e6, 2.5e6, 1.2e6])  # N/m, unequal on purpose


def _eig_rel_error(A, B):
    a, b = np.linalg.eigvalsh(A), np.linalg.eigvalsh(B)
    return np.max(np.abs(a - b) / np.abs(b))


def _reference(plat, pose, k, weight, **kw):
    legs = plat.legs
    pss = isinstance(legs, hd.PSSLegs)
    ref = SpringLegs(
        "pss" if pss else "ups",
        plat.base_points,
        plat.platform_points,
        pose.position,
        pose.rotation,
        k,
        axes=legs.axes if pss else None,
        rods=legs.rod_lengths if pss else None,
        weight=weight,
        **kw,
    )
    F = ref.rest_from_equilibrium()
    return ref, F


@pytest.fixture(scope="module")
def stewart():
    return hd.BondGraphModel(hd.preset("yildiz2012"))


@pytest.fixture(scope="module")
def orthogonal():
    return hd.OrthogonalModel(hd.preset("liu2012"))


TILTED = hd.Pose.from_angles([0.02, -0.015, 0.55], [0.05, -0.04, 0.1])


@pytest.mark.parametrize("pose", [None, TILTED], ids=["home", "tilted"])
@pytest.mark.parametrize("payload", [0.0, 25.0])
def test_stewart_matches_spring_leg_hessian(stewart, pose, payload):
    pose = stewart.platform.home if pose is None else pose
    res = stiffness(stewart, pose, K_LEGS, payload=payload)
    m = stewart.params.m_p + payload
    ref, F = _reference(stewart.platform, pose, K_LEGS, m * np.array([0, 0, -stewart.params.g]))
    np.testing.assert_allclose(res.leg_forces, F, rtol=1e-10)
    assert _eig_rel_error(res.matrix, ref.hessian()) <= 1e-6
    # the load-dependent term matters at this load (else the check could not fail)
    bare = stiffness(stewart, pose, K_LEGS, preload=False, payload=payload)
    assert _eig_rel_error(bare.matrix, ref.hessian()) > 1e-5


@pytest.mark.pure_python
def test_stewart_joint_stiffness(stewart):
    kb, kp = np.full(6, 300.0), np.linspace(100.0, 600.0, 6)
    res = stiffness(stewart, TILTED, K_LEGS, joint_stiffness=(kb, kp))
    g = np.array([0, 0, -stewart.params.g]) * stewart.params.m_p
    ref, _ = _reference(stewart.platform, TILTED, K_LEGS, g, kb=kb, kp=kp)
    assert _eig_rel_error(res.matrix, ref.hessian()) <= 1e-6


def test_without_preload_is_jt_k_j(stewart):
    res = stiffness(stewart, TILTED, K_LEGS, preload=False)
    ref, _ = _reference(stewart.platform, TILTED, K_LEGS, np.zeros(3))
    J = ref.coordinate_jacobian()
    np.testing.assert_allclose(res.matrix, J.T @ np.diag(K_LEGS) @ J, rtol=1e-9, atol=1e-6)
    assert _eig_rel_error(res.matrix, ref.hessian()) <= 1e-6
    np.testing.assert_array_equal(res.leg_forces, 0.0)


@pytest.mark.parametrize(
    "pose",
    [None, hd.Pose.from_angles([0.01, -0.02, 0.005], [0.03, 0.02, -0.05])],
    ids=["home", "moved"],
)
def test_orthogonal_matches_spring_leg_hessian(orthogonal, pose):
    pose = orthogonal.platform.home if pose is None else pose
    res = stiffness(orthogonal, pose, K_LEGS)
    w = orthogonal.mass * np.array([0, 0, -orthogonal.g])
    ref, F = _reference(orthogonal.platform, pose, K_LEGS, w)
    np.testing.assert_allclose(res.leg_forces, F, rtol=1e-10, atol=1e-12)
    assert _eig_rel_error(res.matrix, ref.hessian()) <= 1e-6


def test_natural_frequencies_of_the_rigid_body(stewart, orthogonal):
    """f = √λ / 2π of K φ = ω² M φ, M = blockdiag(R I Rᵀ, m E) of a rigid body at its COM."""
    for model, m, inertia in (
        (stewart, stewart.params.m_p + 10.0, stewart.params.I_P),
        (orthogonal, orthogonal.mass + 10.0, orthogonal.inertia),
    ):
        pose = TILTED if model is stewart else model.platform.home
        res = stiffness(model, pose, K_LEGS, payload=10.0)
        R = pose.rotation
        M = scipy.linalg.block_diag(R @ inertia @ R.T, m * np.eye(3))
        lam = scipy.linalg.eigh(res.matrix, M, eigvals_only=True)
        np.testing.assert_allclose(res.natural_frequencies, np.sqrt(lam) / (2 * np.pi), rtol=1e-9)
        assert np.all(np.diff(res.natural_frequencies) >= 0)
        phi = res.mode_shapes
        np.testing.assert_allclose(phi.T @ M @ phi, np.eye(6), atol=1e-9)


def test_result_table_and_plot(stewart, tmp_path):
    res = stiffness(stewart, None, 1e6)
    df = res.to_pandas()
    assert list(df["mode"]) == [1, 2, 3, 4, 5, 6]
    np.testing.assert_allclose(df["frequency_Hz"], res.natural_frequencies)
    assert "t_z_m" in df.columns
    np.testing.assert_allclose(res.compliance @ res.matrix, np.eye(6), atol=1e-9)
    fig = res.plot()
    fig.savefig(tmp_path / "stiffness.png")


def test_bad_inputs(stewart, orthogonal):
    with pytest.raises(ParameterError, match="leg_stiffness of leg 3 = -1.0 N/m"):
        stiffness(stewart, None, [1, 1, -1, 1, 1, 1])
    with pytest.raises(ParameterError, match="six numbers"):
        stiffness(stewart, None, [1, 2])
    with pytest.raises(ParameterError, match="UPS legs"):
        stiffness(orthogonal, None, 1e6, joint_stiffness=(1.0, 1.0))
    with pytest.raises(ParameterError, match="payload mass -1.0 kg"):
        stiffness(stewart, None, 1e6, payload=-1.0)
    with pytest.raises(ParameterError, match="BondGraphModel"):
        stiffness(stewart.platform, None, 1e6)
    with pytest.raises(WorkspaceError):
        stiffness(orthogonal, hd.Pose([0.0, 0.0, 0.5], np.eye(3)), 1e6)
    # a soft spring under a heavy load: unstable, said in one line
    res = stiffness(stewart, None, 1.0, payload=500.0)
    with pytest.raises(SingularityError, match="unstable"):
        _ = res.natural_frequencies


@pytest.mark.pure_python
@pytest.mark.parametrize("legs", ["ups", "pss"])
def test_kernel_weight_at_an_offset_com(stewart, orthogonal, legs):
    """The kernel's weight term with the COM off the frame origin and a tilted gravity vector
    (what a rig with a COM offset gives it), against the reference potential."""
    from hexadyn.design.kernels import stiffness_kernel
    from hexadyn.kinematics.ik import leg_arrays

    model = stewart if legs == "ups" else orthogonal
    plat = model.platform
    pose = TILTED if legs == "ups" else plat.home
    weight = 30.0 * np.array([0.8, -1.1, -9.7])  # N
    com = np.array([0.03, -0.02, 0.05])  # m, platform frame
    ref, F = _reference(plat, pose, K_LEGS, weight, com=com)
    kind, e, c = leg_arrays(plat.legs)
    K = np.empty((6, 6))
    z6 = np.zeros(6)
    st = stiffness_kernel(
        kind,
        np.array(plat.base_points),
        np.array(plat.platform_points),
        e,
        c,
        np.array(pose.position),
        np.array(pose.rotation),
        K_LEGS,
        z6,
        z6,
        F,
        weight,
        com,
        K,
    )
    assert st == 0
    assert _eig_rel_error(K, ref.hessian()) <= 1e-6
    st = stiffness_kernel(
        kind,
        np.array(plat.base_points),
        np.array(plat.platform_points),
        e,
        c,
        np.array(pose.position),
        np.array(pose.rotation),
        K_LEGS,
        z6,
        z6,
        F,
        np.zeros(3),
        com,
        K,
    )
    assert _eig_rel_error(K, ref.hessian()) > 1e-6  # the weight term is seen


def _skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def test_rigid_payload_at_an_offset_and_tilted_gravity(stewart):
    """A rigid payload off the frame origin under a tilted gravity vector: K against the
    reference potential (the weight at the combined COM), the frequencies against the rigid
    body's mass matrix on the twist (COM at c′ = R c from the origin)."""
    gravity = np.array([0.6, -0.4, -9.7])
    mass, com, inertia = 20.0, np.array([0.02, -0.01, 0.05]), np.diag([0.1, 0.12, 0.15])
    model = stewart.with_params(gravity=gravity)
    res = stiffness(model, TILTED, K_LEGS, payload=hd.Payload(mass, com, inertia))
    m_p, I_p = stewart.params.m_p, stewart.params.I_P  # yildiz2012: platform COM at the origin
    m = m_p + mass
    c = mass * com / m  # combined COM, platform frame
    ref, F = _reference(stewart.platform, TILTED, K_LEGS, m * gravity, com=c)
    np.testing.assert_allclose(res.leg_forces, F, rtol=1e-9)
    assert _eig_rel_error(res.matrix, ref.hessian()) <= 1e-6
    # rigid-body mass matrix about the frame origin, on [ω; ṫ]
    d_p, d = -c, com - c
    I_c = I_p + m_p * (d_p @ d_p * np.eye(3) - np.outer(d_p, d_p))
    I_c = I_c + inertia + mass * (d @ d * np.eye(3) - np.outer(d, d))
    R = TILTED.rotation
    C = _skew(R @ c)
    M = np.block([[R @ I_c @ R.T + m * C.T @ C, m * C], [m * C.T, m * np.eye(3)]])
    np.testing.assert_allclose(res.mass_matrix, M, rtol=1e-10, atol=1e-12)
    lam = scipy.linalg.eigh(res.matrix, M, eigvals_only=True)
    np.testing.assert_allclose(res.natural_frequencies, np.sqrt(lam) / (2 * np.pi), rtol=1e-9)


def test_two_body_legs_give_the_same_spring_model(stewart):
    """The spring-leg model keeps only the platform: a two-body-leg model of the same rig
    has the same stiffness and frequencies."""
    two = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    a, b = stiffness(two, TILTED, K_LEGS), stiffness(stewart, TILTED, K_LEGS)
    np.testing.assert_allclose(a.matrix, b.matrix, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(a.natural_frequencies, b.natural_frequencies, rtol=1e-12)
