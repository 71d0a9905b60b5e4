"""Simulated against measured (``gearsim.diagnostics.comparison``): the common rate, the
distances, and the lines each record carries."""

from __future__ import annotations

import numpy as np
import pytest

from gearsim.diagnostics.comparison import (
    DISTANCE_TOP_FRACTION,
    compare_recordings,
    octave_band_edges_hz,
    resample_to,
)
from gearsim.diagnostics.fault_frequencies import bearing_preset
from gearsim.errors import InvalidArgumentError

from .conftest import impulse_train

RNG = np.random.default_rng(11)
SHAFT_HZ = 29.53
FREQS = bearing_preset("skf6205").frequencies(SHAFT_HZ)  # BPFO 105.9 Hz, BPFI 159.9 Hz


def _band_limited_noise(fs: float, n: int, lo_hz: float, hi_hz: float, seed: int) -> np.ndarray:
    """White noise kept only between ``lo_hz`` and ``hi_hz`` (an FFT mask), unit variance."""
    spec = np.fft.rfft(np.random.default_rng(seed).standard_normal(n))
    f = np.fft.rfftfreq(n, 1.0 / fs)
    spec[(f < lo_hz) | (f > hi_hz)] = 0.0
    x = np.fft.irfft(spec, n)
    return x / x.std()


def test_identical_records_are_at_zero_distance() -> None:
    x = impulse_train(12_000.0, 24_000, FREQS.bpfo_hz, 3000.0, seed=1)
    r = compare_recordings(x, x, 12_000.0, 12_000.0, frequencies=FREQS)
    assert r.log_spectral_distance_db == 0.0
    assert r.level_offset_db == 0.0 and r.shape_distance_db == 0.0
    assert r.rms_ratio_db == 0.0
    np.testing.assert_array_equal(r.octave_ratio_db, 0.0)
    assert r.lines and all(ln.difference_db == 0.0 for ln in r.lines)
    assert not r.simulated.resampled and not r.measured.resampled


def test_a_gain_is_a_level_offset_and_no_shape_distance() -> None:
    x = _band_limited_noise(12_000.0, 24_000, 50.0, 5500.0, seed=2)
    r = compare_recordings(2.0 * x, x, 12_000.0, 12_000.0)
    six = 20.0 * np.log10(2.0)
    assert r.level_offset_db == pytest.approx(six, abs=1e-9)
    assert r.shape_distance_db == pytest.approx(0.0, abs=1e-9)
    assert r.log_spectral_distance_db == pytest.approx(six, abs=1e-9)
    assert r.rms_ratio_db == pytest.approx(six, abs=1e-9)
    np.testing.assert_allclose(r.octave_ratio_db, six, atol=1e-9)
    # A distorted spectrum is a shape distance: the same noise 20 dB lower in the 2 kHz
    # octave (1414-2828 Hz), the other octaves as they were.
    spec = np.fft.rfft(x)
    f = np.fft.rfftfreq(x.size, 1 / 12_000.0)
    spec[(f >= 1000 * np.sqrt(2)) & (f < 2000 * np.sqrt(2))] *= 0.1
    r2 = compare_recordings(np.fft.irfft(spec, x.size), x, 12_000.0, 12_000.0)
    assert r2.shape_distance_db > 5.0
    band = int(np.flatnonzero(np.isclose(r2.octave_edges_hz[:-1], 1000 * np.sqrt(2)))[0])
    assert r2.octave_ratio_db[band] == pytest.approx(-20.0, abs=1.0)
    others = np.delete(r2.octave_ratio_db, band)
    assert np.all(np.abs(others) < 0.1)  # the Hann leakage across an edge: 0.01 dB


