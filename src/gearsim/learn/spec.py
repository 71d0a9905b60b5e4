"""Training specs: a dataset spec (docs/datasets.md) plus a ``[model]`` table.

```toml
[model]
feature_fs_hz = [48000.0, 12000.0]   # features at each rate; default: the dataset's rate
regularisation_c = 1.0               # inverse L2 strength of the logistic regression
[model.features]                     # optional: fields of FeatureDefinition
max_duration_s = 4.0
```

Each rate must divide the dataset's ``sampling.fs_hz`` by an integer (2 to 16, or 1): a
simulated record is decimated to it (polyphase, ``scipy.signal.resample_poly``) before its
features are computed, so one simulated set trains a model for several sampling rates.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gearsim.config import ConfigError
from gearsim.dataset.spec import DatasetSpec, spec_from_dict, spec_hash
from gearsim.learn.background import BackgroundSpec, background_from_dict
from gearsim.learn.features import FeatureDefinition

__all__ = ["TrainSpec", "load_train_spec", "train_spec_from_dict"]

_MODEL_KEYS = {"feature_fs_hz", "regularisation_c", "features", "background"}
_MAX_DECIMATION = 16
_C_RANGE = (1e-4, 1e4)


@dataclass(frozen=True)
class TrainSpec:
    """A validated training spec.

    Attributes
    ----------
    dataset : DatasetSpec
        The simulated training set.
    feature_fs_hz : tuple of float
        Sampling rates at which each record's features are computed [Hz].
    regularisation_c : float
        Inverse L2 regularisation strength [-].
    definition : FeatureDefinition
        The feature chain.
    background : BackgroundSpec or None
        A measured healthy recording put under every simulated record
        (``gearsim.learn.background``); None: the simulated records alone.
    """

    dataset: DatasetSpec
    feature_fs_hz: tuple[float, ...]
    regularisation_c: float
    definition: FeatureDefinition
    background: BackgroundSpec | None = None

    @property
    def dataset_fs_hz(self) -> float:
        """Sampling rate of the simulated records [Hz]."""
        return float(self.dataset.base_config().sampling.fs_hz)

    def decimation(self, fs_hz: float) -> int:
        """Integer factor from the dataset's rate down to ``fs_hz`` [-]."""
        return round(self.dataset_fs_hz / fs_hz)

    def hash(self) -> str:
        """SHA-256 (16 hex digits) of the dataset spec's hash and the model table."""
        data = {
            "dataset": spec_hash(self.dataset),
            "feature_fs_hz": list(self.feature_fs_hz),
            "regularisation_c": self.regularisation_c,
            "features": self.definition.to_dict(),
        }
        if self.background is not None:
            data["background"] = self.background.to_dict()
        text = json.dumps(data, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(f"{where}: must be a number, got {value!r}")
    return float(value)


def _definition(raw: Any) -> FeatureDefinition:
    if raw is None:
        return FeatureDefinition()
    if not isinstance(raw, Mapping):
        raise ConfigError("model.features: must be a table of FeatureDefinition fields")
    try:
        return FeatureDefinition.from_dict(dict(raw))
    except ValueError as exc:
        raise ConfigError(f"model.features.{exc}") from None


def train_spec_from_dict(data: Mapping[str, Any], base_dir: str | Path = ".") -> TrainSpec:
    """Validate a training spec document.

    Parameters
    ----------
    data : mapping
        The TOML document: a dataset spec and a ``[model]`` table.
    base_dir : str or Path
        Where a relative ``model.background.file`` is (the spec file's folder).

    Returns
    -------
    TrainSpec

    Raises
    ------
    ConfigError
        One line naming the offending field and its allowed range.
    """
    data = dict(data)
    model = data.pop("model", {})
    if not isinstance(model, Mapping):
        raise ConfigError("model: must be a table")
    for key in model:
        if key not in _MODEL_KEYS:
            raise ConfigError(
                f"model.{key}: unknown key (allowed: {', '.join(sorted(_MODEL_KEYS))})"
            )
    dataset = spec_from_dict(data)
    fs = float(dataset.base_config().sampling.fs_hz)
    raw_rates = model.get("feature_fs_hz", [fs])
    if not isinstance(raw_rates, list) or not raw_rates:
        raise ConfigError("model.feature_fs_hz: must be a non-empty list of rates [Hz]")
    rates: list[float] = []
    for value in raw_rates:
        rate = _number(value, "model.feature_fs_hz")
        factor = fs / rate if rate > 0 else 0.0
        if not (1 <= round(factor) <= _MAX_DECIMATION and abs(factor - round(factor)) < 1e-9):
            raise ConfigError(
                f"model.feature_fs_hz: {rate:g} Hz must be the dataset's {fs:g} Hz divided by "
                f"an integer 1 to {_MAX_DECIMATION}"
            )
        if rate in rates:
            raise ConfigError(f"model.feature_fs_hz: {rate:g} Hz given twice")
        rates.append(rate)
    c = _number(model.get("regularisation_c", 1.0), "model.regularisation_c")
    if not _C_RANGE[0] <= c <= _C_RANGE[1]:
        raise ConfigError(
            f"model.regularisation_c: must be in [{_C_RANGE[0]:g}, {_C_RANGE[1]:g}], got {c:g}"
        )
    return TrainSpec(
        dataset=dataset,
        feature_fs_hz=tuple(rates),
        regularisation_c=c,
        definition=_definition(model.get("features")),
        background=(
            None
            if model.get("background") is None
            else background_from_dict(model["background"], Path(base_dir))
        ),
    )


def load_train_spec(path: str | Path) -> TrainSpec:
    """Read and validate a training spec TOML file.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    TrainSpec

    Raises
    ------
    ConfigError
        One line: unreadable file, bad TOML, or an invalid field (named).
    """
    from gearsim.config import read_toml

    return train_spec_from_dict(read_toml(path, what="spec"), base_dir=Path(path).parent)
