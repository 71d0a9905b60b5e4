"""The dataset specification: a validated description of which cases to simulate.

A spec is a TOML document with four parts::

    [dataset]                      # seed, base preset, signal length, storage options
    seed = 42
    preset = "unsw"
    n_samples = 16384
    float32 = true

    [base]                         # optional: overrides of the base configuration
    solver.settle_s = 0.02

    [sweep]                        # parameters of every class: grid lists or random draws
    operating.output_speed_hz = [5.0, 10.0]
    fault.width_m = {min = 0.3e-3, max = 1.2e-3}
    fault.bearing = {choices = [2, 3]}
    "bearings[*].clearance_m" = {min = -5e-6, max = 0.0}

    [[classes]]                    # one table per class: fault kind, count, own sweep
    fault = "outer"
    count = 100

A grid parameter (a list) is crossed with the other grid parameters of its class and the
cases of the class walk that grid in order (case ``j`` takes grid point ``j mod G``). A random
parameter (``{min, max}``, ``{min, max, log = true}`` or ``{choices = [...]}``) is drawn for
each case from a generator seeded by the dataset seed and the case index alone, so a case's
content never depends on the number of workers or the order in which cases run.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from gearsim.config import ConfigError, SimulationConfig, format_validation_error, read_toml
from gearsim.config.models import FaultKind
from gearsim.config.paths import parse_path
from gearsim.dataset.channels import ACCELEROMETER_NAME, CHANNELS

__all__ = [
    "ACCELEROMETER_NAME",
    "CHANNELS",
    "MAX_CASES",
    "ChoiceParam",
    "ClassSpec",
    "DatasetSection",
    "DatasetSpec",
    "GridParam",
    "RangeParam",
    "load_spec",
    "resolve_path",
    "spec_from_dict",
    "spec_hash",
    "sweep_path_column",
]


Scalar = bool | int | float | str

MAX_CASES = 100_000
"""Most cases one dataset may have [-]: planning validates and holds every case (about
25 kB each, so 2.5 GB at the limit) before the first one runs."""

#: Paths that may not be swept: they define the dataset's shared time axis or the case seed.
_NOT_SWEEPABLE = {
    "sampling.fs_hz": "one sampling rate per dataset; set it in [base]",
    "sampling.n_samples": "set the signal length in [dataset] or sweep sampling.duration_s",
    "seed": "each case's seed is derived from [dataset] seed and the case index",
    "fault.kind": "the fault kind is set by each [[classes]] table",
}


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)


class GridParam(_Frozen):
    """A grid parameter: every value in ``values`` in turn (crossed with other grids)."""

    values: Annotated[tuple[Scalar, ...], Field(min_length=1)]

    def as_json(self) -> Any:
        """The parameter as it is written in the spec and hashed.

        Returns
        -------
        list
            The grid values, in order.
        """
        return list(self.values)


class RangeParam(_Frozen):
    """A random parameter drawn uniformly from ``[min, max]``.

    Integer fields (``fault.bearing``, ``fault.row``) draw integers, both ends included.
    ``log = true`` draws uniformly in log space (both ends of the same sign, not zero).
    """

    min: float
    max: float
    log: bool = False

    @model_validator(mode="after")
    def _not_empty(self) -> RangeParam:
        if not self.max > self.min:
            raise ValueError(
                f"max: empty range, max ({self.max:g}) must exceed min ({self.min:g}); "
                "give a one-item list for a fixed value"
            )
        if self.log and (self.min * self.max <= 0):
            raise ValueError("log: a log range needs min and max of the same sign, not zero")
        return self

    def as_json(self) -> Any:
        """The parameter as it is written in the spec and hashed.

        Returns
        -------
        dict
            ``{"min": ..., "max": ..., "log": ...}``, the ends in the field's unit.
        """
        return {"min": self.min, "max": self.max, "log": self.log}


class ChoiceParam(_Frozen):
    """A random parameter drawn with equal probability from ``choices``."""

    choices: Annotated[tuple[Scalar, ...], Field(min_length=1)]

    def as_json(self) -> Any:
        """The parameter as it is written in the spec and hashed.

        Returns
        -------
        dict
            ``{"choices": [...]}``, in order.
        """
        return {"choices": list(self.choices)}


SweepParam = GridParam | RangeParam | ChoiceParam
_LEAF_KEYS = {"min", "max", "log", "choices"}


@dataclass(frozen=True)
class _FieldRef:
    """Where a sweep path points in ``SimulationConfig``: its python type and bearings."""

    kind: type
    bearings: tuple[int, ...]  # 1-based bearing numbers for bearings[..] paths, else ()
    field: str  # dotted path inside the config ("bearings.clearance_m" for all bearings)


def _field_type(annotation: Any) -> type | None:
    """Python scalar type (int, float, str, bool) behind a pydantic field annotation."""
    import types
    import typing

    args = [annotation]
    while args:
        current = args.pop()
        if current in (int, float, str, bool):
            return current
        origin = typing.get_origin(current)
        if origin is typing.Literal:
            return str
        if origin in (typing.Annotated,):
            args.append(typing.get_args(current)[0])
        elif origin in (typing.Union, types.UnionType):
            args.extend(a for a in typing.get_args(current) if a is not type(None))
    return None


def resolve_path(path: str) -> _FieldRef:
    """Check that ``path`` names a scalar field of ``SimulationConfig``.

    Paths are dotted (``fault.width_m``); per-bearing fields take ``bearings[*]`` (all four)
    or ``bearings[N]`` (N = 1..4), likewise ``supports``.

    Parameters
    ----------
    path : str
        A sweep path as written in the spec.

    Returns
    -------
    _FieldRef
        The field's Python type (``kind``: int, float, str or bool), the 1-based bearing
        numbers it covers (``bearings``, empty for other fields) and its dotted path in the
        configuration without the index (``field``).

    Raises
    ------
    ValueError
        One line starting with ``path``: an unknown field, a table, a bad bearing index, or
        a path that cannot be swept (``sampling.fs_hz``, ``seed``, ...).
    """
    if path in _NOT_SWEEPABLE:
        raise ValueError(f"{path}: cannot be swept: {_NOT_SWEEPABLE[path]}")
    try:
        ref = parse_path(path, need_index=True)  # the grammar of gearsim.config.paths
    except ConfigError as exc:
        raise ValueError(str(exc)) from None
    model: type[BaseModel] = SimulationConfig
    parts = ref.field.split(".")
    bearings = ref.numbers
    clean: list[str] = []
    depth = 0
    while depth < len(parts):
        name = parts[depth]
        fields = model.model_fields
        if name not in fields:
            where = ".".join(clean) or "the configuration"
            raise ValueError(f"{path}: unknown config field {name!r} in {where}")
        clean.append(name)
        annotation = fields[name].annotation
        if depth == 0 and ref.group is not None:
            annotation = _table_list_item(annotation)
        sub = _sub_model(annotation)
        item = _table_list_item(annotation) if sub is None else None
        if sub is not None:
            model = sub
            depth += 1
            continue
        if item is not None and ref.group is None:
            # A numbered entry of a list of tables: ``machine.bodies.1.mass_kg``.
            index = parts[depth + 1] if depth + 1 < len(parts) else ""
            if not index.isdigit() or int(index) < 1:
                raise ValueError(f"{path}: {name} is a list of tables; name one by its number")
            clean.append(index)
            model = item
            depth += 2
            continue
        if depth != len(parts) - 1:
            raise ValueError(f"{path}: {name} is a value, not a table")
        kind = _field_type(annotation)
        if kind is None:
            raise ValueError(f"{path}: is not a scalar field")
        return _FieldRef(kind=kind, bearings=bearings, field=".".join(clean))
    raise ValueError(f"{path}: is a table; name one of its fields")


def _sub_model(annotation: Any) -> type[BaseModel] | None:
    """The model class of a sub-table field (optional or not), else None."""
    import types
    import typing

    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        models = [
            a
            for a in typing.get_args(annotation)
            if isinstance(a, type) and issubclass(a, BaseModel)
        ]
        return models[0] if len(models) == 1 else None
    return None


def _table_list_item(annotation: Any) -> type[BaseModel] | None:
    """The item model of a list-of-tables field (``tuple[Model, ...]``, possibly annotated
    or optional), else None."""
    import typing

    if typing.get_origin(annotation) is typing.Annotated:
        return _table_list_item(typing.get_args(annotation)[0])
    if typing.get_origin(annotation) is tuple:
        args = [a for a in typing.get_args(annotation) if a is not Ellipsis]
        if args and all(isinstance(a, type) and issubclass(a, BaseModel) for a in args):
            return args[0]
    for arg in typing.get_args(annotation):
        if arg is not type(None) and typing.get_origin(arg) is not None:
            found = _table_list_item(arg)
            if found is not None:
                return found
    return None


def _flatten_sweep(raw: Any, prefix: str = "") -> dict[str, Any]:
    """``{"fault": {"width_m": [...]}}`` -> ``{"fault.width_m": [...]}`` (TOML dotted keys)."""
    if not isinstance(raw, Mapping):
        raise ValueError(f"{prefix or 'sweep'}: must be a table")
    flat: dict[str, Any] = {}
    for key, value in raw.items():
        path = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, Mapping) and not (_LEAF_KEYS & set(value)):
            flat.update(_flatten_sweep(value, path))
        else:
            flat[path] = value
    return flat


def _parse_param(path: str, value: Any) -> SweepParam:
    """Validate one sweep entry into a grid, range or choice parameter."""
    if isinstance(value, SweepParam):
        return value
    try:
        if isinstance(value, list | tuple):
            param: SweepParam = GridParam(values=tuple(value))
        elif isinstance(value, Mapping) and "choices" in value:
            param = ChoiceParam.model_validate(value)
        elif isinstance(value, Mapping):
            param = RangeParam.model_validate(value)
        else:
            raise ValueError(
                f"must be a list (grid), {{min, max}} (random range) or {{choices = [...]}}, "
                f"got {value!r}"
            )
    except ValidationError as exc:
        message = format_validation_error(exc).removeprefix("values: ")
        if "should have at least 1 item" in message:
            message = "choices: empty list" if message.startswith("choices") else "empty list"
        joiner = "." if re.match(r"^[A-Za-z_]\w*: ", message) else ": "
        raise ValueError(f"{path}{joiner}{message.lstrip(': ')}") from None
    ref = resolve_path(path)
    if isinstance(param, RangeParam) and ref.kind not in (int, float):
        raise ValueError(f"{path}: a {{min, max}} range needs a numeric field; use choices")
    if isinstance(param, RangeParam) and ref.kind is int:
        if param.min != int(param.min) or param.max != int(param.max) or param.log:
            raise ValueError(f"{path}: an integer field needs integer min and max, no log")
    return param


def _parse_sweep(raw: Any) -> dict[str, SweepParam]:
    if raw is None:
        return {}
    if isinstance(raw, Mapping) and all(isinstance(v, SweepParam) for v in raw.values()):
        flat = dict(raw)
    else:
        flat = _flatten_sweep(raw)
    for path in flat:
        resolve_path(path)
    return {path: _parse_param(path, value) for path, value in flat.items()}


def _sweep_json(sweep: Mapping[str, SweepParam]) -> dict[str, Any]:
    return {path: sweep[path].as_json() for path in sorted(sweep)}


class DatasetSection(_Frozen):
    """The ``[dataset]`` table.

    Attributes
    ----------
    seed : int
        Dataset seed [-]; with the case index it fixes every case's parameters and noise.
    preset : str
        Base configuration preset ('unsw').
    n_samples : int or None
        Samples per signal [-]; or
    duration_s : float or None
        duration of each signal [s]. Neither: the preset's length.
    float32 : bool
        Store signals as float32 (half the space) instead of float64.
    channels : tuple of str
        Signal channels to store: 'acceleration' (with noise, always first),
        'clean_acceleration', 'tacho', and the name of any accelerometer of the cases'
        ``sensors`` (its signal with noise, e.g. 'DE' and 'FE' of the ``cwru`` preset).
    description : str
        Free text kept with the dataset.
    """

    seed: Annotated[int, Field(ge=0, lt=2**63)] = 0
    preset: str = "unsw"
    n_samples: Annotated[int, Field(ge=16, le=200_000_000)] | None = None
    duration_s: Annotated[float, Field(gt=0, le=3600)] | None = None
    float32: bool = False
    channels: Annotated[tuple[str, ...], Field(min_length=1)] = ("acceleration",)
    description: str = ""

    @model_validator(mode="after")
    def _check(self) -> DatasetSection:
        if self.n_samples is not None and self.duration_s is not None:
            raise ValueError("duration_s: give n_samples or duration_s, not both")
        if self.channels[0] != "acceleration" or len(set(self.channels)) != len(self.channels):
            raise ValueError(
                "channels: must start with 'acceleration' and name each channel once, "
                f"got {list(self.channels)}"
            )
        for name in self.channels:
            if name not in CHANNELS and not ACCELEROMETER_NAME.match(name):
                raise ValueError(
                    f"channels: {name[:40]!r} is neither {', '.join(CHANNELS)} nor an "
                    "accelerometer's name (letters, digits and underscores, at most 32)"
                )
        return self


class ClassSpec(_Frozen):
    """One ``[[classes]]`` table: a fault kind, a number of cases and optional own sweep.

    Attributes
    ----------
    fault : {'none', 'outer', 'inner', 'ball'}
        Fault kind of every case of the class.
    count : int or None
        Number of cases [-]; None: one case per point of the class's grid.
    name : str or None
        Class label in the label table; None: the fault kind.
    sweep : dict
        Parameters of this class only; they replace the same paths of ``[sweep]``.
    """

    fault: FaultKind
    count: Annotated[int, Field(ge=1, le=10_000_000)] | None = None
    name: Annotated[str, Field(min_length=1, max_length=64)] | None = None
    sweep: dict[str, SweepParam] = Field(default_factory=dict)

    @field_validator("sweep", mode="before")
    @classmethod
    def _sweep(cls, raw: Any) -> dict[str, SweepParam]:
        return _parse_sweep(raw)

    @field_validator("count", mode="before")
    @classmethod
    def _count(cls, raw: Any) -> Any:
        if isinstance(raw, bool):
            raise ValueError("must be a whole number of cases, not a boolean")
        return raw

    @property
    def label(self) -> str:
        """Class label [-]."""
        return self.name if self.name is not None else self.fault


class DatasetSpec(_Frozen):
    """A whole dataset: ``[dataset]``, ``[base]``, ``[sweep]`` and ``[[classes]]``.

    Attributes
    ----------
    dataset : DatasetSection
    base : dict
        Overrides of the preset in the layout of a configuration TOML file (validated).
    sweep : dict of str to GridParam, RangeParam or ChoiceParam
        Parameters shared by every class, keyed by config path.
    classes : tuple of ClassSpec
        At least one class; labels must be unique.
    """

    dataset: DatasetSection = DatasetSection()
    base: dict[str, Any] = Field(default_factory=dict)
    sweep: dict[str, SweepParam] = Field(default_factory=dict)
    classes: tuple[ClassSpec, ...]

    @field_validator("sweep", mode="before")
    @classmethod
    def _sweep(cls, raw: Any) -> dict[str, SweepParam]:
        return _parse_sweep(raw)

    @model_validator(mode="after")
    def _check(self) -> DatasetSpec:
        if not self.classes:
            raise ValueError("classes: give at least one [[classes]] table")
        labels = [c.label for c in self.classes]
        for label in labels:
            if labels.count(label) > 1:
                raise ValueError(f"classes: class name {label!r} is used twice; give each a name")
        if self.n_cases > MAX_CASES:
            raise ValueError(
                f"classes: {self.n_cases} cases in all, over the limit of {MAX_CASES} per "
                "dataset (planning holds every case in memory, about 25 kB each); "
                "split it into several datasets with different seeds"
            )
        self.base_config()  # raises ConfigError (a ValueError) naming the field
        return self

    def base_config(self) -> SimulationConfig:
        """The configuration every case starts from: preset, ``[base]``, signal length.

        Returns
        -------
        SimulationConfig
            The preset ``[dataset] preset``, updated by ``[base]``, with the signal length
            ``[dataset] n_samples`` or ``duration_s`` [s] when given.

        Raises
        ------
        ValueError
            ``[base]`` is not a valid configuration; the message names ``base.FIELD``.
        """
        from gearsim.config import config_from_toml_dict, preset, updated

        try:
            config = config_from_toml_dict(self.base, base=preset(self.dataset.preset))
        except ConfigError as exc:
            raise ValueError(f"base.{exc}") from None
        if self.dataset.n_samples is not None:
            config = updated(
                config, {"sampling.n_samples": self.dataset.n_samples, "sampling.duration_s": None}
            )
        elif self.dataset.duration_s is not None:
            config = updated(
                config, {"sampling.n_samples": None, "sampling.duration_s": self.dataset.duration_s}
            )
        return config

    def class_sweep(self, index: int) -> dict[str, SweepParam]:
        """The merged sweep of class ``index`` (0-based): ``[sweep]`` then the class's own.

        A healthy class (fault 'none') ignores the ``fault.*`` entries of ``[sweep]``.

        Parameters
        ----------
        index : int
            Position of the ``[[classes]]`` table (0-based) [-].

        Returns
        -------
        dict of str to SweepParam
            Sweep path -> parameter; the class's own entries replace the shared ones.
        """
        merged = {**self.sweep, **self.classes[index].sweep}
        if self.classes[index].fault == "none":
            merged = {p: v for p, v in merged.items() if not p.startswith("fault.")}
        return merged

    def class_count(self, index: int) -> int:
        """Number of cases of class ``index`` [-].

        Parameters
        ----------
        index : int
            Position of the ``[[classes]]`` table (0-based) [-].

        Returns
        -------
        int
            The class's ``count``, or the size of its grid when it gives none [-].
        """
        cls = self.classes[index]
        if cls.count is not None:
            return cls.count
        return grid_size(self.class_sweep(index))

    @property
    def n_cases(self) -> int:
        """Total number of cases [-]."""
        return sum(self.class_count(i) for i in range(len(self.classes)))

    def canonical(self) -> dict[str, Any]:
        """Plain, order-independent JSON form (what the spec hash covers).

        Returns
        -------
        dict
            ``dataset``, ``base``, ``sweep`` and ``classes``, every sweep parameter in its
            ``as_json`` form and every sweep sorted by path.
        """
        return {
            "dataset": self.dataset.model_dump(mode="json"),
            "base": self.base,
            "sweep": _sweep_json(self.sweep),
            "classes": [
                {"fault": c.fault, "count": c.count, "name": c.name, "sweep": _sweep_json(c.sweep)}
                for c in self.classes
            ],
        }


def grid_size(sweep: Mapping[str, SweepParam]) -> int:
    """Number of points of the Cartesian product of the grid parameters [-].

    Parameters
    ----------
    sweep : mapping of str to SweepParam
        Sweep path -> parameter; random parameters do not count.

    Returns
    -------
    int
        The product of the grid parameters' lengths; 1 when there is no grid [-].
    """
    return math.prod(len(p.values) for p in sweep.values() if isinstance(p, GridParam))


def grid_point(sweep: Mapping[str, SweepParam], index: int) -> dict[str, Scalar]:
    """Point ``index mod G`` of the grid, computed alone (the grid is never built).

    The order is that of :func:`grid_points`: paths sorted, the last one varying fastest.
    A crossed grid of many parameters can hold more points than memory; each case needs
    only its own, so this costs one division per grid path.

    Parameters
    ----------
    sweep : mapping of str to SweepParam
        Sweep path -> parameter; random parameters are left out.
    index : int
        Point number; taken modulo ``grid_size(sweep)`` [-].

    Returns
    -------
    dict
        Grid path -> value; empty when there is no grid.
    """
    paths = sorted(p for p, v in sweep.items() if isinstance(v, GridParam))
    grids = [sweep[p] for p in paths]
    rest = index % max(1, math.prod(len(g.values) for g in grids if isinstance(g, GridParam)))
    point: dict[str, Scalar] = {}
    for path, grid in zip(reversed(paths), reversed(grids), strict=True):
        assert isinstance(grid, GridParam)
        rest, k = divmod(rest, len(grid.values))
        point[path] = grid.values[k]
    return dict(sorted(point.items()))


def grid_points(sweep: Mapping[str, SweepParam]) -> list[dict[str, Scalar]]:
    """Points of the grid, in the order cases walk it (paths sorted, last varies fastest).

    Parameters
    ----------
    sweep : mapping of str to SweepParam
        Sweep path -> parameter; random parameters are left out.

    Returns
    -------
    list of dict
        One dict (grid path -> value) per point, ``grid_size(sweep)`` of them; a single
        empty dict when there is no grid. Builds the whole grid: use :func:`grid_point`
        for one point of a large one.
    """
    return [grid_point(sweep, j) for j in range(grid_size(sweep))]


def sweep_path_column(path: str) -> str:
    """Label-table column of a sweep path.

    ``fault.width_m`` -> ``fault_width_m``; ``bearings[*].clearance_m`` ->
    ``bearings_all_clearance_m``; ``bearings[2].clearance_m`` -> ``bearings_2_clearance_m``.

    Parameters
    ----------
    path : str
        A sweep path.

    Returns
    -------
    str
        The column name (the unit suffix of the field kept).
    """
    return path.replace("[*]", "_all").replace("[", "_").replace("]", "").replace(".", "_")


def _mesh_tables(spec: DatasetSpec) -> list[str]:
    """Every mesh-stiffness CSV path a spec's cases can read."""
    paths = {spec.base_config().gears.mesh_stiffness_csv}
    for sweep in (spec.sweep, *(c.sweep for c in spec.classes)):
        param = sweep.get("gears.mesh_stiffness_csv")
        if isinstance(param, GridParam):
            paths.update(str(v) for v in param.values)
        elif isinstance(param, ChoiceParam):
            paths.update(str(v) for v in param.choices)
    return sorted(p for p in paths if p)


