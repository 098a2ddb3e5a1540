"""The task a study runs per sample: simulate, track, or stability at poses.

A task is built from a small JSON *spec* (the rig's TOML mapping, the task table, the metrics
and limits; :func:`spec_of`), never from compiled objects, so a batch travels to any worker
as text. Each worker process builds its models once per spec and geometry
(:func:`task_for` caches them; numba loads its on-disk cache on the first call), then runs
batches: :func:`run_batch` gives one row per sample with the varied values, the kept metrics,
``passed`` (when the study has limits), ``status`` ("ok", "stopped": the run ended early, or
"error") and ``message``. A failing sample is recorded as a row, never raised.

Varied names (:func:`check_name`): a scalar ``[model]`` parameter (m_p, Kt, …), ``payload``
(kg, a point mass at the platform frame's origin on the plant: :class:`hexadyn.Payload`),
``TABLE.KEY`` of the rig file (``geometry.platform_radius``), ``task.KEY`` (a number of the
task table) and, for stability, the pose coordinates x, y, z (m), gamma, beta, alpha (rad,
xyz angles). In a tracking study the model parameters and the payload change the *plant*
only: the controller keeps the nominal model (the uncertainty it does not know);
``controller_model = "plant"`` gives it the plant's parameters instead.
"""

from __future__ import annotations

import copy
import functools
import json
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.analysis.scan import stability_scan
from hexadyn.control.closed_loop import default_circle, track
from hexadyn.control.tracking import design_gains
from hexadyn.control.trajectories import Sinusoid, StepReference
from hexadyn.design.requirements import actuator_requirements
from hexadyn.design.stiffness import stiffness
from hexadyn.design.workspace import workspace
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.dynamics.payload import Payload
from hexadyn.errors import ConfigError
from hexadyn.geometry.platform import Platform
from hexadyn.parameters import PARAM_NAMES
from hexadyn.pose import Pose
from hexadyn.simulation.driver import simulate
from hexadyn.simulation.scenarios import scenario
from hexadyn.studies.metrics import (
    METRICS,
    POSE_METRICS,
    check_limits,
    passes,
    simulation_metrics,
    stability_metrics,
    tracking_metrics,
)

__all__ = [
    "MODEL_NAMES",
    "POSE_NAMES",
    "RIG_TABLES",
    "TASKS",
    "check_name",
    "check_task",
    "run_batch",
    "spec_of",
    "task_for",
]

#: the pose coordinates a stability sample may set (m; rad, xyz angles)
POSE_NAMES = ("x", "y", "z", "gamma", "beta", "alpha")
#: scalar ``[model]`` parameters a study may vary by bare name (I_P is a 3 × 3 matrix,
#: gravity a vector; g is its magnitude)
MODEL_NAMES = tuple(n for n in PARAM_NAMES if n not in ("I_P", "gravity"))
#: rig tables a dotted name ``TABLE.KEY`` may set
RIG_TABLES = ("geometry", "stroke", "home", "model", "limits", "two_body_legs")
#: a message longer than this is cut (one line per sample in the results)
MAX_MESSAGE = 300


def check_name(name: str) -> None:
    """Refuse a varied name that no task can set (:class:`ConfigError`)."""
    if name in MODEL_NAMES or name == "payload" or name in POSE_NAMES:
        return
    table, _, key = name.partition(".")
    if key and (table == "task" or table in RIG_TABLES):
        return
    raise ConfigError(
        f"study: cannot vary {name!r}: expected a model parameter ({', '.join(MODEL_NAMES)}), "
        f"payload, a pose coordinate ({', '.join(POSE_NAMES)}), task.KEY or "
        f"{'|'.join(RIG_TABLES)}.KEY"
    )


def spec_of(study: Any) -> str:
    """The JSON text a worker needs to run the study's samples."""
    return json.dumps(
        {
            "rig": study.rig,
            "task": dict(study.task),
            "names": list(study.names),
            "metrics": list(study.metrics),
            "limits": dict(study.limits),
            "t_from": study.t_from,
        },
        sort_keys=True,
    )


