"""Fault kinds as data: each kind's contact tracks put the contact loss on its spall.

The depths are the spall geometry of Sawalhi & Randall (2008), Eqs. 20-23
(:func:`gearsim.physics.spall.spall_geometry`): with the ramp profile reaching its maximum at
the centre (``ramp_fraction`` 1), a contact at the spall's centre loses C_dr - C_do on an outer
race and C_dr + C_di on an inner one. The force field evaluates these from the packed tracks
alone, so the checks below read the depth through the compiled kernel function.
"""

from __future__ import annotations

import math
import typing

import numpy as np
import pytest

from gearsim.config import preset, updated
from gearsim.config.models import FAULT_KIND_DESCRIPTIONS, FaultKind
from gearsim.model import fault_kinds, forces
from gearsim.model import layout as kn
from gearsim.model.compile import compile_model
from gearsim.physics.spall import spall_geometry

# A contact exactly at the centre of a V profile (ramp_fraction 1) loses the full depth; the
# phases cancel to within rounding, a few 1e-16 rad, which moves the loss by a relative few
# 1e-13 of the 0.4 mm half width.
REL = 1e-9


def test_every_fault_kind_of_the_config_has_a_placement_a_code_and_words():
    kinds = set(typing.get_args(FaultKind))
    assert kinds == set(FAULT_KIND_DESCRIPTIONS)
    assert kinds - {"none"} == set(fault_kinds.FAULT_KINDS)
    codes = [entry.code for entry in fault_kinds.FAULT_KINDS.values()]
    assert len(set(codes)) == len(codes) and kn.FAULT_NONE not in codes


def _model(kind: str, **changes):
    config = updated(
        preset("unsw"),
        {"fault.kind": kind, "fault.ramp_fraction": 1.0, "sampling.n_samples": 256, **changes},
    )
    return config, compile_model(config)


def _geometry(config):
    b = config.bearings[config.fault.bearing - 1]
    return spall_geometry(config.fault.effective_width_m, b.ball_diameter_m, b.pitch_diameter_m)


def test_an_outer_race_spall_is_met_where_it_stands():
    config, model = _model("outer")
    fi, ff = model.fault_i, model.fault_f
    centre = ff[kn.FF_CENTRE]
    expected = _geometry(config).outer_race_fault_depth_m
    for theta in (0.0, 3.7, 120.0):  # the race stands still: the shaft's angle does not count
        assert forces.ball_fault_depth(4, centre, theta, fi, ff) == pytest.approx(expected, REL)
        assert forces.ball_fault_depth(4, centre + 0.1, theta, fi, ff) == 0.0


def test_an_inner_race_spall_turns_with_its_shaft():
    config, model = _model("inner")
    fi, ff = model.fault_i, model.fault_f
    ratio = config.shaft_ratio_of_bearing(config.fault.bearing)
    expected = _geometry(config).inner_race_fault_depth_m
    for theta in (0.0, 3.7, 120.0):
        where = ff[kn.FF_CENTRE] + ratio * theta
        assert forces.ball_fault_depth(0, where, theta, fi, ff) == pytest.approx(expected, REL)
        assert forces.ball_fault_depth(0, where + 0.1, theta, fi, ff) == 0.0


def test_a_ball_spall_meets_the_outer_race_then_the_inner_each_spin_revolution():
    config, model = _model("ball", **{"fault.ball_index": 3})
    fi, ff = model.fault_i, model.fault_f
    geometry = _geometry(config)
    spin_ratio, spin0 = ff[kn.FF_SPIN_RATIO], ff[kn.FF_SPIN0]
    at_outer = (2.0 * math.pi * 5 - spin0) / spin_ratio  # spin phase 0 (mod 2 pi)
    at_inner = at_outer + math.pi / spin_ratio  # half a spin revolution later
    # Any ball angle: a ball spall's phase is its spin's; only ball 3 (index 2) carries it.
    depth_outer = forces.ball_fault_depth(2, 1.234, at_outer, fi, ff)
    depth_inner = forces.ball_fault_depth(2, 1.234, at_inner, fi, ff)
    assert depth_outer == pytest.approx(geometry.ball_fault_depth_outer_m, REL)
    assert depth_inner == pytest.approx(geometry.ball_fault_depth_inner_m, REL)
    assert forces.ball_fault_depth(1, 1.234, at_outer, fi, ff) == 0.0


def test_a_new_kind_is_an_entry_of_the_table(monkeypatch):
    # A placement the kernel has never seen: two outer-race spalls half a turn apart. The
    # force field, the layout and the steppers are unchanged; the table's entry alone says
    # where the spalls are.
    def two_spalls(fault, ctx):
        r_o = ctx.race_radii_m[1]
        tracks = tuple(
            fault_kinds.ContactTrack(1.0, 0.0, -ctx.position_rad - shift, 0.0, r_o, r_o, -1.0)
            for shift in (0.0, math.pi)
        )
        return fault_kinds.FaultPlacement(tracks, centre_rad=ctx.position_rad)

    monkeypatch.setitem(fault_kinds.FAULT_KINDS, "outer", fault_kinds.FaultKindEntry(1, two_spalls))
    config, model = _model("outer")
    fi, ff = model.fault_i, model.fault_f
    assert fi[kn.FI_N_TRACKS] == 2 and ff.size == kn.FF_DRAWS
    expected = _geometry(config).outer_race_fault_depth_m
    for where in (ff[kn.FF_CENTRE], ff[kn.FF_CENTRE] + math.pi):
        assert forces.ball_fault_depth(0, where, 0.0, fi, ff) == pytest.approx(expected, REL)
    assert forces.ball_fault_depth(0, ff[kn.FF_CENTRE] + 0.5 * math.pi, 0.0, fi, ff) == 0.0


def test_a_healthy_machine_has_no_tracks_and_no_ball_near_a_spall():
    _, model = _model("none")
    fi, ff = model.fault_i, model.fault_f
    assert fi[kn.FI_N_TRACKS] == 0 and ff.size == kn.FF_DRAWS
    assert forces._balls_near_spall(0.3, 1.0, 12, fi, ff)[1] == 0
    assert np.all([forces.ball_fault_depth(j, 0.1 * j, 2.0, fi, ff) == 0.0 for j in range(12)])
