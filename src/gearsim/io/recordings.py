"""Read vibration recordings for diagnosis: gearsim's own files, CWRU and MFPT layouts, generic.

Formats: ``.npz``, ``.h5``/``.hdf5``, ``.mat`` (v5 and v7.3), ``.wav``, ``.csv``.

Reading policy: the file's table of contents (names, shapes, dtypes) is read first and only the
arrays needed are decoded; every array's declared size is checked against ``max_bytes``
(default :data:`MAX_READ_BYTES`, as float64) before it is read, and a text or audio file's size
before it is opened. An unused array in a file therefore costs nothing, and a hostile declared
size is refused with one line. A 2-D array is a set of channels (the longer axis is time), never
flattened.

Layouts recognised by themselves:

* gearsim: arrays ``acceleration``, ``tacho``, ``time``, scalar ``fs`` and ``config`` (the
  simulation config as TOML text). Shaft speed and bearing geometry come from the config:
  the bearing is the first of ``sensors``, else ``sensor.bearing`` (else ``fault.bearing``,
  else 1), numbered 1-4 (``gearsim.io.channels`` maps each channel's name to its bearing);
  bearings 1-2 sit on the input shaft (speed = output x n_teeth_gear / n_teeth_pinion), 3-4
  on the output shaft (``operating.output_speed_hz``).
* CWRU (Case Western Reserve University Bearing Data Center): ``XnnnDE_time`` (or
  ``Xnnn_DE_time``), ``..FE_time``, ``..BA_time``, ``XnnnRPM``. The shaft speed is RPM / 60.
  The drive-end channel sits on an SKF 6205, the fan-end channel on an SKF 6203; the
  accelerations are in g. The sampling
  rate is not stored: it comes from CWRU's record number (:data:`CWRU_RECORDS`, from the
  variable name, else the last number of the file name), else from a ``12k``/``48k``/``normal``
  tag in the file name, else from the caller. The default channel is the faulty end's.
* MFPT (Society for Machinery Failure Prevention Technology): struct ``bearing`` with ``gs``
  (g), ``sr`` (Hz), ``rate`` (shaft Hz); the bearing is the MFPT rig bearing.

Anything else: the first real numeric array of more than one sample (or the one named by
``channel``; HDF5 datasets by their full path, or by a leaf name that is unique), with ``fs``
from a variable ``fs``/``sr``/``sample_rate``, a time column ((t[-1] - t[0]) / (N - 1)), or the
caller. Every :class:`Recording` says where its sampling rate, speed and bearing came from.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gearsim.errors import DataFileError
from gearsim.io._containers import (
    MAX_READ_BYTES,
    MAX_TEXT_BYTES,
    Container,
    Entry,
    close,
    open_container,
)
from gearsim.io.cwru import CWRU_RECORDS, CwruRecord
from gearsim.physics.bearing_kinematics import BearingGeometry, bearing_preset

__all__ = [
    "CWRU_RECORDS",
    "MAX_READ_BYTES",
    "MAX_TEXT_BYTES",
    "CwruRecord",
    "Recording",
    "read_all_channels",
    "read_recording",
    "resolve_bearing",
]

MAX_SAMPLE_MAGNITUDE = 1e70
"""Largest sample magnitude read [file unit]: kurtosis takes the fourth power of the samples
and sums it over up to 1e9 of them, which stays within float64 (1e308) below 1e70."""

_FS_NAMES = ("fs", "sr", "sample_rate", "sampling_rate", "fs_hz")
_TIME_NAMES = ("time", "t", "time_s")
_CWRU_VAR = re.compile(r"X(\d+)_?(DE|FE|BA)_time")
_CWRU_BEARING = {"DE": "skf6205", "FE": "skf6203"}


@dataclass(frozen=True)
class Recording:
    """One channel of a recording, with what the file says about speed and bearing.

    Attributes
    ----------
    signal : ndarray, shape (N,)
        The chosen channel [file unit].
    fs_hz : float or None
        Sampling rate, None when neither the file nor the caller gives it [Hz].
    channel : str
        Name of the chosen channel.
    channels : tuple of str
        All channels found.
    shaft_hz : float or None
        Speed of the shaft carrying the bearing [Hz].
    bearing : BearingGeometry or None
        Bearing geometry, when the layout fixes it.
    layout : str
        ``gearsim``, ``cwru``, ``mfpt`` or ``generic``.
    fault : str or None
        Fault the file declares (gearsim config ``fault.kind``, CWRU record table).
    tacho : ndarray or None
        Tacho signal, when stored [V].
    fs_source, shaft_source, bearing_source : str
        Where ``fs_hz``, ``shaft_hz`` and ``bearing`` came from (empty when absent).
    record : CwruRecord or None
        The CWRU record, when the file is one of CWRU's.
    unit : str
        Unit of ``signal`` when the layout states it (``m/s^2`` for gearsim's files, ``g``
        for CWRU's and MFPT's); empty when unknown.
    tacho_revs_per_pulse : float
        Revolutions of the shaft carrying the bearing per pulse of ``tacho`` (gearsim: the
        tacho marks the output shaft, so the gear ratio for the input shaft's bearings) [-].
    """

    signal: NDArray[np.float64]
    fs_hz: float | None
    channel: str
    channels: tuple[str, ...]
    shaft_hz: float | None
    bearing: BearingGeometry | None
    layout: str
    fault: str | None = None
    tacho: NDArray[np.float64] | None = None
    fs_source: str = ""
    shaft_source: str = ""
    bearing_source: str = ""
    record: CwruRecord | None = None
    unit: str = ""
    tacho_revs_per_pulse: float = 1.0


# --- values --------------------------------------------------------------------------------


def _scalar(v: Any) -> float | None:
    if v is None:
        return None
    try:
        a = np.asarray(v, dtype=float).ravel()
    except (TypeError, ValueError):
        return None
    return float(a[0]) if a.size == 1 else None


def _text(v: Any) -> str:
    if isinstance(v, bytes):
        return v.decode("utf-8", errors="replace")
    a = np.asarray(v)
    if a.dtype.kind in "SU" or a.dtype == object:
        item = a.ravel()[0] if a.size else ""
        return item.decode("utf-8", errors="replace") if isinstance(item, bytes) else str(item)
    if a.dtype.kind in "iu":  # MATLAB char arrays read as integer codes
        return "".join(map(chr, a.ravel()))
    return str(v)


class _BadFs(str):
    """A file's invalid sampling rate: the message, raised unless the caller gives ``fs``."""


def _file_fs(value: Any, path: Path, what: str, source: str) -> tuple[float | None, str]:
    """The file's sampling rate and where it came from, or (None, _BadFs(message))."""
    if isinstance(value, bool | np.bool_) or np.asarray(value).dtype.kind == "b":
        return None, _BadFs(
            f"{path.name}: the sampling rate in the file ({what} = {value!r}) is a boolean, "
            "not a rate in Hz; pass --fs HZ"
        )
    fs = _scalar(value)
    if fs is None or not math.isfinite(fs) or fs <= 0:
        shown = f"{fs:g}" if fs is not None else f"a value of type {type(value).__name__}"
        return None, _BadFs(
            f"{path.name}: the sampling rate in the file ({what} = {shown}) is not a positive "
            "finite number; pass --fs HZ"
        )
    return fs, source


def _as_signal(value: Any, name: str, path: Path) -> NDArray[np.float64]:
    a = np.asarray(value)
    if np.iscomplexobj(a):
        raise DataFileError(
            f"{path.name}: channel {name} is complex ({a.dtype}); a vibration recording is real"
        )
    if a.dtype.kind not in "iuf":
        raise DataFileError(f"{path.name}: channel {name} is not numeric (dtype {a.dtype})")
    return np.asarray(a, dtype=np.float64).ravel()


def _channels_of(name: str, entry: Entry, path: Path) -> list[tuple[str, int | None, int]]:
    """Channels an array holds: (channel name, index along the channel axis, channel axis)."""
    shape = tuple(s for s in entry.shape)
    if len(shape) <= 1 or sum(s > 1 for s in shape) <= 1:
        return [(name, None, 0)]
    if len(shape) > 2:
        raise DataFileError(
            f"{path.name}: array {name!r} has shape {shape}; a recording is 1-D (one channel) "
            "or 2-D (channels x time)"
        )
    if shape[0] == shape[1]:
        raise DataFileError(
            f"{path.name}: array {name!r} has shape {shape}: cannot tell time from channels"
        )
    axis = 0 if shape[0] < shape[1] else 1
    return [(f"{name}[{i}]", i, axis) for i in range(shape[axis])]


def _pick(value: Any, index: int | None, axis: int) -> Any:
    if index is None:
        return value
    a = np.asarray(value)
    return a[index] if axis == 0 else a[:, index]


# --- layouts -------------------------------------------------------------------------------


def _leaf(name: str) -> str:
    return name.rsplit("/", 1)[-1]


def _plain(name: str) -> str:
    """Lower-case leaf name without a trailing unit: ``"Time [s]"`` -> ``"time"``."""
    return re.sub(r"\s*[\[(].*?[\])]\s*$", "", _leaf(name).strip().lower())


def _by_leaf(c: Container, leaf: str) -> str | None:
    hits = [k for k in c.entries if _leaf(k) == leaf]
    return hits[0] if len(hits) == 1 else None


def _gearsim_from_config(
    toml_text: str, path: Path, bearing: int | None = None
) -> tuple[float | None, BearingGeometry | None, str | None, float]:
    """(shaft speed [Hz], geometry, declared fault, bearing shaft revolutions per tacho pulse)
    of the sensor's bearing, or of ``bearing`` (1..4) when given."""
    import tomllib

    try:
        cfg = tomllib.loads(toml_text)
    except tomllib.TOMLDecodeError as exc:
        raise DataFileError(f"{path.name}: the stored config is not valid TOML ({exc})") from None

    def table(key: str) -> dict[str, Any]:
        v = cfg.get(key)
        return v if isinstance(v, dict) else {}

    op, gears, fault, sensor = table("operating"), table("gears"), table("fault"), table("sensor")
    idx: Any = sensor.get("bearing") or fault.get("bearing") or 1
    sensors = cfg.get("sensors")
    if isinstance(sensors, list) and sensors and isinstance(sensors[0], dict):
        # Several accelerometers: ``acceleration`` is the first one's (``config.sensors``).
        idx = sensors[0].get("bearing") or idx
    if bearing is not None:
        idx = bearing
    try:
        idx = int(idx)
    except (TypeError, ValueError):
        idx = int(re.sub(r"\D", "", str(idx)) or 1)
    out_hz = _scalar(op.get("output_speed_hz"))
    shaft = None
    # Revolutions of the bearing's shaft per revolution of the output shaft, whose tacho the
    # file stores: the gear ratio for the input shaft's bearings 1 and 2.
    ratio = 1.0
    machine = cfg.get("machine")
    name = str(idx)
    if isinstance(machine, dict):
        # A machine as data: the bearing's shaft turns at |speed_ratio| of the reference.
        sites = machine.get("bearings") or []
        site = sites[idx - 1] if 1 <= idx <= len(sites) and isinstance(sites[idx - 1], dict) else {}
        name = str(site.get("name", idx))
        for shaft_table in machine.get("shafts") or []:
            if isinstance(shaft_table, dict) and shaft_table.get("name") == site.get("shaft"):
                speed_ratio = _scalar(shaft_table.get("speed_ratio", 1.0))
                if speed_ratio is not None and math.isfinite(speed_ratio) and speed_ratio != 0:
                    ratio = abs(speed_ratio)
    elif idx in (1, 2):
        zp, zg = _scalar(gears.get("n_teeth_pinion")), _scalar(gears.get("n_teeth_gear"))
        if zp and zg and math.isfinite(zp) and math.isfinite(zg) and zp > 0 and zg > 0:
            ratio = zg / zp
    if out_hz is not None and math.isfinite(out_hz) and out_hz > 0:
        shaft = out_hz * ratio
    geom = None
    bearings = cfg.get("bearings")
    if (
        isinstance(bearings, list)
        and 1 <= idx <= len(bearings)
        and isinstance(bearings[idx - 1], dict)
    ):
        b = bearings[idx - 1]
        try:
            geom = BearingGeometry(
                f"{name} ({b['preset']})" if b.get("preset") else f"{name} (gearsim)",
                int(b["n_balls_per_row"]),
                float(b["ball_diameter_m"]),
                float(b["pitch_diameter_m"]),
                float(b.get("contact_angle_deg", 0.0)),
                "the stored simulation config",
            )
        except (KeyError, TypeError, ValueError):
            geom = None
    kind = fault.get("kind")
    return shaft, geom, (str(kind) if kind is not None else None), ratio


def _gearsim(c: Container, path: Path) -> list[Recording]:
    acc_key, cfg_key = _by_leaf(c, "acceleration"), _by_leaf(c, "config")
    assert acc_key is not None and cfg_key is not None
    cfg_text = _text(c.read(cfg_key))
    fs_key = "fs" if "fs" in c else _by_leaf(c, "fs")
    fs, fs_source = _file_fs(c.read(fs_key), path, "fs", "the file") if fs_key else (None, "")
    tacho_key = _by_leaf(c, "tacho")
    tacho = None
    if tacho_key is not None and c.entries[tacho_key].dtype is not None:
        t = np.asarray(c.read(tacho_key))
        tacho = np.asarray(t, dtype=float).ravel() if t.dtype.kind in "iuf" else None
    chans = _channels_of("acceleration", c.entries[acc_key], path)
    value = c.read(acc_key)
    # A several-accelerometer file also holds each named channel, on its own bearing.
    named = _named_channels(c, path)
    names = tuple(ch[0] for ch in chans) + tuple(nm for nm, _, _ in named)

    def recording(samples: Any, name: str, bearing: int | None, unit: str) -> Recording:
        # Speed, geometry and tacho ratio of ``bearing`` (None: the sensor's) from the config.
        shaft, geom, kind, ratio = _gearsim_from_config(cfg_text, path, bearing)
        return Recording(
            _as_signal(samples, name, path),
            fs,
            name,
            names,
            shaft,
            geom,
            "gearsim",
            kind,
            tacho,
            fs_source=fs_source,
            shaft_source="the stored simulation config" if shaft else "",
            bearing_source="the stored simulation config" if geom else "",
            unit=unit,
            tacho_revs_per_pulse=ratio,
        )

    return [
        recording(_pick(value, i, ax), nm, None, "m/s^2" if nm.startswith("acceleration") else "")
        for nm, i, ax in chans
    ] + [recording(column, nm, bearing, "m/s^2") for nm, bearing, column in named]


def _named_channels(c: Container, path: Path) -> list[tuple[str, int, Any]]:
    """(name, bearing, samples) of each accelerometer of a several-sensor gearsim file.

    The file's ``channel_acceleration`` (samples x channels), ``channel_names`` and
    ``channel_bearings``; empty for a one-sensor file or when any of them is missing or
    inconsistent (then only ``acceleration`` is read).
    """
    acc_key = _by_leaf(c, "channel_acceleration")
    names_key = _by_leaf(c, "channel_names")
    bearings_key = _by_leaf(c, "channel_bearings")
    if acc_key is None or names_key is None or bearings_key is None:
        return []
    try:
        data = np.asarray(c.read(acc_key))
        names = [_text(n) for n in np.asarray(c.read(names_key)).reshape(-1)]
        bearings = [int(b) for b in np.asarray(c.read(bearings_key)).reshape(-1)]
    except (TypeError, ValueError):
        return []
    if data.ndim != 2 or data.shape[1] != len(names) or len(names) != len(bearings):
        return []
    if len(set(names)) != len(names) or not all(1 <= b <= 4 for b in bearings):
        return []
    return [(nm, b, data[:, q]) for q, (nm, b) in enumerate(zip(names, bearings, strict=True))]


def _mfpt(c: Container, path: Path) -> list[Recording] | None:
    b = c.read("bearing")
    if not hasattr(b, "_fieldnames") or "gs" not in b._fieldnames:
        return None
    fs, fs_source = _file_fs(getattr(b, "sr", None), path, "bearing.sr", "bearing.sr in the file")
    rate = _scalar(getattr(b, "rate", None))
    shaft = rate if rate is not None and math.isfinite(rate) and rate > 0 else None
    return [
        Recording(
            _as_signal(b.gs, "gs", path),
            fs,
            "gs",
            ("gs",),
            shaft,
            bearing_preset("mfpt"),
            "mfpt",
            fs_source=fs_source,
            shaft_source="bearing.rate in the file" if shaft else "",
            bearing_source="the MFPT rig",
            unit="g",
        )
    ]


def _cwru_record(numbers: list[int], path: Path) -> tuple[CwruRecord | None, str]:
    for n in numbers:
        if n in CWRU_RECORDS:
            return CWRU_RECORDS[n], f"CWRU record {n} (variable name)"
    m = re.findall(r"\d+", path.stem)
    if m and int(m[-1]) in CWRU_RECORDS:
        n = int(m[-1])
        return CWRU_RECORDS[n], f"CWRU record {n} (file name)"
    return None, ""


def _cwru(c: Container, path: Path, channel: str | None) -> list[Recording]:
    hits = [(k, _CWRU_VAR.fullmatch(k)) for k in c.entries]
    found = [(k, m) for k, m in hits if m]
    prefixes = sorted({int(m.group(1)) for _, m in found})
    stem_numbers = [int(x) for x in re.findall(r"\d+", path.stem)]
    # Some CWRU files hold two records' variables (99.mat holds X098 and X099): prefer the
    # one the file name names.
    chosen = next((n for n in reversed(stem_numbers) if n in prefixes), prefixes[0])
    record, rec_source = _cwru_record([chosen], path)
    low = path.name.lower()
    if record is not None:
        fs: float | None = record.fs_hz
        fs_source = rec_source
    elif "48k" in low or "normal" in low:
        fs, fs_source = 48_000.0, "the file name ('48k' or 'normal')"
    elif "12k" in low:
        fs, fs_source = 12_000.0, "the file name ('12k')"
    else:
        fs, fs_source = None, ""
    rpm_key = next((k for k in c.entries if re.fullmatch(rf"X0*{chosen}RPM", k)), None)
    if rpm_key is None:
        rpm_key = next((k for k in c.entries if re.fullmatch(r"X\d+RPM", k)), None)
    rpm = _scalar(c.read(rpm_key)) if rpm_key else None
    shaft = rpm / 60.0 if rpm is not None and math.isfinite(rpm) and rpm > 0 else None
    mine = [(k, m.group(2)) for k, m in found if int(m.group(1)) == chosen]
    order = {"DE": 0, "FE": 1, "BA": 2}
    mine.sort(key=lambda km: order[km[1]])
    if record is not None and record.fault_end == "fan end":
        mine.sort(key=lambda km: km[1] != "FE")
    names = tuple(k for k, _ in mine)
    if channel is None:
        mine = mine[:1]
    elif channel != "all":
        mine = [(k, pos) for k, pos in mine if channel in (k, pos) or channel.upper() == pos]
        if not mine:
            raise DataFileError(
                f"{path.name}: no channel {channel!r}; pass --channel one of {', '.join(names)} "
                "(or DE, FE, BA)"
            )
    out = []
    for k, pos in mine:
        key = _CWRU_BEARING.get(pos)
        out.append(
            Recording(
                _as_signal(c.read(k), k, path),
                fs,
                k,
                names,
                shaft,
                bearing_preset(key) if key else None,
                "cwru",
                record.fault if record else None,
                fs_source=fs_source,
                shaft_source=f"{rpm_key} in the file" if shaft else "",
                bearing_source=f"CWRU {'drive' if pos == 'DE' else 'fan'} end" if key else "",
                record=record,
                unit="g",
            )
        )
    return out


@dataclass(frozen=True)
class _LazyGeneric:
    key: str
    name: str
    index: int | None
    axis: int
    names: tuple[str, ...]
    fs: float | None
    fs_source: str
    cache: dict[str, Any]

    def load(self, path: Path) -> Recording:
        value = _pick(self.cache[self.key], self.index, self.axis)
        return Recording(
            _as_signal(value, self.name, path),
            self.fs,
            self.name,
            self.names,
            None,
            None,
            "generic",
            fs_source=self.fs_source,
        )


def _select_generic(c: Container, path: Path, channel: str | None) -> list[Recording]:
    """Generic layout, reading only the array the channel needs (all when channel is 'all')."""
    if channel is None or channel == "all":
        return [lz.load(path) for lz in _generic_lazy(c, path, None if channel else "first")]
    return [lz.load(path) for lz in _generic_lazy(c, path, channel)]


def _generic_lazy(c: Container, path: Path, want: str | None) -> list[_LazyGeneric]:
    """The generic channels; reads only the arrays of the wanted channel(s)."""

    def usable(k: str) -> bool:
        e = c.entries[k]
        return (
            e.dtype is not None
            and e.dtype.kind in "iuf"
            and math.prod(e.shape) > 1
            and _plain(k) not in _TIME_NAMES + _FS_NAMES
        )

    series = [k for k in c.entries if usable(k)]
    if not series:
        dtypes = {k: c.entries[k].dtype for k in c.entries}
        odd = [f"{k} ({d})" for k, d in dtypes.items() if d is not None and d.kind in "cb"]
        if odd:
            raise DataFileError(
                f"{path.name}: no real numeric signal; found {', '.join(odd)} "
                "(complex or boolean arrays are not vibration signals)"
            )
        raise DataFileError(f"{path.name}: no numeric array of more than one sample in the file")
    chans: list[tuple[str, str, int | None, int]] = []
    skipped: dict[str, str] = {}  # arrays of no recording shape: only an error when asked for
    for k in series:
        try:
            chans.extend((k, nm, i, ax) for nm, i, ax in _channels_of(k, c.entries[k], path))
        except DataFileError as exc:
            skipped[k] = str(exc)
    if want is not None and want in skipped:
        raise DataFileError(skipped[want])
    if not chans:
        raise DataFileError(next(iter(skipped.values())))
    names = tuple(ch[1] for ch in chans)
    if want == "first":
        chosen = chans[:1]
    elif want is None:
        chosen = chans
    else:
        chosen = [ch for ch in chans if want in (ch[1], ch[0]) and (ch[2] is None or want == ch[1])]
        if not chosen:
            chosen = [ch for ch in chans if _leaf(ch[1]) == want]
            if len(chosen) > 1:
                raise DataFileError(
                    f"{path.name}: several channels are named {want!r}; pass --channel one of "
                    f"{', '.join(ch[1] for ch in chosen)}"
                )
        if not chosen:
            raise DataFileError(
                f"{path.name}: no channel {want!r}; pass --channel one of {', '.join(names)}"
            )
    fs_key = next((k for k in c.entries if _plain(k) in _FS_NAMES), None)
    fs, fs_source = None, ""
    if fs_key is not None:
        fs, fs_source = _file_fs(c.read(fs_key), path, fs_key, f"{fs_key} in the file")
    else:
        tk = next((k for k in c.entries if _plain(k) in _TIME_NAMES), None)
        if tk is not None and c.entries[tk].dtype is not None:
            t = np.asarray(c.read(tk), dtype=float).ravel()
            if t.size > 1:
                span = float(t[-1] - t[0])
                if not (math.isfinite(span) and span > 0 and np.all(np.diff(t) > 0)):
                    raise DataFileError(
                        f"{path.name}: the time column {tk!r} does not increase; pass --fs HZ"
                    )
                fs = (t.size - 1) / span
                fs_source = f"the time column {tk!r}: (N - 1) / (t[-1] - t[0])"
    cache: dict[str, Any] = {}
    for k, *_ in chosen:
        if k not in cache:
            cache[k] = c.read(k)
    return [_LazyGeneric(k, nm, i, ax, names, fs, fs_source, cache) for k, nm, i, ax in chosen]


_GEARSIM_CSV_HEADER = "time_s,acceleration_m_s2,clean_acceleration_m_s2,tacho_v"


def _gearsim_flat(p: Path) -> list[Recording] | None:
    """A ``.wav`` or ``.csv`` gearsim wrote, read as ``read_signal_arrays`` reads it (m/s^2,
    gearsim's channel names, the exact fs); None for any other file of those formats."""
    from gearsim.io.signal_files import read_signal_arrays, read_wav_metadata

    ext = p.suffix.lower()
    if ext == ".wav":
        if read_wav_metadata(p) is None:
            return None
        fs_source = "the gearsim comment in the file"
    elif ext == ".csv":
        with p.open("rb") as fh:
            first = fh.readline(200).decode("utf-8", errors="replace").strip()
        if first != _GEARSIM_CSV_HEADER:
            return None
        fs_source = "the time column 'time_s': (N - 1) / (t[-1] - t[0])"
    else:
        return None
    data = read_signal_arrays(p)
    return [
        Recording(
            np.asarray(data["acceleration"], dtype=np.float64),
            float(data["fs"]) if "fs" in data else None,
            "acceleration",
            ("acceleration",),
            None,
            None,
            "gearsim",
            tacho=np.asarray(data["tacho"], dtype=np.float64) if "tacho" in data else None,
            fs_source=fs_source if "fs" in data else "",
            unit="m/s^2",
        )
    ]


def _layout_of(c: Container) -> str:
    if _by_leaf(c, "acceleration") and _by_leaf(c, "config"):
        return "gearsim"
    if "bearing" in c and c.entries["bearing"].dtype is None:
        return "mfpt"
    if any(_CWRU_VAR.fullmatch(k) for k in c.entries):
        return "cwru"
    return "generic"


def _read(path: str | Path, channel: str | None, max_bytes: int) -> tuple[Path, list[Recording]]:
    p = Path(path)
    if p.is_dir():
        raise DataFileError(f"{p}: is a folder, not a recording")
    if not p.exists():
        raise DataFileError(f"{p}: no such file")
    if not p.is_file():
        raise DataFileError(f"{p}: not a regular file (a device, pipe or socket)")
    try:
        c = open_container(p, max_bytes)
    except DataFileError:
        raise
    except Exception as exc:  # any container failure is one line for the user
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise DataFileError(f"{p.name}: cannot read as {p.suffix.lower()}: {msg}") from None
    try:
        recs: list[Recording] | None = _gearsim_flat(p)
        if recs is not None:
            return p, recs
        layout = _layout_of(c)
        if layout == "gearsim":
            recs = _gearsim(c, p)
        elif layout == "mfpt":
            recs = _mfpt(c, p)
        elif layout == "cwru":
            recs = _cwru(c, p, channel)
        if recs is None:
            return p, _select_generic(c, p, channel)
        return p, recs
    except DataFileError:
        raise
    except Exception as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise DataFileError(f"{p.name}: cannot read as {p.suffix.lower()}: {msg}") from None
    finally:
        close(c)


def _choose(recs: list[Recording], channel: str | None, path: Path) -> Recording:
    if channel is None or (len(recs) == 1 and recs[0].layout in ("cwru", "generic")):
        return recs[0]  # those layouts already read only the channel asked for
    for r in recs:
        if channel in (r.channel, _leaf(r.channel)):
            return r
    if channel.isdigit() and int(channel) < len(recs):
        return recs[int(channel)]
    raise DataFileError(
        f"{path.name}: no channel {channel!r}; pass --channel one of {', '.join(recs[0].channels)}"
    )


def _finish(rec: Recording, path: Path, fs: float | None) -> Recording:
    if rec.signal.size and not np.all(np.isfinite(rec.signal)):
        raise DataFileError(f"{path.name}: channel {rec.channel} holds NaN or infinite values")
    peak = float(np.max(np.abs(rec.signal))) if rec.signal.size else 0.0
    if peak > MAX_SAMPLE_MAGNITUDE:
        raise DataFileError(
            f"{path.name}: channel {rec.channel} holds values up to {peak:.3g}; their powers "
            f"overflow float64, so samples must stay below {MAX_SAMPLE_MAGNITUDE:.0e} in "
            "magnitude; scale the record"
        )
    if fs is None and isinstance(rec.fs_source, _BadFs):
        raise DataFileError(str(rec.fs_source))
    if fs is not None:
        if not (isinstance(fs, int | float) and math.isfinite(fs) and fs > 0):
            raise DataFileError(f"--fs must be a finite number > 0 [Hz], got {fs}")
        rec = replace(rec, fs_hz=float(fs), fs_source="the caller (--fs)")
    return rec


def read_recording(
    path: str | Path,
    *,
    channel: str | None = None,
    fs: float | None = None,
    max_bytes: int = MAX_READ_BYTES,
) -> Recording:
    """Read one channel of a recording.

    Parameters
    ----------
    path : str or Path
        File (``.npz``, ``.h5``, ``.hdf5``, ``.mat``, ``.wav``, ``.csv``).
    channel : str, optional
        Channel name: CWRU ``DE``, ``FE``, ``BA`` or the full variable name; an HDF5 dataset's
        full path (or a unique leaf name); ``NAME[k]`` for channel k of a 2-D array. Default:
        the first channel (CWRU: the faulty end's).
    fs : float, optional
        Sampling rate; overrides what the file says or implies [Hz].
    max_bytes : int
        Largest amount of array data decoded, counted as float64 [bytes].

    Returns
    -------
    Recording

    Raises
    ------
    DataFileError
        The file is missing, unreadable, too large, or holds no usable signal; one line.
    """
    p, recs = _read(path, channel, max_bytes)
    return _finish(_choose(recs, channel, p), p, fs)


def read_all_channels(
    path: str | Path, *, fs: float | None = None, max_bytes: int = MAX_READ_BYTES
) -> tuple[Recording, ...]:
    """Read every channel of a recording, each with its own name (and bearing, for CWRU).

    Parameters
    ----------
    path : str or Path
        File, as for :func:`read_recording`.
    fs : float, optional
        Sampling rate; overrides what the file says or implies [Hz].
    max_bytes : int
        Largest amount of array data decoded for all channels together, as float64 [bytes].

    Returns
    -------
    tuple of Recording
        In the file's order (CWRU: the faulty end's channel first).
    """
    p, recs = _read(path, "all", max_bytes)
    return tuple(_finish(r, p, fs) for r in recs)


def resolve_bearing(
    recording: Recording,
    *,
    preset: str | None = None,
    n_balls: int | None = None,
    ball_diameter_m: float | None = None,
    pitch_diameter_m: float | None = None,
    contact_angle_deg: float = 0.0,
) -> tuple[BearingGeometry, str]:
    """The bearing to diagnose a channel with: custom geometry, else a preset, else the file's.

    Parameters
    ----------
    recording : Recording
        The channel (its ``bearing`` is the file's, when the layout fixes one).
    preset : str, optional
        A key of :data:`gearsim.physics.bearing_kinematics.BEARING_PRESETS`.
    n_balls, ball_diameter_m, pitch_diameter_m : optional
        A custom geometry: all three or none [-, m, m].
    contact_angle_deg : float
        Contact angle of the custom geometry [deg].

    Returns
    -------
    (BearingGeometry, str)
        The geometry and where it came from.

    Raises
    ------
    gearsim.errors.GearsimError
        Incomplete or invalid custom geometry, an unknown preset, or no bearing at all.
    """
    from gearsim.physics.bearing_kinematics import BEARING_PRESETS

    custom = (n_balls, ball_diameter_m, pitch_diameter_m)
    if any(v is not None for v in custom):
        if not all(v is not None for v in custom):
            raise DataFileError(
                "give all of --n-balls, --ball-mm and --pitch-mm for a custom bearing"
            )
        geom = BearingGeometry(
            "custom",
            n_balls,  # type: ignore[arg-type]
            float(ball_diameter_m),  # type: ignore[arg-type]
            float(pitch_diameter_m),  # type: ignore[arg-type]
            float(contact_angle_deg),
            "the caller (custom geometry)",
        )
        return geom, "custom geometry"
    if preset is not None:
        return bearing_preset(preset), f"preset {preset}"
    if recording.bearing is not None:
        return recording.bearing, recording.bearing_source or "the file"
    raise DataFileError(
        f"channel {recording.channel}: the bearing is not in the file; pass --bearing-type "
        f"{'|'.join(BEARING_PRESETS)} or --n-balls, --ball-mm, --pitch-mm"
    )
