"""Fault signatures of the simulated signals, checked with plain scipy tools.

Source: Sawalhi & Randall (2008), Section 6, and MODEL.md "What the paper reports": envelope
lines at BPFO and harmonics (outer race), BPFI with 10 Hz (shaft) sidebands (inner race), 2xBSF
with 4 Hz (cage) sidebands (ball); the gear signal dominates below 10 kHz; the fault raises the
level above 10 kHz. The envelope here is deliberately independent of gearsim.diagnostics: a
10-20 kHz Butterworth band-pass (the band of the 15 kHz casing resonance) and the Hilbert
transform. The spectral resolution is fs / 65,536 = 0.73 Hz.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal as sps

from gearsim.model import layout
from gearsim.physics.spall import race_radii_m


def _envelope_spectrum(x: np.ndarray, fs: float) -> tuple[np.ndarray, np.ndarray]:
    sos = sps.butter(6, [10_000, 20_000], btype="bandpass", fs=fs, output="sos")
    env = np.abs(sps.hilbert(sps.sosfiltfilt(sos, x))) ** 2
    env -= env.mean()
    spec = np.abs(np.fft.rfft(env * np.hanning(env.size)))
    return np.fft.rfftfreq(env.size, 1 / fs), spec


def _case_envelope(paper_signal, case: str, **kwargs) -> tuple[np.ndarray, np.ndarray, dict]:
    """Envelope spectrum of a simulated case, and the bearing's frequencies [Hz]."""
    sig = paper_signal(case, **kwargs)
    freq, spec = _envelope_spectrum(sig.acceleration, sig.fs)
    return freq, spec, sig.metadata["bearing_frequencies_hz"]


def _line(freq, spec, target_hz, tol_hz):
    """Height of the strongest bin within tol of target, over the median of +-15 Hz around."""
    near = np.abs(freq - target_hz) <= tol_hz
    around = (np.abs(freq - target_hz) <= 15.0) & ~near
    return spec[near].max() / np.median(spec[around])


# A line stands out when it is 4x (12 dB in power) above the local median; the envelope
# spectrum of noise has an exponential distribution, whose 99.9 % point is 6.9x the median
# in power, i.e. 2.6x in magnitude, so 4x in magnitude is a clear detection.
PROMINENT = 4.0
# Sidebands are weaker lines: they are read on the noise-free signal (the simulator's physics,
# not the sensor noise, is under test) and must exceed the 99.9 % point of noise, 3x.
SIDEBAND = 3.0


def test_outer_race_strongest_envelope_line_is_bpfo(paper_signal):
    freq, spec, f = _case_envelope(paper_signal, "outer")
    bpfo = f["bpfo_hz"]
    band = (freq > 5) & (freq < 400)
    strongest = freq[band][np.argmax(spec[band])]
    # The strongest line is BPFO or one of its harmonics; its fundamental within 2 %.
    order = round(strongest / bpfo)
    assert order >= 1
    assert strongest / order == pytest.approx(bpfo, rel=0.02)
    for k in (1, 2, 3):
        assert _line(freq, spec, k * bpfo, 0.02 * k * bpfo) > PROMINENT


def test_inner_race_bpfi_with_shaft_sidebands(paper_signal):
    freq, spec, f = _case_envelope(paper_signal, "inner")
    bpfi, shaft = f["bpfi_hz"], f["shaft_hz"]
    assert _line(freq, spec, bpfi, 1.0) > PROMINENT
    assert _line(freq, spec, 2 * bpfi, 1.5) > PROMINENT
    # The spall turns with the shaft through the load zone: sidebands at +-1x shaft speed.
    freq, spec_clean, _ = _case_envelope(paper_signal, "inner", noise="off")
    for k in (1, 2):
        assert _line(freq, spec_clean, k * bpfi - shaft, 1.0) > SIDEBAND
        assert _line(freq, spec_clean, k * bpfi + shaft, 1.0) > SIDEBAND
    # And no BPFO family: the verdict would otherwise be ambiguous.
    assert _line(freq, spec, f["bpfo_hz"], 0.5) < PROMINENT


