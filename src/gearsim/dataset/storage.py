"""On-disk layout of a dataset and its writer: a Zarr store of signals, a Parquet label
table, case records. Reading a dataset back is ``gearsim.dataset.reader`` (``load``,
``to_xarray``).

::

    DIR/
      manifest.json     format, spec hash, package version, shape, dtype, channels, fs [Hz]
      spec.toml         the spec the folder was made from (canonical form)
      signals.zarr/     Zarr group (format 2, consolidated metadata): one (n_cases, n_time)
                        array per channel, a chunk per signal, NaN-padded; coordinates
                        ``case`` and ``time`` [s]; ``xarray.open_zarr`` reads it as is
      labels.parquet    one row per case: parameters, seed, config hash, version, bearing
                        frequencies [Hz], status ('pending', 'ok', 'failed'), error, config
      cases/00000012.json   completion record of case 12, written after its signal
      .lock             the writers' lock (``flock``)

Zarr format 2 is kept on purpose: zarr-python 2 and 3, xarray and the Zarr libraries of
other languages all read it, and its consolidated metadata is part of the format.

Every file is written to a temporary name and renamed into place (zarr-python's local store
does the same for each chunk), so a killed run leaves whole files only. A case counts as
done when its record exists and, for an 'ok' case, its signal chunks too; a signal without a
record is recomputed on resume, and so is an 'ok' case whose chunk went missing.

One process writes a folder at a time: a run takes ``DIR/.lock`` (creating ``DIR`` if
needed) before it creates or changes anything, and a second run is refused while the first
holds it. The folder is created in place under that lock; ``manifest.json`` is written last,
so a folder with a manifest is always loadable, and a creation that was killed (marked by
``.creating``) is cleared and redone by the next run. ``labels.parquet`` is brought up to
date from the records at the end of a run (and every half minute during it); ``load``
merges the records itself, so it is exact even while a run is going on or after one was
killed.

Reading checks the store's metadata first: every array must have the dtype, shape, chunks
and codec gearsim writes (no object dtypes, no filters, no pickled payloads); anything else
is refused with one line before a chunk is decoded.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gearsim.atomic_files import atomic_path, atomic_write_bytes, describe_os_error, open_lock_file
from gearsim.dataset.channels import ACCELEROMETER_NAME
from gearsim.errors import GearsimError

if TYPE_CHECKING:
    import numpy as np
    import pandas as pd

__all__ = [
    "FORMAT",
    "FORMAT_VERSION",
    "DatasetError",
    "DatasetStore",
    "check_store",
    "lock_folder",
    "read_labels",
    "write_labels",
]

FORMAT = "gearsim-dataset"
FORMAT_VERSION = 1
MANIFEST = "manifest.json"
SPEC = "spec.toml"
SIGNALS = "signals.zarr"
LABELS = "labels.parquet"
RECORDS = "cases"
LOCK = ".lock"
CREATING = ".creating"

_UNITS = {"acceleration": "m/s^2", "clean_acceleration": "m/s^2", "tacho": "V"}
_SKELETON = {MANIFEST, SPEC, SIGNALS, LABELS, RECORDS, LOCK, CREATING}

#: Codecs a gearsim store may declare (the ones it writes, and zarr's usual defaults).
_ALLOWED_CODECS = {None, "blosc", "zstd", "gzip", "zlib", "lz4"}
_DTYPES = {"float32": "<f4", "float64": "<f8"}
_CHUNK = re.compile(r"^(\d+)\.0$")
LOST_ERROR = "signal chunk missing; run the same command again to recompute the case"


class DatasetError(GearsimError, ValueError):
    """A dataset folder cannot be created, resumed or read; the message says why."""


def _write_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename.

    The folder's stale partial files are cleared under the lock (``clear_debris``), not on
    every write: ``cases/`` holds one file per case.
    """
    atomic_write_bytes(path, data, clean_stale=False)


def _record_name(index: int) -> str:
    return f"{index:08d}.json"


