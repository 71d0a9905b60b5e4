"""Localised fault kinds as data: where each kind's spall meets the rolling contacts.

The force field knows no fault kind. It evaluates *contact tracks* (``TK_*`` slots of
``fault_f``, :mod:`gearsim.model.layout`), which this table packs, one entry a kind. A track is
a phase that wraps through zero when a contact crosses the spall,

    phi = a psi_k + b theta + c,        s = wrap(phi - d) rho,

with psi_k the angle of ball k (cage, slip and ball pitch, Eq. 9 of Sawalhi & Randall 2008),
theta the reference shaft's angle, and s the arc position of the contact from the spall's centre
[m]. The loss of contact at s is the spall profile of :func:`gearsim.physics.spall
.spall_loss_of_contact_m` (Eqs. 16, 19-23) on a surface of radius R and curvature sign sigma
(-1 concave, the outer race; +1 convex, the inner race). The contact's depth is the sum over
the fault's tracks, on the balls the kind names:

========  =====================================  ======================================
kind      tracks (a, b, c, d; rho, R, sigma)     balls
========  =====================================  ======================================
outer     (1, 0, -phi_0, 0; r_o, r_o, -1): the   the three nearest the spall (it is
          race stands still                      narrower than the ball pitch)
inner     (1, -r, -phi_0, 0; r_i, r_i, +1): the  the three nearest, the spall turning
          race turns with its shaft (ratio r)    with the shaft
ball      (0, w, phi_s, 0; R_b, r_o, -1) and     the faulty ball only
          (0, w, phi_s, pi; R_b, r_i, +1): the
          spall turns at the spin speed w x the
          shaft's (Eq. 6) and meets the outer
          race at phi = 0, the inner at pi
========  =====================================  ======================================

phi_0 is the spall's angle at t = 0 (an outer-race spall's from the load-zone centre, Section
3.5 of the paper), r_i, r_o the race radii and R_b the ball radius. A spall on a ball can keep
to its track or wander (``FaultConfig.ball_track_probability``): below 1 one uniform draw per
half revolution of its spin decides whether that pass meets a race.

A new localised fault kind is one entry here (its placement), its name and fields in
:class:`gearsim.config.models.FaultConfig`, and its geometry in ``gearsim.physics`` where it
needs more than the race radii and the kinematics; the force field, the steppers and the
layout stay as they are while its contacts are tracks of this form.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from gearsim.config.models import FaultConfig, SimulationConfig
from gearsim.config.seeds import SeedStream, stream_rng
from gearsim.model import layout as kn
from gearsim.physics.bearing_kinematics import ball_spin_speed_hz
from gearsim.physics.spall import PROFILE_CODES, race_radii_m

__all__ = [
    "FAULT_KINDS",
    "ContactTrack",
    "FaultKindEntry",
    "FaultPlacement",
    "PlacementContext",
    "healthy_fault",
    "pack_fault",
    "shaft_rotation_sign",
]


@dataclass(frozen=True)
class ContactTrack:
    """One track phi = a psi_k + b theta + c of a spall, read at wrap(phi - d) rho.

    Attributes
    ----------
    ball_angle_gain : float
        a, the share of the ball's angle in the phase [-].
    shaft_angle_gain : float
        b, the share of the reference shaft's angle [-].
    offset_rad : float
        c, the phase at t = 0 [rad].
    shift_rad : float
        d, where on the phase's circle the contact crosses the spall [rad].
    arc_radius_m : float
        rho, the radius that turns the phase into arc length along the spall [m].
    race_radius_m : float
        R, the radius of the race whose contact crosses the spall [m].
    curvature_sign : float
        sigma: -1 a concave (outer) race, +1 a convex (inner) one [-].
    """

    ball_angle_gain: float
    shaft_angle_gain: float
    offset_rad: float
    shift_rad: float
    arc_radius_m: float
    race_radius_m: float
    curvature_sign: float

    def packed(self) -> list[float]:
        """The track's ``TK_*`` slots, in order."""
        slots = [0.0] * kn.TK_SIZE
        slots[kn.TK_BALL_GAIN] = self.ball_angle_gain
        slots[kn.TK_SHAFT_GAIN] = self.shaft_angle_gain
        slots[kn.TK_OFFSET] = self.offset_rad
        slots[kn.TK_SHIFT] = self.shift_rad
        slots[kn.TK_ARC_RADIUS] = self.arc_radius_m
        slots[kn.TK_RACE_RADIUS] = self.race_radius_m
        slots[kn.TK_SIGN] = self.curvature_sign
        return slots


