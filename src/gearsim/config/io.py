"""Configurations to and from TOML, presets, overrides and a stable hash."""

from __future__ import annotations

import hashlib
import json
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import tomli_w
from pydantic import ValidationError

from gearsim.config.errors import ConfigError, format_validation_error
from gearsim.config.models import SimulationConfig
from gearsim.config.paths import NUMBERED, parse_path
from gearsim.config.presets import PRESET_RANGES, PRESET_SUMMARIES, PRESETS, preset

__all__ = [
    "PRESETS",
    "PRESET_RANGES",
    "PRESET_SUMMARIES",
    "as_config",
    "config_from_dict",
    "config_from_toml_dict",
    "config_hash",
    "config_to_dict",
    "config_to_toml",
    "load_config",
    "preset",
    "read_toml",
    "save_config",
    "updated",
]

# The fields of a bearing that its catalogue preset sets (``BearingConfig.preset``).
_PRESET_SETS = (
    "n_balls_per_row",
    "ball_diameter_m",
    "pitch_diameter_m",
    "contact_angle_deg",
    "hertz_constant_n_per_m1_5",
)
# Two ways to give the record length: an override that gives one clears the other.
_LENGTHS = ("n_samples", "duration_s")


def config_from_dict(
    data: Mapping[str, Any], base: SimulationConfig | None = None
) -> SimulationConfig:
    """Validate a (possibly partial) nested mapping, merged over ``base`` (default: preset).

    Raises
    ------
    ConfigError
        One line naming the offending field.
    """
    start = config_to_dict(base) if base is not None else {}
    data = _numbered_to_lists(dict(data), start or config_to_dict(SimulationConfig()))
    merged = _deep_merge(start, data)
    sampling = data.get("sampling")
    if isinstance(sampling, Mapping) and isinstance(merged.get("sampling"), dict):
        given = [k for k in _LENGTHS if sampling.get(k) is not None]
        if len(given) == 1:
            # The length is one quantity: giving it as duration_s replaces the base's
            # n_samples (and the reverse) instead of clashing with it.
            other = _LENGTHS[1 - _LENGTHS.index(given[0])]
            if other not in sampling:
                merged["sampling"] = {**merged["sampling"], other: None}
    try:
        return SimulationConfig.model_validate(merged)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc, model=SimulationConfig)) from None


def updated(config: SimulationConfig, changes: Mapping[str, Any]) -> SimulationConfig:
    """Return a validated copy of ``config`` with nested ``changes`` applied.

    ``changes`` may be nested (``{"fault": {"kind": "outer"}}``) or dotted
    (``{"fault.kind": "outer"}``); one bearing's or support's field is
    ``"bearings.2.clearance_m"`` (or ``"bearings[2].clearance_m"``), bearings numbered 1..4
    as in TOML's ``[bearings.2]``; ``"bearings.*.clearance_m"`` sets it on every bearing.
    Giving ``sampling.duration_s`` clears ``sampling.n_samples`` and the reverse.

    Raises
    ------
    ConfigError
        One line naming the offending field.
    """
    expanded: dict[str, Any] = {}
    for key, value in changes.items():
        if not isinstance(key, str) or not key:
            raise ConfigError(f"updated: keys must be dotted field names, got {key!r}")
        ref = parse_path(key)  # the grammar of gearsim.config.paths
        if ref.group is not None and ref.index is not None:
            # "bearings.2.x", "bearings[2].x"; "bearings.*.x" sets the field of every bearing.
            for path in ref.dotted(len(config.bearings)):
                expanded[path] = value
        else:
            expanded[ref.field] = value
    nested: dict[str, Any] = {}
    for key, value in expanded.items():
        target = nested
        *head, last = key.split(".")
        for part in head:
            target = target.setdefault(part, {})
            if not isinstance(target, dict):
                raise ConfigError(f"{key}: {part} is given twice, as a value and as a table")
        if isinstance(value, Mapping) and isinstance(target.get(last), dict):
            target[last] = _deep_merge(target[last], dict(value))
        else:
            target[last] = value
    return config_from_dict(nested, base=config)


def config_to_dict(config: SimulationConfig) -> dict[str, Any]:
    """Plain nested dict of every field (tuples as lists, unset fields as None).

    ``SimulationConfig.model_validate(config_to_dict(c)) == c`` for every config ``c``.
    """
    return config.model_dump(mode="json")


