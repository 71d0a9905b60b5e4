"""A machine as data: shafts of lumped stations, bodies, bearings, an optional gear pair.

The model (``gearsim.model.rig``) assembles the masses, springs, dampers, bearing contacts
and the mesh of any :class:`MachineConfig`. Each bearing ``k`` of ``bearings`` is bearing
number ``k + 1`` of the simulation: its geometry and contact law are
``SimulationConfig.bearings[k]``, its shaft station, pedestal and housing resonance
``SimulationConfig.supports[k]``.

The elements follow Sawalhi & Randall (2008), Sec. 2: a shaft is a chain of torsional
inertias joined by torsional spring-dampers (segments and couplings, Table 1); a body (a
gear or a rotor) translates in x and y on the shaft between two bearings (Eq. 30's k_S); each
bearing joins its shaft station to a pedestal through the Hertzian ball contacts (Eqs. 1-7),
the pedestal is sprung to ground and carries the housing's sprung mass (Eqs. 9-12, the
casing resonance). The paper's UNSW gearbox is
:func:`gearsim.config.gearbox.unsw_machine`, built from the ``rig`` and ``gears`` sections
of a configuration.

References
----------
.. [1] N. Sawalhi, R.B. Randall (2008), Mech. Syst. Signal Process. 22, 1924-1951.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from gearsim.config.base import FiniteFloat, Frozen, NonNegativeFloat, PositiveFloat

__all__ = [
    "MAX_BEARINGS",
    "NAME_PATTERN",
    "BodyConfig",
    "GearPairConfig",
    "MachineBearingConfig",
    "MachineConfig",
    "Name",
    "ShaftConfig",
    "StationConfig",
    "TorsionalLinkConfig",
]

#: Bearings one machine may have: the reduced force field of the default stepper carries
#: this many bearing slots (``gearsim.model.reduced_layout``).
MAX_BEARINGS = 4

NAME_PATTERN = r"^[A-Za-z][A-Za-z0-9_]{0,31}$"
"""A name of a machine's part or of an accelerometer channel: letters, digits and underscores."""
Name = Annotated[str, Field(pattern=NAME_PATTERN)]
BearingName = Annotated[str, Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_]{0,31}$")]


class StationConfig(Frozen):
    """One lumped station of a shaft: a rotational inertia.

    Attributes
    ----------
    name : str
        Unique in the machine; its rotation is the DOF ``theta_<name>``.
    inertia_kg_m2 : float
        Polar moment of inertia lumped at the station [kg m^2].
    """

    name: Name
    inertia_kg_m2: PositiveFloat


class TorsionalLinkConfig(Frozen):
    """A torsional spring-damper between two successive stations (a segment or a coupling).

    Attributes
    ----------
    stiffness_nm_per_rad : float
        Torsional stiffness [N m/rad].
    damping_nm_s_per_rad : float or None
        Torsional damping [N m s/rad]; None: ``damping_ratio`` of critical.
    damping_ratio : float
        Used when ``damping_nm_s_per_rad`` is None: that fraction of the critical damping of
        the link with the lighter of its two inertias [-].
    """

    stiffness_nm_per_rad: PositiveFloat
    damping_nm_s_per_rad: NonNegativeFloat | None = None
    damping_ratio: Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)] = 0.02


class ShaftConfig(Frozen):
    """A shaft: a chain of stations turning together at one nominal speed.

    Attributes
    ----------
    name : str
        Unique in the machine.
    speed_ratio : float
        Its signed speed per unit speed of the machine's reference shaft [-]: +-1 for the
        reference shaft itself (whose speed is ``operating.output_speed_hz``), negative for
        a shaft that turns clockwise. Angles are positive counter-clockwise.
    stations : tuple of StationConfig
        In order along the chain.
    links : tuple of TorsionalLinkConfig
        One fewer than the stations: link k joins station k to station k + 1.
    """

    name: Name
    speed_ratio: Annotated[float, Field(ge=-100, le=100, allow_inf_nan=False)] = 1.0
    stations: Annotated[tuple[StationConfig, ...], Field(min_length=1, max_length=16)]
    links: tuple[TorsionalLinkConfig, ...] = ()

    @model_validator(mode="after")
    def _one_link_between_stations(self) -> ShaftConfig:
        if self.speed_ratio == 0.0:
            raise ValueError("speed_ratio: must be non-zero")
        if len(self.links) != len(self.stations) - 1:
            raise ValueError(
                f"links: shaft {self.name!r} has {len(self.stations)} stations and needs "
                f"{len(self.stations) - 1} links, got {len(self.links)}"
            )
        return self


