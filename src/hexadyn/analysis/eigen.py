"""Eigen-analysis of the platform at rest at one pose (docs/model.md §11; [Y12] §2.3.4).

Two linear models of the voltage-driven platform at rest at a pose:

``Φ`` (12 × 12, the papers' state matrix, [Y08] eq. (47) = [Y12] eq. (52))
    over [ω, ṫ, i] with the **pose frozen** (``model.state_matrix``,
    :func:`hexadyn.dynamics.linearize.state_matrix`). At rest the gyristor vanishes and Φ
    is the Jacobian of the velocity–current dynamics; its eigenvalues are what the papers'
    Table 1 lists.

the full linearisation (18 × 18)
    over [δt, δφ, ω, ṫ, i] with R = exp([δφ]×) R₀ at the holding equilibrium (rest, holding
    currents, constant holding voltages; ``model.linearize``,
    :func:`hexadyn.dynamics.linearize.holding_linearizations`). Its velocity rows along the pose are
    −Ĩ⁻¹ H_U, H_U = ∇²(V_grav − Σ_i Kt i_i L_i) (at the equilibrium the generalised force
    is −∇U and vanishes, so ∂Q/∂pose = −H_U exactly): :func:`potential_hessian`.

**Honesty.** Φ is stable because the pose is frozen in it. The full system at constant
voltage is a saddle: six compressed legs under constant force buckle, and back-EMF only
damps the motion (docs/model.md §11.3, §13 item 17). Every summary this module prints says
so.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.analysis.operating_point import linearize
from hexadyn.dynamics.linearize import holding_linearizations, state_matrices
from hexadyn.errors import HexadynError, KinematicsError, ParameterError
from hexadyn.pose import Pose
from hexadyn.simulation.derived_problem import uses_derived
from hexadyn.simulation.hold import hold_state

__all__ = [
    "DIRECTIONS",
    "EigenAnalysis",
    "eigen_analysis",
    "electrical_mask",
    "full_matrices",
    "holding_linearization",
    "potential_hessian",
    "stability_statement",
]

#: eigenvalues below this fraction of the largest |λ| are zeros (round-off): clean_real
ZERO_RTOL = 1e-10

#: pose directions in the order mode shapes are reported
DIRECTIONS: tuple[str, ...] = ("x", "y", "z", "rx", "ry", "rz")

# --------------------------------------------------------------------------- model access


def platform_of(model: Any):
    """The model's platform (a ParameterError for an object that is not a dynamic model)."""
    plat = getattr(model, "platform", None)
    if plat is None:
        raise ParameterError(
            f"expected a dynamic model with a .platform (e.g. hd.BondGraphModel), "
            f"got {type(model).__name__}"
        )
    return plat


def params_of(model: Any):
    """The model's parameters (a ParameterError for an object that is not a dynamic model)."""
    p = getattr(model, "params", None)
    if p is None:
        raise ParameterError(
            f"expected a dynamic model such as hd.BondGraphModel, got {type(model).__name__} "
            "(no .params)"
        )
    return p


_POSES_EXPECTED = (
    "a hexadyn.Pose (single or batched), a list of Pose objects, or positions (3,) / (N, 3) "
    "in metres"
)


def _is_pose(p: Any) -> bool:
    return isinstance(p, Pose) or (hasattr(p, "position") and hasattr(p, "rotation"))


