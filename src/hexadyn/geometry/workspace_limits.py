"""The workspace limits of a :class:`~hexadyn.geometry.platform.Platform` at a pose: strokes,
joint angles, reach (:class:`Violation`, ``violations``, ``check_pose``, ``in_workspace``,
``workspace_grid``) and the conditioning of K^L (``singularity``, ``check_singularity``).
The tests themselves are the kernels of :mod:`hexadyn.kinematics.workspace`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.errors import KinematicsError, SingularityError, WorkspaceError
from hexadyn.kinematics import ik as kin
from hexadyn.kinematics import workspace as ws
from hexadyn.pose import Pose
from hexadyn.rotations import matrix_from_angles

__all__ = ["Violation", "WorkspaceLimitsMixin"]


@dataclass(frozen=True)
class Violation:
    """One broken workspace limit: which leg, which limit, the value and the bound."""

    leg: int  # 1-based leg number
    kind: str  # "stroke_min", "stroke_max", "unreachable", "base_joint", "platform_joint"
    value: float
    limit: float

    def __str__(self) -> str:
        unit = "rad" if self.kind.endswith("joint") else "m"
        if self.kind == "unreachable":
            return f"leg {self.leg} cannot reach its platform joint"
        # 6 digits, or as many as it takes to tell the value from the limit (a round-off
        # crossing must not read "0.35 m < stroke minimum 0.35 m")
        digits = 6
        while digits < 17 and f"{self.value:.{digits}g}" == f"{self.limit:.{digits}g}":
            digits += 1
        v, lim = f"{self.value:.{digits}g}", f"{self.limit:.6g}"
        if self.kind == "stroke_min":
            return f"leg {self.leg} coordinate {v} m < stroke minimum {lim} m"
        if self.kind == "stroke_max":
            return f"leg {self.leg} coordinate {v} m > stroke maximum {lim} m"
        name = "base" if self.kind == "base_joint" else "platform"
        return f"leg {self.leg} {name} joint angle {v} {unit} > limit {lim} {unit}"


class WorkspaceLimitsMixin:
    """The workspace-limit methods of a Platform (mixed into it; it provides ``legs``,
    ``base_points``, ``platform_points``, ``stroke``, ``joint_limits``, ``base_axes``,
    ``platform_axes`` and ``jacobian``)."""

    def violations(self, pose: Pose, *, _state: kin.LegState | None = None) -> list[Violation]:
        """Every stroke and joint-angle limit broken at a single pose (a coordinate within
        :data:`~hexadyn.kinematics.workspace.STROKE_ROUNDOFF` of a stroke limit is on it)."""
        if pose.is_batch:
            raise KinematicsError(
                "violations() takes a single pose; use in_workspace() for batches"
            )
        st = (
            _state
            if _state is not None
            else kin.leg_state(
                self.legs, self.base_points, self.platform_points, pose.position, pose.rotation
            )
        )
        out: list[Violation] = []
        for i in range(6):
            if not st.reachable[i]:
                out.append(Violation(i + 1, "unreachable", np.nan, np.nan))
        if self.stroke is not None:  # inclusive up to ws.STROKE_ROUNDOFF
            below, above = ws.outside_stroke(st.coordinates, self.stroke)
            for i in range(6):
                c = float(st.coordinates[i])
                if below[i]:
                    out.append(Violation(i + 1, "stroke_min", c, float(self.stroke[i, 0])))
                elif above[i]:
                    out.append(Violation(i + 1, "stroke_max", c, float(self.stroke[i, 1])))
        if self.joint_limits is not None:
            ab, ap = self._joint_angles(st, pose.rotation)
            for i in range(6):
                if ab[i] > self.joint_limits[0]:
                    out.append(
                        Violation(i + 1, "base_joint", float(ab[i]), float(self.joint_limits[0]))
                    )
                if ap[i] > self.joint_limits[1]:
                    out.append(
                        Violation(
                            i + 1, "platform_joint", float(ap[i]), float(self.joint_limits[1])
                        )
                    )
        return out

    def _joint_angles(self, st: kin.LegState, R: NDArray) -> tuple[NDArray, NDArray]:
        return ws.joint_angles(st.unit_vectors, R, self.base_axes, self.platform_axes)

    def check_pose(self, pose: Pose, *, _state: kin.LegState | None = None) -> None:
        """Raise :class:`WorkspaceError` naming the first broken limit (every pose of a batch)."""
        poses = pose if pose.is_batch else [pose]
        for k, ps in enumerate(poses):
            st = None if pose.is_batch else _state
            v = self.violations(ps, _state=st)
            if v:
                where = f"pose {k} of the batch: " if pose.is_batch else ""
                raise WorkspaceError(f"pose outside the workspace: {where}{v[0]}")

    def in_workspace(self, pose: Pose) -> NDArray[np.bool_]:
        """Boolean mask (N,) (or scalar) of poses inside strokes, joint limits and reach."""
        st = kin.leg_state(
            self.legs, self.base_points, self.platform_points, pose.position, pose.rotation
        )
        angles = None
        if self.joint_limits is not None:
            angles = self._joint_angles(st, pose.rotation)
        return ws.within_limits(
            st.coordinates, st.reachable, self.stroke, angles, self.joint_limits
        )

    def workspace_grid(
        self,
        x: ArrayLike,
        y: ArrayLike,
        z: ArrayLike,
        gamma: ArrayLike = (0.0,),
        theta: ArrayLike = (0.0,),
        upsilon: ArrayLike = (0.0,),
        *,
        convention: str = "xyz",
    ) -> tuple[Pose, NDArray[np.bool_]]:
        """Sample a grid of positions (m) and angles (rad); return (all poses, reachable mask)."""
        axes = [np.atleast_1d(np.asarray(v, dtype=float)) for v in (x, y, z, gamma, theta, upsilon)]
        mesh = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 6)
        poses = Pose(mesh[:, :3], matrix_from_angles(mesh[:, 3:], convention))
        return poses, self.in_workspace(poses)

    def singularity(self, pose: Pose) -> tuple[NDArray, NDArray]:
        """(condition number, smallest singular value) of K^L at the pose(s)."""
        return ws.singularity_measures(self.jacobian(pose))

    def is_near_singular(
        self, pose: Pose, threshold: float = ws.SINGULAR_CONDITION
    ) -> NDArray[np.bool_]:
        """True where cond(K^L) exceeds ``threshold`` (default 1e6)."""
        return self.singularity(pose)[0] > threshold

    def check_singularity(self, pose: Pose, threshold: float = ws.SINGULAR_CONDITION) -> None:
        """Raise :class:`SingularityError` if cond(K^L) > threshold at a single pose."""
        cond, smin = self.singularity(pose)
        if not cond <= threshold:
            raise SingularityError(
                f"near-singular configuration: cond(K^L) = {cond:.3e} > {threshold:.1e} "
                f"(smallest singular value {smin:.3e})"
            )
