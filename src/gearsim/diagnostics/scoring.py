"""Scoring of fault families in one squared envelope spectrum.

Each SES bin gets its power over a local floor and the exact tail probability of that ratio for
noise (:mod:`.significance`); shaft harmonics own their bins; every line of a family
(:mod:`.families`) is searched in every slip cell of +-2 %, and a family's lines are combined
by Fisher's method for each of its line sets.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gearsim.diagnostics.envelope import EnvelopeSpectrum
from gearsim.diagnostics.evidence import FamilyEvidence, LineEvidence
from gearsim.diagnostics.families import FAMILIES, FAULT_FAMILIES, ROLE_NAMES
from gearsim.diagnostics.fault_frequencies import BearingFrequencies
from gearsim.diagnostics.significance import (
    HALF_WINDOW_BINS,
    fisher_p_rows,
    log_line_tail,
    significance_threshold_db,
)

__all__ = ["count_tests", "lines_top_hz", "prepare", "score_envelope_spectrum", "search_top_hz"]

SLIP = 0.02  # harmonics searched within +-2 % (rolling elements slip by 1-2 %)
# Shaft harmonics: located within +-0.5 % of the nominal speed (speed uncertainty); their own
# bins are the Hann main lobe (+-1.5 bins of the line) and the monotone skirt above the floor.
_SPEED_UNCERTAINTY = 0.005
_MAIN_LOBE_BINS = 1.5
_FLOOR_MIN_BINS = 151  # noise floor: median of at least this many bins (and one shaft period)
# Adjacent bins of a Hann-windowed periodogram have power correlation (2/3)^2 and (1/6)^2 at
# lags 1 and 2; a median of n of them scatters like one of n / (1 + 2 (4/9 + 1/36)) free bins.
_HANN_VARIANCE_INFLATION = 1.0 + 2.0 * ((2.0 / 3.0) ** 2 + (1.0 / 6.0) ** 2)
_LINE_CAP_P = 1e-5  # one line contributes at most -ln(1e-5) to a family's combined statistic


@dataclass(frozen=True)
class _Line:
    """A line of a family placed at the kinematic frequencies (see :class:`LineSpec`)."""

    label: str
    order: int  # multiple of the (slipped) fundamental
    offset_hz: float  # sideband offset (slips with the fundamental for the cage, not the shaft)
    offset_slips: bool
    role: str  # "h" primary harmonic, "s" sideband, "o" optional (odd BSF multiples)
    sideband_order: int


def family_lines(fam: str, freqs: BearingFrequencies) -> tuple[float, str, list[_Line]]:
    """family -> (kinematic fundamental [Hz], its symbol, every line searched)."""
    spec = FAULT_FAMILIES[fam]
    mod = spec.nominal_modulation_hz(freqs)
    lines = [
        _Line(
            ln.label,
            ln.order,
            (ln.sideband_order * mod) if ln.sideband_order else 0.0,
            spec.modulation_slips if ln.sideband_order else False,
            ln.role,
            ln.sideband_order,
        )
        for ln in spec.lines()
    ]
    return spec.fundamental_hz(freqs), spec.symbol, lines


def _noise_floor(
    power: NDArray[np.float64], valid: NDArray[np.bool_], width_bins: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Running median of the ``valid`` bins of ``power`` over ``width_bins`` valid bins.

    Returns the floor at every bin and the number of bins each median was taken over (block
    medians every quarter window, interpolated; truncated, not mirrored, at the ends). The
    medians are those of ``scipy.ndimage.median_filter`` over 2 (w // 2) + 1 valid bins;
    the windows cut by the ends of the spectrum take the median of what is left.
    """
    from scipy.ndimage import median_filter

    n = power.size
    pos = np.flatnonzero(valid)
    if pos.size < 8:
        pos = np.arange(n)
    v = power[pos]
    step = max(width_bins // 4, 1)
    half = width_bins // 2
    centres = np.arange(0, v.size, step)
    lo = np.maximum(centres - half, 0)
    hi = np.minimum(centres + half + 1, v.size)
    counts = (hi - lo).astype(float)
    meds = median_filter(v, size=2 * half + 1, mode="nearest")[centres]
    for i in np.flatnonzero(counts < 2 * half + 1):  # truncated at the ends
        meds[i] = np.median(v[lo[i] : hi[i]])
    at = pos[centres].astype(float)
    floor = np.interp(np.arange(n), at, meds)
    count = np.interp(np.arange(n), at, counts)
    return np.maximum(floor, np.finfo(float).tiny), count


@dataclass(frozen=True)
class _Prepared:
    ratio: NDArray[np.float64]  # per bin: P / floor, -inf where excluded (shaft, DC)
    logq: NDArray[np.float64]  # per bin: log tail probability of that ratio (0 where excluded)
    shaft_region: NDArray[np.bool_]  # bins that belong to a shaft harmonic
    n_floor: float  # typical effective floor size [-]
    res_hz: float
    top_hz: float


def _shaft_region(ratio: NDArray[np.float64], shaft_hz: float, res: float) -> NDArray[np.bool_]:
    """Bins that belong to shaft harmonics: main lobe around each line plus its skirt."""
    n = ratio.size
    region = np.zeros(n, dtype=bool)
    region[:3] = True  # DC and its leakage
    for m in range(1, int((n - 1) * res / shaft_hz) + 2):
        pos = m * shaft_hz / res
        search = max(1.0, _SPEED_UNCERTAINTY * pos)
        lo, hi = max(math.ceil(pos - search), 0), min(math.floor(pos + search), n - 1)
        if lo > hi:
            continue
        k = lo + int(np.argmax(ratio[lo : hi + 1]))
        centre = float(k) if ratio[k] >= 10.0 else pos  # a visible line: its real position
        a = max(math.ceil(centre - _MAIN_LOBE_BINS), 0)
        b = min(math.floor(centre + _MAIN_LOBE_BINS), n - 1)
        if a > b:
            continue
        region[a : b + 1] = True
        # Skirt: bins falling monotonically away from the line while above the floor
        # (leakage and speed jitter of a strong harmonic).
        j = b
        while j + 1 < n and ratio[j + 1] < ratio[j] and ratio[j + 1] > 2.0:
            j += 1
            region[j] = True
        j = a
        while j - 1 >= 0 and ratio[j - 1] < ratio[j] and ratio[j - 1] > 2.0:
            j -= 1
            region[j] = True
    return region


def prepare(ses: EnvelopeSpectrum, shaft_hz: float, top_hz: float) -> _Prepared:
    res = ses.resolution_hz
    top = min(top_hz, ses.frequencies_hz[-1])
    width = max(_FLOOR_MIN_BINS, round(shaft_hz / res))
    n_all = ses.magnitude.size
    n = min(int(top * (1 + SLIP) / res) + 4 * HALF_WINDOW_BINS + 4 + width // 2, n_all)
    power = ses.magnitude[:n] ** 2
    # First pass: floor without the nominal shaft-harmonic main lobes; then the real regions.
    core = np.zeros(n, dtype=bool)
    core[:3] = True
    for m in range(1, int((n - 1) * res / shaft_hz) + 2):
        pos = m * shaft_hz / res
        core[
            max(math.ceil(pos - _MAIN_LOBE_BINS), 0) : max(math.floor(pos + _MAIN_LOBE_BINS) + 1, 0)
        ] = True
    floor, _ = _noise_floor(power, ~core, width)
    region = _shaft_region(power / floor, shaft_hz, res)
    floor, count = _noise_floor(power, ~region, width)
    n_eff = count / _HANN_VARIANCE_INFLATION
    ratio = power / floor
    logq = log_line_tail(ratio, n_eff)
    ratio = np.where(region, -np.inf, ratio)
    logq = np.where(region, 0.0, logq)
    return _Prepared(ratio, logq, region, float(np.median(n_eff)), res, top)


def _n_cells(f_top_hz: float, res: float) -> int:
    """Slip cells: each moves the top line by at most one tolerance window (2w + 1 bins)."""
    return max(1, math.ceil(2 * SLIP * f_top_hz / res / (2 * HALF_WINDOW_BINS + 1)))


def _family_plan(
    fam: str, freqs: BearingFrequencies, top_hz: float
) -> tuple[float, str, list[_Line]]:
    f0, label, lines = family_lines(fam, freqs)
    keep = [ln for ln in lines if (ln.order * f0 + abs(ln.offset_hz)) * (1 + SLIP) <= top_hz]
    return f0, label, keep


def count_tests(frequencies: BearingFrequencies, res_hz: float, top_hz: float) -> int:
    """Tests one spectrum stands for: families x slip cells x line sets [-].

    A family with fewer than two primary harmonics below ``top_hz`` is not searched and
    counts nothing. Each slip cell moves the family's top line by at most one tolerance
    window (5 bins) over the +-2 % slip range.

    Parameters
    ----------
    frequencies : BearingFrequencies
        Fault frequencies at the speed used [Hz].
    res_hz : float
        Frequency resolution of the envelope spectrum [Hz].
    top_hz : float
        Highest cyclic frequency searched in the spectrum [Hz].

    Returns
    -------
    int
        Number of tests, at least 1 [-]: the Bonferroni factor of the family-wise
        false-alarm rate for this spectrum.
    """
    total = 0
    for fam in FAMILIES:
        f0, _, lines = _family_plan(fam, frequencies, top_hz)
        if sum(ln.role == "h" for ln in lines) < 2:
            continue
        f_top = max(ln.order * f0 + abs(ln.offset_hz) for ln in lines)
        total += _n_cells(f_top, res_hz) * len(FAULT_FAMILIES[fam].line_sets)
    return max(total, 1)


def lines_top_hz(frequencies: BearingFrequencies) -> float:
    """Highest cyclic frequency any family is searched at [Hz]."""
    top = 0.0
    for fam in FAMILIES:
        f0, _, lines = family_lines(fam, frequencies)
        top = max(top, max(ln.order * f0 + abs(ln.offset_hz) for ln in lines) * (1 + SLIP))
    return top


def search_top_hz(ses: EnvelopeSpectrum, frequencies: BearingFrequencies) -> float:
    top = lines_top_hz(frequencies)
    band_width = ses.band_hz[1] - ses.band_hz[0]
    if np.isfinite(band_width):
        top = min(top, band_width)
    return min(top, float(ses.frequencies_hz[-1]))


def score_envelope_spectrum(
    ses: EnvelopeSpectrum,
    frequencies: BearingFrequencies,
    threshold_db: float | None = None,
    *,
    name: str = "ses",
    false_alarm: float = 1e-4,
    n_tests: int | None = None,
) -> tuple[FamilyEvidence, ...]:
    """Score every fault family in one squared envelope spectrum.

    Parameters
    ----------
    ses : EnvelopeSpectrum
        Envelope spectrum to search.
    frequencies : BearingFrequencies
        Kinematic fault frequencies [Hz].
    threshold_db : float, optional
        Prominence at which a line is marked significant [dB]; default the support threshold
        (p = 0.01 for a five-bin search) of this spectrum's noise floor.
    name : str
        Label of the spectrum, recorded in the evidence.
    false_alarm : float
        Family-wise false-alarm probability over all ``n_tests`` tests [-].
    n_tests : int, optional
        Number of tests to correct for (all spectra searched); default this spectrum's own.

    Returns
    -------
    tuple of FamilyEvidence
        In the order of ``FAMILIES``.

    Notes
    -----
    Each SES bin gets its power over a local floor (median of at least 151 bins and one shaft
    period, shaft-harmonic bins left out) and the exact tail probability of that ratio for
    noise (:func:`line_tail_probability`). Shaft harmonics own their main lobe (+-1.5 bins of
    the line, located within +-0.5 % of the nominal speed) and the skirt falling from it; a
    candidate line whose expected frequency falls there cannot be told from the harmonic and
    is not counted, any other candidate is searched in its window without those bins.

    The slip range +-2 % is cut into cells that each move the top line by at most five bins;
    in a cell every line is the largest bin of the union of its windows, its p-value the union
    bound over those bins. A family's lines are combined by Fisher's method, each line capped
    at p = 1e-5 (so one strong foreign line cannot make a family), for each of its line sets:
    harmonics; with sidebands (inner: +-1x shaft, ball: +-FTF); for the ball also with the odd
    BSF multiples. The primary harmonics of the ball are the multiples of 2xBSF. The lines
    reported are those of the cell where the family's comb is strongest among the cells
    that pass (:func:`_comb_cell`: trimmed, uncapped Fisher statistic of its primary
    harmonics). The family is detected when min p x n_tests <= false_alarm and it has two
    significant primary harmonics, or (inner, ball) one and two significant sidebands, in the
    reported cell.
    """
    top = search_top_hz(ses, frequencies)
    prep = prepare(ses, frequencies.shaft_hz, top)
    if threshold_db is None:
        threshold_db = significance_threshold_db(prep.n_floor)
    if n_tests is None:
        n_tests = count_tests(frequencies, prep.res_hz, top)
    return score_prepared(prep, frequencies, threshold_db, name, false_alarm, n_tests)


def _cell_lines(
    prep: _Prepared, lines: list[_Line], f0: float, edges: NDArray[np.float64], res: float
) -> tuple[NDArray[np.float64], NDArray[np.intp], NDArray[np.float64], NDArray[np.bool_]]:
    """Every line of a family in every slip cell: the strongest bin of its window.

    Cell c scales the fundamental by [edges[c], edges[c + 1]]; a line's window runs from
    where it lies at the cell's lower edge to where it lies at the upper one, widened by
    ``HALF_WINDOW_BINS``. Returns, per (cell, line): the power ratio of the strongest bin
    (NaN where the line falls on a shaft harmonic, beyond the spectrum or on no usable
    bin), that bin, its -ln p with the union bound over the window's usable bins (0 where
    the ratio is NaN), and whether the line's centre falls on a shaft harmonic's bins.
    """
    nbin = prep.ratio.size
    mult = np.array([ln.order for ln in lines])
    offset = np.array([ln.offset_hz for ln in lines])
    slips = np.array([ln.offset_slips for ln in lines])
    s_a, s_b = edges[:-1, None], edges[1:, None]
    fa = mult * f0 * s_a + offset * np.where(slips, s_a, 1.0)
    fb = mult * f0 * s_b + offset * np.where(slips, s_b, 1.0)
    k_mid = np.rint(0.5 * (fa + fb) / res).astype(np.intp)  # half to even, as round()
    beyond = k_mid >= nbin
    on_shaft = beyond | prep.shaft_region[np.minimum(k_mid, nbin - 1)]
    lo = np.maximum(np.floor(np.minimum(fa, fb) / res).astype(np.intp) - HALF_WINDOW_BINS, 0)
    hi = np.minimum(np.ceil(np.maximum(fa, fb) / res).astype(np.intp) + HALF_WINDOW_BINS, nbin - 1)
    # Each window as a row of bins, padded with excluded (-inf) bins past its end: the first
    # largest bin of a row is the first largest of the window.
    width = int((hi - lo).max(initial=0)) + 1
    idx = lo[..., None] + np.arange(width)
    inside = idx <= hi[..., None]
    seg = np.where(inside, prep.ratio[np.minimum(idx, nbin - 1)], -np.inf)
    usable = np.isfinite(seg).sum(axis=-1)
    # Inside the spectrum wherever the window holds a usable bin (j <= hi <= nbin - 1).
    j = np.minimum(lo + np.argmax(seg, axis=-1), nbin - 1)
    # log(m) of the union bound, from math.log, as a table of the window sizes.
    log_m = np.array([math.log(m) if m else 0.0 for m in range(width + 1)])
    x = -(log_m[usable] + prep.logq[j])
    nlp = np.where(x < 0.0, 0.0, x)  # max(x, 0.0) (uncapped)
    searched = ~on_shaft & (usable > 0)
    ratio = np.where(searched, prep.ratio[j], np.nan)
    return (
        ratio,
        np.where(searched, j, k_mid),
        np.where(searched, nlp, 0.0),
        np.where(on_shaft, ~beyond, ~searched),
    )


def _comb_cell(p_cell: NDArray[np.float64], nlp_h: NDArray[np.float64], level: float) -> int:
    """The slip cell whose lines a family reports: where its comb is strongest.

    Among the cells that pass the detection level (``p_cell <= level``), the one whose
    primary harmonics have the largest Fisher statistic with each line's -ln p (uncapped)
    trimmed at the second-largest of the cell, so that one strong line cannot carry it: the
    figure the comparison of the families reads (:func:`gearsim.diagnostics.significance
    .trimmed_fisher_log10`). No passing cell: the cell of smallest p.

    Parameters
    ----------
    p_cell : numpy.ndarray, shape (C,)
        Smallest combined p-value (capped lines) of each cell over the family's line sets [-].
    nlp_h : numpy.ndarray, shape (C, H)
        -ln p of each primary harmonic in each cell, uncapped (0 where it was not searched)
        [-].
    level : float
        Per-test detection level, false alarm / number of tests [-].

    Returns
    -------
    int
        Index of the cell.

    Notes
    -----
    The capped statistic is the detection test: each line is capped at p = 1e-5, so that one
    strong foreign line cannot make a family, and it is what the false-alarm control rests on.
    It is not a good estimate of *where* the comb is: every line of a strong comb sits at the
    cap, so a cell with five moderate lines (some of them the skirts or neighbours of the
    comb's lines) beats the cell holding four of the comb's lines at 50 dB with its fifth
    harmonic absent (measured on CWRU OR007@6_1, kurtogram band: capped p 7e-18 at +0.64 %
    slip, -ln p of 1...5 x BPFO 536, 16, 6, 87, 76, against 7e-16 at +0.18 %, 536, 540, 548,
    540 and 1). The attribution refits
    the family's fundamental from the lines reported and assigns shared lines by distance to
    it, so it needs the lines of the comb itself. Which cell is reported does not change the
    family's p-value (the minimum over all cells) or the false-alarm control; the support
    rule is read on the reported cell's lines.
    """
    passing = np.flatnonzero(p_cell <= level)
    if passing.size == 0 or nlp_h.shape[1] < 2:
        return int(np.argmin(p_cell))
    nl = nlp_h[passing]
    trim = np.sort(nl, axis=1)[:, -2]
    stat = np.minimum(nl, trim[:, None]).sum(axis=1)
    return int(passing[int(np.argmax(stat))])


def score_prepared(
    prep: _Prepared,
    frequencies: BearingFrequencies,
    threshold_db: float,
    name: str,
    false_alarm: float,
    n_tests: int,
) -> tuple[FamilyEvidence, ...]:
    level = false_alarm / max(n_tests, 1)
    res = prep.res_hz
    nbin = prep.ratio.size
    cap = -math.log(_LINE_CAP_P)
    out = []
    for fam in FAMILIES:
        f0, _, lines = _family_plan(fam, frequencies, prep.top_hz)
        if sum(ln.role == "h" for ln in lines) < 2:
            out.append(
                FamilyEvidence(fam, f0, f0, (), (), 0, 0, 0.0, False, name, 1.0, int(n_tests))
            )
            continue
        f_top = max(ln.order * f0 + abs(ln.offset_hz) for ln in lines)
        n_cells = _n_cells(f_top, res)
        edges = np.linspace(1 - SLIP, 1 + SLIP, n_cells + 1)
        ratio_j, bin_j, nlp_j, shaft_j = _cell_lines(prep, lines, f0, edges, res)
        # Fisher's method for every cell and line set at once (one call per line count): a
        # line set's row of a cell holds its lines' capped -ln p, in line order, where a line
        # was searched (finite ratio).
        finite = np.isfinite(ratio_j)
        capped = np.where(cap < nlp_j, cap, nlp_j)
        roles = np.array([ln.role for ln in lines])
        p_cell = np.ones(n_cells)
        for role_set in FAULT_FAMILIES[fam].line_sets:
            mask = finite & np.isin(roles, role_set)[None, :]
            counts = mask.sum(axis=1)
            for k in np.unique(counts):
                cells = np.flatnonzero(counts == k)
                rows = capped[cells][mask[cells]].reshape(cells.size, int(k))
                np.minimum.at(p_cell, cells, fisher_p_rows(rows))
        p_min = float(p_cell.min())
        c = _comb_cell(p_cell, nlp_j[:, roles == "h"], level)
        vals = [
            (float(ratio_j[c, i]), int(bin_j[c, i]), float(nlp_j[c, i]), bool(shaft_j[c, i]))
            for i in range(len(lines))
        ]
        # Fundamental: the scale inside the best cell that puts the primary harmonics on the
        # strongest bins (for the record; the test above used the whole cell).
        scales = np.linspace(edges[c], edges[c + 1], 9)
        hs = np.array([ln.order for ln in lines if ln.role == "h"])
        idx = np.clip(np.rint(np.outer(scales, hs) * f0 / res).astype(int), 0, nbin - 1)
        r = prep.ratio[idx]
        comb = np.where(np.isfinite(r), np.log(np.maximum(r, 1e-12)), 0.0).sum(axis=1)
        s = float(scales[int(np.argmax(comb))])
        harm: list[LineEvidence] = []
        side: list[LineEvidence] = []
        for (ratio, j, nlp, shaft_line), ln in zip(vals, lines, strict=True):
            exp_hz = ln.order * f0 * s + ln.offset_hz * (s if ln.offset_slips else 1.0)
            if np.isfinite(ratio):
                prom = 10.0 * math.log10(max(ratio, 1e-12))
                found = j * res
            else:
                prom, found = float("nan"), exp_hz
            sig = bool(np.isfinite(prom) and prom >= threshold_db and not shaft_line)
            ev = LineEvidence(
                ln.label,
                float(exp_hz),
                float(found),
                prom,
                sig,
                shaft_line,
                float(math.exp(-nlp)) if np.isfinite(ratio) else 1.0,
                ROLE_NAMES[ln.role],
                float(nlp) if np.isfinite(ratio) else 0.0,
                ln.order,
                ln.sideband_order,
            )
            (side if ln.role == "s" else harm).append(ev)
        primary = [
            e
            for e, ln in zip(harm, [x for x in lines if x.role != "s"], strict=True)
            if ln.role == "h"
        ]
        n_h = sum(e.significant for e in primary)
        n_s = sum(e.significant for e in side)
        first = [e.prominence_db for e in primary[:4]]
        score = float(np.mean([max(p, 0.0) if np.isfinite(p) else 0.0 for p in first]))
        support = FAULT_FAMILIES[fam].support(n_h, n_s)
        detected = bool(p_min <= level and support)
        out.append(
            FamilyEvidence(
                fam,
                f0,
                f0 * s,
                tuple(harm),
                tuple(side),
                n_h,
                n_s,
                score,
                detected,
                name,
                float(min(1.0, p_min * n_tests)),
                int(n_tests),
            )
        )
    return tuple(out)
