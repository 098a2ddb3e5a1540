"""Controllers the compiled sampled loop runs: :class:`CompiledController`.

A controller is a numba-compiled step ``status = step(t, x, ref, z, p, u)``
(:data:`CONTROLLER_SIG`):

* ``t`` — the sample time, s;
* ``x`` (19,) — the measured model state [t | q_wxyz | ω | ṫ | i] (with leg-length noise the
  pose is the forward kinematics of the noisy lengths);
* ``ref`` (18,) — the reference at t: position (3) m, xyz angles (3) rad, twist [ω; ṫ] (6),
  acceleration [ω̇; ẗ] (6);
* ``z`` (n_state,) — the controller's own discrete state, updated in place (zero at the start
  of every run);
* ``p`` — its parameters (float64 vector);
* ``u`` (6,) — the armature voltages, V, written in place (before the ±v_limit clip).

It returns 0, or a non-zero status that stops the run with an error. The leg lengths and
rates of the measured state and of the reference come from :func:`leg_lengths` and
:func:`reference_leg_lengths` (both callable inside the step) with the model's
``kernel_data`` packed into ``p``. Decorate the step with ``@numba.njit(CONTROLLER_SIG)``
(it is then compiled once, at definition); a plain ``numba.njit`` step, or one that returns
nothing, is wrapped to that signature when the :class:`CompiledController` is built. The
built-in controllers are the same mechanism (:func:`builtin_controller`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numba
import numpy as np
from numba.core.dispatcher import Dispatcher
from numpy.typing import ArrayLike, NDArray

import hexadyn.control.closed_loop_kernels as kc
from hexadyn.control.controllers import LQR, ComputedTorque, JointPD
from hexadyn.control.trajectories import Trajectory, angular_rates
from hexadyn.errors import ParameterError
from hexadyn.simulation.radau5_tableau import as_function

CONTROLLER_SIG = kc.CONTROLLER_SIG
leg_lengths = kc.leg_lengths
reference_leg_lengths = kc.reference_leg_lengths

_JIT_ON = numba.config.DISABLE_JIT == 0


def _returns_status(step: Any) -> Any:
    """``step`` as a function of :data:`CONTROLLER_SIG` (a first-class function of the loop)."""
    typed = typed_step(step)
    return as_function(typed, CONTROLLER_SIG) if _JIT_ON else typed


def typed_step(step: Any) -> Any:
    """``step`` as a dispatcher compiled for :data:`CONTROLLER_SIG` (returning its status;
    a step returning nothing is wrapped to return 0); plain Python without the JIT."""
    if not _JIT_ON:  # plain Python: any return other than an int counts as success

        def plain(t, x, ref, z, p, u):
            st = step(t, x, ref, z, p, u)
            return st if isinstance(st, (int, np.integer)) else 0

        return plain
    if not isinstance(step, Dispatcher):
        if not callable(step):
            raise ParameterError(f"a controller step must be a function, got {step!r}")
        step = numba.njit(step)
    try:
        if CONTROLLER_SIG.args not in step.overloads:  # (a typed dispatcher compiles no more)
            step.compile(CONTROLLER_SIG.args)
        cres = step.overloads[CONTROLLER_SIG.args]
    except Exception as exc:  # numba's TypingError: the body does not type
        raise ParameterError(
            f"controller step {getattr(step, '__name__', step)!r} does not compile for "
            f"step(t, x, ref, z, p, u) of float64 arrays: {exc}"
        ) from exc
    if cres.signature == CONTROLLER_SIG:
        return step
    inner = step

    @numba.njit(CONTROLLER_SIG, nogil=True)
    def wrapped(t, x, ref, z, p, u):  # a step returning nothing (or another int type)
        inner(t, x, ref, z, p, u)
        return 0

    return wrapped


@dataclass
class CompiledController:
    """A user controller the sampled loop of :func:`hexadyn.control.closed_loop.track` runs
    compiled (module doc): at 1 kHz on ``yildiz2012`` as fast as the built-in ones (≈ 50×
    real time), about 40× faster than the same law as a Python callable ``V = f(t, x)``.

    Parameters
    ----------
    step : numba-compiled function ``step(t, x, ref, z, p, u)`` (:data:`CONTROLLER_SIG`)
    params : array_like, optional
        p, float64 vector passed to every call (default empty).
    n_state : int
        Size of the controller state z (zero at the start of every run).
    name : str, optional
        Reported as ``info["controller"]`` of the result (default: the step's name).

    Examples
    --------
    >>> import numba
    >>> from hexadyn.control.compiled import CONTROLLER_SIG, CompiledController
    >>> @numba.njit(CONTROLLER_SIG)
    ... def constant(t, x, ref, z, p, u):
    ...     u[:] = p[0]
    ...     return 0
    >>> CompiledController(constant, [3.357]).params
    array([3.357])
    """

    step: Any
    params: ArrayLike | None = None
    n_state: int = 0
    name: str | None = None
    function: Any = field(init=False, repr=False)

    def __post_init__(self) -> None:
        p = np.zeros(0) if self.params is None else np.asarray(self.params, dtype=float)
        if p.ndim != 1:
            raise ParameterError(f"controller parameters must be a vector, got shape {p.shape}")
        self.params = np.ascontiguousarray(p)
        if int(self.n_state) != self.n_state or self.n_state < 0:
            raise ParameterError(f"n_state must be an integer >= 0, got {self.n_state}")
        self.n_state = int(self.n_state)
        if self.name is None:
            self.name = getattr(self.step, "__name__", type(self).__name__)
        self.function = _returns_status(self.step)

    def bind(self, trajectory: Any, rate: float) -> Any:
        """The controller as a Python callable ``V = f(t, x)`` on ``trajectory`` for the
        Python loop (plants without loop kernels): one step per sample time t = j/rate, the
        state z carried from call to call (zero at t = 0)."""
        z = np.zeros(self.n_state)

        def f(t: float, x: NDArray) -> NDArray[np.float64]:
            if t == 0.0:
                z[:] = 0.0
            ref = reference_vector(trajectory, np.array([t]))[0]
            u = np.zeros(6)
            st = self.function(
                float(t), np.ascontiguousarray(x, dtype=float), ref, z, self.params, u
            )
            if st != 0:
                raise ParameterError(f"controller {self.name} returned status {st} at t = {t}")
            return u

        return f


def reference_vector(trajectory: Any, T: NDArray) -> NDArray[np.float64]:
    """The reference at times T (n,) s as rows (n, 18): position (3) m, xyz angles (3) rad,
    twist [ω; ṫ] (6), acceleration [ω̇; ẗ] (6) (:func:`hexadyn.control.closed_loop.
    sample_reference`)."""
    cls = type(trajectory)
    n = T.size
    if all(getattr(cls, k) is getattr(Trajectory, k) for k in ("pose", "twist", "accel")):
        q, qd, qdd = (np.broadcast_to(a, (n, 6)) for a in trajectory.evaluate(T))
        w, wd = angular_rates(q[:, 3:], qd[:, 3:], qdd[:, 3:])
        cols = (q[:, :3], q[:, 3:], w, qd[:, :3], wd, qdd[:, :3])
    else:
        ref = trajectory.pose(T)
        tw, ac = trajectory.twist(T), trajectory.accel(T)
        cols = (ref.position, ref.angles(), tw, ac)
    cols = [np.asarray(c, dtype=float) for c in cols]
    return np.ascontiguousarray(
        np.concatenate([np.broadcast_to(c, (n, c.shape[-1])) for c in cols], axis=1)
    )


def builtin_controller(controller: Any) -> CompiledController:
    """A :class:`~hexadyn.control.controllers.ComputedTorque`, ``JointPD`` or ``LQR`` as the
    :class:`CompiledController` of :func:`hexadyn.control.closed_loop_kernels.builtin_step`
    (its gains and its model's kernel data packed into p)."""
    K = np.zeros((6, 18))
    kp, kd, ki = np.zeros(6), np.zeros(6), 0.0
    if type(controller) is ComputedTorque:
        kind = kc.CTC
        kp, kd = controller.outer_gains
        ki = float(controller.current_gain)
    elif type(controller) is JointPD:
        kind = kc.PD
        kp, kd = controller.leg_gains
        ki = float(controller.current_gain)
    elif type(controller) is LQR:
        kind = kc.LQR
        K = np.asarray(controller.K, dtype=float)
    else:
        raise ParameterError(
            f"no built-in compiled step for {type(controller).__name__}; write a CompiledController"
        )
    p = np.r_[float(kind), ki, kp, kd, K.ravel(), controller.model.kernel_data]
    return CompiledController(kc.builtin_step, p, n_state=1, name=type(controller).__name__)


__all__ = [
    "CONTROLLER_SIG",
    "CompiledController",
    "builtin_controller",
    "leg_lengths",
    "reference_leg_lengths",
    "reference_vector",
    "typed_step",
]
