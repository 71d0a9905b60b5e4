"""The CWRU rig end to end: simulate a fault with both accelerometers, diagnose one channel."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from gearsim.cli.main import app

runner = CliRunner()

# CWRU Bearing Data Center, "Bearing information": fault frequencies of the SKF 6205 (DE)
# and 6203 (FE) as multiples of shaft speed, four digits published.
PUBLISHED = {
    "DE": {"bpfi_hz": 5.4152, "bpfo_hz": 3.5848, "two_bsf_hz": 4.7135},
    "FE": {"bpfi_hz": 4.9469, "bpfo_hz": 3.0530, "two_bsf_hz": 3.9874},
}

CASES = [
    ("inner", "DE", {"inner"}),
    ("outer", "DE", {"outer"}),
    ("ball", "DE", {"ball", "uncertain"}),
    ("inner", "FE", {"inner"}),
    ("outer", "FE", {"outer"}),
]


@pytest.mark.parametrize(("kind", "end", "expected"), CASES)
def test_a_simulated_cwru_fault_is_diagnosed_on_its_own_channel(tmp_path, kind, end, expected):
    out = tmp_path / f"{kind}_{end}.h5"
    simulated = runner.invoke(
        app,
        [
            "simulate", "--preset", "cwru", "--fault", kind, "--fault-bearing", end,
            "--fault-width-mm", "0.178", "--shaft-hz", "29.53", "--fs", "12000",
            "--duration-s", "2", "--seed", "5", "--sensor-bearing", "DE",
            "--sensor-bearing", "FE", "--out", str(out), "--quiet",
        ],
    )  # fmt: skip
    assert simulated.exit_code == 0, simulated.output
    diagnosed = runner.invoke(app, ["diagnose", str(out), "--channel", end, "--json"])
    assert diagnosed.exit_code == 0, diagnosed.output
    report = json.loads(diagnosed.output)
    assert report["channels"] == ["acceleration", "DE", "FE"]
    shaft_hz = report["frequencies"]["shaft_hz"]
    # The speed read back is the stored tacho's, whose pulses are sampled at 12 kHz: the
    # 29.53 Hz set within 1e-4 relative (one sample in 0.3 s of pulses).
    assert shaft_hz == pytest.approx(29.53, rel=1e-4)
    for name, multiple in PUBLISHED[end].items():
        assert report["frequencies"][name] / shaft_hz == pytest.approx(multiple, rel=5e-4)
    assert report["verdict"] in expected
