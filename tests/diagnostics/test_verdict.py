"""Automatic verdict on synthetic faults and on the real CWRU and MFPT recordings."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.io

from gearsim.diagnostics import FAMILIES, BearingGeometry, bearing_preset, bearing_verdict
from gearsim.diagnostics.decision import naming_margin_decades
from gearsim.diagnostics.verdict import line_tail_probability, significance_threshold_db
from gearsim.io.recordings import read_recording

FS = 24_000.0
SHAFT = 29.0


def _fault_signal(rate_hz: float, *, modulate: bool, seed: int, n: int = 2**17) -> np.ndarray:
    """Impacts at ``rate_hz`` (1 % random slip) ringing 7 kHz, plus shaft harmonics and noise."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / FS
    period = FS / rate_hz
    times = np.cumsum(period * (1 + 0.01 * rng.standard_normal(int(n / period) + 2)))
    imp = np.zeros(n)
    idx = times[times < n - 1].astype(int)
    amp = 1 + np.cos(2 * np.pi * SHAFT * idx / FS) if modulate else np.ones(idx.size)
    imp[idx] = amp
    tt = np.arange(200) / FS
    ring = np.exp(-tt / 8e-4) * np.sin(2 * np.pi * 7_000 * tt)
    shaft = sum(3.0 / k * np.sin(2 * np.pi * k * SHAFT * t + k) for k in range(1, 8))
    return np.convolve(imp, ring)[:n] * 2.0 + shaft + rng.standard_normal(n)


def test_synthetic_outer_race() -> None:
    g = bearing_preset("skf6205")
    f = g.frequencies(SHAFT)
    v = bearing_verdict(_fault_signal(f.bpfo_hz, modulate=False, seed=1), FS, SHAFT, g)
    assert v.verdict == "outer"
    ev = v.family("outer")
    assert ev.fitted_hz == pytest.approx(f.bpfo_hz, rel=0.02)
    assert ev.n_significant_harmonics >= 3


def test_synthetic_inner_race_with_shaft_modulation() -> None:
    g = bearing_preset("skf6205")
    f = g.frequencies(SHAFT)
    v = bearing_verdict(_fault_signal(f.bpfi_hz, modulate=True, seed=2), FS, SHAFT, g)
    assert v.verdict == "inner"
    assert v.family("inner").n_significant_sidebands >= 2


def _impact_train(period_samples: int, *, slip: float, seed: int, n_periods: int = 870):
    """Impacts every ``period_samples`` (``slip``: relative random scatter of each interval)
    ringing at 7 kHz, shaft harmonics and unit noise; a whole number of periods, so that a
    strictly periodic train puts its lines on the spectrum's bins."""
    rng = np.random.default_rng(seed)
    n = period_samples * n_periods
    t = np.arange(n) / FS
    if slip == 0:
        idx = np.arange(0, n, period_samples)
    else:
        times = np.cumsum(period_samples * (1 + slip * rng.standard_normal(n_periods + 2)))
        idx = times[times < n - 1].astype(int)
    imp = np.zeros(n)
    imp[idx] = 1.0
    tt = np.arange(200) / FS
    ring = np.exp(-tt / 8e-4) * np.sin(2 * np.pi * 7_000 * tt)
    shaft_hz = FS / period_samples / bearing_preset("skf6205").frequencies(1.0).bpfi_hz
    shaft = sum(3.0 / k * np.sin(2 * np.pi * k * shaft_hz * t + k) for k in range(1, 8))
    return np.convolve(imp, ring)[:n] * 2.0 + shaft + rng.standard_normal(n), shaft_hz


