"""Stability analysis at rest: the papers' state matrix Φ, the full linearisation, scans.

Two linear models of the voltage-driven platform at rest at a pose (spec yildiz-model.md §5,
seed [Y12] §2.3.4, Table 1, Figs. 10–11):

``Φ`` (12 × 12, the papers' state matrix, [Y08] eq. (47) = [Y12] eq. (52))
    over [ω, ṫ, i] with the **pose frozen**::

        Φ = [[A, B], [C, D]],  A = −Ĩ⁻¹ (R_L K^LᵀK^L + R_θ Σ_i K^θ_iᵀK^θ_i),
                               B = Kt Ĩ⁻¹ K^Lᵀ,  C = −(Kt/La) K^L,  D = −(Ra/La) E₆.

    At rest the gyristor G(v) vanishes and Φ is the Jacobian of the velocity–current
    dynamics. Its eigenvalues are what the papers' Table 1 lists.

the full linearisation (18 × 18)
    over [δt, δφ, ω, ṫ, i] with R = exp([δφ]×) R₀ (errata "Stability"), at the holding
    equilibrium (rest, holding currents, constant holding voltages)::

        d/dt [δt, δφ] = [ṫ, ω],
        Ĩ d/dt v = −H_U [δφ; δt] + (Φ's velocity rows),   H_U = ∇²(V_grav − Σ_i Kt i_i L_i),

    H_U the Hessian of the potential of gravity and of the constant motor forces (at the
    equilibrium the generalised force is −∇U and vanishes, so ∂Q/∂pose = −H_U exactly).

**Honesty.** Φ is stable because the pose is frozen in it. The full system at constant
voltage is a saddle: six compressed legs under constant force buckle, and back-EMF only
damps the motion (spec §5, §8 item 13). Every summary this module prints says so.

The batched path assembles Φ and H_U directly from batched kinematics (K^L, K^θ, Ĩ) for the
papers' leg model; any other model goes through its own ``state_matrix`` / ``linearize``
pose by pose.
"""

from __future__ import annotations

import csv
import math
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.errors import KinematicsError, ParameterError, SingularityError
from hexadyn.kinematics import ik as kin
from hexadyn.legs import UPSLegs
from hexadyn.pose import Pose

__all__ = [
    "EigenAnalysis",
    "Linearization",
    "StabilityScan",
    "Table1Row",
    "TABLE1_NAMES",
    "Table1Comparison",
    "eigen_analysis",
    "full_matrices",
    "holding_currents",
    "linearization",
    "phi_matrices",
    "potential_hessian",
    "report_section",
    "stability_grid",
    "stability_scan",
    "stability_statement",
    "table1_comparison",
    "table1_points",
    "table1_poses",
    "table1_rows",
    "to_statespace",
]

# --------------------------------------------------------------------------- Table 1 data

#: the papers' point names, in Table 1 order
TABLE1_NAMES: tuple[str, ...] = tuple(f"P{k}" for k in range(1, 15))


@dataclass(frozen=True)
class Table1Row:
    """One row of the papers' Table 1 ([Y12] Table 1, as reconstructed in spec §7).

    Attributes
    ----------
    name : str
        "P1" … "P14".
    position : tuple of 3 float
        Platform COM (x, y, z), m; R = E at every point.
    mechanical : tuple of 6 float
        The paper's six slow (mechanical) roots, s⁻¹, sorted by increasing magnitude.
    electrical : tuple of 6 float or None
        The paper's six fast (electrical) roots, s⁻¹, by increasing magnitude; None where the
        garbled table does not give them.
    confidence : str
        "high", "medium" or "low": how sure the reconstruction of the row is (spec §7).
    """

    name: str
    position: tuple[float, float, float]
    mechanical: tuple[float, ...]
    electrical: tuple[float, ...] | None
    confidence: str


_M1 = (-2.76, -2.78, -12.56, -26.03, -27.08, -28.37)
_M2 = (-2.59, -2.61, -12.56, -25.76, -27.37, -28.36)
_M3 = (-2.56, -2.73, -12.56, -25.57, -27.59, -28.34)
_M5 = (-2.23, -2.23, -10.68, -26.74, -26.74, -29.37)
_M6 = (-3.41, -3.41, -15.47, -26.46, -26.71, -26.71)
_M7 = (-2.29, -2.30, -11.16, -26.28, -27.07, -29.13)
_M8 = (-2.38, -2.39, -11.16, -26.13, -27.21, -29.12)
_M11 = (-3.06, -3.24, -14.47, -26.02, -27.03, -27.32)
_M12 = (-3.08, -3.22, -14.46, -25.83, -27.13, -27.41)

_TABLE1: tuple[Table1Row, ...] = (
    Table1Row(
        "P1",
        (0.05, 0.0, 0.40),
        _M1,
        (-6638.3, -6639.6, -6641.2, -6654.1, -6663.9, -6664.1),
        "low",
    ),
    Table1Row("P2", (0.0, 0.05, 0.40), _M2, None, "low"),
    Table1Row("P3", (-0.05, 0.0, 0.40), _M3, None, "low"),
    Table1Row("P4", (0.0, -0.05, 0.40), _M2, None, "low"),
    Table1Row(
        "P5",
        (0.0, 0.0, 0.45),
        _M5,
        (-6637.3, -6640.2, -6640.2, -6656.0, -6664.4, -6664.4),
        "high",
    ),
    Table1Row(
        "P6",
        (0.0, 0.0, 0.35),
        _M6,
        (-6640.2, -6640.2, -6640.2, -6651.2, -6663.2, -6663.2),
        "medium",
    ),
    Table1Row(
        "P7",
        (0.025, 0.025, 0.435),
        _M7,
        (-6637.5, -6639.7, -6640.8, -6655.5, -6664.3, -6664.3),
        "medium",
    ),
    Table1Row(
        "P8",
        (-0.025, 0.025, 0.435),
        _M8,
        (-6637.5, -6639.9, -6640.6, -6655.5, -6664.3, -6664.4),
        "medium",
    ),
    Table1Row("P9", (-0.025, -0.025, 0.435), _M8, None, "medium"),
    Table1Row("P10", (0.025, -0.025, 0.435), _M7, None, "medium"),
    Table1Row(
        "P11",
        (0.025, 0.025, 0.365),
        _M11,
        (-6639.4, -6639.8, -6640.9, -6652.2, -6663.6, -6663.6),
        "medium",
    ),
    Table1Row(
        "P12",
        (-0.025, 0.025, 0.365),
        _M12,
        (-6639.5, -6639.6, -6641.1, -6652.2, -6663.4, -6663.4),
        "medium",
    ),
    Table1Row("P13", (-0.025, -0.025, 0.365), _M12, None, "medium"),
    Table1Row("P14", (0.025, -0.025, 0.365), _M11, None, "medium"),
)


def table1_rows() -> tuple[Table1Row, ...]:
    """The papers' Table 1 as data: 14 rows with positions and the printed roots (spec §7).

    The table is reconstructed from a garbled PDF extraction; ``confidence`` says how sure
    each row is. It is mirror-symmetric about y → −y (P7 = P10, P8 = P9, P11 = P14,
    P12 = P13), and the papers' electrical roots are only legible at seven points.
    """
    return _TABLE1


def table1_points() -> NDArray[np.float64]:
    """Positions (14, 3), m, of the papers' Table 1 points P1 … P14 (R = E; spec §7).

    Examples
    --------
    >>> table1_points()[4]
    array([0.  , 0.  , 0.45])
    >>> table1_points().shape
    (14, 3)
    """
    return np.array([r.position for r in _TABLE1], dtype=float)


def table1_poses() -> Pose:
    """The 14 Table 1 points as a batched :class:`~hexadyn.Pose` (R = E)."""
    return Pose.identity(table1_points())


# --------------------------------------------------------------------------- model access


#: the most poses one stability_grid may hold (the product of its axis counts)
MAX_GRID_POSES = 10**7


def _platform_of(model: Any):
    plat = getattr(model, "platform", None)
    if plat is None:
        raise ParameterError(
            f"expected a dynamic model with a .platform (e.g. hd.BondGraphModel), "
            f"got {type(model).__name__}"
        )
    return plat


def _params_of(model: Any):
    p = getattr(model, "params", None)
    if p is None:
        raise ParameterError(
            f"expected a dynamic model such as hd.BondGraphModel, got {type(model).__name__} "
            "(no .params)"
        )
    return p


