"""Accelerations of recordings in SI units: a record in g converted once, at the file's edge."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from gearsim.errors import DataFileError
from gearsim.io.recordings import Recording

__all__ = ["ACCELERATION_UNITS", "STANDARD_GRAVITY_M_S2", "acceleration_m_s2"]

STANDARD_GRAVITY_M_S2 = 9.80665
"""Standard acceleration of gravity, 1 g [m/s^2] (CGPM 1901, ISO 80000-3)."""

ACCELERATION_UNITS: dict[str, float] = {"m/s^2": 1.0, "g": STANDARD_GRAVITY_M_S2}
"""Acceleration units a recording may be in, and each one's value [m/s^2]."""


def acceleration_m_s2(
    recording: Recording, unit: str | None = None, *, option: str = "--unit"
) -> NDArray[np.float64]:
    """The recording's signal in m/s^2.

    Parameters
    ----------
    recording : Recording
        A channel read by :func:`gearsim.io.read_recording`.
    unit : str, optional
        Its unit, one of :data:`ACCELERATION_UNITS`; default the unit the file states
        (``Recording.unit``).
    option : str
        The option that gives ``unit``, for the message when neither it nor the file does.

    Returns
    -------
    ndarray
        The samples in m/s^2.

    Raises
    ------
    DataFileError
        An unknown unit, or none given and none stated by the file.
    """
    chosen = unit if unit is not None else recording.unit
    allowed = " or ".join(ACCELERATION_UNITS)
    if not chosen:
        raise DataFileError(
            f"channel {recording.channel}: the file does not state its unit; pass {option} "
            f"{allowed}"
        )
    if chosen not in ACCELERATION_UNITS:
        raise DataFileError(f"{option} must be {allowed}, got {chosen!r}")
    return np.asarray(recording.signal, dtype=np.float64) * ACCELERATION_UNITS[chosen]
