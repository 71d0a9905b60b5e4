"""``gearsim simulate``: the options a practitioner reaches for, and the round trip of its
stored configuration."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib

import numpy as np
import pytest
from typer.testing import CliRunner

from gearsim.cli.main import app
from gearsim.io.signal_files import read_signal_arrays

SHORT = ["--n-samples", "480", "--set", "solver.settle_s=0.002", "--quiet"]


@pytest.fixture(scope="module")
def runner():
    return CliRunner()


def _gearsim(*args: str, cwd=None) -> subprocess.CompletedProcess:
    # A fresh process with one BLAS thread: the signal is then reproducible to the last bit.
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    env["MKL_NUM_THREADS"] = "1"
    return subprocess.run(
        [sys.executable, "-m", "gearsim", *args],
        capture_output=True,
        text=True,
        timeout=300,
        env=env,
        cwd=cwd,
    )


def _config(path) -> dict:
    return tomllib.loads(read_signal_arrays(path)["config"])


def test_duration_output_feeds_back_bit_identically(tmp_path):
    first = tmp_path / "d.npz"
    proc = _gearsim("simulate", "--fault", "outer", "--duration-s", "0.1", "-q", "-o", str(first))
    assert proc.returncode == 0, proc.stderr
    stored = tmp_path / "d.toml"
    stored.write_text(read_signal_arrays(first)["config"])
    assert tomllib.loads(stored.read_text())["sampling"] == {"fs_hz": 48000.0, "duration_s": 0.1}
    second = tmp_path / "d2.npz"
    proc = _gearsim("simulate", "--config", str(stored), "-q", "-o", str(second))
    assert proc.returncode == 0, proc.stderr
    a, b = read_signal_arrays(first), read_signal_arrays(second)
    assert a["config"] == b["config"]
    for key in ("acceleration", "clean_acceleration", "tacho", "time", "tacho_times_s"):
        assert a[key].shape[0] > 0 and np.array_equal(a[key], b[key]), key


def test_new_options_reach_the_config(runner, tmp_path):
    out = tmp_path / "s.npz"
    args = ["simulate", "--fault", "inner", "--fault-bearing", "3", "--fs", "40000",
            "--sensor-bearing", "1", "--sensor-direction", "horizontal",
            "--set", "fault.depth_m=2e-5", "--set", "bearings.2.clearance_m=1e-6",
            "--set", "noise.kind=white", "-o", str(out), *SHORT]  # fmt: skip
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    cfg = _config(out)
    assert cfg["fault"]["kind"] == "inner" and cfg["fault"]["bearing"] == 3
    assert cfg["fault"]["depth_m"] == 2e-5
    assert cfg["sampling"] == {"fs_hz": 40000.0, "n_samples": 480}
    assert cfg["sensor"]["bearing"] == 1 and cfg["sensor"]["direction"] == "horizontal"
    assert [b["clearance_m"] for b in cfg["bearings"]] == [-3e-6, 1e-6, -3e-6, -3e-6]
    assert cfg["noise"]["kind"] == "white"
    assert cfg["solver"]["settle_s"] == 0.002
    with np.load(out) as z:
        assert z["acceleration"].shape == (480,) and float(z["fs"]) == 40000.0


def test_set_comes_last_and_can_unset(runner, tmp_path):
    out = tmp_path / "s.npz"
    args = ["simulate", "--snr-db", "10", "--set", "noise.snr_db=30", "--set",
            "solver.substeps=", "-o", str(out), *SHORT]  # fmt: skip
    assert runner.invoke(app, args).exit_code == 0
    cfg = _config(out)
    assert cfg["noise"]["snr_db"] == 30.0 and "substeps" not in cfg["solver"]


def test_old_option_names_still_work(runner, tmp_path):
    out = tmp_path / "s.npz"
    args = ["simulate", "--speed-hz", "7", "--load-nm", "20", "-o", str(out), *SHORT]
    assert runner.invoke(app, args).exit_code == 0
    cfg = _config(out)
    assert cfg["operating"]["output_speed_hz"] == 7.0
    assert cfg["operating"]["load_torque_nm"] == 20.0


BAD = [
    (["--fault-bearing", "3"], "--fault-bearing: there is no fault"),
    (["--fault-width-mm", "0.5"], "--fault-width-mm: there is no fault"),
    (["--bearing", "3", "--fault", "outer"], "--fault-bearing NAME"),
    (["--n-samples", "1000", "--duration-s", "1"], "not both"),
    (["--set", "fault.kind"], "--set: expected PATH=VALUE"),
    (["--set", "fault.widht_m=1e-3"], "fault.widht_m: unknown field; did you mean width_m?"),
    (["--set", "nosie.kind=white"], "nosie: unknown field; did you mean noise?"),
    (["--set", "fault.colour=1"], "fault.colour: unknown field; allowed: kind, bearing, row,"),
    (["--set", "operating.output_speed_hz=true"], "operating.output_speed_hz: must be a number"),
    (["--sensor-bearing", "5"], "--sensor-bearing: sensor.bearing"),
    (["--fs", "inf"], "--fs: sampling.fs_hz"),
    (["--fs", "0"], "--fs: sampling.fs_hz: must be at least 1000 Hz (got 0 Hz)"),
    (["--output-shaft-hz", "-3"], "--output-shaft-hz: operating.output_speed_hz"),
    (["--fault", "outer", "--fault-width-mm", "9"], "--fault-width-mm: fault.width_m: must be"),
    (["--set", "sampling.fs_hz=5"], "error: sampling.fs_hz: must be at least 1000 Hz"),
]


@pytest.mark.parametrize(("args", "text"), BAD)
def test_refusals_are_one_line(runner, tmp_path, args, text):
    out = tmp_path / "never.npz"
    result = runner.invoke(app, ["simulate", *args, "-o", str(out)])
    assert result.exit_code == 2, result.output
    (line,) = result.output.strip().splitlines()
    assert line.startswith("error: ") and text in line
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("content", "text"),
    [
        (None, "is a folder"),
        (b"\x89PNG\r\n\x1a\n\x00\x00", "not a UTF-8 text file"),
        (b"seed = 1\x00\x00", "binary file"),
    ],
)
def test_bad_config_files_give_one_line(tmp_path, content, text):
    path = tmp_path / "c.toml"
    if content is None:
        path.mkdir()
    else:
        path.write_bytes(content)
    proc = _gearsim("simulate", "--config", str(path), "-o", str(tmp_path / "x.npz"))
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    (line,) = proc.stderr.strip().splitlines()
    assert text in line
    assert not (tmp_path / "x.npz").exists()


def test_low_sampling_rate_warns_in_one_line(tmp_path):
    out = tmp_path / "f.npz"
    proc = _gearsim("simulate", "--fs", "8000", "--n-samples", "160", "-q", "-o", str(out))
    assert proc.returncode == 0, proc.stderr
    (line,) = proc.stderr.strip().splitlines()
    assert line.startswith("warning: sampling.fs_hz: 8000 Hz is below twice the")
    assert out.exists()
