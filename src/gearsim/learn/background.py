"""A measured healthy background under the simulated records (an option of a training spec).

The structure between a bearing and its accelerometer is linear (the model's only
nonlinearities are the contacts themselves, Sawalhi & Randall 2008, Sec. 2), so the
vibration of a faulty machine is the sum of the response to the fault's excitation and the
response to every other source of the healthy machine: its electrical and shaft lines, its
air and sliding forces, the sensor and its cable (superposition). The model renders the
first and little of the second (docs/compare.md: a simulated healthy record is 40 dB below
CWRU's). Adding a segment of a measured healthy recording of the same machine, from the
same accelerometer, supplies that second part as it was measured. Its level against the
simulated response is not known (the model's absolute level is not calibrated), so the
ratio of their RMS values is drawn per case over a range, as the noise's SNR is.

What it costs: the healthy recording is then part of the training data, so a test on that
same recording is no longer independent (``benchmarks/sim_to_real.py`` reports both ways).
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gearsim.config import ConfigError

__all__ = ["BackgroundSpec", "background_from_dict", "load_background", "mix_background"]

_KEYS = {"file", "fs_hz", "channels", "ratio_db"}
_RATIO_RANGE_DB = (-40.0, 40.0)


@dataclass(frozen=True)
class BackgroundSpec:
    """Where the measured background comes from and how loud it is put under a record.

    Attributes
    ----------
    file : Path
        The healthy recording (any format ``gearsim.io.read_recording`` reads).
    fs_hz : float or None
        Its sampling rate [Hz], where the file does not say (CWRU's .mat files).
    channels : dict of int to str
        The recording's channel for the accelerometer of each bearing number, e.g.
        ``{1: "DE", 2: "FE"}`` on the ``cwru`` machine.
    ratio_db : (float, float)
        Range of 20 log10(RMS of the simulated record / RMS of the background segment)
        [dB], drawn uniformly per case.
    """

    file: Path
    fs_hz: float | None
    channels: dict[int, str]
    ratio_db: tuple[float, float]

    def to_dict(self) -> dict[str, Any]:
        """The spec as JSON-able data, with the file's SHA-256 (for the model file)."""
        digest = hashlib.sha256(self.file.read_bytes()).hexdigest() if self.file.is_file() else ""
        return {
            "file": self.file.name,
            "sha256": digest,
            "fs_hz": self.fs_hz,
            "channels": {str(k): v for k, v in sorted(self.channels.items())},
            "ratio_db": list(self.ratio_db),
        }


def background_from_dict(raw: Any, base_dir: Path) -> BackgroundSpec:
    """Validate ``[model.background]``; a relative ``file`` is relative to ``base_dir``.

    Raises
    ------
    ConfigError
        One line naming the offending key and its allowed values.
    """
    if not isinstance(raw, Mapping):
        raise ConfigError("model.background: must be a table (file, channels, ratio_db)")
    for key in raw:
        if key not in _KEYS:
            raise ConfigError(
                f"model.background.{key}: unknown key (allowed: {', '.join(sorted(_KEYS))})"
            )
    file = raw.get("file")
    if not isinstance(file, str) or not file:
        raise ConfigError("model.background.file: must be the path of a healthy recording")
    path = Path(file) if Path(file).is_absolute() else base_dir / file
    if not path.is_file():
        raise ConfigError(f"model.background.file: no such file {str(path)!r}")
    fs = raw.get("fs_hz")
    if fs is not None and (not isinstance(fs, int | float) or isinstance(fs, bool) or fs <= 0):
        raise ConfigError(f"model.background.fs_hz: must be a rate > 0 [Hz], got {fs!r}")
    channels_raw = raw.get("channels")
    if not isinstance(channels_raw, Mapping) or not channels_raw:
        raise ConfigError(
            'model.background.channels: must map bearing numbers to channels, e.g. {1 = "DE"}'
        )
    channels: dict[int, str] = {}
    for key, value in channels_raw.items():
        if not str(key).isdigit() or not isinstance(value, str):
            raise ConfigError(
                f"model.background.channels: keys are bearing numbers, values channel names; "
                f"got {key!r} = {value!r}"
            )
        channels[int(key)] = value
    ratio = raw.get("ratio_db")
    lo, hi = _RATIO_RANGE_DB
    if (
        not isinstance(ratio, list)
        or len(ratio) != 2
        or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in ratio)
        or not lo <= ratio[0] <= ratio[1] <= hi
    ):
        raise ConfigError(
            f"model.background.ratio_db: must be [low, high] with {lo:g} <= low <= high <= "
            f"{hi:g} [dB], got {ratio!r}"
        )
    return BackgroundSpec(
        file=path,
        fs_hz=None if fs is None else float(fs),
        channels=channels,
        ratio_db=(float(ratio[0]), float(ratio[1])),
    )


def load_background(spec: BackgroundSpec, fs_hz: float) -> dict[int, NDArray[np.float64]]:
    """Each bearing's background channel, resampled to ``fs_hz`` [the file's unit]."""
    from gearsim.diagnostics.comparison import resample_to
    from gearsim.io.recordings import read_recording

    out = {}
    for number, channel in spec.channels.items():
        rec = read_recording(spec.file, channel=channel, fs=spec.fs_hz)
        if rec.fs_hz is None:
            raise ConfigError(
                f"model.background.fs_hz: {spec.file.name} does not state its rate; give it"
            )
        x = resample_to(rec.signal, rec.fs_hz, fs_hz)
        out[number] = x - x.mean()
    return out


def mix_background(
    signal: NDArray[np.float64],
    background: NDArray[np.float64],
    ratio_db: tuple[float, float],
    rng: np.random.Generator,
) -> NDArray[np.float64]:
    """``signal`` plus a random segment of ``background`` at a random level.

    Parameters
    ----------
    signal : ndarray
        A simulated record.
    background : ndarray
        The healthy recording at the record's rate; as long as the record or longer (else it
        is repeated, end to start).
    ratio_db : (float, float)
        Range of 20 log10(RMS(signal) / RMS(segment)) [dB], drawn uniformly.
    rng : numpy.random.Generator
        Draws the segment's start and the ratio.

    Returns
    -------
    ndarray
        The sum; ``signal`` unchanged where either RMS is zero.
    """
    n = signal.size
    # Any start in the background leaves at least n samples after it.
    source = np.tile(background, math.ceil(n / background.size) + 1)
    start = int(rng.integers(0, background.size))
    segment = source[start : start + n]
    ratio = float(rng.uniform(*ratio_db))
    rms_signal = float(np.sqrt(np.mean((signal - signal.mean()) ** 2)))
    rms_segment = float(np.sqrt(np.mean(segment**2)))
    if rms_signal == 0.0 or rms_segment == 0.0:
        return signal
    return signal + segment * (rms_signal / rms_segment) * 10.0 ** (-ratio / 20.0)
