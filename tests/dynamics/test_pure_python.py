"""The model kernels run as plain Python (NUMBA_DISABLE_JIT=1, in a subprocess) and give the
compiled results: rhs, rhs_force, forward_dynamics and energy of both leg models (and of a
two-body model with a COM offset, a payload and a tilted gravity vector) at random states,
≤ 1e-12 relative."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import hexadyn as hd

PRESETS = ("yildiz2012_damped", "yildiz2012_twobody", "offset")

#: the model of a name: a preset, or "offset" (two-body legs, COM offset, payload, tilt)
_BUILD = textwrap.dedent(
    """
    def model_of(name):
        if name != "offset":
            return hd.BondGraphModel(hd.preset(name))
        plat = hd.preset("yildiz2012_twobody").replace(com=[0.01, -0.02, 0.03])
        m = hd.BondGraphModel(plat, gravity=[1.0, -0.5, -9.7])
        return m.with_payload(hd.Payload(0.3, [0.02, 0.0, 0.05], [2e-4, 3e-4, 4e-4]))
    """
)
exec(_BUILD)

#: evaluates the four methods at the states of ``states.npy``, saves ``out.npz``
_SCRIPT = textwrap.dedent(
    """
    import sys
    import numpy as np
    import hexadyn as hd
    from hexadyn._jit import jit

    assert not hasattr(jit(lambda: 0), "overloads"), "numba compiled despite NUMBA_DISABLE_JIT"
    exec(sys.argv[-1])
    X, U = np.load(sys.argv[1] + "/X.npy"), np.load(sys.argv[1] + "/U.npy")
    out = {}
    for name in sys.argv[2:-1]:
        m = model_of(name)
        out[name + "/rhs"] = [m.rhs(0.0, x, u) for x, u in zip(X, U)]
        out[name + "/rhs_force"] = [m.rhs_force(0.0, x, 4.0 * u) for x, u in zip(X, U)]
        out[name + "/fd"] = [m.forward_dynamics(m.pose_of(x), x[7:13], 4.0 * u) for x, u in zip(X, U)]
        out[name + "/energy"] = [list(m.energy(x).as_dict().values())[:3] for x in X]
    np.savez(sys.argv[1] + "/out.npz", **{k: np.array(v) for k, v in out.items()})
    """
)


def _states(n: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    home = hd.preset("yildiz2012").home
    X = np.empty((n, 19))
    X[:, 0:3] = home.position + rng.uniform(-0.02, 0.02, (n, 3))
    q = hd.Pose.from_angles(np.zeros((n, 3)), rng.uniform(-0.1, 0.1, (n, 3)))
    X[:, 3:7] = q.quaternion(scalar_first=True) * rng.uniform(0.8, 1.2, (n, 1))
    X[:, 7:13] = rng.normal(0, 0.5, (n, 6))
    X[:, 13:19] = rng.normal(0.3, 0.5, (n, 6))
    return X, rng.normal(3.4, 1.0, (n, 6))


@pytest.mark.pure_python
def test_plain_python_kernels_equal_the_compiled(tmp_path):
    X, U = _states(4)
    np.save(tmp_path / "X.npy", X)
    np.save(tmp_path / "U.npy", U)
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    run = subprocess.run(
        [sys.executable, "-c", _SCRIPT, str(tmp_path), *PRESETS, _BUILD],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    got = np.load(tmp_path / "out.npz")
    for name in PRESETS:
        m = model_of(name)  # noqa: F821 (defined by exec(_BUILD))
        want = {
            "rhs": [m.rhs(0.0, x, u) for x, u in zip(X, U, strict=True)],
            "rhs_force": [m.rhs_force(0.0, x, 4.0 * u) for x, u in zip(X, U, strict=True)],
            "fd": [
                m.forward_dynamics(m.pose_of(x), x[7:13], 4.0 * u)
                for x, u in zip(X, U, strict=True)
            ],
            "energy": [list(m.energy(x).as_dict().values())[:3] for x in X],
        }
        for key, w in want.items():
            w = np.array(w)
            g = got[f"{name}/{key}"]
            scale = np.maximum(np.abs(w).max(axis=0), 1e-300)
            assert np.all(np.abs(g - w) <= 1e-12 * scale), (name, key)
