"""Lines shared by fault families go to the family whose prediction is nearest."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearsim.diagnostics import BearingGeometry, bearing_preset, bearing_verdict
from gearsim.diagnostics.attribution import exclusive_evidence, model_lines_hz, refit_fundamental_hz
from gearsim.diagnostics.verdict import FamilyEvidence, LineEvidence

RES = 0.1  # envelope resolution of a 10 s record [Hz]


def _orders(label: str) -> tuple[int, int]:
    """``3xBPFI+1xshaft`` -> (3, 1): the orders the label names."""
    k, _, rest = label.partition("x")
    for sgn, sep in ((1, "+"), (-1, "-")):
        if sep in rest:
            return int(k), sgn * int(rest.split(sep, 1)[1].split("x", 1)[0])
    return int(k), 0


def _line(label: str, found_hz: float, *, nlp: float = 30.0) -> LineEvidence:
    sig = nlp > 5.0
    k, m = _orders(label)
    return LineEvidence(
        label,
        found_hz,
        found_hz,
        20.0 if sig else 3.0,
        sig,
        False,
        math.exp(-nlp),
        "sideband" if m else "harmonic",
        nlp,
        k,
        m,
    )


def _family(name: str, f0_hz: float, lines: list[LineEvidence]) -> FamilyEvidence:
    n_h = sum(e.significant for e in lines)
    return FamilyEvidence(name, f0_hz, f0_hz, tuple(lines), (), n_h, 0, 20.0, True, "s", 1e-20, 10)


def test_line_nearer_another_familys_prediction_is_not_exclusive() -> None:
    # Koyo 1205 at 10 Hz: 6 BSF - 2 FTF = 148.52 Hz lies 1.2 % from 3 BPFO = 146.71 Hz, inside
    # the outer race's +-2 % slip window: a line there belongs to the ball comb, not the outer
    # comb whose other harmonics sit exactly at 1 and 2 BPFO.
    f = bearing_preset("koyo1205").frequencies(10.0)
    at = 6 * f.bsf_hz - 2 * f.ftf_hz
    outer = _family(
        "outer",
        f.bpfo_hz,
        [_line("1xBPFO", f.bpfo_hz), _line("2xBPFO", 2 * f.bpfo_hz), _line("3xBPFO", at)],
    )
    ball = _family("ball", f.bsf_hz, [_line(f"{k}xBSF", k * f.bsf_hz) for k in (2, 4, 6)])
    # The refit ignores the off-comb line (median of f_k / k).
    assert refit_fundamental_hz(outer) == pytest.approx(f.bpfo_hz, rel=2e-3)
    ev_outer, ev_ball = exclusive_evidence((outer, ball), f, {"s": RES})
    assert set(ev_outer.exclusive_lines) == {"1xBPFO", "2xBPFO"}
    assert set(ev_ball.exclusive_lines) == {"2xBSF", "4xBSF", "6xBSF"}
    # 52.22 Hz (2 BSF) lies within 0.8 Hz of 13 FTF, a line of the outer model: the match
    # window alone would give it to both families; the nearer prediction keeps it for ball.
    assert np.min(np.abs(model_lines_hz("outer", f.bpfo_hz, f, 60.0) - f.two_bsf_hz)) < 1.0


def test_line_equally_near_two_predictions_is_shared() -> None:
    # A line where the outer comb and the ball comb predict the same frequency is evidence for
    # neither. The ball slips by +1.6 % (inside its +-2 % window) so that 4 BSF - 2 FTF (the
    # cage slipping with the balls) falls exactly on 2 BPFO.
    f = bearing_preset("koyo1205").frequencies(10.0)
    shared = 2 * f.bpfo_hz
    bsf = shared / (4 - 2 * f.ftf_hz / f.bsf_hz)
    assert abs(bsf / f.bsf_hz - 1) < 0.02
    # (2 BSF - FTF then falls on 1 BPFO too, and 6 BSF - 3 FTF on 3 BPFO; 4 BPFO lies 1.7 Hz
    # from every ball line.)
    outer = _family("outer", f.bpfo_hz, [_line(f"{k}xBPFO", k * f.bpfo_hz) for k in (1, 2, 4)])
    ball = _family("ball", f.bsf_hz, [_line("2xBSF", 2 * bsf), _line("4xBSF", 4 * bsf)])
    ev_outer, _ = exclusive_evidence((outer, ball), f, {"s": RES})
    assert ev_outer.exclusive_lines == ("4xBPFO",)
    assert not ev_outer.stands_alone  # one harmonic of its own is not a comb
    assert ev_outer.explained_by == ("ball",)


def _synthetic_ball(g, shaft_hz: float, seed: int, fs: float = 24_000.0, n: int = 2**17):
    """Impacts at 2xBSF (0.5 % jitter) weighted by a load zone that turns with the cage."""
    f = g.frequencies(shaft_hz)
    rng = np.random.default_rng(seed)
    t = np.arange(n) / fs
    period = fs / f.two_bsf_hz
    times = np.cumsum(period * (1 + 0.005 * rng.standard_normal(int(n / period) + 2)))
    idx = times[times < n - 1].astype(int)
    zone = np.maximum(np.cos(2 * np.pi * f.ftf_hz * idx / fs + rng.uniform(0, 6)), 0.0) ** 1.5
    imp = np.zeros(n)
    imp[idx] = zone + 0.1
    tt = np.arange(300) / fs
    ring = np.exp(-tt / 5e-4) * np.sin(2 * np.pi * 7_000 * tt)
    shaft = sum(2.0 / k * np.sin(2 * np.pi * shaft_hz * k * t + k) for k in range(1, 20))
    return np.convolve(imp, ring)[:n] * 3.0 + shaft + rng.standard_normal(n)


_IN = 0.0254


@pytest.mark.parametrize(
    "geometry",
    [
        BearingGeometry("SKF 6203", 8, 0.2656 * _IN, 1.122 * _IN, 0.0),
        bearing_preset("mfpt"),
        bearing_preset("skf6206"),
    ],
    ids=["skf6203", "mfpt", "skf6206"],
)
def test_ball_fault_on_other_geometries_is_not_a_race_or_cage_fault(geometry) -> None:
    # The load zone modulates the ball's impacts once per cage revolution (not sinusoidally):
    # the SES holds 2 BSF k + m FTF and the cage lines themselves. The ball family explains
    # that evidence best, and no race or cage fault may be named.
    v = bearing_verdict(_synthetic_ball(geometry, 29.0, seed=1), 24_000.0, 29.0, geometry)
    assert v.verdict in ("ball", "uncertain")
    assert v.candidates[0].family == "ball"


# Half the paper's record (32,768 samples at 48 kHz): envelope bins of 1.465 Hz.
SHORT_RES = 48_000.0 / 32_768


def _short_record_families():
    """Outer and inner evidence as the half-length simulated outer-race case gives it.

    Koyo 1205 at 10 Hz: 3 BPFO = 146.71 Hz and 2 BPFI at the +2 % slip edge (145.0 Hz) are
    one bin apart, so the line there is shared; 4 BPFI at the inner race's refitted
    fundamental falls on 72 FTF, a line of the outer model. The outer race keeps one line
    of its own (4 BPFO), the inner race none.
    """
    f = bearing_preset("koyo1205").frequencies(10.0)
    outer = _family(
        "outer", f.bpfo_hz, [_line("3xBPFO", 146.71, nlp=120.0), _line("4xBPFO", 195.12, nlp=113.0)]
    )
    inner = _family(
        "inner", f.bpfi_hz, [_line("2xBPFI", 146.48, nlp=75.0), _line("4xBPFI", 292.97, nlp=27.0)]
    )
    return f, outer, inner


def test_family_order_does_not_decide_between_families_that_share_lines() -> None:
    from gearsim.diagnostics.decision import decide

    f, outer, inner = _short_record_families()
    res = {"s": SHORT_RES}
    ev_outer, ev_inner = exclusive_evidence((outer, inner), f, res)
    assert ev_outer.exclusive_lines == ("4xBPFO",) and ev_inner.exclusive_lines == ()
    assert ev_outer.strongest_log10_p < -40 and ev_inner.strongest_log10_p == 0.0
    # The one line of its own that outer keeps is decisive (p 1e-49 times 10 tests), inner
    # has none: outer explains the evidence better, whatever the order of the families.
    for fams in ((outer, inner), (inner, outer)):
        d = decide({"s": fams}, f, res, 1e-4)
        assert d.verdict == "outer"
        assert d.candidates[0].margin_decades == pytest.approx(-ev_outer.strongest_log10_p)


def test_families_tied_on_every_line_are_not_told_apart() -> None:
    from gearsim.diagnostics.decision import decide

    # Both families found only lines the other predicts as well (within 1 bin + 0.2 %), with
    # the same strength: the spectrum does not separate them, so neither is named.
    f = bearing_preset("koyo1205").frequencies(10.0)
    outer = _family("outer", f.bpfo_hz, [_line("3xBPFO", 146.71), _line("6xBPFO", 293.0)])
    inner = _family("inner", f.bpfi_hz, [_line("2xBPFI", 146.6), _line("4xBPFI", 292.97)])
    for fams in ((outer, inner), (inner, outer)):
        d = decide({"s": fams}, f, {"s": SHORT_RES}, 1e-4)
        assert d.verdict == "uncertain"
        assert all(m == 0.0 for _, _, m in d.comparisons)


def _outer_and_inner(nlp_outer: float, nlp_inner: float):
    """Two exclusive lines each: outer at 1 and 2 BPFO, inner at 1 and 3 BPFI (no line of
    one lies near the other's model on the Koyo 1205 at 10 Hz)."""
    f = bearing_preset("koyo1205").frequencies(10.0)
    outer = _family(
        "outer",
        f.bpfo_hz,
        [_line(f"{k}xBPFO", k * f.bpfo_hz, nlp=nlp_outer) for k in (1, 2)],
    )
    inner = _family(
        "inner",
        f.bpfi_hz,
        [_line(f"{k}xBPFI", k * f.bpfi_hz, nlp=nlp_inner) for k in (1, 3)],
    )
    return f, outer, inner


@pytest.mark.parametrize(("lead_decades", "named"), [(3.9, False), (4.1, True)])
def test_a_family_is_named_only_a_full_false_alarm_level_ahead(lead_decades, named) -> None:
    # The naming margin is -log10(false_alarm) = 4 decades at 1e-4: the margin between the two
    # families' evidence beyond each other must reach it. Evidence is built so that outer's
    # exclusive lines give exactly ``lead_decades`` more than inner's.
    from gearsim.diagnostics.decision import decide, naming_margin_decades
    from gearsim.diagnostics.significance import trimmed_fisher_log10

    assert naming_margin_decades(1e-4) == pytest.approx(4.0)
    f, _, inner = _outer_and_inner(60.0, 40.0)
    base = trimmed_fisher_log10([40.0, 40.0], 10)
    # Find the outer line strength that leads by lead_decades (bisection on -ln p).
    lo, hi = 40.0, 80.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lead = base - trimmed_fisher_log10([mid, mid], 10)
        lo, hi = (mid, hi) if lead < lead_decades else (lo, mid)
    _, outer, _ = _outer_and_inner(hi, 40.0)
    d = decide({"s": (outer, inner)}, f, {"s": RES}, 1e-4)
    assert d.candidates[0].family == "outer"
    assert d.candidates[0].margin_decades == pytest.approx(lead_decades, abs=1e-6)
    assert d.verdict == ("outer" if named else "uncertain")


def test_the_cage_comb_alone_is_never_named() -> None:
    # k FTF is also a ball fault's cage modulation and part of the outer race's cage
    # harmonics: however strong, the cage comb by itself names no fault.
    from gearsim.diagnostics.decision import decide

    f = bearing_preset("koyo1205").frequencies(10.0)
    cage = _family("cage", f.ftf_hz, [_line(f"{k}xFTF", k * f.ftf_hz, nlp=200.0) for k in (1, 2)])
    d = decide({"s": (cage,)}, f, {"s": RES}, 1e-4)
    assert d.candidates[0].family == "cage" and d.candidates[0].margin_decades == math.inf
    assert d.verdict == "uncertain" and "cage" in d.reason


@pytest.mark.parametrize(("in_random_part", "verdict"), [(True, "outer"), (False, "uncertain")])
def test_a_named_fault_must_be_carried_by_the_random_part(in_random_part, verdict) -> None:
    from dataclasses import replace

    from gearsim.diagnostics.decision import decide

    f, outer, inner = _outer_and_inner(60.0, 3.0)
    rp = replace(outer, spectrum="random", detected=in_random_part)
    views = {"s": (outer, inner), "random": (rp, replace(inner, spectrum="random"))}
    d = decide(
        views, f, {"s": RES, "random": RES}, 1e-4, detection_views=("s",), random_view="random"
    )
    assert d.verdict == verdict


@pytest.mark.parametrize(
    ("random_nlp", "verdict"),
    [
        # The random part carries outer far above inner: outer is the slipping bearing.
        ((30.0, 3.0), "outer"),
        # The random part carries outer, but barely more than inner (about 2 decades):
        # the two are not told apart there either.
        ((12.0, 10.0), "uncertain"),
    ],
)
def test_a_periodic_best_family_leaves_the_decision_to_the_random_part(random_nlp, verdict) -> None:
    # Inner explains the detection view far better than outer, but the random part does not
    # carry it (periodic content): the bearing fault, if any, is the family the random part
    # shows, named only when it leads every detected family there by the naming margin.
    from dataclasses import replace

    from gearsim.diagnostics.decision import decide
    from gearsim.diagnostics.significance import trimmed_fisher_log10

    f, outer, inner = _outer_and_inner(30.0, 60.0)
    r_outer, r_inner = _outer_and_inner(*random_nlp)[1:]
    random = (
        replace(r_outer, spectrum="random", detected=True),
        replace(r_inner, spectrum="random", detected=False),
    )
    # Three detection views hold the same evidence (the median over the views is theirs).
    det = ("a", "b", "c")
    views = {v: (replace(outer, spectrum=v), replace(inner, spectrum=v)) for v in det}
    views["random"] = random
    res = dict.fromkeys((*det, "random"), RES)
    d = decide(views, f, res, 1e-4, detection_views=det, random_view="random")
    assert d.candidates[0].family == "inner" and d.candidates[0].margin_decades >= 4.0
    lead = trimmed_fisher_log10([random_nlp[1]] * 2, 10) - trimmed_fisher_log10(
        [random_nlp[0]] * 2, 10
    )
    assert (lead >= 4.0) == (verdict == "outer")
    assert d.verdict == verdict
    assert "random part" in d.reason


def test_no_detected_family_is_none() -> None:
    from dataclasses import replace

    from gearsim.diagnostics.decision import decide

    f, outer, inner = _outer_and_inner(60.0, 40.0)
    quiet = tuple(replace(e, detected=False) for e in (outer, inner))
    d = decide({"s": quiet}, f, {"s": RES}, 1e-4)
    assert d.verdict == "none" and d.comparisons == ()


@pytest.mark.parametrize(("carrier_nlp", "shared"), [(1.0, False), (30.0, True)])
def test_a_sideband_does_not_explain_a_line_far_above_its_carrier(carrier_nlp, shared) -> None:
    # SKF 6205 at 29.95 Hz, ball slipping -1.74 % (inside its +-2 % window): its model line
    # 2 BSF + 2 FTF falls exactly on 1 BPFI. An amplitude modulation a(t) >= 0 bounds its
    # sidebands by the carrier (|A_m| <= A_0): with 2 BSF at 3 dB the ball cannot put a 20 dB
    # line there, and 1 BPFI stays the inner race's own; with 2 BSF at 20 dB it could, and
    # the line is shared.
    f = bearing_preset("skf6205").frequencies(29.95)
    slip = f.bpfi_hz / (2 * f.bsf_hz + 2 * f.ftf_hz)
    assert abs(slip - 1) < 0.02
    bsf = f.bsf_hz * slip
    inner = _family("inner", f.bpfi_hz, [_line(f"{k}xBPFI", k * f.bpfi_hz) for k in (1, 2, 3)])
    ball = _family(
        "ball",
        f.bsf_hz,
        [
            _line("2xBSF", 2 * bsf, nlp=carrier_nlp),
            _line("4xBSF", 4 * bsf),
            _line("6xBSF", 6 * bsf),
        ],
    )
    ev_inner, _ = exclusive_evidence((inner, ball), f, {"s": RES})
    assert ("1xBPFI" not in ev_inner.exclusive_lines) == shared
