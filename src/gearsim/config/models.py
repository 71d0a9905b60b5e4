"""Validated, immutable configuration of a gearsim simulation.

Every field is in SI units and its name carries the unit (``speed_hz``, ``width_m``).
The defaults are the UNSW spur-gear test rig of Sawalhi & Randall (2008), Tables 1 and 2,
so ``SimulationConfig()`` is the paper's reference case. Where the paper is silent the
chosen value and its reason are documented on the field and in ``docs/model.md``.

References
----------
.. [1] N. Sawalhi, R.B. Randall, "Simulating gear and bearing interactions in the presence
   of faults: Part I", Mech. Syst. Signal Process. 22 (2008) 1924-1951.
"""

from __future__ import annotations

import itertools
import math
import warnings
from collections.abc import Mapping
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import Field, model_validator

from gearsim.bearing_catalogue import CATALOGUE, catalogue_key
from gearsim.config.base import FiniteFloat, Frozen, NonNegativeFloat, PositiveFloat, toml_text
from gearsim.config.errors import SamplingWarning
from gearsim.config.gearbox import (
    UNSW_BEARING_NAMES,
    GearConfig,
    RigConfig,
    ToothFaultConfig,
    unsw_machine,
)
from gearsim.config.machine import MAX_BEARINGS, MachineConfig, Name
from gearsim.errors import InvalidArgumentError

if TYPE_CHECKING:
    import numpy as np

__all__ = [
    "FAULT_KIND_DESCRIPTIONS",
    "BearingConfig",
    "ChannelConfig",
    "FaultConfig",
    "GearConfig",
    "NoiseConfig",
    "OperatingPoint",
    "RigConfig",
    "RoughnessConfig",
    "SamplingConfig",
    "SensorConfig",
    "SimulationConfig",
    "SlipConfig",
    "SolverConfig",
    "SupportConfig",
    "ToothFaultConfig",
]


class OperatingPoint(Frozen):
    """Speed and load of the gearbox.

    Attributes
    ----------
    output_speed_hz : float
        Rotation frequency of the machine's reference shaft [Hz] (the UNSW gearbox's output,
        gear shaft; a motor rig's motor shaft), at t = 0 for a varying speed. The paper runs
        at 10 Hz.
    load_torque_nm : float
        Load torque applied at the machine's load station (the UNSW gearbox's output
        flywheel) [N m]. The paper uses 50 N m.
    speed_profile : {'constant', 'ramp', 'table'}
        'ramp': linear from ``output_speed_hz`` at t = 0 to ``ramp_end_speed_hz`` at the end of
        the record (run-up or coast-down); 'table': linear interpolation of
        ``speed_table_time_s`` / ``speed_table_speed_hz`` (held constant outside the table).
        The drive supplies whatever torque the nominal acceleration needs.
    ramp_end_speed_hz : float or None
        Output-shaft speed at the end of the record for a ramp [Hz].
    speed_table_time_s, speed_table_speed_hz : tuple of float or None
        The user's speed profile: increasing times [s] and positive speeds [Hz].
    """

    output_speed_hz: Annotated[float, Field(gt=0, le=100, allow_inf_nan=False)] = 10.0
    load_torque_nm: Annotated[float, Field(ge=0, le=1000, allow_inf_nan=False)] = 50.0
    speed_profile: Literal["constant", "ramp", "table"] = "constant"
    ramp_end_speed_hz: Annotated[float, Field(gt=0, le=100, allow_inf_nan=False)] | None = None
    speed_table_time_s: tuple[FiniteFloat, ...] | None = None
    speed_table_speed_hz: tuple[Annotated[float, Field(gt=0, le=100)], ...] | None = None

    @model_validator(mode="after")
    def _profile_complete(self) -> OperatingPoint:
        if self.speed_profile == "ramp" and self.ramp_end_speed_hz is None:
            raise ValueError("ramp_end_speed_hz: required for speed_profile = 'ramp'")
        if self.speed_profile == "table":
            times, speeds = self.speed_table_time_s, self.speed_table_speed_hz
            if times is None or speeds is None or len(times) < 2:
                raise ValueError(
                    "speed_table_time_s: give at least two times and speeds for a 'table' profile"
                )
            if len(times) != len(speeds):
                raise ValueError(
                    f"speed_table_speed_hz: {len(speeds)} speeds for {len(times)} times"
                )
            if any(b <= a for a, b in itertools.pairwise(times)):
                raise ValueError("speed_table_time_s: times must increase strictly")
        return self

    def speed_hz(self, time_s: np.ndarray, duration_s: float | None) -> np.ndarray:
        """Output-shaft speed at each time [Hz]; ``duration_s`` is the record length (ramps)."""
        import numpy as np

        t = np.asarray(time_s, dtype=float)
        if self.speed_profile == "constant":
            return np.full(t.shape, self.output_speed_hz)
        if self.speed_profile == "ramp":
            if duration_s is None:
                raise ValueError("duration_s: needed to evaluate a ramp")
            frac = np.clip(t / duration_s, 0.0, 1.0)
            return self.output_speed_hz + frac * (self.ramp_end_speed_hz - self.output_speed_hz)  # type: ignore[operator]
        times = np.asarray(self.speed_table_time_s, dtype=float)
        speeds = np.asarray(self.speed_table_speed_hz, dtype=float)
        return np.interp(t, times, speeds)


