"""Named machines: the paper's UNSW gearbox and the public test rigs, every value sourced.

Each preset is a :class:`~gearsim.config.models.SimulationConfig`. A value that no source
gives is identified from a healthy recording, or estimated, and the entry of
:data:`PRESET_RANGES` gives the range that a dataset should sample for it (``[sweep]`` of a
dataset spec takes the same paths). docs/rigs.md tells how each value was found.

References
----------
.. [1] N. Sawalhi, R.B. Randall (2008), Mech. Syst. Signal Process. 22, 1924-1951, Tables 1-2.
.. [2] Case Western Reserve University Bearing Data Center, "Apparatus & Procedures" and
   "Bearing information" (engineering.case.edu/bearingdatacenter).
.. [3] W.A. Smith, R.B. Randall (2015), "Rolling element bearing diagnostics using the Case
   Western Reserve University data: a benchmark study", Mech. Syst. Signal Process. 64-65,
   100-131, Sec. 2.
.. [4] E. Bechhoefer, MFPT Society condition-based maintenance fault database, README.
.. [5] ISO 5753-1:2009, radial internal clearance of deep-groove ball bearings, group N.
.. [6] ISO 21940-11:2016, balance quality requirements of rigid rotors (grade G6.3).
"""

from __future__ import annotations

import math

from gearsim.config.errors import ConfigError
from gearsim.config.machine import (
    BodyConfig,
    MachineBearingConfig,
    MachineConfig,
    ShaftConfig,
    StationConfig,
    TorsionalLinkConfig,
)
from gearsim.config.models import BearingConfig, SimulationConfig, SupportConfig

__all__ = ["PRESETS", "PRESET_RANGES", "PRESET_SUMMARIES", "preset", "support_from_modes"]

PRESETS: tuple[str, ...] = ("unsw", "unsw-double-row", "cwru", "mfpt", "single-bearing")

PRESET_SUMMARIES: dict[str, str] = {
    "unsw": "UNSW spur-gear rig of Sawalhi & Randall (2008), Tables 1-2: 32:32 spur gears, four "
    "Koyo 1205 double-row bearings, 10 Hz output shaft, 50 N m, 48 kHz, 65,536 samples",
    "unsw-double-row": "the 'unsw' rig with the physical double-row bearing: two rows of 12 "
    "balls in each bearing's contact sum, each row with the paper's ball stiffness k_b",
    "cwru": "CWRU 2 hp motor rig: motor rotor on an SKF 6205-2RS at the drive end (DE) and an "
    "SKF 6203-2RS at the fan end (FE), 1772 rpm at 1 hp, housing resonances identified from "
    "the healthy record, 12 kHz, 1 s",
    "mfpt": "MFPT Society bearing rig: the test bearing (8 rollers) under a 270 lbf radial "
    "load beside a support bearing, 25 Hz, 48,828 Hz, 1 s",
    "single-bearing": "the smallest machine to adapt: a rotor at mid-span of a shaft on two "
    "SKF 6205 bearings (test, support) in the UNSW rig's supports, 25 Hz, 48 kHz",
}

_HP_W = 745.7  # one mechanical horsepower [W]
_LBF_N = 4.448222  # one pound-force [N]


def support_from_modes(
    *,
    shaft_station_mass_kg: float,
    pedestal_mass_kg: float,
    pedestal_hz: float,
    pedestal_damping_ratio: float,
    sprung_mass_kg: float,
    housing_hz: float,
    housing_damping_ratio: float,
) -> SupportConfig:
    """A bearing's support from the frequencies and damping ratios of its two modes.

    The pedestal m_p on k_p to ground: k_p = m_p (2 pi f_p)^2, c_p = 2 zeta_p sqrt(k_p m_p).
    The housing's sprung mass m_r on k_r against the pedestal, which the far softer k_p
    leaves free at that frequency: k_r = (2 pi f_r)^2 m, c_r = 2 zeta_r sqrt(k_r m), with
    m = m_r m_p / (m_r + m_p) (the two-mass mode of Sawalhi & Randall 2008, Table 2).

    Parameters
    ----------
    shaft_station_mass_kg, pedestal_mass_kg, sprung_mass_kg : float
        Masses [kg].
    pedestal_hz, housing_hz : float
        Mode frequencies [Hz].
    pedestal_damping_ratio, housing_damping_ratio : float
        Fractions of critical damping [-].

    Returns
    -------
    SupportConfig
    """
    k_p = pedestal_mass_kg * (2.0 * math.pi * pedestal_hz) ** 2
    m_rel = sprung_mass_kg * pedestal_mass_kg / (sprung_mass_kg + pedestal_mass_kg)
    k_r = m_rel * (2.0 * math.pi * housing_hz) ** 2
    return SupportConfig(
        shaft_station_mass_kg=shaft_station_mass_kg,
        pedestal_mass_kg=pedestal_mass_kg,
        pedestal_stiffness_n_per_m=k_p,
        pedestal_damping_n_s_per_m=2.0 * pedestal_damping_ratio * math.sqrt(k_p * pedestal_mass_kg),
        sprung_mass_kg=sprung_mass_kg,
        sprung_stiffness_n_per_m=k_r,
        sprung_damping_n_s_per_m=2.0 * housing_damping_ratio * math.sqrt(k_r * m_rel),
    )