@dataclass(frozen=True)
class PlacementContext:
    """What a kind's placement may use of the compiled machine.

    Attributes
    ----------
    position_rad : float
        ``fault.position_deg`` in the force field's angles: from the faulty bearing's
        load-zone centre, in the sense its shaft turns [rad].
    shaft_ratio : float
        Speed of the faulty bearing's shaft over the reference shaft's, signed [-].
    ball_diameter_m, pitch_diameter_m : float
        The faulty bearing's geometry [m].
    contact_angle_deg : float
        Its contact angle [deg].
    n_balls : int
        Balls per row [-].
    """

    position_rad: float
    shaft_ratio: float
    ball_diameter_m: float
    pitch_diameter_m: float
    contact_angle_deg: float
    n_balls: int

    @property
    def race_radii_m(self) -> tuple[float, float]:
        """(r_i, r_o), the contact radii of the races (Eq. 9's geometry) [m]."""
        return race_radii_m(self.ball_diameter_m, self.pitch_diameter_m)


@dataclass(frozen=True)
class FaultPlacement:
    """Where a spall is, as the force field reads it.

    Attributes
    ----------
    tracks : tuple of ContactTrack
        The phases of its contacts.
    ball : int or None
        0-based index of the one ball that carries the spall, or None for a spall that every
        ball meets (the force field then checks the three nearest its centre).
    centre_rad, centre_rate : float
        The spall's centre in ball-angle terms, centre_rad + centre_rate theta, for choosing
        the balls nearest it [rad, -]; unused with ``ball``.
    spin_phase_rad, spin_ratio : float
        A spall on a ball: its spin phase at t = 0 [rad] and spin over reference-shaft speed
        [-], which number its passes for a wandering axis; 0 otherwise.
    cage_phase_rad : float or None
        The cage phase at t = 0 that puts ``ball`` at its position [rad]; None leaves it.
    """

    tracks: tuple[ContactTrack, ...]
    ball: int | None = None
    centre_rad: float = 0.0
    centre_rate: float = 0.0
    spin_phase_rad: float = 0.0
    spin_ratio: float = 0.0
    cage_phase_rad: float | None = None


def _outer_race(fault: FaultConfig, ctx: PlacementContext) -> FaultPlacement:
    r_o = ctx.race_radii_m[1]
    track = ContactTrack(1.0, 0.0, -ctx.position_rad, 0.0, r_o, r_o, -1.0)
    return FaultPlacement((track,), centre_rad=ctx.position_rad)


def _inner_race(fault: FaultConfig, ctx: PlacementContext) -> FaultPlacement:
    r_i = ctx.race_radii_m[0]
    track = ContactTrack(1.0, -ctx.shaft_ratio, -ctx.position_rad, 0.0, r_i, r_i, 1.0)
    return FaultPlacement((track,), centre_rad=ctx.position_rad, centre_rate=ctx.shaft_ratio)


def _ball(fault: FaultConfig, ctx: PlacementContext) -> FaultPlacement:
    r_i, r_o = ctx.race_radii_m
    r_ball = 0.5 * ctx.ball_diameter_m
    spin = ball_spin_speed_hz(1.0, ctx.ball_diameter_m, ctx.pitch_diameter_m, ctx.contact_angle_deg)
    spin_ratio = abs(ctx.shaft_ratio) * spin
    spin0 = math.radians(fault.spin_phase_deg)
    tracks = (
        ContactTrack(0.0, spin_ratio, spin0, 0.0, r_ball, r_o, -1.0),
        ContactTrack(0.0, spin_ratio, spin0, math.pi, r_ball, r_i, 1.0),
    )
    ball = fault.ball_index - 1
    return FaultPlacement(
        tracks,
        ball=ball,
        spin_phase_rad=spin0,
        spin_ratio=spin_ratio,
        cage_phase_rad=ctx.position_rad - 2.0 * math.pi * ball / ctx.n_balls,
    )


@dataclass(frozen=True)
class FaultKindEntry:
    """One localised fault kind.

    Attributes
    ----------
    code : int
        Its ``fault_i[FI_KIND]`` (0, ``FAULT_NONE``, is the healthy bearing) [-].
    place : callable
        ``place(fault, context) -> FaultPlacement``.
    """

    code: int
    place: Callable[[FaultConfig, PlacementContext], FaultPlacement]


FAULT_KINDS: dict[str, FaultKindEntry] = {
    "outer": FaultKindEntry(1, _outer_race),
    "inner": FaultKindEntry(2, _inner_race),
    "ball": FaultKindEntry(3, _ball),
}
"""Every localised fault kind but ``none``: its code and its placement."""


