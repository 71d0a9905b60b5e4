"""One decision over the whole evidence: which fault family explains the spectra best.

Every spectrum searched (the views) gives each fault family its evidence: the lines of its
comb with their p-values (:mod:`.scoring`). Bearing fault combs overlap, so a strong fault
makes other families pass their own test on lines they share with it. The decision compares
the families two at a time on the lines that tell them apart:

1. **Detection.** A family is a candidate when it passes the family-wise false-alarm level
   in at least one of the detection views (:func:`gearsim.diagnostics.scoring
   .score_envelope_spectrum`). No candidate: ``none``. This step alone carries the verdict's
   calibrated false-alarm control; the comparison below can only choose among candidates.
2. **Evidence beyond a rival.** For candidates F and G in view v, R_v(G | F) is the log10
   family-wise p-value of G's lines that F's model does not explain at least as well
   (:func:`gearsim.diagnostics.attribution.exclusive_evidence` with F as the only
   explaining family): a line both families predict is counted for whichever predicts it
   better, and for neither when they predict it equally well (Fisher's statistic over two or
   more such lines, each trimmed at the second-strongest; one line: its own p-value). F
   explains the evidence better than G by Delta_v(F, G) = R_v(G | F) - R_v(F | G) decades:
   the log10 of the ratio of the two p-values, positive when F's own lines outweigh G's.
3. **One comparison over the views.** The views are the same signal filtered differently, so
   they are not independent and their evidence is not added; the comparison of F and G is
   the median of Delta_v over the views, which no single view decides.
4. **Naming.** The best family is the one whose smallest margin over the others is largest.
   It is named when that margin is at least -log10(false_alarm) decades (4 at 1e-4), the
   standard of proof of the detection itself: F's evidence beyond G must then reach the
   family-wise level on its own, and exceed G's evidence beyond F by as much. Otherwise the
   families explain the evidence about equally and the verdict is ``uncertain``, with both
   named as candidates.
5. **What a bearing fault is.** Rolling elements slip, so a bearing fault's impacts are not
   exactly periodic and its signal is random (cyclostationary), while phase-locked
   machine content is deterministic (Randall & Antoni 2011, Sec. 2.1 and 3.1): the named
   family must also be detected in the envelope spectrum of the signal's random part
   (discrete lines removed). A family whose table entry is not ``named_alone`` (the cage,
   whose comb is also a ball fault's cage modulation and part of the outer race's cage
   harmonics) is reported as a candidate, never named.
6. **The random part decides when the best family is periodic.** When the family that
   explains the evidence best (by the margin of step 4) is not carried by the random part,
   its comb is periodic machine content, and the question left is which bearing fault, if
   any, the random part shows: the detected families that the random part carries too are
   compared with every detected family (the periodic one among them) on the random part's
   evidence alone, by the same margin. The random part is the view that discrete/random
   separation leaves for bearing diagnostics (Randall & Antoni 2011, Sec. 3.1); its
   evidence is scored at the same family-wise level and number of tests. None such, or none
   ahead by the margin: ``uncertain``.

References
----------
R.B. Randall, J. Antoni, "Rolling element bearing diagnostics — A tutorial", Mech. Syst.
Signal Process. 25 (2011) 485-520.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from gearsim.diagnostics.attribution import ResidualEvidence, exclusive_evidence
from gearsim.diagnostics.evidence import CandidateEvidence, FamilyEvidence
from gearsim.diagnostics.families import FAMILIES, FAULT_FAMILIES
from gearsim.diagnostics.fault_frequencies import BearingFrequencies

__all__ = ["Decision", "decide", "naming_margin_decades"]


@dataclass(frozen=True)
class Decision:
    """Outcome of :func:`decide`.

    Attributes
    ----------
    verdict : str
        A family, ``uncertain`` or ``none``.
    candidates : tuple of CandidateEvidence
        Every family: detected ones first, largest margin first, then by evidence.
    comparisons : tuple of (str, str, float)
        (F, G, median Delta(F, G) [decades]) for every ordered pair of detected families.
    view_verdicts : tuple of (str, str)
        Steps 1-4 applied to each view alone (Delta_v instead of the median), for the record.
    reason : str
        One sentence saying why.
    """

    verdict: str
    candidates: tuple[CandidateEvidence, ...]
    comparisons: tuple[tuple[str, str, float], ...]
    view_verdicts: tuple[tuple[str, str], ...]
    reason: str


def naming_margin_decades(false_alarm: float) -> float:
    """Margin a family needs over every rival to be named: -log10(false_alarm) [decades].

    Parameters
    ----------
    false_alarm : float
        The verdict's family-wise false-alarm probability [-].

    Returns
    -------
    float
        The margin [decades]; 4 at the default false-alarm probability 1e-4.
    """
    return -math.log10(false_alarm)


def _evidence_beyond(c: ResidualEvidence) -> float:
    """log10 family-wise p of a family's evidence beyond its rival (step 2 of the notes).

    Two or more lines of its own: Fisher's statistic over them, each trimmed at the
    second-strongest (one line cannot carry a comb); exactly one: that line's own p-value
    times the number of tests (Fisher's trimmed figure would count a decisive line as 0, so
    a family with one line the rival cannot explain would tie with one that has none).
    """
    if len(c.exclusive_lines) == 1:
        return c.strongest_log10_p
    return c.log10_p


def _residuals(
    evidence: tuple[FamilyEvidence, ...],
    freqs: BearingFrequencies,
    res_hz: float,
    false_alarm: float,
    candidates: Sequence[str],
) -> dict[tuple[str, str], float]:
    """R(G | F) for every ordered pair of candidates in one view: {(G, F): log10 p}."""
    if not evidence:
        return {}
    name = evidence[0].spectrum
    out = {}
    for f in candidates:
        beyond = exclusive_evidence(evidence, freqs, {name: res_hz}, false_alarm, {f})
        by = {c.family: _evidence_beyond(c) for c in beyond}
        for g in candidates:
            if g != f:
                out[g, f] = by[g]
    return out


def _margins(
    candidates: Sequence[str], delta: Mapping[tuple[str, str], float]
) -> dict[str, tuple[float, str]]:
    """Each candidate's smallest margin over the others and the rival that sets it (+inf and
    no rival for a lone candidate), in the order of ``candidates``."""
    return {
        f: min(((delta[f, g], g) for g in candidates if g != f), default=(math.inf, ""))
        for f in candidates
    }


def _best(
    candidates: Sequence[str], delta: Mapping[tuple[str, str], float]
) -> tuple[str, float, str]:
    """The candidate with the largest smallest margin (the first of equals): (family,
    margin, runner-up)."""
    margins = _margins(candidates, delta)
    best = max(margins, key=lambda f: margins[f][0])
    return best, *margins[best]


def _name(
    best: str, margin: float, rival: str, needed: float, random_detected: bool | None
) -> tuple[str, str]:
    """Steps 4 and 5 of the module notes: (verdict, reason)."""
    if margin < needed:
        return "uncertain", (
            f"{best} and {rival} explain the evidence about equally: {best} is ahead by "
            f"{margin:.1f} decades, less than the {needed:.0f} needed"
        )
    if not FAULT_FAMILIES[best].named_alone:
        return "uncertain", (
            f"the {best} comb alone is also what a ball fault's cage modulation and the outer "
            "race's cage harmonics show; it does not name a fault by itself"
        )
    if random_detected is False:
        return "uncertain", (
            f"{best} is not carried by the signal's random part: its lines are periodic "
            "content, not a slipping bearing"
        )
    ahead = f"ahead of {rival} by {margin:.1f} decades" if rival else "the only family detected"
    return best, f"{best} explains the evidence best ({ahead})"


def _random_part_decision(
    periodic: str,
    detected: Sequence[str],
    random_det: Mapping[str, bool],
    residuals: Mapping[tuple[str, str], float],
    needed: float,
    reason: str,
) -> tuple[str, str]:
    """Step 6 of the module notes, when the family that explains the evidence best is
    periodic content: the decision on the random part alone (verdict, reason).

    A family detected both in a detection view and in the random part is named when its
    smallest margin over every other detected family (``periodic`` among them), on the
    random part's evidence alone (``residuals``: its R(G | F), log10), is at least
    ``needed``; otherwise, or when no such family exists, the verdict stays ``uncertain``
    with ``reason``.
    """
    bearing = [f for f in detected if random_det.get(f, False)]
    if not bearing:
        return "uncertain", reason
    delta = {
        (f, g): residuals[g, f] - residuals[f, g] for f in detected for g in detected if f != g
    }
    margins = _margins(detected, delta)
    best = max(bearing, key=lambda f: margins[f][0])
    margin, rival = margins[best]
    if margin < needed or not FAULT_FAMILIES[best].named_alone:
        return "uncertain", reason
    return best, (
        f"{periodic} explains the spectra best but is not carried by the signal's random part "
        f"(periodic content, not a slipping bearing); in the random part {best} is ahead of "
        f"{rival} by {margin:.1f} decades"
    )


def decide(
    views: Mapping[str, tuple[FamilyEvidence, ...]],
    frequencies: BearingFrequencies,
    resolution_hz: Mapping[str, float],
    false_alarm: float,
    *,
    detection_views: Sequence[str] | None = None,
    random_view: str | None = None,
) -> Decision:
    """Name the fault family that explains the evidence of every view best.

    Parameters
    ----------
    views : mapping of str to tuple of FamilyEvidence
        Each view's evidence for every family (:func:`score_envelope_spectrum`), by name.
    frequencies : BearingFrequencies
        Kinematic fault frequencies [Hz].
    resolution_hz : mapping of str to float
        Frequency resolution of each view [Hz].
    false_alarm : float
        Family-wise false-alarm probability of the detection [-].
    detection_views : sequence of str, optional
        Views whose detections make a family a candidate; default all. The false-alarm
        correction of their evidence must count every test made in them.
    random_view : str, optional
        The view of the signal's random part (one of ``views``): a family is named only when
        it is detected there. None: no such requirement (a signal that was not whitened).

    Returns
    -------
    Decision

    Notes
    -----
    See the module notes for the six steps and the reasoning behind the naming margin.
    """
    det_views = list(views) if detection_views is None else list(detection_views)
    detected = [
        f for f in FAMILIES if any(e.detected for v in det_views for e in views[v] if e.family == f)
    ]
    strongest: dict[str, tuple[float, str]] = {}
    for f in FAMILIES:
        found = [
            (max(e.combined_p, 1e-300), v) for v in det_views for e in views[v] if e.family == f
        ]
        p, v = min(found, default=(1.0, ""))
        strongest[f] = (math.log10(p), v)
    random_det = {f: False for f in FAMILIES}
    if random_view is not None:
        random_det = {e.family: bool(e.detected) for e in views[random_view]}
    per_view = {
        v: _residuals(views[v], frequencies, resolution_hz[v], false_alarm, detected) for v in views
    }
    pairs = [(f, g) for f in detected for g in detected if f != g]
    delta_v = {v: {(f, g): r[g, f] - r[f, g] for f, g in pairs} for v, r in per_view.items()}
    delta = {key: float(np.median([d[key] for d in delta_v.values()])) for key in pairs}
    needed = naming_margin_decades(false_alarm)
    if not detected:
        verdict, reason = "none", "no fault family passes the false-alarm level"
        view_verdicts = tuple((v, "none") for v in views)
    else:
        best, margin, rival = _best(detected, delta)
        required = random_det[best] if random_view is not None else None
        verdict, reason = _name(best, margin, rival, needed, required)
        periodic = required is False and margin >= needed and FAULT_FAMILIES[best].named_alone
        if random_view is not None and periodic:
            verdict, reason = _random_part_decision(
                best, detected, random_det, per_view[random_view], needed, reason
            )
        # Each view alone, by steps 1-4 (the random-part requirement is the record's).
        view_verdicts = tuple(
            (v, _name(*_best(detected, delta_v[v]), needed, None)[0]) for v in views
        )
    mg = _margins(detected, delta)
    cands = [
        CandidateEvidence(
            f,
            f in detected,
            float(strongest[f][0]),
            strongest[f][1],
            float(mg[f][0]) if f in mg else float("nan"),
            mg[f][1] if f in mg else "",
            random_det.get(f, False),
        )
        for f in FAMILIES
    ]
    cands.sort(key=lambda c: (not c.detected, -(c.margin_decades if c.detected else 0), c.log10_p))
    comparisons = tuple((f, g, delta[f, g]) for f, g in pairs)
    return Decision(verdict, tuple(cands), comparisons, view_verdicts, reason)
