"""The numbers that describe a 3-2-1 PSS platform (docs/orthogonal.md §1): its dimensions
a, b, e, h, m, n, d, c and the rigid-body parameters M, I, g."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.errors import GeometryError, ParameterError
from hexadyn.geometry.platform import Platform
from hexadyn.legs import PSSLegs
from hexadyn.parameters import check_realisable, validated
from hexadyn.pose import Pose

#: drive axes e_i (6, 3) of the 3-2-1 layout: drive 1 along X, 2–3 along Y, 4–6 along Z
DRIVE_AXES = np.array([[1, 0, 0], [0, 1, 0], [0, 1, 0], [0, 0, 1], [0, 0, 1], [0, 0, 1.0]])
#: largest deviation (m) of a platform's joints from the 3-2-1 layout it is read as
LAYOUT_TOLERANCE = 1e-12


@dataclass(frozen=True)
class Liu321Dimensions:
    """The dimensions a, b, e, h, m, n, d, c (m) of a 3-2-1 layout (docs/orthogonal.md §1).

    a, b, h: half length, width and thickness of the platform; c: rod length; m, n, d, e:
    joint offsets (B_4 = (d, m, −h), B_6 = (0, −n, −h), B_2 = (−e, −b, 0)).
    """

    a: float
    b: float
    e: float
    h: float
    m: float
    n: float
    d: float
    c: float

    @classmethod
    def from_platform(cls, platform: Platform) -> Liu321Dimensions:
        """Read the dimensions from a platform with the 3-2-1 layout; GeometryError if not."""
        legs = platform.legs
        if not isinstance(legs, PSSLegs):
            raise GeometryError(f"platform {platform.name!r} does not have PSS legs")
        p = platform.platform_points
        a, e, b = -p[0, 0], p[2, 0], -p[1, 1]
        d, m, h, n = p[3, 0], p[3, 1], -p[3, 2], -p[5, 1]
        c = float(legs.rod_lengths[0])
        dims = cls(*(float(v) for v in (a, b, e, h, m, n, d, c)))
        ref = dims.platform_points()
        err = np.abs(p - ref).max()
        if (
            err > LAYOUT_TOLERANCE
            or np.abs(legs.axes - DRIVE_AXES).max() > LAYOUT_TOLERANCE
            or np.ptp(legs.rod_lengths) > 1e-15
            or np.abs(platform.base_points - (ref - c * DRIVE_AXES)).max() > LAYOUT_TOLERANCE
        ):
            raise GeometryError(
                f"platform {platform.name!r} is not a 3-2-1 layout of docs/orthogonal.md §1 "
                f"(joint points differ by {err:.3e} m, or axes / rod lengths / slider hinges "
                "differ)"
            )
        return dims

    def platform_points(self) -> NDArray[np.float64]:
        """B_i in body coordinates (6, 3), m (the hinge table of docs/orthogonal.md §1)."""
        a, b, e, h, m, n, d = self.a, self.b, self.e, self.h, self.m, self.n, self.d
        return np.array(
            [[-a, 0, 0], [-e, -b, 0], [e, -b, 0], [d, m, -h], [-d, m, -h], [0, -n, -h]],
            dtype=float,
        )

    def platform(
        self,
        *,
        mass: float = 4.0,
        inertia: ArrayLike | None = None,
        g: float = 9.81,
        name: str = "liu321-custom",
    ) -> Platform:
        """A 3-2-1 :class:`~hexadyn.Platform` with these dimensions (slider hinges
        C_i⁰ = B_i − c e_i, home q = 0). Default inertia: the uniform cuboid 2a × 2b × 2h of
        ``mass``.

        Examples
        --------
        >>> import dataclasses
        >>> import hexadyn as hd
        >>> dims = Liu321Dimensions.from_platform(hd.preset("liu2012"))
        >>> plat = dataclasses.replace(dims, d=0.38).platform()   # a wider Z-drive pair
        """
        p = self.platform_points()
        if inertia is None:
            a, b, h = self.a, self.b, self.h
            inertia = mass / 3 * np.array([b * b + h * h, a * a + h * h, a * a + b * b])
        return Platform.from_points(
            p - self.c * DRIVE_AXES,
            p,
            legs=PSSLegs(DRIVE_AXES, self.c),
            home=Pose.identity(),
            name=name,
            description=f"3-2-1 PSS platform {self}",
            params={"rigid_body": {"mass": mass, "inertia": np.asarray(inertia), "g": g}},
        )


def rigid_body_params(
    platform: Platform,
    mass: float | None = None,
    inertia: ArrayLike | None = None,
    g: float | None = None,
) -> tuple[float, NDArray[np.float64], float]:
    """(M kg, I (3, 3) kg m² body frame, g m/s²): the keywords, else the platform's
    ``[rigid_body]`` section; g defaults to 9.81.

    Raises
    ------
    ParameterError
        A value is missing, M ≤ 0, I is not symmetric positive definite, or g < 0.
    """
    rb = dict(platform.params.get("rigid_body", {}))
    if mass is not None:
        rb["mass"] = mass
    if inertia is not None:
        rb["inertia"] = inertia
    if g is not None:
        rb["g"] = g
    for k in ("mass", "inertia"):
        if k not in rb:
            raise ParameterError(
                f"platform {platform.name!r} has no rigid_body {k!r}: give it as a keyword or in "
                "the [rigid_body] section of its TOML file"
            )
    M = float(rb["mass"])
    if not (np.isfinite(M) and M > 0):
        raise ParameterError(f"platform mass M = {M} kg must be finite and > 0")
    Ib = np.asarray(rb["inertia"], dtype=float)
    if Ib.shape == (3,):
        Ib = np.diag(Ib)
    if Ib.shape != (3, 3) or not np.all(np.isfinite(Ib)):
        raise ParameterError(f"inertia must be 3 principal values or a 3×3 matrix, got {Ib}")
    if not np.allclose(Ib, Ib.T, rtol=0, atol=1e-12 * np.abs(Ib).max()):
        raise ParameterError(f"inertia must be symmetric, got {Ib.tolist()} kg m²")
    ev = np.linalg.eigvalsh(Ib)
    if ev[0] <= 0:
        raise ParameterError(
            f"inertia must be positive definite: smallest eigenvalue {ev[0]:.3e} kg m² <= 0"
        )
    check_realisable("rigid_body inertia", Ib)
    gv = float(rb.get("g", 9.81))
    if not (np.isfinite(gv) and gv >= 0):
        raise ParameterError(f"gravity g = {gv} m/s² must be finite and >= 0")
    return M, Ib, gv


def gravity_vector(
    platform: Platform, g_default: float, g: float | None, gravity: ArrayLike | None
) -> NDArray[np.float64]:
    """The gravity vector γ (3,), m/s², base frame: the ``gravity`` keyword, else the
    ``g`` keyword along −z, else the ``[rigid_body] gravity`` of the file, else
    (0, 0, −g_default). Refuses a platform COM off its frame origin (the 3-2-1 model's
    state is the COM itself: give the platform points relative to the COM).

    Raises
    ------
    ParameterError
        A gravity that is not three finite numbers or larger than 100 m/s², or a COM offset.
    """
    if np.any(platform.com != 0.0):
        raise ParameterError(
            f"the 3-2-1 model takes the platform frame at the COM; platform {platform.name!r} "
            f"has com = {platform.com.tolist()} m: give the platform points relative to the COM"
        )
    rb = platform.params.get("rigid_body", {})
    if gravity is None and g is None:
        gravity = rb.get("gravity")
    if gravity is None:
        return np.array([0.0, 0.0, -g_default])
    try:
        return np.array(validated("gravity", gravity), dtype=float)
    except ParameterError as exc:
        raise ParameterError(f"platform {platform.name!r}: {exc}") from exc


__all__ = [
    "DRIVE_AXES",
    "LAYOUT_TOLERANCE",
    "Liu321Dimensions",
    "gravity_vector",
    "rigid_body_params",
]
