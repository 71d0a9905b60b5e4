"""The accelerometer's mounting: the sensor on a compliant mount reads its own acceleration.

An accelerometer held by a magnetic base (or a probe, a thin adhesive layer) is a mass on the
contact stiffness of its mount: a single-degree-of-freedom system excited at its base by the
surface's acceleration. Its own acceleration, which it reads, follows the surface's through the
base-excitation transmissibility (Rao, *Mechanical Vibrations*, Sec. 3.6.2)

    T(s) = (2 zeta w_m s + w_m^2) / (s^2 + 2 zeta w_m s + w_m^2),

unity well below the mounted resonance w_m, about 1 / (2 zeta) at it, and falling 20 dB per
decade above. The mounted resonance is what the mounting method sets: stud mounting puts it
well above the band of interest, a magnetic base at a few kilohertz, lower on a curved surface
(Serridge & Licht, *Piezoelectric Accelerometers and Vibration Preamplifiers*, Bruel & Kjaer
1987, Ch. 4; the usable range of a magnet-mounted sensor ends near 5 kHz, Power-MI, "Sensor
mounting techniques", Table 3.2). The CWRU rig's accelerometers were held by magnetic bases
(Case Western Reserve University Bearing Data Center, "Apparatus & Procedures").

``T`` is discretised by the bilinear transform prewarped at w_m, so the resonance lies where it
is set, and applied causally from the steady state of the first sample.

References
----------
S.S. Rao, Mechanical Vibrations, 5th ed., Prentice Hall, 2011, Sec. 3.6.2.
M. Serridge, T.R. Licht, Piezoelectric Accelerometers and Vibration Preamplifiers, Bruel &
Kjaer, 1987.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["DEFAULT_MOUNTING_DAMPING_RATIO", "mounted_acceleration", "mounting_filter"]

DEFAULT_MOUNTING_DAMPING_RATIO = 0.05
"""Damping ratio of a mount when none is given [-]: a magnetic base's resonance amplifies by
about 20 dB (1 / (2 zeta) = 10), the middle of the +10 to +30 dB of the mounting curves."""


def mounting_filter(
    resonance_hz: float, damping_ratio: float, fs_hz: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Digital (b, a) of the base-excitation transmissibility T(s) at ``fs_hz``.

    Parameters
    ----------
    resonance_hz : float
        Mounted resonance f_m, below fs / 2 [Hz].
    damping_ratio : float
        zeta of the mount, in (0, 1] [-].
    fs_hz : float
        Sampling frequency [Hz].

    Returns
    -------
    b, a : ndarray
        Numerator and denominator for :func:`scipy.signal.lfilter`.

    Examples
    --------
    Unit gain at low frequency, about 1 / (2 zeta) at the resonance:

    >>> from scipy.signal import freqz
    >>> b, a = mounting_filter(3000.0, 0.05, 48000.0)
    >>> _, h = freqz(b, a, worN=[10.0, 3000.0], fs=48000.0)
    >>> [round(float(abs(x)), 2) for x in h]
    [1.0, 10.05]
    """
    from scipy.signal import bilinear

    if not 0.0 < resonance_hz < 0.5 * fs_hz:
        raise ValueError(f"resonance_hz: must be in (0, {0.5 * fs_hz:g}) Hz, got {resonance_hz:g}")
    if not 0.0 < damping_ratio <= 1.0:
        raise ValueError(f"damping_ratio: must be in (0, 1], got {damping_ratio:g}")
    # Prewarped: the analogue resonance that the bilinear map sends to resonance_hz.
    w = 2.0 * fs_hz * math.tan(math.pi * resonance_hz / fs_hz)
    b, a = bilinear([2.0 * damping_ratio * w, w * w], [1.0, 2.0 * damping_ratio * w, w * w], fs_hz)
    return np.asarray(b, dtype=float), np.asarray(a, dtype=float)


def mounted_acceleration(
    surface: NDArray[np.float64], resonance_hz: float, damping_ratio: float, fs_hz: float
) -> NDArray[np.float64]:
    """What a mounted accelerometer reads of the surface acceleration ``surface``.

    Parameters
    ----------
    surface : ndarray (n,) or (n, k)
        The surface acceleration, time along axis 0 [m/s^2].
    resonance_hz, damping_ratio, fs_hz : float
        As in :func:`mounting_filter`.

    Returns
    -------
    ndarray
        The sensor's acceleration, same shape [m/s^2]; causal, starting from the steady state
        of the first sample (no start-up transient).
    """
    from scipy.signal import lfilter, lfilter_zi

    b, a = mounting_filter(resonance_hz, damping_ratio, fs_hz)
    x = np.asarray(surface, dtype=float)
    zi = lfilter_zi(b, a)
    zi = zi.reshape((-1,) + (1,) * (x.ndim - 1)) * x[:1]
    y, _ = lfilter(b, a, x, axis=0, zi=zi)
    return np.ascontiguousarray(y)