def _is_paper_model(model: Any) -> bool:
    """True where the batched formulas of this module describe ``model`` exactly: UPS legs
    with the papers' leg inertia (:class:`~hexadyn.dynamics.leg_inertia.PaperLegs`: m_u on
    L̇, isotropic I_b on θ̇, gravity from V_leg)."""
    from hexadyn.dynamics.leg_inertia import PaperLegs

    plat = getattr(model, "platform", None)
    if plat is None or not isinstance(plat.legs, UPSLegs):
        return False
    return isinstance(getattr(model, "legs", None), PaperLegs)


def _paper_params(model: Any) -> SimpleNamespace:
    """The model's parameters with the leg fields (m_u, I_b, m_g, c_g) from its leg model."""
    p = _params_of(model)
    d = {k: getattr(p, k) for k in ("m_p", "I_P", "R_L", "R_theta", "La", "Ra", "Kt", "g")}
    legs = model.legs
    d.update(m_u=legs.m_u, I_b=legs.I_b, m_g=legs.m_g, c_g=legs.c_g)
    return SimpleNamespace(**d)


def _as_pose(pose: Pose | ArrayLike) -> Pose:
    if isinstance(pose, Pose):
        return pose
    if hasattr(pose, "position") and hasattr(pose, "rotation"):  # a Pose of a module copy
        return Pose(pose.position, pose.rotation)
    a = np.asarray(pose, dtype=float)
    if a.shape[-1:] != (3,):
        raise KinematicsError(
            f"expected a hexadyn.Pose or positions (3,) / (N, 3) in metres, got shape {a.shape}"
        )
    return Pose.identity(a)


def _batched(pose: Pose) -> Pose:
    return pose if pose.is_batch else Pose(pose.position[None], pose.rotation[None])


class _Kin(NamedTuple):
    K: NDArray  # (N, 6, 6) K^L
    Kth: NDArray  # (N, 6, 3, 6) K^θ
    s: NDArray  # (N, 6, 3)
    q: NDArray  # (N, 6, 3)
    L: NDArray  # (N, 6)
    R: NDArray  # (N, 3, 3)


def _kin(model: Any, poses: Pose) -> _Kin:
    plat = _platform_of(model)
    st = kin.leg_state(
        plat.legs, plat.base_points, plat.platform_points, poses.position, poses.rotation
    )
    if not np.all(st.reachable):
        k = int(np.argwhere(~st.reachable)[0, 0])
        raise KinematicsError(f"pose {k} of the batch: a leg has zero length")
    return _Kin(
        kin.jacobian_rows(st),
        kin.angular_jacobian(st),
        st.unit_vectors,
        st.arms,
        st.lengths,
        poses.rotation,
    )


def _virtual_inertia(p: Any, k: _Kin) -> tuple[NDArray, NDArray, NDArray]:
    """Ĩ = T_Iᵀ I T_I (N, 6, 6), kg / kg·m² blocks ([Y08] eqs. (15)–(17), spec §4.1), with
    K^LᵀK^L and Σ_i K^θ_iᵀK^θ_i."""
    KtK = np.swapaxes(k.K, -1, -2) @ k.K
    Kth = k.Kth.reshape(k.Kth.shape[0], 18, 6)
    KthtKth = np.swapaxes(Kth, -1, -2) @ Kth
    M = p.m_u * KtK + p.I_b * KthtKth
    I_P = np.asarray(p.I_P, dtype=float)
    M[:, :3, :3] += k.R @ I_P @ np.swapaxes(k.R, -1, -2)
    M[:, 3:, 3:] += p.m_p * np.eye(3)
    return M, KtK, KthtKth


def _phi_from_kin(p: Any, k: _Kin) -> tuple[NDArray, NDArray]:
    n = k.K.shape[0]
    M, KtK, KthtKth = _virtual_inertia(p, k)
    rhs = np.concatenate([p.R_L * KtK + p.R_theta * KthtKth, np.swapaxes(k.K, -1, -2)], axis=-1)
    sol = np.linalg.solve(M, rhs)  # (N, 6, 12)
    phi = np.empty((n, 12, 12))
    phi[:, :6, :6] = -sol[:, :, :6]
    phi[:, :6, 6:] = p.Kt * sol[:, :, 6:]
    phi[:, 6:, :6] = -(p.Kt / p.La) * k.K
    phi[:, 6:, 6:] = -(p.Ra / p.La) * np.eye(6)
    return phi, M


def phi_matrices(model: Any, poses: Pose | ArrayLike) -> NDArray[np.float64]:
    """The papers' state matrix Φ at rest (N, 12, 12) (or (12, 12)) over [ω, ṫ, i].

    [Y08] eq. (47) / [Y12] eq. (52) with the motor equation corrected (spec §5, §8 item 2);
    units: s⁻¹ on the diagonal blocks, (m/s²)/A and A/(m/s) off the diagonal. Batched:
    assembled from batched K^L, K^θ and Ĩ for the papers' leg model; other models go
    through ``model.state_matrix`` pose by pose.
    """
    pose = _as_pose(poses)
    single = not pose.is_batch
    pb = _batched(pose)
    if _is_paper_model(model):
        phi, _ = _phi_from_kin(_paper_params(model), _kin(model, pb))
    else:
        phi = np.stack([np.asarray(model.state_matrix(ps), dtype=float) for ps in pb])
    return phi[0] if single else phi


def _gravity_force(p: Any, k: _Kin) -> NDArray:
    """Generalised gravity force Q_g (N, 6) over [ω, ṫ] = −∇V_grav, N·m and N (spec §4.1)."""
    n = k.K.shape[0]
    a = p.m_g * p.g * p.c_g
    Q = np.zeros((n, 6))
    # ∂S_iz/∂δφ = q_i × e_z = (q_y, −q_x, 0); ∂S_iz/∂δt = e_z
    Q[:, 0] = -a * np.sum(k.q[..., 1], axis=-1)
    Q[:, 1] = a * np.sum(k.q[..., 0], axis=-1)
    Q[:, 5] = -6.0 * a - p.m_p * p.g
    return Q


def _holding_from_kin(p: Any, k: _Kin, offset: int = 0) -> NDArray:
    cond = np.linalg.cond(k.K)
    bad = ~np.isfinite(cond) | (cond > 1e12)
    if np.any(bad):
        j = int(np.argmax(bad))
        raise SingularityError(
            f"holding currents undefined at pose {offset + j} of the batch: cond(K^L) = "
            f"{cond[j]:.3e} > 1e12 (a singular configuration)"
        )
    Q = _gravity_force(p, k)
    try:
        F = np.linalg.solve(np.swapaxes(k.K, -1, -2), -Q[..., None])[..., 0]
    except np.linalg.LinAlgError as exc:
        raise SingularityError(
            "holding currents undefined: the leg Jacobian K^L is singular at a pose of the batch"
        ) from exc
    return F / p.Kt


def holding_currents(model: Any, poses: Pose | ArrayLike) -> NDArray[np.float64]:
    """Currents (N, 6) or (6,), A, that hold the platform at rest at the pose(s).

    Kt K^Lᵀ i = −Q_g (spec §4.1, §6.1); the holding voltages are Ra·i.

    Raises
    ------
    SingularityError
        Where K^L is singular (cond > 1e12): no currents hold the pose.
    """
    pose = _as_pose(poses)
    pb = _batched(pose)
    if _is_paper_model(model):
        i = _holding_from_kin(_paper_params(model), _kin(model, pb))
    else:
        i = np.stack([np.asarray(model.holding_currents(ps), dtype=float) for ps in pb])
    return i[0] if not pose.is_batch else i


def _hessian_from_kin(p: Any, k: _Kin, currents: NDArray) -> NDArray:
    """H_U (N, 6, 6) over ξ = [δφ, δt] (base-frame rotation vector first, twist order)."""
    n = k.K.shape[0]
    s, q, L = k.s, k.q, k.L
    F = p.Kt * currents  # (N, 6) constant motor forces, N
    # J_i = ∂S_i/∂ξ = [−[q_i]×, E₃]  (3 × 6)
    J = np.zeros((n, 6, 3, 6))
    J[..., 0, 1] = q[..., 2]
    J[..., 0, 2] = -q[..., 1]
    J[..., 1, 0] = -q[..., 2]
    J[..., 1, 2] = q[..., 0]
    J[..., 2, 0] = q[..., 1]
    J[..., 2, 1] = -q[..., 0]
    J[..., 0, 3] = J[..., 1, 4] = J[..., 2, 5] = 1.0
    P = np.eye(3) - s[..., :, None] * s[..., None, :]  # (N, 6, 3, 3)
    HL = np.swapaxes(J, -1, -2) @ P @ J / L[..., None, None]  # (N, 6, 6, 6)
    # second-order term of S(ξ) along δφ: ½ δφ × (δφ × q), contracted with s
    sq = np.einsum("...i,...i->...", s, q)
    sym = 0.5 * (s[..., :, None] * q[..., None, :] + q[..., :, None] * s[..., None, :])
    HL[..., :3, :3] += sym - sq[..., None, None] * np.eye(3)
    H = -np.einsum("ni,nijk->njk", F, HL)
    # gravity: m_g g c_g Σ_i S_iz; Hessian along δφ: ½(e_z q_iᵀ + q_i e_zᵀ) − q_iz E₃
    qs = q.sum(axis=1)  # (N, 3)
    Hg = np.zeros((n, 3, 3))
    Hg[:, 2, :] += 0.5 * qs
    Hg[:, :, 2] += 0.5 * qs
    Hg -= qs[:, 2, None, None] * np.eye(3)
    H[:, :3, :3] += p.m_g * p.g * p.c_g * Hg
    return H


