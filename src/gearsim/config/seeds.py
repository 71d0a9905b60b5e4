"""The random streams of one simulation, all drawn from its ``seed``.

Each random term has a stream of its own, the ``stream``-th child of
``numpy.random.SeedSequence(seed)``, so that switching one term on or off (or changing how many
numbers it draws) leaves the others unchanged.
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np

__all__ = ["SeedStream", "channel_noise_rng", "stream_rng"]


class SeedStream(IntEnum):
    """Which random term a stream feeds."""

    SLIP = 0
    """Ball slip (Eqs. 14-15)."""
    TRANSMISSION_ERROR = 1
    """The random term of the transmission error (Eq. 29)."""
    NOISE = 2
    """Measurement noise."""
    ROUGHNESS = 3
    """The profile of a rough race."""
    BALL_TRACK = 4
    """Which passes of a ball spall on a wandering spin axis meet the races."""


def stream_rng(seed: int, stream: SeedStream) -> np.random.Generator:
    """Generator of one random term: the child ``stream`` of ``SeedSequence(seed)``."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(int(stream),)))


def channel_noise_rng(seed: int, channel: int) -> np.random.Generator:
    """Generator of the measurement noise of accelerometer ``channel`` (0-based).

    Channel 0 draws the ``NOISE`` stream itself, so the first channel of a run with several
    accelerometers has the noise of a run with that one alone; channel k > 0 draws the
    child ``(NOISE, k)`` of ``SeedSequence(seed)``, independent of the others.
    """
    if channel == 0:
        return stream_rng(seed, SeedStream.NOISE)
    key = (int(SeedStream.NOISE), int(channel))
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=key))
