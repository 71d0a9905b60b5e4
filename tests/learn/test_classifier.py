"""The logistic regression held as arrays: fit on separable data, probabilities, checks."""

from __future__ import annotations

import numpy as np
import pytest

from gearsim.learn.classifier import CLASSES, LinearClassifier, fit_classifier


def _blobs(seed: int = 0):
    rng = np.random.default_rng(seed)
    centres = np.eye(4) * 4.0
    x = np.vstack([c + rng.standard_normal((30, 4)) for c in centres])
    y = np.repeat(np.array(CLASSES), 30)
    return x, y


def test_fit_separates_and_matches_sklearn():
    from sklearn.linear_model import LogisticRegression

    x, y = _blobs()
    names = tuple(f"f{i}" for i in range(4))
    clf = fit_classifier(x, y, names, regularisation_c=1.0)
    assert np.mean(clf.predict(x) == y) > 0.95
    p = clf.predict_proba(x)
    np.testing.assert_allclose(p.sum(axis=1), 1.0)
    ref = LogisticRegression(C=1.0, max_iter=5000, tol=1e-8).fit(
        (x - clf.mean) / clf.scale, [CLASSES.index(c) for c in y]
    )
    np.testing.assert_allclose(p, ref.predict_proba((x - clf.mean) / clf.scale), atol=1e-6)
    assert clf.predict(x[0]) == y[0]


def test_a_missing_or_unknown_class_is_refused():
    x, y = _blobs()
    keep = y != "ball"
    with pytest.raises(ValueError, match="no training record of class ball"):
        fit_classifier(x[keep], y[keep], tuple("abcd"))
    y2 = y.copy()
    y2[0] = "cage"
    with pytest.raises(ValueError, match="unknown class cage"):
        fit_classifier(x, y2, tuple("abcd"))


def test_inconsistent_arrays_are_refused():
    ok = dict(
        classes=CLASSES,
        feature_names=("a", "b"),
        mean=np.zeros(2),
        scale=np.ones(2),
        coef=np.zeros((4, 2)),
        intercept=np.zeros(4),
    )
    LinearClassifier(**ok)
    with pytest.raises(ValueError, match="coef: shape"):
        LinearClassifier(**{**ok, "coef": np.zeros((4, 3))})
    with pytest.raises(ValueError, match="scale: must be positive"):
        LinearClassifier(**{**ok, "scale": np.array([1.0, 0.0])})
    with pytest.raises(ValueError, match="mean: holds NaN"):
        LinearClassifier(**{**ok, "mean": np.array([np.nan, 0.0])})