def test_ball_two_bsf_with_cage_sidebands(paper_signal):
    freq, spec, f = _case_envelope(paper_signal, "ball")
    two_bsf, ftf = f["two_bsf_hz"], f["ftf_hz"]
    assert _line(freq, spec, two_bsf, 1.0) > PROMINENT
    assert _line(freq, spec, 2 * two_bsf, 1.0) > PROMINENT
    # The faulty ball turns with the cage through the load zone: sidebands at +-FTF (~4 Hz).
    freq, spec_clean, _ = _case_envelope(paper_signal, "ball", noise="off")
    assert _line(freq, spec_clean, two_bsf - ftf, 0.8) > SIDEBAND
    assert _line(freq, spec_clean, two_bsf + ftf, 0.8) > SIDEBAND


def _impulse_pairs(x: np.ndarray, fs: float, period_s: float) -> np.ndarray:
    """Spacing of the two strongest envelope peaks of each fault period [s]."""
    sos = sps.butter(6, [10_000, 20_000], btype="bandpass", fs=fs, output="sos")
    env = np.abs(sps.hilbert(sps.sosfiltfilt(sos, x)))
    env = np.convolve(env, np.ones(5) / 5, mode="same")
    n_period = int(round(period_s * fs))
    start = int(np.argmax(env[:n_period])) - n_period // 2
    spacings = []
    for k in range(max(start, 0), env.size - n_period, n_period):
        seg = env[k : k + n_period]
        peaks, props = sps.find_peaks(seg, distance=int(0.3e-3 * fs), prominence=0)
        if peaks.size < 2:
            continue
        two = np.sort(peaks[np.argsort(props["prominences"])[-2:]])
        spacings.append((two[1] - two[0]) / fs)
    return np.array(spacings)


def test_double_impulse_spacing_step_profile(unsw, paper_signal):
    # With the instant loss and regain of contact (Eq. 16), the events are the spall's edges:
    # width / (r_o w_c) = 1.37 ms for 0.8 mm at 10 Hz (MODEL.md; the paper measured 1.3 ms).
    # 15 % is the tolerance: peak timing is read at 48 kHz (+-0.02 ms) on a 15 kHz
    # ringing whose envelope peaks a few cycles after each event.
    from gearsim.config import updated
    from gearsim.simulate import simulate

    cfg = updated(unsw, {"fault.kind": "outer", "fault.profile": "step", "noise.kind": "off"})
    sig = simulate(cfg)
    f = sig.metadata["bearing_frequencies_hz"]
    spacing = np.median(_impulse_pairs(sig.clean_acceleration, sig.fs, 1 / f["bpfo_hz"]))
    bearing = unsw.bearings[1]
    r_o = race_radii_m(bearing.ball_diameter_m, bearing.pitch_diameter_m)[1]
    expected = 0.8e-3 / (r_o * 2 * np.pi * f["ftf_hz"])
    assert expected == pytest.approx(1.37e-3, rel=0.01)
    assert spacing == pytest.approx(expected, rel=0.15)


def test_double_impulse_spacing_ramp_profile(unsw, paper_signal):
    # The paper's profile (the default): the depth's slope is non-zero at the spall edges, so
    # the events are the edges, width / (r_o w_c) = 1.37 ms apart, as with the step; the
    # paper reports 1.3 ms "corresponding to the 0.8 mm width" (Section 6.1.4). Tolerance as
    # for the step profile.
    assert unsw.fault.profile == "ramp"
    sig = paper_signal("outer", noise="off")
    f = sig.metadata["bearing_frequencies_hz"]
    spacing = np.median(_impulse_pairs(sig.clean_acceleration, sig.fs, 1 / f["bpfo_hz"]))
    bearing = unsw.bearings[1]
    r_o = race_radii_m(bearing.ball_diameter_m, bearing.pitch_diameter_m)[1]
    assert spacing == pytest.approx(0.8e-3 / (r_o * 2 * np.pi * f["ftf_hz"]), rel=0.15)
    assert spacing == pytest.approx(1.3e-3, rel=0.15)