# --- CWRU ---------------------------------------------------------------------------------
# Identified from the healthy record normal_0_97 (48 kHz, DE and FE channels, 0 hp) by
# ``benchmarks/identify_cwru.py``: Welch PSD of eight 0.64 s segments, the strongest peak
# of each band and its half-power width (gearsim.diagnostics.resonance), the medians over
# the segments. Housing mode (3-6 kHz): DE 4148 Hz (4148-4172), zeta 1.9 % (1.7-2.5); FE
# 4160 Hz (4148-4172), zeta 2.8 % (2.8-2.9); the 117 Hz smoothing resolves zeta down to
# 1.4 %. Pedestal mode (0.3-1 kHz): DE 656 Hz (398-656), zeta 20 % (15-53); FE 844 Hz
# (586-844), zeta 7.7 % (7.6-11.8).
CWRU_HOUSING_HZ = {"DE": 4148.0, "FE": 4160.0}
CWRU_HOUSING_DAMPING_RATIO = {"DE": 0.019, "FE": 0.028}
CWRU_PEDESTAL_HZ = {"DE": 656.0, "FE": 844.0}
CWRU_PEDESTAL_DAMPING_RATIO = {"DE": 0.20, "FE": 0.077}


def _cwru_support(end: str, **modes: float) -> SupportConfig:
    """The support of the CWRU bearing at ``end`` from its identified modes; ``modes``
    (``pedestal_hz``, ``housing_hz`` and their ``*_damping_ratio``) replace some of them."""
    identified = {
        "pedestal_hz": CWRU_PEDESTAL_HZ[end],
        "pedestal_damping_ratio": CWRU_PEDESTAL_DAMPING_RATIO[end],
        "housing_hz": CWRU_HOUSING_HZ[end],
        "housing_damping_ratio": CWRU_HOUSING_DAMPING_RATIO[end],
    }
    # Masses estimated: shaft 0.5 kg at each bearing, end shield and its share of the motor
    # frame 10 kg, and the paper's 1 kg sprung mass for the housing mode.
    return support_from_modes(
        shaft_station_mass_kg=0.5, pedestal_mass_kg=10.0, sprung_mass_kg=1.0,
        **{**identified, **modes},
    )  # fmt: skip


def _cwru() -> SimulationConfig:
    rpm_1hp = 1772.0  # [2]: 1797/1772/1750/1730 rpm at 0/1/2/3 hp
    speed_hz = rpm_1hp / 60.0
    motor = ShaftConfig(
        name="motor",
        stations=(
            # Estimated (no published value): a 2 hp 4-pole induction motor's rotor,
            # NEMA frame 145T; range 0.005-0.012 kg m^2. Without gears the rotation is
            # decoupled from the bearings' translations, so it does not shape the signal.
            StationConfig(name="rotor", inertia_kg_m2=0.0085),
            # Torque transducer and dynamometer [2], estimated 0.02 kg m^2 (0.01-0.04).
            StationConfig(name="dynamometer", inertia_kg_m2=0.02),
        ),
        # The self-aligning coupling and transducer [2]; estimated, decoupled as above.
        links=(TorsionalLinkConfig(stiffness_nm_per_rad=2000.0, damping_ratio=0.05),),
    )
    machine = MachineConfig(
        name="cwru",
        reference_shaft="motor",
        shafts=(motor,),
        bodies=(
            # The rotor between the two bearings: mass estimated 6 kg (4-8 kg) for the
            # frame; k_S = 48 E I / L^3 of a 30 mm steel shaft over a 250 mm span
            # (2.6e7 N/m; 1e7-5e7 for 25-35 mm and 200-300 mm).
            BodyConfig(
                station="rotor",
                mass_kg=6.0,
                bearings=(1, 2),
                shaft_stiffness_n_per_m=2.6e7,
            ),
        ),
        bearings=(
            MachineBearingConfig(name="DE", shaft="motor"),
            MachineBearingConfig(name="FE", shaft="motor"),
        ),
        drive_station="rotor",
        load_station="dynamometer",
    )

    def bearing(catalogue: str) -> BearingConfig:
        # Clearance: ISO 5753-1 group N of a 25 (17) mm bore is 5-20 um before mounting [5];
        # the interference fit takes some of it: 5 um, range 0-20 um. Damping: the paper's
        # c_S of the Koyo 1205, the same 25 mm bore (Table 2: 877.6-1376.8 N s/m), midway.
        return BearingConfig(preset=catalogue, clearance_m=5e-6, damping_n_s_per_m=1127.0)

    return SimulationConfig.model_validate(
        {
            "machine": machine,
            "bearings": (bearing("skf6205"), bearing("skf6203")),
            "supports": (_cwru_support("DE"), _cwru_support("FE")),
            "operating": {
                "output_speed_hz": speed_hz,
                # 1 hp at 1772 rpm [2]: P / omega.
                "load_torque_nm": _HP_W / (2.0 * math.pi * speed_hz),
            },
            # CWRU's EDM faults: 0.007 in wide at the drive end by default [2].
            "fault": {"bearing": 1, "width_m": 0.007 * 0.0254},
            "roughness": {"bearing": 1},
            "sampling": {"fs_hz": 12000.0, "n_samples": None, "duration_s": 1.0},
            # Four steps per 12 kHz sample: the 1/48000 s step whose accuracy the paper case
            # measures (docs/performance.md). One step per sample would change the
            # waveform by 14 % RMS against eight, four by under 1 %.
            "solver": {"substeps": 4},
        }
    )


