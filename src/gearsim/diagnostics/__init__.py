"""Bearing and gear diagnostics: arrays and a sampling rate in, small frozen results out.

Nothing here depends on the simulator; every function works on measured recordings as well.
Submodules are imported on first use, so ``from gearsim.diagnostics import bearing_frequencies``
stays cheap.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

_LAZY: dict[str, str] = {
    "BEARING_PRESETS": "fault_frequencies",
    "BearingFrequencies": "fault_frequencies",
    "BearingGeometry": "fault_frequencies",
    "BearingOrders": "fault_frequencies",
    "GearMeshFrequencies": "fault_frequencies",
    "bearing_frequencies": "fault_frequencies",
    "bearing_preset": "fault_frequencies",
    "gear_mesh_frequencies": "fault_frequencies",
    "KurtogramResult": "kurtogram",
    "fast_kurtogram": "kurtogram",
    "kurtogram_band_envelope": "kurtogram",
    "max_kurtogram_level": "kurtogram",
    "SpectralKurtosis": "spectra",
    "SpectrumComparison": "spectra",
    "WelchSpectrum": "spectra",
    "compare_spectra": "spectra",
    "spectral_kurtosis": "spectra",
    "welch_spectrum": "spectra",
    "ARWhitening": "whitening",
    "ar_coefficients": "whitening",
    "ar_whiten": "whitening",
    "cepstral_whiten": "whitening",
    "remove_discrete_lines": "whitening",
    "TimeIndicators": "indicators",
    "excess_kurtosis": "indicators",
    "time_indicators": "indicators",
    "EnvelopeSpectrum": "envelope",
    "band_envelope": "envelope",
    "squared_envelope_spectrum": "envelope",
    "squared_envelope_spectrum_of_envelope": "envelope",
    "FAMILIES": "families",
    "FAULT_FAMILIES": "families",
    "FaultFamily": "families",
    "VERDICTS": "evidence",
    "CandidateEvidence": "evidence",
    "Decision": "decision",
    "decide": "decision",
    "SpeedEstimate": "speed",
    "estimate_shaft_speed": "speed",
    "resolve_shaft_speed": "speed",
    "benchmark_method": "benchmark",
    "improved_envelope_spectrum": "cyclic",
    "BearingVerdict": "evidence",
    "FamilyEvidence": "evidence",
    "LineEvidence": "evidence",
    "bearing_verdict": "verdict",
    "score_envelope_spectrum": "scoring",
    "significance_threshold_db": "significance",
    "line_tail_probability": "significance",
    "BlockVerdicts": "long_record",
    "block_starts": "long_record",
    "block_verdicts": "long_record",
    "fuse_block_verdicts": "long_record",
    "majority_false_alarm_bound": "long_record",
    "MEDResult": "deconvolution",
    "OMEDAResult": "deconvolution",
    "med": "deconvolution",
    "omeda": "deconvolution",
    "OrderSpectrum": "order_tracking",
    "TimeSynchronousAverage": "order_tracking",
    "order_track": "order_tracking",
    "tacho_pulse_times": "order_tracking",
    "time_synchronous_average": "order_tracking",
    "ComparisonResult": "comparison",
    "LineProminence": "comparison",
    "RecordSpectra": "comparison",
    "compare_recordings": "comparison",
    "resample_to": "comparison",
    "DoubleImpulse": "impulses",
    "double_impulse_spacing": "impulses",
    "impulse_spacing_s": "impulses",
    "spall_size_m": "impulses",
}

__all__ = sorted(_LAZY)


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(import_module(f"gearsim.diagnostics.{_LAZY[name]}"), name)
    raise AttributeError(f"module 'gearsim.diagnostics' has no attribute {name!r}")


def __dir__() -> list[str]:
    return __all__
