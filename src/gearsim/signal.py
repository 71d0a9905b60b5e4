"""The result of a simulation: the casing acceleration, the tacho and what produced them."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from gearsim.config.models import SimulationConfig

__all__ = ["Signal"]


@dataclass(frozen=True, eq=False)
class Signal:
    """A simulated measurement.

    Attributes
    ----------
    acceleration : ndarray (n,)
        Casing acceleration with measurement noise [m/s^2].
    clean_acceleration : ndarray (n,)
        The same without noise [m/s^2].
    time : ndarray (n,)
        Sample times from 0 [s].
    tacho : ndarray (n,)
        Once-per-revolution tacho of the output shaft, 0 / 5 V pulses [V].
    tacho_times_s : ndarray
        Rising edges of the tacho [s].
    fs : float
        Sampling frequency [Hz].
    config : SimulationConfig
        The configuration that produced the signal.
    metadata : dict
        Seed, package version, config hash, achieved SNR [dB], characteristic frequencies of
        the sensor's bearing [Hz], sensor DOF, wall time [s].
    states : ndarray (n, 68) or None
        With ``sensor.record_states``: every DOF's displacement then velocity at each
        sample [m, rad, m/s, rad/s]; names in ``dof_names``.
    dof_names : tuple of str
    channel_acceleration : ndarray (n, n_channels) or None
        Every accelerometer's signal with its own measurement noise, in the order of
        ``config.channels`` [m/s^2]; column 0 is ``acceleration``.
    channel_clean_acceleration : ndarray (n, n_channels) or None
        The same without noise [m/s^2].
    """

    acceleration: np.ndarray
    clean_acceleration: np.ndarray
    time: np.ndarray
    tacho: np.ndarray
    tacho_times_s: np.ndarray
    fs: float
    config: SimulationConfig
    metadata: dict[str, Any] = field(default_factory=dict)
    states: np.ndarray | None = None
    dof_names: tuple[str, ...] = ()
    channel_acceleration: np.ndarray | None = None
    channel_clean_acceleration: np.ndarray | None = None

    @property
    def channel_names(self) -> tuple[str, ...]:
        """Name of each accelerometer channel (``config.channels``)."""
        return tuple(c.channel_name for c in self.config.channels)

    @property
    def channel_bearings(self) -> tuple[int, ...]:
        """Bearing 1..4 under each accelerometer channel."""
        return tuple(c.bearing for c in self.config.channels)

    @property
    def duration_s(self) -> float:
        """Length of the record [s]."""
        return self.acceleration.shape[0] / self.fs

    def __repr__(self) -> str:
        what = self.config.fault.description
        snr = self.metadata.get("achieved_snr_db")
        noise = "no noise" if snr is None or not np.isfinite(snr) else f"SNR {snr:.1f} dB"
        return (
            f"Signal({self.acceleration.shape[0]} samples at {self.fs:g} Hz = "
            f"{self.duration_s:.3f} s, {what}, {noise}, seed {self.config.seed})"
        )