# --- MFPT ---------------------------------------------------------------------------------
def _mfpt() -> SimulationConfig:
    shaft = ShaftConfig(
        name="shaft",
        stations=(
            StationConfig(name="hub", inertia_kg_m2=0.01),
            StationConfig(name="drive", inertia_kg_m2=0.01),
        ),
        links=(TorsionalLinkConfig(stiffness_nm_per_rad=2000.0, damping_ratio=0.05),),
    )
    machine = MachineConfig(
        name="mfpt",
        reference_shaft="shaft",
        shafts=(shaft,),
        bodies=(
            BodyConfig(station="hub", mass_kg=5.0, bearings=(1, 2), shaft_stiffness_n_per_m=5e7),
        ),
        bearings=(
            # The baseline load, 270 lbf, on the test bearing [4].
            MachineBearingConfig(name="test", shaft="shaft", radial_load_n=270.0 * _LBF_N),
            MachineBearingConfig(name="support", shaft="shaft"),
        ),
        drive_station="drive",
        load_station="hub",
    )
    # No healthy MFPT recording is at hand, so the supports are not identified: the
    # pedestal and housing modes are those of the UNSW rig's supports (Table 2 of [1]),
    # with the wide ranges of PRESET_RANGES.
    support = support_from_modes(
        shaft_station_mass_kg=1.0,
        pedestal_mass_kg=12.638,
        pedestal_hz=174.0,
        pedestal_damping_ratio=0.05,
        sprung_mass_kg=1.0,
        housing_hz=5000.0,
        housing_damping_ratio=0.03,
    )
    bearing = BearingConfig(preset="mfpt", clearance_m=5e-6, damping_n_s_per_m=1376.8)
    return SimulationConfig.model_validate(
        {
            "machine": machine,
            "bearings": (bearing, bearing),
            "supports": (support, support),
            "operating": {"output_speed_hz": 25.0, "load_torque_nm": 0.0},  # [4]
            "fault": {"bearing": 1, "width_m": 0.5e-3},
            "roughness": {"bearing": 1},
            "sampling": {"fs_hz": 48828.0, "n_samples": None, "duration_s": 1.0},
        }
    )


# --- single-bearing -----------------------------------------------------------------------
def _single_bearing() -> SimulationConfig:
    shaft = ShaftConfig(
        name="shaft",
        stations=(
            StationConfig(name="rotor", inertia_kg_m2=0.01),
            StationConfig(name="load", inertia_kg_m2=0.01),
        ),
        links=(TorsionalLinkConfig(stiffness_nm_per_rad=1000.0, damping_ratio=0.05),),
    )
    machine = MachineConfig(
        name="single_bearing",
        reference_shaft="shaft",
        shafts=(shaft,),
        bodies=(
            BodyConfig(station="rotor", mass_kg=5.0, bearings=(1, 2), shaft_stiffness_n_per_m=5e7),
        ),
        bearings=(
            MachineBearingConfig(name="test", shaft="shaft"),
            MachineBearingConfig(name="support", shaft="shaft"),
        ),
        drive_station="rotor",
        load_station="load",
    )
    bearing = BearingConfig(preset="skf6205", clearance_m=0.0, damping_n_s_per_m=1127.0)
    return SimulationConfig.model_validate(
        {
            "machine": machine,
            "bearings": (bearing, bearing),
            "supports": (SupportConfig(), SupportConfig()),  # Table 2 of [1]
            "operating": {"output_speed_hz": 25.0, "load_torque_nm": 1.0},
            "fault": {"bearing": 1, "width_m": 0.5e-3},
            "roughness": {"bearing": 1},
            "sampling": {"fs_hz": 48000.0, "n_samples": None, "duration_s": 1.0},
        }
    )


