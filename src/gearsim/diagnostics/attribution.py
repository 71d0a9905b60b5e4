"""Attribution of spectral lines between fault families: the evidence a family has beyond another.

Bearing fault combs overlap. Every outer-race comb k BPFO is the cage comb k Z FTF; on the
SKF 6205, 3 BSF (7.07 x shaft) lies 1.4 % from 2 BPFO (7.17) and 2 BPFI (10.83) 0.7 % from
3 BPFO (10.75); on the SKF 6203, 2 BSF (3.99) lies 1 % from BPFI - shaft (3.95). Within the
+-2 % slip window a strong fault therefore makes the other families pass their own test too.
Two families are told apart only by the lines that one explains and the other does not:
each detected family's evidence is recomputed on its *exclusive* lines. Because the match
windows of dense models (the outer race's cage comb n FTF, the ball's k BSF + m FTF) cover
most of the spectrum, "within some family's window" does not decide where a line belongs;
each found line is attributed by distance instead: it is its own family's only when it lies
on that family's comb (within one line tolerance of the line it was searched as, at the
fundamental refitted from the family's own significant harmonics) and every other family's
nearest model line is either outside the tolerance or farther than it by more than the
quantisation of a peak's position (half a bin). A model line that is an amplitude-modulation
sideband (the inner race's shaft sidebands, the ball's cage sidebands) explains a found line
only when that line is not more than 3 dB above the sideband's carrier as found: a
modulation a(t) >= 0 cannot make a sideband stronger than its carrier.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from gearsim.diagnostics.families import family as family_of
from gearsim.diagnostics.fault_frequencies import BearingFrequencies
from gearsim.diagnostics.significance import (
    single_line_log10,
    trimmed_fisher_log10,
)

__all__ = ["ResidualEvidence", "exclusive_evidence", "model_lines_hz", "refit_fundamental_hz"]

# A line of family A is explained by a line of family B within this many bins of B's model
# line (the search window of one line: +-2 bins, plus half a bin of fit error) [bins].
_EXPLAIN_BINS = 2.5
# ... and within this fraction of the line frequency (the fundamental is fitted to 0.1 %).
_EXPLAIN_REL = 2e-3
# A found line is clearly nearer one family's prediction than another's only when the two
# distances differ by more than the sum of their errors: each carries the error of the peak's
# position (the largest bin of a line lies within half a bin of it) and of that family's
# fitted fundamental (0.1 % of the line) [bins, -].
_TIE_BINS = 1.0
_TIE_REL = 2e-3
# An amplitude modulation a(t) >= 0 cannot give a sideband stronger than its carrier (|A_m|
# <= A_0 for the Fourier coefficients of a non-negative function); 3 dB covers the scatter
# of the two estimates. A "sideband" stronger than that is another line and is not counted.
_SIDEBAND_EXCESS_DB = 3.0


@dataclass(frozen=True)
class ResidualEvidence:
    """Evidence of one family on the lines that the explaining families do not explain.

    Attributes
    ----------
    family : str
        Fault family.
    detected : bool
        The family passed its own test on all its lines.
    log10_p : float
        log10 of the family-wise p-value of its exclusive lines (Fisher's statistic over the
        exclusive lines, each line's -ln p trimmed at the family's second-strongest exclusive
        line, Bonferroni over every test of the verdict); not capped, so strong evidence
        stays comparable (-40 is stronger than -20) [-].
    n_exclusive_harmonics, n_exclusive_sidebands : int
        Significant primary harmonics and sidebands among the exclusive lines [-].
    stands_alone : bool
        Its exclusive lines alone pass the verdict's rule (family-wise p <= false alarm and
        two significant primary harmonics, or one and two sidebands for inner and ball).
    explained_by : tuple of str
        Families whose model explains at least one of its significant lines.
    exclusive_lines : tuple of str
        Labels of its significant exclusive lines.
    strongest_log10_p : float
        log10 of the p-value of its strongest exclusive line, times the verdict's number of
        tests (at most 0): the evidence of a family left with a single exclusive line, which
        Fisher's figures above (two lines at least) count as 0 [-].
    """

    family: str
    detected: bool
    log10_p: float
    n_exclusive_harmonics: int
    n_exclusive_sidebands: int
    stands_alone: bool
    explained_by: tuple[str, ...]
    exclusive_lines: tuple[str, ...]
    strongest_log10_p: float = 0.0

    def __repr__(self) -> str:
        return (
            f"ResidualEvidence({self.family}: log10 p {self.log10_p:.1f} on "
            f"{len(self.exclusive_lines)} exclusive lines, stands alone {self.stands_alone})"
        )


def model_lines_hz(
    family: str, fitted_hz: float, freqs: BearingFrequencies, top_hz: float
) -> np.ndarray:
    """Every line a family's fault puts into the envelope spectrum up to ``top_hz`` [Hz].

    outer: n FTF for every n (k BPFO = k Z FTF, and the cage harmonics between them that
    unequal balls add); inner: k BPFI + m shaft, |m| <= 3 (load-zone modulation); ball: k BSF + m
    FTF, |m| <= 3 (the ball enters and leaves the load zone once per cage revolution: like the
    inner race's load-zone modulation at the shaft rate, that modulation is periodic but not
    sinusoidal, so its harmonics up to the third are there too, see
    :data:`gearsim.diagnostics.families.LOAD_ZONE_HARMONICS`; odd k for unequal impacts on the
    two races), k >= 0 (k = 0: the modulation itself, FTF, 2 FTF and 3 FTF); cage: k FTF,
    k = 1..4 (its searched comb: the higher cage harmonics k Z FTF are the BPFO comb and
    belong to the outer race).

    Parameters
    ----------
    family : str
        ``outer``, ``inner``, ``ball`` or ``cage`` (any other name is taken as ``cage``).
    fitted_hz : float
        The family's fundamental at which the lines are placed (BPFO, BPFI, BSF or FTF, as
        fitted to the spectrum) [Hz]; not > 0 gives no lines.
    freqs : BearingFrequencies
        Nominal fault frequencies: the number of balls (BPFO / FTF) for the outer race, the
        shaft rate for the inner race's sidebands and FTF / BSF for the ball's.
    top_hz : float
        Highest frequency of the searched spectrum [Hz]; lines up to 1.05 ``top_hz`` are
        kept.

    Returns
    -------
    numpy.ndarray, shape (L,)
        Model line frequencies, all > 0 and <= 1.05 ``top_hz`` [Hz], unsorted and possibly
        repeated; empty when ``fitted_hz`` is not > 0.
    """
    return _model_lines(family, fitted_hz, freqs, top_hz)[0]


def _model_lines(
    family: str, fitted_hz: float, freqs: BearingFrequencies, top_hz: float
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`model_lines_hz`, with the harmonic order k of each line's carrier [-].

    The carrier order is k for an amplitude-modulation sideband k f0 + m offset, m != 0, of
    the inner race (shaft) or the ball (cage), whose amplitude the modulation bounds by its
    carrier's; 0 for a line bounded by no carrier (see
    :meth:`gearsim.diagnostics.families.FaultFamily.model_lines_hz`).
    """
    return family_of(family).model_lines_hz(fitted_hz, freqs, top_hz)


