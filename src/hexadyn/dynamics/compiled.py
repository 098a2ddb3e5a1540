"""The compiled twins of the dynamic models: :class:`FastModel` (papers' legs),
:class:`FastTwoBodyModel`; :class:`NumpyModel` (fallback). :class:`~hexadyn.OrthogonalModel`
runs its own kernels: ``compile_model`` returns it unchanged.

``compile_model(model)`` returns an object with the model's ``rhs``, ``rhs_force``,
``jacobian``, ``forward_dynamics`` and ``power`` — same arguments, same results (≤ 1e-12
relative, tests/test_fast*.py), same errors — computed by the numba kernels of
:mod:`hexadyn.dynamics.model_kernels`, plus batched versions over a leading axis. Everything else
(``platform``, ``params``, ``state``, ``pose_of``, ``linearize``, ...) is delegated to the
numpy model, so a twin can stand wherever the model stands (e.g. ``hd.simulate(fast, ...)``).

Models without kernels, or any model without numba, get a :class:`NumpyModel` from
``compile_model(model, backend="auto")``: the numpy model itself behind the same interface
(identical results by construction).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.errors import HexadynError, SingularityError, StateError
from hexadyn.pose import Pose

#: the state and input sizes (mirrors hexadyn.dynamics.model)
N_STATE, N_INPUT = 19, 6

_MISSING = (
    "the compiled backend needs numba: pip install 'hexadyn[fast]' "
    "(or use backend='numpy', the plain numpy model)"
)


class BackendError(HexadynError, ImportError):
    """A requested backend is not available (numba missing, or no kernel for this model)."""


def numba_available() -> bool:
    """True if numba imports (the compiled backend can be used)."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def _kernels():
    if not numba_available():
        raise BackendError(_MISSING)
    try:
        from hexadyn.dynamics import model_kernels as k
    except ImportError as exc:  # numba missing or broken
        raise BackendError(f"{_MISSING} ({exc})") from exc
    return k


def _params_vector(model) -> NDArray[np.float64]:
    p = model.params
    legs = model.legs
    prm = np.empty(20)
    prm[:11] = [
        p.m_p,
        legs.m_u,
        legs.I_b,
        legs.m_g,
        legs.c_g,
        p.R_L,
        p.R_theta,
        p.La,
        p.Ra,
        p.Kt,
        p.g,
    ]
    prm[11:] = np.asarray(p.I_P, dtype=float).reshape(9)
    return prm


def supports(model) -> bool:
    """True if ``model`` has compiled kernels: a BondGraphModel with the papers' legs."""
    from hexadyn.dynamics import BondGraphModel, PaperLegs

    return isinstance(model, BondGraphModel) and type(model.legs) is PaperLegs


class _Delegating:
    """Forward every attribute not defined here to the numpy model."""

    def __init__(self, model) -> None:
        self._model = model

    @property
    def model(self):
        """The numpy model (the twin)."""
        return self._model

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__") or name == "_model":
            raise AttributeError(name)
        return getattr(self._model, name)

    # batched defaults (loops over the single-state methods)
    def rhs_batch(self, X: ArrayLike, U: ArrayLike) -> NDArray[np.float64]:
        """dx/dt (N, 19) for states X (N, 19) and voltages U (N, 6) or (6,)."""
        X = np.asarray(X, dtype=float)
        U = np.broadcast_to(np.asarray(U, dtype=float), (X.shape[0], N_INPUT))
        return np.array([self.rhs(0.0, x, u) for x, u in zip(X, U, strict=True)])


class NumpyModel(_Delegating):
    """The numpy path behind the same interface as :class:`FastModel` (``backend`` "numpy")."""

    backend = "numpy"

    def __repr__(self) -> str:
        return f"NumpyModel({self._model!r})"