@pytest.mark.parametrize("seed", [0, 1])
def test_strictly_periodic_comb_is_not_named(seed: int) -> None:
    # Rolling elements slip, so a bearing fault's impacts are not exactly periodic (Randall &
    # Antoni 2011). Impacts at exactly BPFI (160 Hz) make a line spectrum: the comb is in the
    # envelope, but it vanishes from the random part (discrete lines removed), so no family is
    # named. With 1 % slip the same impacts stay random and are named inner.
    g = bearing_preset("skf6205")
    x, shaft_hz = _impact_train(150, slip=0.0, seed=seed)
    v = bearing_verdict(x, FS, shaft_hz, g)
    assert [s for _, s in v.spectrum_verdicts].count("inner") >= 2  # the comb is there
    assert v.verdict == "uncertain"
    assert not {e.family: e.detected for e in v.random_part}["inner"]
    x, shaft_hz = _impact_train(150, slip=0.01, seed=seed)
    v = bearing_verdict(x, FS, shaft_hz, g)
    assert v.verdict == "inner"
    assert {e.family: e.detected for e in v.random_part}["inner"]
    assert v.to_dict()["random_part"][1]["family"] == "inner"


def test_noise_with_strong_shaft_harmonics_is_none() -> None:
    # No impacts at all: shaft harmonics (masked) and noise must not be called a fault.
    rng = np.random.default_rng(3)
    n = 2**17
    t = np.arange(n) / FS
    x = sum(5.0 / k * np.sin(2 * np.pi * k * SHAFT * t) for k in range(1, 30))
    x = x + rng.standard_normal(n) * (1 + 0.3 * np.sin(2 * np.pi * SHAFT * t))
    v = bearing_verdict(x, FS, SHAFT, bearing_preset("skf6205"))
    assert v.verdict == "none"
    assert v.to_dict()["verdict"] == "none"
    assert len(repr(v)) < 300


def test_false_alarm_rate_on_noise() -> None:
    # Default 1e-4: no call on any record of Gaussian noise.
    g = bearing_preset("mfpt")
    calls = [
        bearing_verdict(np.random.default_rng(s).standard_normal(2**16), FS, 25.0, g).verdict
        for s in range(6)
    ]
    assert calls == ["none"] * 6


def _family_wise_p(x: np.ndarray, shaft: float, g) -> float:
    v = bearing_verdict(x, FS, shaft, g, false_alarm=0.5)
    return min(f.combined_p for f in v.families)


@pytest.mark.parametrize("kind", ["gaussian", "shaft harmonics"])
def test_false_alarm_rate_below_nominal(kind: str) -> None:
    # The family-wise p-value (Fisher-combined lines, Bonferroni over spectra, families, slip
    # cells and line sets) must be super-uniform on noise: over 40 records, the fraction with
    # p <= a stays below a (with margin) at a = 0.1 and 0.3, and no record is called at 1e-2.
    g = bearing_preset("skf6205")
    n = 2**15
    t = np.arange(n) / FS
    ps, calls = [], []
    for seed in range(40):
        rng = np.random.default_rng(100 + seed)
        x = rng.standard_normal(n)
        if kind == "shaft harmonics":
            x = x * (1 + 0.3 * np.sin(2 * np.pi * SHAFT * t)) + sum(
                5.0 / k * np.sin(2 * np.pi * k * SHAFT * t + k) for k in range(1, 30)
            )
        v = bearing_verdict(x, FS, SHAFT, g, false_alarm=1e-2)
        calls.append(v.verdict)
        ps.append(min(f.combined_p for f in v.families))
    ps_arr = np.array(ps)
    assert np.mean(ps_arr <= 0.1) <= 0.05
    assert np.mean(ps_arr <= 0.3) <= 0.15
    assert calls == ["none"] * 40


def test_line_tail_probability_matches_monte_carlo() -> None:
    # Exponential bin over the median of n exponential bins: exact law, heavier than 2^-r.
    rng = np.random.default_rng(5)
    n = 21
    e = rng.exponential(size=(400_000, n + 1))
    r = e[:, 0] / np.median(e[:, 1:], axis=1)
    for t in (4.0, 8.0, 12.0):
        exact = float(line_tail_probability(t, n))
        assert np.mean(r > t) == pytest.approx(exact, rel=0.1)
        assert exact > 2.0**-t
    assert float(line_tail_probability(10.0, 1e6)) == pytest.approx(2.0**-10, rel=1e-3)


