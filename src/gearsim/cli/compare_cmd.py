"""``gearsim compare``: a simulated record against a measured one, spectra overlaid."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any

import typer

from gearsim.cli.common import fail, friendly_errors, option_errors

_FIGURE_SUFFIXES = (".png", ".pdf", ".svg")
_UNITS = ("m/s^2", "g")


@friendly_errors
def compare(
    simulated: Annotated[
        Path,
        typer.Argument(
            metavar="SIMULATED", help="Simulated record (a gearsim .h5, .npz, .mat, .wav, .csv)."
        ),
    ],
    measured: Annotated[
        Path,
        typer.Argument(metavar="MEASURED", help="Measured record (CWRU or MFPT .mat, any file)."),
    ],
    channel: Annotated[
        str | None,
        typer.Option("--channel", help="Channel of the simulated file (default its first)."),
    ] = None,
    measured_channel: Annotated[
        str | None,
        typer.Option(
            "--measured-channel",
            help="Channel of the measured file (CWRU: DE, FE, BA; default the faulty end's).",
        ),
    ] = None,
    fs: Annotated[
        float | None,
        typer.Option("--fs", help="Sampling rate of the measured file [Hz] (overrides the file)."),
    ] = None,
    simulated_fs: Annotated[
        float | None,
        typer.Option(
            "--simulated-fs", help="Sampling rate of the simulated file [Hz] (overrides the file)."
        ),
    ] = None,
    measured_unit: Annotated[
        str | None,
        typer.Option(
            "--measured-unit",
            help="Unit of the measured samples, m/s^2 or g (default: the file's; CWRU and "
            "MFPT are g).",
        ),
    ] = None,
    simulated_unit: Annotated[
        str | None,
        typer.Option(
            "--simulated-unit",
            help="Unit of the simulated samples, m/s^2 or g (default: the file's, else m/s^2).",
        ),
    ] = None,
    bearing_type: Annotated[
        str | None,
        typer.Option(
            "--bearing-type",
            help="Bearing whose fault lines are marked (default: the measured file's, else "
            "the simulated file's; list them with: gearsim bearings).",
        ),
    ] = None,
    shaft_hz: Annotated[
        float | None,
        typer.Option(
            "--shaft-hz",
            help="Speed of the shaft carrying that bearing [Hz] (default: the measured file's, "
            "else the simulated file's).",
        ),
    ] = None,
    band: Annotated[
        tuple[float, float] | None,
        typer.Option(
            "--band",
            metavar="LOW HIGH",
            help="Band both envelope spectra demodulate [Hz] (default: 0 to fs/2).",
        ),
    ] = None,
    nperseg: Annotated[
        int | None,
        typer.Option(
            "--nperseg", help="Welch segment length [samples] (default: about 5 Hz resolution)."
        ),
    ] = None,
    full_length: Annotated[
        bool,
        typer.Option(
            "--full-length",
            help="Analyse each record whole (default: both cut to the shorter's duration).",
        ),
    ] = False,
    out: Annotated[
        Path | None,
        typer.Option("--out", "-o", help="Write the figure here (.png, .pdf or .svg)."),
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the numbers as JSON.")] = False,
) -> None:
    """Overlay the PSDs and squared envelope spectra of a simulated and a measured record.

    Both are brought to m/s^2 and to the slower record's sampling rate (the faster one
    resampled), cut to the shorter duration, and compared: RMS, kurtosis, octave-band power
    ratios, log-spectral distance of the PSDs, and each envelope spectrum's prominence at the
    bearing's fault lines.

    \b
    Examples:
      gearsim compare sim_or007.h5 12k_Drive_End_OR007@6_1_131.mat --out or007.png
      gearsim compare sim.h5 meas.mat --band 2000 4000 --json
    """
    import json

    from gearsim.atomic_files import check_output_path
    from gearsim.diagnostics.checks import finite_positive, sampling_rate

    if out is not None:
        if out.suffix.lower() not in _FIGURE_SUFFIXES:
            fail(
                f"--out: unsupported extension {out.suffix or '(none)'!r}; use one of "
                f"{', '.join(_FIGURE_SUFFIXES)}"
            )
        check_output_path(out, what="--out")
    if fs is not None:
        sampling_rate(fs, "--fs")
    if simulated_fs is not None:
        sampling_rate(simulated_fs, "--simulated-fs")
    if shaft_hz is not None:
        finite_positive(shaft_hz, "--shaft-hz", unit="Hz")
    for name, unit in (("--measured-unit", measured_unit), ("--simulated-unit", simulated_unit)):
        if unit is not None and unit not in _UNITS:
            fail(f"{name} must be {' or '.join(_UNITS)}, got {unit!r}")
    if nperseg is not None and nperseg < 16:
        fail(f"--nperseg must be a whole number >= 16 samples, got {nperseg}")
    if bearing_type is not None:
        _check_preset(bearing_type)
    if band is not None:
        lo, hi = band
        if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo < hi):
            fail(f"--band: need 0 <= LOW < HIGH [Hz], got {lo:g} {hi:g}")

    from gearsim.io.recordings import read_recording
    from gearsim.io.units import acceleration_m_s2

    sim = read_recording(simulated, channel=channel, fs=simulated_fs)
    meas = read_recording(measured, channel=measured_channel, fs=fs)
    for path, rec, option in ((simulated, sim, "--simulated-fs"), (measured, meas, "--fs")):
        if rec.fs_hz is None:
            fail(f"{path.name}: the sampling rate is not in the file; pass {option} HZ")
    if not sim.unit and simulated_unit is None:
        simulated_unit = "m/s^2"  # gearsim's own records are in m/s^2
    x_sim = acceleration_m_s2(sim, simulated_unit, option="--simulated-unit")
    x_meas = acceleration_m_s2(meas, measured_unit, option="--measured-unit")
    common_fs = min(float(sim.fs_hz), float(meas.fs_hz))  # type: ignore[arg-type]
    if band is not None and band[1] > 0.5 * common_fs:
        fail(
            f"--band: need 0 <= LOW < HIGH <= {0.5 * common_fs:g} Hz (half the common "
            f"sampling rate {common_fs:g} Hz), got {band[0]:g} {band[1]:g}"
        )
    frequencies, speed_note = _fault_frequencies(sim, meas, bearing_type, shaft_hz)
    if frequencies is not None:
        fastest = max(frequencies.bpfi_hz, frequencies.bpfo_hz, frequencies.two_bsf_hz)
        if fastest >= 0.5 * common_fs:
            top = frequencies.shaft_hz * 0.5 * common_fs / fastest
            named = "--shaft-hz" if shaft_hz is not None else "the files' shaft speed"
            fail(
                f"{named} {frequencies.shaft_hz:g} Hz puts the fault lines (up to "
                f"{fastest:.4g} Hz) above fs/2 = {0.5 * common_fs:g} Hz of the common rate; "
                f"need --shaft-hz < {top:.4g} Hz"
            )
    if speed_note:
        typer.echo(f"note: {speed_note}", err=True)

    from gearsim.diagnostics.comparison import compare_recordings

    with option_errors({"band_hz": "--band", "nperseg": "--nperseg"}):
        result = compare_recordings(
            x_sim,
            x_meas,
            float(sim.fs_hz),  # type: ignore[arg-type]
            float(meas.fs_hz),  # type: ignore[arg-type]
            frequencies=frequencies,
            band_hz=band,
            nperseg=nperseg,
            equal_length=not full_length,
            unit="m/s^2",
        )
    if out is not None:
        _write_figure(out, result, f"{simulated.name} against {measured.name}")
    if as_json:
        doc = {
            "simulated_file": str(simulated),
            "measured_file": str(measured),
            "simulated_channel": sim.channel,
            "measured_channel": meas.channel,
            **result.to_dict(),
            "figure": None if out is None else str(out),
        }
        typer.echo(json.dumps(_clean(doc), indent=2))
    else:
        _print_table(simulated, measured, sim, meas, result)
        if out is not None:
            typer.echo(f"wrote {out}")


def _check_preset(name: str) -> None:
    from gearsim.errors import GearsimError
    from gearsim.physics.bearing_kinematics import BEARING_PRESETS, bearing_preset

    try:
        bearing_preset(name)
    except GearsimError:
        fail(
            f"--bearing-type: unknown bearing preset {name!r}; allowed: "
            f"{', '.join(BEARING_PRESETS)}"
        )


def _fault_frequencies(
    sim: Any, meas: Any, bearing_type: str | None, shaft_hz: float | None
) -> tuple[Any, str]:
    """The bearing's fault frequencies to mark, and a note for stderr (empty when none).

    The bearing is ``--bearing-type``, else the measured file's, else the simulated file's;
    the speed is ``--shaft-hz``, else the measured file's, else the simulated file's.
    """
    from gearsim.physics.bearing_kinematics import bearing_preset

    geom = bearing_preset(bearing_type) if bearing_type else (meas.bearing or sim.bearing)
    speed = shaft_hz if shaft_hz is not None else (meas.shaft_hz or sim.shaft_hz)
    if geom is None or speed is None:
        missing = " and ".join(
            w
            for w, v in (("bearing (--bearing-type)", geom), ("shaft speed (--shaft-hz)", speed))
            if v is None
        )
        return None, f"no fault lines: neither file gives the {missing}"
    note = ""
    if shaft_hz is None and meas.shaft_hz and sim.shaft_hz:
        change = abs(sim.shaft_hz / meas.shaft_hz - 1.0)
        if change > 0.01:
            note = (
                f"the simulated shaft speed {sim.shaft_hz:.3f} Hz differs from the measured "
                f"{meas.shaft_hz:.3f} Hz by {100 * change:.1f} %; the lines are at the measured "
                "speed (--shaft-hz overrides it)"
            )
    return geom.frequencies(float(speed)), note


def _clean(obj: Any) -> Any:
    """JSON-safe copy: NaN and infinities become null."""
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_clean(v) for v in obj]
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    return obj


def _write_figure(out: Path, result: Any, title: str) -> None:
    """The comparison figure, written atomically (a failed write leaves no half file)."""
    import matplotlib.pyplot as plt

    from gearsim.atomic_files import atomic_savefig
    from gearsim.plotting.comparison import plot_comparison

    fig = plot_comparison(result, title=title)
    try:
        atomic_savefig(fig, out, dpi=110)
    finally:
        plt.close(fig)


def _print_table(simulated: Path, measured: Path, sim: Any, meas: Any, r: Any) -> None:
    s, m = r.simulated, r.measured
    for path, rec, side in ((simulated, sim, s), (measured, meas, m)):
        how = f", resampled from {side.fs_original_hz:g} Hz" if side.resampled else ""
        typer.echo(
            f"{side.label}: {path.name}, channel {rec.channel}, {side.n_samples} samples "
            f"({side.n_samples / r.fs_hz:.3g} s) at {r.fs_hz:g} Hz{how}"
        )
    typer.echo(
        f"RMS [{r.unit}]: simulated {s.rms:.4g}, measured {m.rms:.4g} ({r.rms_ratio_db:+.1f} dB); "
        f"kurtosis: {s.kurtosis:.2f}, {m.kurtosis:.2f}"
    )
    lo, hi = r.distance_range_hz
    typer.echo(
        f"PSD {lo:.0f}-{hi:.0f} Hz: log-spectral distance {r.log_spectral_distance_db:.2f} dB "
        f"= level offset {r.level_offset_db:+.2f} dB and shape distance "
        f"{r.shape_distance_db:.2f} dB"
    )
    edges = r.octave_edges_hz
    bands = "  ".join(
        f"{a:.0f}-{b:.0f} {v:+.1f}"
        for a, b, v in zip(edges[:-1], edges[1:], r.octave_ratio_db, strict=True)
    )
    typer.echo(f"octave bands [Hz, simulated/measured dB]: {bands}")
    if r.frequencies is None:
        return
    f = r.frequencies
    typer.echo(
        f"fault frequencies [Hz] at shaft {f.shaft_hz:.3f} Hz: BPFO {f.bpfo_hz:.2f}  BPFI "
        f"{f.bpfi_hz:.2f}  BSF {f.bsf_hz:.2f}  2xBSF {f.two_bsf_hz:.2f}  FTF {f.ftf_hz:.2f}"
    )
    b_lo, b_hi = r.band_hz
    typer.echo(
        f"envelope spectra of {b_lo:.0f}-{b_hi:.0f} Hz, line prominence [dB] "
        "(highest bin within +-2 % over its neighbourhood's median):"
    )
    typer.echo(f"{'line':<9} {'nominal Hz':>10} {'simulated':>10} {'measured':>9} {'sim-meas':>9}")
    for ln in r.lines:
        typer.echo(
            f"{ln.label:<9} {ln.nominal_hz:10.2f} {ln.simulated_db:10.1f} {ln.measured_db:9.1f} "
            f"{ln.difference_db:+9.1f}"
            + (f"  (also {', '.join(ln.shared_with)} within +-2 %)" if ln.shared_with else "")
        )


def register(app: typer.Typer) -> None:
    """Add ``compare`` to ``app``."""
    app.command("compare")(compare)
