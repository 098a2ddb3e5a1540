"""The regressor form of the model: leg forces linear in the inertial and friction parameters.

The inverse dynamics K^Lᵀ F = Ĩ(θ) v̇ − Q_free(θ) ([Y12] eqs. (17)–(18), (32)–(35); docs/model.md
§4–§8) is linear in the model's inertial, gravitational and friction constants θ, so

    F = Y(pose, v, v̇) θ,        Y: (6, n_θ), N per unit of each parameter,

with θ for the papers' legs (docs/identification.md)::

    θ = (m, m c_x, m c_y, m c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz, m_u, I_b, m_g·c_g, R_L,
         R_theta)

for the rigid body the kernels integrate (platform and payload: mass m, COM c in the
platform frame, inertia I_O = I_c + m (|c|² E − c cᵀ) about the platform frame's origin, in
the platform frame; I_O = I_P where c = 0) and, for two-body legs, the platform part, R_L,
R_theta and per leg i the seven coefficients of the one leg formula of
:mod:`hexadyn.dynamics.leg_kernels` in which it is linear: m_a, J₀ + m_J d_J², m_J d_J, m_J,
I_ax, m_S, w. The gravitating leg mass m_g of the papers' legs enters only through m_g·c_g
(its own term m_g g b_z is a constant of the potential), so it is no column.

There is no second copy of the dynamics here: each column of Y is the model's own compiled
inverse-dynamics kernel (:func:`hexadyn.dynamics.model_pose_kernels.inverse_dynamics_core`)
evaluated with a unit parameter vector (all inertial and friction slots zero but one, the
gravity vector kept), which is exact because the kernel is linear in those slots; the rigid
body's kernel slots are (m, c, I_c), in which it is linear through (m, m c, I_O): the column
of m c_x is the evaluation at m = 1, c = e_x, I_c = −(|e_x|² E − e_x e_xᵀ) (so that I_O = 0)
minus the m column; the m_J d_J column of the two-body legs is the difference of three
evaluations (J(L) = J₀ + m_J (L − d_J)²).
:func:`base_parameters` reduces θ to the identifiable (base) combinations by QR with column
pivoting of stacked regressors at random states.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from hexadyn._jit import jit as _jit
from hexadyn.dynamics.model_kernels import _unpack, kl_status
from hexadyn.dynamics.model_pose_kernels import inverse_dynamics_core
from hexadyn.dynamics.params import (
    C_G,
    COM,
    DATA_PRM,
    I_B,
    I_P,
    LEG_AXIAL_MASS,
    LEG_J0,
    LEG_J_MASS,
    LEG_J_OFFSET,
    LEG_JOINT_MASS,
    LEG_MASS,
    LEG_MOMENT,
    LEG_SPIN_INERTIA,
    M_G,
    M_P,
    M_U,
    N_LEG,
    N_PRM,
    OK,
    R_L,
    R_THETA,
    SINGULAR_KL,
)
from hexadyn.errors import SingularityError, StateError
from hexadyn.pose import Pose

__all__ = [
    "INERTIA_ENTRIES",
    "BaseParameters",
    "base_parameters",
    "linear_parameter_names",
    "linear_parameters",
    "regressor",
]

#: the six independent entries of I_P and their row-major slots in the 3 × 3 matrix
INERTIA_ENTRIES: dict[str, tuple[int, ...]] = {
    "I_xx": (0,),
    "I_xy": (1, 3),
    "I_xz": (2, 6),
    "I_yy": (4,),
    "I_yz": (5, 7),
    "I_zz": (8,),
}
_PAPER_LEG = ("m_u", "I_b", "m_g*c_g")
#: the two-body leg formula's linear coefficients (leg_kernels): name, table column
_TWO_BODY_LEG = (
    "axial_mass",
    "J",
    "J_moment",
    "J_mass",
    "spin_inertia",
    "joint_mass",
    "moment",
)
_ZEROED_PRM = (M_P, M_U, I_B, M_G, C_G, R_L, R_THETA, COM, COM + 1, COM + 2)
#: the first moments of the rigid body, m c (kg m)
FIRST_MOMENTS = ("mc_x", "mc_y", "mc_z")
_ZEROED_LEG = (
    LEG_AXIAL_MASS,
    LEG_J0,
    LEG_J_MASS,
    LEG_J_OFFSET,
    LEG_SPIN_INERTIA,
    LEG_MASS,
    LEG_JOINT_MASS,
    LEG_MOMENT,
)


def _two_body(model) -> bool:
    return model.kernel_data.size > DATA_PRM + N_PRM


def linear_parameter_names(model) -> list[str]:
    """Names of the regressor's columns (module docstring), n_θ of them."""
    names = ["m_p", *FIRST_MOMENTS, *INERTIA_ENTRIES]
    if _two_body(model):
        names += ["R_L", "R_theta"]
        names += [f"leg{i + 1}.{n}" for i in range(6) for n in _TWO_BODY_LEG]
    else:
        names += [*_PAPER_LEG, "R_L", "R_theta"]
    return names