def as_pose(pose: Pose | ArrayLike | list[Pose]) -> Pose:
    """A :class:`~hexadyn.Pose` from a pose, a list (or tuple) of poses (batched in order),
    or positions (3,) / (N, 3), m (R = E)."""
    if isinstance(pose, Pose):
        return pose
    if _is_pose(pose):  # a Pose of a module copy
        return Pose(pose.position, pose.rotation)
    if isinstance(pose, list | tuple) and pose and any(_is_pose(p) for p in pose):
        if not all(_is_pose(p) for p in pose):
            k = next(k for k, p in enumerate(pose) if not _is_pose(p))
            raise KinematicsError(
                f"entry {k} of the pose list is a {type(pose[k]).__name__}, not a Pose; "
                f"expected {_POSES_EXPECTED}"
            )
        batches = [as_batch(as_pose(p)) for p in pose]
        return Pose(
            np.concatenate([b.position for b in batches]),
            np.concatenate([b.rotation for b in batches]),
        )
    try:
        a = np.asarray(pose, dtype=float)
    except (TypeError, ValueError) as exc:
        raise KinematicsError(f"expected {_POSES_EXPECTED}, got {type(pose).__name__}") from exc
    if a.shape[-1:] != (3,):
        raise KinematicsError(f"expected {_POSES_EXPECTED}, got shape {a.shape}")
    return Pose.identity(a)


def as_batch(pose: Pose) -> Pose:
    """The pose as a batch (a single pose becomes a batch of one)."""
    return pose if pose.is_batch else Pose(pose.position[None], pose.rotation[None])


