"""Design analyses of a rig (docs/design.md): Cartesian stiffness and natural frequencies,
translational and orientation workspace, load capacity, actuator requirements along a
trajectory, dexterity and singularity-distance maps. Each analysis is a function returning a
result object with ``to_pandas()`` and ``plot()``; ``hexadyn design ...`` runs them."""