def config_to_toml(config: SimulationConfig) -> str:
    """TOML text of the whole configuration (round-trips through ``load_config``).

    TOML has no null: unset fields (None) are left out, and ``load_config`` over a preset
    whose such fields are unset too (every built-in preset) gives the same configuration
    back; the record length follows whichever of ``n_samples``/``duration_s`` is written.
    ``gearsim.config.fields.commented_toml`` writes the same with every unset field as a
    comment, and each field's unit and description.
    """
    return tomli_w.dumps(_drop_none(config_to_dict(config)))


def save_config(config: SimulationConfig, path: str | Path) -> None:
    """Write ``config`` to a TOML file (atomically, with the umask's mode)."""
    from gearsim.atomic_files import atomic_write_text

    atomic_write_text(path, config_to_toml(config))


def load_config(path: str | Path, base: SimulationConfig | None = None) -> SimulationConfig:
    """Read a TOML file, merged over ``base`` (default: the 'unsw' preset).

    A file may name a preset at top level (``preset = "unsw"``) and override any field.
    Per-bearing tables may be given in full (``[[bearings]]`` four times) or as a table
    keyed by bearing number (``[bearings.2]``).
    """
    path = Path(path)
    return config_from_toml_dict(read_toml(path, what="config"), base)


MAX_TOML_BYTES = 4 * 2**20
"""Largest config or spec file read [bytes]: a config is a few kB, and a 4 MiB spec would
already list some 100,000 sweep values; beyond that, parsing alone takes tens of seconds."""


def read_toml(path: str | Path, what: str = "config") -> dict[str, Any]:
    """Parse a TOML file; every way it can fail is one line naming ``what`` and the file.

    Only a regular file is read (a FIFO, device or ``/dev/zero`` is refused without
    blocking), and only up to :data:`MAX_TOML_BYTES`; nesting too deep for the parser is
    refused in one line.

    Raises
    ------
    ConfigError
        Missing, a folder, not a regular file, too large, unreadable, not UTF-8 text, nested
        too deeply, or not valid TOML.
    """
    import os
    import stat

    path = Path(path)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise ConfigError(f"{what}: file not found: {path}") from None
    except IsADirectoryError:
        raise ConfigError(f"{what}: {path} is a folder, not a TOML file") from None
    except OSError as exc:
        raise ConfigError(f"{what}: cannot read {path}: {exc.strerror or exc}") from None
    try:
        with os.fdopen(fd, "rb") as fh:
            info = os.fstat(fh.fileno())
            if stat.S_ISDIR(info.st_mode):
                raise ConfigError(f"{what}: {path} is a folder, not a TOML file")
            if not stat.S_ISREG(info.st_mode):
                raise ConfigError(
                    f"{what}: {path} is not a regular file (a device, pipe or socket)"
                )
            raw = fh.read(MAX_TOML_BYTES + 1)
    except IsADirectoryError:
        raise ConfigError(f"{what}: {path} is a folder, not a TOML file") from None
    except OSError as exc:
        raise ConfigError(f"{what}: cannot read {path}: {exc.strerror or exc}") from None
    if len(raw) > MAX_TOML_BYTES:
        raise ConfigError(
            f"{what}: {path} is larger than {MAX_TOML_BYTES // 2**20} MiB; a TOML "
            "configuration or spec is a few kB"
        )
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            f"{what}: {path} is not a UTF-8 text file (byte {exc.start} is not UTF-8); "
            "give a TOML file"
        ) from None
    if "\x00" in text:
        raise ConfigError(f"{what}: {path} is a binary file, not TOML")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{what}: {path} is not valid TOML: {exc}") from None
    except RecursionError:
        raise ConfigError(
            f"{what}: {path} nests arrays or tables too deeply to read; a configuration "
            "needs at most a few levels"
        ) from None


def as_config(obj: object = None) -> SimulationConfig:
    """Coerce what a user may pass as a configuration into a ``SimulationConfig``.

    Parameters
    ----------
    obj : SimulationConfig, mapping, str, path or None
        A config is returned as is; None gives the 'unsw' preset; a mapping is a (partial)
        TOML-like document over a preset (``{"fault": {"kind": "outer"}}``, dotted keys
        ``{"fault.kind": "outer"}``, ``"preset"`` and ``{"bearings": {"2": {...}}}``
        accepted); a preset name gives that preset; a path ending in ``.toml`` is loaded.

    Raises
    ------
    ConfigError
        One line naming the offending field, or saying what was passed instead.
    """
    if isinstance(obj, SimulationConfig):
        return obj
    if obj is None:
        return preset("unsw")
    if isinstance(obj, Mapping):
        data = dict(obj)
        name = data.pop("preset", None)
        if name is not None and not isinstance(name, str):
            raise ConfigError(f"preset: must be a preset name, got {name!r}")
        return updated(preset(name) if name is not None else preset("unsw"), data)
    if isinstance(obj, str | Path):
        if str(obj).lower().endswith(".toml"):
            return load_config(obj)
        if isinstance(obj, str) and obj in PRESETS:
            return preset(obj)
        raise ConfigError(
            f"config: {str(obj)!r} is neither a preset ({', '.join(PRESETS)}) nor a .toml file"
        )
    raise ConfigError(
        "config: expected a SimulationConfig, a mapping of fields, a preset name, a .toml "
        f"path or None, got {type(obj).__name__}"
    )


