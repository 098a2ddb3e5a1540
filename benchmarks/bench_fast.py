"""Compiled hot paths on `yildiz2012` (the model kernels, hexadyn.dynamics.model_kernels);
about 25 s on the 2-core VM.

* µs per call from Python of the model's rhs, forward dynamics and exact 19 × 19 Jacobian:
  median (min–max) over 7 repeats, beside MuJoCo's mj_forward;
* per-state cost of the batched rhs (100 000 states), 1 thread and all threads;
* MuJoCo's ``mj_forward`` on ``hd.to_mjcf`` of the two-body preset (same run), if mujoco is
  installed;
* 2 s of each scenario at rtol 1e-8, atol 1e-10, no end stops: real-time factor of
  solve_ivp Radau and BDF (compiled rhs, exact Jacobian), scikit-sundae CVODE BDF (compiled
  rhs/Jacobian through Python callbacks; if installed), the compiled Radau5 (one call) and
  ``simulate(method="compiled")``; best of 3; the position error of each integrator at 2 s
  against a tight reference (rtol 1e-12);
* numba compile: cold (empty cache, a subprocess) for the model's rhs + Jacobian, warm
  (cache) for everything; the full cold compile (≈ 35 s) only with HEXADYN_BENCH_COLD=1;
* stability scan poses/s (compiled Φ, eigenvalues on both cores) and batched IK poses/s;
* the fixed-rate closed loop (``hexadyn.simulation.compiled_run.closed_loop``) at 100 Hz and 1 kHz;
* ``hexadyn reproduce`` cold/warm wall time only with HEXADYN_BENCH_REPRODUCE=1 (a minute).
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import hexadyn as hd
from _timing import best_s


def _stats(fn, number: int, repeat: int = 7) -> tuple[float, float, float]:
    """(median, min, max) µs per call."""
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        ts.append((time.perf_counter() - t0) / number * 1e6)
    return statistics.median(ts), min(ts), max(ts)


def _fmt(s: tuple[float, float, float], unit: str = "µs") -> str:
    med, lo, hi = s
    d = 2 if med < 10 else 1 if med < 100 else 0
    return f"{med:.{d}f} {unit} ({lo:.{d}f}–{hi:.{d}f})"


_COLD = r"""
import time
t0 = time.perf_counter()
import numpy as np, hexadyn as hd
m = hd.BondGraphModel(hd.preset("yildiz2012"))
t1 = time.perf_counter()
x0 = m.state(m.platform.home)
m.rhs(0.0, x0, np.ones(6)); m.jacobian(0.0, x0, np.ones(6))
f = m
t2 = time.perf_counter()
if FULL:
    from hexadyn.simulation.compiled_run import integrate
    x = m.state(m.platform.home)
    integrate(f, x, np.full(6, 3.662), (0, 0.01))
    f.forward_dynamics(m.platform.home, np.zeros(6), np.ones(6))
    f.power(x, np.ones(6)); f.energy(x); f.rhs_aug(x, np.ones(6))
    f.rhs_batch(np.tile(x, (4, 1)), np.ones(6))
    P = hd.Pose(np.tile(x[:3], (3, 1)), np.tile(np.eye(3), (3, 1, 1)))
    hd.fast.inverse_kinematics_batch(m.platform, P); hd.fast.phi_batch(m, P)