def linear_parameters(model) -> NDArray[np.float64]:
    """θ (n_θ,) of ``model`` in the order of :func:`linear_parameter_names` (SI units)."""
    prm = model.kernel_data[DATA_PRM:]
    m, c = prm[M_P], prm[COM : COM + 3]
    io = prm[I_P : I_P + 9].reshape(3, 3) + m * (float(c @ c) * np.eye(3) - np.outer(c, c))
    theta = [m, *(m * c)] + [io.reshape(9)[s[0]] for s in INERTIA_ENTRIES.values()]
    if _two_body(model):
        theta += [prm[R_L], prm[R_THETA]]
        for i in range(6):
            row = prm[N_PRM + N_LEG * i : N_PRM + N_LEG * (i + 1)]
            mJ, dJ = row[LEG_J_MASS], row[LEG_J_OFFSET]
            theta += [
                row[LEG_AXIAL_MASS],
                row[LEG_J0] + mJ * dJ * dJ,
                mJ * dJ,
                mJ,
                row[LEG_SPIN_INERTIA],
                row[LEG_JOINT_MASS],
                row[LEG_MOMENT],
            ]
    else:
        theta += [prm[M_U], prm[I_B], prm[M_G] * prm[C_G], prm[R_L], prm[R_THETA]]
    return np.array(theta, dtype=float)


def _evaluations(model) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(data vectors (n_e, k), combination (n_θ, n_e)): column j of Y = Σ_e C[j, e] F(data_e)."""
    base = np.array(model.kernel_data, dtype=float)
    prm0 = base[DATA_PRM:]
    for s in _ZEROED_PRM:
        prm0[s] = 0.0
    prm0[I_P : I_P + 9] = 0.0
    two = _two_body(model)
    if two:
        for i in range(6):
            for c in _ZEROED_LEG:
                prm0[N_PRM + N_LEG * i + c] = 0.0
    evals: list[NDArray] = []
    comb_rows: list[dict[int, float]] = []

    def unit(*settings: tuple[int, float]) -> int:
        d = base.copy()
        for slot, value in settings:
            d[DATA_PRM + slot] = value
        evals.append(d)
        return len(evals) - 1

    e_m = unit((M_P, 1.0))
    comb_rows.append({e_m: 1.0})
    for k in range(3):  # m = 1, c = e_k, I_c = −(E − e_k e_kᵀ): I_O = 0, m c = e_k
        anti = [(I_P + 4 * j, -1.0) for j in range(3) if j != k]
        comb_rows.append({unit((M_P, 1.0), (COM + k, 1.0), *anti): 1.0, e_m: -1.0})
    for slots in INERTIA_ENTRIES.values():
        comb_rows.append({unit(*((I_P + s, 1.0) for s in slots)): 1.0})
    if two:
        comb_rows.append({unit((R_L, 1.0)): 1.0})
        comb_rows.append({unit((R_THETA, 1.0)): 1.0})
        for i in range(6):
            o = N_PRM + N_LEG * i
            e_j0 = unit((o + LEG_J0, 1.0))
            e_mj = unit((o + LEG_J_MASS, 1.0))
            e_both = unit((o + LEG_J_MASS, 1.0), (o + LEG_J_OFFSET, 1.0))
            comb_rows.append({unit((o + LEG_AXIAL_MASS, 1.0)): 1.0})
            comb_rows.append({e_j0: 1.0})
            comb_rows.append({e_both: 1.0, e_mj: -1.0, e_j0: -1.0})
            comb_rows.append({e_mj: 1.0})
            comb_rows.append({unit((o + LEG_SPIN_INERTIA, 1.0)): 1.0})
            comb_rows.append({unit((o + LEG_JOINT_MASS, 1.0)): 1.0})
            comb_rows.append({unit((o + LEG_MOMENT, 1.0)): 1.0})
    else:
        comb_rows.append({unit((M_U, 1.0)): 1.0})
        comb_rows.append({unit((I_B, 1.0)): 1.0})
        comb_rows.append({unit((M_G, 1.0), (C_G, 1.0)): 1.0})
        comb_rows.append({unit((R_L, 1.0)): 1.0})
        comb_rows.append({unit((R_THETA, 1.0)): 1.0})
    comb = np.zeros((len(comb_rows), len(evals)))
    for j, row in enumerate(comb_rows):
        for e, c in row.items():
            comb[j, e] = c
    return np.ascontiguousarray(np.array(evals)), comb


@_jit
def regressor_batch(t, R, v, a, evals, comb, Y, status, ws):
    """Y (N, 6, n_θ) at N states (t (N, 3), R (N, 3, 3), v (N, 6), a (N, 6)): column j is
    Σ_e comb[j, e] F_e, F_e the inverse-dynamics leg forces of the data vector evals[e].
    status[k]: OK, or the kernel's status (SINGULAR_KL where the Hadamard ratio of K^L is
    below the model's threshold); ws[k] the Hadamard ratio."""
    n = t.shape[0]
    ne = evals.shape[0]
    nc = comb.shape[0]
    F = np.empty(6)
    Ld = np.empty(6)
    KL = np.empty((6, 6))
    E = np.empty((ne, 6))
    w1 = np.empty(2)
    for k in range(n):
        st = OK
        for e in range(ne):
            b, p, prm = _unpack(evals[e])
            st = inverse_dynamics_core(t[k], R[k], v[k], a[k], b, p, prm, F, Ld, KL)
            if st != OK:
                break
            for r in range(6):
                E[e, r] = F[r]
        if st == OK:
            st = kl_status(KL, w1)
            ws[k] = w1[0]
        status[k] = st
        for r in range(6):
            for j in range(nc):
                s = 0.0
                for e in range(ne):
                    s += comb[j, e] * E[e, r]
                Y[k, r, j] = s if st == OK else np.nan


