"""The papers' dynamic model as one object: :class:`BondGraphModel` (spec yildiz-model.md §4).

State layout (19 entries, ``x``; use the slice constants of this module)::

    x = [ t (3) | quaternion (w, x, y, z) (4) | ω (3) | ṫ (3) | i (6) ]
          POS      QUAT  (scalar first!)        OMEGA   VEL     CURRENT
                                                 └── TWIST ──┘

* t: platform COM in the base frame {B}, m;
* quaternion: platform → base attitude, Hamilton, **scalar first** (scipy's ``as_quat()`` is
  scalar last); R is built from q/|q|, the state is never renormalised inside ``rhs``;
* ω: angular velocity **in the base frame**, rad/s (dR/dt = [ω]× R); ṫ: m/s;
* i: armature currents, A.

Equations (spec §4.1, corrected [Y12] eqs. 13–52)::

    ṫ = ṫ,   q̇ = ½ [0; ω] ⊗ q
    Ĩ v̇ = K^Lᵀ (Kt i − R_L L̇) − R_θ Σ_i K^θ_iᵀ θ̇_i + Q_grav − G_full v
    La di/dt = V − Ra i − Kt L̇

with Ĩ = T_Iᵀ I T_I (eq. 17), G_full = T_Iᵀ I Ṫ_I + blockdiag([ω]× I_P,world, 0) (eq. 18 and
the MGY eqs. 19–21, errata), Q_grav = −∇V, V = m_p g t_z + Σ m_g g (b_iz + c_g L_i s_iz).
Energy balance: d/dt (T + V + ½ La Σ i²) = Σ V_i i_i − Ra Σ i² − R_L Σ L̇² − R_θ Σ |θ̇|².
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.dynamics import leg_motion as bg
from hexadyn.dynamics.leg_inertia import LegInertiaModel, PaperLegs
from hexadyn.dynamics.motors import current_rate, steady_voltage
from hexadyn.dynamics.params import PARAM_NAMES, ModelParams
from hexadyn.errors import GeometryError, ParameterError, SingularityError, StateError
from hexadyn.geometry.platform import Platform
from hexadyn.kinematics.ik import SINGULAR_CONDITION, singularity_measures
from hexadyn.legs import UPSLegs
from hexadyn.pose import Pose

#: slices of the 19-entry state
POS = slice(0, 3)
QUAT = slice(3, 7)
OMEGA = slice(7, 10)
VEL = slice(10, 13)
TWIST = slice(7, 13)
CURRENT = slice(13, 19)
N_STATE = 19
#: number of inputs (armature voltages, V)
N_INPUT = 6

#: labels of the 19 states and of the 6 inputs
STATE_NAMES: tuple[str, ...] = (
    "t_x",
    "t_y",
    "t_z",
    "q_w",
    "q_x",
    "q_y",
    "q_z",
    "omega_x",
    "omega_y",
    "omega_z",
    "v_x",
    "v_y",
    "v_z",
    *(f"i_{k}" for k in range(1, 7)),
)
INPUT_NAMES: tuple[str, ...] = tuple(f"V_{k}" for k in range(1, 7))

#: rhs raises SingularityError where |det K^L| / Π_i |K^L_i| (Hadamard ratio, 1 for
#: orthogonal rows, 0 at a singularity) falls below this value: singular to working precision
SINGULAR_HADAMARD = 1e-12


@dataclass(frozen=True)
class Energy:
    """Stored energies at a state, J."""

    kinetic: float
    potential: float
    magnetic: float

    @property
    def total(self) -> float:
        """kinetic + potential + magnetic, J."""
        return self.kinetic + self.potential + self.magnetic

    def as_dict(self) -> dict[str, float]:
        return {
            "kinetic": self.kinetic,
            "potential": self.potential,
            "magnetic": self.magnetic,
            "total": self.total,
        }


@dataclass(frozen=True)
class Power:
    """Power flows at a state and input, W.

    ``input`` = Σ V_i i_i; ``resistive`` = Ra Σ i²; ``friction`` = R_L Σ L̇² + R_θ Σ |θ̇|²;
    ``dissipation`` = resistive + friction. d(Energy.total)/dt = input − dissipation.
    """

    input: float
    resistive: float
    friction: float

    @property
    def dissipation(self) -> float:
        """resistive + friction, W."""
        return self.resistive + self.friction

    def as_dict(self) -> dict[str, float]:
        return {
            "input": self.input,
            "resistive": self.resistive,
            "friction": self.friction,
            "dissipation": self.dissipation,
        }


@dataclass(frozen=True, eq=False)
class InverseDynamics:
    """Leg forces (N), motor currents (A) and armature voltages (V) that realise an
    acceleration at a state, each (6,)."""

    forces: NDArray[np.float64]
    currents: NDArray[np.float64]
    voltages: NDArray[np.float64]


def _vector(name: str, value: ArrayLike, n: int) -> NDArray[np.float64]:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise StateError(f"{name} must be numeric with shape ({n},): {exc}") from exc
    if a.shape != (n,):
        raise StateError(f"{name} must have shape ({n},), got {a.shape}")
    if not np.all(np.isfinite(a)):
        k = int(np.flatnonzero(~np.isfinite(a))[0])
        raise StateError(f"{name}[{k}] = {a[k]} is not finite")
    return a


def _hadamard_ratio(KL: NDArray) -> NDArray:
    """|det K| / Π |rows| (...,): 1 for orthogonal rows, 0 at a singular K."""
    rows = np.sqrt(np.sum(KL * KL, axis=-1))
    return np.abs(np.linalg.det(KL)) / np.prod(rows, axis=-1)


class BondGraphModel:
    """The papers' bond-graph dynamic model with DC motors, friction and gravity.

    Parameters
    ----------
    platform : hexadyn.Platform
        Geometry with UPS legs. Its ``params["model"]`` (the ``[model]`` table of a preset
        or file) supplies the parameters.
    legs : LegInertiaModel, optional
        The leg inertia model (spec §4.2). Default: :class:`PaperLegs` built from m_u, I_b,
        m_g, c_g (and rebuilt by :meth:`with_params`). A model given here is kept as is;
        m_u, I_b, m_g, c_g then do not enter (R_L and R_theta still do).
    **param_overrides
        Any :class:`ModelParams` field (m_p, I_P, m_u, I_b, m_g, c_g, R_L, R_theta, La, Ra,
        Kt, g), overriding the platform's values.

    Raises
    ------
    ParameterError
        A missing, unknown or out-of-range parameter (errata: valid ranges).
    GeometryError
        A platform whose legs are not UPS legs.

    Examples
    --------
    >>> import hexadyn as hd
    >>> model = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> V = model.holding_voltages(model.platform.home)
    >>> float(np.round(V[0], 3))
    3.357
    """

    def __init__(
        self,
        platform: Platform,
        *,
        legs: LegInertiaModel | None = None,
        **param_overrides: Any,
    ) -> None:
        if not isinstance(platform, Platform):
            raise GeometryError(
                f"BondGraphModel needs a hexadyn.Platform, got {type(platform).__name__}"
            )
        if not isinstance(platform.legs, UPSLegs):
            raise GeometryError(
                "BondGraphModel models extensible (UPS) legs; this platform has "
                f"{platform.legs.describe()}"
            )
        table: Mapping[str, Any] = platform.params.get("model", {}) or {}
        try:
            params = ModelParams.from_mapping(table, **param_overrides)
        except ParameterError as exc:  # name the platform (which file/preset lacks what)
            raise ParameterError(f"platform {platform.name!r}: {exc}") from exc
        if legs is None and "two_body_legs" in platform.params:  # issue 8: file picks the legs
            from hexadyn.dynamics.two_body import TwoBodyLegs

            legs = TwoBodyLegs.from_table(platform.params["two_body_legs"])
        self._init(platform, params, legs)

    def _init(self, platform: Platform, params: ModelParams, legs: LegInertiaModel | None):
        if legs is not None and not isinstance(legs, LegInertiaModel):
            raise ParameterError(f"legs must implement LegInertiaModel, got {type(legs).__name__}")
        self._platform = platform
        self._params = params
        self._custom_legs = legs
        if legs is not None and hasattr(legs, "bind"):  # issue 8: geometry-dependent legs
            legs = legs.bind(platform)
        self._legs: LegInertiaModel = legs if legs is not None else PaperLegs.from_params(params)
        self._b = np.array(platform.base_points, dtype=float)
        self._p = np.array(platform.platform_points, dtype=float)

    @classmethod
    def from_params(
        cls, platform: Platform, params: ModelParams, *, legs: LegInertiaModel | None = None
    ) -> BondGraphModel:
        """A model from a platform and a ready :class:`ModelParams` (ignores the file's).

        ``params`` must be a :class:`ModelParams` (build one with ``ModelParams(...)`` or
        take ``model.params.replace(...)``); anything else raises :class:`ParameterError`.
        """
        if not all(hasattr(params, n) for n in PARAM_NAMES):  # duck-typed: module copies
            raise ParameterError(
                f"params must be a ModelParams, got {type(params).__name__} "
                "(use BondGraphModel(platform).with_params(**values) for a mapping)"
            )
        obj = cls.__new__(cls)
        if not isinstance(platform.legs, UPSLegs):
            raise GeometryError("BondGraphModel models extensible (UPS) legs")
        obj._init(platform, params, legs)
        return obj

    # ------------------------------------------------------------------ properties
    @property
    def platform(self) -> Platform:
        """The geometry."""
        return self._platform

    @property
    def params(self) -> ModelParams:
        """The frozen parameters."""
        return self._params

    @property
    def legs(self) -> LegInertiaModel:
        """The leg inertia model in use."""
        return self._legs

    def with_params(self, **changes: Any) -> BondGraphModel:
        """A copy with changed parameters (re-validated), e.g. ``with_params(m_u=0, I_b=0)``."""
        return BondGraphModel.from_params(
            self._platform, self._params.replace(**changes), legs=self._custom_legs
        )

    def with_legs(self, legs: LegInertiaModel | None) -> BondGraphModel:
        """A copy with another leg inertia model (None: the papers' legs)."""
        return BondGraphModel.from_params(self._platform, self._params, legs=legs)

    def __repr__(self) -> str:
        return (
            f"BondGraphModel(platform={self._platform.name!r}, legs={type(self._legs).__name__}, "
            f"{self._params!r})"
        )

    # ------------------------------------------------------------------ state helpers
    def state(
        self,
        pose: Pose,
        twist: ArrayLike | None = None,
        currents: ArrayLike | None = None,
    ) -> NDArray[np.float64]:
        """Pack a 19-entry state (see the module docstring for the layout).

        Parameters
        ----------
        pose : Pose (single)
        twist : (6,) [ω, ṫ], rad/s and m/s, default zero
        currents : (6,) A, default the holding currents of ``pose``
        """
        pos, R = self._pose(pose)
        x = np.empty(N_STATE)
        x[POS] = pos
        x[QUAT] = pose.quaternion(scalar_first=True)
        x[TWIST] = 0.0 if twist is None else _vector("twist", twist, 6)
        x[CURRENT] = (
            self.holding_currents(pose) if currents is None else _vector("currents", currents, 6)
        )
        return x

    def pose_of(self, x: ArrayLike) -> Pose:
        """The pose of a state (R from q/|q|)."""
        x = self._check_state(x)
        return Pose.from_matrix(x[POS], bg.rotation_from_quaternion(x[QUAT]))

    def unpack(self, x: ArrayLike) -> tuple[Pose, NDArray[np.float64], NDArray[np.float64]]:
        """(pose, twist (6,), currents (6,)) of a state."""
        x = self._check_state(x)
        return self.pose_of(x), x[TWIST].copy(), x[CURRENT].copy()

    def _check_state(self, x: ArrayLike) -> NDArray[np.float64]:
        x = _vector("state x", x, N_STATE)
        n2 = float(x[QUAT] @ x[QUAT])
        if n2 < 1e-24:
            raise StateError(f"state quaternion {x[QUAT].tolist()} is zero")
        return x

    def _pose(self, pose: Pose) -> tuple[NDArray, NDArray]:
        if not isinstance(pose, Pose):
            raise StateError(f"expected a hexadyn.Pose, got {type(pose).__name__}")
        return pose.position, pose.rotation

    def leg_kinematics(self, pose: Pose, twist: ArrayLike | None = None) -> bg.LegKinematics:
        """The :class:`~hexadyn.dynamics.leg_motion.LegKinematics` bundle at a pose (batched
        poses allowed when ``twist`` is None)."""
        pos, R = self._pose(pose)
        v = None if twist is None else _vector("twist", twist, 6)
        return bg.leg_kinematics(self._b, self._p, pos, R, v)

    # ------------------------------------------------------------------ the core (complex-safe)
    def _gravity(self, kin: bg.LegKinematics) -> NDArray:
        """Generalised gravity Q_grav (..., 6): platform weight plus the legs' share."""
        Q = self._legs.gravity(kin, self._params.g)
        Q = Q + 0.0  # copy
        Q[..., 5] = Q[..., 5] - self._params.m_p * self._params.g
        return Q

    def _mass(self, kin: bg.LegKinematics, Iw: NDArray | None = None) -> NDArray:
        """Ĩ (..., 6, 6) = blockdiag(I_P,world, m_p E) + Ĩ_legs ([Y12] eq. 17, blockwise)."""
        p = self._params
        if Iw is None:
            Iw = bg.platform_inertia_world(kin.R, p.I_P)
        M = self._legs.virtual_inertia(kin) + 0.0  # a fresh array
        M[..., :3, :3] += Iw
        for k in range(3, 6):
            M[..., k, k] += p.m_p
        return M

    def _bias(self, kin: bg.LegKinematics, Iw: NDArray | None = None) -> NDArray:
        """G_full v (..., 6): [ω × I_P,world ω; 0] + G_legs v."""
        p = self._params
        if Iw is None:
            Iw = bg.platform_inertia_world(kin.R, p.I_P)
        w = kin.omega
        b = self._legs.bias(kin) + 0.0
        b[..., :3] += bg.cross(w, (Iw @ w[..., None])[..., 0])
        return b

    def _friction(self, kin: bg.LegKinematics) -> NDArray:
        """Generalised friction force (..., 6): −R_L K^Lᵀ L̇ − R_θ Σ K^θᵀ θ̇."""
        p = self._params
        Q = -p.R_L * bg.transpose_times(kin.KL, kin.Ldot)
        if p.R_theta != 0.0:
            th = kin.thetadot
            Kth = kin.Ktheta
            Q = Q - p.R_theta * bg.transpose_times(
                Kth.reshape(Kth.shape[:-3] + (18, 6)), th.reshape(th.shape[:-2] + (18,))
            )
        return Q

    def _accel(self, kin: bg.LegKinematics, F: NDArray) -> NDArray:
        """v̇ (..., 6) from Ĩ v̇ = K^Lᵀ F + Q_fric + Q_grav − G v."""
        Iw = bg.platform_inertia_world(kin.R, self._params.I_P)
        rhs = (
            bg.transpose_times(kin.KL, F)
            + self._friction(kin)
            + self._gravity(kin)
            - self._bias(kin, Iw)
        )
        try:
            return np.linalg.solve(self._mass(kin, Iw), rhs[..., None])[..., 0]
        except np.linalg.LinAlgError as exc:
            raise SingularityError(
                "the virtual inertia Ĩ is singular at this state (the leg model's inertia "
                "is not positive definite)"
            ) from exc

    def _rhs_raw(self, x: NDArray, u: NDArray, force_mode: bool = False):
        """dx/dt (..., 19) without checks; complex-safe and batchable. Returns (dx, kin)."""
        q = x[..., QUAT]
        R = bg.rotation_from_quaternion(q)
        v = x[..., TWIST]
        kin = bg.leg_kinematics(self._b, self._p, x[..., POS], R, v)
        p = self._params
        i = x[..., CURRENT]
        F = u if force_mode else p.Kt * i
        dx = np.empty(np.broadcast_shapes(x.shape, u.shape[:-1] + (N_STATE,)), dtype=kin.KL.dtype)
        dx[..., POS] = x[..., VEL]
        dx[..., QUAT] = bg.quaternion_rate(q, x[..., OMEGA])
        dx[..., TWIST] = self._accel(kin, F)
        if force_mode:
            dx[..., CURRENT] = 0.0
        else:
            dx[..., CURRENT] = current_rate(u, i, kin.Ldot, p.La, p.Ra, p.Kt)
        return dx, kin

    def _check_singular(self, KL: NDArray) -> None:
        h = float(_hadamard_ratio(KL))
        if not h >= SINGULAR_HADAMARD:
            raise SingularityError(
                f"leg Jacobian K^L is singular at this state (|det K^L|/Π|K^L_i| = {h:.3e} "
                f"< {SINGULAR_HADAMARD:.0e})"
            )

    # ------------------------------------------------------------------ right-hand sides
    def rhs(self, t: float, x: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
        """dx/dt (19,) for armature voltages ``u`` (6,), V — the form ``solve_ivp`` wants.

        Ĩ v̇ = Σ_i [K^L_iᵀ F_Li + K^θ_iᵀ M_θi] − m_p g e_z − G v (spec yildiz-model.md §4.1,
        the junction equations [Y08] (26)–(33), gyristor with the platform block per errata)
        and La di/dt = V − Ra i − Kt L̇ (§4.1 "Motors"); the quaternion follows q̇ = ½ [0; ω] ⊗ q
        (ω in the base frame, §2.1). Checks only finiteness and singularity (stroke limits
        belong to ``simulate``, errata "The papers' dynamic model").

        Parameters
        ----------
        t : float
            Time, s (unused: the model is autonomous).
        x : array_like, shape (19,)
            [t (m) | quaternion wxyz | ω (rad/s, base frame) | ṫ (m/s) | currents (A)].
        u : array_like, shape (6,)
            Armature voltages, V.

        Returns
        -------
        ndarray, shape (19,)
            dx/dt in the units of x per second.

        Raises
        ------
        StateError
            Non-finite or mis-shaped x or u, or a zero quaternion.
        SingularityError
            K^L singular at the state's pose.
        """
        x = self._check_state(x)
        u = _vector("input u (voltages)", u, N_INPUT)
        dx, kin = self._rhs_raw(x, u)
        self._check_singular(kin.KL)
        return dx

    def rhs_force(self, t: float, x: ArrayLike, F: ArrayLike) -> NDArray[np.float64]:
        """dx/dt (19,) in force mode: leg forces ``F`` (6,), N, replace Kt·i; di/dt = 0.

        The rig's drivers ran in force (current) mode ([Y12] §3). Friction and gravity stay.
        """
        x = self._check_state(x)
        F = _vector("leg forces F", F, N_INPUT)
        dx, kin = self._rhs_raw(x, F, force_mode=True)
        self._check_singular(kin.KL)
        return dx

    def forward_dynamics(
        self, pose: Pose, twist: ArrayLike, leg_forces: ArrayLike
    ) -> NDArray[np.float64]:
        """[ω̇, ẗ] (6,) (rad/s², m/s², base frame) under motor leg forces (6,), N.

        Solves Ĩ v̇ = K^Lᵀ F − R_L K^LᵀL̇ − R_θ ΣK^θᵀθ̇ + Q_grav − G_full v (spec §4.1);
        ``leg_forces`` are the motor forces Kt·i (positive extends the leg); friction and
        gravity are added by the model.
        """
        pos, R = self._pose(pose)
        v = _vector("twist", twist, 6)
        F = _vector("leg_forces", leg_forces, 6)
        kin = bg.leg_kinematics(self._b, self._p, pos, R, v)
        self._check_singular(kin.KL)
        return self._accel(kin, F)

    def _solve_forces(self, kin: bg.LegKinematics, rhs: NDArray) -> NDArray:
        cond, _ = singularity_measures(kin.KL)
        if not cond < SINGULAR_CONDITION:
            raise SingularityError(
                f"leg Jacobian K^L is (near) singular: condition number {float(cond):.3e} >= "
                f"{SINGULAR_CONDITION:.0e}; the leg forces are not determined"
            )
        return np.linalg.solve(kin.KL.T, rhs)

    def inverse_dynamics(
        self, pose: Pose, twist: ArrayLike, accel: ArrayLike
    ) -> NDArray[np.float64]:
        """Motor leg forces F (6,), N, that give the acceleration ``accel`` = [ω̇, ẗ] (6,).

        F = K^L⁻ᵀ (Ĩ v̇ + G_full v − Q_fric − Q_grav).

        Raises
        ------
        SingularityError
            cond(K^L) ≥ hexadyn.kinematics.ik.SINGULAR_CONDITION.
        """
        return self.inverse_dynamics_full(pose, twist, accel).forces

    def inverse_dynamics_full(
        self,
        pose: Pose,
        twist: ArrayLike,
        accel: ArrayLike,
        *,
        current_rate: ArrayLike | None = None,
    ) -> InverseDynamics:
        """Forces (N), currents i = F/Kt (A) and voltages V = Ra i + Kt L̇ + La di/dt (V).

        ``current_rate`` di/dt (6,), A/s, default 0 (steady currents).
        """
        pos, R = self._pose(pose)
        v = _vector("twist", twist, 6)
        a = _vector("accel", accel, 6)
        kin = bg.leg_kinematics(self._b, self._p, pos, R, v)
        rhs = self._mass(kin) @ a + self._bias(kin) - self._friction(kin) - self._gravity(kin)
        F = self._solve_forces(kin, rhs)
        p = self._params
        i = F / p.Kt
        di = None if current_rate is None else _vector("current_rate", current_rate, 6)
        V = steady_voltage(i, kin.Ldot, p.Ra, p.Kt, p.La, di)
        return InverseDynamics(F, i, V)

    # ------------------------------------------------------------------ statics
    def holding_forces(self, pose: Pose) -> NDArray[np.float64]:
        """Leg forces (6,), N, that hold ``pose`` at rest: K^Lᵀ F = −Q_grav."""
        return self.inverse_dynamics(pose, np.zeros(6), np.zeros(6))

    def holding_currents(self, pose: Pose) -> NDArray[np.float64]:
        """Currents (6,), A, that hold ``pose`` at rest: F/Kt."""
        return self.holding_forces(pose) / self._params.Kt

    def holding_voltages(self, pose: Pose) -> NDArray[np.float64]:
        """Static-equilibrium armature voltages (6,), V: Ra·i_hold (spec §6.1; 3.357 V)."""
        return self._params.Ra * self.holding_currents(pose)

    def generalized_gravity(self, pose: Pose) -> NDArray[np.float64]:
        """Q_grav (6,) or (N, 6) = −∇V on the twist, N·m | N (platform + legs)."""
        pos, R = self._pose(pose)
        return self._gravity(bg.leg_kinematics(self._b, self._p, pos, R))

    # ------------------------------------------------------------------ inertia terms
    def virtual_inertia(self, pose: Pose) -> NDArray[np.float64]:
        """Ĩ = T_Iᵀ I T_I (6, 6) or (N, 6, 6) for a batched pose, [Y12] eq. (17) (blockwise).

        Over v = [ω, ṫ]: kg·m² (ω–ω), kg·m (cross), kg (ṫ–ṫ).
        """
        pos, R = self._pose(pose)
        M = self._mass(bg.leg_kinematics(self._b, self._p, pos, R))
        return 0.5 * (M + np.swapaxes(M, -1, -2))  # exactly symmetric (round-off of R I_P Rᵀ)

    def gyristor(self, pose: Pose, twist: ArrayLike) -> NDArray[np.float64]:
        """G_full = T_Iᵀ I Ṫ_I + blockdiag([ω]× I_P,world, 0) (6, 6), [Y12] eqs. (18)–(21).

        So that Ĩ v̇ = Q − G_full v and dĨ/dt = G_full + G_fullᵀ (errata).
        """
        kin = self.leg_kinematics(pose, twist)
        p = self._params
        return bg.platform_gyristor(kin.R, p.I_P, kin.omega) + self._legs.gyristor(kin)

    def inertial_velocity_matrix(self, pose: Pose) -> NDArray[np.float64]:
        """T_I (30, 6) at a pose ([Y12] eqs. 13–16)."""
        kin = self.leg_kinematics(pose)
        return bg.inertial_velocity_matrix(kin.KL, kin.Ktheta)

    def inertial_velocity_matrix_rate(self, pose: Pose, twist: ArrayLike) -> NDArray[np.float64]:
        """Ṫ_I (30, 6) along the twist, analytic."""
        kin = self.leg_kinematics(pose, twist)
        return bg.inertial_velocity_matrix_rate(kin.KL_dot(), kin.Ktheta_dot())

    def inertia_matrix(self, pose: Pose) -> NDArray[np.float64]:
        """The papers' 30 × 30 diagonal inertia I at a pose (PaperLegs parameters).

        I = diag(m_u, I_b E₃ (per leg), R I_P Rᵀ, m_p E₃), kg and kg m² (spec §4.1,
        [Y08] (15)–(20), [Y12] (13)–(18)); returns ndarray, shape (30, 30).
        """
        _, R = self._pose(pose)
        p = self._params
        return bg.inertia_matrix(R, p.I_P, p.m_p, p.m_u, p.I_b)

    # ------------------------------------------------------------------ energy and power
    def energy(self, x: ArrayLike) -> Energy:
        """Kinetic ½vᵀĨv, potential (zero at z = 0) and magnetic ½La Σi² energy, J.

        ``x`` : state, shape (19,). The potential is V = m_p g t_z + Σ m_g g (b_iz + c_g L_i
        s_iz) (spec §4.1, gravity from one potential); returns :class:`Energy` (floats, J).
        """
        x = self._check_state(x)
        R = bg.rotation_from_quaternion(x[QUAT])
        v = x[TWIST]
        kin = bg.leg_kinematics(self._b, self._p, x[POS], R, v)
        p = self._params
        Iw = bg.platform_inertia_world(R, p.I_P)
        w, td = v[:3], v[3:]
        T = 0.5 * (w @ Iw @ w + p.m_p * td @ td) + float(self._legs.kinetic_energy(kin))
        U = p.m_p * p.g * x[2] + float(self._legs.potential_energy(kin, p.g))
        i = x[CURRENT]
        return Energy(float(T), float(U), float(0.5 * p.La * i @ i))

    def power(self, x: ArrayLike, u: ArrayLike) -> Power:
        """Input Σ V·i, resistive Ra Σ i², friction R_L ΣL̇² + R_θ Σ|θ̇|², W.

        ``x`` : state, shape (19,); ``u`` : voltages, shape (6,), V. Along :meth:`rhs`,
        dE/dt = input − resistive − friction exactly (the power balance of spec §4.1 / errata
        "power-balance test"); returns :class:`Power` (floats, W).
        """
        x = self._check_state(x)
        u = _vector("input u (voltages)", u, N_INPUT)
        R = bg.rotation_from_quaternion(x[QUAT])
        kin = bg.leg_kinematics(self._b, self._p, x[POS], R, x[TWIST])
        p = self._params
        i = x[CURRENT]
        fric = p.R_L * float(kin.Ldot @ kin.Ldot) + p.R_theta * float(np.sum(kin.thetadot**2))
        return Power(float(u @ i), float(p.Ra * i @ i), fric)

    def power_force(self, x: ArrayLike, F: ArrayLike) -> Power:
        """Powers in force mode (:meth:`rhs_force`), W: input = Σ F_i L̇_i (mechanical),
        resistive = 0, friction as in :meth:`power`. Then d(kinetic + potential)/dt =
        input − dissipation (the currents, hence the magnetic energy, stay constant)."""
        x = self._check_state(x)
        F = _vector("leg forces F", F, N_INPUT)
        R = bg.rotation_from_quaternion(x[QUAT])
        kin = bg.leg_kinematics(self._b, self._p, x[POS], R, x[TWIST])
        p = self._params
        fric = p.R_L * float(kin.Ldot @ kin.Ldot) + p.R_theta * float(np.sum(kin.thetadot**2))
        return Power(float(F @ kin.Ldot), 0.0, fric)

    # ------------------------------------------------------------------ linearisation
    def state_matrix(self, pose: Pose) -> NDArray[np.float64]:
        """The papers' Φ (12, 12) over [ω, ṫ, i] at rest at ``pose`` ([Y12] eq. 52, spec §5)."""
        from hexadyn.dynamics.linearize import state_matrix

        return state_matrix(self, pose)

    def input_matrix(self, pose: Pose | None = None) -> NDArray[np.float64]:
        """The voltage input matrix (12, 6) = [0; E₆/La] of Φ (spec §5)."""
        from hexadyn.dynamics.linearize import input_matrix

        return input_matrix(self, pose)

    def linearize(self, x: ArrayLike, u: ArrayLike) -> tuple[NDArray, NDArray]:
        """Full linearisation (A (18, 18), B (18, 6)) over [δt, δφ, ω, ṫ, i] (spec §5)."""
        from hexadyn.dynamics.linearize import linearize

        return linearize(self, x, u)

    def jacobian(self, t: float, x: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
        """∂rhs/∂x (19, 19) at (x, u), exact (complex step); for stiff integrators."""
        from hexadyn.dynamics.linearize import jacobian

        return jacobian(self, x, u)
