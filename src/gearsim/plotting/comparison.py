"""Plots of a simulated-against-measured comparison (:class:`ComparisonResult`).

``plot_psd_overlay`` and ``plot_ses_overlay`` draw one panel each into an ``ax``;
``plot_comparison`` draws both, with the octave-band ratios, into an empty figure.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from gearsim.plotting._figure import axes_for, figure_for, finish
from gearsim.plotting.diagnostics import _mathtext, _squared

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure, SubFigure

    from gearsim.diagnostics.comparison import ComparisonResult
    from gearsim.diagnostics.fault_frequencies import BearingFrequencies

__all__ = [
    "fault_line_marks",
    "plot_comparison",
    "plot_octave_ratios",
    "plot_psd_overlay",
    "plot_ses_overlay",
]

_COLOURS = ("tab:blue", "k")  # simulated, measured


def fault_line_marks(
    frequencies: BearingFrequencies, fmax_hz: float, n_harmonics: int = 3
) -> list[tuple[float, str, str, bool]]:
    """The lines a comparison marks below ``fmax_hz``: (frequency [Hz], label, colour, labelled).

    FTF, BSF, 2xBSF, BPFO and BPFI with their harmonics up to ``n_harmonics``, and the shaft
    harmonics; only the fundamentals (and the shaft's first) carry a label.

    Parameters
    ----------
    frequencies : BearingFrequencies
        The bearing's fault frequencies [Hz].
    fmax_hz : float
        Upper end of the axis [Hz].
    n_harmonics : int
        Harmonics marked per fault line [-].

    Returns
    -------
    list of (float, str, str, bool)
    """
    families = (
        ("FTF", frequencies.ftf_hz, "tab:orange"),
        ("BSF", frequencies.bsf_hz, "tab:olive"),
        ("2xBSF", frequencies.two_bsf_hz, "tab:green"),
        ("BPFO", frequencies.bpfo_hz, "tab:red"),
        ("BPFI", frequencies.bpfi_hz, "tab:purple"),
    )
    marks = []
    for name, f0, colour in families:
        for h in range(1, n_harmonics + 1):
            if h * f0 <= fmax_hz:
                marks.append((h * f0, name if h == 1 else f"{h}x{name}", colour, h == 1))
    m = 1
    while m * frequencies.shaft_hz <= fmax_hz:
        marks.append((m * frequencies.shaft_hz, f"{m}x shaft", "0.6", m == 1))
        m += 1
    return marks


def _mark_lines(ax: Axes, frequencies: BearingFrequencies, fmax_hz: float, scale: float) -> None:
    """Vertical lines at the fault frequencies, the fundamentals named above the axes."""
    for f_hz, label, colour, named in fault_line_marks(frequencies, fmax_hz):
        x = f_hz * scale
        shaft = label.endswith("shaft")
        ax.axvline(
            x,
            color=colour,
            linestyle=":" if shaft else "--",
            linewidth=0.8 if named else 0.6,
            alpha=0.9 if named else 0.6,
            zorder=0,
        )
        if named:
            ax.annotate(
                label,
                (x, 1.0),
                xycoords=("data", "axes fraction"),
                xytext=(0, 2),
                textcoords="offset points",
                rotation=90,
                fontsize=7,
                color=colour,
                ha="center",
                va="bottom",
            )


def plot_psd_overlay(
    result: ComparisonResult,
    *,
    fmax_hz: float | None = None,
    mark_lines: bool = False,
    ax: Axes | None = None,
) -> Axes:
    """Both Welch PSDs on a logarithmic scale, in the comparison's unit.

    Parameters
    ----------
    result : ComparisonResult
        From :func:`gearsim.diagnostics.comparison.compare_recordings`.
    fmax_hz : float, optional
        Upper end of the frequency axis [Hz]; default fs/2.
    mark_lines : bool
        Mark the fault frequencies (useful with a low ``fmax_hz``).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; default new axes on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax, created = axes_for(ax, (8.5, 4.0))
    top = 0.5 * result.fs_hz if fmax_hz is None else fmax_hz
    for side, colour in zip((result.simulated, result.measured), _COLOURS, strict=True):
        f, p = side.psd.frequencies_hz, side.psd.psd
        keep = (f > 0) & (f <= top)
        ax.semilogy(
            f[keep] / 1e3,
            p[keep],
            color=colour,
            linewidth=0.8,
            label=f"{side.label} (RMS {side.rms:.3g} {_mathtext(result.unit)})",
        )
    hi = result.distance_range_hz[1]
    if hi < top:
        ax.axvspan(hi / 1e3, top / 1e3, color="0.9", zorder=0, label="beyond the distance range")
    b_lo, b_hi = result.band_hz
    if b_lo > 0.0 or b_hi < 0.5 * result.fs_hz:
        ax.axvspan(
            b_lo / 1e3, b_hi / 1e3, color="tab:orange", alpha=0.12, zorder=0, label="envelope band"
        )
    if mark_lines and result.frequencies is not None:
        _mark_lines(ax, result.frequencies, top, 1e-3)
    ax.set_xlim(0, top / 1e3)
    ax.set_xlabel("frequency [kHz]")
    ax.set_ylabel(f"PSD [{_squared(result.unit)}/Hz]")
    ax.set_title(
        f"Welch PSD at {result.fs_hz:g} Hz: log-spectral distance "
        f"{result.log_spectral_distance_db:.1f} dB (level {result.level_offset_db:+.1f}, "
        f"shape {result.shape_distance_db:.1f})",
        fontsize=9,
    )
    ax.legend(fontsize=8, loc="best")
    finish(ax.figure, created)
    return ax


def _default_ses_top(result: ComparisonResult) -> float:
    f = result.frequencies
    top = min(result.simulated.ses.frequencies_hz[-1], result.measured.ses.frequencies_hz[-1])
    if f is None:
        return min(500.0, top)
    return min(3.3 * max(f.bpfi_hz, f.bpfo_hz, f.two_bsf_hz), top)


def plot_ses_overlay(
    result: ComparisonResult,
    *,
    fmax_hz: float | None = None,
    log: bool = True,
    ax: Axes | None = None,
) -> Axes:
    """Both squared envelope spectra with the fault lines marked and named.

    Parameters
    ----------
    result : ComparisonResult
        From :func:`gearsim.diagnostics.comparison.compare_recordings`.
    fmax_hz : float, optional
        Upper end of the cyclic-frequency axis [Hz]; default 3.3 times the fastest fault
        frequency (500 Hz without frequencies).
    log : bool
        Logarithmic magnitude axis (the two records can differ by decades).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; default new axes on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax, created = axes_for(ax, (8.5, 4.0))
    top = _default_ses_top(result) if fmax_hz is None else fmax_hz
    for side, colour in zip((result.simulated, result.measured), _COLOURS, strict=True):
        f, m = side.ses.frequencies_hz, side.ses.magnitude
        keep = (f > 0) & (f <= top)
        ax.plot(f[keep], m[keep], color=colour, linewidth=0.8, label=side.label)
    if log:
        ax.set_yscale("log")
    if result.frequencies is not None:
        _mark_lines(ax, result.frequencies, top, 1.0)
    ax.set_xlim(0, top)
    ax.set_xlabel("cyclic frequency [Hz]")
    ax.set_ylabel(f"squared envelope spectrum [{_squared(result.unit)}]")
    lo, hi = result.band_hz
    named = [ln for ln in result.lines if ln.label in ("BPFO", "BPFI", "2xBSF")]
    prom = "; ".join(f"{ln.label} {ln.simulated_db:.0f}/{ln.measured_db:.0f} dB" for ln in named)
    ax.set_title(
        f"band {lo:.0f}-{hi:.0f} Hz" + (f"; prominence sim/meas: {prom}" if prom else ""),
        fontsize=9,
        pad=28,
    )
    ax.legend(fontsize=8, loc="upper right")
    finish(ax.figure, created)
    return ax


def plot_octave_ratios(result: ComparisonResult, *, ax: Axes | None = None) -> Axes:
    """Band power of the simulated record over the measured one, per octave band [dB].

    Parameters
    ----------
    result : ComparisonResult
        From :func:`gearsim.diagnostics.comparison.compare_recordings`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; default new axes on a new figure.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax, created = axes_for(ax, (8.5, 2.6))
    edges = result.octave_edges_hz
    ratio = result.octave_ratio_db
    centres = np.sqrt(edges[:-1] * edges[1:])
    ax.bar(
        np.arange(ratio.size),
        ratio,
        color=np.where(ratio >= 0, "tab:blue", "tab:red"),
        width=0.7,
    )
    ax.axhline(0.0, color="k", linewidth=0.6)
    ax.set_xticks(np.arange(ratio.size))
    ax.set_xticklabels([f"{c:.0f}" if c < 1e3 else f"{c / 1e3:.1f}k" for c in centres], fontsize=7)
    ax.set_xlabel("octave band centre [Hz]")
    ax.set_ylabel("sim / meas [dB]")
    ax.set_title(f"band power ratio; RMS ratio {result.rms_ratio_db:+.1f} dB", fontsize=9)
    finish(ax.figure, created)
    return ax


def plot_comparison(
    result: ComparisonResult,
    *,
    title: str | None = None,
    ses_fmax_hz: float | None = None,
    fig: Figure | SubFigure | None = None,
) -> Any:
    """PSD overlay, SES overlay with the fault lines, and the octave-band ratios.

    Parameters
    ----------
    result : ComparisonResult
        From :func:`gearsim.diagnostics.comparison.compare_recordings`.
    title : str, optional
        Figure title.
    ses_fmax_hz : float, optional
        Upper end of the SES axis [Hz] (see :func:`plot_ses_overlay`).
    fig : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into; default a new pyplot figure.

    Returns
    -------
    matplotlib.figure.Figure or SubFigure
        ``fig``, or the new figure, with three axes.
    """
    fig, created = figure_for(fig, (8.5, 9.0), "plot_comparison")
    axes = fig.subplots(3, 1, gridspec_kw={"height_ratios": [3, 3, 1.6]})
    plot_psd_overlay(result, ax=axes[0])
    plot_ses_overlay(result, fmax_hz=ses_fmax_hz, ax=axes[1])
    plot_octave_ratios(result, ax=axes[2])
    if title:
        fig.suptitle(title, fontsize=10)
    finish(fig, created)
    return fig
