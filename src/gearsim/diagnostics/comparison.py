"""Simulated against measured: both spectra at one sampling rate, and numbers that compare them.

:func:`compare_recordings` takes two signals in the same unit (the caller converts, e.g. a
CWRU record from g to m/s^2), brings the faster one to the slower one's rate with a
polyphase anti-aliasing resampler, cuts both to the shorter duration, and returns for each its
Welch PSD and its squared envelope spectrum (SES) of one common band, computed the same way,
with summary numbers: the RMS and excess kurtosis of each, the band power of each in octave
bands and their ratio, the log-spectral distance of the two PSDs (split into a level offset
and a shape distance), and the prominence of each SES at the bearing's fault lines.

Nothing here reads a file or knows the simulator: arrays and sampling rates in, a frozen
:class:`ComparisonResult` out.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gearsim.diagnostics._validate import sampling_rate, signal
from gearsim.diagnostics.envelope import EnvelopeSpectrum, squared_envelope_spectrum
from gearsim.diagnostics.spectra import WelchSpectrum, welch_spectrum
from gearsim.errors import InvalidArgumentError
from gearsim.physics.bearing_kinematics import BearingFrequencies

__all__ = [
    "DISTANCE_TOP_FRACTION",
    "ComparisonResult",
    "LineProminence",
    "RecordSpectra",
    "compare_recordings",
    "octave_band_edges_hz",
    "resample_to",
]

DISTANCE_TOP_FRACTION = 0.8
"""The PSD distances and octave bands stop at this fraction of the common Nyquist frequency
[-]: below it scipy's polyphase anti-aliasing filter (Kaiser, beta 5) is flat within 0.02 dB, so
the resampled record and one sampled at that rate natively read the same there."""

MIN_SAMPLES = 1024
"""Shortest signal compared, at the common rate [samples]."""

SLIP = 0.02
"""A fault line is looked for within +-2 % of its kinematic frequency (rolling elements slip
by 1-2 %, a stored speed can be off by as much) [-]."""

_RESAMPLE_MAX_FACTOR = 10_000  # largest up or down factor of the rational rate ratio [-]
_OCTAVE_REFERENCE_HZ = 1000.0  # octave centres 1000 x 2^k Hz (base-2, IEC 61260)
_LOWEST_OCTAVE_CENTRE_HZ = 31.25


@dataclass(frozen=True)
class RecordSpectra:
    """One side of a comparison: the signal as analysed, its PSD and its SES.

    Attributes
    ----------
    label : str
        ``simulated`` or ``measured`` (or the caller's labels).
    fs_original_hz : float
        Its sampling rate before resampling [Hz].
    resampled : bool
        Whether it was resampled to the common rate.
    n_samples : int
        Samples analysed, at the common rate [-].
    rms : float
        Root mean square, mean removed [unit].
    kurtosis : float
        Excess kurtosis (Gaussian 0) [-].
    psd : WelchSpectrum
        Welch PSD [unit^2/Hz].
    ses : EnvelopeSpectrum
        Squared envelope spectrum of the common band [unit^2].
    """

    label: str
    fs_original_hz: float
    resampled: bool
    n_samples: int
    rms: float
    kurtosis: float
    psd: WelchSpectrum
    ses: EnvelopeSpectrum


@dataclass(frozen=True)
class LineProminence:
    """A fault line's prominence in each squared envelope spectrum.

    Attributes
    ----------
    label : str
        ``shaft``, ``2x shaft``, ``FTF``, ``BSF``, ``2xBSF``, ``BPFO``, ``2xBPFO``, ``BPFI``,
        ``2xBPFI``.
    nominal_hz : float
        Kinematic frequency [Hz].
    simulated_hz, measured_hz : float
        Highest bin within +-:data:`SLIP` of it in each SES [Hz].
    simulated_db, measured_db : float
        That bin over the median of its neighbourhood, 20 log10 of the magnitude ratio [dB].
    shared_with : tuple of str
        Lines of the other fault families inside the same search window, which the
        prominence cannot tell apart: their harmonics (1-5; BSF 1-10), the cage sidebands of
        2, 4, 6 BSF (+-1-3 FTF) and the shaft sidebands of BPFI 1-3 (+-1-2 shaft). At the
        SKF 6205, 2xBPFI lies within 1 % of 3xBPFO, BPFO within 2 % of 2xBSF-3xFTF.
    """

    label: str
    nominal_hz: float
    simulated_hz: float
    simulated_db: float
    measured_hz: float
    measured_db: float
    shared_with: tuple[str, ...] = ()

    @property
    def difference_db(self) -> float:
        """Simulated minus measured prominence [dB]."""
        return self.simulated_db - self.measured_db


@dataclass(frozen=True)
class ComparisonResult:
    """A simulated and a measured record at one sampling rate, and how they differ.

    Attributes
    ----------
    simulated, measured : RecordSpectra
        Each record's spectra and levels.
    fs_hz : float
        The common sampling rate (the slower record's) [Hz].
    unit : str
        Unit of both signals (``m/s^2``).
    band_hz : tuple of float
        (low, high) of the band both SES demodulate [Hz].
    frequencies : BearingFrequencies or None
        The bearing's fault frequencies, when known.
    octave_edges_hz : ndarray, shape (B + 1,)
        Edges of the octave bands (centres 1000 x 2^k Hz, the last one cut at the top of the
        distance range) [Hz].
    octave_ratio_db : ndarray, shape (B,)
        Band power of the simulated PSD over the measured one, 10 log10 [dB].
    distance_range_hz : tuple of float
        (low, high) of the PSD bins the distances use [Hz].
    log_spectral_distance_db : float
        RMS over those bins of 10 log10(PSD_sim / PSD_meas) [dB]; 0 for identical records.
    level_offset_db : float
        Mean of that log ratio: how much louder the simulation is overall [dB].
    shape_distance_db : float
        Standard deviation of that log ratio: the distance left once the level offset is
        removed [dB]. ``log_spectral_distance_db^2 = level_offset_db^2 + shape_distance_db^2``.
    lines : tuple of LineProminence
        Each fault line's prominence in both SES (empty without ``frequencies``).
    """

    simulated: RecordSpectra
    measured: RecordSpectra
    fs_hz: float
    unit: str
    band_hz: tuple[float, float]
    frequencies: BearingFrequencies | None
    octave_edges_hz: NDArray[np.float64]
    octave_ratio_db: NDArray[np.float64]
    distance_range_hz: tuple[float, float]
    log_spectral_distance_db: float
    level_offset_db: float
    shape_distance_db: float
    lines: tuple[LineProminence, ...]

    @property
    def rms_ratio_db(self) -> float:
        """RMS of the simulated record over the measured one, 20 log10 [dB]."""
        return _db20(self.simulated.rms, self.measured.rms)

    def line(self, label: str) -> LineProminence:
        """The prominences of one line by its label (``BPFO``, ``2xBSF``, ...).

        Raises
        ------
        KeyError
            No line of that label (no frequencies, or a line above the SES range).
        """
        for ln in self.lines:
            if ln.label == label:
                return ln
        raise KeyError(f"no line {label!r}; lines: {', '.join(x.label for x in self.lines)}")

    def to_dict(self) -> dict[str, Any]:
        """The summary numbers as plain Python values (no spectra), for JSON.

        Returns
        -------
        dict
        """

        def side(r: RecordSpectra) -> dict[str, Any]:
            return {
                "label": r.label,
                "fs_original_hz": r.fs_original_hz,
                "resampled": r.resampled,
                "n_samples": r.n_samples,
                "duration_s": r.n_samples / self.fs_hz,
                "rms": r.rms,
                "kurtosis": r.kurtosis,
                "psd_resolution_hz": self.fs_hz / r.psd.nperseg,
                "ses_resolution_hz": r.ses.resolution_hz,
            }

        edges = self.octave_edges_hz
        return {
            "fs_hz": self.fs_hz,
            "unit": self.unit,
            "band_hz": list(self.band_hz),
            "simulated": side(self.simulated),
            "measured": side(self.measured),
            "rms_ratio_db": self.rms_ratio_db,
            "distance_range_hz": list(self.distance_range_hz),
            "log_spectral_distance_db": self.log_spectral_distance_db,
            "level_offset_db": self.level_offset_db,
            "shape_distance_db": self.shape_distance_db,
            "octave_bands": [
                {"low_hz": float(lo), "high_hz": float(hi), "ratio_db": float(r)}
                for lo, hi, r in zip(edges[:-1], edges[1:], self.octave_ratio_db, strict=True)
            ],
            "frequencies_hz": None
            if self.frequencies is None
            else {
                k: getattr(self.frequencies, k)
                for k in ("shaft_hz", "ftf_hz", "bsf_hz", "two_bsf_hz", "bpfo_hz", "bpfi_hz")
            },
            "lines": [
                {
                    "label": ln.label,
                    "nominal_hz": ln.nominal_hz,
                    "simulated_hz": ln.simulated_hz,
                    "simulated_db": ln.simulated_db,
                    "measured_hz": ln.measured_hz,
                    "measured_db": ln.measured_db,
                    "shared_with": list(ln.shared_with),
                }
                for ln in self.lines
            ],
        }

    def __repr__(self) -> str:
        lines = ", ".join(
            f"{ln.label} {ln.simulated_db:.1f}/{ln.measured_db:.1f} dB"
            for ln in self.lines
            if ln.label in ("BPFO", "BPFI", "2xBSF")
        )
        return (
            f"ComparisonResult(fs {self.fs_hz:g} Hz, RMS {self.simulated.rms:.3g} / "
            f"{self.measured.rms:.3g} {self.unit}, log-spectral distance "
            f"{self.log_spectral_distance_db:.2f} dB (level {self.level_offset_db:+.2f}, "
            f"shape {self.shape_distance_db:.2f})" + (f", SES {lines}" if lines else "") + ")"
        )


def _db20(a: float, b: float) -> float:
    tiny = np.finfo(float).tiny
    return float(20.0 * np.log10(max(a, tiny) / max(b, tiny)))


def resample_to(x: ArrayLike, fs: float, fs_target: float) -> NDArray[np.float64]:
    """``x`` sampled at ``fs`` brought to ``fs_target`` by polyphase filtering.

    Parameters
    ----------
    x : array_like, shape (N,)
        Signal [any unit].
    fs, fs_target : float
        Its sampling rate and the one wanted [Hz].

    Returns
    -------
    ndarray
        The signal at ``fs_target`` (``x`` itself when the rates are equal) [unit].

    Notes
    -----
    ``scipy.signal.resample_poly`` with the ratio ``fs_target / fs`` as a fraction up/down
    (exact for rates in whole or binary-fraction hertz, otherwise the nearest fraction with
    factors up to 10,000, within 1e-8); its anti-aliasing filter is a Kaiser-windowed sinc
    (beta 5) cut at the lower Nyquist frequency, flat within 0.02 dB below 0.8 of it.
    """
    from scipy.signal import resample_poly

    sig = signal(x)
    fs, fs_target = sampling_rate(fs), sampling_rate(fs_target, "fs_target")
    if fs == fs_target:
        return sig
    ratio = Fraction(fs_target) / Fraction(fs)
    if max(ratio.numerator, ratio.denominator) > _RESAMPLE_MAX_FACTOR:
        ratio = ratio.limit_denominator(_RESAMPLE_MAX_FACTOR)
        if abs(float(ratio) * fs / fs_target - 1.0) > 1e-8:
            raise InvalidArgumentError(
                f"fs_target / fs = {fs_target:g} / {fs:g} Hz has no fraction with factors up to "
                f"{_RESAMPLE_MAX_FACTOR} within 1e-8; resample one record beforehand"
            )
    return np.asarray(resample_poly(sig, ratio.numerator, ratio.denominator), dtype=np.float64)


def octave_band_edges_hz(top_hz: float) -> NDArray[np.float64]:
    """Edges of the octave bands below ``top_hz``: centres 1000 x 2^k Hz from 31.25 Hz.

    Parameters
    ----------
    top_hz : float
        Upper end; the band that holds it is cut there [Hz].

    Returns
    -------
    ndarray, shape (B + 1,)
        Band edges, centre / sqrt(2) to centre x sqrt(2) [Hz].
    """
    k0 = round(math.log2(_LOWEST_OCTAVE_CENTRE_HZ / _OCTAVE_REFERENCE_HZ))
    edges = [_OCTAVE_REFERENCE_HZ * 2.0 ** (k0 - 0.5)]
    k = k0
    while edges[-1] < top_hz:
        edges.append(min(_OCTAVE_REFERENCE_HZ * 2.0 ** (k + 0.5), top_hz))
        k += 1
    return np.asarray(edges)


def _band_power(psd: WelchSpectrum, edges: NDArray[np.float64]) -> NDArray[np.float64]:
    """Power of each band [lo, hi) of a PSD, the sum of its bins times the bin width [unit^2]."""
    f = psd.frequencies_hz
    df = psd.fs_hz / psd.nperseg
    out = np.empty(edges.size - 1)
    for i, (lo, hi) in enumerate(itertools.pairwise(edges)):
        out[i] = float(np.sum(psd.psd[(f >= lo) & (f < hi)])) * df
    return out


def _prominence(ses: EnvelopeSpectrum, f_hz: float, shaft_hz: float) -> tuple[float, float]:
    """(frequency [Hz], prominence [dB]) of the highest SES bin within +-SLIP of ``f_hz``.

    The floor is the median magnitude of the bins within +-max(shaft/2, 25 bins) of
    ``f_hz`` outside the search window and above the first three bins (DC and its leakage).
    """
    f, mag, res = ses.frequencies_hz, ses.magnitude, ses.resolution_hz
    half = max(SLIP * f_hz, 1.5 * res)
    near = np.abs(f - f_hz) <= half
    if not near.any():
        return math.nan, math.nan
    i = int(np.flatnonzero(near)[np.argmax(mag[near])])
    reach = max(0.5 * shaft_hz, 25.0 * res)
    around = (np.abs(f - f_hz) <= reach) & ~near
    around[:3] = False
    floor = float(np.median(mag[around])) if around.any() else math.nan
    if not (floor > 0.0):
        return float(f[i]), math.nan
    return float(f[i]), float(20.0 * np.log10(max(mag[i], np.finfo(float).tiny) / floor))


def _family_of(label: str) -> str:
    """``BPFO``, ``2xBPFI``, ``2xBSF``, ``FTF`` -> ``outer``, ``inner``, ``ball``, ``cage``."""
    base = label.split("x")[-1]
    return {"BPFO": "outer", "BPFI": "inner", "BSF": "ball", "FTF": "cage"}[base]


def _family_lines(freqs: BearingFrequencies) -> list[tuple[str, str, float]]:
    """(family, label, frequency [Hz]) of the lines a fault family puts in an SES.

    Harmonics 1-5 of FTF, BPFO and BPFI, 1-10 of BSF; the cage sidebands (+-1-3 FTF) of
    2, 4 and 6 BSF; the shaft sidebands (+-1-2 shaft) of BPFI 1-3.
    """

    def name(h: int, symbol: str) -> str:
        return symbol if h == 1 else f"{h}x{symbol}"

    out = [("cage", name(h, "FTF"), h * freqs.ftf_hz) for h in range(1, 6)]
    out += [("ball", name(h, "BSF"), h * freqs.bsf_hz) for h in range(1, 11)]
    out += [("outer", name(h, "BPFO"), h * freqs.bpfo_hz) for h in range(1, 6)]
    out += [("inner", name(h, "BPFI"), h * freqs.bpfi_hz) for h in range(1, 6)]
    for h in (2, 4, 6):
        for k in (1, 2, 3):
            for sign in (-1, 1):
                label = f"{name(h, 'BSF')}{'+' if sign > 0 else '-'}{name(k, 'FTF')}"
                out.append(("ball", label, h * freqs.bsf_hz + sign * k * freqs.ftf_hz))
    for h in (1, 2, 3):
        for k in (1, 2):
            for sign in (-1, 1):
                label = f"{name(h, 'BPFI')}{'+' if sign > 0 else '-'}{name(k, 'shaft')}"
                out.append(("inner", label, h * freqs.bpfi_hz + sign * k * freqs.shaft_hz))
    return out


def _shared_lines(
    label: str, f_hz: float, freqs: BearingFrequencies, half_hz: float
) -> tuple[str, ...]:
    """Lines of the other fault families (:func:`_family_lines`) within ``half_hz`` of
    ``f_hz``."""
    own = _family_of(label)
    return tuple(
        lab for fam, lab, f in _family_lines(freqs) if fam != own and abs(f - f_hz) <= half_hz
    )


def _line_table(freqs: BearingFrequencies) -> list[tuple[str, float]]:
    return [
        ("shaft", freqs.shaft_hz),
        ("2x shaft", 2.0 * freqs.shaft_hz),
        ("FTF", freqs.ftf_hz),
        ("BSF", freqs.bsf_hz),
        ("2xBSF", freqs.two_bsf_hz),
        ("BPFO", freqs.bpfo_hz),
        ("2xBPFO", 2.0 * freqs.bpfo_hz),
        ("BPFI", freqs.bpfi_hz),
        ("2xBPFI", 2.0 * freqs.bpfi_hz),
    ]


def _default_nperseg(fs: float) -> int:
    """The power of two nearest to fs / 5 Hz: about 5 Hz resolution at any rate [samples]."""
    return int(2 ** round(math.log2(fs / 5.0)))


def _side(
    label: str, x: NDArray[np.float64], fs_original: float, fs: float, nperseg: int, band: Any
) -> RecordSpectra:
    from gearsim.diagnostics.indicators import excess_kurtosis

    ac = x - x.mean()
    return RecordSpectra(
        label,
        fs_original,
        fs_original != fs,
        int(x.size),
        float(np.sqrt(np.mean(ac * ac))),
        float(excess_kurtosis(x)),
        welch_spectrum(x, fs, nperseg),
        squared_envelope_spectrum(x, fs, band),
    )


def compare_recordings(
    simulated: ArrayLike,
    measured: ArrayLike,
    fs_simulated: float,
    fs_measured: float,
    *,
    frequencies: BearingFrequencies | None = None,
    band_hz: tuple[float, float] | None = None,
    nperseg: int | None = None,
    equal_length: bool = True,
    unit: str = "m/s^2",
    labels: tuple[str, str] = ("simulated", "measured"),
) -> ComparisonResult:
    """PSDs and squared envelope spectra of a simulated and a measured record, compared.

    Parameters
    ----------
    simulated, measured : array_like, shape (N,)
        The two signals, in the same unit (``unit``) [unit].
    fs_simulated, fs_measured : float
        Their sampling rates [Hz].
    frequencies : BearingFrequencies, optional
        Fault frequencies of the bearing (at the measured shaft speed); without them no line
        prominence is computed.
    band_hz : (float, float), optional
        Band both squared envelope spectra demodulate, within (0, fs/2] of the common rate
        [Hz]; default the whole band.
    nperseg : int, optional
        Welch segment length at the common rate [samples]; default the power of two nearest
        to fs / 5 Hz (2048 at 12 kHz).
    equal_length : bool
        Cut both records to the shorter one's duration (from their start), so that both
        spectra average as many segments and the SES lines of both have the same resolution
        and noise floor.
    unit : str
        Unit of both signals, for the result and its plots.
    labels : (str, str)
        Names of the two records.

    Returns
    -------
    ComparisonResult

    Raises
    ------
    InvalidArgumentError
        A signal that is not real, finite and 1-D, or shorter than :data:`MIN_SAMPLES` at
        the common rate; a rate out of range; a band outside (0, fs/2]; ``nperseg`` < 16.

    Notes
    -----
    The common rate is the slower record's; the faster one is resampled
    (:func:`resample_to`). Welch: Hann window, 50 % overlap, one-sided density. SES: the
    squared magnitude of the band's analytic envelope, its mean removed, Hann-windowed
    (:func:`gearsim.diagnostics.envelope.squared_envelope_spectrum`).

    With L(f) = 10 log10(PSD_sim(f) / PSD_meas(f)) over the bins of
    (0, :data:`DISTANCE_TOP_FRACTION` fs/2]: log-spectral distance sqrt(mean L^2), level
    offset mean L, shape distance std L. Octave bands: the PSD summed over [lo, hi) of each
    band, the ratio in dB. Line prominence: the highest SES bin within +-2 % of the line over
    the median of the bins within +-max(shaft/2, 25 bins) around it, 20 log10 [dB].
    """
    fs_a = sampling_rate(fs_simulated, "fs_simulated")
    fs_b = sampling_rate(fs_measured, "fs_measured")
    a = signal(simulated, labels[0], refuse_constant=True)
    b = signal(measured, labels[1], refuse_constant=True)
    fs = min(fs_a, fs_b)
    a = resample_to(a, fs_a, fs)
    b = resample_to(b, fs_b, fs)
    if equal_length:
        n = min(a.size, b.size)
        a, b = a[:n], b[:n]
    for name, x in zip(labels, (a, b), strict=True):
        if x.size < MIN_SAMPLES:
            raise InvalidArgumentError(
                f"{name} has {x.size} samples at the common rate {fs:g} Hz; need at least "
                f"{MIN_SAMPLES} ({MIN_SAMPLES / fs:.3g} s)"
            )
    if band_hz is not None:
        lo, hi = (float(v) for v in band_hz)
        if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo < hi <= 0.5 * fs):
            raise InvalidArgumentError(
                f"band_hz must satisfy 0 <= low < high <= {0.5 * fs:g} Hz (half the common "
                f"sampling rate {fs:g} Hz), got {lo:g} {hi:g}"
            )
        band: tuple[float, float] | None = (lo, hi)
    else:
        band = None
    if nperseg is None:
        nperseg = _default_nperseg(fs)
    if isinstance(nperseg, bool) or int(nperseg) != nperseg or nperseg < 16:
        raise InvalidArgumentError(f"nperseg must be a whole number >= 16, got {nperseg!r}")
    seg = int(min(nperseg, a.size, b.size))
    sa = _side(labels[0], a, fs_a, fs, seg, band)
    sb = _side(labels[1], b, fs_b, fs, seg, band)

    f = sa.psd.frequencies_hz
    top = DISTANCE_TOP_FRACTION * 0.5 * fs
    keep = (f > 0.0) & (f <= top)
    tiny = np.finfo(float).tiny
    log_ratio = 10.0 * np.log10(
        np.maximum(sa.psd.psd[keep], tiny) / np.maximum(sb.psd.psd[keep], tiny)
    )
    edges = octave_band_edges_hz(top)
    octave = 10.0 * np.log10(
        np.maximum(_band_power(sa.psd, edges), tiny) / np.maximum(_band_power(sb.psd, edges), tiny)
    )
    lines: list[LineProminence] = []
    if frequencies is not None:
        top_ses = min(sa.ses.frequencies_hz[-1], sb.ses.frequencies_hz[-1])
        for label, f0 in _line_table(frequencies):
            if not (0.0 < f0 * (1.0 + SLIP) < top_ses):
                continue
            fa, pa = _prominence(sa.ses, f0, frequencies.shaft_hz)
            fb, pb = _prominence(sb.ses, f0, frequencies.shaft_hz)
            res = max(sa.ses.resolution_hz, sb.ses.resolution_hz)
            shared: tuple[str, ...] = ()
            if label not in ("shaft", "2x shaft"):
                shared = _shared_lines(label, f0, frequencies, max(SLIP * f0, 1.5 * res))
            lines.append(LineProminence(label, float(f0), fa, pa, fb, pb, shared))
    return ComparisonResult(
        simulated=sa,
        measured=sb,
        fs_hz=fs,
        unit=unit,
        band_hz=sa.ses.band_hz,
        frequencies=frequencies,
        octave_edges_hz=edges,
        octave_ratio_db=octave,
        distance_range_hz=(float(f[keep][0]), float(f[keep][-1])),
        log_spectral_distance_db=float(np.sqrt(np.mean(log_ratio**2))),
        level_offset_db=float(np.mean(log_ratio)),
        shape_distance_db=float(np.std(log_ratio)),
        lines=tuple(lines),
    )