def _carrier_bound_db(fam, carrier: np.ndarray) -> np.ndarray:
    """Prominence [dB] that bounds each model line of ``fam``: its carrier's, as found.

    +inf for lines without a carrier (order 0); NaN where the carrier was not measured
    (beyond the harmonics searched, or on a shaft harmonic): such a line is not bounded.
    """
    found = {e.order: e.prominence_db for e in fam.harmonics}
    return np.array([math.inf if k == 0 else found.get(int(k), math.nan) for k in carrier])


def _tolerance_hz(f_hz: float, res_hz: float) -> float:
    """Distance within which a found line lies on a predicted one [Hz] (same for every family)."""
    return _EXPLAIN_BINS * res_hz + _EXPLAIN_REL * f_hz


def _explains(
    f_hz: float, prominence_db: float, lines_hz: np.ndarray, bound_db: np.ndarray, reach_hz: float
) -> bool:
    """A model line within ``reach_hz`` of the found line that could be that strong.

    An amplitude-modulation sideband cannot be more than ``_SIDEBAND_EXCESS_DB`` above its
    carrier (|A_m| <= A_0 for a modulation a(t) >= 0): a model sideband whose carrier was
    found weaker than that does not explain the line.
    """
    near = np.abs(lines_hz - f_hz) <= reach_hz
    weak = np.isfinite(bound_db) & (prominence_db > bound_db + _SIDEBAND_EXCESS_DB)
    return bool(np.any(near & ~weak))


