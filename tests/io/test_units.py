"""Accelerations in m/s^2: the unit each layout states, and the conversion from g."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.io

from gearsim.errors import DataFileError
from gearsim.io.recordings import read_recording
from gearsim.io.units import STANDARD_GRAVITY_M_S2, acceleration_m_s2

X = np.random.default_rng(5).standard_normal(4096)


def test_cwru_records_are_in_g_and_convert_to_m_s2(tmp_path: Path) -> None:
    scipy.io.savemat(tmp_path / "130.mat", {"X130_DE_time": X[:, None], "X130RPM": 1797.0})
    rec = read_recording(tmp_path / "130.mat")
    assert rec.layout == "cwru" and rec.unit == "g"
    np.testing.assert_allclose(acceleration_m_s2(rec), X * 9.80665, rtol=1e-15)
    assert STANDARD_GRAVITY_M_S2 == 9.80665
    # The caller's unit wins over the file's.
    np.testing.assert_array_equal(acceleration_m_s2(rec, "m/s^2"), X)


def test_a_file_without_a_unit_needs_one(tmp_path: Path) -> None:
    np.savez(tmp_path / "g.npz", signal=X, fs=12_000.0)
    rec = read_recording(tmp_path / "g.npz")
    with pytest.raises(DataFileError, match=r"--measured-unit m/s\^2 or g"):
        acceleration_m_s2(rec, option="--measured-unit")
    np.testing.assert_array_equal(acceleration_m_s2(rec, "g"), X * 9.80665)
    with pytest.raises(DataFileError, match=r"--unit must be m/s\^2 or g, got 'mm/s'"):
        acceleration_m_s2(rec, "mm/s")
