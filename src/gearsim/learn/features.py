"""Features of a vibration record that carry over from one machine and speed to another.

Each record becomes a fixed-length vector: the prominence of the lines that each bearing
fault puts into the squared envelope spectrum (SES), read at the multiples (orders) of that
bearing's own fault frequencies, plus a few scalar indicators. Nothing in it is in hertz or
in the signal's unit, so a classifier fitted on one rig can be applied to another.

The chain, for one record ``x`` at ``fs`` with the bearing's frequencies at the shaft speed:

1. the first ``max_duration_s`` seconds, mean removed;
2. AR whitening (:func:`gearsim.diagnostics.ar_whiten`, the order of largest residual
   kurtosis), which removes the discrete shaft and gear lines and flattens the resonances;
3. two demodulation bands: the fast kurtogram's best band of the residual
   (:func:`gearsim.diagnostics.fast_kurtogram`, above the searched cyclic frequencies) and
   the whole band;
4. in each band, the squared envelope's spectrum averaged over blocks of ``block_s``
   seconds (Welch, Hann window, half overlap), so that its resolution does not depend on the
   record's length;
5. at each predicted line f (harmonics of the shaft, the cage, the ball spin and twice it,
   the outer and the inner race, and the sidebands of the inner race at the shaft speed and
   of twice the ball spin at the cage speed), the prominence
   ``log(max SES in f (1 +- slip) / median SES in f +- background_orders x shaft)``;
6. per family, the mean of its first three harmonics' prominences;
7. the log of the kurtosis (plus 3) and of the crest factor of the raw record and of the AR
   residual, and of the kurtogram's largest kurtosis (plus 1).

``FeatureDefinition.rotation_families`` and ``.indicators`` leave out the shaft and cage
harmonic families (step 5; their sidebands stay) and the indicators (step 7).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gearsim.diagnostics.fault_frequencies import BearingFrequencies

__all__ = [
    "FAMILY_FUNDAMENTALS",
    "FeatureDefinition",
    "feature_names",
    "signal_features",
]

#: The line families read from the SES: name -> attribute of BearingFrequencies.
FAMILY_FUNDAMENTALS: dict[str, str] = {
    "shaft": "shaft_hz",
    "ftf": "ftf_hz",
    "bsf": "bsf_hz",
    "two_bsf": "two_bsf_hz",
    "bpfo": "bpfo_hz",
    "bpfi": "bpfi_hz",
}

#: Sidebands: family -> (attribute of the modulating frequency, harmonics they flank).
_SIDEBANDS: dict[str, str] = {"bpfi": "shaft_hz", "two_bsf": "ftf_hz"}

#: The families of the machine's rotation itself (left out with ``rotation_families=False``).
_ROTATION = ("shaft", "ftf")

_BANDS = ("kurtogram", "whole")
_SCALARS = (
    "log_kurtosis_raw",
    "log_crest_raw",
    "log_kurtosis_residual",
    "log_crest_residual",
    "log_kurtogram_max",
)


@dataclass(frozen=True)
class FeatureDefinition:
    """The parameters of the feature chain; stored in every model file.

    Attributes
    ----------
    n_harmonics : int
        Harmonics read of each family [-].
    n_sideband_harmonics : int
        Harmonics of the inner race and of twice the ball spin whose two sidebands are read
        [-].
    slip : float
        Half-width of the search window around each predicted line, as a fraction of its
        frequency [-] (random slip of the rolling elements and speed error).
    background_orders : float
        Half-width of the background window around each line, in shaft orders [-].
    block_s : float
        Block length of the averaged SES, i.e. its resolution is 1 / block_s [s].
    max_duration_s : float
        Longest stretch of a record used, from its start [s].
    ar_orders : tuple of int
        Candidate orders of the AR whitening [-].
    rotation_families : bool
        Also read the harmonics of the shaft and of the cage themselves (not only as
        sidebands); they carry the machine's own rotation content (unbalance, looseness,
        misalignment) as much as a fault's modulation.
    indicators : bool
        Append the scalar indicators (kurtosis, crest factor, kurtogram maximum).
    """

    n_harmonics: int = 5
    n_sideband_harmonics: int = 2
    slip: float = 0.015
    background_orders: float = 0.5
    block_s: float = 1.0
    max_duration_s: float = 4.0
    ar_orders: tuple[int, ...] = field(default=(10, 20, 30, 40, 60, 80, 100))
    rotation_families: bool = True
    indicators: bool = True

    def families(self) -> dict[str, str]:
        """The families whose harmonics are read: name -> attribute of BearingFrequencies."""
        if self.rotation_families:
            return dict(FAMILY_FUNDAMENTALS)
        return {k: v for k, v in FAMILY_FUNDAMENTALS.items() if k not in _ROTATION}

    def to_dict(self) -> dict[str, Any]:
        """The definition as JSON-ready values."""
        out = asdict(self)
        out["ar_orders"] = list(self.ar_orders)
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> FeatureDefinition:
        """The definition from :meth:`to_dict`'s output, checked (:meth:`check`).

        Raises
        ------
        ValueError
            An unknown field, or a value of the wrong type or out of its range (one line
            naming the field).
        """
        allowed = {f.name for f in fields(cls)}
        for key in data:
            if key not in allowed:
                raise ValueError(f"{key}: unknown field (allowed: {', '.join(sorted(allowed))})")
        values = dict(data)
        orders = values.get("ar_orders", cls.ar_orders)
        if not isinstance(orders, list | tuple) or not all(
            isinstance(o, int) and not isinstance(o, bool) for o in orders
        ):
            raise ValueError("ar_orders: must be a list of integers")
        values["ar_orders"] = tuple(orders)
        definition = cls(**values)
        definition.check()
        return definition

    def check(self) -> None:
        """Refuse a value of the wrong type or out of its range.

        Raises
        ------
        ValueError
            One line naming the field and its allowed range.
        """

        def integer(v: Any) -> bool:
            return isinstance(v, int) and not isinstance(v, bool)

        def number(v: Any) -> bool:
            return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)

        rules: dict[str, tuple[bool, str]] = {
            "n_harmonics": (
                integer(self.n_harmonics) and 1 <= self.n_harmonics <= 20,
                "an integer 1 to 20",
            ),
            "n_sideband_harmonics": (
                integer(self.n_sideband_harmonics) and 0 <= self.n_sideband_harmonics <= 10,
                "an integer 0 to 10",
            ),
            "slip": (number(self.slip) and 0.0 < self.slip <= 0.1, "in (0, 0.1]"),
            "background_orders": (
                number(self.background_orders) and 0.1 <= self.background_orders <= 5.0,
                "in [0.1, 5] shaft orders",
            ),
            "block_s": (number(self.block_s) and 0.1 <= self.block_s <= 10.0, "in [0.1, 10] s"),
            "max_duration_s": (
                number(self.max_duration_s)
                and number(self.block_s)
                and self.block_s <= self.max_duration_s <= 600.0,
                "in [block_s, 600] s",
            ),
            "ar_orders": (
                len(self.ar_orders) > 0 and all(1 <= o <= 1000 for o in self.ar_orders),
                "a non-empty list of integers 1 to 1000",
            ),
            "rotation_families": (isinstance(self.rotation_families, bool), "true or false"),
            "indicators": (isinstance(self.indicators, bool), "true or false"),
        }
        for name, (ok, allowed) in rules.items():
            if not ok:
                raise ValueError(f"{name}: must be {allowed}")


def feature_names(definition: FeatureDefinition | None = None) -> tuple[str, ...]:
    """Names of the features in the order :func:`signal_features` returns them.

    Parameters
    ----------
    definition : FeatureDefinition, optional
        Default: ``FeatureDefinition()``.

    Returns
    -------
    tuple of str
        ``<band>_<family>_h<k>`` prominences, ``<band>_<family>_h<k>_sb<-|+>`` sidebands,
        ``<band>_<family>_mean3`` family means, then the scalar indicators.
    """
    d = definition or FeatureDefinition()
    names: list[str] = []
    families = d.families()
    for band in _BANDS:
        for fam in families:
            names.extend(f"{band}_{fam}_h{k}" for k in range(1, d.n_harmonics + 1))
        for fam in _SIDEBANDS:
            for k in range(1, d.n_sideband_harmonics + 1):
                names.extend((f"{band}_{fam}_h{k}_sb-", f"{band}_{fam}_h{k}_sb+"))
        names.extend(f"{band}_{fam}_mean3" for fam in families)
    if d.indicators:
        names.extend(_SCALARS)
    return tuple(names)


def _averaged_ses(
    x: NDArray[np.float64], fs: float, band_hz: tuple[float, float] | None, block_s: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(frequencies [Hz], SES power) of a band, averaged over blocks of ``block_s``."""
    from scipy.signal import welch

    from gearsim.diagnostics.envelope import band_envelope

    env, env_fs = band_envelope(x, fs, band_hz)
    sq = np.abs(env) ** 2
    nper = min(sq.size, max(16, round(block_s * env_fs)))
    freqs, power = welch(sq - sq.mean(), fs=env_fs, window="hann", nperseg=nper, detrend=False)
    return freqs, power