class BodyConfig(Frozen):
    """A gear or rotor body that translates in x and y, carried by its shaft's bearings.

    Attributes
    ----------
    station : str
        The station (of a shaft) whose inertia the body is; its translations are the DOF
        ``x_<station>`` and ``y_<station>``.
    mass_kg : float
        Mass of the body [kg].
    bearings : (int, int)
        The two bearings (numbers 1..) of its shaft that carry it.
    shaft_stiffness_n_per_m : float
        k_S, the stiffness of the body on its shaft [N/m] (Table 1, Eq. 30).
    coupling : {'beam', 'springs'}
        'beam': k_S acts on the body's deflection from the line joining the two bearing
        stations (a body at mid-span); 'springs': a spring k_S to each station.
    damping_ratio : float
        Fraction of critical damping of that link [-]: of the body on k_S ('beam'), or of the
        lighter of body and station on each spring ('springs').
    unbalance_kg_m : float
        Mass unbalance (mass x eccentricity) of the body [kg m]; its force m e w^2 turns
        with the shaft.
    unbalance_phase_deg : float
        Angle of the unbalance at t = 0 [deg].
    """

    station: Name
    mass_kg: PositiveFloat
    bearings: tuple[Annotated[int, Field(ge=1)], Annotated[int, Field(ge=1)]]
    shaft_stiffness_n_per_m: PositiveFloat
    coupling: Literal["beam", "springs"] = "beam"
    damping_ratio: Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)] = 0.02
    unbalance_kg_m: Annotated[float, Field(ge=0, le=1.0, allow_inf_nan=False)] = 0.0
    unbalance_phase_deg: FiniteFloat = 0.0


class MachineBearingConfig(Frozen):
    """Where a bearing sits: its name and its shaft.

    Attributes
    ----------
    name : str
        The name that the command line, the sensors and the output files use (e.g. 'DE').
    shaft : str
        The shaft that turns its inner race; the outer race sits in the pedestal.
    radial_load_n : float
        A constant external radial force on the shaft at this bearing, along -y (a test
        rig's loading device) [N]; gravity comes on top.
    """

    name: BearingName
    shaft: Name
    radial_load_n: Annotated[float, Field(ge=0, le=1e6, allow_inf_nan=False)] = 0.0


class GearPairConfig(Frozen):
    """A spur-gear mesh between two bodies; its teeth and errors are the ``gears`` section.

    Attributes
    ----------
    pinion : str
        Station of the driving body (on the shaft that ``gears.n_teeth_pinion`` describes).
    gear : str
        Station of the driven body.
    """

    pinion: Name
    gear: Name


