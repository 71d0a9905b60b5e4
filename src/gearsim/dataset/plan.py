"""Expand a dataset spec into its cases: parameters, seeds and validated configurations.

Every case is a pure function of the spec and its index: the grid point is ``j mod G`` for
the ``j``-th case of its class, and the random draws and the simulation seed come from
``numpy.random.SeedSequence(seed, spawn_key=(index,))``, the ``index``-th child of
``SeedSequence(seed).spawn(...)``. Its first child draws the parameters, its second gives
the simulation seed. Nothing depends on how many workers run the cases or in what order.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydantic import ValidationError

from gearsim.config import (
    ConfigError,
    SimulationConfig,
    config_hash,
    config_to_dict,
    format_validation_error,
)
from gearsim.dataset.spec import (
    CHANNELS,
    ChoiceParam,
    DatasetSpec,
    GridParam,
    RangeParam,
    Scalar,
    SweepParam,
    grid_point,
    resolve_path,
    sweep_path_column,
)

__all__ = ["Case", "case_labels", "case_seeds", "plan_cases"]


@dataclass(frozen=True)
class Case:
    """One signal to simulate.

    Attributes
    ----------
    index : int
        Position in the dataset (0-based) [-]; also the row of its signal.
    class_index : int
        Position of its ``[[classes]]`` table (0-based) [-].
    label : str
        Class label.
    params : dict of str to scalar
        Value of every swept path of its class for this case, as validated.
    config : SimulationConfig
        The validated configuration, its ``seed`` the case seed.
    """

    index: int
    class_index: int
    label: str
    params: dict[str, Scalar]
    config: SimulationConfig

    @property
    def simulated_s(self) -> float:
        """Length of the signal [s]."""
        return self.config.sampling.samples / self.config.sampling.fs_hz


def case_seeds(dataset_seed: int, index: int) -> tuple[np.random.SeedSequence, int]:
    """Seed sequence of the parameter draws and simulation seed of case ``index``.

    Parameters
    ----------
    dataset_seed : int
        ``[dataset] seed`` of the spec.
    index : int
        Position of the case in the dataset (0-based) [-].

    Returns
    -------
    draws : numpy.random.SeedSequence
        Seeds the random parameters of the case.
    seed : int
        ``SimulationConfig.seed`` of the case, in [0, 2**63).
    """
    draws = np.random.SeedSequence(dataset_seed, spawn_key=(index, 0))
    sim = np.random.SeedSequence(dataset_seed, spawn_key=(index, 1))
    seed = int(sim.generate_state(1, dtype=np.uint64)[0] >> np.uint64(1))
    return draws, seed


def _draw(param: SweepParam, kind: type, rng: np.random.Generator) -> Scalar:
    if isinstance(param, ChoiceParam):
        return param.choices[int(rng.integers(len(param.choices)))]
    assert isinstance(param, RangeParam)
    if kind is int:
        return int(rng.integers(int(param.min), int(param.max) + 1))
    if param.log:
        sign = 1.0 if param.min > 0 else -1.0
        lo, hi = sorted((math.log(abs(param.min)), math.log(abs(param.max))))
        return sign * math.exp(float(rng.uniform(lo, hi)))
    return float(rng.uniform(param.min, param.max))


def _set(data: dict[str, Any], path: str, value: Any) -> None:
    """Set ``path`` (``fault.width_m``, ``bearings[*].clearance_m``) in a config dict."""
    ref = resolve_path(path)
    head, *rest = ref.field.split(".")
    if ref.bearings:
        # ``[*]`` covers the machine's bearings (two on CWRU's rig, four on the gearbox).
        for number in ref.bearings:
            if number > len(data[head]):
                if len(ref.bearings) > 1:
                    continue
                raise ConfigError(
                    f"{path}: the machine has {len(data[head])} bearings, got {head} {number}"
                )
            target = data[head][number - 1]
            for part in rest[:-1]:
                target = target.setdefault(part, {})
            target[rest[-1]] = value
        return
    node: Any = data
    for part in ref.field.split(".")[:-1]:
        if part.isdigit():  # a numbered entry of a list of tables (machine.bodies.1)
            if int(part) > len(node):
                raise ConfigError(f"{path}: the list has {len(node)} entries, got {part}")
            node = node[int(part) - 1]
        else:
            node = node.setdefault(part, {})
    node[ref.field.split(".")[-1]] = value
    if ref.field == "sampling.duration_s":
        data["sampling"]["n_samples"] = None


def _validate(data: dict[str, Any]) -> SimulationConfig:
    try:
        return SimulationConfig.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc)) from None


def _check_ranges(spec: DatasetSpec, base: dict[str, Any]) -> None:
    """Refuse a random range whose ends give an invalid configuration for some class."""
    for k, cls in enumerate(spec.classes):
        for path, param in spec.class_sweep(k).items():
            if not isinstance(param, RangeParam):
                continue
            where = f"classes[{k}].sweep" if path in cls.sweep else "sweep"
            for end in ("min", "max"):
                data = copy.deepcopy(base)
                data.setdefault("fault", {})["kind"] = cls.fault
                value = getattr(param, end)
                _set(data, path, int(value) if resolve_path(path).kind is int else value)
                try:
                    _validate(data)
                except ConfigError as exc:
                    raise ConfigError(
                        f"{where}.{path}: {end} = {value:g} is invalid for class "
                        f"{cls.label!r}: {exc}"
                    ) from None


def plan_cases(spec: DatasetSpec) -> tuple[Case, ...]:
    """Every case of ``spec``, each with its configuration validated.

    The ends of every random range are validated for every class first, so a range that
    could draw an invalid value is refused even when no draw hits it.

    Parameters
    ----------
    spec : DatasetSpec
        The parsed spec.

    Returns
    -------
    tuple of Case
        The cases in dataset order: class by class, ``class_count(k)`` each, ``index`` 0 to
        N - 1.

    Raises
    ------
    ConfigError
        One line naming the case, its class and the offending field, before any work.
    """
    base = config_to_dict(spec.base_config())
    _check_ranges(spec, base)
    cases: list[Case] = []
    index = 0
    for k, cls in enumerate(spec.classes):
        sweep = spec.class_sweep(k)
        random_paths = sorted(p for p, v in sweep.items() if not isinstance(v, GridParam))
        kinds = {p: resolve_path(p).kind for p in sweep}
        for j in range(spec.class_count(k)):
            draws, seed = case_seeds(spec.dataset.seed, index)
            rng = np.random.default_rng(draws)
            values: dict[str, Scalar] = grid_point(sweep, j)
            for path in random_paths:
                values[path] = _draw(sweep[path], kinds[path], rng)
            data = copy.deepcopy(base)
            data.setdefault("fault", {})["kind"] = cls.fault
            data["seed"] = seed
            for path, value in sorted(values.items()):
                _set(data, path, value)
            try:
                config = _validate(data)
            except ConfigError as exc:
                raise ConfigError(f"case {index} (class {cls.label!r}): {exc}") from None
            _check_channels(spec.dataset.channels, config, f"case {index} (class {cls.label!r})")
            params = {p: _read(config, p) for p in sorted(values)}
            cases.append(Case(index, k, cls.label, params, config))
            index += 1
    return tuple(cases)


def _check_channels(channels: tuple[str, ...], config: SimulationConfig, where: str) -> None:
    """Refuse a stored channel named after an accelerometer that the case does not have."""
    names = [c.channel_name for c in config.channels]
    for name in channels:
        if name not in CHANNELS and name not in names:
            raise ConfigError(
                f"{where}: dataset.channels: {name!r} is no accelerometer of the case (its "
                f"sensors: {', '.join(names)}); name it in sensors, e.g. sensors = "
                f'["{name}"]'
            )


def _read(config: SimulationConfig, path: str) -> Scalar:
    """Value of a sweep path in a validated configuration (first bearing for ``[*]``)."""
    ref = resolve_path(path)
    head, *rest = ref.field.split(".")
    obj: Any = config
    if ref.bearings:
        obj = getattr(config, head)[ref.bearings[0] - 1]
        parts = rest
    else:
        parts = ref.field.split(".")
    for part in parts:
        obj = obj[int(part) - 1] if part.isdigit() else getattr(obj, part)
    return obj


def _bearing_frequencies(config: SimulationConfig) -> dict[str, float]:
    """Characteristic frequencies of the faulty bearing (sensor bearing if healthy) [Hz]."""
    from gearsim.physics.bearing_kinematics import bearing_frequencies

    number = config.fault.bearing if config.fault.kind != "none" else config.sensor_bearing
    b = config.bearings[number - 1]
    freqs = bearing_frequencies(
        b.n_balls_per_row,
        b.ball_diameter_m,
        b.pitch_diameter_m,
        b.contact_angle_deg,
        config.shaft_speed_of_bearing_hz(number),
    )
    names = ("bpfo_hz", "bpfi_hz", "bsf_hz", "two_bsf_hz", "ftf_hz", "shaft_hz")
    return {name: float(getattr(freqs, name)) for name in names}


#: Sweep paths that the fixed label columns already hold.
_FIXED_COLUMNS = frozenset(
    {
        "fault.bearing",
        "fault.row",
        "fault.width_m",
        "fault.depth_m",
        "fault.position_deg",
        "operating.output_speed_hz",
        "operating.load_torque_nm",
        "slip.slip_percent",
        "noise.kind",
        "noise.snr_db",
        "gears.te_noise_m",
        "sampling.duration_s",
        "sensor.bearing",
    }
)


def case_labels(case: Case, version: str) -> dict[str, Any]:
    """The label-table row of a case, before it runs (status 'pending').

    Columns: the case and class, every physical parameter of the case (fault, operating
    point, clearances, slip, noise, TE noise, length), a column per swept path, the seed,
    the config hash, the package version, the faulty bearing's characteristic frequencies
    [Hz] and the whole configuration as JSON (``config_json``).

    Parameters
    ----------
    case : Case
        The planned case.
    version : str
        gearsim version that makes the dataset (the ``gearsim_version`` column).

    Returns
    -------
    dict
        Column name -> value, in SI units with the unit in the name (``fault_width_m``
        [m], ``output_speed_hz`` [Hz], ``load_torque_nm`` [N m]); NaN (floats) or 0
        (bearing and row numbers) for fault fields of a healthy case; ``status``
        ``"pending"``, ``error`` empty and ``wall_time_s`` NaN until the case runs.
    """
    c = case.config
    healthy = c.fault.kind == "none"
    row: dict[str, Any] = {
        "case": case.index,
        "class": case.label,
        "class_index": case.class_index,
        "fault_kind": c.fault.kind,
        "fault_bearing": 0 if healthy else c.fault.bearing,
        "fault_row": 0 if healthy else c.fault.row,
        "fault_width_m": math.nan if healthy else c.fault.effective_width_m,
        "fault_depth_m": math.nan if healthy or c.fault.depth_m is None else c.fault.depth_m,
        "fault_position_deg": math.nan if healthy else c.fault.position_deg,
        "output_speed_hz": c.operating.output_speed_hz,
        "input_speed_hz": c.input_speed_hz,
        "load_torque_nm": c.operating.load_torque_nm,
    }
    for n, bearing in enumerate(c.bearings, start=1):
        row[f"bearing{n}_clearance_m"] = bearing.clearance_m
    row.update(
        {
            "slip_percent": c.slip.slip_percent,
            "noise_kind": c.noise.kind,
            "snr_db": c.noise.snr_db,
            "te_noise_m": c.gears.te_noise_m,
            "fs_hz": c.sampling.fs_hz,
            "n_samples": c.sampling.samples,
            "duration_s": c.sampling.samples / c.sampling.fs_hz,
            "sensor_bearing": c.sensor_bearing,
        }
    )
    for path, value in case.params.items():
        if path in _FIXED_COLUMNS or (
            path.startswith("bearings[") and path.endswith("].clearance_m")
        ):
            continue
        column = sweep_path_column(path)
        if column not in row:
            row[column] = value
    row.update(_bearing_frequencies(c))
    row.update(
        {
            "seed": c.seed,
            "config_hash": config_hash(c),
            "gearsim_version": version,
            "status": "pending",
            "error": "",
            "wall_time_s": math.nan,
            "config_json": c.model_dump_json(),
        }
    )
    return row


def class_counts(cases: tuple[Case, ...]) -> Mapping[str, int]:
    """Number of cases of each class label [-].

    Parameters
    ----------
    cases : tuple of Case
        The planned cases.

    Returns
    -------
    mapping of str to int
        Class label -> number of cases [-], in the order the labels first appear.
    """
    counts: dict[str, int] = {}
    for case in cases:
        counts[case.label] = counts.get(case.label, 0) + 1
    return counts