def _one_line(exc: BaseException) -> str:
    text = f"{type(exc).__name__}: {exc}".replace("\n", " ")
    return text if len(text) <= MAX_MESSAGE else text[: MAX_MESSAGE - 1] + "…"


class Task:
    """Base class: keys of the task table with their defaults, the metrics, the batch loop."""

    kind = ""
    #: task keys and their defaults
    keys: dict[str, Any] = {}
    #: the metrics it computes, and those kept when the study names none
    metrics: tuple[str, ...] = ()
    default_metrics: tuple[str, ...] = ()
    #: samples the runner times to choose the batch size
    pilot_size = 2

    def __init__(self, spec: Mapping[str, Any]) -> None:
        self.rig = spec["rig"]
        table = dict(spec["task"])
        table.pop("kind", None)
        unknown = sorted(set(table) - set(self.keys))
        if unknown:
            raise ConfigError(
                f"study: [task] key {unknown[0]!r} is not a key of a {self.kind} task; "
                f"allowed: {', '.join(sorted(self.keys)) or 'none'}"
            )
        self.options = {**self.keys, **table}
        self.names = tuple(spec["names"])
        for n in self.names:
            check_name(n)
            if n.startswith("task.") and n[5:] not in self.keys:
                raise ConfigError(f"study: cannot vary {n!r}: not a key of a {self.kind} task")
            if n in POSE_NAMES and self.kind != "stability":
                raise ConfigError(f"study: pose coordinate {n!r} varies a stability task only")
        self.keep = tuple(spec["metrics"]) or self.default_metrics
        for m in self.keep:
            if m not in self.metrics:
                raise ConfigError(
                    f"study: metric {m!r} is not kept by a {self.kind} task; "
                    f"available: {', '.join(self.metrics)}"
                )
        self.limits = dict(spec.get("limits") or {})
        check_limits(self.limits, self.metrics)
        self.t_from = spec.get("t_from")

    # -------------------------------------------------------------- rig and models
    def split(self, values: Mapping[str, float]) -> tuple[tuple, dict, float]:
        """(rig changes ((table, key, value), …) sorted, task options, payload kg)."""
        rig, opts, payload = [], dict(self.options), 0.0
        for name, v in values.items():
            if name in MODEL_NAMES:
                rig.append(("model", name, float(v)))
            elif name == "payload":
                payload = float(v)
            elif name.startswith("task."):
                opts[name[5:]] = float(v)
            elif "." in name:
                table, _, key = name.partition(".")
                rig.append((table, key, float(v)))
        return tuple(sorted(rig)), opts, payload

    @functools.lru_cache(maxsize=64)  # noqa: B019 - one task object per spec and process
    def platform(self, changes: tuple) -> Platform:
        data = copy.deepcopy(self.rig)
        for table, key, v in changes:
            data.setdefault(table, {})[key] = v
        return Platform.from_dict(data, source=str(data.get("name", "rig")))

    @functools.lru_cache(maxsize=64)  # noqa: B019
    def base_model(self, geometry: tuple) -> BondGraphModel:
        """The model of the rig with these non-[model] changes, nominal parameters."""
        return BondGraphModel(self.platform(geometry))

    def model(self, changes: tuple, payload: float = 0.0) -> BondGraphModel:
        """The model with every change: the geometry's cached model, then
        :meth:`BondGraphModel.with_params` for the [model] values and
        :meth:`BondGraphModel.with_payload` for a point-mass payload (kg) at the platform
        frame's origin."""
        base = self.base_model(tuple(c for c in changes if c[0] != "model"))
        params = {key: v for table, key, v in changes if table == "model"}
        model = base.with_params(**params) if params else base
        return model.with_payload(Payload(payload, np.zeros(3))) if payload else model

    # -------------------------------------------------------------- samples
    def run_one(self, values: Mapping[str, float], sample: int) -> tuple[dict, str, str]:
        """Metrics, status and message of one sample (raises on failure)."""
        raise NotImplementedError

    def run_batch(self, columns: Mapping[str, NDArray], samples: NDArray) -> dict[str, Any]:
        """Columns of the metrics (all of this task's), status and message for a batch."""
        n = len(samples)
        out = {m: np.full(n, np.nan) for m in self.metrics}
        status = np.full(n, "ok", dtype=object)
        message = np.full(n, "", dtype=object)
        for i in range(n):
            values = {k: float(columns[k][i]) for k in self.names}
            try:
                metrics, st, msg = self.run_one(values, int(samples[i]))
            except Exception as exc:  # a failing sample is a result, not the end of a study
                status[i], message[i] = "error", _one_line(exc)
                continue
            for k, v in metrics.items():
                out[k][i] = v
            status[i], message[i] = st, msg
        return {**out, "status": status, "message": message}


