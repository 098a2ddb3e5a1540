"""User controllers in the compiled sampled loop (hexadyn.control.compiled): a joint-space
PID with feed-forward and anti-windup written as a numba step equals the same law written as
a plain Python callable (the Python loop); signatures, wrapping, status, noise, stroke stop,
the Python fallback for other plants and the numba cache of the loop."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import numba
import numpy as np
import pytest

from hexadyn.control.closed_loop import default_circle, track
from hexadyn.control.compiled import (
    CONTROLLER_SIG,
    CompiledController,
    leg_lengths,
    reference_leg_lengths,
)
from hexadyn.errors import ParameterError
from hexadyn.pose import Pose
from hexadyn.rotations import matrix_from_quat_wxyz

RATE = 1000.0
GAINS = (1e4, 1e5, 150.0, 2.0)  # kp V/m, ki V/(m s), kd V s/m, largest integral voltage V


@numba.njit(CONTROLLER_SIG)
def pid(t, x, ref, z, p, u):  # p = [V_hold (6), kp, ki, kd, V_i max, Ts, model data]
    L, Ld = leg_lengths(x, p[11:])
    Lr, Ldr = reference_leg_lengths(ref, p[11:])
    for i in range(6):
        e = Lr[i] - L[i]
        z[i] = min(max(z[i] + p[10] * e, -p[9] / p[7]), p[9] / p[7])  # anti-windup clamp
        u[i] = p[i] + p[6] * e + p[7] * z[i] + p[8] * (Ldr[i] - Ld[i])
    return 0


def pid_params(model):
    return np.r_[model.holding_voltages(model.platform.home), GAINS, 1 / RATE, model.kernel_data]


class PythonPID:
    """The same PID as a plain callable V = f(t, x), on the model's own leg kinematics."""

    def __init__(self, model, traj):
        self.model, self.traj = model, traj
        self.hold = model.holding_voltages(model.platform.home)
        self.z = np.zeros(6)

    def __call__(self, t, x):
        if t == 0.0:
            self.z[:] = 0.0
        kp, ki, kd, vmax = GAINS
        kin = self.model.leg_kinematics(Pose(x[:3], matrix_from_quat_wxyz(x[3:7])), x[7:13])
        kin_d = self.model.leg_kinematics(self.traj.pose(t), self.traj.twist(t))
        e = kin_d.L - kin.L
        self.z = np.clip(self.z + e / RATE, -vmax / ki, vmax / ki)
        return self.hold + kp * e + ki * self.z + kd * (kin_d.Ldot - kin.Ldot)


@pytest.fixture(scope="module")
def circle(model):
    return default_circle(model)


def test_user_pid_equals_its_python_twin(model, circle):
    kw = dict(duration=0.3, rate=RATE)
    fast = track(model, circle, CompiledController(pid, pid_params(model), n_state=6), **kw)
    slow = track(model, circle, PythonPID(model, circle), **kw)
    assert fast.info["loop"] == "compiled" and slow.info["loop"] == "python"
    assert fast.info["controller"] == "pid"
    assert fast.t.shape == slow.t.shape
    assert np.max(np.abs(fast.x[:, :3] - slow.x[:, :3])) <= 1e-9  # m
    assert np.max(np.abs(fast.x[:, 3:7] - slow.x[:, 3:7])) <= 1e-9
    assert np.max(np.abs(fast.u_raw - slow.u_raw)) <= 1e-6  # V
    assert np.max(np.abs(fast.u)) <= 10.0 < np.max(np.abs(fast.u_raw))  # saturated at first


def test_user_pid_tracks_the_circle(model, circle):
    res = track(
        model, circle, CompiledController(pid, pid_params(model), n_state=6),
        duration=2.0, rate=RATE,
    )  # fmt: skip
    assert res.status == "completed"
    assert np.max(np.abs(res.error[res.t > 1.0, :3])) < 2e-4  # m


def test_plain_njit_step_returning_nothing_is_wrapped(model, circle):
    @numba.njit
    def hold(t, x, ref, z, p, u):
        for i in range(6):
            u[i] = p[i]
        z[0] += 1.0

    def python_hold(t, x, ref, z, p, u):  # not jitted at all: compiled at construction
        for i in range(6):
            u[i] = p[i]

    p = model.holding_voltages(model.platform.home)
    a = track(model, circle, CompiledController(hold, p, n_state=1), duration=0.05, rate=RATE)
    b = track(model, circle, CompiledController(python_hold, p), duration=0.05, rate=RATE)
    np.testing.assert_array_equal(a.x, b.x)
    assert np.allclose(a.u, p)  # held at home: stays at the holding voltages
    assert np.max(np.abs(a.x[:, :3] - a.x[0, :3])) < 1e-9