def test_double_impulse_spacing_real_path(unsw):
    # Along the ball's real path the contact is lost where the drop u^2 / (2 R_eff) reaches
    # the ball's static deflection delta, and regained symmetrically, so the two events are
    # (2x - 2 sqrt(2 R_eff delta)) / v apart, R_eff = 1 / (1/R_ball - 1/r_o) and v = r_o w_c:
    # shorter than the spall. delta (~4.7 um: 3 um preload + the load) is read from the model.
    from gearsim.config import updated
    from gearsim.model.compile import compile_model
    from gearsim.simulate import simulate

    cfg = updated(unsw, {"fault.kind": "outer", "fault.profile": "path", "noise.kind": "off"})
    sig = simulate(cfg)
    f = sig.metadata["bearing_frequencies_hz"]
    spacing = np.median(_impulse_pairs(sig.clean_acceleration, sig.fs, 1 / f["bpfo_hz"]))
    model = compile_model(sig.config)
    b = sig.config.bearings[1]
    q = model.y0[:34]
    d = model.dofs
    dy = q[d.bearing(2, "y_shaft")] - q[d.bearing(2, "y_pedestal")]
    angle = model.fault_f[layout.FF_CENTRE]
    delta = dy * np.sin(angle) - b.clearance_m
    r_ball = b.ball_diameter_m / 2
    r_o = race_radii_m(b.ball_diameter_m, b.pitch_diameter_m)[1]
    r_eff = 1 / (1 / r_ball - 1 / r_o)
    v = r_o * 2 * np.pi * f["ftf_hz"]
    expected = (0.8e-3 - 2 * np.sqrt(2 * r_eff * delta)) / v
    assert spacing == pytest.approx(expected, rel=0.15)


def test_gear_mesh_dominates_below_10_khz(paper_signal):
    # The 320 Hz mesh and its harmonics hold most of the power below 10 kHz (the paper: "the
    # gear signal dominates the raw signal below 10 kHz").
    sig = paper_signal("outer")
    x = sig.clean_acceleration
    spec = np.abs(np.fft.rfft(x * np.hanning(x.size))) ** 2
    freq = np.fft.rfftfreq(x.size, 1 / sig.fs)
    mesh = sig.metadata["mesh_frequency_hz"]
    low = (freq > 1) & (freq < 10_000)
    harmonic = low & (np.abs(freq - mesh * np.round(freq / mesh)) < 3.0) & (freq > mesh / 2)
    assert spec[harmonic].sum() / spec[low].sum() > 0.5


@pytest.mark.parametrize(("case", "rise_db"), [("outer", 6.0), ("inner", 6.0), ("ball", 3.0)])
def test_fault_raises_the_casing_band_of_the_noisy_signal(paper_signal, case, rise_db):
    # Figs. 14, 22, 28: the fault raises the Welch level (Hann, 512) around the 15 kHz casing
    # resonance clearly above the healthy signal's, at the paper's 20 dB SNR. Same seed, so
    # the noise realisations are the same. The bounds are the project's acceptance levels
    # (6 dB for a race spall, 3 dB for the smaller ball spall); the model gives 7.0, 8.2 and
    # 3.1 dB (benchmarks/fidelity_study.py).
    healthy = paper_signal("none").acceleration
    faulty = paper_signal(case).acceleration
    f, p_h = sps.welch(healthy, fs=48_000, window="hann", nperseg=512)
    _, p_f = sps.welch(faulty, fs=48_000, window="hann", nperseg=512)
    band = (f >= 12_000) & (f < 18_000)
    assert 10 * np.log10(p_f[band].sum() / p_h[band].sum()) > rise_db


def test_fault_raises_the_high_band(paper_signal):
    # Welch PSD (Hann, 512 points, as in the paper): the 10-20 kHz level rises with the fault.
    healthy = paper_signal("none", noise="off").clean_acceleration
    faulty = paper_signal("outer", noise="off").clean_acceleration
    f, p_h = sps.welch(healthy, fs=48_000, window="hann", nperseg=512)
    _, p_f = sps.welch(faulty, fs=48_000, window="hann", nperseg=512)
    band = (f >= 10_000) & (f <= 20_000)
    assert p_f[band].sum() > p_h[band].sum()
    below = (f > 100) & (f < 5_000)
    # ... while below 5 kHz the gears keep the level almost unchanged (within 1 dB).
    assert abs(10 * np.log10(p_f[below].sum() / p_h[below].sum())) < 1.0
