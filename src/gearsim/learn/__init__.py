"""Classifiers trained on simulated signals that diagnose measured ones (sim-to-real).

``train(spec, out)`` simulates a training spec's dataset (a dataset spec plus a ``[model]``
table, docs/sim_to_real.md), computes features that do not depend on the machine or the
speed (envelope-spectrum line prominences at the bearing's own fault orders, kurtosis,
crest factor; :mod:`gearsim.learn.features`) and fits a multinomial logistic regression;
``load_model(path)`` reads the model file back without executing anything, and
``model_verdict(model, x, fs, frequencies)`` classifies a record. Submodules are imported
on first use.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

__all__ = [
    "CLASSES",
    "FeatureDefinition",
    "LinearClassifier",
    "ModelFile",
    "ModelFileError",
    "ModelVerdict",
    "TrainSpec",
    "TrainSummary",
    "feature_names",
    "fit_classifier",
    "load_model",
    "load_train_spec",
    "model_verdict",
    "save_model",
    "signal_features",
    "train",
]

if TYPE_CHECKING:
    from gearsim.learn.classifier import CLASSES, LinearClassifier, fit_classifier
    from gearsim.learn.features import FeatureDefinition, feature_names, signal_features
    from gearsim.learn.model_file import ModelFile, ModelFileError, load_model, save_model
    from gearsim.learn.predict import ModelVerdict, model_verdict
    from gearsim.learn.spec import TrainSpec, load_train_spec
    from gearsim.learn.trainer import TrainSummary, train

_LAZY = {
    "CLASSES": "gearsim.learn.classifier",
    "LinearClassifier": "gearsim.learn.classifier",
    "fit_classifier": "gearsim.learn.classifier",
    "FeatureDefinition": "gearsim.learn.features",
    "feature_names": "gearsim.learn.features",
    "signal_features": "gearsim.learn.features",
    "ModelFile": "gearsim.learn.model_file",
    "ModelFileError": "gearsim.learn.model_file",
    "load_model": "gearsim.learn.model_file",
    "save_model": "gearsim.learn.model_file",
    "ModelVerdict": "gearsim.learn.predict",
    "model_verdict": "gearsim.learn.predict",
    "TrainSpec": "gearsim.learn.spec",
    "load_train_spec": "gearsim.learn.spec",
    "TrainSummary": "gearsim.learn.trainer",
    "train": "gearsim.learn.trainer",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'gearsim.learn' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
