"""``gearsim diagnose``: automatic bearing verdict on a recording."""

from __future__ import annotations

import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Annotated, Any

import typer

from gearsim.atomic_files import check_output_folder, check_output_path
from gearsim.cli.common import fail, friendly_errors, option_message
from gearsim.errors import DataFileError, GearsimError


def _clean(obj: Any) -> Any:
    """JSON-safe copy: NaN and infinities become null, tuples lists."""
    import math

    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items() if not k.startswith("_")}
    if isinstance(obj, list | tuple):
        return [_clean(v) for v in obj]
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if hasattr(obj, "item"):
        return _clean(obj.item())
    return obj


@friendly_errors
def diagnose(
    files: Annotated[
        list[Path],
        typer.Argument(
            metavar="FILE", help="Recordings: .npz, .h5, .mat, .wav or .csv (one or more)."
        ),
    ],
    fs: Annotated[
        float | None, typer.Option("--fs", help="Sampling rate [Hz] (overrides the file).")
    ] = None,
    channel: Annotated[
        str | None,
        typer.Option(
            "--channel",
            help="Channel name (CWRU: DE, FE, BA; HDF5: the full path; channel k of a 2-D "
            "array: its name and k in square brackets), or 'all' to diagnose every channel.",
        ),
    ] = None,
    shaft_hz: Annotated[
        float | None,
        typer.Option(
            "--shaft-hz", help="Speed of the shaft that carries the diagnosed bearing [Hz]."
        ),
    ] = None,
    bearing_type: Annotated[
        str | None,
        typer.Option(
            "--bearing-type",
            help="Bearing geometry preset (list them with: gearsim bearings).",
        ),
    ] = None,
    bearing: Annotated[
        str | None, typer.Option("--bearing", hidden=True, help="Deprecated: --bearing-type.")
    ] = None,
    n_balls: Annotated[
        int | None, typer.Option("--n-balls", help="Rolling elements per row [-].")
    ] = None,
    ball_mm: Annotated[float | None, typer.Option("--ball-mm", help="Ball diameter [mm].")] = None,
    pitch_mm: Annotated[
        float | None, typer.Option("--pitch-mm", help="Pitch diameter [mm].")
    ] = None,
    contact_deg: Annotated[
        float | None,
        typer.Option("--contact-deg", help="Contact angle of a custom bearing [deg] (default 0)."),
    ] = None,
    plots: Annotated[
        Path | None, typer.Option("--plots", help="Write diagnostic plots into this folder.")
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the result as JSON.")] = False,
    method: Annotated[
        str,
        typer.Option(
            "--method",
            help="verdict (gearsim's chain) or benchmark (Smith & Randall 2015: raw SES, "
            "cepstral SES, AR residual kurtogram band SES).",
        ),
    ] = "verdict",
    blocks: Annotated[
        str,
        typer.Option(
            "--blocks",
            help="auto (records longer than 2^21 samples are diagnosed by up to 8 blocks "
            "spread over the whole record, each by --method, fused by majority), N (up to N "
            "blocks, any length) or off (the first 2^21 samples only; a note on stderr says "
            "so when the record is longer).",
        ),
    ] = "auto",
    block_s: Annotated[
        float | None,
        typer.Option(
            "--block-s", help="Length of one block [s] (default: 2^20 samples, 21.8 s at 48 kHz)."
        ),
    ] = None,
    tacho: Annotated[
        str | None,
        typer.Option(
            "--tacho",
            help="Channel of the file holding a tacho (pulses): the speed is taken from it, "
            "and a record whose speed changes by more than 1 % is order-tracked.",
        ),
    ] = None,
    tacho_pulses_per_rev: Annotated[
        float,
        typer.Option(
            "--tacho-pulses-per-rev",
            help="Tacho pulses per revolution of the shaft that carries the bearing [-].",
        ),
    ] = 1.0,
    csv_out: Annotated[
        Path | None,
        typer.Option(
            "--csv", help="Write one summary row per file and channel into this CSV file."
        ),
    ] = None,
    progress: Annotated[
        bool,
        typer.Option(
            "--progress/--no-progress",
            help="Show a progress bar on stderr for records diagnosed in blocks (over 1 s).",
        ),
    ] = True,
    model: Annotated[
        Path | None,
        typer.Option(
            "--model",
            help="A model file from 'gearsim train': its class and probabilities are "
            "reported beside the rule-based verdict (in the JSON, verdict is the model's "
            "class and rule_verdict the rule-based one).",
        ),
    ] = None,
) -> None:
    """Run whitening, fast kurtogram and envelope analysis; name the likeliest bearing fault.

    Several files are diagnosed one after the other; a file that cannot be diagnosed is
    reported (and gets a row with its error in --csv) while the others go on.

    Example: gearsim diagnose 12k_Drive_End_IR007_0_105.mat --json
    """
    import json

    from gearsim.diagnostics.checks import finite_positive, sampling_rate
    from gearsim.progress import progress_bar

    if method not in ("verdict", "benchmark"):
        fail(f"--method must be verdict or benchmark, got {method!r}")
    plan = replace(_block_plan(blocks, block_s), progress=progress)
    if plots is not None:
        check_output_folder(plots, what="--plots")
    if csv_out is not None:
        check_output_path(csv_out, what="--csv")
    if fs is not None:
        sampling_rate(fs, "--fs")
    if shaft_hz is not None:
        finite_positive(shaft_hz, "--shaft-hz", unit="Hz")
    finite_positive(tacho_pulses_per_rev, "--tacho-pulses-per-rev", unit="pulses per revolution")
    if bearing is not None:
        if bearing_type is not None:
            fail("give --bearing-type, not also its deprecated name --bearing")
        typer.echo("note: --bearing is deprecated; use --bearing-type", err=True)
    preset = bearing_type if bearing_type is not None else bearing
    _check_bearing_options(preset, n_balls, ball_mm, pitch_mm, contact_deg)
    ball_m = None if ball_mm is None else ball_mm * 1e-3
    custom = (n_balls, ball_m, None if pitch_mm is None else pitch_mm * 1e-3)
    contact_deg = 0.0 if contact_deg is None else contact_deg
    loaded = None
    if model is not None:
        from gearsim.learn.model_file import load_model

        loaded = load_model(model)
    request = _Request(
        fs, channel, shaft_hz, preset, custom, contact_deg, plots, method, plan, tacho,
        tacho_pulses_per_rev, loaded,
    )  # fmt: skip
    docs: list[Any] = []
    rows: list[dict[str, Any]] = []
    n_failed = 0
    # Several files: a bar on stderr from the first second on (stdout keeps the results).
    with progress_bar(
        len(files), "files", unit="file", delay=1.0, disable=not progress or len(files) == 1
    ) as bar:
        for file in files:
            n_failed += _diagnose_into(file, request, files, channel, as_json, csv_out, docs, rows)
            bar.update()
    if as_json:
        typer.echo(json.dumps(_clean(docs[0] if len(docs) == 1 else docs), indent=2))
    if csv_out is not None:
        _write_csv(csv_out, rows)
        typer.echo(f"wrote {csv_out} ({len(rows)} rows)", err=True)
    if n_failed == len(files):
        fail("no file could be diagnosed")
    if n_failed:
        raise typer.Exit(1)


def _diagnose_into(
    file: Path,
    request: _Request,
    files: list[Path],
    channel: str | None,
    as_json: bool,
    csv_out: Path | None,
    docs: list[Any],
    rows: list[dict[str, Any]],
) -> int:
    """Diagnose one of ``files``: its tables printed (or its JSON kept in ``docs``), its
    summary rows added to ``rows``; 1 when it could not be diagnosed, else 0. With a
    single file, its failure ends the command with its one-line error."""
    try:
        outputs = _diagnose_file(file, request, several_files=len(files) > 1)
    except GearsimError as exc:
        if len(files) == 1:
            raise
        typer.echo(f"error: {exc}", err=True)
        rows.append({"file": str(file), "error": str(exc)})
        docs.append({"file": str(file), "error": str(exc)})
        return 1
    failed = all("error" in out for out in outputs)
    if failed and len(files) == 1 and csv_out is None:
        _emit(file, outputs, channel, as_json, docs)
        fail(f"{file.name}: no channel could be diagnosed")
    _emit(file, outputs, channel, as_json, docs)
    rows.extend(_summary_row(file, out) for out in outputs)
    return int(failed)


@dataclass(frozen=True)
class _Request:
    """The options of one ``diagnose`` call that apply to every file."""

    fs: float | None
    channel: str | None
    shaft_hz: float | None
    preset: str | None
    custom: tuple[int | None, float | None, float | None]
    contact_deg: float
    plots: Path | None
    method: str
    plan: _BlockPlan
    tacho: str | None
    tacho_pulses_per_rev: float
    model: Any = None  # a gearsim.learn ModelFile, or None


def _diagnose_file(file: Path, req: _Request, *, several_files: bool) -> list[dict[str, Any]]:
    """Every requested channel of one file, as the JSON-ready dictionaries printed."""
    from gearsim.io.recordings import read_all_channels, read_recording

    if req.channel == "all":
        recs = read_all_channels(file, fs=req.fs)
    else:
        recs = (read_recording(file, channel=req.channel, fs=req.fs),)
    tacho_rec = None
    if req.tacho is not None:
        tacho_rec = read_recording(file, channel=req.tacho, fs=req.fs)
    plots = req.plots
    if plots is not None and several_files:
        plots = plots / re.sub(r"[^\w.-]+", "_", file.stem)
    outputs: list[dict[str, Any]] = []
    for rec in recs:
        try:
            outputs.append(_diagnose_channel(file, rec, req, plots, len(recs), tacho_rec))
        except GearsimError as exc:
            if len(recs) == 1:
                raise
            outputs.append({"file": str(file), "channel": rec.channel, "error": str(exc)})
    return outputs


def _emit(
    file: Path, outputs: list[dict[str, Any]], channel: str | None, as_json: bool, docs: list
) -> None:
    """Print a file's text tables, or keep its JSON document for the end."""
    if as_json:
        docs.append(outputs[0] if channel != "all" else {"file": str(file), "channels": outputs})
        return
    for out in outputs:
        _print_table(file, out)


_CSV_COLUMNS = (
    "file",
    "channel",
    "verdict",
    "reason",
    "candidates",
    *(f"log10_p_{f}" for f in ("outer", "inner", "ball", "cage")),
    "margin_decades",
    "shaft_hz",
    "speed_source",
    "speed_path",
    "speed_variation",
    "order_tracked",
    "band_center_hz",
    "band_width_hz",
    "bearing",
    "warning",
    "error",
)


def _summary_row(file: Path, out: dict[str, Any]) -> dict[str, Any]:
    """One row of ``--csv`` for a channel's result (or its error)."""
    row: dict[str, Any] = {"file": str(file), "channel": out.get("channel", "")}
    if "error" in out:
        row["error"] = out["error"]
        return row
    v = out["_verdict"]
    cands = [c for c in v.candidates if c.detected]
    path = out["speed_path"]
    row.update(
        verdict=out["verdict"],
        reason=v.reason,
        candidates="; ".join(f"{c.family} {c.log10_p:.1f}" for c in cands),
        margin_decades=(f"{cands[0].margin_decades:.1f}" if cands else ""),
        shaft_hz=f"{out['shaft_hz']:.4f}",
        speed_source=v.speed.source if v.speed is not None else "",
        speed_path=path["source"],
        speed_variation=("" if path["variation"] is None else f"{path['variation']:.4f}"),
        order_tracked=path["order_tracked"],
        band_center_hz=f"{v.band_center_frequency_hz:.0f}",
        band_width_hz=f"{v.band_bandwidth_hz:.0f}",
        bearing=out["bearing"],
        warning=path["warning"],
    )
    for c in v.candidates:
        row[f"log10_p_{c.family}"] = f"{c.log10_p:.2f}"
    return row


def _write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    """The summary rows, written atomically (a failed write leaves no half file)."""
    import csv
    import io

    from gearsim.atomic_files import atomic_write_text

    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=_CSV_COLUMNS, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for row in rows:
        w.writerow({k: row.get(k, "") for k in _CSV_COLUMNS})
    atomic_write_text(path, buf.getvalue())


def _check_bearing_options(
    preset: str | None,
    n_balls: int | None,
    ball_mm: float | None,
    pitch_mm: float | None,
    contact_deg: float | None,
) -> None:
    """Refuse, naming the option, a bearing preset or custom geometry that cannot be used.

    Parameters
    ----------
    preset : str or None
        ``--bearing-type``, a key of ``BEARING_PRESETS``.
    n_balls : int or None
        ``--n-balls`` [-].
    ball_mm, pitch_mm : float or None
        ``--ball-mm`` and ``--pitch-mm`` [mm].
    contact_deg : float or None
        ``--contact-deg`` [deg].
    """
    import math

    from gearsim.physics.bearing_kinematics import BEARING_PRESETS, bearing_preset

    custom = (n_balls, ball_mm, pitch_mm)
    if preset is not None:
        try:
            bearing_preset(preset)  # case, spaces, dashes and seal suffixes ignored
        except GearsimError:
            fail(
                f"--bearing-type: unknown bearing preset {preset!r}; allowed: "
                f"{', '.join(BEARING_PRESETS)}"
            )
        if any(v is not None for v in custom):
            fail("give --bearing-type or --n-balls, --ball-mm and --pitch-mm, not both")
    if not all(v is not None for v in custom):
        if any(v is not None for v in custom):
            fail("give all of --n-balls, --ball-mm and --pitch-mm for a custom bearing")
        if contact_deg is not None:
            fail("--contact-deg needs a custom bearing: --n-balls, --ball-mm and --pitch-mm")
        return
    if n_balls is not None and n_balls < 1:
        fail(f"--n-balls must be a whole number >= 1, got {n_balls}")
    for name, value in (("--ball-mm", ball_mm), ("--pitch-mm", pitch_mm)):
        if value is None or not (math.isfinite(value) and value > 0):
            fail(f"{name} must be finite and > 0 mm, got {value:g}")
    if ball_mm is not None and pitch_mm is not None and not ball_mm < pitch_mm:
        fail(f"--ball-mm must be smaller than --pitch-mm ({pitch_mm:g} mm), got {ball_mm:g}")
    if contact_deg is not None and not (math.isfinite(contact_deg) and 0 <= contact_deg < 90):
        fail(f"--contact-deg must be in [0, 90) deg, got {contact_deg:g}")


def _diagnose_channel(
    file: Path,
    rec: Any,
    req: _Request,
    plots: Path | None,
    n_channels: int,
    tacho_rec: Any,
) -> dict[str, Any]:
    """Verdict of one channel, as the JSON-ready dictionary the command prints."""
    from gearsim.diagnostics import verdict as verdict_module
    from gearsim.diagnostics.checks import MIN_VERDICT_SAMPLES, signal
    from gearsim.diagnostics.long_record import BLOCK_METHODS
    from gearsim.io.recordings import resolve_bearing

    if rec.fs_hz is None or not rec.fs_hz > 0:
        fail(f"{file.name}: the sampling rate is not in the file; pass --fs HZ")
    # --shaft-hz overrides (checked, used as given); a stored speed is checked and replaced
    # by the signal's when they differ by more than 1 %; none: estimated from the signal.
    stated = req.shaft_hz if req.shaft_hz is not None else rec.shaft_hz
    trust = req.shaft_hz is not None
    geom, bearing_source = resolve_bearing(
        rec,
        preset=req.preset,
        n_balls=req.custom[0],
        ball_diameter_m=req.custom[1],
        pitch_diameter_m=req.custom[2],
        contact_angle_deg=req.contact_deg,
    )
    where = f"{file.name}: channel {rec.channel}"
    try:
        x = signal(rec.signal, where, min_samples=MIN_VERDICT_SAMPLES, refuse_constant=True)
    except GearsimError as exc:
        others = [c for c in rec.channels if c != rec.channel]
        if n_channels == 1 and others:
            hint = f"; other channels: {', '.join(others)} (pass --channel NAME or all)"
            raise DataFileError(f"{exc}{hint}") from None
        raise
    fs = float(rec.fs_hz)
    x, fs, stated, trust, path = _speed_path(where, rec, x, fs, stated, trust, req, tacho_rec)
    plan, method = req.plan, req.method
    top = verdict_module.MAX_SAMPLES
    if plan.mode == "n" or (plan.mode == "auto" and x.size > top):
        out = _diagnose_blocks(
            file, rec, x, fs, stated, trust, geom, bearing_source, plots, n_channels, plan,
            method,
        )  # fmt: skip
        return _with_model({**out, "speed_path": path}, x, fs, req.model, where)
    if plan.block_s is not None:
        # --blocks auto on a record short enough to be diagnosed whole: --block-s is
        # checked as it would be used, and the note on stderr says it was not.
        _block_samples(plan, fs, stated, x.size)
        typer.echo(
            f"note: {where}: --block-s unused: {x.size} samples are diagnosed whole "
            f"(--blocks auto divides records longer than {top}; --blocks N always does)",
            err=True,
        )
    if x.size > top:
        # --blocks off on a long record: say on stderr (stdout keeps the result alone) how
        # much of it the verdict saw; the JSON has n_samples and record_samples.
        typer.echo(
            f"note: {where}: only the first {top} samples ({top / fs:.1f} s) of "
            f"{x.size} ({x.size / fs:.1f} s) were diagnosed (--blocks off)",
            err=True,
        )
    try:
        v = BLOCK_METHODS[method](x, fs, stated, geom, trust_speed=trust)
    except (GearsimError, ValueError) as exc:
        raise DataFileError(f"{where}: {_speed_named(str(exc), trust, rec)}") from None
    speed = float(v.frequencies.shaft_hz)
    written: list[str] = []
    if plots is not None:
        written = _write_plots(_plot_folder(plots, rec, n_channels), rec, v, speed)
    out = {
        **_channel_fields(file, rec, speed, method, geom, bearing_source, written),
        **v.to_dict(),
        "speed_path": path,
        "record_samples": int(x.size),
        "_verdict": v,
    }
    return _with_model(out, x, fs, req.model, where)


def _with_model(out: dict[str, Any], x: Any, fs: float, model: Any, where: str) -> dict[str, Any]:
    """A channel's result with the model's class beside the rule-based verdict: ``verdict``
    becomes the model's, ``rule_verdict`` keeps the rule's. The model reads the record at
    the speed the verdict used (the stated one checked against the signal)."""
    if model is None:
        return out
    from gearsim.learn.predict import model_verdict

    try:
        mv = model_verdict(model, x, fs, out["_verdict"].frequencies)
    except ValueError as exc:
        raise DataFileError(f"{where}: model: {exc}") from None
    return {
        **out,
        "rule_verdict": out["verdict"],
        "verdict": mv.verdict,
        "probabilities": mv.probabilities,
        "model": {
            "spec_hash": model.spec_hash,
            "gearsim_version": model.gearsim_version,
            "elapsed_s": mv.elapsed_s,
        },
    }


def _speed_path(
    where: str,
    rec: Any,
    x: Any,
    fs: float,
    stated: float | None,
    trust: bool,
    req: _Request,
    tacho_rec: Any,
) -> tuple[Any, float, float | None, bool, dict[str, Any]]:
    """The signal, rate and speed to diagnose with, and how the speed was obtained.

    A tacho (``--tacho CHANNEL``, or the one the file stores) gives the shaft's speed over
    the record; a change of more than 1 % is order-tracked (the signal resampled at constant
    shaft angle, :mod:`gearsim.diagnostics.varying_speed`). Without one, the two halves of
    the record are compared; a change found there is warned about on stderr.
    """
    from dataclasses import asdict

    from gearsim.diagnostics.order_tracking import tacho_pulse_times
    from gearsim.diagnostics.varying_speed import signal_speed_path, tacho_tracked

    tacho, revs, source = None, 1.0, ""
    if tacho_rec is not None:
        tacho = tacho_rec.signal
        revs, source = 1.0 / req.tacho_pulses_per_rev, f"tacho (channel {tacho_rec.channel})"
        if tacho_rec.fs_hz != rec.fs_hz or tacho.size != x.size:
            fail(f"{where}: --tacho {req.tacho} is not sampled as the signal is")
    elif rec.tacho is not None and rec.tacho.size == x.size:
        tacho, revs, source = rec.tacho, rec.tacho_revs_per_pulse, "tacho (stored in the file)"
    if tacho is not None and not trust:
        try:
            x, fs, mean_hz, path = tacho_tracked(
                x, fs, tacho_pulse_times(tacho, fs), revs, source=source
            )
        except ValueError as exc:
            if tacho_rec is not None:
                fail(f"{where}: --tacho {req.tacho} gives no speed: {exc}")
            typer.echo(
                f"note: {where}: the stored tacho gives no speed ({exc}); not used", err=True
            )
        else:
            if path.order_tracked:
                typer.echo(
                    f"note: {where}: the speed changes by {100 * path.variation:.1f} % over the "
                    f"record (from the {source}); diagnosed after order tracking at the mean "
                    f"speed {mean_hz:.3f} Hz",
                    err=True,
                )
            return x, fs, mean_hz, True, _clean(asdict(path))
    named = "--shaft-hz" if trust else ("signal" if stated is None else "stated, checked")
    path = signal_speed_path(x[: 2**21], fs, stated, named)
    if path.warning:
        typer.echo(f"warning: {where}: {path.warning}", err=True)
    return x, fs, stated, trust, _clean(asdict(path))


def _speed_named(message: str, trust: bool, rec: Any) -> str:
    """A library refusal with ``shaft_speed_hz`` named as the CLI user knows the speed.

    Parameters
    ----------
    message : str
        The library's one-line message.
    trust : bool
        The speed is ``--shaft-hz`` (True), or the file's or none (False).
    rec : Recording
        The recording, for where a stored speed came from (``shaft_source``).

    Returns
    -------
    str
        The message naming ``--shaft-hz``, or, for the file's speed, naming the shaft speed,
        where it came from and that ``--shaft-hz`` overrides it.
    """
    if trust or rec.shaft_hz is None:
        return option_message(message, {"shaft_speed_hz": "--shaft-hz"})
    named = option_message(message, {"shaft_speed_hz": "shaft speed"})
    if named != message:
        source = rec.shaft_source or "the file"
        named += f" (the speed is from {source}; --shaft-hz overrides it)"
    return named


def _plot_folder(plots: Path, rec: Any, n_channels: int) -> Path:
    """Where a channel's figures go: ``plots`` itself, or a subfolder per channel."""
    return plots if n_channels == 1 else plots / re.sub(r"[^\w.-]+", "_", rec.channel)


def _channel_fields(
    file: Path,
    rec: Any,
    shaft_hz: float,
    method: str,
    geom: Any,
    bearing_source: str,
    written: list[str],
) -> dict[str, Any]:
    """The fields of a channel's result that describe the record, ahead of the verdict's."""
    return {
        "file": str(file),
        "layout": rec.layout,
        "channel": rec.channel,
        "channels": list(rec.channels),
        "fs_hz": rec.fs_hz,
        "fs_source": rec.fs_source,
        "shaft_hz": shaft_hz,
        "method": method,
        "bearing": geom.name,
        "bearing_source": bearing_source,
        "declared_fault": rec.fault,
        "record": rec.record.label if rec.record is not None else None,
        "plots": written,
    }


@dataclass(frozen=True)
class _BlockPlan:
    """How ``--blocks`` and ``--block-s`` ask a channel to be diagnosed."""

    mode: str  # "auto" (blocks when longer than MAX_SAMPLES), "n" (always) or "off"
    max_blocks: int  # most blocks [-]
    block_s: float | None  # block length [s]; None: DEFAULT_BLOCK_SAMPLES
    progress: bool = True  # --progress/--no-progress: the blocks' bar on stderr


def _block_plan(blocks: str, block_s: float | None) -> _BlockPlan:
    """Checked ``--blocks`` / ``--block-s`` (the same for either ``--method``)."""
    from gearsim.diagnostics.checks import finite_positive
    from gearsim.diagnostics.long_record import DEFAULT_MAX_BLOCKS

    text = blocks.strip().lower()
    if text in ("auto", "off"):
        mode, n = text, DEFAULT_MAX_BLOCKS
    elif text.isdigit() and int(text) >= 1:
        mode, n = "n", int(text)
    else:
        fail(f"--blocks must be auto, off or a whole number of blocks >= 1, got {blocks!r}")
    if block_s is not None:
        finite_positive(block_s, "--block-s", unit="s")
        if text == "off":
            fail("--block-s needs --blocks auto or N (blocks are off)")
    return _BlockPlan(mode, n, block_s)


def _block_samples(plan: _BlockPlan, fs: float, stated: float | None, n_samples: int) -> int:
    """The block length [samples] of ``plan`` at ``fs``, ``--block-s`` refused in its seconds.

    Parameters
    ----------
    plan : _BlockPlan
        The checked ``--blocks`` / ``--block-s``.
    fs : float
        Sampling rate [Hz].
    stated : float or None
        The shaft speed given or stored [Hz], if any.
    n_samples : int
        Length of the record [samples].

    Returns
    -------
    int
        Samples per block: ``--block-s`` at ``fs``, or the default.
    """
    import math

    from gearsim.diagnostics import verdict as verdict_module
    from gearsim.diagnostics.checks import MIN_REVOLUTIONS, MIN_VERDICT_SAMPLES
    from gearsim.diagnostics.long_record import DEFAULT_BLOCK_SAMPLES

    top = verdict_module.MAX_SAMPLES
    if plan.block_s is None:
        return min(DEFAULT_BLOCK_SAMPLES, top)
    b = int(round(plan.block_s * fs))
    if not MIN_VERDICT_SAMPLES <= b <= top:
        fail(
            f"--block-s {plan.block_s:g} is {b} samples at fs {fs:g} Hz; need "
            f"{MIN_VERDICT_SAMPLES} to {top} samples ({MIN_VERDICT_SAMPLES / fs:.3g} to "
            f"{top / fs:.4g} s)"
        )
    if stated is not None and b <= n_samples:
        # The library refuses it too, in samples; here in the seconds of --block-s.
        need = math.ceil(MIN_REVOLUTIONS * fs / stated)
        if b < need:
            fail(
                f"--block-s {plan.block_s:g} holds {stated * b / fs:.3g} shaft revolutions at "
                f"{stated:g} Hz; need at least {MIN_REVOLUTIONS:g} (--block-s >= "
                f"{need / fs:.4g} s, {need} samples at fs {fs:g} Hz)"
            )
    return b


def _diagnose_blocks(
    file: Path,
    rec: Any,
    x: Any,
    fs: float,
    stated: float | None,
    trust: bool,
    geom: Any,
    bearing_source: str,
    plots: Path | None,
    n_channels: int,
    plan: _BlockPlan,
    method: str,
) -> dict[str, Any]:
    """Block verdicts of one channel (:func:`gearsim.diagnostics.block_verdicts`), as a dict.

    Each block is analysed by ``method`` (``verdict`` or ``benchmark``). The evidence fields
    (families, bands, speed, ...) are those of the strongest block; ``verdict`` is the fused
    one, ``blocks`` lists every block's start and verdict.
    """
    from gearsim.diagnostics.long_record import BLOCK_METHODS, block_starts, block_verdicts
    from gearsim.progress import progress_bar

    where = f"{file.name}: channel {rec.channel}"
    b = _block_samples(plan, fs, stated, x.size)
    n_blocks = len(block_starts(x.size, min(b, x.size), plan.max_blocks))
    # On stderr, from the first second on: stdout keeps the text or JSON result alone.
    with progress_bar(
        n_blocks, f"{rec.channel}: blocks", unit="block", delay=1.0, disable=not plan.progress
    ) as bar:
        try:
            r = block_verdicts(
                x,
                fs,
                stated,
                geom,
                block_samples=b,
                max_blocks=plan.max_blocks,
                progress=bar.update,
                method=method,
                trust_speed=trust,
            )
        except (GearsimError, ValueError) as exc:
            raise DataFileError(f"{where}: {_speed_named(str(exc), trust, rec)}") from None
    k = r.strongest_block
    best = r.blocks[k]
    written: list[str] = []
    if plots is not None:
        # The block verdicts keep no spectra: the strongest block's analysis is run again.
        i = r.start_samples[k]
        analyse = BLOCK_METHODS[method]
        full = analyse(x[i : i + r.block_samples], fs, stated, geom, trust_speed=trust)
        folder = _plot_folder(plots, rec, n_channels)
        written = _write_plots(folder, rec, full, float(full.frequencies.shaft_hz))
    speed = float(best.frequencies.shaft_hz)
    return {
        **_channel_fields(file, rec, speed, method, geom, bearing_source, written),
        **best.to_dict(),
        "verdict": r.verdict,
        "elapsed_s": r.elapsed_s,
        "record_samples": r.record_samples,
        "block_samples": r.block_samples,
        "block_duration_s": r.block_duration_s,
        "block_counts": dict(r.counts),
        "evidence_block": k,
        "fused_false_alarm_bound": r.fused_false_alarm_bound,
        "blocks": [
            {
                "start_s": t,
                "verdict": v.verdict,
                "shaft_hz": float(v.frequencies.shaft_hz),
                "smallest_p": min(f.combined_p for f in v.families),
                "smallest_p_family": min(v.families, key=lambda f: f.combined_p).family,
            }
            for t, v in zip(r.start_s, r.blocks, strict=True)
        ],
        "_verdict": best,
        "_blocks": r,
    }


def _print_blocks(out: dict[str, Any]) -> None:
    """The per-block table and the fused outcome of a block diagnosis."""
    r = out["_blocks"]
    typer.echo(
        f"blocks: {len(r.blocks)} of {r.block_samples} samples ({r.block_duration_s:.1f} s) "
        f"spread over {r.record_samples / r.fs_hz:.1f} s; false-alarm {r.false_alarm:g} per "
        "block"
    )
    typer.echo(f"{'block':>5} {'start s':>9} {'shaft Hz':>9}  {'verdict':<10} smallest p")
    for j, b in enumerate(out["blocks"]):
        typer.echo(
            f"{j + 1:5d} {b['start_s']:9.1f} {b['shaft_hz']:9.3f}  {b['verdict']:<10} "
            f"{b['smallest_p']:.1e} ({b['smallest_p_family']})"
        )
    seen = ", ".join(f"{k} {n}" for k, n in r.counts.items() if n)
    typer.echo(
        f"block counts: {seen} (a fault is named by a strict majority of blocks and no other "
        f"family; fused false-alarm <= {r.fused_false_alarm_bound:.1e} for independent blocks)"
    )


def _print_table(file: Path, out: dict[str, Any]) -> None:
    if "error" in out:
        typer.echo(f"{file.name}: channel {out['channel']}: not diagnosed: {out['error']}")
        return
    v = out["_verdict"]
    f = v.frequencies
    typer.echo(
        f"{file.name}: {out['layout']} layout, channel {out['channel']} "
        f"(of {', '.join(out['channels'])}), fs {out['fs_hz']:g} Hz from {out['fs_source']}, "
        f"shaft {out['shaft_hz']:.3f} Hz, bearing {out['bearing']} from {out['bearing_source']}"
    )
    if "_blocks" in out:
        k = out["evidence_block"]
        typer.echo(
            f"evidence below: block {k + 1} of {len(out['blocks'])} (start "
            f"{out['blocks'][k]['start_s']:.1f} s), the strongest; its own verdict "
            f"{v.verdict}"
        )
    if v.speed is not None:
        typer.echo(f"speed: {v.speed.reason}")
    path = out.get("speed_path") or {}
    if path.get("order_tracked"):
        typer.echo(
            f"speed path: {path['source']}: changes by {100 * path['variation']:.1f} % over the "
            f"record; order-tracked, analysed at the mean speed {path['mean_shaft_hz']:.3f} Hz"
        )
    elif path:
        var = path.get("variation")
        over = "over the record" if path.get("mean_shaft_hz") else "between the two halves"
        change = "" if var is None else f", speed change {over} {100 * var:.1f} %"
        typer.echo(f"speed path: {path['source']}{change}")
    if path.get("warning"):
        typer.echo(f"warning: {path['warning']}")
    typer.echo(
        f"fault frequencies [Hz]: BPFO {f.bpfo_hz:.2f}  BPFI {f.bpfi_hz:.2f}  "
        f"BSF {f.bsf_hz:.2f}  FTF {f.ftf_hz:.2f}"
    )
    typer.echo(
        f"kurtogram band: {v.band_center_frequency_hz:.0f} Hz centre, "
        f"{v.band_bandwidth_hz:.0f} Hz wide, kurtosis {v.band_kurtosis:.2f}; "
        f"AR order {v.ar_order}; line threshold {v.threshold_db:.1f} dB; "
        f"false-alarm {v.false_alarm:g} over {v.n_tests} tests"
    )
    # Families in the verdict's order (beyond noise first, best margin first), each with the
    # spectrum where its evidence is strongest.
    by_name = {fam.family: fam for fam in v.families}
    typer.echo(
        f"{'family':<7} {'beyond noise':<12} {'log10 p':>8} {'margin':>7} {'lines':>5} "
        f"{'sidebands':>9}  {'strongest in':<24} significant lines (found Hz / prominence dB)"
    )
    for c in v.candidates:
        fam = by_name[c.family]
        lines = [e for e in fam.harmonics + fam.sidebands if e.significant]
        ev = ", ".join(f"{e.label} {e.found_hz:.1f}/{e.prominence_db:.1f}" for e in lines[:6])
        margin = "-" if not c.detected else f"{c.margin_decades:.1f}"
        typer.echo(
            f"{c.family:<7} {'yes' if c.detected else 'no':<12} {c.log10_p:8.1f} {margin:>7} "
            f"{fam.n_significant_harmonics:5d} {fam.n_significant_sidebands:9d}  "
            f"{(c.spectrum or fam.spectrum):<24} {ev}"
        )
    typer.echo(
        "(beyond noise: its lines pass the false-alarm level; margin: decades by which it "
        "explains the evidence better than its closest rival)"
    )
    if v.reason:
        typer.echo(f"why: {v.reason}")
    if "_blocks" in out:
        _print_blocks(out)
    if "rule_verdict" in out:
        p = ", ".join(f"{k} {v:.3f}" for k, v in out["probabilities"].items())
        typer.echo(f"rule-based verdict: {out['rule_verdict']}")
        typer.echo(f"model verdict: {out['verdict']} (probabilities: {p})")
        _print_written(out)
        return
    typer.echo(f"verdict: {out['verdict']}")
    _print_written(out)


def _print_written(out: dict[str, Any]) -> None:
    """The plot files a channel's result wrote."""
    for w in out["plots"]:
        typer.echo(f"wrote {w}")


def _write_plots(folder: Path, rec: Any, v: Any, speed: float) -> list[str]:
    from gearsim.plotting.diagnostics import (
        plot_envelope_spectrum,
        plot_filtered_signal,
        plot_kurtogram,
    )

    folder.mkdir(parents=True, exist_ok=True)
    # The kurtogram the verdict used (its own band limits), never a recomputed one.
    kg = next(iter(v.kurtograms.values()))
    named = v.verdict in v.FAMILY_NAMES
    spectrum = v.family(v.verdict).spectrum if named else next(iter(v.spectra))
    out = []
    unit = getattr(rec, "unit", "") or "unit"
    figs = {
        "kurtogram.png": plot_kurtogram(kg),
        "envelope_spectrum.png": plot_envelope_spectrum(
            v.spectra[spectrum], v.frequencies, fault=v.verdict if named else None, unit=unit
        ),
        # Half a second: on a record of seconds the impulses would merge into one band.
        "filtered_signal.png": plot_filtered_signal(kg, duration_s=0.5, unit=unit),
    }
    import matplotlib.pyplot as plt

    from gearsim.atomic_files import atomic_savefig

    for name, ax in figs.items():
        fig = ax.figure
        path = folder / name
        atomic_savefig(fig, path, dpi=110)
        plt.close(fig)
        out.append(str(path))
    return out


def register(app: typer.Typer) -> None:
    """Add ``diagnose`` to ``app``."""
    app.command("diagnose")(diagnose)