def test_support_threshold_grows_for_short_floors() -> None:
    assert (
        significance_threshold_db(10)
        > significance_threshold_db(80)
        > 10 * np.log10(-np.log2(0.01 / 5))
    )


def _ball_signal(seed: int, n: int = 2**16, fs: float = 48_000.0) -> tuple[np.ndarray, object]:
    """Koyo 1205 at 10 Hz: impacts at 2xBSF (52.2 Hz, 2.2 Hz from 5x shaft) modulated at FTF,
    ringing 9 kHz, with strong shaft harmonics and noise."""
    g = bearing_preset("koyo1205")
    f = g.frequencies(10.0)
    rng = np.random.default_rng(seed)
    t = np.arange(n) / fs
    period = fs / f.two_bsf_hz
    times = np.cumsum(period * (1 + 0.005 * rng.standard_normal(int(n / period) + 2)))
    idx = times[times < n - 1].astype(int)
    imp = np.zeros(n)
    imp[idx] = 1 + 0.8 * np.cos(2 * np.pi * f.ftf_hz * idx / fs)
    tt = np.arange(300) / fs
    ring = np.exp(-tt / 5e-4) * np.sin(2 * np.pi * 9_000 * tt)
    shaft = sum(2.0 / k * np.sin(2 * np.pi * 10.0 * k * t + k) for k in range(1, 20))
    return np.convolve(imp, ring)[:n] * 3.0 + shaft + rng.standard_normal(n), g


def test_ball_fault_next_to_a_shaft_harmonic_is_found() -> None:
    x, g = _ball_signal(11)
    v = bearing_verdict(x, 48_000.0, 10.0, g)
    assert v.verdict == "ball"
    ev = v.family("ball")
    two = next(e for e in ev.harmonics if e.label == "2xBSF")
    assert not two.shaft_harmonic and two.significant
    assert abs(two.found_hz - 50.0) > 1.0  # its own line, not the shaft harmonic's bins


def test_line_on_a_shaft_harmonic_is_not_counted() -> None:
    # Outer-race lines placed exactly on shaft harmonics (BPFO = 5 x shaft) prove nothing.
    fs, n, shaft = 48_000.0, 2**16, 10.0
    from gearsim.diagnostics.fault_frequencies import BearingFrequencies

    freqs = BearingFrequencies(
        ftf_hz=4.0, bpfo_hz=50.0, bpfi_hz=73.3, bsf_hz=26.1, two_bsf_hz=52.2, shaft_hz=shaft
    )
    rng = np.random.default_rng(4)
    t = np.arange(n) / fs
    x = rng.standard_normal(n) * (1 + 0.5 * np.sin(2 * np.pi * 50.0 * t))
    v = bearing_verdict(x, fs, shaft, freqs)
    ev = v.family("outer")
    res = v.spectra[ev.spectrum].resolution_hz
    for e in ev.harmonics:  # never the shaft harmonic's own bins
        assert e.shaft_harmonic or abs(e.found_hz - shaft * round(e.found_hz / shaft)) > res
    assert v.verdict == "none"


def test_simulated_ball_fault() -> None:
    from gearsim.config import preset, updated
    from gearsim.simulate import simulate

    # The default simulated ball fault: ball, or uncertain with ball the family that explains
    # the evidence best; never another fault, and the cage lines of its load-zone modulation
    # are the ball's.
    sig = simulate(updated(preset(), {"fault.kind": "ball"}))
    v = bearing_verdict(sig.acceleration, sig.fs, 10.0, bearing_preset("koyo1205"))
    assert v.verdict in ("ball", "uncertain")
    assert v.family("ball").n_significant_harmonics >= 2
    assert v.candidates[0].family == "ball"  # the family that explains the evidence best


