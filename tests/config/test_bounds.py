"""Both sides of every bound of the configuration: the last value accepted, the next refused.

A bound that moves or disappears changes what a user may simulate, so each is pinned here as
the documented specification (the field tables in docs/configuration.md): an inclusive bound
(ge, le) accepts the bound itself and refuses the next float (one ulp) or integer beyond it;
an exclusive one (gt, lt) refuses the bound and accepts the next value inside. ``BOUNDS``
must list exactly the bounds the models declare, so a removed bound fails
``test_every_declared_bound_is_listed`` as well as its own pair.

The bounds that join two sections (a ball index within the bearing's balls, a spall narrower
than the ball, a row the bearing has) are checked at the end, on whole configurations.
"""

from __future__ import annotations

import math
import typing

import annotated_types
import pydantic
import pytest

from gearsim.config import ConfigError, config_from_dict, gearbox, machine, preset
from gearsim.config import models as m

#: (model, field): {"ge" | "gt": lower, "le" | "lt": upper}; a tuple field's bounds hold for
#: each element and are checked on its first.
BOUNDS: dict[tuple[str, str], dict[str, float]] = {
    ("BearingConfig", "n_balls_per_row"): {"ge": 3, "le": 64},
    ("BearingConfig", "n_rows"): {"ge": 1, "le": 2},
    ("BearingConfig", "ball_diameter_m"): {"gt": 0, "le": 0.2},
    ("BearingConfig", "pitch_diameter_m"): {"gt": 0, "le": 2.0},
    ("BearingConfig", "contact_angle_deg"): {"ge": 0, "lt": 60},
    ("BearingConfig", "hertz_constant_n_per_m1_5"): {"gt": 0},
    ("BearingConfig", "clearance_m"): {"ge": -50e-6, "le": 50e-6},
    ("BearingConfig", "damping_n_s_per_m"): {"ge": 0},
    ("BearingConfig", "contact_youngs_modulus_pa"): {"gt": 0, "le": 1e13},
    ("BearingConfig", "contact_poisson_ratio"): {"ge": 0, "lt": 0.5},
    ("BearingConfig", "groove_conformity"): {"gt": 0.5, "le": 10},
    ("ChannelConfig", "bearing"): {"ge": 1, "le": 4},
    ("FaultConfig", "bearing"): {"ge": 1, "le": 4},
    ("FaultConfig", "row"): {"ge": 1, "le": 2},
    ("FaultConfig", "width_m"): {"ge": 20e-6},
    ("FaultConfig", "depth_m"): {"ge": 1e-6, "le": 1e-3},
    ("FaultConfig", "position_deg"): {"ge": -360, "le": 360},
    ("FaultConfig", "ball_index"): {"ge": 1, "le": 64},
    ("FaultConfig", "spin_phase_deg"): {"ge": -360, "le": 360},
    ("FaultConfig", "ramp_fraction"): {"gt": 0, "le": 1},
    ("FaultConfig", "ball_track_probability"): {"gt": 0, "le": 1},
    ("GearConfig", "n_teeth_pinion"): {"ge": 12, "le": 200},
    ("GearConfig", "n_teeth_gear"): {"ge": 12, "le": 200},
    ("GearConfig", "module_m"): {"gt": 0, "le": 0.05},
    ("GearConfig", "pressure_angle_deg"): {"ge": 14, "le": 30},
    ("GearConfig", "face_width_m"): {"gt": 0, "le": 0.5},
    ("GearConfig", "youngs_modulus_pa"): {"gt": 0},
    ("GearConfig", "poisson_ratio"): {"gt": 0, "lt": 0.5},
    ("GearConfig", "mesh_damping_n_s_per_m"): {"ge": 0},
    ("GearConfig", "mesh_transition_fraction"): {"ge": 0, "le": 0.5},
    ("GearConfig", "runout_m"): {"ge": 0, "le": 1e-3},
    ("GearConfig", "profile_error_m"): {"ge": 0, "le": 1e-3},
    ("GearConfig", "te_noise_m"): {"ge": 0, "le": 1e-4},
    ("GearConfig", "te_noise_rate_hz"): {"ge": 100, "le": 1e6},
    ("NoiseConfig", "snr_db"): {"ge": -20, "le": 120},
    ("OperatingPoint", "output_speed_hz"): {"gt": 0, "le": 100},
    ("OperatingPoint", "load_torque_nm"): {"ge": 0, "le": 1000},
    ("OperatingPoint", "ramp_end_speed_hz"): {"gt": 0, "le": 100},
    ("OperatingPoint", "speed_table_speed_hz"): {"gt": 0, "le": 100},
    ("RigConfig", "flywheel_inertia_kg_m2"): {"gt": 0},
    ("RigConfig", "coupling_stiffness_nm_per_rad"): {"gt": 0},
    ("RigConfig", "coupling_damping_nm_s_per_rad"): {"ge": 0},
    ("RigConfig", "shaft_station_inertia_kg_m2"): {"gt": 0},
    ("RigConfig", "shaft_torsional_stiffness_nm_per_rad"): {"gt": 0},
    ("RigConfig", "shaft_torsional_damping_ratio"): {"ge": 0, "le": 1},
    ("RigConfig", "encoder_inertia_kg_m2"): {"gt": 0},
    ("RigConfig", "encoder_stiffness_nm_per_rad"): {"gt": 0},
    ("RigConfig", "encoder_damping_nm_s_per_rad"): {"ge": 0},
    ("RigConfig", "pinion_mass_kg"): {"gt": 0},
    ("RigConfig", "gear_mass_kg"): {"gt": 0},
    ("RigConfig", "pinion_inertia_kg_m2"): {"gt": 0},
    ("RigConfig", "gear_inertia_kg_m2"): {"gt": 0},
    ("RigConfig", "gear_shaft_stiffness_n_per_m"): {"gt": 0},
    ("RigConfig", "gear_shaft_damping_ratio"): {"ge": 0, "le": 1},
    ("RigConfig", "gravity_m_s2"): {"ge": 0, "le": 100},
    ("RigConfig", "unbalance_kg_m"): {"ge": 0, "le": 1.0},
    ("RoughnessConfig", "bearing"): {"ge": 1, "le": 4},
    ("RoughnessConfig", "rms_m"): {"gt": 0, "le": 50e-6},
    ("RoughnessConfig", "correlation_length_m"): {"ge": 10e-6, "le": 0.05},
    ("RoughnessConfig", "arc_start_deg"): {"ge": -360, "le": 360},
    ("RoughnessConfig", "arc_extent_deg"): {"gt": 0, "le": 360},
    ("SamplingConfig", "fs_hz"): {"ge": 1000, "le": 1e6},
    ("SamplingConfig", "n_samples"): {"ge": 16, "le": 200_000_000},
    ("SamplingConfig", "duration_s"): {"gt": 0, "le": 3600},
    ("SensorConfig", "bearing"): {"ge": 1, "le": 4},
    ("SensorConfig", "mounting_resonance_hz"): {"gt": 0, "le": 1e6},
    ("SensorConfig", "mounting_damping_ratio"): {"gt": 0, "le": 1},
    ("SimulationConfig", "seed"): {"ge": 0, "lt": 2**63},
    ("SlipConfig", "slip_percent"): {"ge": 0, "le": 10},
    ("SolverConfig", "substeps"): {"ge": 1, "le": 512},
    ("SolverConfig", "settle_s"): {"ge": 0, "le": 10},
    ("SupportConfig", "shaft_station_mass_kg"): {"gt": 0},
    ("SupportConfig", "pedestal_mass_kg"): {"gt": 0},
    ("SupportConfig", "pedestal_stiffness_n_per_m"): {"gt": 0},
    ("SupportConfig", "pedestal_damping_n_s_per_m"): {"ge": 0},
    ("SupportConfig", "sprung_mass_kg"): {"gt": 0},
    ("SupportConfig", "sprung_stiffness_n_per_m"): {"gt": 0},
    ("SupportConfig", "sprung_damping_n_s_per_m"): {"ge": 0},
    ("SupportConfig", "horizontal_sprung_mass_kg"): {"gt": 0},
    ("SupportConfig", "horizontal_sprung_stiffness_n_per_m"): {"gt": 0},
    ("SupportConfig", "horizontal_sprung_damping_n_s_per_m"): {"ge": 0},
    ("ToothFaultConfig", "size_m"): {"gt": 0, "le": 0.05},
    ("ToothFaultConfig", "width_fraction"): {"gt": 0, "le": 1},
    ("ToothFaultConfig", "position_fraction"): {"ge": 0, "le": 1},
    ("ToothFaultConfig", "crack_angle_deg"): {"gt": 0, "lt": 90},
    ("BodyConfig", "mass_kg"): {"gt": 0},
    ("BodyConfig", "bearings"): {"ge": 1},
    ("BodyConfig", "shaft_stiffness_n_per_m"): {"gt": 0},
    ("BodyConfig", "damping_ratio"): {"ge": 0, "le": 1},
    ("BodyConfig", "unbalance_kg_m"): {"ge": 0, "le": 1.0},
    ("MachineBearingConfig", "radial_load_n"): {"ge": 0, "le": 1e6},
    ("MachineConfig", "gravity_m_s2"): {"ge": 0, "le": 100},
    ("ShaftConfig", "speed_ratio"): {"ge": -100, "le": 100},
    ("StationConfig", "inertia_kg_m2"): {"gt": 0},
    ("TorsionalLinkConfig", "stiffness_nm_per_rad"): {"gt": 0},
    ("TorsionalLinkConfig", "damping_nm_s_per_rad"): {"ge": 0},
    ("TorsionalLinkConfig", "damping_ratio"): {"ge": 0, "le": 1},
}

