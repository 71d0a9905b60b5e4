"""Bearing fault families as data: the lines each fault puts into the envelope spectrum.

One table (:data:`FAULT_FAMILIES`) says, for every family, which lines are searched for
(harmonics of its fundamental, amplitude-modulation sidebands), which of them are its primary
comb, which sets of lines are tested, what its support rule is, and which lines its model
predicts when another family's evidence is attributed. The scoring (:mod:`.scoring`), the
attribution (:mod:`.attribution`), the decision (:mod:`.decision`), the benchmark pipeline and
the plots all read this table; nothing else describes a family.

The envelope-spectrum signatures are those of Randall & Antoni (2011, Sec. 2.1 and Fig. 3):

* outer race: harmonics of BPFO, without modulation for a load fixed in direction; unequal
  ball spacing or size repeats the train once per cage revolution, so every cage harmonic
  n FTF (k BPFO = k Z FTF among them) is part of the model;
* inner race: harmonics of BPFI, modulated at the shaft speed as the fault passes through the
  load zone (sidebands k BPFI +- m f_shaft);
* rolling element (ball): the spall strikes both races once per spin revolution, so the comb is
  2 BSF and its harmonics (the even BSF multiples; the odd ones only when the two impacts
  differ), modulated at the cage speed as the ball passes through the load zone (k BSF +- m
  FTF); the modulation itself (m FTF) is there too;
* cage: harmonics of FTF.

References
----------
R.B. Randall, J. Antoni, "Rolling element bearing diagnostics — A tutorial", Mech. Syst.
Signal Process. 25 (2011) 485-520.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from gearsim.diagnostics.fault_frequencies import BearingFrequencies

__all__ = ["FAMILIES", "FAULT_FAMILIES", "FaultFamily", "LineSpec", "family"]

# Line roles: "h" a primary harmonic, "s" a sideband, "o" an optional line (odd BSF multiples).
ROLE_NAMES = {"h": "harmonic", "s": "sideband", "o": "optional"}


@dataclass(frozen=True)
class LineSpec:
    """One line searched for: ``order`` x the fundamental + ``sideband_order`` x the modulation.

    Attributes
    ----------
    label : str
        E.g. ``2xBPFI`` or ``2xBPFI-1xshaft``.
    order : int
        Harmonic order k of the fundamental [-].
    sideband_order : int
        Order m of the modulation (0 for a harmonic) [-].
    role : str
        ``h`` (primary harmonic), ``s`` (sideband) or ``o`` (optional).
    """

    label: str
    order: int
    sideband_order: int
    role: str


def _no_modulation(freqs: BearingFrequencies, f0_hz: float) -> float:
    return 0.0


def _shaft(freqs: BearingFrequencies, f0_hz: float) -> float:
    return freqs.shaft_hz


def _cage_of_ball(freqs: BearingFrequencies, f0_hz: float) -> float:
    # The cage slips with the balls: FTF scaled as the fitted BSF is.
    return freqs.ftf_hz * f0_hz / freqs.bsf_hz


@dataclass(frozen=True)
class FaultFamily:
    """One bearing fault family: its lines, its tests and its model.

    Attributes
    ----------
    name : str
        ``outer``, ``inner``, ``ball`` or ``cage``.
    symbol : str
        Name of the fundamental in line labels (``BPFO``, ``BPFI``, ``BSF``, ``FTF``).
    fundamental : str
        Attribute of :class:`BearingFrequencies` holding the fundamental [Hz].
    orders : tuple of int
        Harmonic orders searched [-].
    primary_orders : tuple of int
        The orders that form the family's primary comb (ball: the multiples of 2 BSF) [-].
    sideband_carriers : tuple of int
        Harmonic orders around which the +-1 sidebands are searched [-].
    modulation : str
        What the sidebands are spaced by: ``shaft``, ``cage`` or ``""`` (none).
    line_sets : tuple of tuple of str
        Sets of line roles whose combined statistic is tested (each one test) [-].
    model_sideband_orders : int
        Largest |m| of the modulation lines its model predicts for the attribution [-].
    named_alone : bool
        Whether the family can be named on its own evidence. The cage comb k FTF is also the
        cage modulation of a ball fault and part of the outer race's cage harmonics, so no
        line of it tells a cage fault from those; it is reported as a candidate only.
    """

    name: str
    symbol: str
    fundamental: str
    orders: tuple[int, ...]
    primary_orders: tuple[int, ...]
    sideband_carriers: tuple[int, ...]
    modulation: str
    line_sets: tuple[tuple[str, ...], ...]
    model_sideband_orders: int
    named_alone: bool = True

    @property
    def has_sidebands(self) -> bool:
        """True when the family's support rule may count sidebands."""
        return bool(self.modulation)

    def fundamental_hz(self, freqs: BearingFrequencies) -> float:
        """The family's kinematic fundamental [Hz]."""
        return float(getattr(freqs, self.fundamental))

    def modulation_hz(self, freqs: BearingFrequencies, f0_hz: float) -> float:
        """Spacing of the sidebands at fundamental ``f0_hz`` [Hz] (0 without modulation)."""
        return _MODULATIONS[self.modulation](freqs, f0_hz)

    def nominal_modulation_hz(self, freqs: BearingFrequencies) -> float:
        """Spacing of the sidebands at the kinematic fundamental [Hz] (0 without modulation)."""
        return {"shaft": freqs.shaft_hz, "cage": freqs.ftf_hz}.get(self.modulation, 0.0)

    @property
    def modulation_slips(self) -> bool:
        """The sideband spacing scales with the fitted fundamental (the cage slips with the
        balls); the shaft speed does not."""
        return self.modulation == "cage"

    def lines(self) -> list[LineSpec]:
        """Every line searched: the harmonics in order, then the sidebands (-, + per carrier)."""
        unit = {"shaft": "shaft", "cage": "FTF"}.get(self.modulation, "")
        out = [
            LineSpec(f"{k}x{self.symbol}", k, 0, "h" if k in self.primary_orders else "o")
            for k in self.orders
        ]
        for k in self.sideband_carriers:
            for m, txt in ((-1, "-"), (1, "+")):
                out.append(LineSpec(f"{k}x{self.symbol}{txt}1x{unit}", k, m, "s"))
        return out

    def support(self, n_harmonics: int, n_sidebands: int) -> bool:
        """The support rule: two significant primary harmonics, or (families with
        sidebands) one and two significant sidebands."""
        return n_harmonics >= 2 or (self.has_sidebands and n_harmonics >= 1 and n_sidebands >= 2)

    def predicted_hz(
        self, order: int, sideband_order: int, f0_hz: float, freqs: BearingFrequencies
    ) -> float:
        """Where line (k, m) lies at fundamental ``f0_hz`` [Hz]."""
        if self.modulation == "shaft":
            return order * f0_hz + sideband_order * freqs.shaft_hz
        if self.modulation == "cage":
            return order * f0_hz + sideband_order * freqs.ftf_hz * f0_hz / freqs.bsf_hz
        return order * f0_hz

    def model_lines_hz(
        self, fitted_hz: float, freqs: BearingFrequencies, top_hz: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """Every line the family's fault puts into the envelope spectrum up to ``top_hz``.

        Returns the frequencies [Hz] and, per line, the harmonic order of the carrier that
        bounds it (an amplitude-modulation sideband k f0 + m f_mod, m != 0, cannot be stronger
        than its carrier), 0 for a line bounded by no carrier. See :func:`_MODELS`.
        """
        if not fitted_hz > 0:
            return np.empty(0), np.empty(0, dtype=int)
        out, carrier = _MODELS[self.name](self, fitted_hz, freqs, top_hz)
        keep = (out > 0) & (out <= top_hz * 1.05)
        return out[keep], carrier[keep]


def _outer_model(fam, f0, freqs, top):
    # Balls of unequal size or spacing strike the spall unequally: the outer-race train repeats
    # once per cage revolution, so its lines are all the cage harmonics n FTF (k BPFO = k Z FTF
    # among them). Their phase modulation can exceed a "carrier": no bound.
    n_balls = max(round(freqs.bpfo_hz / freqs.ftf_hz), 1)
    out = np.arange(1, int(top * n_balls / f0) + 2) * (f0 / n_balls)
    return out, np.zeros(out.size, dtype=int)


def _modulated_model(fam, f0, freqs, top, first_order):
    # k f0 + m f_mod, |m| <= model_sideband_orders: the load-zone modulation (see
    # LOAD_ZONE_HARMONICS) is periodic but not sinusoidal, so its harmonics are there too.
    k = np.arange(first_order, int(top / f0) + 2)
    m = np.arange(-fam.model_sideband_orders, fam.model_sideband_orders + 1)
    out = (k[:, None] * f0 + m[None, :] * fam.modulation_hz(freqs, f0)).ravel()
    carrier = np.where(m[None, :] != 0, k[:, None], 0).ravel()
    return out, carrier


def _cage_model(fam, f0, freqs, top):
    # Its searched comb only: the higher cage harmonics k Z FTF are the BPFO comb.
    out = np.arange(1, 5) * f0
    return out, np.zeros(out.size, dtype=int)


_MODELS: dict[str, Callable] = {
    "outer": _outer_model,
    "inner": lambda fam, f0, freqs, top: _modulated_model(fam, f0, freqs, top, 1),
    # k = 0: the cage modulation's own lines (FTF, 2 FTF), which the cage comb also claims.
    "ball": lambda fam, f0, freqs, top: _modulated_model(fam, f0, freqs, top, 0),
    "cage": _cage_model,
}
_MODULATIONS: dict[str, Callable[[BearingFrequencies, float], float]] = {
    "": _no_modulation,
    "shaft": _shaft,
    "cage": _cage_of_ball,
}

# Harmonics of the load-zone modulation that the attribution model of a modulated family
# (inner race at the shaft speed, ball at the cage speed) predicts: k f0 + m f_mod, |m| <= 3.
# A fault carried through the load zone is struck with the load there, Stribeck's distribution
# q(psi) = q_max [1 - (1 - cos psi) / (2 eps)]^1.5 (ball bearings; eps = 0.5, a 180 degree
# zone, for a radial load without clearance, smaller eps with clearance); the squared envelope
# is modulated by q^2, whose Fourier series at eps = 0.5 (cos^3 psi on |psi| < 90 deg) is
# 1, 0.88, 0.60, 0.29, 0.09, 0 at m = 0...5 (0, -1.1, -4.4, -10.6, -21.3 dB), and with
# clearance falls more slowly (eps = 0.25: 0, -0.5, -2.1, -4.8, -8.9 dB). The third
# harmonic is within 11 dB of the carrier (m = 0) for every load zone of half the circumference
# or less; the fourth depends on the clearance (McFadden & Smith 1984; Randall & Antoni 2011,
# Sec. 2.1, Fig. 3).
LOAD_ZONE_HARMONICS = 3

FAULT_FAMILIES: dict[str, FaultFamily] = {
    "outer": FaultFamily(
        "outer", "BPFO", "bpfo_hz", (1, 2, 3, 4, 5), (1, 2, 3, 4, 5), (), "", (("h",),), 0
    ),
    "inner": FaultFamily(
        "inner",
        "BPFI",
        "bpfi_hz",
        (1, 2, 3, 4, 5),
        (1, 2, 3, 4, 5),
        (1, 2, 3),
        "shaft",
        (("h",), ("h", "s")),
        LOAD_ZONE_HARMONICS,
    ),
    "ball": FaultFamily(
        "ball",
        "BSF",
        "bsf_hz",
        (1, 2, 3, 4, 5, 6, 7, 8),
        (2, 4, 6, 8),
        (2, 4, 6),
        "cage",
        (("h",), ("h", "s"), ("h", "s", "o")),
        LOAD_ZONE_HARMONICS,
    ),
    "cage": FaultFamily(
        "cage", "FTF", "ftf_hz", (1, 2, 3, 4), (1, 2, 3, 4), (), "", (("h",),), 0, False
    ),
}
FAMILIES: tuple[str, ...] = tuple(FAULT_FAMILIES)


def family(name: str) -> FaultFamily:
    """The family called ``name`` (any name that is not a family is the cage, as before)."""
    return FAULT_FAMILIES.get(name, FAULT_FAMILIES["cage"])
