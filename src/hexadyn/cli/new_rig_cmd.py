"""``hexadyn new-rig``: a complete, commented rig file from a few numbers."""

from __future__ import annotations

import argparse

from hexadyn.cli.common import add_force_argument, check_outputs


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "new-rig",
        help="write a complete, commented rig file (TOML) from a few numbers",
        description="Writes a schema-2 rig file for a 6-6, 6-3 or 3-3 layout; leg and motor "
        "parameters are estimated from stated assumptions (uniform bodies, a named class of "
        "DC motor) and marked '# estimate' (docs/rig.md).",
    )
    p.add_argument("--layout", required=True, choices=["6-6", "6-3", "3-3"])
    p.add_argument("--base-radius", type=float, required=True, help="m")
    p.add_argument("--platform-radius", type=float, required=True, help="m")
    p.add_argument("--height", type=float, required=True, help="home height, m")
    p.add_argument("--stroke", type=float, required=True, help="actuator stroke, m")
    p.add_argument("--platform-mass", type=float, required=True, help="kg")
    p.add_argument("--base-separation", type=float, help="chord of a base joint pair, m (6-6, 6-3)")
    p.add_argument(
        "--platform-separation", type=float, help="chord of a platform joint pair, m (6-6)"
    )
    p.add_argument("--base-z", type=float, default=0.0, help="base joint height, m")
    p.add_argument("--platform-z", type=float, default=0.0, help="platform joint height, m")
    p.add_argument(
        "--motor",
        choices=["micro", "small", "compact", "medium", "large"],
        help="DC-motor class (default: the smallest rated for twice the static leg force)",
    )
    p.add_argument("--name", default="new-rig", help="the rig's name")
    p.add_argument("--out", required=True, help="the TOML file to write")
    add_force_argument(p)
    p.set_defaults(func=_new_rig)


def _new_rig(args) -> int:
    from hexadyn.analysis.rig_template import rig_template
    from hexadyn.output_files import atomic_open

    check_outputs([args.out], force=args.force)
    text = rig_template(
        args.layout,
        base_radius=args.base_radius,
        platform_radius=args.platform_radius,
        height=args.height,
        stroke=args.stroke,
        platform_mass=args.platform_mass,
        base_separation=args.base_separation,
        platform_separation=args.platform_separation,
        base_z=args.base_z,
        platform_z=args.platform_z,
        motor=args.motor,
        name=args.name,
    )
    with atomic_open(args.out, "w") as fh:
        fh.write(text)
    print(f"wrote {args.out} ({args.layout}); check the lines marked '# estimate'")
    return 0
