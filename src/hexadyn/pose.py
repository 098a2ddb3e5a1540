"""The platform pose: position t (m) and orientation R (platform → base).

::

        z_B (up)                      the platform frame {P} sits at the platform COM;
         ^     z_P                    R maps {P} vectors into the base frame {B}:
         |    ^                           q_i = R p_i,  joint i at t + q_i  ([Y08] eq. 4)
         |   /  {P} ── p_i
         |  / t
         | /
        {B} ──────> x_B                gravity is −g e_z in {B}

A :class:`Pose` is either single (``position`` (3,), ``rotation`` (3, 3)) or batched
(``position`` (N, 3), ``rotation`` (N, 3, 3)); kinematics then returns a leading axis N.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from hexadyn.errors import KinematicsError
from hexadyn.rotations import (
    angles_from_matrix,
    matrix_from_angles,
    matrix_from_quat_wxyz,
    quat_wxyz_from_matrix,
)


def _floats(name: str, value: ArrayLike) -> NDArray[np.float64]:
    """``value`` as a float array, else :class:`KinematicsError` naming ``name``."""
    try:
        return np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        text = repr(value)
        text = text if len(text) <= 80 else text[:77] + "..."
        raise KinematicsError(f"{name} must be numeric, got {text}") from exc


@dataclass(frozen=True, eq=False)
class Pose:
    """Position (m) and rotation matrix (platform → base), single or batched.

    Build with :meth:`from_angles`, :meth:`from_matrix`, :meth:`from_quaternion`,
    :meth:`from_rotation` or :meth:`identity`; the arrays are read-only.

    Examples
    --------
    >>> pose = Pose.from_angles([0.0, 0.0, 0.4], [0.0, 0.0, 0.1])
    >>> pose.position
    array([0. , 0. , 0.4])
    >>> np.allclose(pose.angles(), [0.0, 0.0, 0.1])
    True
    """

    position: NDArray[np.float64]
    rotation: NDArray[np.float64]

    def __post_init__(self) -> None:
        t = _floats("position", self.position)
        R = _floats("rotation", self.rotation)
        if t.shape[-1:] != (3,) or t.ndim > 2:
            raise KinematicsError(f"position must have shape (3,) or (N, 3), got {t.shape}")
        if R.shape[-2:] != (3, 3) or R.ndim != t.ndim + 1 or R.shape[:-2] != t.shape[:-1]:
            raise KinematicsError(
                f"rotation shape {R.shape} does not match position shape {t.shape}"
            )
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(R))):
            raise KinematicsError("pose must be finite (position or rotation has NaN/inf)")
        err = np.abs(np.swapaxes(R, -1, -2) @ R - np.eye(3)).max() if R.size else 0.0
        if err > 1e-6 or np.any(np.linalg.det(R) < 0):
            raise KinematicsError(
                f"rotation is not a proper rotation matrix (|RᵀR − E| = {err:.2e} > 1e-6)"
            )
        t.setflags(write=False)
        R.setflags(write=False)
        object.__setattr__(self, "position", t)
        object.__setattr__(self, "rotation", R)

    # ----------------------------------------------------------------- builders
    @classmethod
    def from_angles(
        cls,
        position: ArrayLike,
        angles: ArrayLike,
        convention: str = "xyz",
        *,
        degrees: bool = False,
    ) -> Pose:
        """Pose from a position (m) and three angles.

        Parameters
        ----------
        position : array_like, (3,) or (N, 3)
            Platform COM in the base frame, metres.
        angles : array_like, (3,) or (N, 3)
            Radians (degrees if ``degrees=True``). ``"xyz"`` (default): (γ, ϑ, υ) with
            R = Rx(γ)Ry(ϑ)Rz(υ); ``"paper"``: the printed [Y08] eq. (3), its transpose;
            ``"zyx"``: (roll, pitch, yaw) with R = Rz(yaw)Ry(pitch)Rx(roll).
        """
        a = _floats("angles", angles)
        if degrees:
            a = np.deg2rad(a)
        t = _floats("position", position)
        if t.ndim == 2 and a.ndim == 1:
            a = np.broadcast_to(a, t.shape)
        if a.ndim == 2 and t.ndim == 1:
            t = np.broadcast_to(t, a.shape)
        return cls(t, matrix_from_angles(a, convention))

    @classmethod
    def from_matrix(cls, position: ArrayLike, rotation: ArrayLike) -> Pose:
        """Pose from a position (m) and a rotation matrix (platform → base)."""
        return cls(_floats("position", position), _floats("rotation", rotation))

    @classmethod
    def from_quaternion(
        cls, position: ArrayLike, quaternion: ArrayLike, *, scalar_first: bool = False
    ) -> Pose:
        """Pose from a position and a quaternion, scalar-last (x, y, z, w) unless
        ``scalar_first=True``."""
        q = _floats("quaternion", quaternion)
        if q.shape[-1:] != (4,):
            raise KinematicsError(f"quaternion must have shape (4,) or (N, 4), got {q.shape}")
        n = np.linalg.norm(q, axis=-1)
        if not np.all(np.isfinite(q)) or np.any(n < 1e-12):
            raise KinematicsError("quaternion must be finite and non-zero")
        if not scalar_first:
            q = np.concatenate([q[..., 3:], q[..., :3]], axis=-1)
        return cls(_floats("position", position), matrix_from_quat_wxyz(q))

    @classmethod
    def from_rotation(cls, position: ArrayLike, rotation: Rotation) -> Pose:
        """Pose from a position and a :class:`scipy.spatial.transform.Rotation`."""
        if not isinstance(rotation, Rotation):
            raise KinematicsError(
                "rotation must be a scipy.spatial.transform.Rotation, got "
                f"{type(rotation).__name__}"
            )
        return cls(_floats("position", position), rotation.as_matrix())

    @classmethod
    def identity(cls, position: ArrayLike = (0.0, 0.0, 0.0)) -> Pose:
        """Pose with R = E at ``position`` (default the base origin)."""
        t = _floats("position", position)
        return cls(t, np.broadcast_to(np.eye(3), t.shape[:-1] + (3, 3)))

    @classmethod
    def _trusted(cls, position: NDArray[np.float64], rotation: NDArray[np.float64]) -> Pose:
        """Internal: a Pose from arrays hexadyn computed itself (finite, R orthonormal to
        rounding), skipping the validation of :meth:`__post_init__` (its cost dominates a
        single forward-kinematics solve). Never for user input."""
        self = object.__new__(cls)
        t = np.array(position, dtype=float)
        R = np.array(rotation, dtype=float)
        t.setflags(write=False)
        R.setflags(write=False)
        object.__setattr__(self, "position", t)
        object.__setattr__(self, "rotation", R)
        return self

    @classmethod
    def stack(cls, poses: list[Pose]) -> Pose:
        """Batch a list of single poses into one batched pose."""
        return cls(np.stack([p.position for p in poses]), np.stack([p.rotation for p in poses]))

    # ----------------------------------------------------------------- views
    @property
    def is_batch(self) -> bool:
        """True for a batched pose (leading axis N)."""
        return self.position.ndim == 2

    def __len__(self) -> int:
        if not self.is_batch:
            raise TypeError("a single Pose has no len(); use Pose.is_batch")
        return self.position.shape[0]

    def __getitem__(self, index: int | slice | NDArray) -> Pose:
        if not self.is_batch:
            raise TypeError("a single Pose cannot be indexed")
        return Pose(self.position[index], self.rotation[index])

    def __iter__(self):
        for k in range(len(self)):
            yield self[k]

    def angles(self, convention: str = "xyz", *, degrees: bool = False) -> NDArray[np.float64]:
        """Angles of the rotation in a named convention (radians unless ``degrees``)."""
        a = angles_from_matrix(self.rotation, convention)
        return np.rad2deg(a) if degrees else a

    def quaternion(self, *, scalar_first: bool = False) -> NDArray[np.float64]:
        """Unit quaternion with w ≥ 0, scalar-last (x, y, z, w) unless ``scalar_first=True``;
        shape (4,) or (N, 4)."""
        q = quat_wxyz_from_matrix(self.rotation)
        return q if scalar_first else np.concatenate([q[..., 1:], q[..., :1]], axis=-1)

    def as_rotation(self) -> Rotation:
        """The orientation as a :class:`scipy.spatial.transform.Rotation`."""
        return Rotation.from_matrix(self.rotation)

    def transform(self, points: ArrayLike) -> NDArray[np.float64]:
        """Map platform-frame points (..., 3) to the base frame: t + R p."""
        p = np.asarray(points, dtype=float)
        return self.position + p @ np.swapaxes(self.rotation, -1, -2)

    def __repr__(self) -> str:
        if self.is_batch:
            return f"Pose(batch of {len(self)})"
        a = self.angles()
        return (
            f"Pose(position={np.array2string(self.position, precision=6)} m, "
            f"angles_xyz={np.array2string(a, precision=6)} rad)"
        )