@pytest.mark.parametrize("seed", [0, 1])
def test_paper_ball_case_is_never_a_race_fault(seed: int) -> None:
    from gearsim.reproduce.cases import case_config
    from gearsim.simulate import simulate

    # The paper's simulated ball case (UNSW rig, Koyo 1205 at 10 Hz): its envelope spectrum
    # holds 2 BSF k with +-1 and +-2 FTF sidebands, several of which lie within the outer
    # race's slip window of k BPFO (4 BSF - 2 FTF = 96.3 Hz against 2 BPFO = 97.8 Hz). The
    # ball must lead on the lines that tell it from the races.
    sig = simulate(case_config("ball", seed=seed))
    v = bearing_verdict(sig.acceleration, sig.fs, 10.0, bearing_preset("koyo1205"))
    assert v.verdict in ("ball", "uncertain")
    assert v.candidates[0].family == "ball"
    assert v.candidates[0].margin_decades > 0  # ahead of every race family on its own lines


@pytest.mark.parametrize("seed", [2, 3])
def test_short_outer_race_record_is_never_another_fault(seed: int) -> None:
    from gearsim.reproduce.cases import case_config
    from gearsim.simulate import simulate

    # Half the paper's record (32,768 samples, 1.465 Hz envelope bins): 3 BPFO lies one bin
    # from 2 BPFI at the +2 % slip edge, and the dense cage comb of the outer model reaches the
    # inner race's other lines, so neither family stands alone while both explain lines. The
    # outer race keeps one decisive line of its own (4 BPFO); the order of the families must
    # not decide (these seeds were named inner when the family listed first was dropped).
    sig = simulate(case_config("outer", seed=seed, n_samples=32_768))
    v = bearing_verdict(sig.acceleration, sig.fs, 10.0, bearing_preset("koyo1205"))
    assert v.verdict in ("outer", "uncertain")
    assert "inner" not in {s for _, s in v.spectrum_verdicts}


_IN = 0.0254
# Fan-end bearing of the CWRU rig, SKF 6203-2RS (CWRU Bearing Data Center geometry).
SKF6203 = BearingGeometry("SKF 6203-2RS", 8, 0.2656 * _IN, 1.122 * _IN, 0.0)
_KNOWN_WRONG = "known wrong: see docs/diagnostics.md, results on the shared records"

REAL = [
    ("cwru/12k_Drive_End_IR007_0_105.mat", None, None, ("inner",)),
    ("cwru/12k_Drive_End_OR007@6_0_130.mat", None, None, ("outer",)),
    ("cwru/12k_Drive_End_OR007@3_0_144.mat", None, None, ("outer",)),
    # The ball family (fitted +1.8 %) puts 3 and 6 x BSF on 2 and 4 x BPFO: outer is named
    # only when its lines are those of its own comb (the reported slip cell).
    ("cwru/12k_Drive_End_OR007@6_1_131.mat", None, None, ("outer",)),
    # An inner comb in the AR spectra that the random part does not carry; the random part
    # carries the outer comb: outer (4.5 decades ahead there), never inner.
    ("cwru/12k_Drive_End_OR014@6_2_199.mat", None, None, ("outer", "uncertain")),
    ("cwru/normal_0_97.mat", None, None, ("none",)),
    ("cwru/12k_Fan_End_IR007_0_278.mat", "FE", SKF6203, ("inner",)),
    ("cwru/12k_Fan_End_OR007@6_0_294.mat", "FE", SKF6203, ("outer",)),
    # Outer race at 12:00, outside the load zone: no outer-race comb, but shaft-spaced series
    # at 3 x BPFI +- 1...3 x shaft that the inner family is detected on and the random part
    # does not carry (periodic content): never inner.
    ("cwru/12k_Fan_End_OR007@12_1_305.mat", "FE", SKF6203, ("outer", "uncertain", "none")),
    ("mfpt/InnerRaceFault_vload_1.mat", None, None, ("inner",)),
    ("mfpt/OuterRaceFault_vload_1.mat", None, None, ("outer",)),
    # IR028 is graded N1 by Smith & Randall (2015): not diagnosable; uncertain or none is
    # right there, another name wrong.
    ("cwru/12k_Drive_End_IR028_0_3001.mat", None, None, ("inner", "uncertain", "none")),
    # Ball records: right or uncertain, never another fault named.
    ("cwru/12k_Drive_End_B007_0_118.mat", None, None, ("ball", "uncertain")),
    pytest.param(
        "cwru/48k_Drive_End_B021_0_226.mat", None, None, ("ball", "uncertain"),
        marks=pytest.mark.xfail(
            reason=_KNOWN_WRONG + " (named inner: the record holds an inner-race comb at the "
            "kinematic BPFI with its shaft sidebands, carried by the random part; the ball's "
            "own 2xBSF is not significant)",
            strict=True,
        ),
    ),
]  # fmt: skip