def refit_fundamental_hz(fam) -> float:
    """Fundamental of a family from where its own significant primary harmonics were found [Hz].

    A real comb has the same relative slip on all its harmonics, so each significant primary
    harmonic k f0 found at f_k estimates f0 = f_k / k; the median of those estimates (at
    least two, else the slip fit's ``fitted_hz``) is robust to one line of another comb that
    a wide slip window picked up.

    Parameters
    ----------
    fam : FamilyEvidence
        One family's evidence in one spectrum; its primary harmonics that are significant and
        not shaft harmonics are used.

    Returns
    -------
    float
        The refitted fundamental [Hz]: the median of ``found_hz / k`` over those harmonics,
        or ``fam.fitted_hz`` when fewer than two are significant.
    """
    est = [
        e.found_hz / e.order
        for e in fam.harmonics
        if e.role == "harmonic" and e.significant and not e.shaft_harmonic
    ]
    return float(np.median(est)) if len(est) >= 2 else float(fam.fitted_hz)


def _predicted_hz(family: str, e, f0_hz: float, freqs: BearingFrequencies) -> float:
    """Where the line ``e`` (a :class:`LineEvidence`) of ``family`` lies at ``f0_hz`` [Hz]."""
    return family_of(family).predicted_hz(e.order, e.sideband_order, f0_hz, freqs)


def _comb_shown(fam, f0_hz: float, freqs: BearingFrequencies, res_hz: float) -> bool:
    """The family's own comb is there: its support rule holds on lines that lie on its comb.

    A line counts when it is significant, not a shaft harmonic, and within one tolerance of
    where it belongs at the refitted fundamental ``f0_hz``. A family whose slip fit found
    significant lines only off its own comb (lines of another fault that its wide search
    windows reached) has not shown its fault, and its model explains nothing for the others.
    """

    def on(e) -> bool:
        if not e.significant or e.shaft_harmonic:
            return False
        d = abs(e.found_hz - _predicted_hz(fam.family, e, f0_hz, freqs))
        return d <= _tolerance_hz(e.found_hz, res_hz)

    n_h = sum(on(e) for e in fam.harmonics if e.role == "harmonic")
    n_s = sum(on(e) for e in fam.sidebands)
    return family_of(fam.family).support(n_h, n_s)