#: The required fields of a machine's parts, for a section that is valid on its own.
_STATION = {"name": "rotor", "inertia_kg_m2": 0.01}
_BODY = {"station": "rotor", "mass_kg": 5.0, "bearings": (1, 2), "shaft_stiffness_n_per_m": 5e7}
REQUIRED: dict[str, dict[str, object]] = {
    "BodyConfig": _BODY,
    "MachineBearingConfig": {"name": "DE", "shaft": "motor"},
    "MachineConfig": {
        "name": "m",
        "reference_shaft": "motor",
        "shafts": ({"name": "motor", "stations": (_STATION,)},),
        "bodies": (_BODY,),
        "bearings": ({"name": "DE", "shaft": "motor"}, {"name": "FE", "shaft": "motor"}),
        "drive_station": "rotor",
        "load_station": "rotor",
    },
    "ShaftConfig": {"name": "motor", "stations": (_STATION,)},
    "StationConfig": _STATION,
    "TorsionalLinkConfig": {"stiffness_nm_per_rad": 1.0},
}

#: Other fields a value needs beside it to be valid on its own (the section's own rules).
CONTEXT: dict[tuple[str, str], dict[str, object]] = {
    ("OperatingPoint", "ramp_end_speed_hz"): {"speed_profile": "ramp"},
    ("OperatingPoint", "speed_table_speed_hz"): {
        "speed_profile": "table",
        "speed_table_time_s": (0.0, 1.0),
    },
    ("SamplingConfig", "duration_s"): {"n_samples": None},
    # The horizontal housing is given whole: mass, stiffness and damping.
    **{
        ("SupportConfig", f"horizontal_sprung_{name}"): {
            "horizontal_sprung_mass_kg": 1.0,
            "horizontal_sprung_stiffness_n_per_m": 1e9,
            "horizontal_sprung_damping_n_s_per_m": 1e3,
        }
        for name in ("mass_kg", "stiffness_n_per_m", "damping_n_s_per_m")
    },
    # 64 balls of 7.12 mm need a pitch circle above 64 x 7.12 mm / pi = 145 mm; a ball of
    # 0.2 m a larger pitch; a pitch near 0 a ball smaller still.
    ("BearingConfig", "n_balls_per_row"): {"pitch_diameter_m": 0.2},
    ("BearingConfig", "ball_diameter_m"): {"pitch_diameter_m": 1.0},
    ("BearingConfig", "pitch_diameter_m"): {"ball_diameter_m": 1e-7},
}

