"""Cartesian stiffness, compliance and the natural frequencies of a platform on elastic legs
(docs/design.md §1).

K (6, 6) over the model's twist coordinates [ω; ṫ] (ω in the base frame; rows and columns
in N·m/rad, N/rad, N/m): the Hessian of the potential of six axial springs (and, if given,
bending springs at the joints) plus gravity, at a pose that is a static equilibrium under
the pose's static leg forces (:func:`hexadyn.design.kernels.stiffness_kernel`). The natural
frequencies solve K φ = ω² M φ with M the generalised inertia of the platform and its
payload on massless legs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from hexadyn.design import mechanism as mech
from hexadyn.design.kernels import STIFF_OK, stiffness_kernel
from hexadyn.errors import ParameterError, SingularityError, WorkspaceError
from hexadyn.kinematics.ik import leg_arrays
from hexadyn.legs import UPSLegs
from hexadyn.pose import Pose

#: names of the twist coordinates, in order, with their units
TWIST_LABELS = ("omega_x", "omega_y", "omega_z", "t_x", "t_y", "t_z")
TWIST_UNITS = ("rad", "rad", "rad", "m", "m", "m")


def _per_leg(name: str, value: ArrayLike, unit: str, *, positive: bool) -> NDArray[np.float64]:
    a = (
        np.broadcast_to(np.asarray(value, dtype=float), (6,)).copy()
        if np.ndim(value) == 0
        else (np.asarray(value, dtype=float))
    )
    if a.shape != (6,):
        raise ParameterError(f"{name} must be a number or six numbers ({unit}), got {a.shape}")
    for i, v in enumerate(a):
        if not np.isfinite(v) or (v <= 0 if positive else v < 0):
            bound = "> 0" if positive else ">= 0"
            raise ParameterError(f"{name} of leg {i + 1} = {v} {unit} must be finite and {bound}")
    return a


@dataclass(frozen=True, eq=False)
class StiffnessResult:
    """The stiffness analysis at one pose.

    Attributes
    ----------
    pose : Pose
    matrix : (6, 6) Cartesian stiffness K on [ω; ṫ]: N·m/rad (ω–ω), N/rad = N·m/m (cross),
        N/m (ṫ–ṫ); symmetric
    leg_stiffness : (6,) N/m
    leg_forces : (6,) N, the static leg forces of the load-dependent term (zeros without
        ``preload``)
    mass_matrix : (6, 6) generalised inertia of the platform and payload on [ω; ṫ]
        (kg·m², kg·m, kg)
    eigenvalues : (6,) ω² (rad²/s²) of K φ = ω² M φ, ascending
    mode_shapes : (6, 6) columns φ_j (M-orthonormal), [rad; m] per √(kg) unit
    preload : bool
    """

    pose: Pose
    matrix: NDArray[np.float64]
    leg_stiffness: NDArray[np.float64]
    leg_forces: NDArray[np.float64]
    mass_matrix: NDArray[np.float64]
    eigenvalues: NDArray[np.float64]
    mode_shapes: NDArray[np.float64]
    preload: bool

    @property
    def compliance(self) -> NDArray[np.float64]:
        """C = K⁻¹ (6, 6): rad/(N·m), m/N (SingularityError where K is singular)."""
        try:
            return np.linalg.inv(self.matrix)
        except np.linalg.LinAlgError as exc:
            raise SingularityError("the stiffness matrix is singular: no compliance") from exc

    @property
    def natural_frequencies(self) -> NDArray[np.float64]:
        """The six natural frequencies f_j = √λ_j / (2π), Hz, ascending.

        Raises
        ------
        SingularityError
            An eigenvalue λ ≤ 0: the loaded platform is not stable on its springs (the
            load-dependent term outweighs the axial stiffness).
        """
        lam = self.eigenvalues
        if lam[0] <= 0:
            raise SingularityError(
                f"the lowest stiffness eigenvalue ω² = {lam[0]:.6g} rad²/s² is <= 0: the loaded "
                "platform is unstable on these springs (raise leg_stiffness)"
            )
        return np.sqrt(lam) / (2 * np.pi)

    def to_pandas(self):
        """One row per mode: ``mode``, ``frequency_Hz``, ``eigenvalue_rad2_per_s2`` and the
        mode shape components ``omega_x_rad`` … ``t_z_m`` (each mode scaled to a largest
        component of magnitude 1)."""
        import pandas as pd

        lam = self.eigenvalues
        f = np.where(lam > 0, np.sqrt(np.abs(lam)) / (2 * np.pi), -np.inf)
        phi = self.mode_shapes / np.abs(self.mode_shapes).max(axis=0)
        data = {"mode": np.arange(1, 7), "frequency_Hz": f, "eigenvalue_rad2_per_s2": lam}
        for k, (name, unit) in enumerate(zip(TWIST_LABELS, TWIST_UNITS, strict=True)):
            data[f"{name}_{unit}"] = phi[k]
        return pd.DataFrame(data)

    def plot(self, *, fig=None):
        """Two panels: the natural frequencies (Hz) and the mode shapes (each
        normalised to its largest component), with the stiffness diagonal in the title."""
        import matplotlib.pyplot as plt

        fig = fig or plt.figure(figsize=(10, 4.2), layout="constrained")
        ax1, ax2 = fig.subplots(1, 2, width_ratios=(1, 1.4))
        f = self.natural_frequencies
        ax1.bar(np.arange(1, 7), f, color="tab:blue")
        ax1.set_ylim(0, 1.15 * f[-1])
        ax1.set_xlabel("mode")
        ax1.set_ylabel("natural frequency (Hz)")
        for j, v in enumerate(f):
            ax1.annotate(f"{v:.3g}", (j + 1, v), ha="center", va="bottom", fontsize=8)
        ax1.set_title("platform on spring legs" + (" (preloaded)" if self.preload else ""))
        phi = self.mode_shapes / np.abs(self.mode_shapes).max(axis=0)
        im = ax2.imshow(phi, cmap="RdBu_r", vmin=-1, vmax=1, aspect="auto")
        ax2.set_xticks(range(6), [f"{j + 1}\n{v:.3g} Hz" for j, v in enumerate(f)], fontsize=8)
        ax2.set_yticks(range(6), ["ω_x", "ω_y", "ω_z", "t_x", "t_y", "t_z"])
        ax2.set_title("mode shapes (largest component = 1)")
        fig.colorbar(im, ax=ax2, label="component (normalised)")
        return fig


def stiffness(
    model: Any,
    pose: Pose | None = None,
    leg_stiffness: ArrayLike = 1e7,
    preload: bool = True,
    *,
    joint_stiffness: tuple[ArrayLike, ArrayLike] | None = None,
    payload: Any = None,
) -> StiffnessResult:
    """Cartesian stiffness and natural frequencies of the platform on spring legs.

    Parameters
    ----------
    model : BondGraphModel or OrthogonalModel
    pose : Pose, optional
        Default: the platform's home pose.
    leg_stiffness : float or (6,), N/m
        Axial stiffness k_i of each leg (actuator, drive and rod in series).
    preload : bool
        Add the load-dependent (geometric) term −Σ F_i H_i + H_grav of the static leg forces
        F that hold the platform and payload against gravity at ``pose`` (legs massless).
    joint_stiffness : (base, platform), each float or (6,), N·m/rad, optional
        Isotropic bending stiffness of the base and platform joints, at rest at ``pose``
        (UPS legs only).
    payload : float or hexadyn.Payload, optional
        A mass (kg) added to the platform body at its COM, or a rigid payload where the model
        takes one (:func:`hexadyn.design.mechanism.with_payload`).

    Returns
    -------
    StiffnessResult

    Raises
    ------
    ParameterError
        A stiffness ≤ 0 (axial) or < 0 (joints), joint stiffness on PSS legs.
    WorkspaceError
        A leg cannot reach its joint at ``pose``.
    """
    model = mech.check_model(model)
    plat = model.platform
    pose = mech.single_pose(plat.home if pose is None else pose)
    k = _per_leg("leg_stiffness", leg_stiffness, "N/m", positive=True)
    kb = kp = np.zeros(6)
    if joint_stiffness is not None:
        if not isinstance(plat.legs, UPSLegs):
            raise ParameterError(
                "joint_stiffness is modelled for UPS legs (the leg angular-velocity Jacobian "
                f"K^θ); platform {plat.name!r} has {plat.legs.kind} legs"
            )
        if len(joint_stiffness) != 2:
            raise ParameterError("joint_stiffness must be (base, platform), N·m/rad")
        kb = _per_leg("base joint stiffness", joint_stiffness[0], "N·m/rad", positive=False)
        kp = _per_leg("platform joint stiffness", joint_stiffness[1], "N·m/rad", positive=False)
    loaded = mech.spring_leg_model(model, payload)
    F = mech.holding_forces(loaded, pose) if preload else np.zeros(6)
    mass, com = mech.rigid_body(loaded)
    weight = mass * mech.gravity_vector(loaded) if preload else np.zeros(3)
    kind, e, c = leg_arrays(plat.legs)
    Kmat = np.empty((6, 6))
    st = stiffness_kernel(
        kind,
        np.array(plat.base_points, dtype=float),
        np.array(plat.platform_points, dtype=float),
        e,
        c,
        np.ascontiguousarray(pose.position, dtype=float),
        np.ascontiguousarray(pose.rotation, dtype=float),
        k,
        kb,
        kp,
        F,
        weight,
        com,
        Kmat,
    )
    if st != STIFF_OK:
        raise WorkspaceError("pose outside the workspace: a leg cannot reach its joint")
    M = mech.mass_matrix(loaded, pose)
    lam, phi = scipy.linalg.eigh(Kmat, M)
    return StiffnessResult(pose, Kmat, k, F, M, lam, phi, bool(preload))
