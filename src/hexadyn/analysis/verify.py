"""Cross-checks of a dynamic model: :func:`verify` and the MuJoCo rigid solve.

:func:`verify` runs, for one platform (preset or file), the residuals of docs/two-body-leg.md
§6, each with what it compares and a bound:

============================  ==========================================================
power balance (run)           ΔE_stored − E_in + E_diss along a short voltage run of the
                              file's model (energies integrated as extra ODE states)
paper vs two-body, m = 0      the papers' leg (m_u = I_b = m_g = 0) against two-body legs
                              with zero masses and inertias: forward dynamics
two-body vs MuJoCo (rigid)    forward dynamics against a rigid KKT solve from MuJoCo's
                              mass matrix (mj_fullM), bias forces (qfrc_bias), equality
                              Jacobian (efc_J) and J̇q̇ (site accelerations at q̈ = 0)
two-body vs mj_forward        the same against plain mj_forward (soft constraints; scale)
loop closure                  the exported loops at the states set in MuJoCo (efc_pos,
                              J q̇); zero by construction in hexadyn's model
============================  ==========================================================

MuJoCo's free joint uses qvel = [ṫ (world), ω (body frame)]; hexadyn's twist is
[ω (base frame), ṫ]. :func:`mujoco_state` maps one to the other and completes the legs'
joint positions from the leg directions and their rates from MuJoCo's own constraint
Jacobian, so that hexadyn's leg-spin formula is not used to set MuJoCo's state.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp
from tqdm.auto import tqdm

from hexadyn.dynamics.leg_inertia import PaperLegs
from hexadyn.dynamics.mjcf import leg_joint_names, mujoco_state, to_mjcf
from hexadyn.dynamics.model import N_STATE, BondGraphModel
from hexadyn.dynamics.two_body import TwoBodyLegs
from hexadyn.errors import HexadynError, ParameterError, SimulationError
from hexadyn.pose import Pose

__all__ = [
    "MAX_STATES",
    "Residual",
    "VerifyReport",
    "MujocoMechanism",
    "check_duration",
    "check_states",
    "generic_two_body_legs",
    "random_states",
    "verify",
]


#: the default bound on ``n_states`` (``max_states``): each state costs about 1 ms of
#: checks (measured on yildiz2012: 45 states in 0.06 s without MuJoCo) and about 1.5 kB
MAX_STATES = 100_000
#: seconds and bytes of one verification state, for the estimate in the refusal
SECONDS_PER_STATE, BYTES_PER_STATE = 1e-3, 1500


def check_states(n_states: int, max_states: int | None = MAX_STATES) -> None:
    """ParameterError unless 1 ≤ ``n_states`` ≤ ``max_states`` (None: no upper bound); the
    refusal names the estimated work and memory and the limit."""
    if isinstance(n_states, bool) or not isinstance(n_states, int | np.integer) or n_states < 1:
        raise ParameterError(f"n_states must be an integer >= 1, got {n_states!r}")
    if max_states is not None and n_states > max_states:
        raise ParameterError(
            f"n_states = {n_states:.3g} random states would take about "
            f"{n_states * SECONDS_PER_STATE:.3g} s and {n_states * BYTES_PER_STATE / 2**30:.3g} "
            f"GiB, more than the limit of {max_states:.3g} states; ask for fewer or raise the "
            "limit (max_states= or --max-states)"
        )


#: the longest power-balance run, s: the open-loop run (holding voltages ± 0.2 V) drifts, and
#: within seconds may leave the workspace; 0.3 s (the default) shows the balance to round-off
MAX_DURATION = 10.0


def check_duration(duration: float) -> None:
    """ParameterError unless 0 < ``duration`` ≤ :data:`MAX_DURATION` s (finite)."""
    if isinstance(duration, bool) or not isinstance(duration, int | float | np.floating):
        raise ParameterError(f"duration must be a number of seconds, got {duration!r}")
    if not (np.isfinite(duration) and 0.0 < duration <= MAX_DURATION):
        raise ParameterError(
            f"duration = {duration:g} s of the power-balance run must be in "
            f"(0, {MAX_DURATION:g}] s "
            "(an open-loop run that drifts; the default 0.3 s shows the balance to round-off)"
        )


def _require_mujoco():
    try:
        import mujoco
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ParameterError(
            "this check needs the optional dependency mujoco: pip install mujoco "
            "(or pip install 'hexadyn[mujoco]')"
        ) from exc
    return mujoco


# ---------------------------------------------------------------------- results
@dataclass(frozen=True)
class Residual:
    """One row of a verification: a residual, what it compares, and its bound.

    ``value`` is None for a skipped check (``note`` says why).
    """

    name: str
    compares: str
    value: float | None
    bound: float
    note: str = ""

    @property
    def passed(self) -> bool:
        """True when skipped or ``value <= bound``."""
        return self.value is None or (np.isfinite(self.value) and self.value <= self.bound)


@dataclass
class VerifyReport:
    """The rows of :func:`verify` and a header line (platform, legs, sample size)."""

    header: str
    rows: list[Residual] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        """Whether every residual is within its bound."""
        return all(r.passed for r in self.rows)

    def table(self) -> str:
        """A plain-text table, one row per residual."""
        w0 = max(len(r.name) for r in self.rows)
        w1 = max(len(r.compares) for r in self.rows)
        lines = [self.header, ""]
        lines.append(f"{'check':<{w0}}  {'residual':>10}  {'bound':>8}  {'ok':<4}  compares")
        lines.append("-" * (w0 + w1 + 32))
        for r in self.rows:
            val = "skipped" if r.value is None else f"{r.value:.3e}"
            ok = "ok" if r.passed else "FAIL"
            lines.append(f"{r.name:<{w0}}  {val:>10}  {r.bound:>8.1e}  {ok:<4}  {r.compares}")
            if r.note:
                lines.append(f"{'':<{w0}}  {'':>10}  {'':>8}  {'':<4}  ({r.note})")
        lines.append("")
        lines.append("all residuals within bounds" if self.passed else "SOME RESIDUALS FAIL")
        return "\n".join(lines)


# ---------------------------------------------------------------------- states
def generic_two_body_legs(platform):
    """Generic two-body test legs for a platform with the papers' legs (documented guess).

    Scaled to the home leg length L_h: cylinder 0.40 kg, length 0.7 L_h, COM at 0.3 L_h
    from the base joint, radius 25 mm; piston 0.15 kg, length 0.6 L_h, COM at 0.3 L_h
    from the platform joint, radius 8 mm (uniform solid cylinders).
    """
    home = _home(platform)
    a = home.position + np.asarray(platform.platform_points) @ home.rotation.T
    Lh = float(np.mean(np.linalg.norm(a - platform.base_points, axis=1)))
    mc, lc, rc = 0.40, 0.7 * Lh, 0.025
    mp, lp, rp = 0.15, 0.6 * Lh, 0.008
    return TwoBodyLegs(
        cyl_mass=mc,
        cyl_com=0.3 * Lh,
        cyl_inertia_perp=mc * (3 * rc**2 + lc**2) / 12,
        cyl_inertia_axial=mc * rc**2 / 2,
        pis_mass=mp,
        pis_com=0.3 * Lh,
        pis_inertia_perp=mp * (3 * rp**2 + lp**2) / 12,
        pis_inertia_axial=mp * rp**2 / 2,
        cyl_length=lc,
        pis_length=lp,
    )


def _home(platform) -> Pose:
    if platform.home is None:
        raise ParameterError(
            "verification samples states about the home pose; the platform has none"
        )
    return platform.home


def random_states(
    platform, n: int, *, seed: int = 0, twist_scale: float = 1.0
) -> list[tuple[Pose, NDArray, NDArray]]:
    """``n`` random (pose, twist (6,), leg forces (6,) N) in the workspace about home.

    Poses: home + up to ±15 mm and ±5° (kept if inside the workspace; on a rig whose
    smallest stroke is under 60 mm, ±¼ of that stroke and the rotation that moves the
    farthest platform joint as much); twists: normal with ω ~ 0.5·scale rad/s, ṫ ~
    0.05·scale m/s per axis; forces: normal, 5 N.
    """
    rng = np.random.default_rng(seed)
    home = _home(platform)
    d, a = 0.015, np.radians(5)
    if platform.stroke is not None:
        d = min(d, 0.25 * float(np.min(platform.stroke[:, 1] - platform.stroke[:, 0])))
        a = min(a, d / float(np.linalg.norm(platform.platform_points, axis=1).max()))
    out = []
    tries = 0
    while len(out) < n:
        tries += 1
        if tries > 100 * n:
            raise ParameterError("could not sample workspace poses about home")
        dp = rng.uniform(-d, d, 3)
        da = rng.uniform(-a, a, 3)
        R = Pose.from_angles(np.zeros(3), da).rotation @ home.rotation
        pose = Pose.from_matrix(home.position + dp, R)
        if not bool(platform.in_workspace(pose)):
            continue
        tw = np.r_[rng.normal(0, 0.5, 3), rng.normal(0, 0.05, 3)] * twist_scale
        F = rng.normal(0, 5.0, 6)
        out.append((pose, tw, F))
    return out


# ---------------------------------------------------------------------- MuJoCo
class MujocoMechanism:
    """The exported MJCF of a model loaded in MuJoCo, with state mapping and the rigid (KKT)
    solve.

    Parameters
    ----------
    model : hexadyn.BondGraphModel with TwoBodyLegs or the papers' PaperLegs
    """

    def __init__(self, model) -> None:
        mj = _require_mujoco()
        self.mujoco = mj
        self.model = model
        self.xml = to_mjcf(model)
        self.m = mj.MjModel.from_xml_string(self.xml)
        self.m.opt.jacobian = mj.mjtJacobian.mjJAC_DENSE
        self.d = mj.MjData(self.m)
        m = self.m
        jid = mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, "platform")
        self._plat_body = jid
        fj = m.body_jntadr[jid]
        self._free_q = int(m.jnt_qposadr[fj])
        self._free_v = int(m.jnt_dofadr[fj])
        self._leg_q = np.zeros((6, 3), dtype=int)
        self._leg_v = np.zeros((6, 3), dtype=int)
        for k in range(6):
            for j, nm in enumerate(leg_joint_names(k)):
                i = mj.mj_name2id(m, mj.mjtObj.mjOBJ_JOINT, nm)
                self._leg_q[k, j] = m.jnt_qposadr[i]
                self._leg_v[k, j] = m.jnt_dofadr[i]
        self._site_a = [mj.mj_name2id(m, mj.mjtObj.mjOBJ_SITE, f"a{k + 1}") for k in range(6)]
        self._site_p = [mj.mj_name2id(m, mj.mjtObj.mjOBJ_SITE, f"p{k + 1}") for k in range(6)]
        self._legv = self._leg_v.ravel()

    def set_state(self, pose: Pose, twist: NDArray, forces: NDArray) -> None:
        """Set qpos (:func:`~hexadyn.dynamics.mjcf.mujoco_state`), the platform's qvel, the
        legs' qvel completed through MuJoCo's own constraint Jacobian efc_J, and the motors'
        ctrl; runs mj_forward."""
        mj, m, d = self.mujoco, self.m, self.d
        x = self.model.state(pose, twist, np.zeros(6))
        qpos, qvel = mujoco_state(self.model, x)
        d.qpos[:] = qpos
        d.qvel[:] = 0.0
        d.ctrl[:] = 0.0
        d.ctrl[:6] = forces
        mj.mj_forward(m, d)
        J = self._eq_jacobian()
        fv = np.arange(self._free_v, self._free_v + 6)
        d.qvel[fv] = qvel[fv]
        d.qvel[self._legv] = np.linalg.solve(J[:, self._legv], -J[:, fv] @ qvel[fv])
        mj.mj_forward(m, d)

    def _eq_rows(self) -> NDArray:
        d = self.d
        rows = np.flatnonzero(d.efc_type[: d.nefc] == self.mujoco.mjtConstraint.mjCNSTR_EQUALITY)
        return rows

    def _eq_jacobian(self) -> NDArray:
        d, m = self.d, self.m
        rows = self._eq_rows()
        return np.array(d.efc_J[: d.nefc * m.nv]).reshape(d.nefc, m.nv)[rows]

    def closure(self) -> tuple[float, float]:
        """(max |efc_pos| (m), max |J q̇| (m/s)) over the loops at the current state."""
        rows = self._eq_rows()
        J = self._eq_jacobian()
        return float(np.max(np.abs(self.d.efc_pos[rows]))), float(np.max(np.abs(J @ self.d.qvel)))

    def _jdot_qdot(self, J: NDArray) -> NDArray:
        """J̇ q̇ (18,): anchor accelerations at q̈ = 0 (site1 − site2, sign matched to efc_J)."""
        mj, m, d = self.mujoco, self.m, self.d
        qacc = d.qacc.copy()
        d.qacc[:] = 0.0
        mj.mj_rnePostConstraint(m, d)  # cacc from q̈ = 0: the velocity-product accelerations
        out = np.zeros(18)
        jp1 = np.zeros((3, m.nv))
        jp2 = np.zeros((3, m.nv))
        res = np.zeros(6)
        for k in range(6):
            acc = []
            for s in (self._site_a[k], self._site_p[k]):
                mj.mj_objectAcceleration(m, d, mj.mjtObj.mjOBJ_SITE, s, res, 0)
                acc.append(res[3:].copy())
            mj.mj_jacSite(m, d, jp1, None, self._site_a[k])
            mj.mj_jacSite(m, d, jp2, None, self._site_p[k])
            Jk = J[3 * k : 3 * k + 3]
            sign = 1.0 if np.abs(Jk - (jp1 - jp2)).max() <= np.abs(Jk + (jp1 - jp2)).max() else -1.0
            out[3 * k : 3 * k + 3] = sign * (acc[0] - acc[1])
        d.qacc[:] = qacc
        return out

    def accelerations(self) -> tuple[NDArray, NDArray]:
        """(rigid, soft) twist rates [ω̇, ẗ] (6,) at the current state (after set_state).

        rigid: [M Jᵀ; J 0][q̈; −λ] = [qfrc_actuator + qfrc_passive − qfrc_bias; −J̇q̇];
        soft: MuJoCo's own mj_forward q̈.
        """
        mj, m, d = self.mujoco, self.m, self.d
        nv = m.nv
        M = np.zeros((nv, nv))
        try:  # MuJoCo >= 3.3: mj_fullM(m, d, dst); before: mj_fullM(m, dst, d.qM)
            mj.mj_fullM(m, d, M)
        except TypeError:
            mj.mj_fullM(m, M, d.qM)
        J = self._eq_jacobian()
        tau = d.qfrc_actuator + d.qfrc_passive - d.qfrc_bias
        jd = self._jdot_qdot(J)
        nc = J.shape[0]
        K = np.zeros((nv + nc, nv + nc))
        K[:nv, :nv] = M
        K[:nv, nv:] = J.T
        K[nv:, :nv] = J
        sol = np.linalg.solve(K, np.r_[tau, -jd])
        return self._twist_rate(sol[:nv]), self._twist_rate(np.array(d.qacc))

    def _twist_rate(self, qacc: NDArray) -> NDArray:
        R = np.array(self.d.xmat[self._plat_body]).reshape(3, 3)
        fv = self._free_v
        return np.r_[R @ qacc[fv + 3 : fv + 6], qacc[fv : fv + 3]]

    def body_velocities(self, body: str) -> tuple[NDArray, NDArray]:
        """(angular velocities, COM velocities) (6, 3) of the bodies ``cyl`` or ``pis`` 1..6,
        rad/s and m/s, world frame (MuJoCo's mj_objectVelocity at the body COM)."""
        mj, m, d = self.mujoco, self.m, self.d
        w = np.zeros((6, 3))
        v = np.zeros((6, 3))
        res = np.zeros(6)
        for k in range(6):
            b = mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, f"{body}{k + 1}")
            mj.mj_objectVelocity(m, d, mj.mjtObj.mjOBJ_BODY, b, res, 0)
            w[k], v[k] = res[:3], res[3:]
        return w, v

    def leg_angular_velocities(self) -> NDArray:
        """Cylinder angular velocities (6, 3), rad/s, world frame (MuJoCo's)."""
        return self.body_velocities("cyl")[0]


