"""Study files and the sample designs (hexadyn.studies.description)."""

import numpy as np
import pytest

import hexadyn as hd
from hexadyn.errors import ConfigError
from hexadyn.studies.description import Study, Vary, load_study_file

TRACK = {"kind": "track", "duration": 0.2}


def test_contract_file_reads(tmp_path, write_study):
    study = load_study_file(write_study(tmp_path, samples=2000, duration=1.0))
    assert study.size == 2000 and study.names == ("m_p", "Kt") and study.name == "mc"
    assert study.rig["name"] == "yildiz2012" and study.task["kind"] == "track"
    d = study.design()
    assert d["m_p"].shape == (2000,)
    assert abs(d["m_p"].mean() - 1.387) < 4 * 0.1 / np.sqrt(2000)
    assert abs(d["m_p"].std() - 0.1) < 0.01
    assert d["Kt"].min() >= 10 and d["Kt"].max() <= 12
    again = load_study_file(write_study(tmp_path, samples=2000, duration=1.0)).design()
    assert np.array_equal(d["m_p"], again["m_p"])  # the seed alone fixes the samples


def _study(method, samples=None, **vary):
    v = [Vary(n, **kw) for n, kw in vary.items()]
    return Study(rig="yildiz2012", task=TRACK, vary=v, samples=samples, method=method, seed=3)


def test_latin_hypercube_fills_every_stratum():
    s = _study("lhs", 50, m_p={"low": 1.0, "high": 2.0}, Kt={"low": 10.0, "high": 12.0})
    d = s.design()
    for name, (lo, hi) in (("m_p", (1.0, 2.0)), ("Kt", (10.0, 12.0))):
        bins = np.floor((d[name] - lo) / (hi - lo) * 50).astype(int)
        assert sorted(bins) == list(range(50))  # one sample per stratum


def test_sobol_and_grid_and_saltelli_sizes():
    s = _study("sobol", 64, m_p={"low": 1.0, "high": 2.0})
    assert s.design()["m_p"].min() >= 1.0 and s.size == 64
    g = _study("grid", None, m_p={"low": 1.0, "high": 2.0, "points": 3},
               Kt={"distribution": "values", "values": (10.0, 11.0)})  # fmt: skip
    d = g.design()
    assert g.size == 6 and sorted(set(d["m_p"])) == [1.0, 1.5, 2.0]
    assert sorted(zip(d["m_p"], d["Kt"], strict=True)) == sorted(
        (a, b) for a in (1.0, 1.5, 2.0) for b in (10.0, 11.0)
    )
    sa = _study("saltelli", 8, m_p={"low": 1.0, "high": 2.0}, Kt={"low": 10.0, "high": 12.0})
    assert sa.size == 8 * (2 * 2 + 2) == len(sa.design()["Kt"])


def test_normal_by_inverse_cdf():
    s = _study("lhs", 4000, m_p={"distribution": "normal", "mean": 1.4, "std": 0.1})
    v = s.design()["m_p"]
    assert abs(v.mean() - 1.4) < 1e-3 and abs(v.std() - 0.1) < 2e-3


@pytest.mark.parametrize(
    "change, words",
    [
        ({"method": "magic"}, "method = 'magic'"),
        ({"vary": [Vary("nonsense", low=0.0, high=1.0)]}, "cannot vary 'nonsense'"),
        ({"vary": [Vary("x", low=0.0, high=1.0)]}, "varies a stability task only"),
        ({"metrics": ("max_real_part",)}, "metric 'max_real_part' is not kept"),
        ({"limits": {"bogus": 1.0}}, "'bogus' is not a metric"),
        ({"task": {"kind": "track", "colour": 1}}, "'colour' is not a key"),
        ({"task": {"kind": "fly"}}, "kind = 'fly'"),
        ({"samples": 0}, "samples = 0"),
    ],
)
def test_bad_studies_refused_in_one_line(change, words):
    kw = {"rig": "yildiz2012", "task": TRACK, "samples": 4, **change}
    with pytest.raises(ConfigError, match=words) as info:
        Study(**kw)
    assert "\n" not in str(info.value)


def test_bad_distribution_values():
    with pytest.raises(ConfigError, match="low = 2 must be < high = 1"):
        Vary("m_p", low=2.0, high=1.0)
    with pytest.raises(ConfigError, match="std = -1 must be > 0"):
        Vary("m_p", distribution="normal", mean=1.0, std=-1.0)
    with pytest.raises(ConfigError, match="cannot be gridded"):
        Study(rig="yildiz2012", task=TRACK, method="grid",
              vary=[Vary("m_p", distribution="normal", mean=1.0, std=0.1)])  # fmt: skip


def test_unknown_key_and_rig_named(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text('version = 1\nrig = "nowhere"\nsamples = 2\n[task]\nkind = "track"\n')
    with pytest.raises(ConfigError, match="rig 'nowhere' is neither a preset"):
        load_study_file(p)
    p.write_text('version = 1\nrig = "yildiz2012"\nsample = 2\n[task]\nkind = "track"\n')
    with pytest.raises(ConfigError, match="unknown key 'sample'"):
        load_study_file(p)


def test_fingerprint_changes_with_the_study():
    a = _study("random", 4, m_p={"low": 1.0, "high": 2.0})
    b = _study("random", 5, m_p={"low": 1.0, "high": 2.0})
    assert a.fingerprint != b.fingerprint
    assert a.fingerprint == Study.from_dict(a.to_dict()).fingerprint
    assert isinstance(hd.Study, type)
