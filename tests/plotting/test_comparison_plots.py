"""Plots of a comparison: each panel draws into the given axes, the lines sit where they should."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest

from gearsim.plotting import PlottingError
from gearsim.plotting import comparison as pc

from .conftest import FS_HZ, SHAFT_HZ


@pytest.fixture(scope="module")
def result(healthy_signal, faulty_signal):
    from gearsim.diagnostics import bearing_preset, compare_recordings

    freqs = bearing_preset("skf6205").frequencies(SHAFT_HZ)
    return compare_recordings(faulty_signal, healthy_signal, FS_HZ, FS_HZ, frequencies=freqs)


AXES_PLOTS = {
    "plot_psd_overlay": lambda r, ax: pc.plot_psd_overlay(r, ax=ax),
    "plot_ses_overlay": lambda r, ax: pc.plot_ses_overlay(r, ax=ax),
    "plot_octave_ratios": lambda r, ax: pc.plot_octave_ratios(r, ax=ax),
}


def test_every_plot_function_is_covered() -> None:
    public = {n for n in pc.__all__ if n.startswith("plot_")}
    assert public == set(AXES_PLOTS) | {"plot_comparison"}


@pytest.mark.parametrize("name", sorted(AXES_PLOTS))
def test_draws_into_the_given_axes_and_returns_them(name, result) -> None:
    fig, (left, right) = plt.subplots(1, 2)
    assert AXES_PLOTS[name](result, right) is right
    assert right.has_data() and not left.has_data()
    assert plt.gcf() is fig


def test_the_figure_has_three_panels_in_the_given_subfigure(result) -> None:
    fig = plt.figure()
    left, right = fig.subfigures(1, 2)
    assert pc.plot_comparison(result, title="t", fig=right) is right
    assert len(right.axes) == 3 and not left.axes
    with pytest.raises(PlottingError, match="plot_comparison draws its own axes"):
        pc.plot_comparison(result, fig=right)
    new = pc.plot_comparison(result)
    assert len(new.axes) == 3


def test_both_spectra_in_one_unit_and_the_fault_lines_named(result) -> None:
    ax = pc.plot_psd_overlay(result)
    assert ax.get_yscale() == "log"
    assert ax.get_ylabel() == "PSD [(m/s$^{2}$)$^2$/Hz]"
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert labels[0].startswith("simulated (RMS") and labels[1].startswith("measured (RMS")
    ax = pc.plot_ses_overlay(result)
    named = {t.get_text(): t.xy[0] for t in ax.texts}
    f = result.frequencies
    expected = {
        "BPFO": f.bpfo_hz,
        "BPFI": f.bpfi_hz,
        "BSF": f.bsf_hz,
        "2xBSF": f.two_bsf_hz,
        "FTF": f.ftf_hz,
        "1x shaft": f.shaft_hz,
    }
    assert named == pytest.approx(expected)
    # Harmonics and shaft multiples are drawn too, unnamed: 2xBPFO, 3x shaft, ...
    xs = np.array([ln.get_xdata()[0] for ln in ax.get_lines()[2:]])
    assert np.isclose(xs, 2 * f.bpfo_hz).any() and np.isclose(xs, 3 * f.shaft_hz).any()
    assert ax.get_xlim()[1] == pytest.approx(3.3 * f.bpfi_hz)


def test_a_chosen_envelope_band_is_shaded_on_the_psd(healthy_signal, faulty_signal) -> None:
    from gearsim.diagnostics import compare_recordings

    r = compare_recordings(faulty_signal, healthy_signal, FS_HZ, FS_HZ, band_hz=(2000, 4000))
    ax = pc.plot_psd_overlay(r)
    (band,) = [p for p in ax.patches if p.get_label() == "envelope band"]
    assert band.get_x() == pytest.approx(2.0) and band.get_width() == pytest.approx(2.0)  # kHz
    ax = pc.plot_psd_overlay(compare_recordings(faulty_signal, healthy_signal, FS_HZ, FS_HZ))
    assert not [p for p in ax.patches if p.get_label() == "envelope band"]


def test_fault_line_marks_stop_at_the_axis_end() -> None:
    from gearsim.diagnostics import bearing_preset

    f = bearing_preset("skf6205").frequencies(SHAFT_HZ)
    marks = pc.fault_line_marks(f, 150.0)
    assert max(m[0] for m in marks) <= 150.0
    assert {m[1] for m in marks if m[3]} == {"FTF", "BSF", "2xBSF", "BPFO", "1x shaft"}