class TrackTask(Task):
    """Track a trajectory with a controller (:func:`hexadyn.control.closed_loop.track`)."""

    kind = "track"
    keys = {
        "trajectory": "circle",  # circle | sine | step
        "controller": "ctc",  # ctc | pd | lqr
        "duration": 1.0,  # s
        "rate": 1000.0,  # Hz, zero-order hold
        "radius": 0.02,  # m, circle
        "frequency": 0.5,  # Hz, circle and sine
        "amplitude": 0.01,  # m, sine (z) and step (z rise)
        "omega_n": 20.0,  # rad/s, ctc and pd gain design
        "zeta": 1.0,
        "noise": 0.0,  # m, leg-length noise σ
        "noise_seed": 0,  # the sample's noise stream is noise_seed + sample
        "v_limit": 10.0,  # V
        "controller_model": "nominal",  # nominal | plant
    }
    metrics = (
        "max_error",
        "max_angle_error",
        "rms_error",
        "final_error",
        "settle_time",
        "peak_voltage",
        "peak_command",
        "saturation_fraction",
        "energy",
        "t_end",
        *POSE_METRICS,
    )
    default_metrics = ("max_error", "rms_error", "peak_voltage", "saturation_fraction", "energy")

    def __init__(self, spec: Mapping[str, Any]) -> None:
        super().__init__(spec)
        self._trajectories: dict[tuple, Any] = {}
        o = self.options
        for key, allowed in (
            ("trajectory", ("circle", "sine", "step")),
            ("controller", ("ctc", "pd", "lqr")),
            ("controller_model", ("nominal", "plant")),
        ):
            if o[key] not in allowed:
                raise ConfigError(
                    f"study: [task] {key} = {o[key]!r}; expected one of {', '.join(allowed)}"
                )

    def trajectory(self, geometry: tuple, model: BondGraphModel, o: Mapping[str, Any]):
        """The reference of the options ``o`` around the home pose of ``model``, whose rig
        changes are ``geometry`` (cached per geometry and options)."""
        key = (geometry, o["trajectory"], o["radius"], o["frequency"], o["amplitude"])
        if key not in self._trajectories:
            self._trajectories[key] = self._make_trajectory(model, o)
        return self._trajectories[key]

    def _make_trajectory(self, model: BondGraphModel, o: Mapping[str, Any]):
        home = model.platform.home
        q0 = np.r_[home.position, home.angles()]
        if o["trajectory"] == "circle":
            return default_circle(model, radius=o["radius"], frequency=o["frequency"])
        if o["trajectory"] == "sine":
            amp = [0, 0, o["amplitude"], 0, 0, 0]
            return Sinusoid(amp, 2 * np.pi * o["frequency"], offset=q0)
        return StepReference(q0, q0 + [0, 0, o["amplitude"], 0, 0, 0], t0=0.2, rise=0.5)

    def run_one(self, values, sample):
        changes, o, payload = self.split(values)
        plant = self.model(changes, payload)
        geometry = tuple(c for c in changes if c[0] != "model")
        if o["controller_model"] == "plant":
            model = plant
        else:  # the geometry is known to the controller, the dynamic parameters are not
            model = self.base_model(geometry)
        kw: dict[str, Any] = {}
        if o["controller"] == "ctc":
            kw["gains"] = design_gains(o["omega_n"], o["zeta"])
        elif o["controller"] == "pd":
            kw.update(omega_n=o["omega_n"], zeta=o["zeta"])
        res = track(
            model, self.trajectory(geometry, model, o), o["controller"], plant=plant,
            duration=o["duration"], rate=o["rate"], noise=o["noise"],
            seed=int(o["noise_seed"]) + sample, v_limit=o["v_limit"], **kw,
        )  # fmt: skip
        status = "ok" if res.status == "completed" else "stopped"
        return tracking_metrics(res, self.t_from), status, res.message