def _prominence(
    freqs: NDArray[np.float64],
    power: NDArray[np.float64],
    f_hz: float,
    half_peak_hz: float,
    half_background_hz: float,
) -> float:
    """log(max power within f +- half_peak / median power within f +- half_background)."""
    df = freqs[1] - freqs[0]
    half_peak = max(half_peak_hz, 1.5 * df)
    if f_hz + half_background_hz >= freqs[-1] or f_hz - half_background_hz <= 0.0:
        return 0.0
    lo, hi = np.searchsorted(freqs, (f_hz - half_peak, f_hz + half_peak))
    blo, bhi = np.searchsorted(freqs, (f_hz - half_background_hz, f_hz + half_background_hz))
    peak = float(power[lo : max(hi, lo + 1)].max())
    background = float(np.median(power[blo:bhi]))
    tiny = 1e-30 + 1e-12 * float(power.max())
    return math.log((peak + tiny) / (background + tiny))


def _band_features(
    freqs: NDArray[np.float64],
    power: NDArray[np.float64],
    lines: BearingFrequencies,
    d: FeatureDefinition,
) -> list[float]:
    half_bg = d.background_orders * lines.shaft_hz
    out: list[float] = []
    means: list[float] = []
    for attr in d.families().values():
        f0 = float(getattr(lines, attr))
        values = [
            _prominence(freqs, power, k * f0, d.slip * k * f0, half_bg)
            for k in range(1, d.n_harmonics + 1)
        ]
        out.extend(values)
        means.append(float(np.mean(values[:3])))
    for fam, mod_attr in _SIDEBANDS.items():
        f0 = float(getattr(lines, FAMILY_FUNDAMENTALS[fam]))
        fm = float(getattr(lines, mod_attr))
        for k in range(1, d.n_sideband_harmonics + 1):
            for sign in (-1.0, 1.0):
                f = k * f0 + sign * fm
                out.append(_prominence(freqs, power, f, d.slip * f, half_bg))
    out.extend(means)
    return out