class BearingConfig(Frozen):
    """Geometry and contact law of one ball bearing (the Koyo 1205 by default).

    Attributes
    ----------
    n_balls_per_row : int
        Rolling elements in each row [-]. 12 follows from BPFO 48.9 Hz at 10 Hz.
    n_rows : int
        Rows of rolling elements in the contact sum [-]. 1 is the paper's model: Eqs. 1-7 sum
        over n_b = 12 elements with one k_b, and Table 2's c_S is 5 % of critical for the
        stiffness of one row (about 1.6e8 N/m at zero clearance). 2 is the physical
        double-row Koyo 1205 (preset 'unsw-double-row'): both rows run on the same cage
        angles, so a two-row bearing is one row of twice the force.
    ball_diameter_m : float
        Ball diameter D_b [m].
    pitch_diameter_m : float
        Pitch diameter D_p [m].
    contact_angle_deg : float
        Contact angle alpha [deg]; 0 for the model's radial contact.
    preset : str or None
        A catalogue bearing (``gearsim bearings`` lists them: koyo1205, skf6205, skf6203, ...):
        it sets ``n_balls_per_row``, ``ball_diameter_m``, ``pitch_diameter_m`` and
        ``contact_angle_deg`` from the catalogue that the diagnostics use, and
        ``hertz_constant_n_per_m1_5`` to 'geometry'; a field given beside it overrides it.
        The rows, clearance and damping keep their own values. None: the fields as given.
    hertz_constant_n_per_m1_5 : float or 'geometry'
        Load-deflection factor k_b of one ball between its races [N/m^1.5], Table 2.
        'geometry': computed from the geometry (Hertz point contacts of Harris, Rolling
        Bearing Analysis, with the elliptic-integral fits of Hamrock & Brewe 1983; see
        docs/model.md); a preset bearing's default.
    groove_conformity : (float, float) or None
        Groove radius over ball diameter, r/D, of the inner and the outer race [-], used
        when k_b is computed from the geometry. None: (0.52, 0.53), the largest radii that
        ISO 281's load ratings assume, as catalogues do not give them.
    contact_youngs_modulus_pa : float or None
        Elastic modulus of balls and races [Pa] when k_b is computed; None: bearing steel,
        2.075e11 Pa (Harris).
    contact_poisson_ratio : float or None
        Their Poisson's ratio [-] when k_b is computed; None: 0.3 (Harris).
    clearance_m : float
        Radial clearance c [m]; negative values are preload (-3 um in the fault cases).
    damping_n_s_per_m : float
        Viscous damping between shaft station and pedestal [N s/m], Table 2 (c_S).
    """

    n_balls_per_row: Annotated[int, Field(ge=3, le=64)] = 12
    n_rows: Annotated[int, Field(ge=1, le=2)] = 1
    ball_diameter_m: Annotated[float, Field(gt=0, le=0.2, allow_inf_nan=False)] = 7.12e-3
    pitch_diameter_m: Annotated[float, Field(gt=0, le=2.0, allow_inf_nan=False)] = 38.5e-3
    contact_angle_deg: Annotated[float, Field(ge=0, lt=60, allow_inf_nan=False)] = 0.0
    preset: str | None = None
    hertz_constant_n_per_m1_5: PositiveFloat | Literal["geometry"] = 1.8978e10
    groove_conformity: (
        tuple[
            Annotated[float, Field(gt=0.5, le=10, allow_inf_nan=False)],
            Annotated[float, Field(gt=0.5, le=10, allow_inf_nan=False)],
        ]
        | None
    ) = None
    contact_youngs_modulus_pa: (
        Annotated[float, Field(gt=0, le=1e13, allow_inf_nan=False)] | None
    ) = None
    contact_poisson_ratio: Annotated[float, Field(ge=0, lt=0.5, allow_inf_nan=False)] | None = None
    clearance_m: Annotated[float, Field(ge=-50e-6, le=50e-6, allow_inf_nan=False)] = -3e-6
    damping_n_s_per_m: NonNegativeFloat = 1376.8

    @model_validator(mode="before")
    @classmethod
    def _from_catalogue(cls, data: Any) -> Any:
        if not isinstance(data, Mapping):
            return data
        kb = data.get("hertz_constant_n_per_m1_5")
        if isinstance(kb, bool) or (isinstance(kb, str) and kb != "geometry"):
            raise ValueError(
                "hertz_constant_n_per_m1_5: a number > 0 [N/m^1.5] or 'geometry' (computed "
                f"from the bearing's geometry), got {toml_text(kb)}"
            )
        if data.get("preset") is None:
            return data
        name = data["preset"]
        if not isinstance(name, str):
            raise ValueError(f"preset: must be a catalogue bearing name, got {toml_text(name)}")
        try:
            key = catalogue_key(name)
        except InvalidArgumentError:
            raise ValueError(
                f"preset: unknown bearing {name!r}; allowed: {', '.join(sorted(CATALOGUE))}"
            ) from None
        entry = CATALOGUE[key]
        filled = {
            "n_balls_per_row": entry.n_balls,
            "ball_diameter_m": entry.ball_diameter_m,
            "pitch_diameter_m": entry.pitch_diameter_m,
            "contact_angle_deg": entry.contact_angle_deg,
            "hertz_constant_n_per_m1_5": "geometry",
        }
        return {**filled, **data, "preset": key}

    @model_validator(mode="after")
    def _ball_fits(self) -> BearingConfig:
        if self.ball_diameter_m >= self.pitch_diameter_m:
            raise ValueError(
                f"ball_diameter_m: must be smaller than pitch_diameter_m "
                f"({self.pitch_diameter_m:g} m), got {self.ball_diameter_m:g}"
            )
        pitch_circumference = math.pi * self.pitch_diameter_m
        if self.n_balls_per_row * self.ball_diameter_m > pitch_circumference:
            raise ValueError(
                f"n_balls_per_row: {self.n_balls_per_row} balls of {self.ball_diameter_m:g} m "
                f"do not fit on a pitch circle of {pitch_circumference:g} m"
            )
        return self