t3 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t1)
"""


def _compile_times(cache_dir: str, full: bool) -> tuple[float, float, float]:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    out = subprocess.run(
        [sys.executable, "-c", f"FULL = {full}\n" + _COLD],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    )
    a, b, c = (float(v) for v in out.stdout.split())
    return a, b, c


def _mujoco_rows(rows):
    try:
        import mujoco
    except ImportError:
        rows.append(("MuJoCo mj_forward", "skipped: mujoco not installed", "-"))
        return None
    m2 = hd.BondGraphModel(hd.preset("yildiz2012_twobody"))
    mm = mujoco.MjModel.from_xml_string(hd.to_mjcf(m2))
    dd = mujoco.MjData(mm)
    if mm.nkey:
        mujoco.mj_resetDataKeyframe(mm, dd, 0)
    dd.qvel[:] = 0.01
    s = _stats(lambda: mujoco.mj_forward(mm, dd), 5000)
    rows.append(("MuJoCo mj_forward (two-body six-leg MJCF, same run)", _fmt(s), "reference"))
    h = m2.platform.home
    F = m2.holding_forces(h)
    v = np.full(6, 0.01)
    x2 = m2.state(h, v)
    u2 = m2.holding_voltages(h)
    for name, fn in (
        ("rhs", lambda: m2.rhs(0.0, x2, u2)),
        ("forward_dynamics", lambda: m2.forward_dynamics(h, v, F)),
    ):
        fn()
        s2 = _stats(fn, 20000)
        rows.append(
            (
                f"two-body legs: model.{name}",
                _fmt(s2) + f" = {s2[0] / s[0]:.2f} × mj_forward",
                "<= 0.3 × mj_forward",
            )
        )
    return s[0]


def _cvode(sksundae, fast, u):
    """CVODE BDF (scikit-sundae) on the compiled rhs and exact Jacobian via callbacks."""
    import hexadyn.dynamics.model_kernels as k

    b, p, prm = fast.kernel_args
    ws = np.zeros(k.N_WS)
    J19 = np.empty((19, 19))

    def rhsfn(t, y, yp):
        k.rhs_aug(y[:19], u, b, p, prm, 0, yp, ws)

    def jacfn(t, y, yp, JJ):
        k.jacobian(np.ascontiguousarray(y[:19]), u, b, p, prm, 0, J19, ws)
        JJ[:, :] = 0.0
        JJ[:19, :19] = J19

    return sksundae.cvode.CVODE(
        rhsfn, method="BDF", rtol=1e-8, atol=1e-10, jacfn=jacfn, max_num_steps=10**6
    )


def _scenario_rows(rows, model, fast):
    from scipy.integrate import solve_ivp

    from hexadyn.simulation.compiled_run import integrate
    from hexadyn.simulation.scenarios import initial_state, scenario

    x0 = initial_state(model)
    y0 = np.r_[x0, 0.0, 0.0]
    try:
        import sksundae  # optional: pip install scikit-sundae (measured only if present)
    except ImportError:
        sksundae = None
    for n in (1, 2, 3, 4):
        u = np.array(scenario(n).voltages)

        def fun(t, y, u=u):
            return fast.rhs_aug(y[:19], u)

        def jac(t, y, u=u):
            J = np.zeros((21, 21))
            J[:19, :19] = fast.jacobian(t, y[:19], u)
            return J

        ref = integrate(fast, y0, u, (0, 2.0), rtol=1e-12, atol=1e-14, stroke=None).y[-1, :3]
        res = {}
        for meth in ("Radau", "BDF"):
            sol = {}

            def go(meth=meth, sol=sol):
                sol["s"] = solve_ivp(fun, (0, 2.0), y0, method=meth, jac=jac, rtol=1e-8, atol=1e-10)

            w = best_s(go, 2)
            res[f"solve_ivp {meth}"] = (w, np.max(np.abs(sol["s"].y[:3, -1] - ref)))
        if sksundae is not None:
            cv = _cvode(sksundae, fast, u)
            sol = {}
            w = best_s(lambda cv=cv, sol=sol: sol.update(s=cv.solve(np.array([0, 2.0]), y0)), 3)
            res["CVODE BDF (scikit-sundae)"] = (w, np.max(np.abs(sol["s"].y[-1, :3] - ref)))
        out = {}
        w = best_s(lambda u=u, out=out: out.update(r=integrate(fast, y0, u, (0, 2.0), stroke=None)))
        res["compiled Radau5 (hexadyn.simulation.compiled_run)"] = (
            w,
            np.max(np.abs(out["r"].y[-1, :3] - ref)),
        )
        w = best_s(
            lambda n=n: hd.simulate(
                model, x0, scenario(n).inputs, 2.0, method="compiled", stop_at_stroke=False
            ),
            2,
        )
        res['simulate(method="compiled")'] = (w, np.nan)
        target = {1: ">= 1000x (compiled)", 2: ">= 500x (compiled)"}.get(n, ">= 500x (compiled)")
        for name, (w, err) in res.items():
            e = "" if not np.isfinite(err) else f", |Δt(2 s)| {err:.1e} m"
            tg = target if "compiled Radau5" in name else (">= 50x" if "Radau" in name else "-")
            rows.append((f"scenario {n}, 2 s, {name}", f"{2.0 / w:,.0f}x real time{e}", tg))
    if sksundae is None:
        rows.append(
            (
                "CVODE BDF (scikit-sundae)",
                "not installed (620–865x measured with scikit-sundae 1.2.0; "
                "see hexadyn.simulation.compiled_run)",
                "-",
            )
        )


def run() -> list[tuple[str, str, str]]:
    from hexadyn.dynamics.linearize import state_matrices as phi_batch
    from hexadyn.kinematics.ik import inverse_kinematics_batch

    rows: list[tuple[str, str, str]] = []
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    fast = model  # the model evaluates with the kernels itself
    home = model.platform.home
    rng = np.random.default_rng(0)
    x = model.state(home, twist=rng.normal(0, 0.2, 6))
    u = model.holding_voltages(home) + 0.3
    F = 11.0 * x[13:]
    v = x[7:13]

    # -- per call
    s_rhs = _stats(lambda: fast.rhs(0.0, x, u), 20000)
    rows.append(("model.rhs, one call from Python", _fmt(s_rhs), "<= 0.3 × mj_forward"))
    s_fd = _stats(lambda: fast.forward_dynamics(home, v, F), 20000)
    rows.append(("model.forward_dynamics", _fmt(s_fd), "<= 3 µs"))
    s_j = _stats(lambda: fast.jacobian(0.0, x, u), 2000)
    rows.append(("model.jacobian 19x19 exact (complex step in the kernel)", _fmt(s_j), "-"))

    # -- the 3-2-1 platform (two-body legs: beside mj_forward below)
    m3 = hd.OrthogonalModel(hd.preset("liu2012"))
    x3 = m3.state(m3.platform.home, rng.normal(0, 0.1, 6))
    F3 = m3.equilibrium_forces(m3.platform.home)
    s3 = _stats(lambda: m3.rhs(0.0, x3, F3), 20000)
    rows.append(("rhs, 3-2-1 platform", _fmt(s3), "-"))

    # -- batched
    import numba

    n = 100_000
    X = np.tile(x, (n, 1))
    X[:, 7:13] += rng.normal(0, 0.2, (n, 6))
    U = np.tile(u, (n, 1))
    fast.rhs_batch(X[:100], U[:100])
    nt = numba.get_num_threads()
    for threads in sorted({1, nt}):
        numba.set_num_threads(threads)
        w = best_s(lambda: fast.rhs_batch(X, U), 3)
        rows.append(
            (
                f"rhs batched, {n} states, {threads} thread(s)",
                f"{w / n * 1e6:.3f} µs/state",
                "<= 0.5 µs/state",
            )
        )
    numba.set_num_threads(nt)

    _mujoco_rows(rows)

    # -- scenarios
    _scenario_rows(rows, model, fast)

    # -- fixed-rate closed loop (Python controller, compiled plant between samples)
    from hexadyn.simulation.compiled_run import closed_loop

    x0 = model.state(home)
    vh = model.holding_voltages(home)

    def ctrl(t, x):
        return vh + 0.05 * np.sin(2 * np.pi * t) - 2.0 * x[12]

    closed_loop(fast, x0, ctrl, 1000.0, 0.01)
    for rate in (100.0, 1000.0):
        w = best_s(lambda rate=rate: closed_loop(fast, x0, ctrl, rate, 2.0), 2)
        rows.append(
            (
                f"closed loop at {rate:.0f} Hz (zero-order hold), 2 s",
                f"{2.0 / w:,.0f}x real time",
                "-",
            )
        )

    # -- compile times
    with tempfile.TemporaryDirectory() as d:
        full = os.environ.get("HEXADYN_BENCH_COLD") == "1"
        imp, cm, total = _compile_times(d, full)
        rows.append(
            (
                "numba cold compile: model rhs + Jacobian"
                + (" / everything" if full else ""),
                f"{cm:.1f} s" + (f" / {total:.1f} s" if full else ""),
                "-",
            )
        )
        _, cm2, total2 = _compile_times(d, full)
        rows.append(("numba warm start (cache): model rhs + Jacobian", f"{cm2:.2f} s", "-"))

    # -- stability scan and batched IK
    m = 20_000
    pos = np.c_[rng.uniform(-0.03, 0.03, (m, 2)), rng.uniform(0.37, 0.43, m)]
    poses = hd.Pose.from_angles(pos, rng.uniform(-0.1, 0.1, (m, 3)))
    phi_batch(model, poses[:10])

    def scan():
        phi = phi_batch(model, poses)
        chunks = np.array_split(phi, 2 * nt)
        with ThreadPoolExecutor(nt) as ex:
            return np.concatenate(list(ex.map(np.linalg.eigvals, chunks)))

    w = best_s(scan, 3)
    rows.append(
        (
            f"stability scan, compiled Φ + eigvals on {nt} threads ({m} poses)",
            f"{m / w:,.0f} poses/s",
            ">= 50,000 poses/s",
        )
    )
    w_phi = best_s(lambda: phi_batch(model, poses), 3)
    rows.append((f"compiled Φ assembly only ({m} poses)", f"{m / w_phi:,.0f} poses/s", "-"))
    w = best_s(lambda: hd.stability_scan(model, poses), 2)
    rows.append(
        (
            f"hd.stability_scan (its compiled-Φ hook) ({m} poses)",
            f"{m / w:,.0f} poses/s",
            ">= 50,000",
        )
    )
    big = hd.Pose.from_angles(
        np.tile(pos, (10, 1)), np.tile(rng.uniform(-0.1, 0.1, (m, 3)), (10, 1))
    )
    inverse_kinematics_batch(model.platform, big[:10])
    w = best_s(lambda: inverse_kinematics_batch(model.platform, big), 3)
    rows.append(
        (
            f"batched IK + K^L, compiled ({10 * m} poses)",
            f"{10 * m / w:,.0f} poses/s",
            ">= 1,000,000 poses/s",
        )
    )

    if os.environ.get("HEXADYN_BENCH_REPRODUCE") == "1":
        from pathlib import Path

        exe = str(Path(sys.executable).with_name("hexadyn"))
        with tempfile.TemporaryDirectory() as d, tempfile.TemporaryDirectory() as cache:
            env = dict(os.environ, NUMBA_CACHE_DIR=cache)
            for label in ("cold (empty numba cache)", "warm"):
                t0 = time.perf_counter()
                out = subprocess.run(
                    [exe, "reproduce", "--out", d], capture_output=True, timeout=1200, env=env
                )
                w = time.perf_counter() - t0
                value = f"{w:.1f} s" if out.returncode == 0 else f"failed (exit {out.returncode})"
                rows.append((f"hexadyn reproduce, {label}", value, "warm <= 15 s"))
    else:
        rows.append(
            ("hexadyn reproduce", "set HEXADYN_BENCH_REPRODUCE=1 (minutes)", "warm <= 15 s")
        )
    return rows


if __name__ == "__main__":
    for row in run():
        print(" | ".join(row))
