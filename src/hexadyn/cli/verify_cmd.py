"""``hexadyn verify PRESET|FILE``: user-facing cross-checks of the model (docs/two-body-leg.md).

Prints a table of residuals, each with what it compares and its bound (power balance along
a short run, the papers' leg against massless two-body legs, the two-body leg against
MuJoCo's rigid solve and plain ``mj_forward``, the loop closure) and exits 1 when a residual
exceeds its bound (2 for bad input, as every command). See :func:`hexadyn.analysis.verify.verify`.
"""

from __future__ import annotations

import argparse

from hexadyn.cli.common import add_progress_arguments, show_progress


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "verify",
        help="cross-check the dynamic model (energy, zero-mass limit, MuJoCo) and print residuals",
        description=(
            "Cross-check the dynamic model of a preset or geometry file: power balance along a "
            "short voltage run, the papers' leg vs two-body legs with zero masses, two-body legs "
            "vs MuJoCo (rigid KKT solve from MuJoCo's mass matrix, bias forces and constraint "
            "Jacobian; plain mj_forward for scale), loop closure. Exit code 1 when a residual "
            "exceeds its bound."
        ),
    )
    p.add_argument("platform", metavar="PRESET|FILE", help="preset name or TOML geometry file")
    p.add_argument("--states", type=int, default=50, help="random workspace states (default 50)")
    p.add_argument(
        "--max-states",
        type=int,
        default=100_000,
        help="refuse more --states than this (about 1 ms and 1.5 kB each; default 100000)",
    )
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument(
        "--duration",
        type=float,
        default=0.3,
        help="power-balance run length, s (default 0.3, at most 10)",
    )
    p.add_argument("--no-mujoco", action="store_true", help="skip the MuJoCo comparisons")
    add_progress_arguments(p)
    p.set_defaults(func=_verify)


def _verify(args) -> int:
    from hexadyn.analysis.verify import check_duration, check_states, verify
    from hexadyn.cli.common import load_platform_arg, require_ups_legs
    from hexadyn.errors import ParameterError

    if args.states < 1:
        raise ParameterError(f"--states {args.states} must be >= 1")
    check_states(args.states, args.max_states)
    check_duration(args.duration)
    plat = load_platform_arg(args.platform)
    require_ups_legs(plat, "verify")
    report = verify(
        plat,
        n_states=args.states,
        seed=args.seed,
        duration=args.duration,
        use_mujoco=not args.no_mujoco,
        max_states=args.max_states,
        progress=show_progress(args),
    )
    print(report.table())
    return 0 if report.passed else 1
