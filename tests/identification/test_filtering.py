"""The zero-phase filter and the platform motion it recovers from leg lengths."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import freqz, savgol_coeffs

import hexadyn as hd
from hexadyn.identification.filtering import POLYORDER, filter_run, savgol_half_width


def _motion(t):
    """A smooth pose trajectory (xyz angles) and its exact twist and acceleration."""
    w = 2 * np.pi * np.array([0.8, 1.1, 1.3, 0.7, 0.9, 1.7])
    amp = np.array([0.01, -0.008, 0.012, 0.006, -0.007, 0.009])
    c = amp * np.sin(w * t[:, None])
    cd = amp * w * np.cos(w * t[:, None])
    cdd = -amp * w**2 * np.sin(w * t[:, None])
    return c, cd, cdd


def test_cutoff_rule_gives_the_minus_3db_frequency():
    fs, fc = 1000.0, 20.0
    m = savgol_half_width(fs, fc)
    w, h = freqz(savgol_coeffs(2 * m + 1, POLYORDER), worN=4096, fs=fs)
    f3 = w[np.argmax(np.abs(h) < 10 ** (-3 / 20))]
    assert f3 == pytest.approx(fc, rel=0.1)
    with pytest.raises(hd.StateError, match="Nyquist"):
        savgol_half_width(fs, 600.0)


def test_filtered_motion_matches_the_exact_motion():
    plat = hd.preset("yildiz2012")
    t = np.arange(2001) * 1e-3
    c, cd, cdd = _motion(t)
    home = plat.home.position
    pose = hd.Pose.from_angles(home + c[:, 3:], c[:, :3])
    L = plat.inverse_kinematics(pose).lengths
    run = hd.Measurement(t, L, voltages=np.zeros_like(L))
    f = filter_run(plat, run)
    k = f.valid
    from hexadyn.rotations import angle_rate_matrix

    E = angle_rate_matrix(c[:, :3])
    omega = np.einsum("nij,nj->ni", E, cd[:, :3])
    assert np.abs(f.pose.position[k] - pose.position[k]).max() < 1e-8  # m, of 10 mm
    assert np.abs(f.twist[k, :3] - omega[k]).max() < 1e-4 * np.abs(omega).max()
    assert np.abs(f.twist[k, 3:] - cd[k, 3:]).max() < 1e-4 * np.abs(cd[:, 3:]).max()
    assert np.abs(f.accel[k, 3:] - cdd[k, 3:]).max() < 1e-3 * np.abs(cdd[:, 3:]).max()
    # ω̇ against a central difference of the exact ω
    h = 1e-6
    Ep, Em = (
        angle_rate_matrix(_motion(t + h)[0][:, :3]),
        angle_rate_matrix(_motion(t - h)[0][:, :3]),
    )
    wp = np.einsum("nij,nj->ni", Ep, _motion(t + h)[1][:, :3])
    wm = np.einsum("nij,nj->ni", Em, _motion(t - h)[1][:, :3])
    alpha = (wp - wm) / (2 * h)
    assert np.abs(f.accel[k, :3] - alpha[k]).max() < 1e-3 * np.abs(alpha).max()
    assert f.noise_L < 1e-8  # the filter residual of a noise-free signal


def test_noise_level_is_estimated():
    plat = hd.preset("yildiz2012")
    t = np.arange(3001) * 1e-3
    c = _motion(t)[0]
    L = plat.inverse_kinematics(
        hd.Pose.from_angles(plat.home.position + c[:, 3:], c[:, :3])
    ).lengths
    rng = np.random.default_rng(0)
    i = 0.3 + rng.normal(0, 1e-3, L.shape)
    run = hd.Measurement(t, L + rng.normal(0, 1e-5, L.shape), voltages=np.zeros_like(L), currents=i)
    f = filter_run(plat, run)
    assert f.noise_L == pytest.approx(1e-5, rel=0.05)
    assert f.noise_i == pytest.approx(1e-3, rel=0.05)


def test_short_or_uneven_runs_are_refused():
    plat = hd.preset("yildiz2012")
    L = np.full((60, 6), 0.39658)
    with pytest.raises(hd.StateError, match="too few"):
        filter_run(plat, hd.Measurement(np.arange(60) * 1e-3, L, voltages=np.zeros_like(L)))
    t = np.arange(400) * 1e-3
    t[200:] += 1e-4  # one interval of 1.1 ms
    L = np.full((400, 6), 0.39658)
    with pytest.raises(hd.StateError, match=r"t\[200\] - t\[199\] = 0.0011 s at t = 0.199 s"):
        filter_run(plat, hd.Measurement(t, L, voltages=np.zeros_like(L)))


def test_timestamps_rounded_to_microseconds_count_as_uniform():
    plat = hd.preset("yildiz2012")
    t = np.round(np.arange(400) * 1e-3 + 3e-7, 6)  # as a log printed with %.6f
    L = np.full((400, 6), 0.39658)
    f = filter_run(plat, hd.Measurement(t, L, voltages=np.zeros_like(L)))
    assert f.valid.sum() == 400 - 2 * f.half_width