def shaft_rotation_sign(config: SimulationConfig, bearing: int) -> float:
    """+1 where the shaft of ``bearing`` turns counter-clockwise (the UNSW input shaft,
    bearings 1-2), -1 where it turns clockwise (the counter-rotating output shaft)."""
    return 1.0 if config.shaft_ratio_of_bearing(bearing) > 0 else -1.0


def healthy_fault() -> tuple[np.ndarray, np.ndarray]:
    """fault_i and fault_f without a fault: no tracks (the force field evaluates only the
    first ``FI_N_TRACKS`` slots), a spin axis that keeps its track."""
    fault_i = np.zeros(kn.FI_SIZE, dtype=np.int64)
    fault_i[kn.FI_BALL] = -1
    fault_f = np.zeros(kn.FF_DRAWS)
    fault_f[kn.FF_TRACK_PROBABILITY] = 1.0
    return fault_i, fault_f


def pack_fault(
    config: SimulationConfig,
    load_zone_rad: np.ndarray,
    bear_f: np.ndarray,
    ang_tab: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """fault_i and fault_f of the localised fault, placed from the load zones.

    A spall on a ball also sets the cage phase in ``bear_f`` (modified in place) so that the
    faulty ball starts at its position, and, on a wandering spin axis, draws its passes over
    the run's reference-shaft angles ``ang_tab[:, 0]``.
    """
    fault = config.fault
    fault_i, ff = healthy_fault()
    if fault.kind == "none":
        return fault_i, ff
    b = fault.bearing - 1
    bearing = config.bearings[b]
    sign = shaft_rotation_sign(config, fault.bearing)
    context = PlacementContext(
        position_rad=load_zone_rad[b] + sign * math.radians(fault.position_deg),
        shaft_ratio=config.shaft_ratio_of_bearing(fault.bearing),
        ball_diameter_m=bearing.ball_diameter_m,
        pitch_diameter_m=bearing.pitch_diameter_m,
        contact_angle_deg=bearing.contact_angle_deg,
        n_balls=bearing.n_balls_per_row,
    )
    entry = FAULT_KINDS[fault.kind]
    placed = entry.place(fault, context)
    fault_i[kn.FI_KIND] = entry.code
    fault_i[kn.FI_BEARING] = b
    fault_i[kn.FI_BALL] = -1 if placed.ball is None else placed.ball
    fault_i[kn.FI_PROFILE] = PROFILE_CODES[fault.profile]
    fault_i[kn.FI_N_TRACKS] = len(placed.tracks)
    ff[kn.FF_HALF_WIDTH] = 0.5 * fault.effective_width_m
    ff[kn.FF_BALL_RADIUS] = 0.5 * bearing.ball_diameter_m
    ff[kn.FF_DEPTH_CAP] = fault.depth_m if fault.depth_m is not None else 1.0  # no cap
    ff[kn.FF_PROFILE_PARAMETER] = fault.profile_parameter
    ff[kn.FF_CENTRE] = placed.centre_rad
    ff[kn.FF_CENTRE_RATE] = placed.centre_rate
    ff[kn.FF_SPIN0] = placed.spin_phase_rad
    ff[kn.FF_SPIN_RATIO] = placed.spin_ratio
    if placed.cage_phase_rad is not None:
        bear_f[b, kn.BF_CAGE_PHASE] = placed.cage_phase_rad
    if len(placed.tracks) > kn.TK_MAX:
        raise ValueError(
            f"fault.kind: {fault.kind} has {len(placed.tracks)} contact tracks, "
            f"the force field holds at most {kn.TK_MAX}"
        )
    for t, track in enumerate(placed.tracks):
        ff[kn.FF_SIZE + kn.TK_SIZE * t : kn.FF_SIZE + kn.TK_SIZE * (t + 1)] = track.packed()
    if placed.ball is not None and fault.ball_track_probability < 1.0:
        ff = _pack_ball_track(ff, fault.ball_track_probability, ang_tab, config.seed)
    return fault_i, ff


def _pack_ball_track(
    ff: np.ndarray, probability: float, ang_tab: np.ndarray, seed: int
) -> np.ndarray:
    """``ff`` with a wandering spin axis: the probability and one uniform draw per half
    revolution of the ball's spin over the run (its own random stream), from ``FF_DRAWS``."""
    spin = ff[kn.FF_SPIN0] + ff[kn.FF_SPIN_RATIO] * ang_tab[[0, -1], 0]
    first = math.floor(min(spin) / math.pi) - 2
    n_passes = math.ceil(max(spin) / math.pi) + 2 - first
    draws = stream_rng(seed, SeedStream.BALL_TRACK).uniform(size=n_passes)
    ff[kn.FF_TRACK_PROBABILITY] = probability
    ff[kn.FF_TRACK_PASS0] = first
    return np.concatenate([ff, draws])
