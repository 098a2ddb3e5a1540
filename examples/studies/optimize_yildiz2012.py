"""Design optimisation of the yildiz2012 rig on Dask: choose the base joint-pair separation
(the chord between the two joints of a base pair, m) and the platform radius (m) to maximise
the translational workspace volume at the home orientation, subject to a minimum
translational stiffness of 4e6 N/m on 1e7 N/m legs and the motors' 10 V limit along a 30 mm,
1.5 Hz circle about home (inverse dynamics).

Run: ``python examples/studies/optimize_yildiz2012.py [--workers N | --scheduler ADDRESS]``.
"""

from __future__ import annotations

import argparse
import time

import hexadyn as hd
from hexadyn.studies import Vary, optimize_study


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--scheduler", default=None)
    ap.add_argument("--maxiter", type=int, default=15)
    args = ap.parse_args()
    study = hd.Study(
        rig="yildiz2012",
        task={"kind": "design", "radius": 0.03, "frequency": 1.5, "leg_stiffness": 1e7},
        samples=1,
        vary=[
            Vary("geometry.base_pair_chord", low=0.0, high=0.12),  # m
            Vary("geometry.platform_radius", low=0.08, high=0.22),  # m
        ],
        metrics=("workspace_volume", "min_stiffness", "peak_voltage", "lowest_frequency"),
        limits={"min_stiffness": {"min": 4e6}, "peak_voltage": 10.0},
    )
    nominal = hd.studies.StudyObjective(study, "workspace_volume").evaluate([0.040, 0.150])
    t0 = time.perf_counter()
    res = optimize_study(
        study, "workspace_volume", "max", client=args.scheduler, workers=args.workers,
        maxiter=args.maxiter, popsize=6, seed=1,
    )  # fmt: skip
    wall = time.perf_counter() - t0
    print(f"{res.nfev} evaluations in {wall:.1f} s; {res.message}")
    for name, row in (("nominal (0.040 m, 0.150 m)", nominal), ("optimum", res.row)):
        print(
            f"{name:>27}: chord {row['geometry.base_pair_chord']:.4f} m, platform radius "
            f"{row['geometry.platform_radius']:.4f} m, workspace "
            f"{1e6 * row['workspace_volume']:.0f} cm^3, min stiffness "
            f"{row['min_stiffness']:.4g} N/m, peak voltage "
            f"{row['peak_voltage']:.3f} V, lowest frequency {row['lowest_frequency']:.1f} Hz"
        )


if __name__ == "__main__":
    main()