def regressor(model, pose, twist: ArrayLike, accel: ArrayLike) -> NDArray[np.float64]:
    """Y with F = Y θ (module docstring) at one state, (6, n_θ), or a batch, (N, 6, n_θ).

    Parameters
    ----------
    model : BondGraphModel
    pose : hexadyn.Pose, single or a batch of N
    twist, accel : (6,) or (N, 6): v = [ω, ṫ] (rad/s, m/s) and v̇ (rad/s², m/s²)

    Raises
    ------
    StateError
        Shapes that do not match or non-finite values.
    SingularityError
        K^L singular at a state (|det K^L| / Π|K^L_i| < 1e-12), naming the sample.
    """
    batch = pose.is_batch
    t = np.ascontiguousarray(np.reshape(pose.position, (-1, 3)), dtype=float)
    Rm = np.ascontiguousarray(np.reshape(pose.rotation, (-1, 3, 3)), dtype=float)
    n = t.shape[0]
    want = (n, 6) if batch else (6,)
    arrays = []
    for name, value in (("twist", twist), ("accel", accel)):
        arr = np.asarray(value, dtype=float)
        if arr.shape != want:
            raise StateError(f"{name} must have shape {want} to match the poses, got {arr.shape}")
        arr = np.ascontiguousarray(arr.reshape(n, 6))
        if not np.all(np.isfinite(arr)):
            k = int(np.flatnonzero(~np.isfinite(arr).all(axis=1))[0])
            raise StateError(f"{name} sample {k} is not finite: {arr[k].tolist()}")
        arrays.append(arr)
    v, a = arrays
    evals, comb = _evaluations(model)
    Y = np.empty((n, 6, comb.shape[0]))
    status = np.zeros(n, dtype=np.int64)
    ws = np.zeros(n)
    regressor_batch(t, Rm, v, a, evals, comb, Y, status, ws)
    bad = np.flatnonzero(status != OK)
    if bad.size:
        k = int(bad[0])
        if status[k] == SINGULAR_KL:
            raise SingularityError(
                f"leg Jacobian K^L is singular at sample {k}: |det K^L| / Π|K^L_i| = "
                f"{ws[k]:.3e} < 1e-12; the regressor is not defined there"
            )
        raise StateError(f"the inverse-dynamics kernel failed at sample {k} (status {status[k]})")
    return Y if batch else Y[0]