def test_nonzero_status_stops_with_an_error(model, circle):
    @numba.njit(CONTROLLER_SIG)
    def failing(t, x, ref, z, p, u):
        u[:] = 0.0
        return 7 if t > 0.0105 else 0

    with pytest.raises(ParameterError, match="status 7 at t = 0.011"):
        track(model, circle, CompiledController(failing), duration=0.05, rate=RATE)


def test_bad_steps_and_arguments(model, circle):
    @numba.njit
    def wrong(t, x):
        return x[0]

    with pytest.raises(ParameterError, match="does not compile"):
        CompiledController(wrong)
    with pytest.raises(ParameterError, match="n_state"):
        CompiledController(pid, n_state=-1)
    with pytest.raises(ParameterError, match="vector"):
        CompiledController(pid, np.zeros((2, 2)))
    with pytest.raises(ParameterError, match="give rate"):
        track(model, circle, CompiledController(pid, pid_params(model), 6), duration=0.1)


def test_noise_and_stroke_stop_as_for_the_builtin_controllers(model, circle):
    ctl = CompiledController(pid, pid_params(model), n_state=6)
    kw = dict(duration=0.05, rate=RATE, noise=1e-5, seed=3)
    fast = track(model, circle, ctl, **kw)
    slow = track(model, circle, PythonPID(model, circle), **kw)
    assert np.max(np.abs(fast.x[:, :3] - slow.x[:, :3])) <= 1e-9
    assert not np.allclose(fast.u, track(model, circle, ctl, duration=0.05, rate=RATE).u)

    @numba.njit(CONTROLLER_SIG)
    def push(t, x, ref, z, p, u):  # drives every leg out at full voltage
        for i in range(6):
            u[i] = 10.0
        return 0

    res = track(model, circle, CompiledController(push), duration=2.0, rate=RATE)
    assert res.status == "stopped" and "stroke limit" in res.message


class _Wrapped:
    """A plant the loop kernels do not know: rhs, state and params only."""

    def __init__(self, model):
        self.model, self.params = model, model.params

    def rhs(self, t, x, u):
        return self.model.rhs(t, x, u)

    def state(self, *args):
        return self.model.state(*args)


def test_other_plants_run_the_step_in_the_python_loop(model, circle):
    ctl = CompiledController(pid, pid_params(model), n_state=6)
    kw = dict(duration=0.05, rate=RATE)
    slow = track(model, circle, ctl, plant=_Wrapped(model), **kw)
    fast = track(model, circle, ctl, **kw)
    assert slow.info["loop"] == "python" and fast.info["loop"] == "compiled"
    assert np.max(np.abs(fast.x[:, :7] - slow.x[:, :7])) <= 1e-12


def test_leg_length_helpers_match_the_model(model, circle):
    x = model.state(circle.pose(0.3), circle.twist(0.3))
    L, Ld = leg_lengths(x, model.kernel_data)
    kin = model.leg_kinematics(circle.pose(0.3), circle.twist(0.3))
    assert np.allclose(L, kin.L, rtol=0, atol=1e-15) and np.allclose(Ld, kin.Ldot, atol=1e-15)
    q = circle.coordinates(0.3)
    ref = np.r_[q, circle.twist(0.3), circle.accel(0.3)]
    Lr, Ldr = reference_leg_lengths(ref, model.kernel_data)
    assert np.allclose(Lr, kin.L, atol=1e-14) and np.allclose(Ldr, kin.Ldot, atol=1e-14)


@pytest.mark.slow  # 10-20 s: compiles and runs a whole loop (make test-slow)
@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="numba cache")
def test_second_process_loads_the_loop_from_the_cache():
    code = textwrap.dedent(
        """
        import numba, numpy as np, hexadyn as hd
        import hexadyn.control.closed_loop_kernels as kc
        from hexadyn.control.closed_loop import default_circle, track
        from hexadyn.control.compiled import CONTROLLER_SIG, CompiledController
        @numba.njit(CONTROLLER_SIG)
        def hold(t, x, ref, z, p, u):
            u[:] = p
            return 0
        m = hd.BondGraphModel(hd.preset("yildiz2012"))
        c = CompiledController(hold, m.holding_voltages(m.platform.home))
        r = track(m, default_circle(m), c, duration=0.01, rate=1000.0)
        print(len(kc.sampled_loop.stats.cache_hits), len(kc.sampled_loop.stats.cache_misses),
              r.info["loop"])
        """
    )
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_DISABLE_JIT"}
    for _ in range(2):  # the first run may write the cache
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env=env, timeout=300, check=True)  # fmt: skip
    hits, misses, loop = out.stdout.split()
    assert int(hits) >= 1 and int(misses) == 0 and loop == "compiled"