class MachineConfig(Frozen):
    """A machine: shafts, bodies, bearings, an optional gear pair, drive and load.

    Attributes
    ----------
    name : str
        The machine's name.
    reference_shaft : str
        The shaft whose speed is ``operating.output_speed_hz`` (``--shaft-hz``); its
        ``speed_ratio`` is 1, or -1 where it turns clockwise.
    shafts : tuple of ShaftConfig
    bodies : tuple of BodyConfig
        One or two bodies. With two, the second turns with the reference shaft at ratio -1
        (the kernel's two body slots: a driving body and a counter-rotating one).
    bearings : tuple of MachineBearingConfig
        Bearings 1.. in order; ``SimulationConfig.bearings`` and ``supports`` give their
        geometry and supports, entry for entry.
    gear_pair : GearPairConfig or None
        The mesh between the two bodies, or None for a machine without gears.
    drive_station : str
        Station where the drive torque acts (a motor's rotor).
    load_station : str
        Station where the load torque ``operating.load_torque_nm`` acts.
    gravity_m_s2 : float
        Gravity along -y [m/s^2]; 0 switches it off.
    """

    name: Name
    reference_shaft: Name
    shafts: Annotated[tuple[ShaftConfig, ...], Field(min_length=1, max_length=4)]
    bodies: Annotated[tuple[BodyConfig, ...], Field(min_length=1, max_length=2)]
    bearings: Annotated[tuple[MachineBearingConfig, ...], Field(min_length=1, max_length=4)]
    gear_pair: GearPairConfig | None = None
    drive_station: Name
    load_station: Name
    gravity_m_s2: Annotated[float, Field(ge=0, le=100, allow_inf_nan=False)] = 9.81

    @model_validator(mode="after")
    def _references_resolve(self) -> MachineConfig:
        shafts = {s.name: s for s in self.shafts}
        if len(shafts) != len(self.shafts):
            raise ValueError("shafts: every shaft needs its own name")
        station_shaft = {st.name: s for s in self.shafts for st in s.stations}
        if len(station_shaft) != sum(len(s.stations) for s in self.shafts):
            raise ValueError("shafts: every station needs its own name in the machine")
        if self.reference_shaft not in shafts:
            raise ValueError(
                f"reference_shaft: unknown shaft {self.reference_shaft!r}; allowed: "
                f"{', '.join(shafts)}"
            )
        if abs(shafts[self.reference_shaft].speed_ratio) != 1.0:
            raise ValueError(
                f"reference_shaft: shaft {self.reference_shaft!r} needs speed_ratio 1 or -1"
            )
        names = [b.name for b in self.bearings]
        if len(set(names)) != len(names):
            raise ValueError("bearings: every bearing needs its own name")
        for b in self.bearings:
            if b.shaft not in shafts:
                raise ValueError(
                    f"bearings: bearing {b.name!r} is on shaft {b.shaft!r}; allowed: "
                    f"{', '.join(shafts)}"
                )
        for i, body in enumerate(self.bodies):
            if body.station not in station_shaft:
                raise ValueError(f"bodies: unknown station {body.station!r}")
            shaft = station_shaft[body.station]
            for number in body.bearings:
                if number > len(self.bearings):
                    raise ValueError(
                        f"bodies: body {body.station!r} names bearing {number}; allowed: "
                        f"1..{len(self.bearings)}"
                    )
                if self.bearings[number - 1].shaft != shaft.name:
                    raise ValueError(
                        f"bodies: bearing {number} of body {body.station!r} is not on its "
                        f"shaft {shaft.name!r}"
                    )
            if i == 0 and shaft.speed_ratio < 0:
                raise ValueError(
                    f"bodies: the first body {body.station!r} must turn forwards (speed_ratio > 0)"
                )
            if i == 1 and shaft.speed_ratio != -1.0:
                raise ValueError(
                    f"bodies: the second body {body.station!r} must be on the reference "
                    "shaft turning backwards (speed_ratio -1)"
                )
        bodies = [b.station for b in self.bodies]
        if self.gear_pair is not None and {self.gear_pair.pinion, self.gear_pair.gear} != set(
            bodies
        ):
            raise ValueError("gear_pair: pinion and gear must be the two bodies")
        for field in ("drive_station", "load_station"):
            if getattr(self, field) not in station_shaft:
                raise ValueError(f"{field}: unknown station {getattr(self, field)!r}")
        if self.gear_pair is None and len(self.shafts) > 1:
            raise ValueError("gear_pair: a machine of several shafts needs its gear pair")
        return self

    def station_shaft(self, station: str) -> ShaftConfig:
        """The shaft that a station belongs to."""
        for shaft in self.shafts:
            if any(st.name == station for st in shaft.stations):
                return shaft
        raise KeyError(station)

    def bearing_shaft(self, number: int) -> ShaftConfig:
        """The shaft of bearing ``number`` (1..)."""
        name = self.bearings[number - 1].shaft
        return next(s for s in self.shafts if s.name == name)