def _rel(a: NDArray, b: NDArray) -> float:
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def compare_with_mujoco(model, states, bar=None) -> dict[str, float]:
    """Max relative residuals of ``model.forward_dynamics`` against MuJoCo on ``states``
    (``bar``: a tqdm progress bar advanced once per state, or None).

    Returns keys ``rigid``, ``soft`` (relative, max over states of max|Δ|/max|ref|),
    ``closure_pos`` (m), ``closure_vel`` (m/s).
    """
    mech = MujocoMechanism(model)
    rig = soft = cp = cv = 0.0
    for pose, tw, F in states:
        if bar is not None:
            bar.update()
        mech.set_state(pose, tw, F)
        a_r, a_s = mech.accelerations()
        a = model.forward_dynamics(pose, tw, F)
        rig = max(rig, _rel(a, a_r))
        soft = max(soft, _rel(a, a_s))
        p, v = mech.closure()
        cp, cv = max(cp, p), max(cv, v)
    return {"rigid": rig, "soft": soft, "closure_pos": cp, "closure_vel": cv}


# ---------------------------------------------------------------------- power balance
def power_balance_run(model, *, duration: float = 0.3, amplitude: float = 0.2) -> float:
    """Relative energy residual |ΔE_stored − E_in + E_diss| / max(E_in, E_diss, |ΔE|) of a run
    with V_i = V_hold,i + amplitude·sin(2πt + i) V (docs/two-body-leg.md §6), energies
    integrated as two extra ODE states (LSODA, rtol 1e-10)."""
    home = _home(model.platform)
    Vh = model.holding_voltages(home)
    x0 = model.state(home)
    ph = np.arange(6, dtype=float)

    def volts(t):
        return Vh + amplitude * np.sin(2 * np.pi * t + ph)

    def f(t, y):
        x = y[:N_STATE]
        u = volts(t)
        pw = model.power(x, u)
        return np.r_[model.rhs(t, x, u), pw.input, pw.dissipation]

    check_duration(duration)
    reached = [0.0]

    def f_named(t, y):
        try:
            out = f(t, y)
        except HexadynError as exc:  # e.g. K^L singular: the drifting run left the workspace
            raise SimulationError(
                f"power-balance run: the open-loop run left the workspace after t = "
                f"{reached[0]:.3g} s of {duration:g} s ({exc}); ask for a shorter duration"
            ) from exc
        reached[0] = max(reached[0], t)
        return out

    # LSODA: the electrical poles near −Ra/La make the run stiff (DOP853 is ~15× slower)
    sol = solve_ivp(
        f_named, (0.0, duration), np.r_[x0, 0.0, 0.0], method="LSODA", rtol=1e-10, atol=1e-12
    )
    if not sol.success:
        raise SimulationError(f"power-balance run failed: {sol.message}")
    xe = sol.y[:N_STATE, -1]
    dE = model.energy(xe).total - model.energy(x0).total
    Ein, Ed = sol.y[N_STATE, -1], sol.y[N_STATE + 1, -1]
    return float(abs(dE - Ein + Ed) / max(abs(Ein), abs(Ed), abs(dE)))


