"""``gearsim compare SIMULATED MEASURED``: one unit, one rate, the numbers, the figure, the
refusals (one line, exit 2, nothing written)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import scipy.io

from gearsim.cli.main import main
from gearsim.physics.bearing_kinematics import bearing_preset

SHAFT_HZ = 29.53
BPFO_HZ = bearing_preset("skf6205").frequencies(SHAFT_HZ).bpfo_hz


@pytest.fixture(scope="module")
def simulated(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Half a second of an outer-race spall on an SKF 6205 at 29.53 Hz, 48 kHz."""
    out = tmp_path_factory.mktemp("sim") / "outer.h5"
    status = main(
        [
            "simulate", "--set", "bearings.2.preset=skf6205", "--fault", "outer",
            "--fault-width-mm", "0.178", "--shaft-hz", str(SHAFT_HZ), "--fs", "48000",
            "--duration-s", "0.5", "--quiet", "--out", str(out),
        ]
    )  # fmt: skip
    assert status == 0
    return out


def _cwru_like(path: Path, x: np.ndarray, rpm: float = 60 * SHAFT_HZ) -> Path:
    """A CWRU-layout record 131 (12 kHz drive end, OR007@6, 1 HP): ``x`` [g] on DE."""
    n = x.size
    rng = np.random.default_rng(1)
    scipy.io.savemat(
        path,
        {
            "X131_DE_time": x[:, None],
            "X131_FE_time": rng.standard_normal((n, 1)),
            "X131RPM": rpm,
        },
    )
    return path


def _impulses_g(fs: float, n: int, rate_hz: float, seed: int = 0) -> np.ndarray:
    """Decaying 3 kHz bursts at ``rate_hz`` in white noise [g]."""
    rng = np.random.default_rng(seed)
    x = 0.05 * rng.standard_normal(n)
    starts = np.round(np.arange(0.0, n - 1, fs / rate_hz)).astype(int)
    train = np.zeros(n)
    train[starts] = 1.0
    t = np.arange(int(0.01 * fs)) / fs
    return x + np.convolve(train, 0.3 * np.exp(-t / 1e-3) * np.sin(2 * np.pi * 3000 * t))[:n]


def _run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    status = main(["compare", *args])
    out, err = capsys.readouterr()
    return status, out, err