def _log_kurtosis(x: NDArray[np.float64]) -> float:
    from gearsim.diagnostics.indicators import excess_kurtosis

    return math.log(max(float(excess_kurtosis(x)) + 3.0, 1e-3))


def _log_crest(x: NDArray[np.float64]) -> float:
    rms = float(np.sqrt(np.mean(x * x)))
    return math.log(float(np.max(np.abs(x))) / rms) if rms > 0 else 0.0


def signal_features(
    x: ArrayLike,
    fs: float,
    frequencies: BearingFrequencies,
    definition: FeatureDefinition | None = None,
) -> NDArray[np.float64]:
    """The feature vector of one record.

    Parameters
    ----------
    x : array_like, shape (N,)
        Acceleration record [any unit]; at least ``definition.block_s`` long.
    fs : float
        Sampling rate [Hz].
    frequencies : BearingFrequencies
        The diagnosed bearing's fault frequencies at the record's shaft speed [Hz].
    definition : FeatureDefinition, optional
        Default: ``FeatureDefinition()``.

    Returns
    -------
    ndarray, shape (len(feature_names(definition)),)
        Dimensionless features, in the order of :func:`feature_names`.

    Raises
    ------
    ValueError
        A record shorter than one block, or not finite.
    """
    from gearsim.diagnostics.kurtogram import fast_kurtogram, max_kurtogram_level
    from gearsim.diagnostics.whitening import ar_whiten

    d = definition or FeatureDefinition()
    sig = np.asarray(x, dtype=np.float64).ravel()
    sig = sig[: round(d.max_duration_s * fs)]
    if sig.size < round(d.block_s * fs):
        raise ValueError(
            f"record: {sig.size} samples, shorter than one block of {d.block_s} s at {fs} Hz"
        )
    if not np.all(np.isfinite(sig)):
        raise ValueError("record: holds NaN or infinite samples")
    sig = sig - sig.mean()
    residual = ar_whiten(sig, orders=d.ar_orders).residual
    fastest = max(frequencies.bpfi_hz, frequencies.two_bsf_hz, frequencies.bpfo_hz)
    min_bw = min(3.0 * fastest + frequencies.shaft_hz, 0.25 * fs)
    n_levels = int(
        np.clip(math.floor(math.log2(fs / min_bw)), 1, max_kurtogram_level(residual.size))
    )
    f_low = min((d.n_harmonics + 1) * fastest, 0.25 * fs)
    kg = fast_kurtogram(residual, fs, n_levels, fmin_hz=f_low, min_bandwidth_hz=min_bw)
    half = 0.5 * kg.bandwidth_hz
    band = (max(kg.center_frequency_hz - half, 0.0), min(kg.center_frequency_hz + half, 0.5 * fs))
    values: list[float] = []
    for band_hz in (band, None):
        freqs, power = _averaged_ses(residual, fs, band_hz, d.block_s)
        values.extend(_band_features(freqs, power, frequencies, d))
    if not d.indicators:
        return np.asarray(values, dtype=np.float64)
    values.extend(
        (
            _log_kurtosis(sig),
            _log_crest(sig),
            _log_kurtosis(residual),
            _log_crest(residual),
            math.log(max(float(kg.kurtosis_max), 0.0) + 1.0),
        )
    )
    return np.asarray(values, dtype=np.float64)
