"""QA fix: the [two_body_legs] TOML keys and TwoBodyLegs share one key list."""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest

import hexadyn as hd
from hexadyn import _two_body_keys as keys
from hexadyn.dynamics import two_body
from hexadyn.files import EXTRA_SECTIONS


def test_one_source_for_the_key_list():
    assert two_body.PARAMETER_NAMES is keys.PARAMETER_NAMES
    assert EXTRA_SECTIONS["two_body_legs"] == keys.TOML_KINDS
    # independent: the TOML keys are exactly TwoBodyLegs' keyword parameters (but backend)
    params = set(inspect.signature(hd.TwoBodyLegs.__init__).parameters) - {"self", "backend"}
    assert set(keys.TOML_KINDS) == params
    # files.py no longer spells the names out
    src = Path(inspect.getfile(hd.files)).read_text("utf-8")
    assert "cyl_inertia_perp" not in src


def test_from_table_accepts_exactly_the_toml_keys():
    table = dict.fromkeys(keys.PARAMETER_NAMES, 0.1)
    legs = hd.TwoBodyLegs.from_table({**table, "cyl_length": 0.3, "pis_length": 0.25})
    assert isinstance(legs, hd.TwoBodyLegs)
    with pytest.raises(hd.ParameterError, match=r"unknown \[two_body_legs\] key\(s\) \['nope'\]"):
        hd.TwoBodyLegs.from_table({**table, "nope": 1.0})
