"""The [two_body_legs] keys of :class:`hexadyn.TwoBodyLegs` (spec two-body-leg.md): one source.

Dependency-free, so that both :mod:`hexadyn.dynamics.two_body` (the class) and
:mod:`hexadyn.geometry.files` (the TOML validator, which must not import the dynamics) read the key
list from here.
"""

from __future__ import annotations

#: the keyword names of :class:`TwoBodyLegs` that take a scalar or six values (SI):
#: masses (kg), COM distances (m) and inertias (kg m²) of the cylinder and the piston
PARAMETER_NAMES: tuple[str, ...] = (
    "cyl_mass",
    "cyl_com",
    "cyl_inertia_perp",
    "cyl_inertia_axial",
    "pis_mass",
    "pis_com",
    "pis_inertia_perp",
    "pis_inertia_axial",
)

#: optional body lengths (m; drawing and MJCF only), scalar or six values
LENGTH_NAMES: tuple[str, ...] = ("cyl_length", "pis_length")

#: every [two_body_legs] key -> its TOML kind (see hexadyn.geometry.files.EXTRA_SECTIONS)
TOML_KINDS: dict[str, str] = {
    **{k: "scalar6" for k in (*PARAMETER_NAMES, *LENGTH_NAMES)},
    "spin": "bool",
    "ujoint_axis": "points6",
}