def potential_hessian(model: Any, poses: Pose | ArrayLike) -> NDArray[np.float64]:
    """Hessian (N, 6, 6) or (6, 6) of U = V_grav − Σ_i F_i L_i at the holding forces.

    Coordinates ξ = [δφ, δt] (rotation vector in the base frame, rad; translation, m), so the
    blocks are N·m/rad, N/rad = N·m/m and N/m. Negative eigenvalues are directions in which
    the platform under constant leg forces is pushed away from the pose (spec §5: −52 N/m ×2
    lateral, −7.8 N/m heave, −0.72 N·m/rad yaw, +0.11 N·m/rad tilt at home, `yildiz2012`).
    Papers' leg model only.
    """
    pose = _as_pose(poses)
    pb = _batched(pose)
    if not _is_paper_model(model):
        raise ParameterError("potential_hessian is implemented for the papers' leg model only")
    p = _paper_params(model)
    k = _kin(model, pb)
    H = _hessian_from_kin(p, k, _holding_from_kin(p, k))
    return H[0] if not pose.is_batch else H


def _full_from_kin(p: Any, k: _Kin, offset: int = 0) -> tuple[NDArray, NDArray, NDArray]:
    n = k.K.shape[0]
    phi, M = _phi_from_kin(p, k)
    i0 = _holding_from_kin(p, k, offset)
    H = _hessian_from_kin(p, k, i0)
    G = -np.linalg.solve(M, H)  # ∂v̇/∂ξ, columns [δφ, δt]
    A = np.zeros((n, 18, 18))
    A[:, 0:3, 9:12] = np.eye(3)  # d δt / dt = ṫ
    A[:, 3:6, 6:9] = np.eye(3)  # d δφ / dt = ω
    A[:, 6:12, 0:3] = G[:, :, 3:]
    A[:, 6:12, 3:6] = G[:, :, :3]
    A[:, 6:, 6:] = phi
    return A, phi, i0


def _input_matrix_full(p: Any) -> NDArray:
    B = np.zeros((18, 6))
    B[12:, :] = np.eye(6) / p.La
    return B