#: The value just inside an exclusive bound where the next float is not a physical one: a
#: pitch of 1 um (with a 0.1 um ball), a record of the 16 samples the sampling requires.
INSIDE: dict[tuple[str, str], float] = {
    ("BearingConfig", "pitch_diameter_m"): 1e-6,
    ("SamplingConfig", "duration_s"): 16 / 48_000.0,
}

_KINDS = {annotated_types.Ge: "ge", annotated_types.Gt: "gt", annotated_types.Le: "le"}
_KINDS[annotated_types.Lt] = "lt"


def _declared(annotation: object, found: dict[str, float]) -> None:
    """Collect the bounds of an annotation, through Optional and tuples of bounded floats."""
    if typing.get_origin(annotation) is typing.Annotated:
        for meta in typing.get_args(annotation)[1:]:
            for item in getattr(meta, "metadata", [meta]):
                kind = _KINDS.get(type(item))
                if kind is not None:
                    found[kind] = getattr(item, kind)
        _declared(typing.get_args(annotation)[0], found)
        return
    for arg in typing.get_args(annotation):
        if arg is not Ellipsis and not (
            isinstance(arg, type) and issubclass(arg, pydantic.BaseModel)
        ):
            _declared(arg, found)


def _declared_bounds() -> dict[tuple[str, str], dict[str, float]]:
    out = {}
    for module, name in [(mod, n) for mod in (m, gearbox, machine) for n in dir(mod)]:
        cls = getattr(module, name)
        if not (isinstance(cls, type) and issubclass(cls, pydantic.BaseModel)):
            continue
        if cls.__module__ != module.__name__:
            continue
        for field, info in cls.model_fields.items():
            found: dict[str, float] = {}
            for meta in info.metadata:
                kind = _KINDS.get(type(meta))
                if kind is not None:
                    found[kind] = getattr(meta, kind)
            _declared(info.annotation, found)
            if found:
                out[(name, field)] = found
    return out