def spec_hash(spec: DatasetSpec) -> str:
    """Stable SHA-256 (hex, 16 characters) of the spec's canonical JSON.

    The content of every mesh-stiffness CSV the spec names is part of it, so a dataset is
    not resumed into an edited table.

    Parameters
    ----------
    spec : DatasetSpec
        The parsed spec.

    Returns
    -------
    str
        The first 16 hexadecimal digits of the SHA-256 of the canonical JSON (sorted keys).
    """
    from gearsim.config.io import file_sha256

    data = spec.canonical()
    tables = _mesh_tables(spec)
    if tables:
        data["mesh_stiffness_csv_sha256"] = {p: file_sha256(p) for p in tables}
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def spec_from_dict(data: Mapping[str, Any]) -> DatasetSpec:
    """Validate a spec document.

    Parameters
    ----------
    data : mapping
        The spec as parsed from TOML: ``[dataset]``, ``[base]``, ``[sweep]`` and
        ``[[classes]]``.

    Returns
    -------
    DatasetSpec
        The validated spec.

    Raises
    ------
    ConfigError
        One line naming the offending field (``sweep.fault.width_m: ...``).
    """
    data = dict(data)
    config_sections = sorted(set(data) & set(SimulationConfig.model_fields))
    if "classes" not in data and config_sections:
        # A simulation config given where a spec belongs: say so, rather than list the
        # spec's missing fields and the config's unknown ones.
        sections = ", ".join(f"[{name}]" for name in config_sections[:3])
        raise ConfigError(
            f"spec: this looks like a simulation config ({sections}), not a dataset spec, which "
            "needs [[classes]] and may have [dataset], [base] and [sweep] (docs/datasets.md); "
            "to simulate it: gearsim simulate --config FILE"
        )
    try:
        return DatasetSpec.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc)) from None


def load_spec(path: str | Path) -> DatasetSpec:
    """Read and validate a spec TOML file (see the module docstring for its layout).

    Parameters
    ----------
    path : str or Path
        The spec file (UTF-8 TOML).

    Returns
    -------
    DatasetSpec
        The validated spec.

    Raises
    ------
    ConfigError
        One line: the file is missing, a folder, not UTF-8, not TOML, unreadable, or the
        spec is invalid (naming the field).
    """
    data = read_toml(path, what="spec")
    return spec_from_dict(data)
