"""The accelerometer's mounting: base-excitation transmissibility (Rao, Mechanical Vibrations,
Sec. 3.6.2), T(s) = (2 zeta w s + w^2) / (s^2 + 2 zeta w s + w^2).

The digital filter is the bilinear transform prewarped at the resonance, so it matches T
exactly there and closely far below it (the frequency warping is of order (f / fs)^2); the
tolerances below are those of the warping at each frequency.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import freqz

from gearsim import simulate
from gearsim.config import ConfigError, preset, updated
from gearsim.measurement.mounting import mounted_acceleration, mounting_filter


def _transmissibility(f_hz: float, f_m: float, zeta: float) -> complex:
    s, w = 2j * math.pi * f_hz, 2 * math.pi * f_m
    return (2 * zeta * w * s + w * w) / (s * s + 2 * zeta * w * s + w * w)


@pytest.mark.parametrize("zeta", [0.02, 0.05, 0.15])
def test_the_filter_is_the_base_excitation_transmissibility(zeta):
    fs, f_m = 48000.0, 3000.0
    b, a = mounting_filter(f_m, zeta, fs)
    # At the resonance exactly (prewarped): sqrt(1 + 4 zeta^2) / (2 zeta).
    _, h = freqz(b, a, worN=[f_m], fs=fs)
    assert abs(h[0]) == pytest.approx(math.sqrt(1 + 4 * zeta**2) / (2 * zeta), rel=1e-9)
    # Far below it the sensor reads the surface: within the warping, 1e-3 at f_m / 10.
    for f in (30.0, 300.0):
        _, h = freqz(b, a, worN=[f], fs=fs)
        assert abs(h[0]) == pytest.approx(abs(_transmissibility(f, f_m, zeta)), rel=1e-3)
    # Above it the mount isolates: below unity from sqrt(2) f_m on, as T does.
    _, h = freqz(b, a, worN=[2 * f_m, 4 * f_m], fs=fs)
    assert np.all(np.abs(h) < 1.0)
    assert abs(h[1]) < abs(h[0])


def test_a_tone_at_the_mounted_resonance_is_amplified_by_its_quality_factor():
    fs, f_m, zeta = 12000.0, 2500.0, 0.05
    t = np.arange(24000) / fs
    y = mounted_acceleration(np.sin(2 * math.pi * f_m * t), f_m, zeta, fs)
    steady = y[12000:]  # the transient decays as exp(-zeta w t): 1e-34 after 1 s
    amplitude = math.sqrt(2) * np.std(steady)
    assert amplitude == pytest.approx(math.sqrt(1 + 4 * zeta**2) / (2 * zeta), rel=2e-3)


def test_a_mounted_simulation_reads_the_rigid_one_through_its_mount():
    base = updated(preset("cwru"), {"fault.kind": "outer", "sampling.duration_s": 0.1,
                                    "noise.kind": "off", "sensors": ["DE", "FE"]})  # fmt: skip
    mounted = updated(base, {"sensor.mounting_resonance_hz": 3000.0,
                             "sensor.mounting_damping_ratio": 0.1})  # fmt: skip
    rigid, read = simulate(base), simulate(mounted)
    expected = mounted_acceleration(rigid.channel_clean_acceleration, 3000.0, 0.1, rigid.fs)
    np.testing.assert_allclose(read.channel_clean_acceleration, expected, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(read.clean_acceleration, read.channel_clean_acceleration[:, 0])
    assert np.max(np.abs(read.clean_acceleration - rigid.clean_acceleration)) > 0.1 * np.max(
        np.abs(rigid.clean_acceleration)
    )


def test_a_mounted_resonance_above_nyquist_is_refused():
    with pytest.raises(ConfigError, match=r"sensor\.mounting_resonance_hz: must be below fs / 2"):
        updated(preset("cwru"), {"sensor.mounting_resonance_hz": 7000.0})
