"""The two-body UPS leg: cylinder on the base universal joint, piston on the platform joint.

docs/two-body-leg.md describes the leg; :class:`TwoBodyLegs` holds its parameters and plugs
into :class:`hexadyn.BondGraphModel`::

    legs = hd.TwoBodyLegs(cyl_mass=0.44, cyl_com=0.12, cyl_inertia_perp=3.4e-3,
                          cyl_inertia_axial=1.4e-4, pis_mass=0.135, pis_com=0.125,
                          pis_inertia_perp=7.1e-4, pis_inertia_axial=4.3e-6)
    model = hd.BondGraphModel(plat, legs=legs)

Frames and signs (index i of the leg dropped; base frame {B}, z up)::

                         a = t + q   ● platform (spherical) joint
                                    ╱│  piston: COM at d_p from a, towards b
                                   ╱ │
                       u = l / L  ╱  │  l = a − b, L = |l|; F > 0 pushes the piston
                                 ╱   │  out along +u and the cylinder back along −u
                      cylinder  ╱    │
           COM at d_c from b   ╱     │
                    b ● ──── e₁: first universal-joint axis, fixed in {B}
                        e₂ ⊥ e₁, e₂ ⊥ u: second axis, turns with the cylinder

Every leg velocity is linear in the platform-joint velocity ȧ = A ν, A = [−[q]×, I₃], so each
leg is a 3-DOF holonomic system in a with kinetic energy ½ ȧᵀ M_a ȧ,

    M_a = m_p u uᵀ + (J / L²) P + I_ax r rᵀ,       P = I₃ − u uᵀ,
    J   = m_c d_c² + m_p (L − d_p)² + I⊥,c + I⊥,p,  I_ax = I_ax,c + I_ax,p,
    r   = k (e₁ × u) / L,  k = c / (1 − c²),  c = u · e₁,  leg spin σ = r · ȧ,

i.e. T_leg = ½ m_p L̇² + ½ J |ω_⊥|² + ½ I_ax σ² (v_c = d_c u̇, v_p = L̇ u + (L − d_p) u̇,
ω_L = ω_⊥ + σ u, slender bodies I = I⊥ P + I_ax u uᵀ). The equations of motion come from
the one leg formula of :mod:`hexadyn.dynamics.leg_kernels` with the constants of
:meth:`TwoBodyLegs.leg_table` (the papers' leg is another set of constants); this module
keeps the leg's description, its velocities and the gyristor matrix
G_legs = Σ_i A_iᵀ (M_a Ȧ_i + C_a A_i) (C_a the Christoffel matrix of M_a), so that
dĨ_legs/dt = G_legs + G_legsᵀ. With ``spin=False`` (the textbook no-spin leg, ω_L = ω_⊥)
the I_ax terms vanish.

The velocity helpers and :meth:`TwoBodyLegs.gyristor` are complex-analytic and accept
leading batch axes.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.dynamics.leg_motion import LegKinematics, cross, dot, skew
from hexadyn.dynamics.params import (
    LEG_AXIAL_MASS,
    LEG_E1,
    LEG_J0,
    LEG_J_MASS,
    LEG_J_OFFSET,
    LEG_JOINT_MASS,
    LEG_MASS,
    LEG_MOMENT,
    LEG_SPIN_INERTIA,
    LEG_SPIN_TOL,
    N_LEG,
)
from hexadyn.errors import ParameterError, SingularityError
from hexadyn.parameters import PARAMETER_NAMES as _PARAMETER_NAMES
from hexadyn.parameters import (
    TOML_KINDS,
    TWO_BODY_NONNEGATIVE,
    TWO_BODY_UNITS,
    check_two_body_range,
)

Array = NDArray

#: the spin is singular where the leg is parallel to its first universal-joint axis; the
#: models raise where 1 − (u·e₁)² = sin²∠(u, e₁) falls below this (∠ < 0.057°)
SPIN_SINGULAR = 1e-6

#: the keyword names of :class:`TwoBodyLegs` that take a scalar or six values (SI); defined
#: in hexadyn.parameters, which hexadyn.geometry.files reads too
PARAMETER_NAMES: tuple[str, ...] = _PARAMETER_NAMES


def _six(name: str, value: ArrayLike) -> NDArray[np.float64]:
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError, OverflowError) as exc:
        raise ParameterError(f"leg parameter {name} = {value!r} is not numeric") from exc
    if a.ndim == 0:
        a = np.full(6, float(a))
    if a.shape != (6,):
        raise ParameterError(
            f"leg parameter {name} must be a scalar or six values (one per leg), got shape "
            f"{a.shape}"
        )
    if not np.all(np.isfinite(a)):
        k = int(np.flatnonzero(~np.isfinite(a))[0])
        raise ParameterError(f"leg parameter {name}[{k}] = {a[k]} is not finite")
    a.setflags(write=False)
    return a


def _nonneg(name: str, a: NDArray) -> None:
    if np.any(a < 0.0):
        k = int(np.flatnonzero(a < 0.0)[0])
        raise ParameterError(
            f"leg parameter {name}[{k}] (leg {k + 1}) = {a[k]:g} {TWO_BODY_UNITS[name]} "
            "must be >= 0"
        )


def _unit_axes(value: ArrayLike) -> NDArray[np.float64]:
    try:
        e = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"ujoint_axis = {value!r} is not numeric") from exc
    if e.shape == (3,):
        e = np.tile(e, (6, 1))
    if e.shape != (6, 3):
        raise ParameterError(
            f"ujoint_axis must be six 3-vectors (6, 3) (or one 3-vector), got shape {e.shape}"
        )
    if not np.all(np.isfinite(e)):
        raise ParameterError(f"ujoint_axis = {e.tolist()} is not finite")
    n = np.linalg.norm(e, axis=1)
    if np.any(n < 1e-12):
        k = int(np.argmin(n))
        raise ParameterError(f"ujoint_axis[{k}] (leg {k + 1}) = {e[k].tolist()} is zero")
    e = e / n[:, None]
    e.setflags(write=False)
    return e


def default_ujoint_axes(home_leg_vectors: ArrayLike) -> NDArray:
    """The default first universal-joint axes e₁ (6, 3) (docs/two-body-leg.md §1).

    e₁ = normalize(u_home × e_z): horizontal and perpendicular to the home leg; e_x where the
    home leg is vertical (|u_home × e_z| < 1e-9).

    Parameters
    ----------
    home_leg_vectors : (6, 3)  l_i = a_i − b_i at the home pose, m
    """
    lvec = np.asarray(home_leg_vectors, dtype=float)
    u = lvec / np.linalg.norm(lvec, axis=1)[:, None]
    e = np.cross(u, [0.0, 0.0, 1.0])
    n = np.linalg.norm(e, axis=1)
    out = np.where(n[:, None] > 1e-9, e / np.where(n > 1e-9, n, 1.0)[:, None], [1.0, 0.0, 0.0])
    return out


class TwoBodyLegs:
    """Two rigid bodies per UPS leg (docs/two-body-leg.md): cylinder and piston.

    Parameters
    ----------
    cyl_mass, pis_mass : float or (6,)
        Cylinder (hinged to the base) and piston (on the platform joint) masses, kg (≥ 0).
    cyl_com : float or (6,)
        Distance of the cylinder COM from the base joint along the leg, m.
    pis_com : float or (6,)
        Distance of the piston COM from the platform joint along the leg (towards the base), m.
    cyl_inertia_perp, cyl_inertia_axial, pis_inertia_perp, pis_inertia_axial : float or (6,)
        Slender-body central inertias, perpendicular and about the leg axis, kg·m² (≥ 0):
        I_k = I⊥ (I₃ − u uᵀ) + I_ax u uᵀ in {B}.
    ujoint_axis : (6, 3) or (3,) or None
        First universal-joint axis e₁ per leg in {B} (normalised here). None: the default
        normalize(u_home × e_z), e_x for a vertical home leg, resolved when the legs are
        given to a model (:meth:`bind`).
    spin : bool
        True (default): the leg spin σ imposed by the universal joint; False: ω_L = ω_⊥
        (the textbook assumption, exact when the axial inertias vanish).
    cyl_length, pis_length : float or (6,) or None
        Optional body lengths, m (> 0); when given, the COM distances must lie in
        [0, length].

    Raises
    ------
    ParameterError
        A negative mass or inertia, a non-finite value, one outside its physical range
        (:data:`hexadyn.parameters.TWO_BODY_RANGES`), a COM outside its body, a bad axis.
    SingularityError
        (from the model methods) a leg parallel to its first universal-joint axis.

    Examples
    --------
    >>> import hexadyn as hd
    >>> legs = hd.TwoBodyLegs(cyl_mass=0.44, cyl_com=0.12, cyl_inertia_perp=3.4e-3,
    ...     cyl_inertia_axial=1.4e-4, pis_mass=0.135, pis_com=0.125, pis_inertia_perp=7.1e-4,
    ...     pis_inertia_axial=4.3e-6)
    >>> model = hd.BondGraphModel(hd.preset("yildiz2012"), legs=legs)
    >>> float(np.round(model.holding_forces(model.platform.home)[0], 3))
    4.004
    """

    def __init__(
        self,
        *,
        cyl_mass: ArrayLike,
        cyl_com: ArrayLike,
        cyl_inertia_perp: ArrayLike,
        cyl_inertia_axial: ArrayLike,
        pis_mass: ArrayLike,
        pis_com: ArrayLike,
        pis_inertia_perp: ArrayLike,
        pis_inertia_axial: ArrayLike,
        ujoint_axis: ArrayLike | None = None,
        spin: bool = True,
        cyl_length: ArrayLike | None = None,
        pis_length: ArrayLike | None = None,
    ) -> None:
        vals = dict(
            cyl_mass=cyl_mass,
            cyl_com=cyl_com,
            cyl_inertia_perp=cyl_inertia_perp,
            cyl_inertia_axial=cyl_inertia_axial,
            pis_mass=pis_mass,
            pis_com=pis_com,
            pis_inertia_perp=pis_inertia_perp,
            pis_inertia_axial=pis_inertia_axial,
        )
        for name, v in vals.items():
            a = _six(name, v)
            if name in TWO_BODY_NONNEGATIVE:
                _nonneg(name, a)
            check_two_body_range(name, a)
            setattr(self, "_" + name, a)
        for body, length in (("cyl", cyl_length), ("pis", pis_length)):
            name = f"{body}_length"
            if length is None:
                setattr(self, "_" + name, None)
                continue
            ln = _six(name, length)
            if np.any(ln <= 0.0):
                k = int(np.flatnonzero(ln <= 0.0)[0])
                raise ParameterError(f"leg parameter {name}[{k}] = {ln[k]:g} m must be > 0")
            check_two_body_range(name, ln)
            d = getattr(self, f"_{body}_com")
            bad = (d < 0.0) | (d > ln)
            if np.any(bad):
                k = int(np.flatnonzero(bad)[0])
                frm = "base joint" if body == "cyl" else "platform joint"
                raise ParameterError(
                    f"leg parameter {body}_com[{k}] (leg {k + 1}) = {d[k]:g} m lies outside "
                    f"the {'cylinder' if body == 'cyl' else 'piston'}: it must be in "
                    f"[0, {name} = {ln[k]:g}] m from the {frm}"
                )
            setattr(self, "_" + name, ln)
        if not isinstance(spin, (bool, np.bool_)):
            raise ParameterError(f"spin must be True or False, got {spin!r}")
        self._spin = bool(spin)
        self._axes = None if ujoint_axis is None else _unit_axes(ujoint_axis)
        self._axes_given = ujoint_axis is not None  # else: the default, per platform
        self._derive()

    def _derive(self) -> None:
        # per-leg constants (6,)
        self._m_p = self._pis_mass
        self._Iperp = self._cyl_inertia_perp + self._pis_inertia_perp
        self._Iax = self._cyl_inertia_axial + self._pis_inertia_axial if self._spin else np.zeros(6)
        self._has_spin = bool(self._spin and np.any(self._Iax != 0.0))
        self._mcdc = self._cyl_mass * self._cyl_com  # first moments, kg m
        self._mpdp = self._pis_mass * self._pis_com

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_table(cls, table: Mapping[str, Any]) -> TwoBodyLegs:
        """From a ``[two_body_legs]`` TOML table (keys: the keyword arguments)."""
        allowed = set(TOML_KINDS)
        unknown = sorted(set(table) - allowed)
        if unknown:
            raise ParameterError(
                f"unknown [two_body_legs] key(s) {unknown}; valid: {sorted(allowed)}"
            )
        missing = [k for k in PARAMETER_NAMES if k not in table]
        if missing:
            raise ParameterError(f"[two_body_legs] is missing key(s) {missing}")
        return cls(**dict(table))

    def bind(self, platform) -> TwoBodyLegs:
        """The legs with their universal-joint axes resolved for ``platform`` (a copy).

        :class:`hexadyn.BondGraphModel` calls this. With ``ujoint_axis=None`` the default axes
        are taken at ``platform.home``; the spin is checked non-singular there.

        Raises
        ------
        ParameterError
            ``ujoint_axis=None`` and a platform without a home pose.
        SingularityError
            A home leg (nearly) parallel to its first axis.
        """
        new = object.__new__(TwoBodyLegs)
        new.__dict__.update(self.__dict__)
        home = platform.home
        if home is None:
            if not self._axes_given:
                raise ParameterError(
                    "TwoBodyLegs(ujoint_axis=None) takes its default axes at the platform's "
                    "home pose, and this platform has none: give ujoint_axis (6, 3)"
                )
            return new
        if home.is_batch:
            raise ParameterError("platform home must be a single pose")
        a = home.position + np.asarray(platform.platform_points) @ home.rotation.T
        lvec = a - np.asarray(platform.base_points)
        if not new._axes_given:  # (re)computed for this platform
            new._axes = default_ujoint_axes(lvec)
            new._axes.setflags(write=False)
        u = lvec / np.linalg.norm(lvec, axis=1)[:, None]
        new._check_spin(np.sum(u * new._axes, axis=1))
        return new

    # ------------------------------------------------------------------ properties
    @property
    def ujoint_axis(self) -> NDArray[np.float64] | None:
        """First universal-joint axes e₁ (6, 3), unit, {B}; None until bound (default)."""
        return self._axes

    @property
    def spin(self) -> bool:
        """Whether the universal joint's leg spin is modelled."""
        return self._spin

    def parameters(self) -> dict[str, Any]:
        """All parameters as a dict of (6,) arrays, plus spin, the lengths (or None) and
        ujoint_axis as given (None: the default, taken per platform by :meth:`bind`);
        ``TwoBodyLegs(**legs.parameters())`` rebuilds the legs."""
        out: dict[str, Any] = {k: np.array(getattr(self, "_" + k)) for k in PARAMETER_NAMES}
        out["cyl_length"] = None if self._cyl_length is None else np.array(self._cyl_length)
        out["pis_length"] = None if self._pis_length is None else np.array(self._pis_length)
        out["ujoint_axis"] = np.array(self._axes) if self._axes_given else None
        out["spin"] = self._spin
        return out

    def with_masses_scaled(self, factor: float) -> TwoBodyLegs:
        """A copy with every mass and inertia multiplied by ``factor`` (≥ 0) (e.g. 0)."""
        p = self.parameters()
        for k in PARAMETER_NAMES:
            if k not in ("cyl_com", "pis_com"):
                p[k] = p[k] * float(factor)
        return TwoBodyLegs(**p)

    def __repr__(self) -> str:
        def f(a):
            a = np.asarray(a)
            return f"{a[0]:g}" if np.all(a == a[0]) else str(a.tolist())

        body = ", ".join(f"{k}={f(getattr(self, '_' + k))}" for k in PARAMETER_NAMES)
        return f"TwoBodyLegs({body}, spin={self._spin})"

    # ------------------------------------------------------------------ per-leg helpers
    def _e1(self) -> NDArray:
        if self._axes is None:
            raise ParameterError(
                "TwoBodyLegs(ujoint_axis=None) is not bound to a platform yet: use it through "
                "hd.BondGraphModel(platform, legs=legs) or call legs.bind(platform)"
            )
        return self._axes

    @staticmethod
    def _check_spin(c: Array) -> None:
        den = 1.0 - np.real(c) ** 2
        if np.any(den < SPIN_SINGULAR):
            flat = np.reshape(den, (-1, 6))
            k = int(np.argmin(np.min(flat, axis=0)))
            ang = float(np.degrees(np.arcsin(np.sqrt(max(float(np.min(flat[:, k])), 0.0)))))
            raise SingularityError(
                f"leg {k + 1} is (nearly) parallel to its first universal-joint axis "
                f"(angle {ang:.3g} deg, sin^2 = {float(np.min(flat[:, k])):.3g} < "
                f"{SPIN_SINGULAR:g}): the leg spin is singular there"
            )

    def _spin_terms(self, kin: LegKinematics):
        """(e₁, c, 1 − c², k, e₁ × u, r) per leg, shapes (6,3), (...,6), ..., (...,6,3)."""
        e1 = self._e1()
        u = kin.s
        c = dot(u, e1)
        self._check_spin(c)
        den = 1.0 - c * c
        k = c / den
        ex = cross(e1, u)
        r = k[..., None] * ex / kin.L[..., None]
        return e1, c, den, k, ex, r

    def _J(self, L: Array) -> Array:
        """J(L) = m_c d_c² + m_p (L − d_p)² + I⊥,c + I⊥,p (..., 6), kg·m²."""
        return (
            self._cyl_mass * self._cyl_com**2 + self._m_p * (L - self._pis_com) ** 2 + self._Iperp
        )

    def spin_rate(self, kin: LegKinematics) -> Array:
        """Leg spin σ_i (..., 6), rad/s: ω_L = ω_⊥ + σ u (spec "Leg spin"); 0 if spin=False."""
        kin.require_twist()
        if not self._spin:
            return np.zeros_like(kin.L * kin.Ldot)
        _, _, _, k, ex, _ = self._spin_terms(kin)
        return k * dot(ex, kin.Sdot) / kin.L

    def leg_angular_velocity(self, kin: LegKinematics) -> Array:
        """ω_L,i (..., 6, 3), rad/s, {B}: the common angular velocity of cylinder and piston."""
        return kin.thetadot + self.spin_rate(kin)[..., None] * kin.s

    def body_com_velocities(self, kin: LegKinematics) -> tuple[Array, Array]:
        """(v_c, v_p) (..., 6, 3), m/s: cylinder and piston COM velocities (spec)."""
        kin.require_twist()
        ud = kin.sdot()
        vc = self._cyl_com[:, None] * ud
        vp = kin.Ldot[..., None] * kin.s + (kin.L - self._pis_com)[..., None] * ud
        return vc, vp

    # ------------------------------------------------------------------ kernel constants
    def leg_table(self) -> NDArray[np.float64]:
        """The constants of the one leg formula of :mod:`hexadyn.dynamics.leg_kernels`, one
        row per leg, (6, N_LEG) (columns: ``hexadyn.dynamics.params.LEG_*``): axial mass m_p,
        J(L) = m_c d_c² + I⊥,c + I⊥,p + m_p (L − d_p)², spin inertia I_ax (0 with
        ``spin=False``), leg mass m_c + m_p, joint mass m_p, first moment m_c d_c − m_p d_p
        (kg m), e₁, and the spin tolerance (:data:`SPIN_SINGULAR`; −1 where no leg has
        axial inertia, as the spin then does not enter).

        Raises
        ------
        ParameterError
            Legs with the default axes that are not bound to a platform yet.
        """
        lt = np.zeros((6, N_LEG))
        lt[:, LEG_AXIAL_MASS] = self._m_p
        lt[:, LEG_J0] = self._cyl_mass * self._cyl_com**2 + self._Iperp
        lt[:, LEG_J_MASS] = self._m_p
        lt[:, LEG_J_OFFSET] = self._pis_com
        lt[:, LEG_SPIN_INERTIA] = self._Iax
        lt[:, LEG_MASS] = self._cyl_mass + self._pis_mass
        lt[:, LEG_JOINT_MASS] = self._m_p
        lt[:, LEG_MOMENT] = self._mcdc - self._mpdp
        lt[:, LEG_E1 : LEG_E1 + 3] = self._e1()
        lt[:, LEG_SPIN_TOL] = SPIN_SINGULAR if self._has_spin else -1.0
        return lt

    def check_spin(self, unit_vectors: ArrayLike) -> None:
        """Raise :class:`SingularityError` (naming the leg) where a leg direction u_i (6, 3)
        is (nearly) parallel to its first universal-joint axis: sin²∠(u, e₁) <
        :data:`SPIN_SINGULAR` (only where the spin enters: some axial inertia)."""
        if self._has_spin:
            self._check_spin(dot(np.asarray(unit_vectors), self._e1()))

    def _leg_mass(self, kin: LegKinematics):
        """M_a (..., 6, 3, 3) and its parts (φ, r)."""
        u, L = kin.s, kin.L
        phi = self._J(L) / L**2
        uu = u[..., :, None] * u[..., None, :]
        P = np.eye(3) - uu
        M = self._m_p[:, None, None] * uu + phi[..., None, None] * P
        r = None
        if self._has_spin:
            r = self._spin_terms(kin)[5]
            M = M + self._Iax[:, None, None] * r[..., :, None] * r[..., None, :]
        return M, phi, P, r

    def _phi_prime(self, L: Array) -> Array:
        """dφ/dL, φ = J/L² (..., 6), kg."""
        J = self._J(L)
        return 2.0 * self._m_p * (L - self._pis_com) / L**2 - 2.0 * J / L**3

    def _Jr(self, kin: LegKinematics, P: Array) -> Array:
        """∂r/∂a (..., 6, 3, 3), 1/m²."""
        e1, c, den, k, ex, r = self._spin_terms(kin)
        L = kin.L
        kp = (1.0 + c * c) / den**2
        Pe1 = np.einsum("...kij,kj->...ki", P, e1)
        E1P = skew(e1) @ P
        L2 = (L**2)[..., None, None]
        return (
            kp[..., None, None] * ex[..., :, None] * Pe1[..., None, :]
            + k[..., None, None] * E1P
            - k[..., None, None] * ex[..., :, None] * kin.s[..., None, :]
        ) / L2

    def gyristor(self, kin: LegKinematics) -> Array:
        """G_legs = Σ_i A_iᵀ (M_a Ȧ_i + C_a A_i) (..., 6, 6), C_a = ½ (Ṁ_a + N − Nᵀ),
        N = ∂(M_a ȧ)/∂a at fixed ȧ (the Christoffel form; module docstring).

        G_legs v = :meth:`bias` and dĨ_legs/dt = G_legs + G_legsᵀ.
        """
        kin.require_twist()
        u, L = kin.s, kin.L
        ad = kin.Sdot
        M, phi, P, r = self._leg_mass(kin)
        phip = self._phi_prime(L)
        Linv = 1.0 / L
        # D_ijk = ∂M_ij/∂a_k
        w = ((self._m_p - phi) * Linv)[..., None, None, None]
        D = w * (
            P[..., :, None, :] * u[..., None, :, None] + u[..., :, None, None] * P[..., None, :, :]
        )
        D = D + phip[..., None, None, None] * P[..., :, :, None] * u[..., None, None, :]
        if r is not None:
            Jr = self._Jr(kin, P)
            D = D + self._Iax[:, None, None, None] * (
                Jr[..., :, None, :] * r[..., None, :, None]
                + r[..., :, None, None] * Jr[..., None, :, :]
            )
        Mdot = np.einsum("...ijk,...k->...ij", D, ad)
        N = np.einsum("...ikj,...k->...ij", D, ad)
        C = 0.5 * (Mdot + N - np.swapaxes(N, -1, -2))
        A = np.concatenate([-skew(kin.q), np.broadcast_to(np.eye(3), kin.q.shape + (3,))], -1)
        qd = kin.qdot()
        Ad = np.concatenate([-skew(qd), np.zeros(qd.shape + (3,), dtype=qd.dtype)], -1)
        inner = M @ Ad + C @ A
        return np.einsum("...kai,...kaj->...ij", A, inner)
