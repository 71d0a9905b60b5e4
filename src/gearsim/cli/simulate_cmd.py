"""``gearsim simulate``, ``gearsim modes`` and ``gearsim config``."""

from __future__ import annotations

import re
import typing
from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any

import typer

from gearsim.cli.common import build_config, fail, friendly_errors
from gearsim.config.models import FaultKind, SensorConfig
from gearsim.io.signal_files import SIGNAL_EXTENSIONS, check_output_path

FaultChoice = StrEnum("FaultChoice", {k: k for k in typing.get_args(FaultKind)})  # type: ignore[misc]
DirectionChoice = StrEnum(  # type: ignore[misc]
    "DirectionChoice",
    {k: k for k in typing.get_args(SensorConfig.model_fields["direction"].annotation)},
)

_FORMATS = ", ".join(SIGNAL_EXTENSIONS)

# The options every command that builds a configuration shares.
PresetOpt = Annotated[str, typer.Option("--preset", help="Base preset (see `gearsim presets`).")]
ConfigOpt = Annotated[
    Path | None,
    typer.Option("--config", "-c", help="TOML file over the preset (see `gearsim config`)."),
]
SetOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        metavar="PATH=VALUE",
        help="Set any config field, repeatable, applied last: --set fault.width_m=0.6e-3 "
        "--set bearings.2.clearance_m=2e-6 (bearings.*.clearance_m: every bearing; SI "
        "units as in `gearsim config`; an empty value unsets an optional field).",
    ),
]


