"""A ball spall on a wandering spin axis meets the races on a random share of its passes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearsim.config import preset, updated
from gearsim.model import forces
from gearsim.model import layout as kn
from gearsim.model.compile import compile_model


def _passes_in_contact(model) -> tuple[int, int]:
    """(passes whose spall depth is non-zero, passes) of the faulty ball over the run: the
    depth is sampled densely enough (1/64 of the spall's angular width) to see every pass."""
    ff, fi = model.fault_f, model.fault_i
    theta = model.ang_tab[:, 0]
    half_angle = ff[kn.FF_HALF_WIDTH] / ff[kn.FF_BALL_RADIUS]
    step = half_angle / 32.0 / ff[kn.FF_SPIN_RATIO]
    grid = np.arange(theta[0], theta[-1], step)
    ball = int(fi[kn.FI_BALL])
    hit: set[int] = set()
    for th in grid:
        if forces.ball_fault_depth(ball, 0.0, th, fi, ff) > 0.0:
            spin = ff[kn.FF_SPIN0] + ff[kn.FF_SPIN_RATIO] * th
            hit.add(round(spin / math.pi))  # one pass per half revolution of the spin
    spins = ff[kn.FF_SPIN0] + ff[kn.FF_SPIN_RATIO] * theta[[0, -1]]
    n_passes = int(math.floor(spins[1] / math.pi) - math.ceil(spins[0] / math.pi)) + 1
    return len(hit), n_passes


def _ball_model(probability: float):
    config = updated(
        preset("cwru"),
        {
            "fault.kind": "ball",
            "fault.ball_track_probability": probability,
            "sampling.duration_s": 1.0,
        },
    )
    return compile_model(config)


def test_a_fixed_spin_axis_meets_the_races_on_every_pass():
    hits, passes = _passes_in_contact(_ball_model(1.0))
    assert hits == pytest.approx(passes, abs=1)  # the first and last pass may be cut


def test_a_wandering_axis_meets_them_on_the_drawn_share():
    # Each pass is an independent draw against p = 0.3: the count is binomial(N, p), and
    # four standard deviations leave a false failure at odds below 1 in 15,000.
    p = 0.3
    hits, passes = _passes_in_contact(_ball_model(p))
    sigma = math.sqrt(passes * p * (1 - p))
    assert abs(hits - p * passes) < 4 * sigma + 1
    assert passes > 120  # 1 s of a 6205 ball at 29.5 Hz: 2 x 69.6 passes per second


def test_the_draws_follow_the_seed():
    a = _ball_model(0.5).fault_f
    b = _ball_model(0.5).fault_f
    c = compile_model(
        updated(
            preset("cwru"),
            {
                "fault.kind": "ball",
                "fault.ball_track_probability": 0.5,
                "sampling.duration_s": 1.0,
                "seed": 1,
            },
        )
    ).fault_f
    assert np.array_equal(a, b)
    assert a.size > kn.FF_DRAWS and not np.array_equal(a[kn.FF_DRAWS :], c[kn.FF_DRAWS :])
