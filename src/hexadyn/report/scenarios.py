"""Report section: the four voltage scenarios of [Y12] Figs. 13–17 on ``yildiz2012`` and
``yildiz2012_damped`` — figures and the paper-versus-hexadyn table."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from hexadyn.dynamics.model import BondGraphModel
from hexadyn.geometry.presets import preset
from hexadyn.plotting.simulation import plot_compare, plot_result
from hexadyn.report.markdown import table as markdown_table
from hexadyn.report.runs import add_run
from hexadyn.simulation.scenarios import (
    PAPER,
    calibrate_leg_gravity,
    minimum_length_pose,
    run_scenario,
    scenario,
)

#: simulated time per scenario, s (the paper's amplitudes are reached at 2.7–3.9 s, §6.2)
SCENARIO_DURATION = 4.0


@dataclass(frozen=True)
class RunConfig:
    """One configuration the four scenarios run in.

    Attributes
    ----------
    label : name in tables and figure files
    preset : preset name
    start : "home" or "minimum" (every leg at 350 mm),
        :func:`hexadyn.simulation.scenarios.initial_state`
    calibrate : recalibrate m_g so that 3.357 V holds the start pose (docs/model.md,
        scenarios started at minimum leg length)
    stop_at_stroke : end stops on (``yildiz2012`` tips over and would otherwise fall through
        the base) or off (as the independent reference runs; the first crossing is listed)
    reference : the independent reference runs' values per scenario (docs/model.md), paper angles
    """

    label: str
    preset: str
    start: str = "home"
    calibrate: bool = False
    stop_at_stroke: bool = False
    reference: dict[int, str] = field(default_factory=dict)

    def model(self):

        m = BondGraphModel(preset(self.preset))
        if self.calibrate:
            pose = m.platform.home if self.start == "home" else minimum_length_pose(m.platform)
            m = calibrate_leg_gravity(m, pose)
        return m

    def describe(self) -> str:
        where = "from home" if self.start == "home" else "from all legs at 350 mm"
        cal = ", m_g recalibrated so 3.357 V holds there" if self.calibrate else ""
        stops = "end stops" if self.stop_at_stroke else "no end stops"
        return f"`{self.preset}` {where}{cal}, {stops}"


_TIPS = "tips over: dz_max 17.1 mm at 1.72 s, tilt 0.23 rad"
#: the configurations of the scenario section, with the independent reference runs' values
#: (cases A, C and D)
SCENARIO_RUNS: tuple[RunConfig, ...] = (
    RunConfig(
        "yildiz2012",
        "yildiz2012",
        stop_at_stroke=True,
        reference={1: "dz 30.1 mm at 1 s", 2: _TIPS, 3: _TIPS + " (mirrored)", 4: _TIPS},
    ),
    RunConfig(
        "yildiz2012_damped",
        "yildiz2012_damped",
        reference={
            1: "dz 26.7 mm at 1 s",
            2: "27 mm at 2.70 s: (+0.231, +0.131)",
            3: "30 mm at 2.96 s: (−0.250, +0.142)",
            4: "38 mm at 3.61 s: A_y −0.341",
        },
    ),
    RunConfig(
        "yildiz2012_damped_min",
        "yildiz2012_damped",
        start="minimum",
        calibrate=True,
        reference={
            1: "dz 25.8 mm at 1 s",
            2: "27 mm at 2.69 s: (+0.223, +0.127)",
            3: "30 mm at 2.93 s: (−0.241, +0.137)",
            4: "38 mm at 3.54 s: A_y −0.327",
        },
    ),
)
#: output sampling of the scenario runs, s
SCENARIO_DT = 0.005
#: resolution of the report's figures, dots per inch
FIGURE_DPI = 80
#: solver settings of the report's runs: hd.simulate's default compiled Radau IIA (order 5,
#: Hairer and Wanner's RADAU5) at rtol 1e-8, atol 1e-10, the settings of the independent
#: reference runs (equal to scipy's Radau to ~1e-9 m on these runs; tests/simulation)
SCENARIO_SOLVER = {"method": "compiled", "rtol": 1e-8, "atol": 1e-10}


def scenario_solver() -> dict:
    """A copy of :data:`SCENARIO_SOLVER` (keyword arguments of :func:`hexadyn.simulate`)."""
    return dict(SCENARIO_SOLVER)


def _solver_text(kw: dict) -> str:
    what = (
        "Radau IIA order 5 (hexadyn's compiled RADAU5)"
        if kw["method"] == "compiled"
        else kw["method"]
    )
    return f"{what}, rtol {kw['rtol']:g}, atol {kw['atol']:g}"


# ====================================================================== scenarios
@dataclass
class ScenarioComparison:
    """The model's values at the comparison time of one scenario run.

    ``when`` says which time: "dz reached X mm" or "largest dz (X mm)".
    """

    time: float
    dz: float
    A_x: float
    A_y: float
    when: str
    reached: bool


def compare_at_dz(result, target: float | None, *, convention: str = "paper"):
    """dz, A_x, A_y at the time dz first reaches ``target`` (m), else at the largest dz
    (docs/model.md, simulation); angles in ``convention``. Linear interpolation between samples."""
    t = result.t
    dz = result.position[:, 2] - result.position[0, 2]
    ang = result.angles(convention)
    if target is not None and np.any(dz >= target):
        k = int(np.argmax(dz >= target))
        if k == 0:
            w, k0 = 0.0, 0
        else:
            k0 = k - 1
            w = (target - dz[k0]) / (dz[k] - dz[k0])
        k1 = min(k0 + 1, len(t) - 1)

        def lerp(a):
            return float((1 - w) * a[k0] + w * a[k1])

        return ScenarioComparison(
            lerp(t),
            float(target),
            lerp(ang[:, 0]),
            lerp(ang[:, 1]),
            f"dz reached {1e3 * target:.0f} mm",
            True,
        )
    k = int(np.argmax(dz))
    return ScenarioComparison(
        float(t[k]),
        float(dz[k]),
        float(ang[k, 0]),
        float(ang[k, 1]),
        f"largest dz ({1e3 * dz[k]:.1f} mm)",
        False,
    )


def run_scenarios(
    configs: Sequence[RunConfig] = SCENARIO_RUNS,
    duration: float = SCENARIO_DURATION,
    *,
    dt: float = SCENARIO_DT,
    **solver,
) -> dict[tuple[str, int], object]:
    """The four scenarios in each configuration: {(label, n): SimulationResult}.

    At rest with the holding currents of the start pose; end stops per configuration
    (without them the first stroke crossing is recorded in ``result.events``); stop near a
    singularity (cond K^L > 1e6).
    """

    kw = scenario_solver()
    kw.update(solver)
    out = {}
    for cfg in configs:
        model = cfg.model()
        for n in (1, 2, 3, 4):
            out[(cfg.label, n)] = run_scenario(
                model,
                n,
                duration,
                start=cfg.start,
                stop_at_stroke=cfg.stop_at_stroke,
                n_points=int(round(duration / dt)) + 1,
                **kw,
            )
    return out


def _legs(ev) -> str:
    legs = ev.legs or (ev.leg,)
    if len(legs) == 6:
        return "legs 1–6"
    return ("leg " if len(legs) == 1 else "legs ") + ", ".join(map(str, legs))


def _stroke_note(res) -> str:
    ev = [e for e in res.events if e.kind.startswith("stroke")]
    if not ev:
        return "inside the stroke"
    e = ev[0]
    what = "stopped at the stroke end" if e.terminal else "left the stroke"
    return f"{_legs(e)} {what} at {e.time:.2f} s"


def _stop_note(res) -> str:
    ev = res.stop_event
    if ev is None:
        return f"ran {res.t[-1]:.1f} s"
    if ev.kind == "singularity":
        return f"near-singular at {ev.time:.2f} s"
    return "stopped" if ev.kind.startswith("stroke") else f"{ev.kind} at {ev.time:.2f} s"


def scenarios_section(out_dir: Path) -> str:
    """The four scenarios on both presets: figures, the paper-vs-hexadyn table."""

    configs = SCENARIO_RUNS
    labels = [c.label for c in configs]
    runs = run_scenarios(configs, SCENARIO_DURATION, dt=SCENARIO_DT)
    for (name, n), res in runs.items():  # animated in index.html
        add_run(f"scenario{n}_{name}", f"{scenario(n).describe()} — {name}", res)
    figs = []
    for (name, n), res in runs.items():
        fig = plot_result(
            res,
            fig=Figure(figsize=(11, 8), layout="constrained"),
            convention="paper",
            title=f"{scenario(n).describe()} — {name}\n{res.message}; angles in the paper "
            "convention",
        )
        fn = f"scenario{n}_{name}.png"
        fig.savefig(out_dir / fn, dpi=FIGURE_DPI)
        figs.append((name, n, fn))
    for n in (1, 2, 3, 4):
        fig = plot_compare(
            [runs[(p, n)] for p in labels],
            labels,
            fig=Figure(figsize=(12, 3.6), layout="constrained"),
            convention="paper",
            reference=PAPER[n],
        )
        fig.suptitle(
            f"{scenario(n).describe()}: dz and tilts (paper convention)", fontsize="medium"
        )
        fig.savefig(out_dir / f"scenario{n}_compare.png", dpi=FIGURE_DPI)

    rows = []
    for n in (1, 2, 3, 4):
        ref = PAPER[n]
        if n == 1:
            rows.append(
                [
                    "S1 (Fig. 14)",
                    "paper",
                    "“pure z”",
                    "0",
                    "0",
                    "–",
                    "–",
                ]
            )
        else:
            rows.append(
                [
                    f"S{n} ({scenario(n).figure})",
                    "paper",
                    f"{1e3 * ref['dz']:.0f}",
                    "–" if ref["A_x"] is None else f"{ref['A_x']:+.1f}",
                    f"{ref['A_y']:+.1f}",
                    "–",
                    "–",
                ]
            )
        for cfg in configs:
            if n in cfg.reference:
                rows.append(
                    ["", f"independent ref., {cfg.label}", cfg.reference[n], "", "", "", ""]
                )
        for p in labels:
            res = runs[(p, n)]
            if n == 1:
                k = res.at(1.0)
                a = res.angles("paper")
                upto = (
                    res.t
                    <= ([e.time for e in res.events if e.kind.startswith("stroke")] or [res.t[-1]])[
                        0
                    ]
                )
                lat = np.max(np.abs(res.position[upto, :2]))
                tilt = np.max(np.abs(a[upto]))
                rows.append(
                    [
                        "",
                        f"**{p}**",
                        f"{1e3 * (res.position[k, 2] - res.position[0, 2]):.1f} at 1 s",
                        f"{a[k, 0]:+.1e}",
                        f"{a[k, 1]:+.1e}",
                        f"dz at 1 s; max \\|x\\|, \\|y\\| {lat:.1e} m and \\|A\\| {tilt:.1e} "
                        "rad up to the stroke exit",
                        _stroke_note(res),
                    ]
                )
                continue
            c = compare_at_dz(res, ref["dz"])
            rows.append(
                [
                    "",
                    f"**{p}**",
                    f"{1e3 * c.dz:.1f}",
                    f"{c.A_x:+.3f}",
                    f"{c.A_y:+.3f}",
                    f"{c.when} at {c.time:.2f} s",
                    _stroke_note(res)
                    if res.stop_event is not None and res.stop_event.kind.startswith("stroke")
                    else f"{_stroke_note(res)}; {_stop_note(res)}",
                ]
            )
    table = markdown_table(
        [
            "scenario",
            "source",
            "dz (mm)",
            "A_x (rad, paper conv.)",
            "A_y (rad, paper conv.)",
            "compared at",
            "stroke; end of run",
        ],
        rows,
    )
    bal = max(r.energy_balance() for r in runs.values())
    low = min(float(r.leg_lengths.min()) for (p, _), r in runs.items() if p == labels[-1])
    text = [
        "## The four voltage scenarios ([Y12] Figs. 13–17)",
        "",
        "Scenario 1: all legs at 3.662 V; scenarios 2–4: legs (1, 6), (2, 3), (4, 5) at 3.662 V, "
        "the others at 3.357 V. Every run starts at rest with the holding currents of its start "
        f"pose. {_solver_text(scenario_solver())}, "
        f"{SCENARIO_DURATION:g} s; stop where cond(K^L) > 1e6. Configurations:",
        "",
        *[f"* **{c.label}**: {c.describe()}" for c in configs],
        "",
        "`yildiz2012` stops at the stroke ends because once it has tipped over it would "
        "otherwise fall through the base; the damped runs have no end stops, as in the "
        "independent reference runs (the first stroke exit is listed). The rows *independent "
        "ref.* are those runs of a separate implementation of the same model (cases A, C, D; "
        "docs/model.md).",
        "",
        "Angles are compared in the **paper convention** (the papers' printed rotation matrix, "
        "[Y12] eq. (6), the transpose of hexadyn's default x-y′-z″ matrix; for small tilts "
        "the signs of A_x and A_y are opposite to the default convention's). The model values "
        "are taken at the time dz first reaches the paper's rise (27 / 30 / 38 mm), or at the "
        "largest dz if it never does; the column *compared at* says which.",
        "",
        table,
        "",
        "**Reading the table honestly.** The consistent nonlinear model is open-loop unstable "
        "at constant voltage (docs/model.md: the holding equilibrium is a saddle). With "
        "`yildiz2012` "
        "(R_θ = 0, the Table 1 set) the asymmetric scenarios tip over after about 1.7 s, "
        "before the paper's rises are reached, so they are compared at their largest dz. "
        "`yildiz2012_damped` (Table 2's joint damping taken literally, R_θ = 1.719 N·m·s/rad) "
        "slows the instability and is the better time-domain match, but its tilts "
        "stay below the paper's (about 60–85 %). Started from all legs at 350 mm "
        "(yildiz2012_damped_min, the paper's probable start) the runs reach "
        "the paper's rises with the extended legs inside the stroke; the held legs dip to "
        f"{1e3 * low:.2f} mm in the first 0.1 s (just under the 350 mm stroke end, which this "
        "configuration does not enforce).",
        "",
        f"Power balance |ΔE_stored − E_in + E_diss| / max(E_in, E_diss, |ΔE|) over all "
        f"{len(runs)} runs: ≤ {bal:.1e}.",
        "",
    ]
    for n in (1, 2, 3, 4):
        text.append(f"### {scenario(n).describe()}")
        text.append("")
        text.append(f"![scenario {n}, all configurations](scenario{n}_compare.png)")
        text.append("")
        for name, m, fn in figs:
            if m == n:
                text.append(f"![scenario {n} on {name}]({fn})")
                text.append("")
    return "\n".join(text)