class FastModel(_Delegating):
    """Compiled rhs, Jacobian, forward dynamics and power of a papers'-legs BondGraphModel.

    Parameters are copied at construction (a BondGraphModel is immutable: ``with_params``
    returns a new model, so compile that one again).

    Attributes
    ----------
    backend : "numba"
    """

    backend = "numba"

    def __init__(self, model) -> None:
        if not supports(model):
            raise BackendError(
                f"no compiled kernels for {type(model).__name__} with "
                f"{type(getattr(model, 'legs', None)).__name__}; compiled kernels cover the "
                "papers' legs (PaperLegs); use backend='numpy'"
            )
        super().__init__(model)
        self._k = _kernels()
        self._b = np.ascontiguousarray(model.platform.base_points, dtype=float)
        self._p = np.ascontiguousarray(model.platform.platform_points, dtype=float)
        self._prm = _params_vector(model)
        self._info = np.zeros(1)
        self._ws = np.zeros(self._k.N_WS)
        self._data = np.concatenate([self._b.ravel(), self._p.ravel(), self._prm])
        # the compiled entry points for the canonical argument types (C-contiguous float64
        # vectors, int mode): calling them skips numba's per-call type dispatch (~0.3 µs);
        # other argument types go through the converting path below
        self._ep_rhs = self._entry(self._k.rhs_entry, np.empty(N_STATE))
        self._ep_jac = self._entry(self._k.jacobian_entry, np.empty((N_STATE, N_STATE)))

    def _entry(self, dispatcher, out):
        x = np.zeros(N_STATE)
        x[3] = 1.0
        args = (x, np.zeros(N_INPUT), self._data, 0, out, self._ws)
        dispatcher(*args)  # compile (or load from the cache)
        try:
            import numba

            sig = tuple(numba.typeof(a) for a in args)
            return dispatcher.overloads[sig].entry_point
        except (AttributeError, KeyError):  # pragma: no cover - numba internals changed
            return dispatcher

    def __repr__(self) -> str:
        return f"FastModel({self._model!r})"

    @property
    def kernel_args(self) -> tuple[NDArray, NDArray, NDArray]:
        """(base_points (6, 3), platform_points (6, 3), parameter vector (20,)) for the
        kernels of :mod:`hexadyn.dynamics.model_kernels` (e.g. inside other numba code)."""
        return self._b, self._p, self._prm

    # ------------------------------------------------------------------ errors
    def _raise(self, status: int, info: float, what: str = "state x") -> None:
        k = self._k
        if status == k.BAD_STATE:
            raise StateError(f"{what}[{int(info)}] is not finite")
        if status == k.BAD_INPUT:
            raise StateError(f"input u[{int(info)}] is not finite")
        if status == k.ZERO_QUAT:
            raise StateError("state quaternion is zero")
        if status == k.SINGULAR_KL:
            raise SingularityError(
                f"leg Jacobian K^L is singular at this state (|det K^L|/Π|K^L_i| = {info:.3e} "
                f"< {k.SINGULAR_HADAMARD:.0e})"
            )
        if status == k.NOT_PD:
            raise SingularityError(
                "the virtual inertia Ĩ is singular at this state (the leg model's inertia "
                "is not positive definite)"
            )
        if status == k.BAD_SHAPE:
            raise StateError(f"{what} must have shape ({N_STATE},) and u shape ({N_INPUT},)")
        if status == k.ZERO_LEG:
            raise SingularityError("a leg has zero length at this state")
        raise HexadynError(f"compiled kernel failed with status {status}")  # pragma: no cover

    @staticmethod
    def _vec(name: str, a: ArrayLike, n: int) -> NDArray[np.float64]:
        if type(a) is not np.ndarray or a.dtype != np.float64 or not a.flags.c_contiguous:
            try:
                a = np.ascontiguousarray(a, dtype=float)
            except (TypeError, ValueError) as exc:
                raise StateError(f"{name} must be numeric with shape ({n},): {exc}") from exc
        if a.shape != (n,):
            raise StateError(f"{name} must have shape ({n},), got {a.shape}")
        return a

    # ------------------------------------------------------------------ single state
    def rhs(self, t: float, x: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
        """dx/dt (19,) for voltages u (6,), V — :meth:`BondGraphModel.rhs`, compiled."""
        return self._rhs(x, u, 0)

    def rhs_force(self, t: float, x: ArrayLike, F: ArrayLike) -> NDArray[np.float64]:
        """dx/dt (19,) in force mode (leg forces F (6,), N) — :meth:`BondGraphModel.rhs_force`."""
        return self._rhs(x, F, 1)

    def _rhs(self, x, u, mode: int) -> NDArray[np.float64]:
        dx = np.empty(N_STATE)
        try:
            st = self._ep_rhs(x, u, self._data, mode, dx, self._ws)
        except TypeError:  # not a C-contiguous float64 vector: convert, check the shapes
            x = self._vec("state x", x, N_STATE)
            u = self._vec("input u (voltages)" if mode == 0 else "leg forces F", u, N_INPUT)
            st = self._ep_rhs(x, u, self._data, mode, dx, self._ws)
        if st:
            self._raise(st, self._ws[0])
        return dx

    def jacobian(self, t: float, x: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
        """∂rhs/∂x (19, 19), exact (complex step + the analytic current columns)."""
        return self._jac(x, u, 0)

    def jacobian_force(self, t: float, x: ArrayLike, F: ArrayLike) -> NDArray[np.float64]:
        """∂rhs_force/∂x (19, 19) in force mode, exact."""
        return self._jac(x, F, 1)

    def _jac(self, x, u, mode: int) -> NDArray[np.float64]:
        x = self._vec("state x", x, N_STATE)
        u = self._vec("input u (voltages)", u, N_INPUT)
        J = np.empty((N_STATE, N_STATE))
        st = self._ep_jac(x, u, self._data, mode, J, self._ws)
        if st:
            self._raise(st, self._ws[0])
        return J

    def forward_dynamics(
        self, pose: Pose, twist: ArrayLike, leg_forces: ArrayLike
    ) -> NDArray[np.float64]:
        """[ω̇, ẗ] (6,) under motor leg forces (6,), N — :meth:`BondGraphModel.forward_dynamics`."""
        if not isinstance(pose, Pose):
            raise StateError(f"expected a hexadyn.Pose, got {type(pose).__name__}")
        v = self._vec("twist", twist, 6)
        F = self._vec("leg_forces", leg_forces, 6)
        if not (np.all(np.isfinite(v)) and np.all(np.isfinite(F))):
            name = "twist" if not np.all(np.isfinite(v)) else "leg_forces"
            a = v if name == "twist" else F
            k = int(np.flatnonzero(~np.isfinite(a))[0])
            raise StateError(f"{name}[{k}] = {a[k]} is not finite")
        t = np.ascontiguousarray(pose.position, dtype=float)
        R = np.ascontiguousarray(pose.rotation, dtype=float)
        out = np.empty(6)
        st = self._k.forward_dynamics(t, R, v, F, self._b, self._p, self._prm, out, self._info)
        if st:
            self._raise(st, self._info[0])
        return out

    def power(self, x: ArrayLike, u: ArrayLike):
        """:class:`~hexadyn.dynamics.Power` (W) at (x, u) — :meth:`BondGraphModel.power`."""
        from hexadyn.dynamics.model import Power

        x = self._vec("state x", x, N_STATE)
        u = self._vec("input u (voltages)", u, N_INPUT)
        out = np.empty(3)
        self._k.power(x, u, self._b, self._p, self._prm, out)
        return Power(float(out[0]), float(out[1]), float(out[2]))

    def energy(self, x: ArrayLike):
        """:class:`~hexadyn.dynamics.Energy` (J) at x — :meth:`BondGraphModel.energy`."""
        from hexadyn.dynamics.model import Energy

        x = self._vec("state x", x, N_STATE)
        if not np.all(np.isfinite(x)):
            k = int(np.flatnonzero(~np.isfinite(x))[0])
            raise StateError(f"state x[{k}] = {x[k]} is not finite")
        if float(x[3:7] @ x[3:7]) < 1e-24:
            raise StateError(f"state quaternion {x[3:7].tolist()} is zero")
        out = np.empty(3)
        self._k.energy(x, self._b, self._p, self._prm, out)
        return Energy(float(out[0]), float(out[1]), float(out[2]))

    def rhs_aug(self, x: ArrayLike, u: ArrayLike, mode: int = 0) -> NDArray[np.float64]:
        """[dx/dt (19), P_in, P_diss] (21,): the rhs plus the energy rates that
        :func:`hexadyn.simulation.driver` integrates (mode 0 voltages, 1 forces)."""
        x = self._vec("state x", x, N_STATE)
        u = self._vec("input u", u, N_INPUT)
        dx = np.empty(N_STATE + 2)
        st = self._k.rhs_aug_entry(x, u, self._data, mode, dx, self._ws)
        if st:
            self._raise(st, self._ws[0])
        return dx

    # ------------------------------------------------------------------ batched
    def energy_power_batch(
        self, X: ArrayLike, U: ArrayLike, *, mode: str = "voltage"
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Energies and powers of N states in one compiled call (what :func:`hexadyn.simulation.driver`
        records at every output sample; spec yildiz-model.md §4.1).

        Parameters
        ----------
        X : (N, 19) finite states with unit quaternions
        U : (N, 6) or (6,) voltages, V (force mode: leg forces, N, not read)
        mode : "voltage" or "force"

        Returns
        -------
        E : (N, 3) kinetic, potential, magnetic, J (= :meth:`energy` row by row)
        P : (N, 3) input Σ V i, resistive Ra Σ i², friction, W (= :meth:`power`); in force
            mode input and resistive are 0 (the caller forms Σ F_i L̇_i)
        """
        from hexadyn.simulation import output_kernels as _outputs

        X = np.ascontiguousarray(X, dtype=float)
        if X.ndim != 2 or X.shape[1] != N_STATE:
            raise StateError(f"X must have shape (N, {N_STATE}), got {X.shape}")
        if not np.all(np.isfinite(X)):
            k = int(np.flatnonzero(~np.all(np.isfinite(X), axis=1))[0])
            raise StateError(f"X[{k}] is not finite")
        U = np.ascontiguousarray(np.broadcast_to(np.asarray(U, dtype=float), (X.shape[0], N_INPUT)))
        E = np.empty((X.shape[0], 3))
        P = np.empty((X.shape[0], 3))
        _outputs.energy_power_batch(X, U, self._b, self._p, self._prm, int(mode == "force"), E, P)
        return E, P

    def rhs_batch(self, X: ArrayLike, U: ArrayLike, *, mode: str = "voltage") -> NDArray:
        """dx/dt (N, 19) for states X (N, 19) and inputs U (N, 6) or (6,), threaded over N.

        Raises the error of the first bad row (its index in the message).
        """
        X = np.ascontiguousarray(X, dtype=float)
        if X.ndim != 2 or X.shape[1] != N_STATE:
            raise StateError(f"X must have shape (N, {N_STATE}), got {X.shape}")
        U = np.ascontiguousarray(np.broadcast_to(np.asarray(U, dtype=float), (X.shape[0], N_INPUT)))
        DX = np.empty_like(X)
        status = np.empty(X.shape[0], dtype=np.int64)
        info = np.empty(X.shape[0])
        self._k.rhs_batch(X, U, self._b, self._p, self._prm, int(mode == "force"), DX, status, info)
        bad = np.flatnonzero(status)
        if bad.size:
            k = int(bad[0])
            try:
                self._raise(int(status[k]), float(info[k]), what=f"X[{k}]")
            except HexadynError as exc:
                raise type(exc)(f"row {k} of the batch: {exc}") from exc
        return DX


def supports_two_body(model) -> bool:
    """True for a BondGraphModel with issue 8's :class:`~hexadyn.TwoBodyLegs`."""
    from hexadyn.dynamics import BondGraphModel

    try:
        from hexadyn.dynamics.two_body import TwoBodyLegs
    except ImportError:  # pragma: no cover - the two-body module is part of the package
        return False
    return isinstance(model, BondGraphModel) and isinstance(model.legs, TwoBodyLegs)


class FastTwoBodyModel(_Delegating):
    """Compiled ``rhs``, ``rhs_force``, ``rhs_aug``, ``power`` and ``forward_dynamics`` of a
    BondGraphModel with two-body legs (issue 8's compiled forward dynamics plus the motor and
    quaternion equations); ``jacobian``, ``energy`` and the rest delegate to the numpy model.
    """

    backend = "numba"

    def __init__(self, model) -> None:
        from hexadyn.dynamics.two_body import CompiledForwardDynamics

        super().__init__(model)
        self._k = _kernels()
        from hexadyn.dynamics import two_body_rhs_kernels as tb

        self._tb = tb
        fd = CompiledForwardDynamics(model)
        self._fd = fd
        # issue 8's kernel parameters (its private layout, read from its own wrapper)
        self._tbargs = (fd._prm, fd._lp, float(fd._spin_tol), float(fd._had))
        self._b = np.ascontiguousarray(model.platform.base_points, dtype=float)
        self._p = np.ascontiguousarray(model.platform.platform_points, dtype=float)
        p = model.params
        prm = np.zeros(20)
        prm[0] = p.m_p
        prm[5:11] = [p.R_L, p.R_theta, p.La, p.Ra, p.Kt, p.g]
        prm[11:] = np.asarray(p.I_P, dtype=float).reshape(9)
        self._prm = prm
        self._data = np.concatenate([self._b.ravel(), self._p.ravel(), prm])
        self._ws = np.zeros(2)

    def __repr__(self) -> str:
        return f"FastTwoBodyModel({self._model!r})"

    def _call(self, x, u, mode: int, n: int) -> NDArray[np.float64]:
        x = FastModel._vec("state x", x, N_STATE)
        u = FastModel._vec("input u", u, N_INPUT)
        dx = np.empty(n)
        st = self._tb.rhs_aug(x, u, self._data, *self._tbargs, mode, dx, self._ws)
        if st:
            if st >= 100:  # the numpy model raises the detailed error
                (self._model.rhs_force if mode else self._model.rhs)(0.0, x, u)
                raise SingularityError(f"two-body rhs failed (status {st - 100})")
            k = self._k
            if st == k.BAD_STATE:
                raise StateError(f"state x[{int(self._ws[0])}] is not finite")
            if st == k.BAD_INPUT:
                raise StateError(f"input u[{int(self._ws[0])}] is not finite")
            raise StateError("state quaternion is zero")
        return dx

    def rhs(self, t: float, x: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
        """dx/dt (19,) for voltages u (6,), V — :meth:`BondGraphModel.rhs`, compiled."""
        return self._call(x, u, 0, N_STATE)

    def rhs_force(self, t: float, x: ArrayLike, F: ArrayLike) -> NDArray[np.float64]:
        """dx/dt (19,) for leg forces F (6,), N — :meth:`BondGraphModel.rhs_force`."""
        return self._call(x, F, 1, N_STATE)

    def rhs_aug(self, x: ArrayLike, u: ArrayLike, mode: int = 0) -> NDArray[np.float64]:
        """[dx/dt (19), P_in, P_diss] (21,), as :meth:`FastModel.rhs_aug`."""
        return self._call(x, u, mode, N_STATE + 2)

    def power(self, x: ArrayLike, u: ArrayLike):
        """:class:`~hexadyn.dynamics.Power` (W) — the same formula for every leg model."""
        from hexadyn.dynamics.model import Power

        x = FastModel._vec("state x", x, N_STATE)
        u = FastModel._vec("input u (voltages)", u, N_INPUT)
        out = np.empty(3)
        self._k.power(x, u, self._b, self._p, self._prm, out)
        return Power(float(out[0]), float(out[1]), float(out[2]))

    def forward_dynamics(self, pose: Pose, twist: ArrayLike, leg_forces: ArrayLike):
        """[ω̇, ẗ] (6,) — issue 8's :class:`~hexadyn.dynamics.two_body.CompiledForwardDynamics`."""
        return self._fd(pose, twist, leg_forces)


def compile_model(model, backend: str = "auto") -> FastModel | NumpyModel:
    """The fast twin of a dynamic model.

    Parameters
    ----------
    model : hexadyn.BondGraphModel
    backend : {"auto", "numba", "numpy"}
        "auto": compiled kernels where numba is installed and the model has them (the
        papers' legs), else the numpy model behind the same interface; "numba": compiled or
        :class:`BackendError`; "numpy": always the numpy model.

    Examples
    --------
    >>> import hexadyn as hd
    >>> from hexadyn.dynamics.compiled import compile_model
    >>> model = hd.BondGraphModel(hd.preset("yildiz2012"))
    >>> fast = compile_model(model)
    >>> x = model.state(model.platform.home)
    >>> u = model.holding_voltages(model.platform.home)
    >>> bool(np.allclose(fast.rhs(0.0, x, u), model.rhs(0.0, x, u), rtol=0, atol=1e-12))
    True
    """
    if backend not in ("auto", "numba", "numpy"):
        raise BackendError(f"backend must be 'auto', 'numba' or 'numpy', got {backend!r}")
    if isinstance(model, _Delegating):
        if backend in ("auto", model.backend):
            return model  # already the requested twin
        model = model.model
    if backend == "numpy":
        return NumpyModel(model)
    from hexadyn.dynamics.orthogonal.model import OrthogonalModel

    if backend == "numba":
        if not numba_available():
            raise BackendError(_MISSING)
        if isinstance(model, OrthogonalModel):
            return model  # compiled itself
        if supports_two_body(model):
            return FastTwoBodyModel(model)
        return FastModel(model)
    if isinstance(model, OrthogonalModel):
        return model  # compiled itself
    if numba_available() and supports(model):
        return FastModel(model)
    if numba_available() and supports_two_body(model):
        return FastTwoBodyModel(model)
    return NumpyModel(model)
