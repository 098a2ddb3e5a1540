"""The actuator side of :class:`hexadyn.BondGraphModel` (docs/actuators.md): which actuator
drives the legs, the state layout it gives, and the message for the methods whose compiled
kernels model only the linear DC motor."""

from __future__ import annotations

from typing import Any

from hexadyn.actuators import Actuator, IdealForce, LinearDCMotor, from_table
from hexadyn.dynamics.state import STATE_NAMES
from hexadyn.errors import ParameterError


def actuator_of(platform, actuator, overrides: dict[str, Any]):
    """(actuator, parameter overrides): the given actuator or the file's ``[actuator]``
    table; a linear DC motor's La, Ra, Kt join the overrides (the compiled model's motor)."""
    if actuator is None and "type" in platform.params.get("actuator", {}):
        actuator = from_table(platform.params["actuator"])
    if isinstance(actuator, LinearDCMotor):
        overrides = {**actuator.as_params(), **overrides}
    return actuator, overrides


class ActuatorMixin:
    """Actuator properties of the model (``_actuator``, ``_params`` set by the model)."""

    def _set_actuator(self, actuator: Actuator | None) -> None:
        if actuator is not None and not isinstance(actuator, Actuator):
            raise ParameterError(
                f"actuator must be one of hexadyn.actuators (LinearDCMotor, BallScrew, "
                f"Hydraulic, SeriesCompliance, IdealForce), got {type(actuator).__name__}"
            )
        self._actuator = actuator
        #: the compiled kernels describe this actuator (the linear motor, the force source)
        self._native = getattr(actuator, "kind", "linear-dc") in ("linear-dc", "force")

    def with_actuator(self, actuator: Actuator | None):
        """A copy with another actuator (None: the linear DC motor of the parameters)."""
        return type(self).from_params(
            self._platform,
            self._params,
            legs=self._custom_legs,
            payload=self._payload,
            actuator=actuator,
        )

    @property
    def actuator(self) -> Actuator:
        """The legs' actuator (docs/actuators.md); default the parameters' linear DC motor
        (a force source where the rig gives no motor constants)."""
        if self._actuator is None:
            p = self._params
            if p.La is None or p.Ra is None or p.Kt is None:
                return IdealForce()
            return LinearDCMotor(p.La, p.Ra, p.Kt)
        return self._actuator

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the entries of the state x that this model's methods take.

        For the actuators the compiled kernels model — the linear DC motor and the force
        source :class:`~hexadyn.actuators.IdealForce`, given or by default — the 19 entries of
        STATE_NAMES (pose, twist, currents last): ``state``, ``rhs``, ``rhs_force``,
        ``jacobian`` and ``simulate`` all take them; under a force source the currents are
        inert (di/dt = 0), and the derived force graph leaves them out (its state is
        ``state_names[:13]``). For the other actuators, the layout of the actuator's derived
        equations: pose, twist, then every leg's flow states and effort states
        (docs/actuators.md, "State layout").
        """
        if self._native:
            return STATE_NAMES
        return STATE_NAMES[:13] + self._actuator.state_names()

    def _check_native(self, what: str, mode: int = 0) -> None:
        """ParameterError where a voltage-mode (mode 0) method meets a foreign actuator."""
        if not self._native and mode == 0:
            raise ParameterError(self._foreign_msg(what))

    def _foreign_msg(self, what: str) -> str:
        return (
            f"{what}: the compiled voltage-mode kernels model the linear DC motor; this "
            f"model's actuator is {self._actuator.kind!r}: use its derived equations "
            "(hexadyn.analysis.operating_point: equilibrium, linearize, derived_model; "
            "docs/actuators.md)"
        )
