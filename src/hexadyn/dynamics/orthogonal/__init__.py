"""The orthogonal 3-2-1 PSS platform of [L12]: the 6-DOF Lagrangian model and the planar
model (docs/orthogonal.md)."""
