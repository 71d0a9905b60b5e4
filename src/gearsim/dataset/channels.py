"""The channels a dataset may store, shared by the spec, the storage and the workers."""

from __future__ import annotations

import re

from gearsim.config.machine import NAME_PATTERN

__all__ = ["ACCELEROMETER_NAME", "CHANNELS"]

CHANNELS: tuple[str, ...] = ("acceleration", "clean_acceleration", "tacho")
"""Signal channels a dataset may store (attributes of ``gearsim.simulate.Signal``); besides
these, the noisy signal of any accelerometer of the cases' ``sensors`` by its name."""

ACCELEROMETER_NAME = re.compile(NAME_PATTERN)
"""A channel name of ``sensors`` (``gearsim.config.models.ChannelConfig.name``)."""
