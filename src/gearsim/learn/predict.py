"""Apply a model to one record: features at the record's speed, class probabilities out."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from gearsim.diagnostics.fault_frequencies import BearingFrequencies
from gearsim.learn.features import signal_features
from gearsim.learn.model_file import ModelFile

__all__ = ["ModelVerdict", "model_verdict"]


@dataclass(frozen=True)
class ModelVerdict:
    """The model's class for one record.

    Attributes
    ----------
    verdict : str
        The likeliest class.
    probabilities : dict of str to float
        Each class's probability [-].
    elapsed_s : float
        Time to compute the features and the probabilities [s].
    """

    verdict: str
    probabilities: dict[str, float]
    elapsed_s: float

    def __repr__(self) -> str:
        p = self.probabilities[self.verdict]
        return f"ModelVerdict({self.verdict}, p = {p:.2f}, {self.elapsed_s * 1e3:.0f} ms)"

    def to_dict(self) -> dict[str, object]:
        """JSON-ready fields: ``verdict``, ``probabilities``."""
        return {"verdict": self.verdict, "probabilities": dict(self.probabilities)}


def model_verdict(
    model: ModelFile, x: ArrayLike, fs: float, frequencies: BearingFrequencies
) -> ModelVerdict:
    """Classify one record.

    Parameters
    ----------
    model : ModelFile
        A loaded model (:func:`gearsim.learn.load_model`).
    x : array_like, shape (N,)
        Acceleration record [any unit]; its first ``definition.max_duration_s`` are read.
    fs : float
        Sampling rate [Hz].
    frequencies : BearingFrequencies
        The diagnosed bearing's fault frequencies at the record's shaft speed [Hz].

    Returns
    -------
    ModelVerdict
    """
    t0 = time.perf_counter()
    features = signal_features(x, fs, frequencies, model.definition)
    proba = model.classifier.predict_proba(features)
    classes = model.classifier.classes
    best = classes[int(np.argmax(proba))]
    return ModelVerdict(
        verdict=best,
        probabilities={c: float(p) for c, p in zip(classes, proba, strict=True)},
        elapsed_s=time.perf_counter() - t0,
    )
