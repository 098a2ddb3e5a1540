"""Kinematics on arrays: inverse kinematics and leg Jacobians (:mod:`.ik`), Newton and
continuation forward kinematics (:mod:`.fk`, compiled kernel in :mod:`.fk_kernels`)."""
