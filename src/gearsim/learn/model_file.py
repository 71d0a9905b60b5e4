"""Model files that are safe to load: numpy arrays and a JSON header in a zip, no pickle.

A model file is a ``.npz``-compatible zip archive of exactly these members, each a
``.npy`` array of a fixed numeric dtype: ``header`` (uint8, the UTF-8 JSON header),
``mean``, ``scale``, ``intercept`` (float64, 1-D) and ``coef`` (float64, 2-D). The header
holds the format and its version, the gearsim version that wrote it, the training spec's
hash, the feature definition and names, the classes and the training counts.

Loading reads each member with ``numpy.lib.format.read_array(..., allow_pickle=False)``
after checking its declared dtype, so an object array (a pickle payload) is refused before
any byte of it is decoded; any other member, dtype, shape or header key is refused too,
with one line that names it.

Writing is deterministic (fixed member order and zip timestamps, JSON with sorted keys), so
the same model gives the same file bit for bit, and atomic
(:func:`gearsim.atomic_files.atomic_path`).
"""

from __future__ import annotations

import io
import json
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gearsim.errors import GearsimError
from gearsim.learn.classifier import LinearClassifier
from gearsim.learn.features import FeatureDefinition, feature_names

__all__ = ["FORMAT", "FORMAT_VERSION", "ModelFile", "ModelFileError", "load_model", "save_model"]

FORMAT = "gearsim-bearing-classifier"
FORMAT_VERSION = 1
#: Largest model file read [bytes] (a real one is a few tens of kB).
MAX_MODEL_BYTES = 16 * 2**20

_MEMBERS: dict[str, tuple[str, int]] = {
    # name -> (dtype string, ndim)
    "header": ("|u1", 1),
    "mean": ("<f8", 1),
    "scale": ("<f8", 1),
    "intercept": ("<f8", 1),
    "coef": ("<f8", 2),
}
_HEADER_KEYS = {
    "format",
    "format_version",
    "gearsim_version",
    "spec_hash",
    "classes",
    "feature_names",
    "feature_definition",
    "training",
}
_FIXED_TIME = (1980, 1, 1, 0, 0, 0)


class ModelFileError(GearsimError, ValueError):
    """A model file that is not one gearsim wrote, or that it refuses to read."""


@dataclass(frozen=True)
class ModelFile:
    """A loaded model: the classifier, its features and where it came from.

    Attributes
    ----------
    classifier : LinearClassifier
    definition : FeatureDefinition
    gearsim_version : str
        Version of gearsim that wrote the file.
    spec_hash : str
        Hash of the training spec.
    training : dict
        Training counts (records per class, sampling rates) as stored.
    """

    classifier: LinearClassifier
    definition: FeatureDefinition
    gearsim_version: str
    spec_hash: str
    training: dict[str, Any]

    def __repr__(self) -> str:
        classes = "/".join(self.classifier.classes)
        return (
            f"ModelFile(spec {self.spec_hash}, gearsim {self.gearsim_version}, classes "
            f"{classes}, {len(self.classifier.feature_names)} features)"
        )


def _npy_bytes(array: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.lib.format.write_array(buf, np.ascontiguousarray(array), allow_pickle=False)
    return buf.getvalue()


def model_bytes(model: ModelFile) -> bytes:
    """The file's content for ``model`` (deterministic).

    Parameters
    ----------
    model : ModelFile

    Returns
    -------
    bytes
    """
    c = model.classifier
    header = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "gearsim_version": model.gearsim_version,
        "spec_hash": model.spec_hash,
        "classes": list(c.classes),
        "feature_names": list(c.feature_names),
        "feature_definition": model.definition.to_dict(),
        "training": model.training,
    }
    text = json.dumps(header, sort_keys=True, indent=1, allow_nan=False)
    arrays = {
        "header": np.frombuffer(text.encode("utf-8"), dtype=np.uint8),
        "mean": c.mean.astype("<f8"),
        "scale": c.scale.astype("<f8"),
        "intercept": c.intercept.astype("<f8"),
        "coef": c.coef.astype("<f8"),
    }
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for name in _MEMBERS:
            info = zipfile.ZipInfo(f"{name}.npy", date_time=_FIXED_TIME)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, _npy_bytes(arrays[name]))
    return buf.getvalue()


def save_model(model: ModelFile, path: str | Path) -> Path:
    """Write a model file atomically (never a half-written file at ``path``).

    Parameters
    ----------
    model : ModelFile
    path : str or Path

    Returns
    -------
    Path
    """
    from gearsim.atomic_files import atomic_write_bytes

    return atomic_write_bytes(path, model_bytes(model))