def test_a_sinusoid_appears_at_its_frequency_in_both() -> None:
    f0 = 1234.0
    t48, t12 = np.arange(96_000) / 48_000.0, np.arange(24_000) / 12_000.0
    sim = np.sin(2 * np.pi * f0 * t48) + 0.05 * RNG.standard_normal(t48.size)
    meas = 0.5 * np.sin(2 * np.pi * f0 * t12 + 0.3) + 0.05 * RNG.standard_normal(t12.size)
    r = compare_recordings(sim, meas, 48_000.0, 12_000.0)
    assert r.fs_hz == 12_000.0 and r.simulated.resampled and not r.measured.resampled
    res = r.fs_hz / r.simulated.psd.nperseg
    for side in (r.simulated, r.measured):
        peak_hz = side.psd.frequencies_hz[np.argmax(side.psd.psd)]
        assert abs(peak_hz - f0) <= res
    # Amplitudes 1 and 0.5: RMS 0.707 and 0.354 (plus a little noise), 6 dB apart.
    assert r.simulated.rms == pytest.approx(np.sqrt(0.5), rel=0.01)
    assert r.rms_ratio_db == pytest.approx(6.02, abs=0.1)


def test_an_impulse_train_appears_at_its_rate_in_both_envelope_spectra() -> None:
    sim = impulse_train(48_000.0, 96_000, FREQS.bpfo_hz, 3000.0, seed=3)
    meas = impulse_train(12_000.0, 36_000, FREQS.bpfo_hz, 2500.0, seed=4)
    r = compare_recordings(sim, meas, 48_000.0, 12_000.0, frequencies=FREQS)
    assert r.measured.n_samples == r.simulated.n_samples == 24_000  # cut to 2 s each
    bpfo, bpfi = r.line("BPFO"), r.line("BPFI")
    res = r.simulated.ses.resolution_hz
    for found, prom in (
        (bpfo.simulated_hz, bpfo.simulated_db),
        (bpfo.measured_hz, bpfo.measured_db),
    ):
        assert abs(found - FREQS.bpfo_hz) <= res
        assert prom > 15.0
    # No inner-race comb: BPFI (159.9 Hz) sits between BPFO harmonics, at the floor.
    assert bpfi.simulated_db < 6.0 and bpfi.measured_db < 6.0
    assert r.line("2xBPFO").simulated_db > 10.0
    # 2xBPFI (10.83 orders) is within 1 % of 3xBPFO (10.75): the comb shows there, and says
    # so; BPFO and BPFI are within 2 % of cage sidebands of 2xBSF (3.52 and 5.51 orders).
    assert r.line("2xBPFI").shared_with == ("3xBPFO", "4xBSF+3xFTF")
    assert r.line("2xBPFI").measured_db > 10.0
    assert bpfo.shared_with == ("2xBSF-3xFTF",) and bpfi.shared_with == ("2xBSF+2xFTF",)
    assert r.line("2xBSF").shared_with == () and r.line("FTF").shared_with == ()
    with pytest.raises(KeyError, match="no line 'BPFX'"):
        r.line("BPFX")


def test_resampling_48k_and_12k_give_the_same_psd_below_0p8_of_nyquist() -> None:
    # The same band-limited record sampled at 48 kHz (with content at 7-20 kHz that must not
    # fold down) and at 12 kHz (every fourth sample of its part below 5.5 kHz, exact since that
    # part has nothing above 6 kHz).
    low = _band_limited_noise(48_000.0, 192_000, 20.0, 5500.0, seed=5)
    high = _band_limited_noise(48_000.0, 192_000, 7000.0, 20_000.0, seed=6)
    x48, x12 = low + high, low[::4]
    r = compare_recordings(x48, x12, 48_000.0, 12_000.0)
    f = r.simulated.psd.frequencies_hz
    keep = (f > 0) & (f <= DISTANCE_TOP_FRACTION * 6000.0)
    diff_db = 10 * np.log10(r.simulated.psd.psd[keep] / r.measured.psd.psd[keep])
    # Tolerance 0.1 dB per bin below 4.8 kHz: the Kaiser filter's ripple there is 0.02 dB;
    # the rest is the stop band's leakage of the 7-20 kHz part and the record's ends.
    assert np.max(np.abs(diff_db)) < 0.1
    assert r.log_spectral_distance_db < 0.05
    assert r.distance_range_hz[1] <= 4800.0
    # The check can fail: decimating without the anti-aliasing filter folds 7-20 kHz down.
    naive = compare_recordings(x48[::4], x12, 12_000.0, 12_000.0)
    assert naive.log_spectral_distance_db > 1.0