class SupportConfig(Frozen):
    """Shaft station, pedestal and sprung (casing-resonance) mass under one bearing.

    Attributes
    ----------
    shaft_station_mass_kg : float
        Shaft mass lumped at the bearing, m_S [kg].
    pedestal_mass_kg, pedestal_stiffness_n_per_m, pedestal_damping_n_s_per_m : float
        Pedestal m_p [kg], k_p [N/m] and c_p [N s/m] to ground, same in x and y (174 Hz).
    sprung_mass_kg, sprung_stiffness_n_per_m, sprung_damping_n_s_per_m : float
        Sprung mass m_r [kg], k_r [N/m], c_r [N s/m] on the pedestal, vertical (15 kHz).
    horizontal_sprung_mass_kg : float or None
        A housing resonance in x as well: its sprung mass on the pedestal [kg] (the DOF
        ``x_casing<k>``, which a horizontal accelerometer then reads). None: none, as in the
        paper (a horizontal accelerometer reads the pedestal).
    horizontal_sprung_stiffness_n_per_m : float or None
        Its stiffness to the pedestal [N/m]; given with the mass.
    horizontal_sprung_damping_n_s_per_m : float or None
        Its damping to the pedestal [N s/m]; given with the mass.
    """

    shaft_station_mass_kg: PositiveFloat = 1.2638
    pedestal_mass_kg: PositiveFloat = 12.638
    pedestal_stiffness_n_per_m: PositiveFloat = 15.1056e6
    pedestal_damping_n_s_per_m: NonNegativeFloat = 2210.7
    sprung_mass_kg: PositiveFloat = 1.0
    sprung_stiffness_n_per_m: PositiveFloat = 8.8826e9
    sprung_damping_n_s_per_m: NonNegativeFloat = 9424.8
    horizontal_sprung_mass_kg: PositiveFloat | None = None
    horizontal_sprung_stiffness_n_per_m: PositiveFloat | None = None
    horizontal_sprung_damping_n_s_per_m: NonNegativeFloat | None = None

    @model_validator(mode="after")
    def _horizontal_all_or_nothing(self) -> SupportConfig:
        given = [
            self.horizontal_sprung_mass_kg,
            self.horizontal_sprung_stiffness_n_per_m,
            self.horizontal_sprung_damping_n_s_per_m,
        ]
        if any(v is not None for v in given) and any(v is None for v in given):
            raise ValueError(
                "horizontal_sprung_mass_kg: give the horizontal housing's mass, stiffness "
                "and damping together, or none of them"
            )
        return self

    @property
    def has_horizontal_housing(self) -> bool:
        """Whether the housing has a resonance in x (the DOF ``x_casing``)."""
        return self.horizontal_sprung_mass_kg is not None


def _inner_support() -> SupportConfig:
    """Supports of bearings 2 and 3 (Table 2)."""
    return SupportConfig(
        shaft_station_mass_kg=0.5134,
        pedestal_mass_kg=10.268,
        pedestal_stiffness_n_per_m=12.2728e6,
        pedestal_damping_n_s_per_m=1796.1,
    )


def _bearing_number(name: str | int, names: list[str], field: str) -> int:
    """Bearing number 1.. of a bearing name (or a number, or its text)."""
    if isinstance(name, int):
        return name
    if name in names:
        return names.index(name) + 1
    if name.isdigit():
        return int(name)
    raise ValueError(f"{field}: unknown bearing {name!r}; allowed: {', '.join(names)}")


