"""Fixtures of the study tests: a small tracking study, one real LocalCluster per session."""

import pytest

#: the contract's study file, with small sizes (0.2 s of tracking per sample)
STUDY_TOML = """
version = 1
rig = "yildiz2012"
samples = {samples}
seed = 1
method = "random"
{top}
[task]
kind = "track"
trajectory = "circle"
controller = "ctc"
duration = {duration}
rate = 1000
[vary.m_p]
distribution = "normal"
mean = 1.387
std = 0.1
[vary.Kt]
distribution = "uniform"
low = 10.0
high = 12.0
[metrics]
keep = ["max_error", "peak_voltage", "saturation_fraction"]
"""


@pytest.fixture
def write_study():
    """Factory: the contract's study file in a folder (``top``: more top-level keys, ``extra``: more tables)."""

    def write(folder, samples=8, duration=0.2, extra="", name="mc.toml", top=""):
        path = folder / name
        path.write_text(STUDY_TOML.format(samples=samples, duration=duration, top=top) + extra)
        return path

    return write


@pytest.fixture(scope="session")
def local_client():
    """A real ``distributed.LocalCluster`` of 2 single-threaded worker processes."""
    from distributed import Client, LocalCluster

    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
        ) as cluster,
        Client(cluster) as client,
    ):
        yield client