def test_resample_to_keeps_a_tone_and_its_rate() -> None:
    t = np.arange(48_828) / 48_828.0  # MFPT's rate: 12000 / 48828 = 1000 / 4069
    y = resample_to(np.sin(2 * np.pi * 500.0 * t), 48_828.0, 12_000.0)
    assert y.size == 12_000
    spec = np.abs(np.fft.rfft(y * np.hanning(y.size)))
    assert np.argmax(spec) * 12_000.0 / y.size == pytest.approx(500.0, abs=1.0)
    x = RNG.standard_normal(100)
    np.testing.assert_array_equal(resample_to(x, 10.0, 10.0), x)  # equal rates: untouched


def test_equal_length_and_full_length() -> None:
    a = _band_limited_noise(12_000.0, 24_000, 20.0, 5000.0, seed=7)
    b = _band_limited_noise(12_000.0, 60_000, 20.0, 5000.0, seed=8)
    cut = compare_recordings(a, b, 12_000.0, 12_000.0)
    whole = compare_recordings(a, b, 12_000.0, 12_000.0, equal_length=False)
    assert cut.measured.n_samples == 24_000 and whole.measured.n_samples == 60_000
    assert cut.simulated.ses.resolution_hz == cut.measured.ses.resolution_hz == 0.5
    assert whole.measured.ses.resolution_hz == pytest.approx(0.2)


def test_octave_bands() -> None:
    edges = octave_band_edges_hz(4800.0)
    centres = np.sqrt(edges[:-1] * edges[1:])
    np.testing.assert_allclose(centres[:-1], 1000.0 * 2.0 ** np.arange(-5, 2), rtol=1e-12)
    assert edges[0] == pytest.approx(31.25 / np.sqrt(2)) and edges[-1] == 4800.0


def test_the_band_is_one_for_both_and_bad_arguments_are_refused() -> None:
    x = impulse_train(12_000.0, 24_000, FREQS.bpfo_hz, 3000.0, seed=9)
    r = compare_recordings(x, x, 12_000.0, 12_000.0, band_hz=(2000.0, 4000.0))
    assert r.band_hz == r.simulated.ses.band_hz == r.measured.ses.band_hz == (2000.0, 4000.0)
    with pytest.raises(InvalidArgumentError, match=r"band_hz must satisfy 0 <= low < high <= 6000"):
        compare_recordings(x, x, 12_000.0, 48_000.0, band_hz=(1000.0, 7000.0))
    with pytest.raises(InvalidArgumentError, match="need at least 1024"):
        compare_recordings(x[:4000], x, 48_000.0, 12_000.0)  # 1000 samples at 12 kHz
    with pytest.raises(InvalidArgumentError, match="fs_measured must be finite"):
        compare_recordings(x, x, 12_000.0, -1.0)
    with pytest.raises(InvalidArgumentError, match="nperseg must be a whole number >= 16"):
        compare_recordings(x, x, 12_000.0, 12_000.0, nperseg=8)
    with pytest.raises(InvalidArgumentError, match="is constant"):
        compare_recordings(np.ones(4096), x, 12_000.0, 12_000.0)


def test_summary_is_plain_values() -> None:
    import json

    x = impulse_train(12_000.0, 24_000, FREQS.bpfo_hz, 3000.0, seed=10)
    d = compare_recordings(x, 0.5 * x, 12_000.0, 12_000.0, frequencies=FREQS).to_dict()
    text = json.dumps(d)
    assert '"label": "BPFO"' in text and d["level_offset_db"] == pytest.approx(6.02, abs=0.01)
    assert len(d["octave_bands"]) == 8 and d["frequencies_hz"]["bpfo_hz"] == FREQS.bpfo_hz
    assert "log-spectral distance" in repr(compare_recordings(x, x, 12_000.0, 12_000.0))
