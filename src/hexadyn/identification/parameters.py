"""The parameters an identification estimates, by name, and where they live in the model.

Names (SI): the platform's COM c_x, c_y, c_z (platform frame, m; ``Platform.com``), the
``[model]`` parameters m_p, the six entries I_xx, I_xy, I_xz, I_yy, I_yz,
I_zz of I_P (platform frame, about the COM; "I_P" stands for all six), m_u, I_b, m_g, c_g
(the papers' legs), R_L, R_theta, La, Ra, Kt; with two-body legs the
:class:`hexadyn.TwoBodyLegs` parameters (cyl_mass, cyl_com, ..., one value for all six legs)
instead of m_u … c_g. g is not estimated (it is known where the rig stands).

:class:`ParameterSpace` writes a set of values into a copy of the model's packed kernel data
(:mod:`hexadyn.dynamics.params`), so that the regressor's θ and the replays see exactly the
model's parameter slots, and builds the final model through the validated constructors.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
from numpy.typing import NDArray

from hexadyn.dynamics import params as P
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.dynamics.payload import rigid_body
from hexadyn.dynamics.regressor import INERTIA_ENTRIES, linear_parameters
from hexadyn.dynamics.two_body import PARAMETER_NAMES as TWO_BODY_NAMES
from hexadyn.dynamics.two_body import TwoBodyLegs
from hexadyn.errors import ParameterError
from hexadyn.parameters import PARAM_UNITS

__all__ = ["MOTOR", "ParameterSpace", "unit_of"]

MOTOR = ("La", "Ra", "Kt")
#: the platform's COM in the platform frame, m (Platform.com)
COM_NAMES = ("c_x", "c_y", "c_z")
_PAPER_LEG = ("m_u", "I_b", "m_g", "c_g")
_SCALAR_SLOTS = {
    "m_p": P.M_P,
    "m_u": P.M_U,
    "I_b": P.I_B,
    "m_g": P.M_G,
    "c_g": P.C_G,
    "R_L": P.R_L,
    "R_theta": P.R_THETA,
    "La": P.LA,
    "Ra": P.RA,
    "Kt": P.KT,
}


def unit_of(name: str) -> str:
    """The SI unit of a parameter name."""
    if name in INERTIA_ENTRIES:
        return "kg m^2"
    if name in COM_NAMES:
        return "m"
    if name in PARAM_UNITS:
        return PARAM_UNITS[name]
    if name.endswith("_com") or name.endswith("_length"):
        return "m"
    if name.endswith("_mass"):
        return "kg"
    return "kg m^2"


class ParameterSpace:
    """The named parameters of ``model`` to estimate (module docstring).

    Raises
    ------
    ParameterError
        An unknown name, g, a name twice, or a leg parameter of the other leg model.
    """

    def __init__(self, model, names) -> None:
        if isinstance(names, str):
            names = [names]
        self.model = model
        self.two_body = isinstance(model.legs, TwoBodyLegs)
        out: list[str] = []
        for n in names:
            parts = list(INERTIA_ENTRIES) if n == "I_P" else [n]
            for k in parts:
                self._check(k)
                if k in out:
                    raise ParameterError(f"parameter {k!r} is named twice")
                out.append(k)
        if not out:
            raise ParameterError("name at least one parameter to identify")
        self.names = out

    def _check(self, name: str) -> None:
        allowed = ["m_p", *COM_NAMES, *INERTIA_ENTRIES, "R_L", "R_theta", *MOTOR]
        allowed += list(TWO_BODY_NAMES) if self.two_body else list(_PAPER_LEG)
        if name == "g":
            raise ParameterError("g is not identified: it is known where the rig stands")
        if name in MOTOR and getattr(self.model.params, name) is None:
            raise ParameterError(
                f"{name} is not identified: this rig has no DC motor constants (its legs are "
                "driven by forces); measure the leg forces and leave La, Ra, Kt out"
            )
        if name not in allowed:
            other = "two-body" if name in TWO_BODY_NAMES else "papers'"
            hint = (
                f" (a {other} leg parameter: this model has "
                f"{'two-body' if self.two_body else 'the papers'} legs)"
                if name in TWO_BODY_NAMES or name in _PAPER_LEG
                else ""
            )
            raise ParameterError(f"unknown parameter {name!r}{hint}; valid: {allowed}")

    # ------------------------------------------------------------------ values
    def value_of(self, model, name: str) -> float:
        if name in COM_NAMES:
            return float(model.platform.com[COM_NAMES.index(name)])
        if name in INERTIA_ENTRIES:
            return float(model.params.I_P.reshape(9)[INERTIA_ENTRIES[name][0]])
        if name in TWO_BODY_NAMES:
            v = np.asarray(model.legs.parameters()[name], dtype=float)
            if np.ptp(v) > 1e-12 * max(1.0, np.abs(v).max()):
                raise ParameterError(
                    f"{name} differs between the legs ({v.tolist()}); one value for all six "
                    "legs is identified"
                )
            return float(v[0])
        return float(getattr(model.params, name))

    def start(self) -> NDArray[np.float64]:
        """The model's values of the named parameters."""
        return np.array([self.value_of(self.model, n) for n in self.names])

    def kernel_data(self, values: NDArray[np.float64]) -> NDArray[np.float64]:
        """The model's data vector with ``values`` in place (no range checks); the rigid
        body's slots (mass, COM, inertia about the COM) combine platform and payload
        (:func:`hexadyn.dynamics.payload.rigid_body`)."""
        d = np.array(self.model.kernel_data, dtype=float)
        prm = d[P.DATA_PRM :]
        legs_changed = {}
        m_p = float(self.model.params.m_p)
        com = np.array(self.model.platform.com, dtype=float)
        Ip = np.array(self.model.params.I_P, dtype=float).reshape(9)
        for n, v in zip(self.names, values, strict=True):
            if n in INERTIA_ENTRIES:
                for s in INERTIA_ENTRIES[n]:
                    Ip[s] = v
            elif n in COM_NAMES:
                com[COM_NAMES.index(n)] = v
            elif n == "m_p":
                m_p = float(v)
            elif n in TWO_BODY_NAMES:
                legs_changed[n] = v
            else:
                prm[_SCALAR_SLOTS[n]] = v
        m, c, inertia = rigid_body(m_p, com, Ip.reshape(3, 3), self.model.payload)
        prm[P.M_P] = m
        prm[P.COM : P.COM + 3] = c
        prm[P.I_P : P.I_P + 9] = np.asarray(inertia).reshape(9)
        if legs_changed:
            par = self.model.legs.parameters()
            par.update({k: np.full(6, float(v)) for k, v in legs_changed.items()})
            legs = TwoBodyLegs(**par).bind(self.model.platform)
            d[P.DATA_PRM + P.N_PRM :] = legs.leg_table().reshape(-1)
        return d

    def theta(self, values: NDArray[np.float64]) -> NDArray[np.float64]:
        """The regressor's θ (:func:`hexadyn.dynamics.regressor.linear_parameters`)."""
        return linear_parameters(SimpleNamespace(kernel_data=self.kernel_data(values)))

    def motor(self, values: NDArray[np.float64]) -> tuple[float, float, float]:
        """(La, Ra, Kt) with ``values`` in place."""
        prm = self.kernel_data(values)[P.DATA_PRM :]
        return float(prm[P.LA]), float(prm[P.RA]), float(prm[P.KT])

    def scales(self, values: NDArray[np.float64]) -> NDArray[np.float64]:
        """Typical magnitudes: |value|, or for a zero value the model's typical size (an
        inertia entry: 1e-2 of the largest principal inertia, else 1e-3 kg m²; 1e-2
        otherwise)."""
        s = np.abs(np.asarray(values, dtype=float))
        big = float(np.abs(np.diag(np.asarray(self.model.params.I_P, dtype=float))).max())
        for k, n in enumerate(self.names):
            if s[k] == 0.0:
                s[k] = (1e-2 * big if big > 0 else 1e-3) if n in INERTIA_ENTRIES else 1e-2
        return s

    def derivatives(self, values: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
        """(dθ/dφ (n_θ, p), d(La, Ra, Kt)/dφ (3, p)) by central differences (exact for the
        maps here, which are at most quadratic in each parameter)."""
        values = np.asarray(values, dtype=float)
        h = 1e-4 * self.scales(values)
        dth, dm = [], []
        for k in range(values.size):
            up, dn = values.copy(), values.copy()
            up[k] += h[k]
            dn[k] -= h[k]
            dth.append((self.theta(up) - self.theta(dn)) / (2 * h[k]))
            dm.append((np.array(self.motor(up)) - np.array(self.motor(dn))) / (2 * h[k]))
        return np.array(dth).T, np.array(dm).T

    def build(self, values: NDArray[np.float64]):
        """The model with ``values`` (validated: ParameterError naming a value out of its
        physical range)."""
        changes, legs_changed = {}, {}
        Ip = np.array(self.model.params.I_P, dtype=float).reshape(9)
        com = np.array(self.model.platform.com, dtype=float)
        has_I = has_com = False
        for n, v in zip(self.names, values, strict=True):
            if n in COM_NAMES:
                com[COM_NAMES.index(n)] = v
                has_com = True
            elif n in INERTIA_ENTRIES:
                for s in INERTIA_ENTRIES[n]:
                    Ip[s] = v
                has_I = True
            elif n in TWO_BODY_NAMES:
                legs_changed[n] = np.full(6, float(v))
            else:
                changes[n] = float(v)
        if has_I:
            changes["I_P"] = Ip.reshape(3, 3)
        model = self.model
        if has_com:
            model = BondGraphModel.from_params(
                model.platform.replace(com=com), model.params, legs=model._custom_legs,
                payload=model.payload,
            )  # fmt: skip
        model = model.with_params(**changes) if changes else model
        if legs_changed:
            par = self.model.legs.parameters()
            par.update(legs_changed)
            model = model.with_legs(TwoBodyLegs(**par))
        return model
