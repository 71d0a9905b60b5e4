"""Structural resonances of a machine from a healthy recording: frequency and damping.

A machine in good health is excited by broadband forces (the balls' passage over a smooth
race, the motor's electromagnetic and air forces), so the power spectral density of its
vibration follows the modulus squared of its frequency-response function: each lightly
damped mode is a peak at its natural frequency f_n whose half-power width is
2 zeta f_n (the half-power method; Ewins, Modal Testing, 2nd ed., Sec. 4.3). This module
finds the strongest peak in each requested band of segments of the record, and reports the
spread over the segments as the estimate's range. It reads no fault record: a fault's
impacts excite the modes more in some bands than in others and would bias the choice.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import welch

from gearsim.diagnostics import _validate
from gearsim.errors import InvalidArgumentError

__all__ = ["ResonanceEstimate", "identify_resonance"]


@dataclass(frozen=True)
class ResonanceEstimate:
    """A mode identified in one band, over the segments of a record.

    Attributes
    ----------
    frequency_hz : float
        Median over the segments of the peak frequency [Hz].
    frequency_range_hz : (float, float)
        Lowest and highest peak frequency of the segments [Hz].
    damping_ratio : float
        Median of the half-power damping ratios [-].
    damping_range : (float, float)
        Their lowest and highest [-].
    resolution_hz : float
        Width of the spectrum's smoothing, below which a half-power width is not resolved
        [Hz]: damping ratios near ``resolution_hz / (2 f)`` are upper bounds.
    """

    frequency_hz: float
    frequency_range_hz: tuple[float, float]
    damping_ratio: float
    damping_range: tuple[float, float]
    resolution_hz: float


def _half_power_width_hz(freqs: np.ndarray, psd: np.ndarray, peak: int) -> float:
    """Width of the peak at index ``peak`` where the PSD falls to half its value [Hz]."""
    half = psd[peak] / 2.0
    lo = peak
    while lo > 0 and psd[lo] > half:
        lo -= 1
    hi = peak
    while hi < psd.size - 1 and psd[hi] > half:
        hi += 1
    f_lo = np.interp(half, [psd[lo], psd[lo + 1]], [freqs[lo], freqs[lo + 1]])
    f_hi = np.interp(half, [psd[hi], psd[hi - 1]], [freqs[hi], freqs[hi - 1]])
    return float(f_hi - f_lo)


def identify_resonance(
    signal: np.ndarray,
    fs: float,
    band_hz: tuple[float, float],
    *,
    n_segments: int = 8,
    nperseg: int = 2048,
    smoothing_bins: int = 5,
) -> ResonanceEstimate:
    """The strongest mode in ``band_hz`` of a healthy recording, by the half-power method.

    Parameters
    ----------
    signal : ndarray
        Vibration of the healthy machine (any unit).
    fs : float
        Sampling rate [Hz].
    band_hz : (float, float)
        Band searched for the peak [Hz].
    n_segments : int
        The record is cut into this many segments; each gives one estimate [-].
    nperseg : int
        Welch segment length within each segment [samples].
    smoothing_bins : int
        The PSD is smoothed over this many bins (a moving mean) before the peak and its
        half-power points are found [-].

    Returns
    -------
    ResonanceEstimate

    Raises
    ------
    InvalidArgumentError
        A bad signal, rate or band, or a record too short for the segments.
    """
    fs = _validate.sampling_rate(fs)
    x = _validate.signal(signal, "signal", min_samples=n_segments * nperseg, refuse_constant=True)
    lo_hz, hi_hz = (float(v) for v in band_hz)
    if not 0.0 <= lo_hz < hi_hz <= fs / 2.0:
        raise InvalidArgumentError(
            f"band_hz: must satisfy 0 <= low < high <= fs/2 = {fs / 2:g} Hz, got {band_hz}"
        )
    if x.size < n_segments * nperseg:
        raise InvalidArgumentError(
            f"signal: needs at least n_segments * nperseg = {n_segments * nperseg} samples, "
            f"got {x.size}"
        )
    kernel = np.ones(smoothing_bins) / smoothing_bins
    peaks, ratios = [], []
    for segment in np.array_split(x, n_segments):
        freqs, psd = welch(segment, fs, nperseg=nperseg)
        smooth = np.convolve(psd, kernel, mode="same")
        inside = np.flatnonzero((freqs >= lo_hz) & (freqs < hi_hz))
        peak = int(inside[np.argmax(smooth[inside])])
        peaks.append(float(freqs[peak]))
        ratios.append(_half_power_width_hz(freqs, smooth, peak) / (2.0 * freqs[peak]))
    return ResonanceEstimate(
        frequency_hz=float(np.median(peaks)),
        frequency_range_hz=(min(peaks), max(peaks)),
        damping_ratio=float(np.median(ratios)),
        damping_range=(min(ratios), max(ratios)),
        resolution_hz=smoothing_bins * fs / nperseg,
    )
