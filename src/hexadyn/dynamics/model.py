"""The papers' dynamic model as one object: :class:`BondGraphModel` (docs/model.md).

The 19-entry state x = [t (m) | quaternion w, x, y, z (scalar first) | ω (rad/s, base frame)
| ṫ (m/s) | i (A)] and its slice constants (POS, QUAT, OMEGA, VEL, TWIST, CURRENT) are those
of :mod:`hexadyn.dynamics.state`, re-exported here; R is built from q/|q| (the state is never
renormalised inside ``rhs``).

Equations (docs/model.md §4–§9): Ĩ v̇ = K^Lᵀ (Kt i − R_L L̇) − R_θ Σ_i K^θ_iᵀ θ̇_i + Q_grav −
G_full v, La di/dt = V − Ra i − Kt L̇, q̇ = ½ [0; ω] ⊗ q, with Ĩ = T_Iᵀ I T_I ([Y12] eq. 17),
G_full = T_Iᵀ I Ṫ_I + blockdiag([ω]× I_P,world, 0) (eqs. 18–21), Q_grav = −∇V. Energy balance:
d/dt (T + V + ½ La Σ i²) = Σ V_i i_i − Ra Σ i² − R_L Σ L̇² − R_θ Σ |θ̇|².

Every number comes from the numba kernels of :mod:`hexadyn.dynamics.model_kernels` (one
assembly for both leg models, :mod:`hexadyn.dynamics.leg_kernels`); the methods check their
arguments cheaply and turn the kernels' status codes into hexadyn errors. The methods live
by concept: the right-hand sides and the inverse dynamics here, energies and powers in
:mod:`~hexadyn.dynamics.model_energy`, Jacobians and linearisations in
:mod:`~hexadyn.dynamics.model_linearization`, statics and Ĩ in
:mod:`~hexadyn.dynamics.model_statics`, the bond-graph matrices in
:mod:`~hexadyn.dynamics.model_matrices`, the actuator in :mod:`~hexadyn.dynamics.model_actuator`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hexadyn.dynamics.leg_motion as bg
import hexadyn.dynamics.model_batch as batch
import hexadyn.dynamics.model_kernels as K
from hexadyn.actuators import Actuator, LinearDCMotor
from hexadyn.dynamics.leg_inertia import PaperLegs
from hexadyn.dynamics.model_actuator import ActuatorMixin, actuator_of
from hexadyn.dynamics.model_energy import EnergyPowerMixin
from hexadyn.dynamics.model_entries import EP, FORCE_ARGS, VOLTAGE_ARGS, raise_status
from hexadyn.dynamics.model_linearization import LinearizationMixin
from hexadyn.dynamics.model_matrices import BondGraphMatricesMixin
from hexadyn.dynamics.model_statics import StaticsMixin
from hexadyn.dynamics.motors import steady_voltage
from hexadyn.dynamics.params import (
    BAD_LAYOUT,
    DATA_PLATFORM,
    DATA_PRM,
    PARAM_NAMES,
    SINGULAR_KL,
    ModelParams,
    pack,
)
from hexadyn.dynamics.payload import Payload, rigid_body
from hexadyn.dynamics.state import (
    CURRENT,
    INPUT_NAMES,
    N_INPUT,
    N_STATE,
    OMEGA,
    POS,
    QUAT,
    STATE_NAMES,
    TWIST,
    VEL,
    Energy,
    InverseDynamics,
    Power,
)
from hexadyn.dynamics.state import contiguous as _contiguous
from hexadyn.dynamics.state import vector as _vector
from hexadyn.dynamics.two_body import TwoBodyLegs
from hexadyn.errors import GeometryError, ParameterError, SingularityError, StateError
from hexadyn.geometry.platform import Platform
from hexadyn.legs import UPSLegs
from hexadyn.pose import Pose

__all__ = [
    "CURRENT",
    "INPUT_NAMES",
    "N_INPUT",
    "N_STATE",
    "OMEGA",
    "POS",
    "QUAT",
    "SINGULAR_HADAMARD",
    "STATE_NAMES",
    "SUPPORTED_LEGS",
    "TWIST",
    "VEL",
    "BondGraphModel",
    "Energy",
    "InverseDynamics",
    "Power",
]

#: rhs raises SingularityError where |det K^L| / Π_i |K^L_i| (Hadamard ratio, 1 for
#: orthogonal rows, 0 at a singularity) falls below this value: singular to working precision
SINGULAR_HADAMARD = K.SINGULAR_HADAMARD

#: the leg models the kernels evaluate
SUPPORTED_LEGS = (PaperLegs, TwoBodyLegs)

_F64 = np.dtype(np.float64)


class BondGraphModel(
    ActuatorMixin,
    BondGraphMatricesMixin,
    EnergyPowerMixin,
    LinearizationMixin,
    StaticsMixin,
):
    """The papers' bond-graph dynamic model with DC motors, friction and gravity.

    Parameters
    ----------
    platform : hexadyn.Platform
        Geometry with UPS legs. Its ``params["model"]`` (the ``[model]`` table of a preset
        or file) supplies the parameters; a ``[two_body_legs]`` table picks two-body legs.
    legs : PaperLegs or TwoBodyLegs, optional
        The leg model (docs/model.md §4, docs/two-body-leg.md). Default: :class:`PaperLegs`
        built from m_u, I_b, m_g, c_g (and rebuilt by :meth:`with_params`). A model given
        here is kept as is; m_u, I_b, m_g, c_g then do not enter (R_L and R_theta still do).
    **param_overrides
        Any :class:`ModelParams` field (m_p, I_P, m_u, I_b, m_g, c_g, R_L, R_theta, La, Ra,
        Kt, g, gravity), overriding the platform's values.
    actuator : hexadyn.actuators.Actuator, optional
        The legs' actuator (docs/actuators.md); default the file's ``[actuator]`` or the
        linear motor of La, Ra, Kt. Other actuators' equations: ``hexadyn.bondgraph.derive``.

    The platform's COM offset (:attr:`Platform.com`) and a ``[payload]`` table of its file
    enter the rigid body the kernels integrate (:meth:`with_payload` changes the payload).

    Raises
    ------
    ParameterError
        A missing, unknown or out-of-range parameter; a leg model other than PaperLegs and
        TwoBodyLegs.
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
        legs: PaperLegs | TwoBodyLegs | None = None,
        actuator: Actuator | None = None,
        **param_overrides: Any,
    ) -> None:
        actuator, param_overrides = actuator_of(platform, actuator, param_overrides)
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
        if legs is None and "two_body_legs" in platform.params:  # the file picks the legs
            legs = TwoBodyLegs.from_table(platform.params["two_body_legs"])
        payload = None
        if "payload" in platform.params:  # the file's [payload] table
            payload = Payload(**platform.params["payload"])
        self._init(platform, params, legs, payload, actuator)

    def _init(
        self, platform: Platform, params: ModelParams, legs, payload=None, actuator=None
    ) -> None:
        self._set_actuator(actuator)
        if legs is not None and not isinstance(legs, SUPPORTED_LEGS):
            raise ParameterError(
                "BondGraphModel evaluates the papers' legs (hd.PaperLegs) and two-body legs "
                f"(hd.TwoBodyLegs) in its compiled kernels; got legs={type(legs).__name__}"
            )
        if payload is not None and not isinstance(payload, Payload):
            raise ParameterError(f"payload must be a hexadyn.Payload, got {type(payload).__name__}")
        self._platform = platform
        self._params = params
        self._payload = payload
        self._custom_legs = legs
        if isinstance(legs, TwoBodyLegs):
            legs = legs.bind(platform)
        try:
            self._legs = legs if legs is not None else PaperLegs.from_params(params)
        except ParameterError as exc:  # name the platform
            raise ParameterError(f"platform {platform.name!r}: {exc}") from exc
        self._b = np.array(platform.base_points, dtype=float)
        self._p = np.array(platform.platform_points, dtype=float)
        body = {"com": platform.com, "payload": payload}
        if isinstance(self._legs, TwoBodyLegs):
            self._data = pack(self._b, self._p, params, leg_table=self._legs.leg_table(), **body)
        else:
            self._data = pack(self._b, self._p, params, papers_legs=self._legs, **body)
        # the rigid body the kernels see: mass (kg), COM (m) and inertia (kg m²), platform frame
        self._body = rigid_body(params.m_p, platform.com, params.I_P, payload)
        self._ws = np.zeros(K.N_WS)
        self._motor = params.has_motor

    @classmethod
    def from_params(
        cls,
        platform: Platform,
        params: ModelParams,
        *,
        legs: PaperLegs | TwoBodyLegs | None = None,
        actuator: Actuator | None = None,
        payload: Payload | None = None,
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
        if isinstance(actuator, LinearDCMotor):
            params = params.replace(**actuator.as_params())
        obj._init(platform, params, legs, payload, actuator)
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
    def payload(self) -> Payload | None:
        """The payload fixed to the platform, or None."""
        return self._payload

    @property
    def rigid_body(self) -> tuple[float, NDArray[np.float64], NDArray[np.float64]]:
        """(mass kg, COM (3,) m, inertia about the COM (3, 3) kg m²) of the platform with its
        payload, in the platform frame: what the kernels integrate."""
        m, c, inertia = self._body
        return m, c.copy(), inertia.copy()

    @property
    def legs(self) -> PaperLegs | TwoBodyLegs:
        """The leg model in use."""
        return self._legs

    @property
    def kernel_data(self) -> NDArray[np.float64]:
        """The packed data vector the kernels read (:func:`hexadyn.dynamics.params.pack`)."""
        return self._data

    @property
    def kernel_args(self) -> tuple[NDArray, NDArray, NDArray]:
        """(base points (6, 3), platform points (6, 3), parameters ``prm``): the ``b, p, prm``
        arguments of :mod:`hexadyn.dynamics.model_kernels` (e.g. inside other numba code)."""
        d = self._data
        b, p = d[:DATA_PLATFORM].reshape(6, 3), d[DATA_PLATFORM:DATA_PRM].reshape(6, 3)
        return b, p, d[DATA_PRM:]

    def with_params(self, **changes: Any) -> BondGraphModel:
        """A copy with changed parameters (re-validated), e.g. ``with_params(m_u=0, I_b=0)``."""
        return BondGraphModel.from_params(
            self._platform,
            self._params.replace(**changes),
            legs=self._custom_legs,
            actuator=self._actuator,
            payload=self._payload,
        )

    def with_legs(self, legs: PaperLegs | TwoBodyLegs | None) -> BondGraphModel:
        """A copy with another leg model (None: the papers' legs from the parameters)."""
        return BondGraphModel.from_params(
            self._platform,
            self._params,
            legs=legs,
            payload=self._payload,
            actuator=self._actuator,
        )

    def with_payload(self, payload: Payload | None) -> BondGraphModel:
        """A copy carrying ``payload`` (a :class:`hexadyn.Payload`; None removes it). The
        platform and its parameters are unchanged; the kernels integrate the combined rigid
        body (:func:`hexadyn.dynamics.payload.rigid_body`)."""
        return BondGraphModel.from_params(
            self._platform,
            self._params,
            legs=self._custom_legs,
            payload=payload,
            actuator=self._actuator,
        )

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
        currents : (6,) A, default the holding currents of ``pose`` (0 for a model without
            motor constants, which runs in force mode only)
        """
        pos, _ = self._pose(pose)
        x = np.empty(N_STATE)
        x[POS] = pos
        x[QUAT] = pose.quaternion(scalar_first=True)
        x[TWIST] = 0.0 if twist is None else _vector("twist", twist, 6)
        if currents is not None:
            x[CURRENT] = _vector("currents", currents, 6)
        else:  # without motor constants (force mode only) the currents do not enter: 0
            x[CURRENT] = self.holding_currents(pose) if self._motor else 0.0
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

    @staticmethod
    def _pose(pose: Pose) -> tuple[NDArray, NDArray]:
        if not isinstance(pose, Pose):
            raise StateError(f"expected a hexadyn.Pose, got {type(pose).__name__}")
        return pose.position, pose.rotation

    def leg_kinematics(self, pose: Pose, twist: ArrayLike | None = None) -> bg.LegKinematics:
        """The :class:`~hexadyn.dynamics.leg_motion.LegKinematics` bundle at a pose (batched
        poses allowed when ``twist`` is None)."""
        pos, R = self._pose(pose)
        v = None if twist is None else _vector("twist", twist, 6)
        return bg.leg_kinematics(self._b, self._p, pos, R, v)

    # ------------------------------------------------------------------ errors
    def _fail(self, st: int, a, b, names: tuple[str, str], pose=None) -> None:
        """Raise the hexadyn error of kernel status ``st`` for the arguments (a, b) named
        ``names``; ``pose`` ((t, R) or a state) locates a singular leg spin."""
        raise_status(st, float(self._ws[0]), a, b, names, lambda: self._spin_error(pose))

    def _spin_error(self, pose) -> None:
        if isinstance(pose, tuple):
            t, R = pose
        else:
            x = np.asarray(pose)
            t, R = x[POS], bg.rotation_from_quaternion(x[QUAT])
        S = np.asarray(t) + self._p @ np.asarray(R).T - self._b
        self._legs.check_spin(S / np.linalg.norm(S, axis=1)[:, None])

    def _state_call(self, name: str, x, u, mode: int, out, names: tuple[str, str]):
        """``out`` (an array, or a tuple of arrays) from the entry point ``name`` at (x, u):
        the compiled entry for float64 arrays, the kernel itself after conversion else."""
        self._check_native(name, mode)
        outs = out if isinstance(out, tuple) else (out,)
        st = BAD_LAYOUT
        try:
            if x.dtype is _F64 and u.dtype is _F64:
                st = getattr(EP, name)(x, u, self._data, mode, *outs, self._ws)
        except (AttributeError, TypeError):  # not an ndarray (a list, ...)
            pass
        if st == BAD_LAYOUT:  # convert: C-contiguous float64 of the right shape
            x = _contiguous(names[0], x, (N_STATE,))
            u = _contiguous(names[1], u, (N_INPUT,))
            st = EP.kernel(name)(x, u, self._data, mode, *outs, self._ws)
        if st:
            self._fail(st, x, u, names, x)
        return out

    # ------------------------------------------------------------------ right-hand sides
    def rhs(self, t: float, x: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
        """dx/dt (19,) for armature voltages ``u`` (6,), V — the form ``solve_ivp`` wants.

        Ĩ v̇ = Σ_i [K^L_iᵀ F_Li + K^θ_iᵀ M_θi] − m_p g e_z − G v (the junction equations
        [Y08] (26)–(33), gyristor with the platform block, docs/model.md §8) and
        La di/dt = V − Ra i − Kt L̇ (docs/model.md §7); the quaternion follows
        q̇ = ½ [0; ω] ⊗ q (ω in the base frame). Checks only finiteness and singularity
        (stroke limits belong to ``simulate``).

        Parameters
        ----------
        t : float
            Time, s (unused: the model is autonomous).
        x : array_like, shape (19,)
            [t (m) | quaternion wxyz | ω (rad/s, base frame) | ṫ (m/s) | currents (A)].
        u : array_like, shape (6,)
            Armature voltages, V.

        Returns dx/dt (19,) in the units of x per second.

        Raises
        ------
        StateError
            Non-finite or mis-shaped x or u, or a zero quaternion.
        SingularityError
            K^L singular at the state's pose (or Ĩ not positive definite, a leg of zero
            length, a two-body leg along its first universal-joint axis).
        """
        if not self._motor:
            self._params.require_motor("rhs (voltage mode)")
        dx = np.empty(N_STATE)
        try:
            if (
                x.dtype is _F64 is u.dtype
                and self._native
                and not EP.rhs(x, u, self._data, 0, dx, self._ws)
            ):
                return dx
        except (AttributeError, TypeError):  # not an ndarray: converted below
            pass
        return self._state_call("rhs", x, u, 0, dx, VOLTAGE_ARGS)

    def rhs_force(self, t: float, x: ArrayLike, F: ArrayLike) -> NDArray[np.float64]:
        """dx/dt (19,) in force mode: leg forces ``F`` (6,), N, replace Kt·i; di/dt = 0.

        The rig's drivers ran in force (current) mode ([Y12] §3). Friction and gravity stay.
        """
        dx = np.empty(N_STATE)
        try:
            if x.dtype is _F64 is F.dtype and not EP.rhs(x, F, self._data, 1, dx, self._ws):
                return dx
        except (AttributeError, TypeError):
            pass
        return self._state_call("rhs", x, F, 1, dx, FORCE_ARGS)

    def rhs_aug(self, x: ArrayLike, u: ArrayLike, mode: int = 0) -> NDArray[np.float64]:
        """[dx/dt (19), P_in, P_diss] (21,) (W): the rhs plus the energy rates that
        :func:`hexadyn.simulate` integrates; mode 0 voltages (P_in = Σ V i, P_diss =
        Ra Σ i² + friction), 1 leg forces (P_in = Σ F L̇, P_diss = friction)."""
        names = FORCE_ARGS if mode else VOLTAGE_ARGS
        if not mode:
            self._params.require_motor("rhs_aug (voltage mode)")
        return self._state_call("rhs_aug", x, u, int(mode), np.empty(N_STATE + 2), names)

    def rhs_batch(self, X: ArrayLike, U: ArrayLike, *, mode: str = "voltage") -> NDArray:
        """dx/dt (N, 19) for states X (N, 19) and inputs U (N, 6) or (6,) (voltages, or leg
        forces with ``mode="force"``), threaded over N.

        Raises the error of the first bad row (its index in the message).
        """
        if mode == "voltage":
            self._params.require_motor("rhs_batch (voltage mode)")
        return batch.rhs(self, X, U, mode)

    def forward_dynamics(
        self, pose: Pose, twist: ArrayLike, leg_forces: ArrayLike
    ) -> NDArray[np.float64]:
        """[ω̇, ẗ] (6,) (rad/s², m/s², base frame) under motor leg forces (6,), N.

        Solves Ĩ v̇ = K^Lᵀ F − R_L K^LᵀL̇ − R_θ ΣK^θᵀθ̇ + Q_grav − G_full v (docs/model.md
        §8); ``leg_forces`` are the motor forces Kt·i (positive extends the leg); friction
        and gravity are added by the model.
        """
        if not isinstance(pose, Pose):
            raise StateError(f"expected a hexadyn.Pose, got {type(pose).__name__}")
        out = np.empty(6)
        t, R = pose.position, pose.rotation
        st = BAD_LAYOUT
        try:
            if twist.dtype is _F64 and leg_forces.dtype is _F64 and t.ndim == 1:
                st = EP.forward(t, R, twist, leg_forces, self._data, out, self._ws)
        except (AttributeError, TypeError):
            pass
        if st == BAD_LAYOUT:
            if pose.is_batch:
                raise StateError("forward_dynamics takes a single pose")
            twist = _contiguous("twist", twist, (6,))
            leg_forces = _contiguous("leg_forces", leg_forces, (6,))
            t, R = np.ascontiguousarray(t), np.ascontiguousarray(R)
            st = EP.kernel("forward")(t, R, twist, leg_forces, self._data, out, self._ws)
        if st:
            self._fail(st, twist, leg_forces, ("twist", "leg_forces"), (t, R))
        return out

    def inverse_dynamics(
        self, pose: Pose, twist: ArrayLike, accel: ArrayLike
    ) -> NDArray[np.float64]:
        """Motor leg forces F (6,), N, that give the acceleration ``accel`` = [ω̇, ẗ] (6,).

        F = K^L⁻ᵀ (Ĩ v̇ + G_full v − Q_fric − Q_grav).

        Raises
        ------
        SingularityError
            cond(K^L) ≥ :data:`hexadyn.kinematics.workspace.SINGULAR_CONDITION`.
        """
        return self._inverse(pose, twist, accel)[0]

    def _inverse(self, pose: Pose, twist: ArrayLike, accel: ArrayLike):
        """(F, L̇) of :meth:`inverse_dynamics` (each (6,))."""
        t, R = self._pose(pose)
        if pose.is_batch:
            raise StateError("inverse_dynamics takes a single pose")
        v = _vector("twist", twist, 6)
        a = _vector("accel", accel, 6)
        F, Ld = np.empty(6), np.empty(6)
        st = BAD_LAYOUT
        try:
            st = EP.inverse(t, R, v, a, self._data, F, Ld, self._ws)
        except TypeError:
            pass
        if st == BAD_LAYOUT:
            t, R = np.ascontiguousarray(t), np.ascontiguousarray(R)
            st = EP.kernel("inverse")(t, R, v, a, self._data, F, Ld, self._ws)
        if st == SINGULAR_KL:
            raise SingularityError(
                f"leg Jacobian K^L is (near) singular: condition number {self._ws[0]:.3e} >= "
                f"{K.SINGULAR_CONDITION:.0e}; the leg forces are not determined"
            )
        if st:
            self._fail(st, v, a, ("twist", "accel"), (t, R))
        return F, Ld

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
        self._params.require_motor("inverse_dynamics_full")
        F, Ld = self._inverse(pose, twist, accel)
        p = self._params
        i = F / p.Kt
        di = None if current_rate is None else _vector("current_rate", current_rate, 6)
        V = steady_voltage(i, Ld, p.Ra, p.Kt, p.La, di)
        return InverseDynamics(F, i, V)