def test_every_declared_bound_is_listed():
    assert _declared_bounds() == BOUNDS


def _cls(model: str) -> type[pydantic.BaseModel]:
    for module in (m, gearbox, machine):
        if hasattr(module, model):
            return getattr(module, model)
    raise KeyError(model)


def _value(model: str, field: str, x: float) -> object:
    """``x`` in the field's shape: a tuple field takes it as its first element."""
    default = _cls(model).model_fields[field].default
    if model == "BodyConfig" and field == "bearings":
        return (x, 2)
    if isinstance(default, tuple):
        return (x, *default[1:])
    if model == "OperatingPoint" and field == "speed_table_speed_hz":
        return (x, 10.0)
    if model == "BearingConfig" and field == "groove_conformity":  # (inner, outer), unset
        return (x, x)
    return x


def _is_int(model: str, field: str) -> bool:
    annotation = _cls(model).model_fields[field].annotation
    return annotation is int or "[int," in str(annotation)


def _accepts(model: str, field: str, x: float) -> bool:
    """Whether the section takes ``x``; a refusal must name the field."""
    data = {
        **REQUIRED.get(model, {}),
        **CONTEXT.get((model, field), {}),
        field: _value(model, field, x),
    }
    try:
        _cls(model).model_validate(data)
    except pydantic.ValidationError as exc:
        assert field in str(exc), str(exc)
        return False
    return True


