"""Independent formulations the compiled kernels are checked against (tests only)."""
