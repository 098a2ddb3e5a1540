"""Shared pieces of the checks of the equations derived from the graph
(hexadyn.bondgraph.derive) against the hand-written model (docs/bondgraph.md): random
states near home, the block-wise relative error, the derived pair of a model."""

from __future__ import annotations

import numpy as np

import hexadyn as hd
from hexadyn.bondgraph import derive, stewart_graph

#: position, quaternion, ω, ṫ, currents: compared block by block, relative to the block
BLOCKS = (slice(0, 3), slice(3, 7), slice(7, 10), slice(10, 13), slice(13, 19))


def random_states(model, n, seed, twist_std=0.3):
    """Yield ``n`` pairs (x (19,), u (6,)): poses within ±30 mm, ±0.15 rad of home, twists of
    standard deviation ``twist_std`` (m/s, rad/s), currents of 1 A, inputs of 5 V (standard
    deviations)."""
    rng = np.random.default_rng(seed)
    home = model.platform.home
    for _ in range(n):
        pose = hd.Pose.from_angles(
            home.position + rng.uniform(-0.03, 0.03, 3), rng.uniform(-0.15, 0.15, 3)
        )
        x = model.state(pose, rng.normal(0, twist_std, 6), rng.normal(0, 1.0, 6))
        yield x, rng.normal(0, 5.0, 6)


def block_rel(a, b, blocks=BLOCKS):
    """Largest over ``blocks`` of max |a - b| / max |a| within the block."""
    return max(float(np.max(np.abs(a[s] - b[s])) / np.max(np.abs(a[s]))) for s in blocks)


def derived_pair(model):
    """(model, the equations derived from its full graph)."""
    return model, derive(stewart_graph(model, view="full"))
