"""Analyses of a model: eigenvalues and stability across the workspace, the papers'
Table 1 comparison, python-control export, and the user-facing cross-checks of ``hexadyn
verify``."""
