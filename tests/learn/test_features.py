"""Envelope-line features: their layout, and that each fault's lines stand out at its own
orders on a synthetic impulse train (no simulator)."""

from __future__ import annotations

import numpy as np
import pytest

from gearsim.diagnostics import bearing_preset
from gearsim.learn.features import FeatureDefinition, feature_names, signal_features

FS = 12000.0
SHAFT_HZ = 29.5


def _impulse_train(rate_hz: float, seconds: float, seed: int) -> np.ndarray:
    """Decaying 3 kHz bursts at ``rate_hz`` (1 % random jitter) in white noise."""
    rng = np.random.default_rng(seed)
    n = round(seconds * FS)
    x = 0.3 * rng.standard_normal(n)
    t_burst = np.arange(round(0.004 * FS)) / FS
    burst = np.exp(-t_burst / 0.0006) * np.sin(2 * np.pi * 3000.0 * t_burst)
    t = 0.01
    while t < seconds - 0.01:
        k = round(t * FS)
        x[k : k + burst.size] += burst
        t += (1.0 + 0.01 * rng.standard_normal()) / rate_hz
    return x


@pytest.fixture(scope="module")
def freqs():
    return bearing_preset("skf6205").orders().at(SHAFT_HZ)


def test_names_match_the_vector(freqs):
    d = FeatureDefinition(n_harmonics=3, n_sideband_harmonics=1)
    v = signal_features(_impulse_train(freqs.bpfo_hz, 1.5, 0), FS, freqs, d)
    names = feature_names(d)
    assert v.shape == (len(names),)
    assert len(set(names)) == len(names)
    assert np.all(np.isfinite(v))


@pytest.mark.parametrize("family", ["bpfo", "bpfi", "two_bsf"])
def test_a_fault_stands_out_at_its_own_orders(freqs, family):
    rate = getattr(freqs, f"{family}_hz")
    v = dict(
        zip(feature_names(), signal_features(_impulse_train(rate, 2.0, 1), FS, freqs), strict=True)
    )
    own = v[f"kurtogram_{family}_mean3"]
    others = [v[f"kurtogram_{f}_mean3"] for f in ("bpfo", "bpfi", "two_bsf") if f != family]
    assert own > 2.0
    assert own > max(others) + 1.0


def test_noise_has_no_prominent_line(freqs):
    x = np.random.default_rng(2).standard_normal(round(2.0 * FS))
    v = dict(zip(feature_names(), signal_features(x, FS, freqs), strict=True))
    for fam in ("bpfo", "bpfi", "two_bsf", "ftf"):
        assert v[f"kurtogram_{fam}_mean3"] < 2.0, fam


def test_only_the_first_max_duration_is_read(freqs):
    x = _impulse_train(freqs.bpfi_hz, 3.0, 3)
    d = FeatureDefinition(max_duration_s=1.5)
    y = np.concatenate([x[: round(1.5 * FS)], np.zeros(round(1.5 * FS))])
    np.testing.assert_array_equal(
        signal_features(x, FS, freqs, d), signal_features(y, FS, freqs, d)
    )


def test_short_or_non_finite_records_are_refused(freqs):
    with pytest.raises(ValueError, match="shorter than one block"):
        signal_features(np.ones(100), FS, freqs)
    x = np.random.default_rng(4).standard_normal(round(1.2 * FS))
    x[5] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        signal_features(x, FS, freqs)


def test_definition_round_trips_through_its_dict():
    d = FeatureDefinition(n_harmonics=4, ar_orders=(10, 20))
    assert FeatureDefinition.from_dict(d.to_dict()) == d
    with pytest.raises(ValueError, match="n_harmonic: unknown field"):
        FeatureDefinition.from_dict({"n_harmonic": 4})
    with pytest.raises(ValueError, match="n_harmonics: must be an integer 1 to 20"):
        FeatureDefinition.from_dict({"n_harmonics": "5"})
    with pytest.raises(ValueError, match="ar_orders: must be a list of integers"):
        FeatureDefinition.from_dict({"ar_orders": "10"})


def test_groups_can_be_left_out(freqs):
    x = _impulse_train(freqs.bpfo_hz, 1.5, 5)
    full = dict(zip(feature_names(), signal_features(x, FS, freqs), strict=True))
    d = FeatureDefinition(rotation_families=False, indicators=False)
    names = feature_names(d)
    part = dict(zip(names, signal_features(x, FS, freqs, d), strict=True))
    assert not any(n.startswith("log_") for n in names)
    assert "kurtogram_shaft_h1" not in part and "kurtogram_ftf_mean3" not in part
    assert "kurtogram_bpfi_h1_sb-" in part  # the shaft sidebands stay
    assert all(full[n] == part[n] for n in names)
