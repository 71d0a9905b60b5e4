"""A tiny training spec shared by the training and CLI tests."""

from __future__ import annotations

import pytest

TINY_SPEC = """
[dataset]
seed = 5
preset = "unsw"
duration_s = 0.5
float32 = true
channels = ["acceleration"]

[base]
solver.settle_s = 0.02
sensor.bearing = 2
bearings.2.preset = "skf6205"

[sweep]
operating.output_speed_hz = {min = 25.0, max = 32.0}
noise.snr_db = {min = 10.0, max = 20.0}
fault.bearing = [2]

[[classes]]
fault = "none"
count = 2
[[classes]]
fault = "inner"
count = 2
[[classes]]
fault = "outer"
count = 2
[[classes]]
fault = "ball"
count = 2

[model]
feature_fs_hz = [48000.0, 12000.0]
regularisation_c = 1.0
[model.features]
block_s = 0.25
max_duration_s = 0.5
"""


@pytest.fixture
def tiny_spec(tmp_path):
    path = tmp_path / "tiny.toml"
    path.write_text(TINY_SPEC)
    return path