class SimulateTask(Task):
    """Simulate the open-loop model under constant voltages (:func:`hexadyn.simulate`) from
    rest at home with the plant's holding currents."""

    kind = "simulate"
    keys = {
        "scenario": 1,  # the papers' scenario 1..4, unless voltages are given
        "voltages": None,  # six constant voltages, V
        "duration": 1.0,  # s
        "n_points": 101,
        "method": "compiled",
    }
    metrics = (
        *POSE_METRICS,
        "peak_voltage",
        "energy",
        "energy_balance",
        "min_leg_length",
        "max_leg_length",
        "t_end",
    )
    default_metrics = (*POSE_METRICS, "energy", "t_end")

    def run_one(self, values, sample):
        changes, o, payload = self.split(values)
        model = self.model(changes, payload)
        if o["voltages"] is not None:
            volts = np.broadcast_to(np.asarray(o["voltages"], dtype=float), (6,))
        else:
            volts = scenario(int(o["scenario"])).voltages
        res = simulate(
            model, model.state(model.platform.home), volts, float(o["duration"]),
            n_points=int(o["n_points"]), method=o["method"],
        )  # fmt: skip
        return simulation_metrics(res), ("ok" if res.success else "stopped"), res.message


class StabilityTask(Task):
    """Eigenvalues of Φ (and the full linearisation with ``full = true``) at poses
    (:func:`hexadyn.stability_scan`), a batch of poses per geometry at once."""

    kind = "stability"
    keys = {"full": False}
    metrics = (
        "max_real_part",
        "min_real_part",
        "slowest_mechanical",
        "stable",
        "in_workspace",
        "full_max_real_part",
        "open_loop_stable",
    )
    default_metrics = ("max_real_part", "min_real_part", "stable", "in_workspace")
    pilot_size = 256

    def poses(self, plat: Platform, columns: Mapping[str, NDArray], idx: NDArray) -> Pose:
        home = plat.home
        q0 = np.r_[home.position, home.angles()] if home is not None else np.zeros(6)
        q = np.tile(q0, (idx.size, 1))
        for j, n in enumerate(POSE_NAMES):
            if n in columns:
                q[:, j] = np.asarray(columns[n], dtype=float)[idx]
        return Pose.from_angles(q[:, :3], q[:, 3:])

    def _scan(self, changes: tuple, columns, idx: NDArray) -> dict[str, NDArray]:
        model = self.model(changes)
        scan = stability_scan(model, self.poses(model.platform, columns, idx), full=self.full)
        return stability_metrics(scan)

    @property
    def full(self) -> bool:
        return bool(self.options["full"])

    def run_batch(self, columns, samples):
        n = len(samples)
        out = {m: np.full(n, np.nan) for m in self.metrics}
        status = np.full(n, "ok", dtype=object)
        message = np.full(n, "", dtype=object)
        rig_names = [k for k in self.names if k not in POSE_NAMES]
        keys = [self.split({k: columns[k][i] for k in rig_names})[0] for i in range(n)]
        groups: dict[tuple, list[int]] = {}
        for i, key in enumerate(keys):
            groups.setdefault(key, []).append(i)
        for key, rows in groups.items():
            idx = np.asarray(rows)
            try:
                values = self._scan(key, columns, idx)
            except Exception:  # find the failing poses one by one
                values = None
            if values is not None:
                for k, v in values.items():
                    out[k][idx] = v
                continue
            for i in rows:
                try:
                    one = self._scan(key, columns, np.asarray([i]))
                except Exception as exc:
                    status[i], message[i] = "error", _one_line(exc)
                    continue
                for k, v in one.items():
                    out[k][i] = v[0]
        return {**out, "status": status, "message": message}