def _named_channel(item: Any, names: list[str], named_machine: bool) -> Any:
    """One entry of ``sensors`` with its bearing as a number; on a machine of named
    bearings an unnamed channel takes its bearing's name (``DE``, ``DE_horizontal``)."""
    if isinstance(item, ChannelConfig):
        item = item.model_dump(exclude_defaults=True) | {"bearing": item.bearing}
    if isinstance(item, str | int) and not isinstance(item, bool):
        item = {"bearing": item}
    if not isinstance(item, Mapping) or isinstance(item.get("bearing"), bool):
        return item
    bearing = item.get("bearing")
    if isinstance(bearing, str):
        bearing = _bearing_number(bearing, names, "sensors")
    item = {**item, "bearing": bearing}
    if named_machine and item.get("name") is None and isinstance(bearing, int):
        if 1 <= bearing <= len(names) and names[bearing - 1][0].isalpha():
            horizontal = item.get("direction") == "horizontal"
            item["name"] = names[bearing - 1] + ("_horizontal" if horizontal else "")
    return item


def _default_bearings() -> tuple[BearingConfig, ...]:
    outer = BearingConfig()
    inner = BearingConfig(damping_n_s_per_m=877.6)
    return (outer, inner, inner, outer)


def _default_supports() -> tuple[SupportConfig, ...]:
    return (SupportConfig(), _inner_support(), _inner_support(), SupportConfig())


class SlipConfig(Frozen):
    """Random slip of the rolling elements (Eqs. 14-15, made step-independent).

    Attributes
    ----------
    slip_percent : float
        Standard deviation of the interval between successive ball passes, as a percentage
        of its mean [%]. The paper quotes 1-2 %.
    """

    slip_percent: Annotated[float, Field(ge=0, le=10, allow_inf_nan=False)] = 1.0


FaultKind = Literal["none", "outer", "inner", "ball"]
FAULT_KIND_DESCRIPTIONS: dict[str, str] = {
    "none": "healthy",
    "outer": "outer-race spall",
    "inner": "inner-race spall",
    "ball": "ball spall",
}
"""What each fault kind is, in words (``Signal``'s repr, reports). A kind's placement in the
force field is its entry in ``gearsim.model.fault_kinds.FAULT_KINDS``."""


class FaultConfig(Frozen):
    """A localised spall on one race or one ball of one bearing.

    Attributes
    ----------
    kind : {'none', 'outer', 'inner', 'ball'}
        Where the spall is.
    bearing : int
        Faulty bearing, 1..4 (1, 2 on the input shaft; 3, 4 on the output shaft).
    row : int
        Row that meets the spall, at most the bearing's ``n_rows`` (a race spall over half
        the race width meets one row). The rows of a bearing share their ball angles and
        contact law, so rows 1 and 2 give the same signal: the field only records which row.
    width_m : float or None
        Spall width 2x along the rolling direction [m], at least 20 um (narrower than the
        Hertzian contact ellipse, a spall leaves no signature: 0.0008 is 0.8 mm typed as
        metres); None gives 0.8 mm for race faults and 0.5 mm for ball faults, the paper's
        cases.
    depth_m : float or None
        Spall depth [m], 1 um to 1 mm; None means deep enough that the ball never touches
        the bottom, so the depth seen is fixed by the geometry (Eqs. 20-23).
    position_deg : float
        Outer race: angular position of the spall centre from the load-zone centre [deg]
        (20 deg in the paper). Inner race: its position at t = 0. Ball: angular position of
        the faulty ball at t = 0.
    ball_index : int
        Which ball of the row carries a ball spall (1-based).
    spin_phase_deg : float
        Ball spall: its angle from the outer-race contact at t = 0 [deg].
    profile : {'ramp', 'path', 'step'}
        Depth of the spall along the rolling direction (Section 3.4.2, Fig. 5b). 'ramp' (the
        paper's reading): linear from zero at each edge to the geometric depth C_d,max
        (19.1 um outer, 27.6 um inner for 0.8 mm; 10.7/7.4 um for a 0.5 mm ball spall) at
        ``ramp_fraction`` x inside it; gradual loss and regain of contact with the events at
        the edges, the paper's 1.3 ms double impulse. 'path': the quasi-static path of the
        ball centre; smooth at the edges, so the events lie about 0.2 mm inside them and are
        weaker. 'step': the instant switch of Eq. 16, very large impulsive forces.
    ramp_fraction : float
        r in (0, 1] of the 'ramp' profile: the depth reaches C_d,max at r x from each edge
        (x the half-width); 1 gives a V reaching the maximum at the centre [-].
    ball_track_probability : float
        Ball spall: the share of its passes that cross a race's contact track [-]. 1 is the
        paper's model, a ball spinning about a fixed axis, whose spall strikes the outer and
        the inner race once per spin revolution. Below 1 the spin axis wanders, as it does in
        real bearings, so the spall meets each race on a random share of its passes only (a
        reason rolling-element faults are the hardest to detect: Randall & Antoni 2011;
        one uniform draw per pass from the seed's own stream); ignored for a race spall.
    """

    kind: FaultKind = "none"
    bearing: Annotated[int, Field(ge=1, le=4)] = 2
    row: Annotated[int, Field(ge=1, le=2)] = 1
    # Bounds against unit slips (mm typed as m); their reasons: config.errors.BOUND_REASONS.
    width_m: Annotated[float, Field(ge=20e-6, allow_inf_nan=False)] | None = None
    depth_m: Annotated[float, Field(ge=1e-6, le=1e-3, allow_inf_nan=False)] | None = None
    position_deg: Annotated[float, Field(ge=-360, le=360, allow_inf_nan=False)] = 20.0
    ball_index: Annotated[int, Field(ge=1, le=64)] = 1
    spin_phase_deg: Annotated[float, Field(ge=-360, le=360, allow_inf_nan=False)] = 90.0
    profile: Literal["ramp", "path", "step"] = "ramp"
    ramp_fraction: Annotated[float, Field(gt=0, le=1, allow_inf_nan=False)] = 1.0
    ball_track_probability: Annotated[float, Field(gt=0, le=1, allow_inf_nan=False)] = 1.0

    @property
    def profile_parameter(self) -> float:
        """The chosen profile's own parameter, as the kernel receives it (the ramp's
        ``ramp_fraction``; 0 for the profiles without one)."""
        return self.ramp_fraction if self.profile == "ramp" else 0.0

    @property
    def description(self) -> str:
        """The fault in words: ``healthy``, or e.g. ``outer-race spall on bearing 2``."""
        what = FAULT_KIND_DESCRIPTIONS[self.kind]
        return what if self.kind == "none" else f"{what} on bearing {self.bearing}"

    @property
    def effective_width_m(self) -> float:
        """Spall width with the paper's defaults filled in [m]."""
        if self.width_m is not None:
            return self.width_m
        return 0.5e-3 if self.kind == "ball" else 0.8e-3


