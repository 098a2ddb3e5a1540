"""Closed loops of other actuators (docs/actuators.md, "Control"): wall time and real-time
factor of tracking the 20 mm, 0.5 Hz circle for 4 s at 1 kHz on the ball-screw rig
(``yildiz2012_ballscrew``: ctc through the equivalent motor and the joint PID, 4 RK4
sub-steps per period) and on ``hydraulic66`` (joint PID with the cylinder force loop, LQR;
1 sub-step), the whole ``track()`` call timed warm. The plant is the derived bond-graph
program (:func:`hexadyn.control.actuated_kernels.actuated_loop`), an interpreter: about 12×
slower per step than the papers' compiled motor model, which ``bench_control`` times.
Target: ≥ 1× real time (a derived rig's closed loop runs at least as fast as the rig).

Run alone: ``.venv/bin/python benchmarks/bench_actuated.py``.
"""

from __future__ import annotations

from _timing import best_s
from hexadyn.control.closed_loop import default_circle, track
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.geometry.presets import preset

TARGET = 1.0  # × real time
RUNS = (("yildiz2012_ballscrew", "ctc"), ("yildiz2012_ballscrew", "pid"),
        ("hydraulic66", "pid"), ("hydraulic66", "lqr"))  # fmt: skip


def run() -> list[tuple[str, str, str, bool | None]]:
    rows = []
    T = 4.0
    for name, law in RUNS:
        model = BondGraphModel(preset(name))
        traj = default_circle(model)
        track(model, traj, law, rate=1000.0, duration=0.01)  # warm: kernels, derive, design
        wall = best_s(lambda m=model, tr=traj, c=law: track(m, tr, c, rate=1000.0, duration=T))
        rows.append(
            (
                f"track {name} {law}, 4 s circle at 1 kHz (derived plant)",
                f"{T / wall:.1f}x real time ({wall:.2f} s)",
                f">= {TARGET:g}x",
                T / wall >= TARGET,
            )
        )
    return rows


if __name__ == "__main__":
    for row in run():
        print(" | ".join(str(c) for c in row))
