"""The UNSW gearbox of Sawalhi & Randall (2008): its torsional chain, gear bodies and gears.

``RigConfig`` and ``GearConfig`` hold the paper's Table 1 and its gear data;
:func:`unsw_machine` turns them into the machine (``gearsim.config.machine``) that the model
assembles for a configuration without ``machine``.

References
----------
.. [1] N. Sawalhi, R.B. Randall (2008), Mech. Syst. Signal Process. 22, 1924-1951.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from gearsim.config.base import FiniteFloat, Frozen, NonNegativeFloat, PositiveFloat
from gearsim.config.machine import (
    BodyConfig,
    GearPairConfig,
    MachineBearingConfig,
    MachineConfig,
    ShaftConfig,
    StationConfig,
    TorsionalLinkConfig,
)

__all__ = ["UNSW_BEARING_NAMES", "GearConfig", "RigConfig", "ToothFaultConfig", "unsw_machine"]

#: Names of the UNSW gearbox's bearings: their numbers (1, 2 input shaft; 3, 4 output).
UNSW_BEARING_NAMES: tuple[str, ...] = ("1", "2", "3", "4")


class RigConfig(Frozen):
    """Torsional chain and gear-body parameters (Table 1).

    The chain is F1 -(K_F, C_F)- S1 -(K_tS)- pinion -(K_tS)- S2 -(K_ec, C_ec)- E1 on the input
    side and F2 - S4 - gear - S3 - E2 on the output side. Index 0 is the input shaft, 1 the
    output shaft.

    Attributes
    ----------
    flywheel_inertia_kg_m2 : (float, float)
        J_F1, J_F2 [kg m^2].
    coupling_stiffness_nm_per_rad, coupling_damping_nm_s_per_rad : (float, float)
        Flexible couplings K_F [N m/rad] and C_F [N m s/rad] between flywheel and shaft.
    shaft_station_inertia_kg_m2 : (float, float, float, float)
        J_S1..J_S4 [kg m^2].
    shaft_torsional_stiffness_nm_per_rad : float
        K_tS of each shaft segment [N m/rad].
    shaft_torsional_damping_ratio : float
        Damping ratio of each shaft segment [-]. Not in the paper; 2 % of critical for the
        segment and the lighter of its two inertias, a usual value for steel shafts.
    encoder_inertia_kg_m2, encoder_stiffness_nm_per_rad, encoder_damping_nm_s_per_rad : float
        Encoder J_ec [kg m^2], coupling K_ec [N m/rad], C_ec [N m s/rad].
    pinion_mass_kg, gear_mass_kg : float
        Mass of the pinion and of the gear body [kg].
    pinion_inertia_kg_m2, gear_inertia_kg_m2 : float
        Polar moment of inertia of the pinion and of the gear body [kg m^2].
    gear_shaft_stiffness_n_per_m : float
        k_S of Table 1, the stiffness of the pinion (gear) body on its shaft [N/m].
    gear_shaft_coupling : {'beam', 'springs'}
        How k_S joins the body to its two shaft stations. 'beam': k_S acts on the body's
        deflection from the line joining its two stations, w = y_body - (y_S,a + y_S,b)/2 (a
        shaft in two self-aligning bearings with the gear at mid-span: Eq. 30's single
        k_S y_i, whose reaction Eq. 8 shares between the stations); the shaft tilts freely,
        so each pedestal's lowest vertical mode stays near its 174 Hz. 'springs': a spring k_S
        from the body to each station; it also resists the shaft's tilt, which stiffens the
        pedestals' rocking modes to about 400 Hz, and gives the body 2 k_S.
    gear_shaft_damping_ratio : float
        Damping ratio of that link [-]. Not in the paper; 2 % of critical, of the body on
        k_S ('beam') or of the lighter of body and station on each spring ('springs').
    gravity_m_s2 : float
        Gravity along -y [m/s^2]; 0 switches it off.
    unbalance_kg_m : (float, float)
        Mass unbalance (mass x eccentricity) of the input (pinion) and output (gear) shaft,
        acting at the gear body [kg m]. It makes a force m e w^2 that turns with the shaft, so
        the bearings' load direction rotates.
    unbalance_phase_deg : (float, float)
        Angular position of each unbalance at t = 0 [deg].
    """

    flywheel_inertia_kg_m2: tuple[PositiveFloat, PositiveFloat] = (0.3647, 0.5881)
    coupling_stiffness_nm_per_rad: tuple[PositiveFloat, PositiveFloat] = (740.0, 740.0)
    coupling_damping_nm_s_per_rad: tuple[NonNegativeFloat, NonNegativeFloat] = (10.20, 12.96)
    shaft_station_inertia_kg_m2: tuple[
        PositiveFloat, PositiveFloat, PositiveFloat, PositiveFloat
    ] = (9.998e-4, 8.054e-5, 8.054e-5, 9.998e-4)
    shaft_torsional_stiffness_nm_per_rad: PositiveFloat = 4.241e4
    shaft_torsional_damping_ratio: Annotated[float, Field(ge=0, le=1)] = 0.02
    encoder_inertia_kg_m2: PositiveFloat = 2.525e-5
    encoder_stiffness_nm_per_rad: PositiveFloat = 300.0
    encoder_damping_nm_s_per_rad: NonNegativeFloat = 0.001
    pinion_mass_kg: PositiveFloat = 2.1208
    gear_mass_kg: PositiveFloat = 2.1208
    pinion_inertia_kg_m2: PositiveFloat = 1.766e-3
    gear_inertia_kg_m2: PositiveFloat = 1.766e-3
    gear_shaft_stiffness_n_per_m: PositiveFloat = 7.42e7
    gear_shaft_coupling: Literal["beam", "springs"] = "beam"
    gear_shaft_damping_ratio: Annotated[float, Field(ge=0, le=1)] = 0.02
    gravity_m_s2: Annotated[float, Field(ge=0, le=100)] = 9.81
    unbalance_kg_m: tuple[
        Annotated[float, Field(ge=0, le=1.0)], Annotated[float, Field(ge=0, le=1.0)]
    ] = (0.0, 0.0)
    unbalance_phase_deg: tuple[FiniteFloat, FiniteFloat] = (0.0, 0.0)


class ToothFaultConfig(Frozen):
    """A local fault on one tooth, entering through the mesh-stiffness table.

    Attributes
    ----------
    kind : {'none', 'spall', 'crack'}
        A spall on the flank, or a crack at the tooth root.
    gear : {'pinion', 'gear'}
        Which wheel carries the faulty tooth.
    size_m : float
        Spall length along the profile, or crack depth at the root [m].
    width_fraction : float
        Fraction of the face width the spall spans [-].
    position_fraction : float
        Centre of the spall along the active profile, 0 at its root end, 1 at the tip [-].
    crack_angle_deg : float
        Angle of the crack path to the tooth centre line [deg].
    """

    kind: Literal["none", "spall", "crack"] = "none"
    gear: Literal["pinion", "gear"] = "pinion"
    size_m: Annotated[float, Field(gt=0, le=0.05, allow_inf_nan=False)] = 1e-3
    width_fraction: Annotated[float, Field(gt=0, le=1)] = 1.0
    position_fraction: Annotated[float, Field(ge=0, le=1)] = 0.5
    crack_angle_deg: Annotated[float, Field(gt=0, lt=90)] = 45.0


class GearConfig(Frozen):
    """Spur gear pair: geometry, mesh stiffness source and transmission error (Eqs. 26-31).

    Attributes
    ----------
    n_teeth_pinion, n_teeth_gear : int
        Tooth counts [-] (32:32 on the UNSW rig).
    module_m : float
        Module [m]. Not in the paper; 3 mm is consistent with the mean mesh stiffness.
    pressure_angle_deg : float
        Pressure angle [deg]. Not in the paper; standard 20 deg.
    face_width_m : float
        Face width [m]. Not in the paper; 28.8 mm makes the computed mean mesh stiffness at
        50 N m equal to 3.718e8 N/m (see docs/mesh_stiffness.md).
    youngs_modulus_pa, poisson_ratio : float
        Gear material (steel) [Pa], [-].
    mesh_damping_n_s_per_m : float
        c_m [N s/m], Table 1.
    mesh_stiffness_csv : str or None
        Path to a user's mesh-stiffness table (see ``gearsim.physics.mesh_stiffness``); None
        computes it from the geometry.
    mesh_transition_fraction : float
        Fraction of a mesh period over which each change in the number of tooth pairs in
        contact is spread (a Hann-window smoothing of the table) [-]. The potential-energy
        table switches abruptly; loaded teeth make contact before and after the theoretical
        path, and the paper's FE table was cubic-spline interpolated, both of which round the
        transitions. 0 keeps the abrupt table.
    runout_m : float
        Runout amplitude of the transmission error at 1x shaft speed [m], Eq. 27 (30 um).
    profile_error_m : float
        Tooth-profile error amplitude at the mesh rate [m], Eq. 28 (12 um).
    te_noise_m : float
        Standard deviation of the broadband random TE term [m], Eq. 29 (0.2 um).
    te_noise_rate_hz : float
        Rate of the knots of the random TE term [Hz]; between knots it is linearly
        interpolated, so it does not depend on the solver step.
    runout_phase_rad, profile_phase_rad : float
        Phases phi_k of Eqs. 27-28 [rad].
    tooth_fault : ToothFaultConfig
        A spall or root crack on one tooth (none by default).
    """

    n_teeth_pinion: Annotated[int, Field(ge=12, le=200)] = 32
    n_teeth_gear: Annotated[int, Field(ge=12, le=200)] = 32
    module_m: Annotated[float, Field(gt=0, le=0.05, allow_inf_nan=False)] = 3e-3
    pressure_angle_deg: Annotated[float, Field(ge=14, le=30, allow_inf_nan=False)] = 20.0
    face_width_m: Annotated[float, Field(gt=0, le=0.5, allow_inf_nan=False)] = 28.8e-3
    youngs_modulus_pa: PositiveFloat = 2.06e11
    poisson_ratio: Annotated[float, Field(gt=0, lt=0.5)] = 0.3
    mesh_damping_n_s_per_m: NonNegativeFloat = 2594.0
    mesh_stiffness_csv: str | None = None
    mesh_transition_fraction: Annotated[float, Field(ge=0, le=0.5, allow_inf_nan=False)] = 0.1
    runout_m: Annotated[float, Field(ge=0, le=1e-3, allow_inf_nan=False)] = 30e-6
    profile_error_m: Annotated[float, Field(ge=0, le=1e-3, allow_inf_nan=False)] = 12e-6
    te_noise_m: Annotated[float, Field(ge=0, le=1e-4, allow_inf_nan=False)] = 0.2e-6
    te_noise_rate_hz: Annotated[float, Field(ge=100, le=1e6, allow_inf_nan=False)] = 48000.0
    runout_phase_rad: FiniteFloat = 0.0
    profile_phase_rad: FiniteFloat = 0.0
    tooth_fault: ToothFaultConfig = ToothFaultConfig()


def unsw_machine(rig: RigConfig, gears: GearConfig) -> MachineConfig:
    """The UNSW spur-gear rig of Sawalhi & Randall (2008), Table 1, as a machine.

    Input shaft: flywheel F1 -(coupling)- station S1 -(K_tS)- pinion -(K_tS)- S2 -(K_ec)-
    encoder E1, on bearings 1 and 2; the output shaft F2 - S4 - gear - S3 - E2 on bearings 3
    and 4 turns the other way at z_p / z_g of its speed (the reference shaft). The drive acts
    on F1, the load on F2.
    """
    ratio_in = gears.n_teeth_gear / gears.n_teeth_pinion
    j_s = rig.shaft_station_inertia_kg_m2
    k_ts = rig.shaft_torsional_stiffness_nm_per_rad
    zeta_t = rig.shaft_torsional_damping_ratio

    def chain(side: int, fly: str, s_out: str, body: str, s_in: str, enc: str, j: tuple) -> tuple:
        stations = (
            StationConfig(name=fly, inertia_kg_m2=rig.flywheel_inertia_kg_m2[side]),
            StationConfig(name=s_out, inertia_kg_m2=j[0]),
            StationConfig(name=body, inertia_kg_m2=j[1]),
            StationConfig(name=s_in, inertia_kg_m2=j[2]),
            StationConfig(name=enc, inertia_kg_m2=rig.encoder_inertia_kg_m2),
        )
        links = (
            TorsionalLinkConfig(
                stiffness_nm_per_rad=rig.coupling_stiffness_nm_per_rad[side],
                damping_nm_s_per_rad=rig.coupling_damping_nm_s_per_rad[side],
            ),
            TorsionalLinkConfig(stiffness_nm_per_rad=k_ts, damping_ratio=zeta_t),
            TorsionalLinkConfig(stiffness_nm_per_rad=k_ts, damping_ratio=zeta_t),
            TorsionalLinkConfig(
                stiffness_nm_per_rad=rig.encoder_stiffness_nm_per_rad,
                damping_nm_s_per_rad=rig.encoder_damping_nm_s_per_rad,
            ),
        )
        return stations, links

    in_stations, in_links = chain(
        0, "flywheel1", "shaft1", "pinion", "shaft2", "encoder1",
        (j_s[0], rig.pinion_inertia_kg_m2, j_s[1]),
    )  # fmt: skip
    out_stations, out_links = chain(
        1, "flywheel2", "shaft4", "gear", "shaft3", "encoder2",
        (j_s[3], rig.gear_inertia_kg_m2, j_s[2]),
    )  # fmt: skip

    def body(station: str, mass: float, bearings: tuple[int, int], side: int) -> BodyConfig:
        return BodyConfig(
            station=station,
            mass_kg=mass,
            bearings=bearings,
            shaft_stiffness_n_per_m=rig.gear_shaft_stiffness_n_per_m,
            coupling=rig.gear_shaft_coupling,
            damping_ratio=rig.gear_shaft_damping_ratio,
            unbalance_kg_m=rig.unbalance_kg_m[side],
            unbalance_phase_deg=rig.unbalance_phase_deg[side],
        )

    return MachineConfig(
        name="unsw",
        reference_shaft="output",
        shafts=(
            ShaftConfig(name="input", speed_ratio=ratio_in, stations=in_stations, links=in_links),
            ShaftConfig(name="output", speed_ratio=-1.0, stations=out_stations, links=out_links),
        ),
        bodies=(
            body("pinion", rig.pinion_mass_kg, (1, 2), 0),
            body("gear", rig.gear_mass_kg, (3, 4), 1),
        ),
        bearings=tuple(
            MachineBearingConfig(name=name, shaft="input" if name in ("1", "2") else "output")
            for name in UNSW_BEARING_NAMES
        ),
        gear_pair=GearPairConfig(pinion="pinion", gear="gear"),
        drive_station="flywheel1",
        load_station="flywheel2",
        gravity_m_s2=rig.gravity_m_s2,
    )