@dataclass(frozen=True)
class BaseParameters:
    """The identifiable (base) combinations of θ (:func:`base_parameters`).

    Attributes
    ----------
    names : list of str
        θ's names (:func:`linear_parameter_names`).
    independent : list of str
        The base parameters' leading members: θ_B = θ_indep + K θ_dep.
    dependent : list of str
        Parameters whose columns are combinations of the independent ones (they are
        identifiable only inside θ_B, never alone); ``absent`` columns (Y ≡ 0) among them.
    K : (n_indep, n_dep) ndarray
        Y_dep = Y_indep K on every state, so Y θ = Y_indep θ_B.
    absent : list of str
        Parameters whose column vanishes on every sampled state (they do not enter).
    singular_values : (n_θ,) ndarray
        Of the column-normalised stacked regressor (a rank gap shows how clear-cut it is).
    """

    names: list[str]
    independent: list[str]
    dependent: list[str]
    K: NDArray[np.float64]
    absent: list[str]
    singular_values: NDArray[np.float64]

    def combinations(self) -> list[str]:
        """θ_B as readable sums, e.g. ``"m_u + 1.0·leg1.axial_mass"``."""
        out = []
        for r, name in enumerate(self.independent):
            terms = [name]
            for c, dep in enumerate(self.dependent):
                k = self.K[r, c]
                if abs(k) > 1e-9 * max(1.0, np.abs(self.K).max()):
                    terms.append(f"{k:+.6g}·{dep}")
            out.append(" ".join(terms))
        return out

    def to_base(self, theta: ArrayLike) -> NDArray[np.float64]:
        """θ_B (n_indep,) of θ (n_θ,)."""
        th = dict(zip(self.names, np.asarray(theta, dtype=float), strict=True))
        ind = np.array([th[n] for n in self.independent])
        dep = np.array([th[n] for n in self.dependent])
        return ind + (self.K @ dep if dep.size else 0.0)


def random_states(model, n: int, rng: np.random.Generator, *, amplitude: float = 0.5):
    """n poses inside the strokes near home (a random fraction ``amplitude`` of the distance
    to the stroke ends, by bisection) with random twists and accelerations (rad/s, m/s, and
    per s); (Pose batch, (n, 6), (n, 6))."""
    plat = model.platform
    home = plat.home
    poses, k = [], 0
    while len(poses) < n and k < 200 * n:
        k += 1
        d = rng.normal(size=6) * np.array([0.2, 0.2, 0.2, 0.05, 0.05, 0.05]) * amplitude
        p = Pose.from_angles(home.position + d[3:], d[:3])
        if plat.in_workspace(p):
            poses.append(p)
    if len(poses) < n:
        raise StateError(f"found only {len(poses)} of {n} random poses inside the workspace")
    v = rng.normal(size=(n, 6)) * np.array([0.5, 0.5, 0.5, 0.1, 0.1, 0.1])
    a = rng.normal(size=(n, 6)) * np.array([5.0, 5.0, 5.0, 1.0, 1.0, 1.0])
    return Pose.stack(poses), v, a


def base_parameters(
    model,
    Y: ArrayLike | None = None,
    *,
    n_samples: int = 200,
    seed: int = 0,
    rtol: float = 1e-8,
) -> BaseParameters:
    """The base parameters of θ by QR with column pivoting of a stacked regressor.

    Parameters
    ----------
    model : BondGraphModel
    Y : (N, 6, n_θ) or (6N, n_θ), optional
        The regressors of a run; default: ``n_samples`` random states (:func:`random_states`).
    rtol : a column counts as dependent where its pivot |R_kk| < rtol·|R_00| (columns
        normalised first).
    """
    names = linear_parameter_names(model)
    if Y is None:
        Y = regressor(model, *random_states(model, n_samples, np.random.default_rng(seed)))
    W = np.asarray(Y, dtype=float).reshape(-1, len(names))
    norms = np.linalg.norm(W, axis=0)
    scale = norms.max() if norms.size else 1.0
    absent = [n for n, c in zip(names, norms, strict=True) if c <= 1e-14 * scale]
    Wn = W / np.where(norms > 0, norms, 1.0)
    _, Rq, piv = scipy.linalg.qr(Wn, mode="economic", pivoting=True)
    d = np.abs(np.diag(Rq))
    rank = int(np.sum(d > rtol * d[0])) if d.size else 0
    ind, dep = piv[:rank], piv[rank:]
    Kn = scipy.linalg.solve_triangular(Rq[:rank, :rank], Rq[:rank, rank:]) if dep.size else None
    K = np.zeros((rank, dep.size))
    if Kn is not None:  # undo the column normalisation: Y_dep = Y_ind K
        nr = np.where(norms > 0, norms, 1.0)
        K = Kn * nr[dep][None, :] / nr[ind][:, None]
        K[:, [names[j] in absent for j in dep]] = 0.0
    sv = np.linalg.svd(Wn, compute_uv=False)
    return BaseParameters(
        names=names,
        independent=[names[j] for j in ind],
        dependent=[names[j] for j in dep],
        K=K,
        absent=absent,
        singular_values=sv,
    )