class RoughnessConfig(Frozen):
    """An extended race fault: a rough race surface over an arc (Part II of the paper).

    Attributes
    ----------
    race : {'none', 'outer', 'inner'}
        Which race is rough.
    bearing : int
        Bearing 1..4; both rows run on the rough race.
    rms_m : float
        RMS depth of the random surface profile [m].
    correlation_length_m : float
        Correlation length of the profile along the race [m]. A ball rolls over it at about
        0.6 m/s on the UNSW rig, so 50 um puts the roughness's content around 10 kHz, where it
        drives the casing resonance; lengths much above 0.1 mm only modulate the contact
        slowly.
    arc_start_deg, arc_extent_deg : float
        The rough arc: its start from the load-zone centre (outer race) or from the race's
        angle at t = 0 (inner race), and its extent; 360 roughens the whole race [deg].
    """

    race: Literal["none", "outer", "inner"] = "none"
    bearing: Annotated[int, Field(ge=1, le=4)] = 2
    rms_m: Annotated[float, Field(gt=0, le=50e-6, allow_inf_nan=False)] = 0.2e-6
    correlation_length_m: Annotated[float, Field(ge=10e-6, le=0.05, allow_inf_nan=False)] = 50e-6
    arc_start_deg: Annotated[float, Field(ge=-360, le=360, allow_inf_nan=False)] = -60.0
    arc_extent_deg: Annotated[float, Field(gt=0, le=360, allow_inf_nan=False)] = 120.0


class NoiseConfig(Frozen):
    """Additive measurement noise.

    Attributes
    ----------
    kind : {'pink', 'white', 'off'}
        Pink (1/f power) as in the paper, white, or none.
    snr_db : float
        Signal-to-noise power ratio [dB]; 20 dB as in the paper's comparisons.
    """

    kind: Literal["pink", "white", "off"] = "pink"
    snr_db: Annotated[float, Field(ge=-20, le=120, allow_inf_nan=False)] = 20.0


class SamplingConfig(Frozen):
    """Output sampling.

    Attributes
    ----------
    fs_hz : float
        Sampling frequency [Hz]; 48 kHz as in the paper.
    n_samples : int or None
        Number of output samples; 65,536 as in the paper.
    duration_s : float or None
        Alternatively the duration [s]; ``n_samples = round(duration_s * fs_hz)``.
    """

    fs_hz: Annotated[float, Field(ge=1000, le=1e6, allow_inf_nan=False)] = 48000.0
    n_samples: Annotated[int, Field(ge=16, le=200_000_000)] | None = 65536
    duration_s: Annotated[float, Field(gt=0, le=3600, allow_inf_nan=False)] | None = None

    @model_validator(mode="after")
    def _one_length(self) -> SamplingConfig:
        if self.n_samples is None and self.duration_s is None:
            raise ValueError("n_samples or duration_s: give one of them")
        if self.n_samples is not None and self.duration_s is not None:
            if self.n_samples != round(self.duration_s * self.fs_hz):
                raise ValueError(
                    "duration_s: give n_samples or duration_s, not both "
                    f"({self.n_samples} samples != {self.duration_s} s x {self.fs_hz} Hz)"
                )
        if self.n_samples is None and round(self.duration_s * self.fs_hz) < 16:  # type: ignore[operator]
            raise ValueError("duration_s: too short, fewer than 16 samples")
        return self

    @property
    def samples(self) -> int:
        """Number of output samples [-]."""
        if self.n_samples is not None:
            return self.n_samples
        return round(self.duration_s * self.fs_hz)  # type: ignore[operator]


