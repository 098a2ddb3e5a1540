"""The actuator side of :class:`hexadyn.BondGraphModel` (docs/actuators.md): which actuator
drives the legs, the state layout it gives, and the message for the methods whose compiled
kernels model only the linear DC motor."""

from __future__ import annotations

from hexadyn.actuators import Actuator, LinearDCMotor
from hexadyn.dynamics.state import STATE_NAMES


class ActuatorMixin:
    """Actuator properties of the model (``_actuator``, ``_params`` set by the model)."""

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
        """The legs' actuator (docs/actuators.md); default the parameters' linear DC motor."""
        if self._actuator is None:
            p = self._params
            return LinearDCMotor(p.La, p.Ra, p.Kt)
        return self._actuator

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the state entries: pose, twist, then every leg's actuator flow states
        and effort states (the default linear motor: STATE_NAMES, 19 entries)."""
        return STATE_NAMES[:13] + self.actuator.state_names()

    def _foreign_msg(self, what: str) -> str:
        return (
            f"{what}: the compiled voltage-mode kernels model the linear DC motor; this "
            f"model's actuator is {self._actuator.kind!r}: derive its equations with "
            "hexadyn.bondgraph.derive(hexadyn.bondgraph.stewart_graph(model, 'full'))"
        )