#: The range of each value of a preset that no source fixes, for a dataset's ``[sweep]``:
#: path -> (low, high), with the reason in docs/rigs.md. A path into the machine names the
#: entry of a list by its number (``machine.bodies.1.mass_kg``).
PRESET_RANGES: dict[str, dict[str, tuple[float, float]]] = {
    "cwru": {
        # Housing mode 4100-4220 Hz: the segments' scatter and one PSD bin either side.
        "supports[*].sprung_stiffness_n_per_m": (
            _cwru_support("DE", housing_hz=4100.0).sprung_stiffness_n_per_m,
            _cwru_support("DE", housing_hz=4220.0).sprung_stiffness_n_per_m,
        ),
        # zeta 1.4-3 % of the housing mode: the resolution to the highest segment.
        "supports[*].sprung_damping_n_s_per_m": (
            _cwru_support("DE", housing_damping_ratio=0.014).sprung_damping_n_s_per_m,
            _cwru_support("FE", housing_damping_ratio=0.030).sprung_damping_n_s_per_m,
        ),
        # Pedestal mode 398-844 Hz at 10 kg (the segments of both ends).
        "supports[*].pedestal_stiffness_n_per_m": (
            _cwru_support("DE", pedestal_hz=398.0).pedestal_stiffness_n_per_m,
            _cwru_support("FE", pedestal_hz=844.0).pedestal_stiffness_n_per_m,
        ),
        "bearings[*].clearance_m": (0.0, 20e-6),
        "bearings[*].damping_n_s_per_m": (877.6, 1376.8),
        # The rotor: mass and shaft stiffness estimated (see _cwru); its unbalance up to the
        # G6.3 limit of ISO 21940-11, e omega <= 6.3 mm/s, for 6 kg at 1797 rpm.
        "machine.bodies.1.mass_kg": (4.0, 8.0),
        "machine.bodies.1.shaft_stiffness_n_per_m": (1e7, 5e7),
        "machine.bodies.1.unbalance_kg_m": (0.0, 6.0 * 6.3e-3 / (2.0 * math.pi * 1797.0 / 60.0)),
        "operating.output_speed_hz": (1730.0 / 60.0, 1797.0 / 60.0),
        "operating.load_torque_nm": (0.0, 3.0 * _HP_W / (2.0 * math.pi * 1730.0 / 60.0)),
    },
    "mfpt": {
        "supports[*].sprung_stiffness_n_per_m": (1.4e8, 1.4e10),  # housing 2-20 kHz
        "supports[*].pedestal_stiffness_n_per_m": (5e6, 5e7),
        "bearings[*].clearance_m": (0.0, 20e-6),
    },
}


def preset(name: str = "unsw") -> SimulationConfig:
    """Return a named preset.

    Parameters
    ----------
    name : str
        'unsw': the model of the UNSW spur-gear rig of Sawalhi & Randall (2008), Tables 1-2,
        at the paper's operating point (10 Hz output shaft, 50 N m, 48 kHz, 65,536 samples):
        one row of 12 balls per bearing in the contact sum (Eqs. 1-7) with Table 2's damping,
        the ramp spall profile. 'unsw-double-row': the same with the physical double-row
        bearing (two rows of 12 balls, each with the paper's k_b). 'cwru', 'mfpt',
        'single-bearing': the machines of :data:`PRESET_SUMMARIES`, with bearings named
        DE/FE and test/support.
    """
    if name == "unsw":
        return SimulationConfig()
    if name == "unsw-double-row":
        base = SimulationConfig()
        bearings = tuple(b.model_copy(update={"n_rows": 2}) for b in base.bearings)
        return base.model_copy(update={"bearings": bearings})
    if name == "cwru":
        return _cwru()
    if name == "mfpt":
        return _mfpt()
    if name == "single-bearing":
        return _single_bearing()
    raise ConfigError(f"preset: unknown preset {name!r}; allowed: {', '.join(PRESETS)}")