def _cases():
    for (model, field), bounds in BOUNDS.items():
        for kind, bound in bounds.items():
            yield pytest.param(model, field, kind, bound, id=f"{model}.{field}.{kind}")


@pytest.mark.parametrize(("model", "field", "kind", "bound"), list(_cases()))
def test_bound_accepts_its_side_and_refuses_the_other(model, field, kind, bound):
    outward = -1 if kind in ("ge", "gt") else 1  # the side the bound refuses
    if _is_int(model, field):
        beyond, inside = bound + outward, bound - outward
    else:
        beyond = math.nextafter(bound, outward * math.inf)
        inside = INSIDE.get((model, field), math.nextafter(bound, -outward * math.inf))
    if kind in ("ge", "le"):
        assert _accepts(model, field, bound), f"{bound} refused"
        assert not _accepts(model, field, beyond), f"{beyond} accepted"
    else:
        assert not _accepts(model, field, bound), f"{bound} accepted"
        assert _accepts(model, field, inside), f"{inside} refused"


def _config(data: dict) -> bool:
    try:
        config_from_dict(data, base=preset())
    except ConfigError:
        return False
    return True


def test_ball_index_accepts_the_last_ball_and_refuses_one_beyond():
    # The paper's Koyo 1205 row has 12 balls, numbered 1..12; and a bearing of 9 balls 1..9.
    assert _config({"fault": {"kind": "ball", "ball_index": 12}})
    assert not _config({"fault": {"kind": "ball", "ball_index": 13}})
    nine = {"bearings": {"2": {"n_balls_per_row": 9}}}
    assert _config({**nine, "fault": {"kind": "ball", "ball_index": 9}})
    assert not _config({**nine, "fault": {"kind": "ball", "ball_index": 10}})


def test_spall_must_be_narrower_than_the_ball():
    # Ball 7.12 mm: a spall one ulp narrower is accepted, one as wide is refused.
    below = math.nextafter(7.12e-3, 0.0)
    assert _config({"fault": {"kind": "outer", "width_m": below}})
    assert not _config({"fault": {"kind": "outer", "width_m": 7.12e-3}})


def test_ball_must_be_smaller_than_the_pitch_circle():
    koyo = {"ball_diameter_m": 7.12e-3, "n_balls_per_row": 3}
    assert _accepts_bearing({**koyo, "pitch_diameter_m": math.nextafter(7.12e-3, 1.0)})
    assert not _accepts_bearing({**koyo, "pitch_diameter_m": 7.12e-3})


def test_balls_must_fit_on_the_pitch_circle():
    # n balls of diameter D_b fit on a pitch circle of D_p while n D_b <= pi D_p: on the
    # Koyo 1205's 38.5 mm pitch (a circle of 120.95 mm) 16 balls of 7.12 mm (113.92 mm)
    # fit, 17 (121.04 mm) do not.
    koyo = {"ball_diameter_m": 7.12e-3, "pitch_diameter_m": 38.5e-3}
    assert _accepts_bearing({**koyo, "n_balls_per_row": 16})
    assert not _accepts_bearing({**koyo, "n_balls_per_row": 17})


def test_record_needs_16_samples():
    fs = 48_000.0
    assert m.SamplingConfig(fs_hz=fs, n_samples=None, duration_s=16 / fs).samples == 16
    with pytest.raises(pydantic.ValidationError, match="duration_s"):
        m.SamplingConfig(fs_hz=fs, n_samples=None, duration_s=15 / fs)


def _accepts_bearing(data: dict) -> bool:
    try:
        m.BearingConfig.model_validate(data)
    except pydantic.ValidationError:
        return False
    return True


def test_fault_row_must_exist():
    double = {"bearings": {"2": {"n_rows": 2}}}
    assert _config({**double, "fault": {"kind": "outer", "row": 2}})
    assert not _config({"fault": {"kind": "outer", "row": 2}})
    assert _config({"fault": {"kind": "outer", "row": 1}})