class SolverConfig(Frozen):
    """Time integration.

    Attributes
    ----------
    method : {'etdrk3', 'etdrk2', 'rk4'}
        'etdrk3': third-order exponential Runge-Kutta (Cox & Matthews 2002, Eq. 26) in the
        modal coordinates of the linearised system, the default: exact for the linearised
        system, with the forces also at mid-step, it resolves the 10-20 kHz band at one step
        per sample. 'etdrk2': exponential time differencing RK2 (Cox & Matthews 2002) on the
        dense 68 x 68 exp(hA), which needs about 4 steps per sample there with a spall.
        'rk4': classical Runge-Kutta, the reference.
    substeps : int or None
        Integration steps per output sample [-]. None chooses the fewest that put the
        10-20 kHz band, where the faults show, within 0.5 dB of a step eight times finer: 1 for
        'etdrk3' (0.04 dB); 6 for 'etdrk2' and 'rk4' (ETDRK2 with the outer-race spall: one
        step per sample is 2.5 dB low, two 0.64 dB, four 0.15 dB, six 0.07 dB; the healthy
        signal within 0.01 dB from one step; 6 was chosen before the TE noise rate was taken
        inside each step, when the healthy signal needed it); with a rough
        race 1 for 'etdrk3' (0.04-0.05 dB, 0.6 % RMS from 8 steps) and 8 for the others,
        whose contact losses need a finer step.
    settle_s : float
        Time simulated from the static equilibrium before the output starts [s], so that
        no start-up transient reaches the output.
    """

    method: Literal["etdrk3", "etdrk2", "rk4"] = "etdrk3"
    substeps: Annotated[int, Field(ge=1, le=512)] | None = None
    settle_s: Annotated[float, Field(ge=0, le=10, allow_inf_nan=False)] = 0.05


class SensorConfig(Frozen):
    """The accelerometer.

    Attributes
    ----------
    bearing : int or None
        Casing location 1..4 of the accelerometer; None places it above the faulty bearing
        (bearing 2 when there is no fault).
    direction : {'vertical', 'horizontal'}
        Vertical reads the sprung mass y_b (the 15 kHz casing resonance), horizontal the
        pedestal x_p.
    record_states : bool
        Also return every DOF's displacement and velocity at each sample.
    mounting_resonance_hz : float or None
        Mounted resonance of every accelerometer of the run, below fs / 2 [Hz]: the sensor on
        a compliant mount (a magnetic base: a few kHz) reads the surface through the
        base-excitation transmissibility (``gearsim.measurement.mounting``). None: a rigid
        mount, the surface acceleration itself (the paper's reading).
    mounting_damping_ratio : float or None
        Damping ratio of the mount, in (0, 1] [-]; None gives 0.05 (about +20 dB at the
        resonance). Used only with ``mounting_resonance_hz``.
    """

    bearing: Annotated[int, Field(ge=1, le=4)] | None = None
    direction: Literal["vertical", "horizontal"] = "vertical"
    record_states: bool = False
    mounting_resonance_hz: Annotated[float, Field(gt=0, le=1e6, allow_inf_nan=False)] | None = None
    mounting_damping_ratio: Annotated[float, Field(gt=0, le=1, allow_inf_nan=False)] | None = None


class ChannelConfig(Frozen):
    """One accelerometer of several, recorded from the same solution (``sensors``).

    Attributes
    ----------
    bearing : int
        Casing location 1..4 of the accelerometer.
    direction : {'vertical', 'horizontal'}
        Vertical reads the sprung mass y_b, horizontal the pedestal x_p (as ``sensor``).
    name : str or None
        Channel name in the output file: letters, digits and underscores, unique in the run.
        None: ``bearingN`` (vertical) or ``bearingN_horizontal``.
    """

    bearing: Annotated[int, Field(ge=1, le=4)]
    direction: Literal["vertical", "horizontal"] = "vertical"
    name: Name | None = None

    @model_validator(mode="before")
    @classmethod
    def _a_number_is_a_bearing(cls, data: Any) -> Any:
        # ``sensors = [1, 2]`` is short for one vertical accelerometer on each bearing.
        if isinstance(data, int) and not isinstance(data, bool):
            return {"bearing": data}
        return data

    @property
    def channel_name(self) -> str:
        """The name, or its default ``bearingN`` / ``bearingN_horizontal``."""
        if self.name is not None:
            return self.name
        suffix = "" if self.direction == "vertical" else "_horizontal"
        return f"bearing{self.bearing}{suffix}"


