"""The package layout as users meet it: no package attribute hides one of its submodules
(``import hexadyn.x.y`` and ``hexadyn.x.y`` always name the module)."""

from __future__ import annotations

import importlib
import pkgutil
import types

import hexadyn as hd


def _packages():
    yield hd
    for m in pkgutil.walk_packages(hd.__path__, "hexadyn."):
        if m.ispkg:
            yield importlib.import_module(m.name)


def test_no_attribute_hides_a_submodule():
    hidden = []
    for pkg in _packages():
        for m in pkgutil.iter_modules(pkg.__path__):
            mod = importlib.import_module(f"{pkg.__name__}.{m.name}")
            attr = getattr(pkg, m.name)
            if not (isinstance(attr, types.ModuleType) and attr is mod):
                hidden.append(f"{pkg.__name__}.{m.name} is {type(attr).__name__}")
    assert not hidden, hidden
