"""QA: ``control.stewart.track`` rejects a bad sampling rate or noise level up front with a
ParameterError (was numpy's bare "scale < 0" / "cannot convert float NaN to integer")."""

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.cli import main
from hexadyn.control import stewart as cs
from hexadyn.errors import ParameterError


@pytest.fixture(scope="module")
def setup():
    model = hd.BondGraphModel(hd.preset("yildiz2012"))
    return model, cs.default_circle(model)


@pytest.mark.parametrize(
    ("kw", "needle"),
    [
        ({"rate": np.nan}, "sampling rate nan Hz"),
        ({"rate": -5.0}, "sampling rate -5.0 Hz"),
        ({"rate": np.inf}, "sampling rate inf Hz"),
        ({"rate": 100.0, "noise": -1.0}, "noise σ = -1.0 m"),
        ({"rate": 100.0, "noise": np.nan}, "noise σ = nan m"),
    ],
)
def test_bad_rate_or_noise(setup, kw, needle):
    model, ref = setup
    with pytest.raises(ParameterError, match=needle):
        cs.track(model, ref, "ctc", duration=0.01, **kw)


def test_cli_negative_noise_one_line(capsys):
    code = main(["track", "yildiz2012", "--rate", "100", "--noise", "-1", "--duration", "0.01"])
    err = capsys.readouterr().err
    assert code == 2 and "noise σ = -1.0 m must be finite and >= 0" in err
    assert err.count("\n") == 1