def _read_member(zf: zipfile.ZipFile, name: str, where: str) -> np.ndarray:
    dtype, ndim = _MEMBERS[name]
    with zf.open(f"{name}.npy") as fh:
        raw = io.BytesIO(fh.read(MAX_MODEL_BYTES + 1))
    try:
        version = np.lib.format.read_magic(raw)
        if version == (1, 0):
            shape, _, declared = np.lib.format.read_array_header_1_0(raw)
        elif version == (2, 0):
            shape, _, declared = np.lib.format.read_array_header_2_0(raw)
        else:
            raise ModelFileError(f"{where}: member {name}.npy: unsupported .npy version")
    except ValueError as exc:
        raise ModelFileError(f"{where}: member {name}.npy is not a .npy array ({exc})") from None
    if declared.str != dtype:
        raise ModelFileError(
            f"{where}: member {name}.npy has dtype {declared.str!r}, expected {dtype!r} "
            "(object arrays and pickled data are refused)"
        )
    if len(shape) != ndim:
        raise ModelFileError(f"{where}: member {name}.npy has {len(shape)} dimensions, not {ndim}")
    raw.seek(0)
    try:
        return np.lib.format.read_array(raw, allow_pickle=False)
    except ValueError as exc:
        raise ModelFileError(f"{where}: member {name}.npy cannot be read ({exc})") from None


def _header(data: np.ndarray, where: str) -> dict[str, Any]:
    try:
        header = json.loads(data.tobytes().decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ModelFileError(f"{where}: header is not JSON ({exc})") from None
    if not isinstance(header, dict):
        raise ModelFileError(f"{where}: header is not a JSON object")
    keys = set(header)
    if keys != _HEADER_KEYS:
        extra, missing = sorted(keys - _HEADER_KEYS), sorted(_HEADER_KEYS - keys)
        what = (f"unexpected key {extra[0]!r}" if extra else "") or f"missing key {missing[0]!r}"
        raise ModelFileError(f"{where}: header: {what}")
    if header["format"] != FORMAT:
        raise ModelFileError(f"{where}: header: format {header['format']!r}, expected {FORMAT!r}")
    if header["format_version"] != FORMAT_VERSION:
        raise ModelFileError(
            f"{where}: header: format_version {header['format_version']!r}, this gearsim reads "
            f"{FORMAT_VERSION}"
        )
    for key in ("gearsim_version", "spec_hash"):
        if not isinstance(header[key], str):
            raise ModelFileError(f"{where}: header: {key} must be a string")
    for key in ("classes", "feature_names"):
        value = header[key]
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise ModelFileError(f"{where}: header: {key} must be a list of strings")
    if not isinstance(header["feature_definition"], dict) or not isinstance(
        header["training"], dict
    ):
        raise ModelFileError(f"{where}: header: feature_definition and training must be objects")
    return header


def load_model(path: str | Path) -> ModelFile:
    """Read a model file, refusing anything but the arrays and header gearsim writes.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    ModelFile

    Raises
    ------
    ModelFileError
        Not a zip of exactly the expected ``.npy`` members, a member of another dtype (an
        object array, i.e. pickled data) or shape, a bad header, a feature definition or
        feature list this gearsim does not compute, or a model of inconsistent shapes.
    """
    p = Path(path)
    where = f"model {p.name}"
    try:
        size = p.stat().st_size
    except OSError as exc:
        raise ModelFileError(f"{where}: cannot read ({exc.strerror or exc})") from None
    if size > MAX_MODEL_BYTES:
        raise ModelFileError(f"{where}: {size} bytes, larger than {MAX_MODEL_BYTES}")
    try:
        with zipfile.ZipFile(p) as zf:
            members = sorted(zf.namelist())
            expected = sorted(f"{m}.npy" for m in _MEMBERS)
            if members != expected:
                extra = sorted(set(members) - set(expected))
                missing = sorted(set(expected) - set(members))
                what = f"unexpected member {extra[0]!r}" if extra else f"no {missing[0]!r}"
                raise ModelFileError(f"{where}: not a gearsim model file ({what})")
            arrays = {name: _read_member(zf, name, where) for name in _MEMBERS}
    except zipfile.BadZipFile:
        raise ModelFileError(f"{where}: not a gearsim model file (not a zip archive)") from None
    header = _header(arrays["header"], where)
    try:
        definition = FeatureDefinition.from_dict(header["feature_definition"])
    except (TypeError, ValueError) as exc:
        raise ModelFileError(f"{where}: header: feature_definition: {exc}") from None
    names = tuple(header["feature_names"])
    if names != feature_names(definition):
        raise ModelFileError(
            f"{where}: header: feature_names differ from the features this gearsim computes"
        )
    try:
        classifier = LinearClassifier(
            classes=tuple(header["classes"]),
            feature_names=names,
            mean=arrays["mean"],
            scale=arrays["scale"],
            coef=arrays["coef"],
            intercept=arrays["intercept"],
        )
    except ValueError as exc:
        raise ModelFileError(f"{where}: {exc}") from None
    return ModelFile(
        classifier=classifier,
        definition=definition,
        gearsim_version=header["gearsim_version"],
        spec_hash=header["spec_hash"],
        training=header["training"],
    )