def holding_linearization(
    model: Any, pose: Pose
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """(A (18, 18), B (18, 6), holding currents (6,) A) of the full linearisation at the
    holding equilibrium of one pose: rest, holding currents, constant holding voltages
    (:func:`hexadyn.dynamics.linearize.holding_linearizations`). For another actuator
    (docs/actuators.md): A (n − 1, n − 1), B (n − 1, 6) at
    :func:`~hexadyn.simulation.hold.hold_state` and its actuator states
    (n − 13,) in place of the currents."""
    if uses_derived(model, "voltage"):
        x, u = hold_state(model, pose)
        A, B = linearize(model, x, u)
        return A, B, x[13:]
    return holding_linearizations(model, pose)


def _derived_batch(model: Any, poses: Pose, offset: int) -> NDArray[np.float64]:
    """A (N, n − 1, n − 1) at the equilibrium of each pose of a batch (derived model)."""
    out = []
    for k in range(len(poses)):
        try:
            out.append(holding_linearization(model, poses[k])[0])
        except HexadynError as exc:
            raise type(exc)(f"pose {offset + k} of the batch: {exc}") from exc
    return np.array(out)


def phi_matrices(model: Any, poses: Pose, *, offset: int = 0) -> NDArray[np.float64]:
    """Φ (N, m, m) (or (m, m) for one pose) at rest with the pose frozen: the papers'
    (12, 12) over [ω, ṫ, i] (:func:`hexadyn.dynamics.linearize.state_matrices`); for
    another actuator the velocity and actuator block of the full linearisation at the
    equilibrium (m = n − 7: [ω, ṫ, the actuator states]), which is Φ for the linear motor."""
    if not uses_derived(model, "voltage"):
        return state_matrices(model, poses, offset=offset)
    A = _derived_batch(model, as_batch(poses), offset)[:, 6:, 6:]
    return A if poses.is_batch else A[0]


def full_matrices(
    model: Any, poses: Pose | ArrayLike, *, offset: int = 0
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The full linearisation (A, B) at the holding equilibrium: A (N, 18, 18) (or (18, 18)
    for a single pose), B (18, 6).

    States [δt (m), δφ (rad), ω (rad/s), ṫ (m/s), i (A)], R = exp([δφ]×) R₀
    (docs/model.md §11.2); inputs the six voltage deviations, V. ``offset`` is added to the
    pose index in error messages (for a chunk of a larger batch).
    """
    pose = as_pose(poses)
    if uses_derived(model, "voltage"):
        A = _derived_batch(model, as_batch(pose), offset)
        B = holding_linearization(model, as_batch(pose)[0])[1]
        return (A if pose.is_batch else A[0]), B
    A, B, _ = holding_linearizations(model, pose, offset=offset)
    return A, B


def potential_hessian(model: Any, poses: Pose | ArrayLike) -> NDArray[np.float64]:
    """Hessian (N, 6, 6) or (6, 6) of U = V_grav − Σ_i F_i L_i at the holding forces.

    Coordinates ξ = [δφ, δt] (rotation vector in the base frame, rad; translation, m), so the
    blocks are N·m/rad, N/rad = N·m/m and N/m. Negative eigenvalues are directions in which
    the platform under constant leg forces is pushed away from the pose (docs/model.md
    §11.3: −52 N/m ×2 lateral, −7.8 N/m heave, −0.72 N·m/rad yaw, +0.11 N·m/rad tilt at
    home, `yildiz2012`). Read off the full linearisation: H_U = −Ĩ ∂v̇/∂ξ.
    """
    pose = as_pose(poses)
    A, _, _ = holding_linearizations(model, pose)
    G = np.concatenate([A[..., 6:12, 3:6], A[..., 6:12, 0:3]], axis=-1)  # ∂v̇/∂[δφ, δt]
    return -np.asarray(model.virtual_inertia(pose), dtype=float) @ G


# --------------------------------------------------------------------------- classification


def sort_eigenvalues(ev: NDArray) -> tuple[NDArray, NDArray]:
    """(sorted, index): (..., n) eigenvalues by descending real part (least stable first),
    then by imaginary part."""
    # lexsort on the last axis: primary key −Re, secondary Im; round to merge 1e-12 noise
    key_re = -np.round(ev.real, 9)
    idx = np.lexsort((ev.imag, key_re), axis=-1)
    return np.take_along_axis(ev, idx, axis=-1), idx


def electrical_mask(ev: NDArray) -> NDArray[np.bool_]:
    """(..., m) bool: the m − 6 eigenvalues of largest magnitude form the electrical cluster
    (the actuator cluster of another actuator; m = 12 for the papers' Φ)."""
    order = np.argsort(np.abs(ev), axis=-1)
    mask = np.zeros(ev.shape, dtype=bool)
    np.put_along_axis(mask, order[..., 6:], True, axis=-1)
    return mask


def clean_real(ev: NDArray, rtol: float = 1e-9) -> NDArray[np.complex128]:
    """Set imaginary parts below rtol·|λ| to zero (round-off of real eigenvalues), and
    eigenvalues below 1e-10 of the largest |λ| (along the last axis) to zero (round-off of
    a zero eigenvalue: a conserved quantity, such as a closed valve's oil volumes)."""
    ev = np.array(ev, dtype=complex)
    tiny = np.abs(ev.imag) <= rtol * np.maximum(np.abs(ev), 1e-300)
    ev.imag[tiny] = 0.0
    if ev.ndim:
        ev[np.abs(ev) <= ZERO_RTOL * np.abs(ev).max(axis=-1, keepdims=True)] = 0.0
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


def format_eigenvalue(ev: complex, digits: int = 2) -> str:
    """``+a.bc`` or ``+a.bc+d.efj`` (signed, ``digits`` decimals)."""
    ev = complex(ev)
    if ev.imag == 0:
        return f"{ev.real:+.{digits}f}"
    return f"{ev.real:+.{digits}f}{ev.imag:+.{digits}f}j"


def _fmt_fixed(values: ArrayLike, digits: int) -> str:
    """``a, b, c`` with ``digits`` decimals; a value that rounds to zero prints unsigned."""
    return ", ".join(f"{round(float(v), digits) + 0.0:.{digits}f}" for v in np.ravel(values))


# --------------------------------------------------------------------------- single pose


@dataclass(frozen=True, eq=False)
class EigenAnalysis:
    """Eigen-analysis of the platform at rest at one pose (holding voltages applied).

    Eigenvalues are in s⁻¹ and sorted by descending real part (least stable first).

    Attributes
    ----------
    pose : Pose
    phi : (12, 12) ndarray
        The papers' state matrix Φ over [ω, ṫ, i] (pose frozen), docs/model.md §11.1.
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
        For another actuator (docs/actuators.md): its states at the equilibrium (n − 13,),
        ``model.state_names[13:]`` (currents A, pressures Pa, spring forces N, ...).
    holding_voltages : (6,) ndarray, V
        For another actuator: its holding inputs (V, valve commands, N).
    mode_length : float
        Length (m) that converts rotations into displacements in the mode shapes: the rms
        distance of the platform joints from the COM.
    ra_over_la : float
        Ra/La, s⁻¹ (the electrical cluster sits near −Ra/La); NaN for an actuator without
        a motor.
    actuator : str
        The actuator's kind ("linear-dc", "ballscrew", "hydraulic", "compliance", "force").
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
    actuator: str = "linear-dc"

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
            f"Φ ({_size(self.phi)}, pose frozen), mechanical cluster:",
        ]
        for ev, lab in zip(self.mechanical_eigenvalues, self.mode_labels, strict=True):
            lines.append(f"  {format_eigenvalue(ev):>18}  {lab}")
        cluster = (
            f"Φ electrical cluster (−Ra/La = {-self.ra_over_la:.2f}): "
            if np.isfinite(self.ra_over_la)
            else "Φ actuator cluster: "
        )
        lines.append(cluster + " ".join(format_eigenvalue(e) for e in self.electrical_eigenvalues))
        lines.append(f"full linearisation ({_size(self.full)}), pose modes with Re λ > −1 s⁻¹:")
        for ev, lab in zip(self.full_eigenvalues, self.full_mode_labels, strict=True):
            if ev.real > -1.0:
                lines.append(f"  {format_eigenvalue(ev):>18}  {lab}")
        lines.append(self.statement())
        return "\n".join(lines)


def _mode_length(model: Any) -> float:
    p = platform_of(model).platform_points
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
    pose = as_pose(pose)
    if pose.is_batch:
        raise KinematicsError("eigen_analysis takes one pose; use stability_scan for a batch")
    p = params_of(model)
    ell = _mode_length(model)
    A, _, i0 = holding_linearization(model, pose)
    if uses_derived(model, "voltage"):
        phi, (_, u0), ra_la = A[6:, 6:], hold_state(model, pose), _ra_over_la(model.actuator)
    else:
        phi, u0, ra_la = np.asarray(model.state_matrix(pose), dtype=float), p.Ra * i0, p.Ra / p.La
    for nm, M in (("Φ", phi), ("full linearisation", A)):
        if not np.all(np.isfinite(M)):
            raise KinematicsError(f"{nm} has non-finite entries at this pose")
    ev, vec = np.linalg.eig(phi)
    ev, idx = sort_eigenvalues(clean_real(ev))
    vec = vec[:, idx]
    elec = electrical_mask(ev)
    shapes = []
    for k in np.flatnonzero(~elec):
        v = vec[:6, k]  # [ω, ṫ]
        shapes.append(_shape(np.r_[v[3:], v[:3]], ell))
    shapes = np.array(shapes)
    fev, fvec = np.linalg.eig(A)
    fev, fidx = sort_eigenvalues(clean_real(fev))
    fvec = fvec[:, fidx]
    fshapes = np.array([_shape(fvec[:6, k], ell) for k in range(fev.size)])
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
        holding_voltages=u0,
        mode_length=ell,
        ra_over_la=ra_la,
        actuator=getattr(model.actuator, "kind", "linear-dc"),
    )


def _size(M: NDArray) -> str:
    return f"{M.shape[-1]}×{M.shape[-1]}"


def _marginal(ev: NDArray) -> str:
    """', marginal: k zero eigenvalues (conserved quantities), the rest Re λ < 0.'"""
    k = int(np.sum(ev == 0.0))
    rest = "the rest Re λ < 0" if np.all(ev[ev != 0.0].real < 0) else "others Re λ ≥ 0"
    return f", marginal: {k} zero eigenvalue(s) (conserved quantities), {rest}."


def _held(res: Any) -> str:
    """What is held constant: the holding voltages, or the actuator's inputs."""
    kind = getattr(res, "actuator", None)
    if kind is None:  # a scan: its model's actuator
        kind = getattr(getattr(res, "model", None), "actuator", None)
        kind = getattr(kind, "kind", "linear-dc")
    return "constant holding voltages" if kind == "linear-dc" else "constant holding inputs"


def _ra_over_la(act: Any) -> float:
    """Ra/La (s⁻¹) of the motor of an actuator (behind a compliance too); NaN for none."""
    act = getattr(act, "actuator", None) or act
    return act.Ra / act.La if hasattr(act, "La") else float("nan")


def stability_statement(res: Any) -> str:
    """The honest statement about stability of an :class:`EigenAnalysis` or a
    :class:`~hexadyn.analysis.scan.StabilityScan` (docs/model.md §11.3, §13 item 17).

    The papers call the mechanism stable because Φ's eigenvalues are negative; Φ freezes the
    pose. The statement reports Φ and the full linearisation side by side.
    """
    if np.ndim(res.phi_eigenvalues) == 2:  # a scan (duck-typed: module copies in tests)
        n = len(res)
        ns = int(np.sum(res.stable))
        s = (
            f"Φ ({_size(res.phi_eigenvalues)}, pose frozen, the papers' state matrix): stable "
            f"at {ns} of {n} poses "
            f"(largest real part {res.max_real_part.max():+.3f} s⁻¹)."
        )
        if res.full_eigenvalues is None:
            return s + " The full linearisation was not computed (full=False)."
        nz = int(np.sum(res.max_real_part == 0.0))
        if nz:
            s = s[:-1] + f"; marginal (zero eigenvalues: conserved quantities) at {nz}."
        fz = int(np.sum(res.full_max_real_part == 0.0))
        nu = int(np.sum(~res.open_loop_stable)) - fz
        s += (
            f" Full linearisation ({_size(res.full_eigenvalues)}, pose free, {_held(res)}): "
            "unstable at "
            f"{nu} of {n} poses (largest real part {res.full_max_real_part.max():+.3f} s⁻¹)."
        )
        if fz:
            s = s[:-1] + f"; marginal (zero eigenvalues: conserved quantities) at {fz}."
        if nu and ns == n:
            s += (
                " Φ is stable because the pose is frozen; the full system at constant voltage "
                "is a saddle (open-loop unstable) there."
            )
        return s
    phi_part = (
        f"Φ ({_size(res.phi_eigenvalues)}, pose frozen, the papers' state matrix) is "
        f"{'stable' if res.stable else 'NOT stable'}: largest real part "
        f"{res.max_real_part:+.3f} s⁻¹."
    )
    if not res.stable and res.max_real_part == 0.0:
        phi_part = phi_part[:-1] + _marginal(res.phi_eigenvalues)
    if not res.open_loop_stable and res.full_max_real_part == 0.0:  # marginal, not a saddle
        return (
            f"{phi_part} The full linearisation ({_size(res.full)}, pose free, {_held(res)}) is "
            f"NOT asymptotically stable: largest real part +0.000 s⁻¹"
            f"{_marginal(res.full_eigenvalues)}"
        )
    if res.open_loop_stable:
        return (
            phi_part + f" The full linearisation ({_size(res.full)}, pose free, {_held(res)}) "
            f"is stable too: largest real part {res.full_max_real_part:+.3f} s⁻¹."
        )
    um = res.unstable_modes
    modes = ", ".join(f"{format_eigenvalue(ev)} ({lab})" for ev, lab in um)
    verdict = (
        "Φ is stable because the pose is frozen; the full system at constant voltage is a saddle."
        if res.stable
        else "Both are unstable."
    )
    return (
        f"{phi_part} The full linearisation ({_size(res.full)}, pose free, {_held(res)}) is "
        f"NOT stable: {len(um)} eigenvalue(s) with Re λ ≥ 0: {modes} s⁻¹. {verdict}"
    )