@pytest.mark.real_data
@pytest.mark.parametrize(("name", "channel", "geometry", "expected"), REAL)
def test_real_recordings(real_file, name: str, channel, geometry, expected) -> None:
    path = real_file(name)
    rec = read_recording(path, channel=channel)
    geom = geometry or rec.bearing or bearing_preset("skf6205")
    # The stored speed is checked against the signal; a record without one gets the signal's.
    v = bearing_verdict(rec.signal, rec.fs_hz, rec.shaft_hz, geom, trust_speed=False)
    assert v.verdict in expected
    if rec.shaft_hz is None:
        assert v.speed.source == "signal"
    if v.verdict in FAMILIES:
        ev = v.family(v.verdict)
        assert ev.n_significant_harmonics >= 2
        assert ev.fitted_hz == pytest.approx(ev.nominal_hz, rel=0.021)
        best = v.candidates[0]
        assert best.margin_decades >= naming_margin_decades(v.false_alarm)
        named = next(c for c in v.candidates if c.family == v.verdict)
        assert named.detected and named.random_part_detected
        # The best family is named, or it is periodic content (not in the random part) and
        # the random part decided.
        assert best.family == v.verdict or (
            not best.random_part_detected and "random part" in v.reason
        )


@pytest.mark.real_data
def test_no_speed_record_gets_the_signals_speed(real_file) -> None:
    # IR028_0 (record 3001) stores no RPM; the rig ran at about 1797 rpm (0 HP, CWRU table).
    path = real_file("cwru/12k_Drive_End_IR028_0_3001.mat")
    rec = read_recording(path)
    assert rec.shaft_hz is None
    v = bearing_verdict(rec.signal, rec.fs_hz, None, bearing_preset("skf6205"))
    assert v.speed.source == "signal"
    assert v.speed.shaft_hz == pytest.approx(1797 / 60, rel=0.01)
    assert v.verdict not in ("outer", "cage")


@pytest.mark.real_data
def test_cwru_layout_and_fs_rule(real_file) -> None:
    path = real_file("cwru/normal_0_97.mat")
    m = scipy.io.loadmat(path, squeeze_me=True)
    rec = read_recording(path)
    assert rec.layout == "cwru" and rec.fs_hz == 48_000.0
    assert rec.shaft_hz == pytest.approx(float(m["X097RPM"]) / 60.0)
    assert read_recording(path, channel="FE").channel.endswith("FE_time")
    assert read_recording(path, fs=12_000.0).fs_hz == 12_000.0


def test_fisher_rows_equal_scipys_combine_pvalues() -> None:
    # Fisher's method (Fisher 1932): the verdict's vectorised form must give scipy's
    # combine_pvalues to the bit, for every line count and for capped and zero -ln p.
    from scipy.stats import combine_pvalues

    from gearsim.diagnostics.significance import fisher_p_rows as _fisher_p_rows

    rng = np.random.default_rng(3)
    for k in range(1, 10):
        nlp = rng.exponential(3.0, size=(40, k))
        nlp[:3] = 0.0
        nlp[3:6] = -math.log(1e-5)
        want = combine_pvalues(np.exp(-nlp), method="fisher", axis=1).pvalue
        np.testing.assert_array_equal(_fisher_p_rows(nlp), want)