@contextlib.contextmanager
def lock_folder(path: str | Path) -> Iterator[Path]:
    """Hold the write lock of dataset folder ``path``, making the folder if needed.

    The lock (``flock`` on ``DIR/.lock``, never through a symbolic link) is released by the
    system when the process ends, however it ends, so a killed run never blocks the next
    one. A folder this call made is removed again if it is still empty but for the lock
    when the block ends.

    Parameters
    ----------
    path : str or Path
        The dataset folder: missing, empty, a gearsim dataset, or what a killed creation
        left.

    Yields
    ------
    Path
        ``path``, locked for this process until the block ends.

    Raises
    ------
    DatasetError
        ``path`` is a file, a foreign folder, cannot be made, or another run holds the lock.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise DatasetError(f"out: {path} exists and is not a folder")
    if path.is_dir() and not (path / MANIFEST).exists():
        entries = set(os.listdir(path))
        if entries and not entries & {LOCK, CREATING}:
            raise DatasetError(f"out: {path} exists, is not empty and is not a gearsim dataset")
    made = False
    try:
        path.mkdir(parents=True)
        made = True
    except FileExistsError:
        pass
    except OSError as exc:
        raise DatasetError(f"out: cannot create {path}: {describe_os_error(exc)}") from None
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX: no lock
        fcntl = None  # type: ignore[assignment]
    try:
        fd = open_lock_file(path / LOCK)
    except GearsimError as exc:
        raise DatasetError(str(exc)) from None
    try:
        if fcntl is not None:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                raise DatasetError(
                    f"out: another run is writing {path}; wait for it to finish"
                ) from None
        try:
            yield path
        finally:
            if made and set(os.listdir(path)) <= {LOCK}:
                with contextlib.suppress(OSError):
                    os.unlink(path / LOCK)
                    path.rmdir()
    finally:
        os.close(fd)


def _store_metadata(signals: Path) -> dict[str, Any]:
    """Every ``.zarray``/``.zattrs`` of a format-2 store, consolidated and per array."""
    try:
        meta = json.loads((signals / ".zmetadata").read_text(encoding="utf-8"))["metadata"]
    except FileNotFoundError:
        raise DatasetError(f"dataset: {signals} has no consolidated metadata") from None
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise DatasetError(f"dataset: cannot read {signals / '.zmetadata'}: {exc}") from None
    return dict(meta)


def check_store(path: str | Path, manifest: Mapping[str, Any]) -> None:
    """Refuse a signal store whose arrays are not what gearsim writes, before reading one.

    Checked for each channel of the manifest and the ``case``/``time`` coordinates, in the
    consolidated metadata and in each array's own ``.zarray``: dtype (the manifest's float
    type; int64 and float64 for the coordinates), shape, chunks, no filters, and a
    compressor among blosc, zstd, gzip, zlib, lz4 or none. Object dtypes and codecs such
    as Pickle are refused with one line, so no payload is ever decoded.

    Parameters
    ----------
    path : str or Path
        The dataset folder (its ``signals.zarr`` is checked).
    manifest : mapping
        The folder's manifest: ``n_cases``, ``n_time``, ``channels`` and ``dtype``.

    Raises
    ------
    DatasetError
        One line naming the array and what is wrong with it.
    """
    signals = Path(path) / SIGNALS
    consolidated = _store_metadata(signals)
    n_cases, n_time = int(manifest["n_cases"]), int(manifest["n_time"])
    expected: dict[str, tuple[str, list[int], list[int] | None]] = {
        name: (_DTYPES.get(str(manifest["dtype"]), "?"), [n_cases, n_time], [1, n_time])
        for name in manifest["channels"]
    }
    expected["case"] = ("<i8", [n_cases], None)
    expected["time"] = ("<f8", [n_time], None)
    for name, (dtype, shape, chunks) in expected.items():
        metas = [consolidated.get(f"{name}/.zarray")]
        try:
            metas.append(json.loads((signals / name / ".zarray").read_text(encoding="utf-8")))
        except (OSError, ValueError):
            metas.append(None)
        for meta in metas:
            where = f"dataset: {signals / name}"
            if not isinstance(meta, Mapping):
                raise DatasetError(f"{where}: array metadata missing or unreadable")
            if meta.get("dtype") != dtype:
                raise DatasetError(
                    f"{where}: dtype {meta.get('dtype')!r} refused; gearsim stores {dtype!r}"
                )
            if meta.get("filters"):
                raise DatasetError(f"{where}: filters {meta.get('filters')!r} refused")
            codec = meta.get("compressor")
            codec_id = codec.get("id") if isinstance(codec, Mapping) else codec
            if codec_id not in _ALLOWED_CODECS:
                raise DatasetError(f"{where}: codec {codec_id!r} refused")
            if list(meta.get("shape", [])) != shape or (
                chunks is not None and list(meta.get("chunks", [])) != chunks
            ):
                raise DatasetError(
                    f"{where}: shape {meta.get('shape')} chunks {meta.get('chunks')}; "
                    f"the manifest says shape {shape}"
                )


def _check_manifest(path: Path, manifest: Mapping[str, Any]) -> None:
    """Refuse a manifest whose shape, dtype or channels gearsim never writes.

    A channel the store does not hold would make every stored case look lost; a resume
    must refuse such a folder, not discard its results.
    """
    where = f"dataset: {path / MANIFEST}"
    for key in ("n_cases", "n_time"):
        value = manifest.get(key)
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise DatasetError(f"{where}: {key} = {str(value)[:40]!r}, expected an integer >= 1")
    if str(manifest.get("dtype")) not in _DTYPES:
        raise DatasetError(
            f"{where}: dtype {str(manifest.get('dtype'))[:40]!r}, expected one of "
            + ", ".join(_DTYPES)
        )
    channels = manifest.get("channels")
    if not isinstance(channels, list) or not channels:
        raise DatasetError(f"{where}: channels must be a non-empty list")
    for name in channels:
        if not isinstance(name, str) or not (name in _UNITS or ACCELEROMETER_NAME.match(name)):
            raise DatasetError(
                f"{where}: lists channel {str(name)[:60]!r}, which gearsim does not store "
                f"({', '.join(_UNITS)} or an accelerometer's name); the manifest was edited "
                "or damaged"
            )
        if not (path / SIGNALS / str(name) / ".zarray").is_file():
            raise DatasetError(
                f"{where}: lists channel {name!r}, but {SIGNALS} holds no such array; the "
                "manifest was edited or damaged"
            )
    if len(set(channels)) != len(channels):
        raise DatasetError(f"{where}: a channel is listed twice")


_BLOSC_HEADER = 16


def _chunk_intact(path: Path, nbytes: int, blosc: bool) -> bool:
    """Whether a chunk file can be a whole chunk: not empty, and for blosc a header that
    declares ``nbytes`` decoded and the file's own size encoded (a power cut or garbage
    gives neither). A flipped bit inside the payload shows only on decoding."""
    import struct

    try:
        with path.open("rb") as fh:
            size = os.fstat(fh.fileno()).st_size
            head = fh.read(_BLOSC_HEADER)
    except OSError:
        return False
    if size == 0:
        return False
    if not blosc:
        return True
    if len(head) < _BLOSC_HEADER:
        return False
    decoded, _block, encoded = struct.unpack("<III", head[4:16])
    return decoded == nbytes and encoded == size


@dataclass
class DatasetStore:
    """An open dataset folder (one writer: the process that holds its lock).

    Attributes
    ----------
    path : Path
        The folder.
    manifest : dict
        Contents of ``manifest.json``.
    """

    path: Path
    manifest: dict[str, Any]
    _arrays: dict[str, Any] = field(default_factory=dict, repr=False)

    def __repr__(self) -> str:
        m = self.manifest
        return (
            f"DatasetStore({str(self.path)!r}, {m.get('n_cases')} cases x {m.get('n_time')} "
            f"samples, spec {m.get('spec_hash')})"
        )

    @classmethod
    def create(
        cls,
        path: str | Path,
        *,
        manifest: Mapping[str, Any],
        spec_toml: str,
        label_rows: Iterable[Mapping[str, Any]],
    ) -> DatasetStore:
        """Make a new dataset folder with every case pending.

        The caller holds the folder's lock (``lock_folder``); the folder is empty but for
        the lock, or holds what a killed creation left (marked by ``.creating``), which is
        cleared first. ``manifest.json`` is written last: until then ``load`` says the folder
        is being created.

        Parameters
        ----------
        path : str or Path
            The folder to fill.
        manifest : mapping
            Must hold ``n_cases``, ``n_time``, ``channels``, ``dtype`` and ``fs_hz`` [Hz].
        spec_toml : str
            The spec, kept with the data.
        label_rows : iterable of mapping
            The planned label table, one row per case in case order.

        Returns
        -------
        DatasetStore
            The new dataset, every case pending.

        Raises
        ------
        DatasetError
            The folder or one of its files cannot be written (``out: cannot create ...``).
        """
        import numcodecs
        import numpy as np
        import zarr

        path = Path(path)
        entries = set(os.listdir(path)) - {LOCK}
        if entries and CREATING not in entries:
            raise DatasetError(f"out: {path} exists, is not empty and is not a gearsim dataset")
        try:
            for name in entries - {CREATING}:  # left by a killed creation
                target = path / name
                if target.is_dir() and not target.is_symlink():
                    shutil.rmtree(target)
                else:
                    target.unlink()
            atomic_write_bytes(path / CREATING, b"")
            (path / RECORDS).mkdir()
            atomic_write_bytes(path / SPEC, spec_toml.encode("utf-8"))
            n_cases, n_time = int(manifest["n_cases"]), int(manifest["n_time"])
            fs_hz = float(manifest["fs_hz"])
            signals = str(path / SIGNALS)
            root = zarr.open_group(signals, mode="w", zarr_format=2)
            root.attrs.update(
                {"format": FORMAT, "spec_hash": manifest["spec_hash"], "fs_hz": fs_hz}
            )
            compressor = numcodecs.Blosc(cname="lz4", clevel=5, shuffle=numcodecs.Blosc.SHUFFLE)
            for name in manifest["channels"]:
                arr = root.create_array(
                    name,
                    shape=(n_cases, n_time),
                    chunks=(1, n_time),
                    dtype=manifest["dtype"],
                    fill_value=np.nan,
                    compressors=compressor,
                )
                arr.attrs.update(
                    {"_ARRAY_DIMENSIONS": ["case", "time"], "units": _UNITS.get(name, "m/s^2")}
                )
            # Coordinates without a fill value, so CF decoding (xarray) masks nothing.
            case = root.create_array(
                "case", shape=(n_cases,), dtype="int64", fill_value=None, compressors=compressor
            )
            case[:] = np.arange(n_cases, dtype=np.int64)
            case.attrs.update({"_ARRAY_DIMENSIONS": ["case"], "long_name": "case index"})
            time = root.create_array(
                "time", shape=(n_time,), dtype="float64", fill_value=None, compressors=compressor
            )
            time[:] = np.arange(n_time) / fs_hz
            time.attrs.update({"_ARRAY_DIMENSIONS": ["time"], "units": "s"})
            zarr.consolidate_metadata(signals, zarr_format=2)
            write_labels(path / LABELS, label_rows)
            # The manifest last: a folder with a manifest is a complete skeleton.
            atomic_write_bytes(path / MANIFEST, json.dumps(dict(manifest), indent=2).encode())
            os.unlink(path / CREATING)
        except OSError as exc:
            raise DatasetError(f"out: cannot create {path}: {describe_os_error(exc)}") from None
        except GearsimError as exc:
            raise DatasetError(str(exc)) from None
        return cls(path, dict(manifest))

    @classmethod
    def open(cls, path: str | Path) -> DatasetStore:
        """Open an existing dataset folder.

        Parameters
        ----------
        path : str or Path
            A folder written by ``gearsim.dataset.generate`` (complete or not).

        Returns
        -------
        DatasetStore
            The folder and its manifest.

        Raises
        ------
        DatasetError
            The folder is missing or is not a gearsim dataset of a known format.
        """
        path = Path(path)
        if not path.is_dir():
            raise DatasetError(f"dataset: no such folder: {path}")
        try:
            manifest = json.loads((path / MANIFEST).read_text(encoding="utf-8"))
        except FileNotFoundError:
            if (path / CREATING).exists():
                raise DatasetError(
                    f"dataset: {path} is being created, or its creation was interrupted; "
                    "run the same command again to finish it"
                ) from None
            raise DatasetError(
                f"dataset: {path} is not a gearsim dataset (no {MANIFEST})"
            ) from None
        except (OSError, ValueError, RecursionError) as exc:
            reason = "nested too deeply" if isinstance(exc, RecursionError) else exc
            raise DatasetError(f"dataset: cannot read {path / MANIFEST}: {reason}") from None
        if not isinstance(manifest, dict) or (
            manifest.get("format") != FORMAT or manifest.get("format_version") != FORMAT_VERSION
        ):
            found = manifest if not isinstance(manifest, dict) else manifest.get("format")
            version = manifest.get("format_version") if isinstance(manifest, dict) else None
            raise DatasetError(
                f"dataset: {path} has format {found!r} version {version!r}; this gearsim "
                f"reads {FORMAT!r} version {FORMAT_VERSION}"
            )
        _check_manifest(path, manifest)
        return cls(path, manifest)

    @contextlib.contextmanager
    def writing(self) -> Iterator[None]:
        """Hold the folder's write lock and clear debris of killed writers first.

        A second run on the same folder at the same time is refused.

        Yields
        ------
        None
            While the lock is held.

        Raises
        ------
        DatasetError
            Another run holds the lock (see ``lock_folder``).
        """
        with lock_folder(self.path):
            self.clear_debris()
            yield

    def clear_debris(self) -> None:
        """Remove partial files of killed writers, and records of 'ok' cases whose signal
        chunk is missing (so they run again). Call with the lock held."""
        for debris in (
            *self.path.glob(f"{RECORDS}/.*.partial"),
            *self.path.glob(f"{SIGNALS}/*/*.partial"),
            *self.path.glob(".*.partial"),
            *self.path.glob(".*.partial.*"),
        ):
            debris.unlink(missing_ok=True)
        for index in self._records(damaged=True):  # zero-length or garbage: run it again
            (self.path / RECORDS / _record_name(index)).unlink(missing_ok=True)
        for index in self._lost(self.done()):
            (self.path / RECORDS / _record_name(index)).unlink(missing_ok=True)

    @property
    def n_cases(self) -> int:
        """Number of cases [-]."""
        return int(self.manifest["n_cases"])

    def done(self) -> set[int]:
        """Indices of the cases that have a completion record (ok or failed).

        Returns
        -------
        set of int
            Case indices [-] with a file in ``cases/``.
        """
        return set(self._records(damaged=False))

    def _read_record(self, index: int) -> dict[str, Any] | None:
        """Case ``index``'s completion record, or None when it is unreadable or damaged."""
        try:
            with (self.path / RECORDS / _record_name(index)).open("rb") as fh:
                raw = fh.read(1 << 20)
            record = json.loads(raw.decode("utf-8"))
        except (OSError, ValueError, RecursionError):
            return None
        if (
            not isinstance(record, dict)
            or record.get("case") != index
            or record.get("status") not in ("ok", "failed")
        ):
            return None
        return record

    def _records(self, *, damaged: bool) -> list[int]:
        """Cases with a whole record (``damaged=False``) or with a damaged one (True)."""
        out = []
        for entry in os.scandir(self.path / RECORDS):
            name = entry.name
            if name.endswith(".json") and name[:-5].isdigit():
                index = int(name[:-5])
                if (self._read_record(index) is None) == damaged:
                    out.append(index)
        return out

    def _chunks(self) -> set[int]:
        """Cases whose chunk exists, and looks whole, in every stored channel."""
        present: set[int] | None = None
        nbytes = int(self.manifest["n_time"]) * (4 if self.manifest["dtype"] == "float32" else 8)
        for name in self.manifest["channels"]:
            folder = self.path / SIGNALS / name
            blosc = _compressor_id(folder) == "blosc"
            found = set()
            with contextlib.suppress(FileNotFoundError):
                for entry in os.scandir(folder):
                    match = _CHUNK.match(entry.name)
                    if match and _chunk_intact(Path(entry.path), nbytes, blosc):
                        found.add(int(match[1]))
            present = found if present is None else present & found
        return present or set()

    def _lost(self, candidates: Iterable[int]) -> set[int]:
        """Of ``candidates`` with a record, the 'ok' cases whose signal chunk is missing."""
        missing = set(candidates) - self._chunks()
        lost = set()
        for index in missing:
            record = self._read_record(index)
            if record is not None and record.get("status") == "ok":
                lost.add(index)
        return lost

    def _array(self, name: str) -> Any:
        if name not in self._arrays:
            import zarr

            self._arrays[name] = zarr.open_array(
                str(self.path / SIGNALS / name), mode="r+", zarr_format=2
            )
        return self._arrays[name]

    def write_case(
        self, index: int, arrays: Mapping[str, np.ndarray], record: Mapping[str, Any]
    ) -> None:
        """Store one case: its signals (one chunk each), then its completion record.

        Parameters
        ----------
        index : int
            Case index [-].
        arrays : mapping of str to ndarray
            One 1-D signal per stored channel (none for a failed case).
        record : mapping
            ``status``, ``error``, ``wall_time_s`` [s] and ``n_samples`` [-].
        """
        import numpy as np

        n_time = int(self.manifest["n_time"])
        for name, data in arrays.items():
            row = np.full(n_time, np.nan, dtype=self.manifest["dtype"])
            row[: data.shape[0]] = data
            self._array(name)[index] = row
        payload = {"case": int(index), **dict(record)}
        _write_atomic(self.path / RECORDS / _record_name(index), json.dumps(payload).encode())

    def labels(self) -> pd.DataFrame:
        """The label table with every completion record merged in (exact at any moment).

        An 'ok' case whose signal chunk is missing is reported 'pending' (with an error
        saying so): its signal is lost, and the next run recomputes it.

        Returns
        -------
        pandas.DataFrame
            One row per case, in case order, with the columns of
            ``gearsim.dataset.plan.case_labels``; ``status`` (``ok``, ``failed`` or
            ``pending``), ``error`` and ``wall_time_s`` [s] from the records.
        """
        import pandas as pd

        table = read_labels(self.path / LABELS)
        ok = table.index[table["status"] == "ok"]
        if len(ok):
            present = self._chunks()
            lost = [i for i in ok.tolist() if int(table.at[i, "case"]) not in present]
            if lost:
                table.loc[lost, "status"] = "pending"
                table.loc[lost, "error"] = LOST_ERROR
        pending = set(table.index[table["status"] == "pending"].tolist())
        updates: list[dict[str, Any]] = []
        lost_now = self._lost(self.done() & pending)
        for index in sorted(self.done() & pending):
            record = self._read_record(index)
            if record is None:  # pragma: no cover - damaged since done() read it
                continue
            if index in lost_now:
                record = {**record, "status": "pending", "error": LOST_ERROR}
            updates.append(record)
        if updates:
            rec = pd.DataFrame(updates).set_index("case")
            for column in ("status", "error", "wall_time_s"):
                table.loc[rec.index, column] = rec[column].to_numpy()
        return table

    def consolidate(self) -> pd.DataFrame:
        """Rewrite ``labels.parquet`` from the records (atomically); return the table.

        Returns
        -------
        pandas.DataFrame
            The table written, as :meth:`labels` gives it.
        """
        table = self.labels()
        write_labels(self.path / LABELS, table)
        return table


