"""The closed-loop section of ``hexadyn reproduce`` (beyond the papers): the open-loop
unstable platform (docs/model.md) under computed-torque control on the 20 mm, 0.5 Hz circle,
with the drivers' ±10 V limit (an assumption, see :mod:`hexadyn.control.controllers`)."""

from __future__ import annotations

from pathlib import Path

from hexadyn.control.closed_loop import default_circle, track
from hexadyn.control.plots import plot_errors, plot_tracking, plot_voltages
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.geometry.presets import preset as load_preset
from hexadyn.report.runs import add_run


def report_section(out_dir: Path, preset: str = "yildiz2012", duration: float = 2.0) -> str:
    """Run the circle under computed torque, write the figures into ``out_dir``, return the
    Markdown section."""
    import matplotlib.pyplot as plt

    model = BondGraphModel(load_preset(preset))
    ref = default_circle(model)
    res = track(model, ref, "ctc", duration=duration)
    add_run("closed_loop", "computed torque on the 20 mm, 0.5 Hz circle", res, model.platform)
    out = Path(out_dir)
    figs = {
        "control_tracking.png": plot_tracking(res, title="computed torque, 20 mm 0.5 Hz circle"),
        "control_errors.png": plot_errors(res, title="tracking error", log=True),
        "control_voltages.png": plot_voltages(res),
    }
    for name, fig in figs.items():
        fig.savefig(out / name, dpi=110)
        plt.close(fig)
    t_from = 1.0
    m = res.metrics(t_from, bands=1e-4)
    pos = max(m[k]["max"] for k in ("x", "y", "z"))
    ang = max(m[k]["max"] for k in ("gamma", "beta", "alpha"))
    lines = [
        "## Closed loop (beyond the papers)",
        "",
        f"The `{preset}` platform is open-loop unstable at constant voltage (the Table 1 section "
        "above). Under task-space computed torque (ω_n = 20 rad/s, ζ = 1; "
        "`hexadyn.control.controllers`) it tracks the 20 mm, 0.5 Hz horizontal circle from rest "
        f"at home: after t = {t_from:g} s the largest position error is {pos * 1e3:.4f} mm and "
        f"the largest angle error {ang * 1e3:.4f} mrad. Peak voltage {res.peak_voltage:.2f} V, "
        f"saturated at ±10 V for {100 * res.saturation_fraction:.1f} % of the run (±10 V is the "
        "drivers' command range, used here as the armature limit: an assumption), electrical "
        f"energy {res.energy_used:.2f} J over {duration:g} s.",
        "",
    ]
    lines += [f"![{n}]({n})" for n in figs]
    lines.append("")
    return "\n".join(lines)