@friendly_errors
def simulate(
    out: Annotated[
        Path,
        typer.Option(
            "--out", "-o", help=f"Output file; its extension picks the format: {_FORMATS}."
        ),
    ],
    preset: PresetOpt = "unsw",
    config: ConfigOpt = None,
    fault: Annotated[
        FaultChoice | None,
        typer.Option("--fault", help="Localised spall: on the outer or inner race, or a ball."),
    ] = None,
    fault_bearing: Annotated[
        str | None,
        typer.Option(
            "--fault-bearing",
            metavar="NAME",
            help="Bearing with the spall, by the rig's name or number: unsw 1, 2 on the input "
            "shaft, 3, 4 on the output shaft (default 2); cwru DE or FE (default DE); needs "
            "a fault.",
        ),
    ] = None,
    fault_width_mm: Annotated[
        float | None,
        typer.Option(
            "--fault-width-mm",
            help="Spall width along the rolling direction [mm] (default 0.8 on a race, 0.5 "
            "on a ball); needs a fault.",
        ),
    ] = None,
    output_shaft_hz: Annotated[
        float | None,
        typer.Option(
            "--output-shaft-hz",
            "--shaft-hz",
            help="Speed of the rig's reference shaft [Hz]: on unsw the output (gear) shaft "
            "(default 10; bearings 3, 4 turn with it, bearings 1, 2 with the input shaft); "
            "on cwru, mfpt and single-bearing the one shaft.",
        ),
    ] = None,
    load_torque_nm: Annotated[
        float | None,
        typer.Option("--load-torque-nm", help="Load torque at the output [N m] (default 50)."),
    ] = None,
    fs: Annotated[
        float | None,
        typer.Option("--fs", help="Sampling rate [Hz] (default 48000)."),
    ] = None,
    n_samples: Annotated[
        int | None,
        typer.Option("--n-samples", help="Record length [samples] (default 65536)."),
    ] = None,
    duration_s: Annotated[
        float | None,
        typer.Option("--duration-s", help="Record length [s], instead of --n-samples."),
    ] = None,
    sensor_bearing: Annotated[
        list[str] | None,
        typer.Option(
            "--sensor-bearing",
            metavar="NAME",
            help="Bearing housing that carries the accelerometer, by name or number "
            "(default: the faulty bearing, else 2 on unsw, the first bearing elsewhere). "
            "Repeatable: --sensor-bearing DE --sensor-bearing FE records one channel per "
            "bearing (unsw: bearing1, bearing2; cwru: DE, FE) from the same run.",
        ),
    ] = None,
    sensor_direction: Annotated[
        DirectionChoice | None,
        typer.Option(
            "--sensor-direction",
            help="Accelerometer axis: vertical (the casing resonance) or horizontal "
            "(the pedestal).",
        ),
    ] = None,
    snr_db: Annotated[
        float | None,
        typer.Option("--snr-db", help="Signal-to-noise power ratio [dB] (default 20)."),
    ] = None,
    seed: Annotated[
        int | None, typer.Option("--seed", help="Seed of every random term [-] (default 0).")
    ] = None,
    sets: SetOpt = None,
    quiet: Annotated[
        bool, typer.Option("--quiet", "-q", help="No progress bar, no summary line.")
    ] = False,
    progress: Annotated[
        bool,
        typer.Option(
            "--progress/--no-progress", help="Show a progress bar on stderr (runs over 1 s)."
        ),
    ] = True,
    speed_hz: Annotated[float | None, typer.Option("--speed-hz", hidden=True)] = None,
    load_nm: Annotated[float | None, typer.Option("--load-nm", hidden=True)] = None,
    bearing: Annotated[int | None, typer.Option("--bearing", hidden=True)] = None,
) -> None:
    """Simulate one signal of the gearbox and write it to a file.

    The configuration is the preset, then --config, then the options below, then every
    --set. Every field and its unit: `gearsim config`; one field: `gearsim config --explain
    fault.width_m`.

    \b
    Examples:
      gearsim simulate --fault outer --out outer.h5
      gearsim simulate --fault inner --fault-bearing 3 --duration-s 2 --out inner.npz
      gearsim simulate --config case.toml --set solver.substeps=4 --fs 96000 --out case.mat
    """
    if out.suffix.lower() not in SIGNAL_EXTENSIONS:
        ext = out.suffix or "(none)"
        fail(f"--out: unsupported extension {ext!r}; use one of {_FORMATS}")
    check_output_path(out, what="--out")
    if bearing is not None:
        fail("--bearing: in `simulate` the faulty bearing is --fault-bearing NAME")
    if n_samples is not None and duration_s is not None:
        fail("give --n-samples or --duration-s, not both")
    if speed_hz is not None and output_shaft_hz is None:
        output_shaft_hz = speed_hz  # the 0.1 name, kept working
    if load_nm is not None and load_torque_nm is None:
        load_torque_nm = load_nm
    if fault_width_mm is not None and 0 < fault_width_mm < 0.02:
        fail(
            f"--fault-width-mm: must be at least 0.02 mm (got {fault_width_mm:g} mm): a "
            "narrower spall is smaller than the Hertzian contact ellipse and leaves no "
            "signature; the option is in millimetres (0.8 for a 0.8 mm spall)"
        )
    options: dict[str, Any] = {
        "fault.kind": fault.value if fault is not None else None,
        "fault.bearing": fault_bearing,
        "fault.width_m": fault_width_mm * 1e-3 if fault_width_mm is not None else None,
        "operating.output_speed_hz": output_shaft_hz,
        "operating.load_torque_nm": load_torque_nm,
        "sampling.fs_hz": fs,
        "sampling.n_samples": n_samples,
        "sampling.duration_s": duration_s,
        "sensor.bearing": (
            sensor_bearing[0] if sensor_bearing and len(sensor_bearing) == 1 else None
        ),
        "sensor.direction": sensor_direction.value if sensor_direction is not None else None,
        "sensors": _channels(sensor_bearing, sensor_direction),
        "noise.snr_db": snr_db,
        "seed": seed,
    }
    cfg = _build_naming_options(preset, config, options, sets)
    if cfg.fault.kind == "none":
        for name, value in (
            ("--fault-bearing", fault_bearing),
            ("--fault-width-mm", fault_width_mm),
        ):
            if value is not None:
                fail(f"{name}: there is no fault to apply it to; add --fault outer|inner|ball")

    from gearsim.io.signal_files import write_signal
    from gearsim.simulate import simulate as run

    signal = run(cfg, progress=progress and not quiet)
    write_signal(signal, out)
    if not quiet:
        m = signal.metadata
        if cfg.sensors is None:
            where = f"sensor on bearing {m['sensor_bearing']} ({cfg.sensor.direction})"
        else:
            where = "channels " + ", ".join(
                f"{c.channel_name} (bearing {c.bearing}, {c.direction})" for c in cfg.channels
            )
        typer.echo(
            f"wrote {out}: {signal.acceleration.shape[0]} samples at {signal.fs:g} Hz "
            f"({signal.duration_s:.3f} s), fault {cfg.fault.kind}, {where}, SNR "
            f"{m['achieved_snr_db']:.2f} dB, {m['wall_time_s']:.2f} s wall"
        )