def exclusive_evidence(
    families: tuple,
    freqs: BearingFrequencies,
    res_by_spectrum: dict[str, float],
    false_alarm: float = 1e-4,
    explainers: set[str] | None = None,
) -> tuple[ResidualEvidence, ...]:
    """Evidence of every family on its exclusive lines (see the module notes).

    Parameters
    ----------
    families : tuple of FamilyEvidence
        The verdict's per-family evidence.
    freqs : BearingFrequencies
        Kinematic frequencies [Hz].
    res_by_spectrum : dict
        Resolution of each spectrum by name [Hz].
    false_alarm : float
        Family-wise false-alarm probability of the verdict [-].
    explainers : set of str, optional
        Families whose models explain lines; default every detected family.

    Returns
    -------
    tuple of ResidualEvidence
        Same order as ``families``.

    Notes
    -----
    For family A, a line counts when it is not a shaft harmonic, is not explained by the
    model lines of any other *detected* family B (:func:`model_lines_hz` at B's fitted
    fundamental, within 2.5 bins + 0.2 %; a model line that is an amplitude-modulation
    sideband of B explains it only when the line is at most 3 dB above that sideband's
    carrier as B found it), and, for a sideband, is not stronger than its carrier by more
    than 3 dB. The lines left are combined by Fisher's method
    (``scipy.stats.chi2.logsf``, so nothing underflows or saturates); each line's -ln p is
    trimmed at the second-largest among them, so that one strong line cannot carry a family
    on its own. The p-value is then multiplied by the verdict's number of tests.
    """
    f0 = {f.family: refit_fundamental_hz(f) for f in families}
    detected = {
        f.family: f
        for f in families
        if f.detected
        and (explainers is None or f.family in explainers)
        and _comb_shown(f, f0[f.family], freqs, res_by_spectrum.get(f.spectrum, 1.0))
    }
    out = []
    for fam in families:
        res = res_by_spectrum.get(fam.spectrum, 1.0)
        top = max([e.found_hz for e in fam.harmonics + fam.sidebands] + [0.0])
        others = {}
        for g in detected.values():
            if g.family != fam.family:
                lines, carrier = _model_lines(g.family, f0[g.family], freqs, top)
                others[g.family] = (lines, _carrier_bound_db(g, carrier))
        carrier_db = {e.order: e.prominence_db for e in fam.harmonics}
        nlps: list[float] = []
        sig_labels: list[str] = []
        by: set[str] = set()
        seen: dict[int, float] = {}  # found bin -> distance of the label that keeps it
        kept: list[tuple[Any, float, float]] = []  # (line, distance to own comb, tolerance)
        for e in fam.harmonics + fam.sidebands:
            if e.shaft_harmonic or not np.isfinite(e.prominence_db):
                continue
            if e.role == "sideband":
                carrier = carrier_db.get(e.order, math.nan)
                if np.isfinite(carrier) and e.prominence_db > carrier + _SIDEBAND_EXCESS_DB:
                    continue
            tol = _tolerance_hz(e.found_hz, res)
            d_own = abs(e.found_hz - _predicted_hz(fam.family, e, f0[fam.family], freqs))
            if d_own > tol:  # not on the family's own comb (a line of something else)
                continue
            # One spectral line is one piece of evidence: when two labels of a family found
            # the same bin (a sideband window reaching its carrier), the nearer one keeps it.
            b = round(e.found_hz / res)
            if b in seen and seen[b] <= d_own:
                continue
            seen[b] = d_own
            kept = [x for x in kept if round(x[0].found_hz / res) != b]
            kept.append((e, d_own, tol))
        for e, d_own, tol in kept:
            reach = min(tol, d_own + _TIE_BINS * res + _TIE_REL * e.found_hz)
            hit = [
                n
                for n, (lines, bound_db) in others.items()
                if _explains(e.found_hz, e.prominence_db, lines, bound_db, reach)
            ]
            if hit:
                if e.significant:
                    by.update(hit)
                continue
            nlps.append(e.neg_log_p)
            if e.significant:
                sig_labels.append(e.label)
        n_h = sum(
            1
            for e in fam.harmonics
            if e.label in sig_labels and e.role == "harmonic"
        )  # fmt: skip
        n_s = sum(1 for e in fam.sidebands if e.label in sig_labels)
        log10_p = trimmed_fisher_log10(nlps, fam.n_tests)
        strongest = single_line_log10(max(nlps, default=0.0), fam.n_tests)
        support = family_of(fam.family).support(n_h, n_s)
        stands = bool(fam.detected and support and log10_p <= math.log10(false_alarm))
        out.append(
            ResidualEvidence(
                fam.family,
                bool(fam.detected),
                float(log10_p),
                int(n_h),
                int(n_s),
                stands,
                tuple(sorted(by)),
                tuple(sig_labels),
                float(strongest),
            )
        )
    return tuple(out)