def test_compare_json_brings_both_to_one_rate_and_unit(
    simulated: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    x_g = _impulses_g(12_000.0, 24_000, BPFO_HZ)
    meas = _cwru_like(tmp_path / "131.mat", x_g)
    fig = tmp_path / "figs" / "cmp.png"
    fig.parent.mkdir()
    status, out, err = _run([str(simulated), str(meas), "--json", "--out", str(fig)], capsys)
    assert status == 0, err
    doc = json.loads(out)
    assert doc["fs_hz"] == 12_000.0 and doc["unit"] == "m/s^2"
    assert doc["simulated"]["resampled"] and doc["simulated"]["fs_original_hz"] == 48_000.0
    assert not doc["measured"]["resampled"] and doc["measured_channel"] == "X131_DE_time"
    # Both cut to the simulated half second; the measured g became m/s^2.
    assert doc["simulated"]["n_samples"] == doc["measured"]["n_samples"] == 6000
    rms_g = float(np.std(x_g[:6000]))
    assert doc["measured"]["rms"] == pytest.approx(9.80665 * rms_g, rel=1e-6)
    lines = {ln["label"]: ln for ln in doc["lines"]}
    assert lines["BPFO"]["nominal_hz"] == pytest.approx(BPFO_HZ)
    assert lines["BPFO"]["measured_db"] > 10.0  # the measured impulses at BPFO
    assert lines["BPFO"]["simulated_db"] > 6.0  # the simulated spall
    assert fig.is_file() and fig.read_bytes()[:4] == b"\x89PNG"
    assert doc["figure"] == str(fig)
    assert not [p for p in fig.parent.iterdir() if p.name != "cmp.png"]  # no partial left


def test_compare_table_and_the_measured_unit_option(
    simulated: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    meas = _cwru_like(tmp_path / "131.mat", _impulses_g(12_000.0, 24_000, BPFO_HZ))
    status, out, _ = _run([str(simulated), str(meas)], capsys)
    assert status == 0
    assert "resampled from 48000 Hz" in out and "log-spectral distance" in out
    assert "BPFO" in out and "octave bands" in out
    rms = re.compile(r"^RMS \[m/s\^2\]: simulated \S+, measured (\S+) \(", re.M)
    g_rms = float(rms.search(out).group(1))  # type: ignore[union-attr]
    # Read as m/s^2 instead of g: 9.80665 times smaller.
    status, out2, _ = _run([str(simulated), str(meas), "--measured-unit", "m/s^2"], capsys)
    assert status == 0
    assert float(rms.search(out2).group(1)) == pytest.approx(  # type: ignore[union-attr]
        g_rms / 9.80665, rel=1e-3
    )


def test_a_file_without_a_unit_needs_the_option(
    simulated: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "plain.npz"
    np.savez(path, signal=_impulses_g(12_000.0, 12_000, BPFO_HZ), fs=12_000.0)
    status, _, err = _run([str(simulated), str(path)], capsys)
    assert status == 2 and err.count("\n") == 1
    assert "pass --measured-unit m/s^2 or g" in err
    status, _, err = _run([str(simulated), str(path), "--measured-unit", "g"], capsys)
    assert status == 0, err
    assert "no fault lines" not in err  # the simulated file gives bearing and speed


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--band", "1000", "7000"], "--band: need 0 <= LOW < HIGH <= 6000 Hz (half the common"),
        (["--band", "3000", "2000"], "--band: need 0 <= LOW < HIGH [Hz], got 3000 2000"),
        (["--band", "-5", "2000"], "--band: need 0 <= LOW < HIGH [Hz], got -5 2000"),
        (["--fs", "0"], "--fs must be finite and in (0, 1e+08] Hz, got 0"),
        (["--shaft-hz", "-1"], "--shaft-hz must be finite and in (0, inf) Hz, got -1"),
        (["--shaft-hz", "2000"], "--shaft-hz 2000 Hz puts the fault lines (up to 1.083e+04 Hz)"),
        (["--bearing-type", "nosuch"], "--bearing-type: unknown bearing preset 'nosuch'"),
        (["--measured-unit", "mm/s"], "--measured-unit must be m/s^2 or g, got 'mm/s'"),
        (["--nperseg", "4"], "--nperseg must be a whole number >= 16 samples, got 4"),
        (["--measured-channel", "XX"], "no channel 'XX'"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_no_figure(
    simulated: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    extra: list[str],
    message: str,
) -> None:
    meas = _cwru_like(tmp_path / "131.mat", _impulses_g(12_000.0, 24_000, BPFO_HZ))
    fig = tmp_path / "out.png"
    status, out, err = _run([str(simulated), str(meas), "--out", str(fig), *extra], capsys)
    assert status == 2
    assert err.startswith("error: ") and err.count("\n") == 1 and "Traceback" not in err
    assert message in err
    assert out == "" and list(tmp_path.iterdir()) == [meas]


def test_missing_file_and_bad_figure_extension(
    simulated: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    status, _, err = _run([str(simulated), str(tmp_path / "absent.mat")], capsys)
    assert status == 2 and "absent.mat: no such file" in err and err.count("\n") == 1
    status, _, err = _run(
        [str(simulated), str(simulated), "--out", str(tmp_path / "f.jpg")], capsys
    )
    assert status == 2 and "--out: unsupported extension '.jpg'; use one of .png" in err
    assert not list(tmp_path.iterdir())


def test_identical_files_compare_at_zero_distance(
    simulated: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    status, out, _ = _run([str(simulated), str(simulated), "--json"], capsys)
    assert status == 0
    doc = json.loads(out)
    assert doc["log_spectral_distance_db"] == 0.0 and doc["rms_ratio_db"] == 0.0
    assert all(ln["simulated_db"] == ln["measured_db"] for ln in doc["lines"])


@pytest.mark.real_data
def test_against_the_real_or007_record(
    simulated: Path, real_file, capsys: pytest.CaptureFixture[str]
) -> None:
    meas = real_file("cwru/12k_Drive_End_OR007@6_1_131.mat")
    status, out, err = _run([str(simulated), str(meas), "--json"], capsys)
    assert status == 0, err
    doc = json.loads(out)
    assert doc["measured_channel"] == "X131_DE_time" and doc["fs_hz"] == 12_000.0
    # The record's own RPM (1773) gives the lines; its outer-race comb stands out.
    assert doc["frequencies_hz"]["shaft_hz"] == pytest.approx(1773 / 60)
    lines = {ln["label"]: ln for ln in doc["lines"]}
    assert lines["BPFO"]["measured_db"] > 15.0 and lines["2xBPFO"]["measured_db"] > 15.0
    # In m/s^2: the drive-end record's RMS is about 0.6 g.
    assert 3.0 < doc["measured"]["rms"] < 10.0