def _compressor_id(folder: Path) -> str | None:
    try:
        meta = json.loads((folder / ".zarray").read_text(encoding="utf-8"))
    except (OSError, ValueError, RecursionError):
        return None
    codec = meta.get("compressor") if isinstance(meta, dict) else None
    return codec.get("id") if isinstance(codec, dict) else codec


def read_labels(path: Path) -> pd.DataFrame:
    """Read ``labels.parquet``; a damaged table is one line, not a pyarrow traceback.

    Raises
    ------
    DatasetError
        The table is missing, unreadable or not Parquet; ``gearsim dataset`` with the same
        spec rewrites it from the plan.
    """
    import pandas as pd

    try:
        return pd.read_parquet(path)
    except Exception as exc:  # pyarrow's errors have no common base but Exception
        message = " ".join(str(exc).split())[:200] or type(exc).__name__
        raise DatasetError(
            f"dataset: {path} is damaged ({message}); run the same gearsim dataset command "
            "again to rebuild it from the spec and the case records"
        ) from None


def write_labels(path: Path, rows: Iterable[Mapping[str, Any]] | pd.DataFrame) -> None:
    import pandas as pd

    table = rows if isinstance(rows, pd.DataFrame) else pd.DataFrame(list(rows))
    table = table.reset_index(drop=True)
    with atomic_path(path) as temp:
        table.to_parquet(temp, index=False)
