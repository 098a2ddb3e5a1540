"""Kinematics on arrays: inverse kinematics and leg Jacobians (:mod:`.ik`, kernels in
:mod:`.ik_kernels`), Newton and continuation forward kinematics (:mod:`.fk`, kernel in
:mod:`.fk_kernels`), singularity and workspace measures (:mod:`.workspace`)."""