def _channels(
    bearings: list[str] | None, direction: DirectionChoice | None
) -> list[dict[str, Any]] | None:
    """``sensors`` for ``--sensor-bearing`` given more than once (None for once or never)."""
    if not bearings or len(bearings) == 1:
        return None
    axis = direction.value if direction is not None else "vertical"
    return [{"bearing": b, "direction": axis} for b in bearings]


# The field each named option of `simulate` sets, for its error messages.
_OPTION_OF_FIELD = {
    "fault.kind": "--fault",
    "fault.bearing": "--fault-bearing",
    "fault.width_m": "--fault-width-mm",
    "operating.output_speed_hz": "--output-shaft-hz",
    "operating.load_torque_nm": "--load-torque-nm",
    "sampling.fs_hz": "--fs",
    "sampling.n_samples": "--n-samples",
    "sampling.duration_s": "--duration-s",
    "sensor.bearing": "--sensor-bearing",
    "sensor.direction": "--sensor-direction",
    "sensors": "--sensor-bearing",
    "noise.snr_db": "--snr-db",
    "seed": "--seed",
}


def _build_naming_options(
    preset: str, config: Path | None, options: dict[str, Any], sets: list[str] | None
) -> Any:
    """:func:`build_config`, whose refusal of a field a named option set names that option.

    Parameters
    ----------
    preset : str
        ``--preset``.
    config : Path or None
        ``--config``.
    options : dict
        Field path -> value of the named options (None: not given), in SI units.
    sets : list of str or None
        ``--set PATH=VALUE`` items.

    Returns
    -------
    SimulationConfig
        The validated configuration.
    """
    from gearsim.config import ConfigError

    build_config(preset, config)  # a bad preset or file is refused as it is
    try:
        return build_config(preset, config, options, sets)
    except ConfigError as exc:
        message = str(exc)
        field = re.sub(r"\[\d+\].*$", "", message.partition(":")[0])
        set_paths = {item.partition("=")[0].strip() for item in sets or ()}
        option = _OPTION_OF_FIELD.get(field)
        if option is None or options.get(field) is None or field in set_paths:
            raise
        fail(f"{option}: {message}")


@friendly_errors
def modes(preset: PresetOpt = "unsw", config: ConfigOpt = None, sets: SetOpt = None) -> None:
    """Print the natural frequencies [Hz] of the model linearised about its equilibrium.

    \b
    Example:
      gearsim modes --set bearings.2.clearance_m=2e-6
    """
    from gearsim.model.modal import modal_analysis

    typer.echo(modal_analysis(build_config(preset, config, sets=sets)).table())


@friendly_errors
def show_config(
    preset: PresetOpt = "unsw",
    config: ConfigOpt = None,
    sets: SetOpt = None,
    explain: Annotated[
        str | None,
        typer.Option(
            "--explain",
            metavar="FIELD",
            help="Describe one field (fault.width_m), a group (fault) or a field of every "
            "bearing (bearings.clearance_m): type, range, unit, default, description.",
        ),
    ] = None,
    schema: Annotated[
        bool, typer.Option("--schema", help="Print the JSON schema of the configuration.")
    ] = False,
) -> None:
    """Print every configuration field as TOML, with its unit and a one-line description.

    Unset optional fields (TOML has no null) are printed as comments that say what unset
    means. The output loads back with --config, and is a starting point for a config file.

    \b
    Examples:
      gearsim config > case.toml
      gearsim config --explain solver.substeps
      gearsim config --config case.toml --set fault.kind=ball
    """
    cfg = build_config(preset, config, sets=sets)
    if schema:
        import json

        from gearsim.config import SimulationConfig

        typer.echo(json.dumps(SimulationConfig.model_json_schema(), indent=2))
        return
    from gearsim.config.fields import commented_toml
    from gearsim.config.fields import explain as explain_field

    if explain is not None:
        typer.echo(explain_field(explain, cfg), nl=False)
        return
    typer.echo(commented_toml(cfg), nl=False)


def register(app: typer.Typer) -> None:
    """Add ``simulate``, ``modes`` and ``config`` to ``app``."""
    app.command("simulate")(simulate)
    app.command("modes")(modes)
    app.command("config")(show_config)
