"""A dataset stores the accelerometers of a several-sensor run by their names.

The channels of one solve must be the ones ``simulate`` gives for the case's configuration,
bit for bit (float64 storage), and a name that no case's sensors carry is refused before any
case runs, in one line that names the field.
"""

from __future__ import annotations

import numpy as np
import pytest

from gearsim import simulate
from gearsim.config import ConfigError
from gearsim.dataset import generate, load, load_spec
from gearsim.dataset.plan import plan_cases

SPEC = """
[dataset]
seed = 3
preset = "cwru"
duration_s = 0.05
channels = ["acceleration", "DE", "FE"]

[base]
solver.settle_s = 0.01
sensors = ["DE", "FE"]

[[classes]]
fault = "outer"
count = 2
sweep."fault.bearing" = {choices = [1, 2]}

[[classes]]
fault = "none"
count = 1
"""


def test_named_accelerometers_are_stored_as_simulate_gives_them(tmp_path):
    path = tmp_path / "spec.toml"
    path.write_text(SPEC)
    out = tmp_path / "ds"
    generate(path, out, workers=1)
    data = load(out)
    assert list(data.channels) == ["acceleration", "DE", "FE"]
    for case in plan_cases(load_spec(path)):
        signal = simulate(case.config)
        assert signal.channel_names == ("DE", "FE")
        for q, name in enumerate(signal.channel_names):
            np.testing.assert_array_equal(
                data.signal(case.index, name), signal.channel_acceleration[:, q]
            )
        # The primary channel is the first accelerometer's, noise and all.
        np.testing.assert_array_equal(data.signal(case.index), signal.acceleration)


def test_a_channel_no_sensor_carries_is_refused_before_any_case_runs(tmp_path):
    path = tmp_path / "spec.toml"
    path.write_text(SPEC.replace('sensors = ["DE", "FE"]', 'sensors = ["DE"]'))
    with pytest.raises(ConfigError, match=r"dataset\.channels: 'FE' is no accelerometer"):
        plan_cases(load_spec(path))


def test_a_channel_that_is_no_name_is_refused(tmp_path):
    path = tmp_path / "spec.toml"
    path.write_text(SPEC.replace('"DE", "FE"]\n\n[base]', '"DE", "F E"]\n\n[base]'))
    with pytest.raises(ConfigError, match=r"channels: 'F E' is neither"):
        load_spec(path)
