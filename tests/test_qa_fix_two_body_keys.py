"""QA fix: the [two_body_legs] TOML keys and TwoBodyLegs share one key list."""

from __future__ import annotations

import pytest

import hexadyn as hd
from hexadyn import parameters as keys


def test_from_table_accepts_exactly_the_toml_keys():
    table = dict.fromkeys(keys.PARAMETER_NAMES, 0.1)
    legs = hd.TwoBodyLegs.from_table({**table, "cyl_length": 0.3, "pis_length": 0.25})
    assert isinstance(legs, hd.TwoBodyLegs)
    with pytest.raises(hd.ParameterError, match=r"unknown \[two_body_legs\] key\(s\) \['nope'\]"):
        hd.TwoBodyLegs.from_table({**table, "nope": 1.0})
