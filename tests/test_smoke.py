import hexadyn as hd


def test_presets_listed():
    assert {"yildiz2012", "yildiz2012_damped", "generic66"} <= set(hd.presets())