def free_motion_drift(model, *, duration: float = 0.5, seed: int = 0) -> float:
    """Relative energy drift max_t |E(t) − E(0)| / E(0) of free motion: g = 0, F = 0, no
    friction, a random initial twist from home (docs/two-body-leg.md §6), DOP853 at rtol
    1e-12.
    """
    m0 = model.with_params(g=0.0, R_L=0.0, R_theta=0.0)
    rng = np.random.default_rng(seed)
    v0 = np.r_[rng.normal(0, 0.15, 3), rng.normal(0, 0.015, 3)]
    x0 = m0.state(_home(model.platform), v0, np.zeros(6))
    F = np.zeros(6)
    sol = solve_ivp(
        lambda t, x: m0.rhs_force(t, x, F),
        (0.0, duration),
        x0,
        method="DOP853",
        rtol=1e-12,
        atol=1e-14,
        t_eval=np.linspace(0.0, duration, 11),
    )
    if not sol.success:
        raise SimulationError(f"free-motion run failed: {sol.message}")
    E0 = m0.energy(x0).total
    return float(max(abs(m0.energy(x).total - E0) for x in sol.y.T) / E0)


# ---------------------------------------------------------------------- verify
def verify(
    platform,
    *,
    n_states: int = 50,
    seed: int = 0,
    duration: float = 0.3,
    use_mujoco: bool = True,
    max_states: int | None = MAX_STATES,
    progress: bool = False,
) -> VerifyReport:
    """Run the cross-checks for ``platform`` (a :class:`~hexadyn.Platform`) and return the rows.

    The model is ``BondGraphModel(platform)`` (the file's legs). The MuJoCo rows use the
    file's two-body legs, or :func:`generic_two_body_legs` where the file has the papers'
    legs (those files get one more row: the papers' legs against their lumped MJCF export),
    with R_θ = 0 (MuJoCo's hinge damping is not the model's R_θ; R_L maps exactly).
    ``n_states`` above ``max_states`` (default :data:`MAX_STATES`; None: no bound) is refused
    before any work, naming the estimate (:func:`check_states`). ``progress``: a tqdm bar
    over the states (stderr).
    """
    check_states(n_states, max_states)
    check_duration(duration)
    model = BondGraphModel(platform)
    states = random_states(platform, n_states, seed=seed)
    file_two_body = isinstance(model.legs, TwoBodyLegs)
    legs_desc = repr(model.legs) if file_two_body else "the papers' legs"
    report = VerifyReport(
        f"hexadyn verify: {platform.name} (legs: {legs_desc}); {n_states} random workspace "
        f"states, seed {seed}"
    )
    rows = report.rows
    # 1. power balance along a run
    rows.append(
        Residual(
            "power balance (run)",
            f"|dE_stored - E_in + E_diss| / max(...) over a {duration:g} s voltage run "
            "(V_hold + 0.2 sin(2 pi t + i) V)",
            power_balance_run(model, duration=duration),
            1e-7,
        )
    )
    rows.append(
        Residual(
            "energy drift (free)",
            "max |E(t) - E(0)| / E(0), 0.5 s from home with a random twist, g = 0, F = 0, "
            "no friction",
            free_motion_drift(model, seed=seed),
            1e-9,
        )
    )
    # 2. papers' leg vs two-body with zero masses
    c_g = 0.5 if model.params.c_g is None else model.params.c_g  # m_g = 0: c_g does not enter
    paper0 = model.with_legs(PaperLegs(0.0, 0.0, 0.0, c_g))
    tb = model.legs if file_two_body else generic_two_body_legs(platform)
    two0 = model.with_legs(tb.with_masses_scaled(0.0))
    r0 = 0.0
    bar = tqdm(
        total=n_states * (2 if use_mujoco else 1),
        desc="verify (random states)",
        unit="state",
        disable=not progress,
        leave=False,
    )
    for pose, tw, F in states:
        bar.update()
        r0 = max(r0, _rel(two0.forward_dynamics(pose, tw, F), paper0.forward_dynamics(pose, tw, F)))
    rows.append(
        Residual(
            "paper vs two-body, m = 0",
            "forward dynamics, papers' leg (m_u = I_b = m_g = 0) vs two-body legs with zero "
            "masses/inertias (max rel.)",
            r0,
            1e-12,
        )
    )
    # 3.-5. MuJoCo
    names = (
        (
            "two-body vs MuJoCo (rigid)",
            "forward dynamics vs KKT solve from mj_fullM, qfrc_bias, efc_J, J'q' (max rel.)",
            "rigid",
            1e-9,
        ),
        (
            "two-body vs mj_forward",
            "forward dynamics vs plain mj_forward, soft constraints (max rel.; for scale)",
            "soft",
            1e-2,
        ),
        (
            "loop closure (position)",
            "max |efc_pos| of the six connect loops, m",
            "closure_pos",
            1e-12,
        ),
        ("loop closure (velocity)", "max |J qvel| of the loops, m/s", "closure_vel", 1e-12),
    )
    res = None
    note = ""
    if use_mujoco:
        try:
            _require_mujoco()
        except ParameterError:
            note = "mujoco not installed"
        else:
            mj_model = model.with_legs(tb).with_params(R_theta=0.0)
            try:
                res = compare_with_mujoco(mj_model, states, bar)
            except ParameterError as exc:  # legs MuJoCo cannot take (e.g. a massless body)
                note = f"not exportable to MuJoCo: {exc}"
            else:
                if not file_two_body:
                    note = "generic two-body test legs (the file has the papers' legs)"
    else:
        note = "--no-mujoco"
    skip_note = note if res is None else ""
    for nm, what, key, bound in names:
        rows.append(Residual(nm, what, None if res is None else res[key], bound, note))
        note = "" if res is not None else note
    if not file_two_body:  # the papers' legs themselves, through their lumped export
        value, note = None, skip_note
        if use_mujoco and not skip_note.startswith("mujoco not"):
            try:
                value = compare_with_mujoco(model.with_params(R_theta=0.0), states)["rigid"]
            except ParameterError as exc:
                note = f"not exportable to MuJoCo: {exc}"
        rows.append(
            Residual(
                "papers' legs vs MuJoCo (rigid)",
                "forward dynamics of the file's papers' legs vs the KKT solve of their lumped "
                "MJCF export (slide armature m_u, cylinder inertia I_b, leg weight as a load; "
                "max rel.)",
                value,
                1e-9,
                note,
            )
        )
    bar.close()
    return report