class DesignTask(Task):
    """The design analyses of one geometry (:mod:`hexadyn.design`): the translational
    workspace volume at the home orientation (:func:`hexadyn.workspace`), the stiffness on
    spring legs at home (:func:`hexadyn.stiffness`) and the actuator requirements along a
    reference circle about home (:func:`hexadyn.design.requirements.actuator_requirements`,
    inverse dynamics: what the motors must supply)."""

    kind = "design"
    keys = {
        "resolution": 21,  # workspace grid cells per axis
        "max_condition": 1e3,  # bound on cond(K^L) inside the workspace
        "leg_stiffness": 1e7,  # N/m, axial stiffness of each leg
        "radius": 0.02,  # m, the reference circle
        "frequency": 0.5,  # Hz
        "duration": 2.0,  # s of the circle, sampled every 0.01 s
    }
    metrics = (
        "workspace_volume",
        "min_stiffness",
        "lowest_frequency",
        "peak_voltage",
        "peak_current",
        "peak_force",
    )
    default_metrics = metrics

    def run_one(self, values, sample):
        changes, o, payload = self.split(values)
        model = self.model(changes, payload)
        vol = workspace(model.platform, resolution=int(o["resolution"]),
                        max_condition=float(o["max_condition"])).volume  # fmt: skip
        st = stiffness(model, leg_stiffness=float(o["leg_stiffness"]))
        lam = st.eigenvalues[0]
        ref = default_circle(model, radius=float(o["radius"]), frequency=float(o["frequency"]))
        req = actuator_requirements(model, ref, times=np.arange(0.0, float(o["duration"]), 0.01))
        return (
            {
                "workspace_volume": vol,
                "min_stiffness": float(np.linalg.eigvalsh(st.matrix[3:, 3:])[0]),
                "lowest_frequency": float(np.sqrt(lam) / (2 * np.pi)) if lam > 0 else 0.0,
                "peak_voltage": float(req.peak("voltage").max()),
                "peak_current": float(req.peak("current").max()),
                "peak_force": float(req.peak("force").max()),
            },
            "ok",
            "",
        )


#: task kind -> class
TASKS: dict[str, type[Task]] = {"track": TrackTask, "simulate": SimulateTask,
                                "stability": StabilityTask, "design": DesignTask}  # fmt: skip


@functools.lru_cache(maxsize=8)
def task_for(spec: str) -> Task:
    """The task of a spec (:func:`spec_of`), built once per process and spec."""
    data = json.loads(spec)
    kind = data["task"].get("kind")
    if kind not in TASKS:
        raise ConfigError(f"study: [task] kind = {kind!r}; expected one of {', '.join(TASKS)}")
    return TASKS[kind](data)


def check_task(study: Any) -> None:
    """Build the study's task once (checks its keys, names, metrics and limits)."""
    task_for(spec_of(study))


def run_batch(spec: str, samples: NDArray, columns: Mapping[str, NDArray]) -> dict[str, Any]:
    """One batch: {"sample", the varied values, the kept metrics, "passed" (with limits),
    "status", "message"} as columns, one entry per sample."""
    task = task_for(spec)
    samples = np.asarray(samples, dtype=np.int64)
    res = task.run_batch(columns, samples)
    out: dict[str, Any] = {"sample": samples}
    for k in task.names:
        out[k] = np.asarray(columns[k], dtype=float)
    for k in task.keep:
        out[k] = res[k]
    if task.limits:
        ok = passes(task.limits, res) & (res["status"] == "ok")
        out["passed"] = ok.astype(bool)
    out["status"] = res["status"].astype(str)
    out["message"] = res["message"].astype(str)
    return out


def metric_unit(name: str) -> str:
    """The unit of a metric ("" when dimensionless or unknown)."""
    return METRICS.get(name, ("", ""))[0]
