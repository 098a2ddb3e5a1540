"""The mechanism as data: :class:`~hexadyn.geometry.platform.Platform` (joints, strokes,
limits, home pose, validation, builders), the TOML rig files and the shipped presets.

Modules: :mod:`.platform`, :mod:`.files` (TOML schema), :mod:`.presets`.
"""