def config_from_toml_dict(
    data: Mapping[str, Any], base: SimulationConfig | None = None
) -> SimulationConfig:
    """Validate a TOML document (see ``load_config``)."""
    data = dict(data)
    name = data.pop("preset", None)
    if base is None:
        base = preset(name) if name is not None else preset("unsw")
    elif name is not None:
        base = preset(name)
    return config_from_dict(data, base=base)


def _numbered_to_lists(data: dict[str, Any], base: dict[str, Any]) -> dict[str, Any]:
    """Expand ``{"bearings": {"2": {...}}}`` into the full list of four over ``base``."""
    for group in NUMBERED:
        value = data.get(group)
        if isinstance(value, Mapping):
            current = [dict(x) for x in base[group]]
            for key, sub in value.items():
                if not str(key).isdigit() or not 1 <= int(key) <= len(current):
                    raise ConfigError(
                        f"{group}: keys must be bearing numbers 1..{len(current)}, got {key!r}"
                    )
                if not isinstance(sub, Mapping):
                    raise ConfigError(f"{group}.{key}: must be a table")
                base_table = current[int(key) - 1]
                if group == "bearings" and sub.get("preset") is not None:
                    # A catalogue bearing replaces the base's geometry and k_b; the fields
                    # given beside it still override the catalogue's.
                    base_table = {k: v for k, v in base_table.items() if k not in _PRESET_SETS}
                current[int(key) - 1] = _deep_merge(base_table, dict(sub))
            data = {**data, group: current}
    return data


def config_hash(config: SimulationConfig) -> str:
    """Stable SHA-256 (hex, 16 characters) of the configuration's canonical JSON.

    A ``gears.mesh_stiffness_csv`` table enters by its content (``file_sha256``), not only
    by its path, so editing the file changes the hash. Unset (None) fields are left out, so
    adding an optional field keeps every hash.
    """
    data = _drop_none(config_to_dict(config))
    if config.gears.mesh_stiffness_csv:
        data["gears"]["mesh_stiffness_csv_sha256"] = file_sha256(config.gears.mesh_stiffness_csv)
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def file_sha256(path: str | Path, limit_bytes: int = 64 * 2**20) -> str:
    """SHA-256 (hex) of a regular file's content; a marker for anything else.

    Never blocks or reads without bound: a missing path gives ``'missing'``, a FIFO, device
    or folder ``'not-a-file'``, a file over ``limit_bytes`` [bytes] ``'too-large:<size>'``.
    """
    import os
    import stat

    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError:
        return "missing"
    with os.fdopen(fd, "rb") as fh:
        info = os.fstat(fh.fileno())
        if not stat.S_ISREG(info.st_mode):
            return "not-a-file"
        if info.st_size > limit_bytes:
            return f"too-large:{info.st_size}"
        return hashlib.sha256(fh.read(limit_bytes + 1)).hexdigest()


def _deep_merge(base: dict[str, Any], extra: dict[str, Any], where: str = "") -> dict[str, Any]:
    out = dict(base)
    for key, value in extra.items():
        path = f"{where}{key}"
        if isinstance(value, Mapping) and isinstance(out.get(key), dict):
            out[key] = _deep_merge(out[key], dict(value), path + ".")
        elif isinstance(value, Mapping) and isinstance(out.get(key), list) and value:
            # A list of tables changed entry by entry: {"bodies": {"1": {"mass_kg": 5.0}}}.
            items = list(out[key])
            for number, sub in value.items():
                if not str(number).isdigit() or not 1 <= int(number) <= len(items):
                    raise ConfigError(
                        f"{path}: keys must be entry numbers 1..{len(items)}, got {number!r}"
                    )
                entry = items[int(number) - 1]
                if not isinstance(sub, Mapping) or not isinstance(entry, dict):
                    raise ConfigError(f"{path}.{number}: must be a table")
                items[int(number) - 1] = _deep_merge(entry, dict(sub), f"{path}.{number}.")
            out[key] = items
        else:
            out[key] = value
    return out


def _drop_none(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _drop_none(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [_drop_none(v) for v in value]
    return value