class SimulationConfig(Frozen):
    """Everything that defines one simulated signal. Defaults: the paper's UNSW rig.

    Attributes
    ----------
    operating : OperatingPoint
    machine : MachineConfig or None
        The machine's shafts, bodies, bearings and gear pair as data (``gearsim.config.machine``);
        None: the UNSW gearbox of ``rig`` and ``gears`` (:func:`unsw_machine`).
    bearings : tuple of BearingConfig
        Bearings 1.. (four for the UNSW gearbox, one per ``machine.bearings`` otherwise).
    supports : tuple of SupportConfig
        Stations, pedestals and sprung masses under the bearings, one per bearing.
    rig : RigConfig
        The UNSW gearbox's torsional chain and gear bodies; not used with ``machine``.
    gears : GearConfig
        The gear pair's teeth and errors; not used by a machine without ``gear_pair``.
    slip : SlipConfig
    fault : FaultConfig
    roughness : RoughnessConfig
        An extended (distributed) race fault.
    noise : NoiseConfig
    sampling : SamplingConfig
    solver : SolverConfig
    sensor : SensorConfig
    sensors : tuple of ChannelConfig or None
        Several accelerometers from one solution, in this order; the first is the primary
        channel (the file's ``acceleration``). A bare bearing number stands for a vertical
        accelerometer on that bearing. None: the one accelerometer of ``sensor``. With
        ``sensors``, ``sensor.bearing`` must be unset and ``sensor.direction`` is not used.
    seed : int
        Seed of every random term (slip, TE noise, measurement noise).
    """

    operating: OperatingPoint = OperatingPoint()
    machine: MachineConfig | None = None
    bearings: Annotated[tuple[BearingConfig, ...], Field(min_length=1, max_length=MAX_BEARINGS)] = (
        Field(default_factory=_default_bearings)
    )
    supports: Annotated[tuple[SupportConfig, ...], Field(min_length=1, max_length=MAX_BEARINGS)] = (
        Field(default_factory=_default_supports)
    )
    rig: RigConfig = RigConfig()
    gears: GearConfig = GearConfig()
    slip: SlipConfig = SlipConfig()
    fault: FaultConfig = FaultConfig()
    roughness: RoughnessConfig = RoughnessConfig()
    noise: NoiseConfig = NoiseConfig()
    sampling: SamplingConfig = SamplingConfig()
    solver: SolverConfig = SolverConfig()
    sensor: SensorConfig = SensorConfig()
    sensors: Annotated[tuple[ChannelConfig, ...], Field(min_length=1, max_length=16)] | None = None
    seed: Annotated[int, Field(ge=0, lt=2**63)] = 0

    @model_validator(mode="before")
    @classmethod
    def _bearing_names_are_numbers(cls, data: Any) -> Any:
        # A bearing may be named (``fault.bearing = "DE"``): the machine's names become the
        # numbers 1.., and a named machine's sensors take its bearing names as channel names.
        if not isinstance(data, Mapping):
            return data
        machine = data.get("machine")
        if isinstance(machine, Mapping):
            machine = MachineConfig.model_validate(machine)
        names = (
            [b.name for b in machine.bearings]
            if isinstance(machine, MachineConfig)
            else list(UNSW_BEARING_NAMES)
        )
        data = dict(data)
        for section in ("fault", "roughness", "sensor"):
            part = data.get(section)
            if isinstance(part, Mapping) and isinstance(part.get("bearing"), str):
                number = _bearing_number(part["bearing"], names, f"{section}.bearing")
                data[section] = {**part, "bearing": number}
        sensors = data.get("sensors")
        if isinstance(sensors, list | tuple):
            data["sensors"] = [
                _named_channel(item, names, isinstance(machine, MachineConfig)) for item in sensors
            ]
        return data

    @model_validator(mode="after")
    def _bearings_match_the_machine(self) -> SimulationConfig:
        n = self.n_bearings
        for field in ("bearings", "supports"):
            if len(getattr(self, field)) != n:
                raise ValueError(
                    f"{field}: the machine {self.layout.name!r} has {n} bearings, got "
                    f"{len(getattr(self, field))}"
                )
        used = [
            ("fault.bearing", self.fault.bearing),
            ("roughness.bearing", self.roughness.bearing),
        ]
        if self.sensor.bearing is not None:
            used.append(("sensor.bearing", self.sensor.bearing))
        used += [("sensors", c.bearing) for c in self.sensors or ()]
        for field, number in used:
            if number > n:
                raise ValueError(f"{field}: must be 1..{n} or a bearing name, got {number}")
        return self

    @model_validator(mode="after")
    def _fault_fits(self) -> SimulationConfig:
        fault = self.fault
        if fault.kind == "none":
            return self
        bearing = self.bearings[fault.bearing - 1]
        width = fault.effective_width_m
        if width >= bearing.ball_diameter_m:
            raise ValueError(
                f"fault.width_m: must be smaller than the ball diameter "
                f"{bearing.ball_diameter_m:g} m of bearing {fault.bearing}, got {width:g}"
            )
        if fault.row > bearing.n_rows:
            raise ValueError(
                f"fault.row: bearing {fault.bearing} has {bearing.n_rows} row(s), got {fault.row}"
            )
        if fault.kind == "ball" and fault.ball_index > bearing.n_balls_per_row:
            raise ValueError(
                f"fault.ball_index: must be 1..{bearing.n_balls_per_row}, got {fault.ball_index}"
            )
        return self

    @model_validator(mode="after")
    def _one_sensor_list(self) -> SimulationConfig:
        if self.sensors is None:
            return self
        if self.sensor.bearing is not None:
            raise ValueError(
                "sensor.bearing: give the accelerometers in sensors or one in sensor.bearing, "
                "not both"
            )
        names = [c.channel_name for c in self.sensors]
        for name in names:
            if names.count(name) > 1:
                raise ValueError(f"sensors: channel name {name!r} is given twice")
        return self

    @model_validator(mode="after")
    def _mounting_below_nyquist(self) -> SimulationConfig:
        f_m = self.sensor.mounting_resonance_hz
        nyquist = 0.5 * self.sampling.fs_hz
        if f_m is not None and f_m >= nyquist:
            raise ValueError(
                f"sensor.mounting_resonance_hz: must be below fs / 2 = {nyquist:g} Hz, got {f_m:g}"
            )
        return self

    @model_validator(mode="after")
    def _sampled_above_the_resonance(self) -> SimulationConfig:
        # The casing resonance: each sprung mass m_r on k_r against its pedestal m_p, which
        # k_p (1000 times softer) leaves free at that frequency: sqrt(k_r (1/m_r + 1/m_p))/2pi,
        # 15.6 kHz on the UNSW rig (Sawalhi & Randall 2008, Table 2; docs/model.md).
        resonance_hz = max(
            math.sqrt(s.sprung_stiffness_n_per_m * (1 / s.sprung_mass_kg + 1 / s.pedestal_mass_kg))
            / (2 * math.pi)
            for s in self.supports
        )
        fs = self.sampling.fs_hz
        if fs < 2 * resonance_hz:
            warnings.warn(
                f"sampling.fs_hz: {fs:g} Hz is below twice the {resonance_hz / 1e3:.1f} kHz "
                f"casing resonance; the model is sampled without an anti-aliasing filter, so "
                f"its content above {fs / 2:g} Hz folds into the band (use fs_hz >= "
                f"{math.ceil(2 * resonance_hz / 1000) * 1000:g} Hz and decimate)",
                SamplingWarning,
                stacklevel=2,
            )
        return self

    @property
    def layout(self) -> MachineConfig:
        """The machine: ``machine``, or the UNSW gearbox of ``rig`` and ``gears``."""
        if self.machine is not None:
            return self.machine
        return unsw_machine(self.rig, self.gears)

    @property
    def n_bearings(self) -> int:
        """Number of bearings of the machine."""
        return len(self.bearing_names)

    @property
    def bearing_names(self) -> tuple[str, ...]:
        """Names of bearings 1.. ('1'..'4' on the UNSW gearbox, e.g. 'DE', 'FE' on CWRU's)."""
        if self.machine is None:
            return UNSW_BEARING_NAMES
        return tuple(b.name for b in self.machine.bearings)

    def bearing_number(self, name: str | int) -> int:
        """Number 1.. of a bearing given by name or number."""
        return _bearing_number(name, list(self.bearing_names), "bearing")

    def shaft_ratio_of_bearing(self, bearing: int) -> float:
        """Signed angle of the shaft of ``bearing`` per radian of the reference shaft [-].

        On the UNSW gearbox the input shaft turns z_gear / z_pinion times as fast as the
        output (reference) shaft, in the other direction: angles in the x-y plane are
        positive counter-clockwise, the input shaft's direction, so the output's is -1.
        """
        if self.machine is None:
            gears = self.gears
            if bearing in (1, 2):
                return gears.n_teeth_gear / gears.n_teeth_pinion
            return -1.0
        return self.machine.bearing_shaft(bearing).speed_ratio

    @property
    def channels(self) -> tuple[ChannelConfig, ...]:
        """The accelerometers of the run: ``sensors``, else the one of ``sensor``."""
        if self.sensors is not None:
            return self.sensors
        return (ChannelConfig(bearing=self.sensor_bearing, direction=self.sensor.direction),)

    @property
    def sensor_bearing(self) -> int:
        """Bearing (1..4) under the (primary) accelerometer."""
        if self.sensors is not None:
            return self.sensors[0].bearing
        if self.sensor.bearing is not None:
            return self.sensor.bearing
        if self.fault.kind != "none":
            return self.fault.bearing
        return 2 if self.machine is None else 1

    @property
    def integration_substeps(self) -> int:
        """Integration steps per output sample, ``solver.substeps`` or its automatic value."""
        if self.solver.substeps is not None:
            return self.solver.substeps
        if self.solver.method == "etdrk3":
            return 1
        return 8 if self.roughness.race != "none" else 6

    @property
    def input_speed_hz(self) -> float:
        """Rotation frequency of the input (pinion) shaft [Hz]; the reference shaft's on a
        machine without gears."""
        if self.machine is not None and self.machine.gear_pair is None:
            return self.operating.output_speed_hz
        return self.operating.output_speed_hz * self.gears.n_teeth_gear / self.gears.n_teeth_pinion

    @property
    def mesh_frequency_hz(self) -> float | None:
        """Gear mesh frequency [Hz]; None on a machine without gears."""
        if self.machine is not None and self.machine.gear_pair is None:
            return None
        return self.operating.output_speed_hz * self.gears.n_teeth_gear

    def shaft_speed_of_bearing_hz(self, bearing: int) -> float:
        """Rotation frequency of the shaft carried by bearing 1.. [Hz]."""
        if self.machine is None:
            return self.input_speed_hz if bearing in (1, 2) else self.operating.output_speed_hz
        return self.operating.output_speed_hz * abs(self.shaft_ratio_of_bearing(bearing))