def full_matrices(
    model: Any, poses: Pose | ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The full linearisation (A, B) at the holding equilibrium: A (N, 18, 18), B (18, 6).

    States [δt (m), δφ (rad), ω (rad/s), ṫ (m/s), i (A)], R = exp([δφ]×) R₀ (errata
    "Stability", spec §5); inputs the six voltage deviations, V. Batched and analytic for the
    papers' leg model; otherwise ``model.linearize(model.state(pose),
    model.holding_voltages(pose))`` pose by pose.
    """
    pose = _as_pose(poses)
    pb = _batched(pose)
    if _is_paper_model(model):
        p = _paper_params(model)
        A, _, _ = _full_from_kin(p, _kin(model, pb))
        B = _input_matrix_full(p)
    else:
        pairs = [model.linearize(model.state(ps), model.holding_voltages(ps)) for ps in pb]
        A = np.stack([np.asarray(a, dtype=float) for a, _ in pairs])
        B = np.asarray(pairs[0][1], dtype=float)
    return (A[0] if not pose.is_batch else A), B


# --------------------------------------------------------------------------- classification

#: pose directions in the order mode shapes are reported
DIRECTIONS: tuple[str, ...] = ("x", "y", "z", "rx", "ry", "rz")


def _sort_eigs(ev: NDArray) -> NDArray:
    """Sort (..., n) eigenvalues by descending real part (least stable first), then by imag."""
    # lexsort on the last axis: primary key −Re, secondary Im; round to merge 1e-12 noise
    key_re = -np.round(ev.real, 9)
    idx = np.lexsort((ev.imag, key_re), axis=-1)
    return np.take_along_axis(ev, idx, axis=-1), idx


def _electrical_mask(ev: NDArray) -> NDArray:
    """(..., 12) bool: the six eigenvalues of largest magnitude form the electrical cluster."""
    order = np.argsort(np.abs(ev), axis=-1)
    mask = np.zeros(ev.shape, dtype=bool)
    np.put_along_axis(mask, order[..., 6:], True, axis=-1)
    return mask


def _clean_real(ev: NDArray, rtol: float = 1e-9) -> NDArray:
    """Set imaginary parts below rtol·|λ| to zero (round-off of real eigenvalues)."""
    ev = np.array(ev, dtype=complex)
    tiny = np.abs(ev.imag) <= rtol * np.maximum(np.abs(ev), 1e-300)
    ev.imag[tiny] = 0.0
    return ev


def _damping(ev: NDArray) -> tuple[NDArray, NDArray]:
    """(ζ, ω_n): ω_n = |λ| (rad/s), ζ = −Re λ / |λ| (python-control's ``damp`` convention)."""
    wn = np.abs(ev)
    with np.errstate(invalid="ignore", divide="ignore"):
        zeta = np.where(wn > 0, -ev.real / np.where(wn > 0, wn, 1.0), -1.0)
    return zeta, wn


def _shape(v_pose: NDArray, length: float) -> NDArray:
    """Participation (6,) of a pose-space vector [x, y, z, rx, ry, rz] (rotations scaled by
    ``length`` m so that rad and m compare), normalised to sum 1."""
    w = np.abs(np.asarray(v_pose)) * np.r_[1.0, 1.0, 1.0, length, length, length]
    w2 = w**2
    tot = w2.sum()
    return w2 / tot if tot > 0 else w2


def _label(part: NDArray, threshold: float = 0.2) -> str:
    order = np.argsort(part)[::-1]
    names = [DIRECTIONS[j] for j in order if part[j] >= threshold]
    return "+".join(names) if names else DIRECTIONS[int(order[0])]


# --------------------------------------------------------------------------- single pose


@dataclass(frozen=True, eq=False)
class EigenAnalysis:
    """Eigen-analysis of the platform at rest at one pose (holding voltages applied).

    Eigenvalues are in s⁻¹ and sorted by descending real part (least stable first).

    Attributes
    ----------
    pose : Pose
    phi : (12, 12) ndarray
        The papers' state matrix Φ over [ω, ṫ, i] (pose frozen), spec §5.
    full : (18, 18) ndarray
        The full linearisation over [δt, δφ, ω, ṫ, i].
    phi_eigenvalues : (12,) complex ndarray
    full_eigenvalues : (18,) complex ndarray
    electrical : (12,) bool ndarray
        Mask of the electrical cluster in ``phi_eigenvalues`` (the six of largest magnitude,
        near −Ra/La); the rest is the mechanical cluster.
    mode_shapes : (6, 6) ndarray
        Row k: participation of the pose directions (x, y, z, rx, ry, rz) in the k-th
        mechanical eigenvector of Φ (its twist part, rotations scaled by ``mode_length``),
        rows sum to 1.
    mode_labels : tuple of 6 str
        Dominant directions of each mechanical mode, e.g. "z" (heave), "rz" (yaw), "x+ry".
    full_mode_shapes : (18, 6) ndarray
        The same participation for every eigenvector of the full linearisation (its pose part
        [δt, δφ]).
    full_mode_labels : tuple of 18 str
    holding_currents : (6,) ndarray, A
    holding_voltages : (6,) ndarray, V
    mode_length : float
        Length (m) that converts rotations into displacements in the mode shapes: the rms
        distance of the platform joints from the COM.
    ra_over_la : float
        Ra/La, s⁻¹ (the electrical cluster sits near −Ra/La).
    """

    pose: Pose
    phi: NDArray[np.float64]
    full: NDArray[np.float64]
    phi_eigenvalues: NDArray[np.complex128]
    full_eigenvalues: NDArray[np.complex128]
    electrical: NDArray[np.bool_]
    mode_shapes: NDArray[np.float64]
    mode_labels: tuple[str, ...]
    full_mode_shapes: NDArray[np.float64]
    full_mode_labels: tuple[str, ...]
    holding_currents: NDArray[np.float64]
    holding_voltages: NDArray[np.float64]
    mode_length: float
    ra_over_la: float

    # ---- Φ
    @property
    def stable(self) -> bool:
        """True when every eigenvalue of Φ (pose frozen) has a negative real part."""
        return bool(np.all(self.phi_eigenvalues.real < 0))

    @property
    def max_real_part(self) -> float:
        """Largest real part of Φ's eigenvalues, s⁻¹."""
        return float(self.phi_eigenvalues.real.max())

    @property
    def mechanical_eigenvalues(self) -> NDArray[np.complex128]:
        """(6,) the slow cluster of Φ, descending real part."""
        return self.phi_eigenvalues[~self.electrical]

    @property
    def electrical_eigenvalues(self) -> NDArray[np.complex128]:
        """(6,) the fast cluster of Φ (near −Ra/La), descending real part."""
        return self.phi_eigenvalues[self.electrical]

    @property
    def slowest_mechanical(self) -> float:
        """Largest real part in the mechanical cluster, s⁻¹ (the slowest pole)."""
        return float(self.mechanical_eigenvalues.real.max())

    @property
    def cluster_separation(self) -> float:
        """min |λ_electrical| / max |λ_mechanical|: how cleanly the two clusters separate
        (≈ 217 for `yildiz2012`; near 1 the split into clusters loses its meaning)."""
        return float(
            np.abs(self.electrical_eigenvalues).min() / np.abs(self.mechanical_eigenvalues).max()
        )

    @property
    def damping_ratios(self) -> NDArray[np.float64]:
        """(12,) ζ = −Re λ/|λ| of Φ's eigenvalues (1 for a stable real root)."""
        return _damping(self.phi_eigenvalues)[0]

    @property
    def natural_frequencies(self) -> NDArray[np.float64]:
        """(12,) ω_n = |λ| of Φ's eigenvalues, rad/s."""
        return _damping(self.phi_eigenvalues)[1]

    @property
    def all_real(self) -> bool:
        """True when Φ has 12 real eigenvalues (counted with multiplicity)."""
        return bool(np.all(self.phi_eigenvalues.imag == 0))

    # ---- full linearisation
    @property
    def open_loop_stable(self) -> bool:
        """True when every eigenvalue of the full linearisation has a negative real part
        (False for `yildiz2012` anywhere in its workspace: a saddle)."""
        return bool(np.all(self.full_eigenvalues.real < 0))

    @property
    def full_max_real_part(self) -> float:
        """Largest real part of the full linearisation's eigenvalues, s⁻¹."""
        return float(self.full_eigenvalues.real.max())

    @property
    def unstable_modes(self) -> list[tuple[complex, str]]:
        """(eigenvalue, pose directions) of every full-linearisation mode with Re λ ≥ 0."""
        return [
            (complex(ev), lab)
            for ev, lab in zip(self.full_eigenvalues, self.full_mode_labels, strict=True)
            if ev.real >= 0
        ]

    def statement(self) -> str:
        """The honest stability statement for this pose (see :func:`stability_statement`)."""
        return stability_statement(self)

    def summary(self, convention: str = "xyz") -> str:
        """A human-readable account: clusters, mode shapes, full linearisation, statement.

        The pose is echoed as the position (m) and the angles in ``convention`` in degrees
        (the unit ``hexadyn eig --pose`` takes them in); a rounded zero prints as 0.
        """
        t = self.pose.position
        ang = self.pose.angles(convention, degrees=True)
        lines = [
            f"pose t = ({_fmt_fixed(t, 4)}) m, angles ({convention}) = ({_fmt_fixed(ang, 4)}) deg",
            f"holding voltages (V): {np.array2string(self.holding_voltages, precision=4)}",
            "Φ (12×12, pose frozen), mechanical cluster:",
        ]
        for ev, lab in zip(self.mechanical_eigenvalues, self.mode_labels, strict=True):
            lines.append(f"  {_fmt_ev(ev):>18}  {lab}")
        lines.append(
            "Φ electrical cluster (−Ra/La = "
            f"{-self.ra_over_la:.2f}): " + " ".join(_fmt_ev(e) for e in self.electrical_eigenvalues)
        )
        lines.append("full linearisation (18×18), pose modes with Re λ > −1 s⁻¹:")
        for ev, lab in zip(self.full_eigenvalues, self.full_mode_labels, strict=True):
            if ev.real > -1.0:
                lines.append(f"  {_fmt_ev(ev):>18}  {lab}")
        lines.append(self.statement())
        return "\n".join(lines)


def _fmt_fixed(values: ArrayLike, digits: int) -> str:
    """``a, b, c`` with ``digits`` decimals; a value that rounds to zero prints unsigned."""
    return ", ".join(f"{round(float(v), digits) + 0.0:.{digits}f}" for v in np.ravel(values))


def _fmt_ev(ev: complex, digits: int = 2) -> str:
    ev = complex(ev)
    if ev.imag == 0:
        return f"{ev.real:+.{digits}f}"
    return f"{ev.real:+.{digits}f}{ev.imag:+.{digits}f}j"


def _mode_length(model: Any) -> float:
    p = _platform_of(model).platform_points
    return float(np.sqrt(np.mean(np.sum(p * p, axis=1)))) or 1.0


def eigen_analysis(model: Any, pose: Pose | ArrayLike) -> EigenAnalysis:
    """Eigen-analysis at rest at one pose: Φ (pose frozen) and the full linearisation.

    Parameters
    ----------
    model : hexadyn.BondGraphModel
    pose : Pose or array_like (3,)
        A single pose (a position alone means R = E).

    Returns
    -------
    EigenAnalysis
        ``.phi_eigenvalues`` (12,), ``.full_eigenvalues`` (18,), ``.stable`` (Φ),
        ``.open_loop_stable`` (full), clusters, damping ratios, natural frequencies and mode
        shapes.

    Examples
    --------
    >>> import hexadyn as hd
    >>> model = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> res = hd.eigen_analysis(model, [0.0, 0.0, 0.45])      # the papers' P5
    >>> res.stable, res.open_loop_stable
    (True, False)
    >>> np.round(res.mechanical_eigenvalues.real, 2)
    array([ -2.28,  -2.28, -11.14, -27.4 , -27.4 , -30.62])
    >>> res.mode_labels[2], res.mode_labels[5]                # yaw, heave
    ('rz', 'z')
    """
    pose = _as_pose(pose)
    if pose.is_batch:
        raise KinematicsError("eigen_analysis takes one pose; use stability_scan for a batch")
    p = _params_of(model)
    pb = _batched(pose)
    if _is_paper_model(model):
        A, phi, i0 = _full_from_kin(_paper_params(model), _kin(model, pb))
        A, phi, i0 = A[0], phi[0], i0[0]
    else:
        phi = np.asarray(model.state_matrix(pose), dtype=float)
        A, _ = model.linearize(model.state(pose), model.holding_voltages(pose))
        A = np.asarray(A, dtype=float)
        i0 = np.asarray(model.holding_currents(pose), dtype=float)
    for nm, M in (("Φ", phi), ("full linearisation", A)):
        if not np.all(np.isfinite(M)):
            raise KinematicsError(f"{nm} has non-finite entries at this pose")
    ev, vec = np.linalg.eig(phi)
    ev = _clean_real(ev)
    ev, idx = _sort_eigs(ev)
    vec = vec[:, idx]
    elec = _electrical_mask(ev)
    ell = _mode_length(model)
    shapes = []
    for k in np.flatnonzero(~elec):
        v = vec[:6, k]  # [ω, ṫ]
        shapes.append(_shape(np.r_[v[3:], v[:3]], ell))
    shapes = np.array(shapes)
    fev, fvec = np.linalg.eig(A)
    fev = _clean_real(fev)
    fev, fidx = _sort_eigs(fev)
    fvec = fvec[:, fidx]
    fshapes = np.array([_shape(fvec[:6, k], ell) for k in range(18)])
    return EigenAnalysis(
        pose=pose,
        phi=phi,
        full=A,
        phi_eigenvalues=ev,
        full_eigenvalues=fev,
        electrical=elec,
        mode_shapes=shapes,
        mode_labels=tuple(_label(s) for s in shapes),
        full_mode_shapes=fshapes,
        full_mode_labels=tuple(_label(s) for s in fshapes),
        holding_currents=i0,
        holding_voltages=p.Ra * i0,
        mode_length=ell,
        ra_over_la=p.Ra / p.La,
    )


def stability_statement(res: EigenAnalysis | StabilityScan) -> str:
    """The honest statement about stability (spec §0 item 6, §5, §8 item 13).

    The papers call the mechanism stable because Φ's eigenvalues are negative; Φ freezes the
    pose. The statement reports Φ and the full linearisation side by side.
    """
    if np.ndim(res.phi_eigenvalues) == 2:  # a scan (duck-typed: module copies in tests)
        n = len(res)
        ns = int(np.sum(res.stable))
        s = (
            f"Φ (12×12, pose frozen, the papers' state matrix): stable at {ns} of {n} poses "
            f"(largest real part {res.max_real_part.max():+.3f} s⁻¹)."
        )
        if res.full_eigenvalues is None:
            return s + " The full linearisation was not computed (full=False)."
        nu = int(np.sum(~res.open_loop_stable))
        s += (
            f" Full linearisation (18×18, pose free, constant holding voltages): unstable at "
            f"{nu} of {n} poses (largest real part {res.full_max_real_part.max():+.3f} s⁻¹)."
        )
        if nu:
            s += (
                " Φ is stable because the pose is frozen; the full system at constant voltage "
                "is a saddle (open-loop unstable) there."
            )
        return s
    phi_part = (
        f"Φ (12×12, pose frozen, the papers' state matrix) is "
        f"{'stable' if res.stable else 'NOT stable'}: largest real part "
        f"{res.max_real_part:+.3f} s⁻¹."
    )
    if res.open_loop_stable:
        return (
            phi_part + " The full linearisation (18×18, pose free, constant holding voltages) "
            f"is stable too: largest real part {res.full_max_real_part:+.3f} s⁻¹."
        )
    um = res.unstable_modes
    modes = ", ".join(f"{_fmt_ev(ev)} ({lab})" for ev, lab in um)
    verdict = (
        "Φ is stable because the pose is frozen; the full system at constant voltage is a saddle."
        if res.stable
        else "Both are unstable."
    )
    return (
        f"{phi_part} The full linearisation (18×18, pose free, constant holding voltages) is "
        f"NOT stable: {len(um)} eigenvalue(s) with Re λ ≥ 0: {modes} s⁻¹. {verdict}"
    )


# --------------------------------------------------------------------------- scans


@dataclass(frozen=True, eq=False)
class StabilityScan:
    """Eigenvalues over a batch of poses (leading axis N = pose), sorted per pose by descending
    real part.

    ``scan[k]`` is the full :class:`EigenAnalysis` of pose k (recomputed with eigenvectors).

    Attributes
    ----------
    model : the dynamic model
    poses : Pose, batched (N)
    phi_eigenvalues : (N, 12) complex ndarray, s⁻¹
    full_eigenvalues : (N, 18) complex ndarray or None (``full=False``)
    electrical : (N, 12) bool ndarray, mask of the electrical cluster
    in_workspace : (N,) bool ndarray (strokes and joint limits of the platform)
    grid : dict or None
        For grid scans (:func:`stability_grid`): the axis values {"x": (nx,), ..., "upsilon":
        (nu,)} (m, rad) in that order, and ``grid_index`` (N,) the flat index of each pose
        into the grid of shape ``grid_shape``.
    angle_convention : str
        Convention of the grid's and the CSV's angles.
    """

    model: Any
    poses: Pose
    phi_eigenvalues: NDArray[np.complex128]
    full_eigenvalues: NDArray[np.complex128] | None
    electrical: NDArray[np.bool_]
    in_workspace: NDArray[np.bool_]
    grid: dict[str, NDArray[np.float64]] | None = None
    grid_index: NDArray[np.int64] | None = None
    angle_convention: str = "xyz"
    _cache: dict = field(default_factory=dict, repr=False)

    def __len__(self) -> int:
        return self.phi_eigenvalues.shape[0]

    def __getitem__(self, k: int) -> EigenAnalysis:
        if not -len(self) <= k < len(self):
            raise IndexError(f"scan index {k} out of range for {len(self)} poses")
        return eigen_analysis(self.model, self.poses[k])

    def __iter__(self) -> Iterator[EigenAnalysis]:
        for k in range(len(self)):
            yield self[k]

    def select(self, index: ArrayLike) -> StabilityScan:
        """The scan restricted to some poses (integer indices or a boolean mask (N,))."""
        idx = np.arange(len(self))[np.asarray(index)]
        return StabilityScan(
            model=self.model,
            poses=self.poses[idx],
            phi_eigenvalues=self.phi_eigenvalues[idx],
            full_eigenvalues=None if self.full_eigenvalues is None else self.full_eigenvalues[idx],
            electrical=self.electrical[idx],
            in_workspace=self.in_workspace[idx],
            grid=self.grid,
            grid_index=None if self.grid_index is None else self.grid_index[idx],
            angle_convention=self.angle_convention,
        )

    @property
    def grid_shape(self) -> tuple[int, ...] | None:
        """Shape (nx, ny, nz, nγ, nϑ, nυ) of the grid, or None."""
        return None if self.grid is None else tuple(len(v) for v in self.grid.values())

    # ---- per-pose quantities (N,)
    @property
    def stable(self) -> NDArray[np.bool_]:
        """(N,) Φ stable (all Re λ < 0)."""
        return np.all(self.phi_eigenvalues.real < 0, axis=-1)

    @property
    def max_real_part(self) -> NDArray[np.float64]:
        """(N,) largest real part of Φ's eigenvalues, s⁻¹."""
        return self.phi_eigenvalues.real.max(axis=-1)

    @property
    def mechanical_eigenvalues(self) -> NDArray[np.complex128]:
        """(N, 6) the mechanical cluster, descending real part."""
        return self.phi_eigenvalues[~self.electrical].reshape(len(self), 6)

    @property
    def electrical_eigenvalues(self) -> NDArray[np.complex128]:
        """(N, 6) the electrical cluster, descending real part."""
        return self.phi_eigenvalues[self.electrical].reshape(len(self), 6)

    @property
    def slowest_mechanical(self) -> NDArray[np.float64]:
        """(N,) largest real part of the mechanical cluster (the slowest pole), s⁻¹."""
        return self.mechanical_eigenvalues.real.max(axis=-1)

    @property
    def all_real(self) -> NDArray[np.bool_]:
        """(N,) Φ has 12 real eigenvalues."""
        return np.all(self.phi_eigenvalues.imag == 0, axis=-1)

    def _need_full(self) -> NDArray:
        if self.full_eigenvalues is None:
            raise ParameterError(
                "this scan has no full linearisation; rerun stability_scan(..., full=True)"
            )
        return self.full_eigenvalues

    @property
    def open_loop_stable(self) -> NDArray[np.bool_]:
        """(N,) full linearisation stable (all Re λ < 0)."""
        return np.all(self._need_full().real < 0, axis=-1)

    @property
    def full_max_real_part(self) -> NDArray[np.float64]:
        """(N,) largest real part of the full linearisation, s⁻¹."""
        return self._need_full().real.max(axis=-1)

    def quantity(self, name: str) -> NDArray[np.float64]:
        """A per-pose quantity (N,) by name: "slowest_mechanical", "max_real_part",
        "full_max_real_part", "fastest_mechanical", "electrical_max"."""
        if name == "slowest_mechanical":
            return self.slowest_mechanical
        if name == "max_real_part":
            return self.max_real_part
        if name == "full_max_real_part":
            return self.full_max_real_part
        if name == "fastest_mechanical":
            return self.mechanical_eigenvalues.real.min(axis=-1)
        if name == "electrical_max":
            return self.electrical_eigenvalues.real.max(axis=-1)
        raise ParameterError(
            f"unknown scan quantity {name!r}; expected slowest_mechanical, max_real_part, "
            "full_max_real_part, fastest_mechanical or electrical_max"
        )

    def grid_values(self, name: str) -> np.ma.MaskedArray:
        """A quantity on the grid (masked outside the reachable workspace), shape grid_shape."""
        if self.grid is None or self.grid_index is None:
            raise ParameterError("grid_values needs a grid scan (stability_grid)")
        out = np.ma.masked_all(int(np.prod(self.grid_shape)))
        out[self.grid_index] = self.quantity(name)
        return out.reshape(self.grid_shape)

    def statement(self) -> str:
        """The honest stability statement over the scan."""
        return stability_statement(self)

    def to_csv(self, path: str | Path) -> Path:
        """Write one row per pose: position (m), angles (rad, ``angle_convention``), flags,
        cluster summaries and every eigenvalue's real and imaginary parts (s⁻¹)."""
        path = Path(path)
        ang = self.poses.angles(self.angle_convention)
        c = self.angle_convention
        header = ["index", "x", "y", "z", f"gamma_{c}", f"theta_{c}", f"upsilon_{c}"]
        header += ["in_workspace", "phi_stable", "phi_max_real", "slowest_mechanical"]
        header += ["fastest_mechanical", "electrical_max", "electrical_min"]
        full = self.full_eigenvalues is not None
        if full:
            header += ["open_loop_stable", "full_max_real"]
        header += [f"phi_re_{k + 1}" for k in range(12)] + [f"phi_im_{k + 1}" for k in range(12)]
        if full:
            header += [f"full_re_{k + 1}" for k in range(18)]
            header += [f"full_im_{k + 1}" for k in range(18)]
        mech, el = self.mechanical_eigenvalues.real, self.electrical_eigenvalues.real
        with path.open("w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(header)
            for k in range(len(self)):
                row: list[Any] = [k, *self.poses.position[k], *ang[k]]
                row += [int(self.in_workspace[k]), int(self.stable[k]), self.max_real_part[k]]
                row += [mech[k].max(), mech[k].min(), el[k].max(), el[k].min()]
                if full:
                    row += [int(self.open_loop_stable[k]), self.full_max_real_part[k]]
                row += list(self.phi_eigenvalues[k].real) + list(self.phi_eigenvalues[k].imag)
                if full:
                    row += list(self.full_eigenvalues[k].real)
                    row += list(self.full_eigenvalues[k].imag)
                w.writerow([v if isinstance(v, int) else f"{float(v):.12g}" for v in row])
        return path


def _progress(total: int, enabled: bool, desc: str):
    if not enabled:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:  # pragma: no cover - tqdm is a light, listed dependency
        warnings.warn("tqdm is not installed: no progress bar", stacklevel=3)
        return None
    return tqdm(total=total, desc=desc, unit="pose")


def stability_scan(
    model: Any,
    poses: Pose | ArrayLike,
    *,
    full: bool = False,
    progress: bool = False,
    chunk: int = 4096,
) -> StabilityScan:
    """Eigenvalues of Φ (and optionally of the full linearisation) over a batch of poses.

    Vectorised: Φ is assembled for a chunk of poses at once from batched K^L, K^θ and Ĩ,
    and ``numpy.linalg.eigvals`` runs on the (chunk, 12, 12) stack.

    Parameters
    ----------
    model : hexadyn.BondGraphModel
    poses : Pose (batched or single) or positions (N, 3) in m (R = E)
    full : bool
        Also the full 18×18 linearisation (about 2–3× slower).
    progress : bool
        A tqdm progress bar (off by default; the CLI turns it on).
    chunk : int
        Poses per batch (memory ∝ chunk).

    Returns
    -------
    StabilityScan
        One result per pose, ``.to_csv(path)``.

    Examples
    --------
    >>> import hexadyn as hd
    >>> model = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> scan = hd.stability_scan(model, hd.table1_points(), full=True)
    >>> len(scan), bool(scan.stable.all()), bool(scan.open_loop_stable.any())
    (14, True, False)
    """
    pose = _batched(_as_pose(poses))
    n = len(pose)
    if chunk < 1:
        raise ParameterError(f"chunk must be >= 1, got {chunk}")
    paper = _is_paper_model(model)
    p = _paper_params(model) if paper else _params_of(model)
    phi_ev = np.empty((n, 12), dtype=complex)
    full_ev = np.empty((n, 18), dtype=complex) if full else None
    bar = _progress(n, progress, "eigenvalues")
    # hook of the performance layer (issue 10, hexadyn.dynamics.compiled): Φ by the compiled kernel where
    # numba is there (the same Φ to ≤ 1e-12), eigenvalues with the stack split over the cores
    from hexadyn.analysis.batch import compiled_phi, eigvals_stack

    try:
        for a in range(0, n, chunk):
            b = min(n, a + chunk)
            sub = pose[a:b]
            phi = compiled_phi(model, sub) if paper else None
            if paper and full:
                A, phi_np, _ = _full_from_kin(p, _kin(model, sub), a)
                phi = phi_np if phi is None else phi  # one Φ for both kinds of scan
            elif paper:
                if phi is None:
                    phi, _ = _phi_from_kin(p, _kin(model, sub))
            else:
                phi = phi_matrices(model, sub)
                if full:
                    A, _ = full_matrices(model, sub)
            phi_ev[a:b] = eigvals_stack(phi)
            if full:
                full_ev[a:b] = eigvals_stack(A)
            if bar is not None:
                bar.update(b - a)
    finally:
        if bar is not None:
            bar.close()
    phi_ev, _ = _sort_eigs(_clean_real(phi_ev))
    if full:
        full_ev, _ = _sort_eigs(_clean_real(full_ev))
    return StabilityScan(
        model=model,
        poses=pose,
        phi_eigenvalues=phi_ev,
        full_eigenvalues=full_ev,
        electrical=_electrical_mask(phi_ev),
        in_workspace=np.asarray(_platform_of(model).in_workspace(pose), dtype=bool),
    )


_GRID_AXES = ("x", "y", "z", "gamma", "theta", "upsilon")


def stability_grid(
    model: Any,
    *,
    x: ArrayLike | None = None,
    y: ArrayLike | None = None,
    z: ArrayLike | None = None,
    gamma: ArrayLike | None = None,
    theta: ArrayLike | None = None,
    upsilon: ArrayLike | None = None,
    convention: str = "xyz",
    full: bool = False,
    progress: bool = False,
    chunk: int = 4096,
) -> StabilityScan:
    """A stability scan over a grid of x, y, z (m) and three angles (rad), restricted to the
    reachable workspace (:meth:`Platform.workspace_grid`, :meth:`Platform.in_workspace`).

    An axis left at None takes the home pose's value (angles in ``convention``). The result
    keeps the grid, so :meth:`StabilityScan.grid_values` and the workspace maps of
    :mod:`hexadyn.plotting.stability` can put values back on it.

    Raises
    ------
    ParameterError
        An empty or non-finite axis, or more than ``MAX_GRID_POSES`` (10^7) grid poses.
    WorkspaceError
        No grid pose lies in the workspace.
    """
    from hexadyn.errors import WorkspaceError

    plat = _platform_of(model)
    home = plat.home if plat.home is not None else Pose.identity([0.0, 0.0, 0.0])
    h_ang = home.angles(convention)
    defaults = dict(zip(_GRID_AXES, [*home.position, *h_ang], strict=True))
    given = dict(zip(_GRID_AXES, (x, y, z, gamma, theta, upsilon), strict=True))
    axes = {
        k: np.atleast_1d(np.asarray(defaults[k] if v is None else v, dtype=float))
        for k, v in given.items()
    }
    for k, v in axes.items():
        if v.ndim != 1 or v.size == 0 or not np.all(np.isfinite(v)):
            raise ParameterError(f"grid axis {k} must be a non-empty 1-D array of finite values")
    n_grid = math.prod(v.size for v in axes.values())
    if n_grid > MAX_GRID_POSES:
        raise ParameterError(
            f"the {'×'.join(str(v.size) for v in axes.values())} grid has {n_grid:.3g} poses, "
            f"more than the limit of {MAX_GRID_POSES:.0e}; use fewer points per axis"
        )
    poses, mask = plat.workspace_grid(*axes.values(), convention=convention)
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        raise WorkspaceError(
            f"no pose of the {'×'.join(str(len(v)) for v in axes.values())} grid lies in the "
            "workspace"
        )
    scan = stability_scan(model, poses[idx], full=full, progress=progress, chunk=chunk)
    return StabilityScan(
        model=model,
        poses=scan.poses,
        phi_eigenvalues=scan.phi_eigenvalues,
        full_eigenvalues=scan.full_eigenvalues,
        electrical=scan.electrical,
        in_workspace=scan.in_workspace,
        grid=axes,
        grid_index=idx,
        angle_convention=convention,
    )


# --------------------------------------------------------------------------- Table 1


@dataclass(frozen=True, eq=False)
class Table1Comparison:
    """The model's Table 1 beside the papers' (rows P1 … P14).

    Attributes
    ----------
    rows : tuple of Table1Row
    scan : StabilityScan, with the full linearisation
    mechanical : (14, 6) ndarray, the model's mechanical roots by increasing magnitude, s⁻¹
    paper_mechanical : (14, 6) ndarray
    log_ratio : (14, 6) ndarray, log(|model| / |paper|) same-rank
    electrical : (14, 6) ndarray, the model's electrical roots by increasing magnitude
    paper_electrical : list of (6,) ndarray or None
    """

    rows: tuple[Table1Row, ...]
    scan: StabilityScan
    mechanical: NDArray[np.float64]
    paper_mechanical: NDArray[np.float64]
    log_ratio: NDArray[np.float64]
    electrical: NDArray[np.float64]
    paper_electrical: list[NDArray[np.float64] | None]

    @property
    def rms_log_ratio(self) -> float:
        """rms of log(|model|/|paper|) over all 84 mechanical roots."""
        return float(np.sqrt(np.mean(self.log_ratio**2)))

    @property
    def max_abs_log_ratio(self) -> float:
        return float(np.abs(self.log_ratio).max())

    def electrical_rel_error(self) -> NDArray[np.float64]:
        """(14, 6) |model/paper − 1| of the electrical roots (masked where the paper has none)."""
        out = np.ma.masked_all((len(self.rows), 6))
        for k, pe in enumerate(self.paper_electrical):
            if pe is not None:
                out[k] = np.abs(self.electrical[k] / pe - 1.0)
        return out

    def table(self) -> str:
        """Text table: per point the model's and the papers' roots, log-ratios and the full
        linearisation's largest four eigenvalues."""
        lines = [
            "Table 1 ([Y12]): eigenvalues of Φ (pose frozen) at the 14 workspace points, "
            "model vs paper, s⁻¹",
            f"{'pt':<4} {'(x, y, z) m':<22} {'':<6} {'mechanical roots':<50} electrical roots",
        ]
        fev = self.scan.full_eigenvalues
        for k, r in enumerate(self.rows):
            pos = "({:+.3f}, {:+.3f}, {:.3f})".format(*r.position)
            m = " ".join(f"{v:7.2f}" for v in self.mechanical[k])
            e = " ".join(f"{v:8.1f}" for v in self.electrical[k])
            lines.append(f"{r.name:<4} {pos:<22} {'model':<6} {m:<50} {e}")
            pm = " ".join(f"{v:7.2f}" for v in self.paper_mechanical[k])
            pe = self.paper_electrical[k]
            pes = " ".join(f"{v:8.1f}" for v in pe) if pe is not None else "(not legible)"
            lines.append(f"{'':<4} {'(' + r.confidence + ')':<22} {'paper':<6} {pm:<50} {pes}")
            lr = " ".join(f"{v:+7.3f}" for v in self.log_ratio[k])
            top = " ".join(_fmt_ev(v) for v in fev[k, :4]) if fev is not None else ""
            lines.append(f"{'':<4} {'':<22} {'log':<6} {lr:<50} full lin. top 4: {top}")
        el = self.electrical_rel_error()
        lines.append(
            f"mechanical: rms log(model/paper) = {self.rms_log_ratio:.4f}, max |log| = "
            f"{self.max_abs_log_ratio:.4f} (84 roots); electrical: max relative error "
            f"{float(el.max()):.2e} ({int(el.count())} roots with paper values)"
        )
        out = [r.name for r, ok in zip(self.rows, self.scan.in_workspace, strict=True) if not ok]
        if out:
            lines.append(f"outside this platform's workspace (strokes): {', '.join(out)}")
        lines.append(stability_statement(self.scan))
        return "\n".join(lines)

    def to_csv(self, path: str | Path) -> Path:
        """One row per point and root rank: model, paper, log-ratio (mechanical and
        electrical)."""
        path = Path(path)
        with path.open("w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(
                ["point", "x", "y", "z", "cluster", "rank", "model", "paper", "log_ratio",
                 "confidence"]
            )  # fmt: skip
            for k, r in enumerate(self.rows):
                for j in range(6):
                    w.writerow(
                        [r.name, *r.position, "mechanical", j + 1,
                         f"{self.mechanical[k, j]:.6f}", f"{self.paper_mechanical[k, j]:.2f}",
                         f"{self.log_ratio[k, j]:.6f}", r.confidence]
                    )  # fmt: skip
                pe = self.paper_electrical[k]
                for j in range(6):
                    pv = "" if pe is None else f"{pe[j]:.1f}"
                    lr = "" if pe is None else f"{math.log(self.electrical[k, j] / pe[j]):.6e}"
                    w.writerow(
                        [r.name, *r.position, "electrical", j + 1,
                         f"{self.electrical[k, j]:.4f}", pv, lr, r.confidence]
                    )  # fmt: skip
        return path


def table1_comparison(model: Any) -> Table1Comparison:
    """Compute Φ's eigenvalues at the 14 Table 1 points and compare with the papers' values
    rank by rank (roots sorted by magnitude; spec §7, errata "Stability")."""
    rows = table1_rows()
    scan = stability_scan(model, table1_poses(), full=True)
    mech = np.sort(np.abs(scan.mechanical_eigenvalues.real), axis=-1) * -1.0
    elec = np.sort(np.abs(scan.electrical_eigenvalues.real), axis=-1) * -1.0
    pm = np.array([r.mechanical for r in rows])
    pm = -np.sort(np.abs(pm), axis=-1)
    pe = [None if r.electrical is None else -np.sort(np.abs(np.array(r.electrical))) for r in rows]
    return Table1Comparison(
        rows=rows,
        scan=scan,
        mechanical=mech,
        paper_mechanical=pm,
        log_ratio=np.log(mech / pm),
        electrical=elec,
        paper_electrical=pe,
    )


# --------------------------------------------------------------------------- export


class Linearization(NamedTuple):
    """Raw linearisation at an operating point (what :func:`to_statespace` returns with
    ``raw=True`` or without python-control).

    ẋ = A x + B u, y = C x + D u, with x, u, y **deviations** from the operating point
    (x0, u0, y0).

    Attributes
    ----------
    A : (18, 18), B : (18, 6), C : (12, 18), D : (12, 6)
    states : 18 names [dt_x, dt_y, dt_z, dphi_x, dphi_y, dphi_z, omega_x, omega_y, omega_z,
        v_x, v_y, v_z, i_1…i_6] (m, rad, rad/s, m/s, A; dphi the base-frame rotation vector;
        the names of :data:`hexadyn.dynamics.linearize.MINIMAL_STATE_NAMES`)
    inputs : 6 names V1…V6 (V)
    outputs : 12 names [x, y, z, phi_x, phi_y, phi_z, L1…L6] (m, rad, m)
    x0 : (18,) operating point (zeros except the holding currents)
    u0 : (6,) holding voltages, V
    y0 : (12,) pose (x, y, z, rotation vector of R₀) and leg lengths at the operating point
    """

    A: NDArray[np.float64]
    B: NDArray[np.float64]
    C: NDArray[np.float64]
    D: NDArray[np.float64]
    states: list[str]
    inputs: list[str]
    outputs: list[str]
    x0: NDArray[np.float64]
    u0: NDArray[np.float64]
    y0: NDArray[np.float64]


def _state_names() -> list[str]:
    from hexadyn.dynamics.linearize import MINIMAL_STATE_NAMES

    return list(MINIMAL_STATE_NAMES)


INPUT_NAMES = [f"V{k}" for k in range(1, 7)]
OUTPUT_NAMES = ["x", "y", "z", "phi_x", "phi_y", "phi_z"] + [f"L{k}" for k in range(1, 7)]


def linearization(model: Any, pose: Pose | ArrayLike) -> Linearization:
    """The full linearisation at the holding equilibrium of ``pose`` with outputs pose and leg
    lengths, as raw matrices (see :class:`Linearization`)."""
    pose = _as_pose(pose)
    if pose.is_batch:
        raise KinematicsError("linearization takes one pose")
    p = _params_of(model)
    A, B = full_matrices(model, pose)
    plat = _platform_of(model)
    K = plat.jacobian(pose)  # (6, 6) over [ω, ṫ]
    C = np.zeros((12, 18))
    C[0:3, 0:3] = np.eye(3)
    C[3:6, 3:6] = np.eye(3)
    C[6:12, 0:3] = K[:, 3:]
    C[6:12, 3:6] = K[:, :3]
    D = np.zeros((12, 6))
    i0 = holding_currents(model, pose)
    x0 = np.zeros(18)
    x0[12:] = i0
    y0 = np.r_[pose.position, pose.as_rotation().as_rotvec(), plat.actuator_coordinates(pose)]
    return Linearization(
        A, B, C, D, _state_names(), list(INPUT_NAMES), list(OUTPUT_NAMES), x0, p.Ra * i0, y0
    )


def to_statespace(model: Any, pose: Pose | ArrayLike, *, raw: bool | None = None):
    """The full linearisation at the holding equilibrium of ``pose`` as a python-control
    ``StateSpace`` with named signals, for control design.

    States (18) [dt_x, dt_y, dt_z, dphi_x, dphi_y, dphi_z, omega_x, omega_y, omega_z, v_x,
    v_y, v_z, i_1…i_6] (as ``BondGraphModel.linearize``), inputs
    V1…V6, outputs [x, y, z, phi_x, phi_y, phi_z, L1…L6]; all **deviations** from the
    operating point (rest, holding currents, holding voltages). Its poles are
    ``eigen_analysis(model, pose).full_eigenvalues``: the system is open-loop unstable for
    `yildiz2012`.

    Parameters
    ----------
    raw : bool or None
        None (default): a ``control.StateSpace`` when python-control is installed, else the
        raw :class:`Linearization` named tuple (A, B, C, D, names, operating point) with a
        warning. True: always the named tuple. False: require python-control.

    Raises
    ------
    ImportError
        ``raw=False`` and python-control is not installed.

    Examples
    --------
    >>> import hexadyn as hd
    >>> model = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> lin = hd.to_statespace(model, model.platform.home, raw=True)
    >>> lin.A.shape, lin.B.shape, lin.C.shape, lin.inputs[0], lin.outputs[6]
    ((18, 18), (18, 6), (12, 18), 'V1', 'L1')
    >>> float(np.round(lin.u0[0], 3))                          # holding voltage, V
    3.357
    """
    lin = linearization(model, pose)
    if raw:
        return lin
    try:
        import control
    except ImportError as exc:
        if raw is False:
            raise ImportError(
                "to_statespace(raw=False) needs python-control: pip install control"
            ) from exc
        warnings.warn(
            "python-control is not installed: returning the raw Linearization (A, B, C, D)",
            stacklevel=2,
        )
        return lin
    return control.ss(
        lin.A, lin.B, lin.C, lin.D, states=lin.states, inputs=lin.inputs, outputs=lin.outputs
    )


# --------------------------------------------------------------------------- report


def report_section(out_dir: str | Path, *, preset_name: str = "yildiz2012") -> str:
    """The ``hexadyn reproduce`` section: Table 1 against the papers, the roots figure, the
    workspace maps and the honest stability statement (hook ``section(out_dir) -> str`` of
    :data:`hexadyn.report.document.REPORT_SECTIONS`). Writes ``stability_*.png`` and
    ``stability_table1.csv`` into ``out_dir`` and returns Markdown."""
    import matplotlib.pyplot as plt

    from hexadyn.dynamics import BondGraphModel
    from hexadyn.geometry.presets import preset
    from hexadyn.plotting.stability import plot_roots, plot_workspace_maps

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    model = BondGraphModel(preset(preset_name))
    comp = table1_comparison(model)
    comp.to_csv(out / "stability_table1.csv")
    fig, _ = plot_roots(comp, labels=list(TABLE1_NAMES), paper=True, full=True)
    fig.savefig(out / "stability_roots.png", dpi=90)
    plt.close(fig)
    axis = np.linspace(-0.1, 0.1, 41)
    grid_xy = stability_grid(model, x=axis, y=axis, full=True)
    fig, _ = plot_workspace_maps(grid_xy)
    fig.savefig(out / "stability_map_xy.png", dpi=90)
    plt.close(fig)
    grid_xz = stability_grid(model, x=axis, z=np.linspace(0.33, 0.47, 36), full=True)
    fig, _ = plot_workspace_maps(grid_xz)
    fig.savefig(out / "stability_map_xz.png", dpi=90)
    plt.close(fig)

    rows = []
    fev = comp.scan.full_eigenvalues
    for k, r in enumerate(comp.rows):
        pe = comp.paper_electrical[k]
        el = comp.electrical[k]
        rows.append(
            "| {} | ({:+.3f}, {:+.3f}, {:.3f}) | {} | {} ({}) | {:.3f} | {:.1f} … {:.1f}{} | {} |"
            .format(
                r.name,
                *r.position,
                " ".join(f"{v:.2f}" for v in comp.mechanical[k]),
                " ".join(f"{v:.2f}" for v in comp.paper_mechanical[k]),
                r.confidence,
                float(np.abs(comp.log_ratio[k]).max()),
                el.max(),
                el.min(),
                "" if pe is None else f" (paper {pe.max():.1f} … {pe.min():.1f})",
                " ".join(_fmt_ev(v) for v in fev[k, :4]),
            )
        )  # fmt: skip
    home = eigen_analysis(model, model.platform.home)
    damped = BondGraphModel(preset("yildiz2012_damped"))
    dres = eigen_analysis(damped, damped.platform.home)
    H = np.linalg.eigvalsh(potential_hessian(model, model.platform.home))
    el_err = comp.electrical_rel_error()
    n_ws = len(grid_xy) + len(grid_xz)
    n_unst = int(np.sum(~grid_xy.open_loop_stable) + np.sum(~grid_xz.open_loop_stable))
    n_phi = int(np.sum(grid_xy.stable) + np.sum(grid_xz.stable))
    um = ", ".join(f"{_fmt_ev(ev)} ({lab})" for ev, lab in home.unstable_modes)
    dum = ", ".join(f"{_fmt_ev(ev)} ({lab})" for ev, lab in dres.unstable_modes)
    text = [
        "## Stability: Table 1, Fig. 11 and the open-loop saddle ([Y12] §2.3.4)",
        "",
        f"Preset `{preset_name}`. Φ is the papers' 12×12 state matrix over [ω, ṫ, i] at rest, "
        "pose frozen ([Y12] eq. 52, motor equation corrected; spec §5); the full "
        "linearisation adds the pose, [δt, δφ, ω, ṫ, i], at the holding equilibrium with "
        "constant holding voltages. Roots are sorted by magnitude and compared rank by rank "
        "with the papers' Table 1 (reconstruction and confidence: spec §7). Eigenvalues in s⁻¹.",
        "",
        "| pt | (x, y, z) m | model mechanical roots | paper (confidence) | max \\|log ratio\\| "
        "| model electrical | full linearisation, 4 largest |",
        "|---|---|---|---|---|---|---|",
        *rows,
        "",
        f"Mechanical roots: rms log(model/paper) = **{comp.rms_log_ratio:.4f}** over 84 roots, "
        f"max \\|log\\| = {comp.max_abs_log_ratio:.4f} (criteria: each ≤ 0.08, rms ≤ 0.035). "
        f"Electrical roots: max relative error {float(el_err.max()):.1e} at the "
        f"{int(el_err.count())} roots the papers print legibly (criterion 1 %). All 12 roots "
        "are real at every point (counted with multiplicity: P5 and P6 have exact doublets).",
        "",
        "![roots of Φ at the 14 points, with the papers' values and the full linearisation's "
        "pose modes](stability_roots.png)",
        "",
        "**The honest stability statement.** The papers call the mechanism stable because Φ's "
        "eigenvalues are all negative. " + home.statement(),
        "",
        f"* At home the unstable modes of the full linearisation are {um} s⁻¹ (spec §5: +4.4 "
        "×2 lateral sway, +2.8 yaw, +0.12 heave).",
        "* Why: the Hessian of U = V_grav − Σ F_i L_i at constant leg forces has eigenvalues "
        + ", ".join(f"{v:+.3g}" for v in H)
        + " (N/m for translations, N·m/rad for rotations, mixed here): six compressed legs "
        "under constant force buckle; back-EMF only damps the motion.",
        f"* `yildiz2012_damped` (R_θ = 1.719 N·m·s/rad) slows but does not remove it: {dum} "
        "s⁻¹ at home.",
        f"* Over the workspace maps below ({n_ws} reachable poses in two slices), Φ is stable at "
        f"{n_phi} and the full linearisation is unstable at {n_unst}. The papers' claim that "
        "the system 'goes to zero on both x and y axis from any start point' does not hold for "
        "a kinematically consistent model at constant voltage (spec §8 item 13).",
        "",
        "![workspace map, x–y slice at z = 0.4 m](stability_map_xy.png)",
        "",
        "![workspace map, x–z slice at y = 0](stability_map_xz.png)",
        "",
        "Data: `stability_table1.csv` (per point and rank: model, paper, log ratio). "
        "`hexadyn eig yildiz2012 --out DIR` reproduces this section's numbers.",
    ]
    return "\n".join(text)
