"""The vectorised line search of the envelope-spectrum scorer against a plain loop over it.

``scoring._cell_lines`` searches every line of a family in every slip cell at once. This
file keeps the definition it implements as a loop over cells and lines (the window of a line
from its position at the cell's lower edge to its position at the upper edge, widened by
``HALF_WINDOW_BINS``; its strongest bin; -ln p with the union bound over the window's usable
bins; lines on shaft harmonics or beyond the spectrum not searched) and checks that both give
the same numbers to the bit, on spectra with shaft harmonics, excluded bins, a line beyond the
spectrum's end and windows with no usable bin.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearsim.diagnostics import bearing_preset
from gearsim.diagnostics import scoring as S
from gearsim.diagnostics.envelope import squared_envelope_spectrum
from gearsim.diagnostics.families import FAMILIES
from gearsim.diagnostics.significance import HALF_WINDOW_BINS


def _loop(prep, lines, f0, edges, res):
    nbin = prep.ratio.size
    rows = []
    for c in range(edges.size - 1):
        s_a, s_b = edges[c], edges[c + 1]
        vals = []
        for ln in lines:
            off_a = ln.offset_hz * (s_a if ln.offset_slips else 1.0)
            off_b = ln.offset_hz * (s_b if ln.offset_slips else 1.0)
            fa, fb = ln.order * f0 * s_a + off_a, ln.order * f0 * s_b + off_b
            k_mid = round(0.5 * (fa + fb) / res)
            if k_mid >= nbin or prep.shaft_region[min(k_mid, nbin - 1)]:
                vals.append((math.nan, k_mid, 0.0, bool(k_mid < nbin)))
                continue
            lo = max(math.floor(min(fa, fb) / res) - HALF_WINDOW_BINS, 0)
            hi = min(math.ceil(max(fa, fb) / res) + HALF_WINDOW_BINS, nbin - 1)
            seg = prep.ratio[lo : hi + 1]
            m = int(np.isfinite(seg).sum())
            if m == 0:
                vals.append((math.nan, k_mid, 0.0, True))
                continue
            j = lo + int(np.argmax(seg))
            nlp = max(-(math.log(m) + float(prep.logq[j])), 0.0)
            vals.append((float(prep.ratio[j]), j, nlp, False))
        rows.append(vals)
    return rows


def _prepared(seed: int, fs: float, n: int, shaft_hz: float, top_hz: float, blank: bool):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / fs
    x = rng.standard_normal(n) * (1 + 0.5 * np.sin(2 * np.pi * 107.0 * t))
    x += 3 * np.sin(2 * np.pi * 11 * shaft_hz * t)
    prep = S.prepare(squared_envelope_spectrum(x, fs), shaft_hz, top_hz)
    if blank:  # a stretch of excluded bins: windows there have no usable bin
        ratio = prep.ratio.copy()
        ratio[200:260] = -np.inf
        prep = S._Prepared(ratio, prep.logq, prep.shaft_region, prep.n_floor, prep.res_hz, top_hz)
    return prep


@pytest.mark.parametrize(
    ("seed", "n", "top_hz", "blank"),
    [(0, 24_000, 800.0, False), (1, 60_000, 1_200.0, True), (2, 12_000, 400.0, True)],
)
def test_vectorised_search_equals_the_loop(seed, n, top_hz, blank) -> None:
    fs, shaft_hz = 12_000.0, 29.95
    freqs = bearing_preset("skf6205").frequencies(shaft_hz)
    prep = _prepared(seed, fs, n, shaft_hz, top_hz, blank)
    edges = np.linspace(1 - S.SLIP, 1 + S.SLIP, 7)
    flat = []
    for family in FAMILIES:
        f0, _, lines = S.family_lines(family, freqs)  # every line, some beyond the spectrum
        ratio, bins, nlp, shaft = S._cell_lines(prep, lines, f0, edges, prep.res_hz)
        expected = _loop(prep, lines, f0, edges, prep.res_hz)
        for c, row in enumerate(expected):
            for i, (r, b, p, sh) in enumerate(row):
                assert (int(bins[c, i]), float(nlp[c, i]), bool(shaft[c, i])) == (b, p, sh)
                assert float(ratio[c, i]) == r or (math.isnan(ratio[c, i]) and math.isnan(r))
        flat += [v for row in expected for v in row]
    # The cases hold lines of every kind: searched, and not searched (on a shaft harmonic,
    # beyond the spectrum, or on no usable bin).
    assert any(not math.isnan(v[0]) for v in flat)
    assert any(math.isnan(v[0]) and v[3] for v in flat)


def test_reported_cell_is_where_the_comb_is_strongest() -> None:
    # Cell 0 has the smallest capped p (five moderate lines at the cap or near it), cell 1 the
    # comb itself (four harmonics 230 decades strong, the fifth absent), cell 2 one strong
    # line alone and cell 3 does not pass. The reported cell is the comb's; one line alone
    # cannot carry a cell (each -ln p is trimmed at the cell's second-largest).
    p_cell = np.array([7e-18, 7e-16, 1e-12, 1e-3])
    nlp_h = np.array(
        [
            [536.0, 16.2, 6.1, 87.3, 76.2],
            [536.0, 540.4, 548.0, 540.2, 1.1],
            [2000.0, 9.0, 0.0, 0.0, 0.0],
            [600.0, 600.0, 600.0, 600.0, 600.0],
        ]
    )
    assert S._comb_cell(p_cell, nlp_h, 1e-10) == 1
    # No cell passes the level: the cell of smallest p, as the detection test found it.
    assert S._comb_cell(p_cell, nlp_h, 1e-20) == 0


def test_reported_lines_are_the_combs_and_the_detection_is_unchanged() -> None:
    # A synthetic SES: 1...4 x BPFO at +0.2 % slip, 40 dB over the floor (the fifth harmonic
    # absent), and a second set of 16 dB lines at -0.6 % on 1...5 x BPFO (whose capped
    # statistic, five lines at the cap, is the smaller). The outer race's reported harmonics
    # are the comb's; its p-value is the smallest over the cells, as before.
    from gearsim.diagnostics.envelope import EnvelopeSpectrum

    rng = np.random.default_rng(3)
    res, n = 0.1, 12_000
    freqs = bearing_preset("skf6205").frequencies(29.55)
    power = rng.exponential(1.0, n)
    for k in range(1, 5):
        power[round(k * freqs.bpfo_hz * 1.002 / res)] = 1e4
    for k in range(1, 6):
        power[round(k * freqs.bpfo_hz * 0.994 / res)] = 10**1.6
    ses = EnvelopeSpectrum(np.arange(n) * res, np.sqrt(power), (0.0, np.inf), res)
    top = S.search_top_hz(ses, freqs)
    prep = S.prepare(ses, freqs.shaft_hz, top)
    n_tests = S.count_tests(freqs, res, top)
    thr = 10.0
    outer = S.score_prepared(prep, freqs, thr, "s", 1e-4, n_tests)[0]
    assert outer.family == "outer" and outer.detected
    found = [e.found_hz for e in outer.harmonics[:4]]
    assert found == pytest.approx([k * freqs.bpfo_hz * 1.002 for k in range(1, 5)], abs=res)
    # The capped test itself prefers the cell of the five 16 dB lines: its p is reported.
    lines = S._family_plan("outer", freqs, prep.top_hz)[2]
    f_top = max(ln.order * freqs.bpfo_hz for ln in lines)
    edges = np.linspace(1 - S.SLIP, 1 + S.SLIP, S._n_cells(f_top, res) + 1)
    nlp = S._cell_lines(prep, lines, freqs.bpfo_hz, edges, res)[2]
    capped = np.minimum(nlp, -math.log(S._LINE_CAP_P))
    from gearsim.diagnostics.significance import fisher_p_rows

    p_cell = fisher_p_rows(capped)
    assert outer.combined_p == pytest.approx(min(1.0, p_cell.min() * n_tests))
    c_min = int(np.argmin(p_cell))
    assert edges[c_min + 1] < 0.996  # the moderate lines' cell
