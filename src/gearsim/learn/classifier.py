"""A multinomial logistic regression on standardised features, held as plain arrays.

Fitting uses scikit-learn (``LogisticRegression``, lbfgs, deterministic); prediction is a
few lines of numpy on the stored arrays, so a model file never needs scikit-learn or any
unpickling to be applied.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["CLASSES", "LinearClassifier", "fit_classifier"]

#: The classes a model names, in the order of its probabilities.
CLASSES: tuple[str, ...] = ("none", "inner", "outer", "ball")


@dataclass(frozen=True)
class LinearClassifier:
    """Standardisation and a multinomial logistic regression.

    Attributes
    ----------
    classes : tuple of str
        Class names, in the order of the rows of ``coef`` [-].
    feature_names : tuple of str
        Names of the features, in the order of the columns of ``coef``.
    mean, scale : ndarray, shape (F,)
        Each feature's training mean and standard deviation (1 where it is constant) [-].
    coef : ndarray, shape (K, F)
        Weights on the standardised features [-].
    intercept : ndarray, shape (K,)
        Intercepts [-].
    """

    classes: tuple[str, ...]
    feature_names: tuple[str, ...]
    mean: NDArray[np.float64] = field(repr=False)
    scale: NDArray[np.float64] = field(repr=False)
    coef: NDArray[np.float64] = field(repr=False)
    intercept: NDArray[np.float64] = field(repr=False)

    def __post_init__(self) -> None:
        k, f = len(self.classes), len(self.feature_names)
        shapes = {
            "mean": (self.mean.shape, (f,)),
            "scale": (self.scale.shape, (f,)),
            "coef": (self.coef.shape, (k, f)),
            "intercept": (self.intercept.shape, (k,)),
        }
        for name, (got, want) in shapes.items():
            if got != want:
                raise ValueError(f"{name}: shape {got}, expected {want}")
            if not np.all(np.isfinite(getattr(self, name))):
                raise ValueError(f"{name}: holds NaN or infinite values")
        if not np.all(self.scale > 0):
            raise ValueError("scale: must be positive")

    def predict_proba(self, features: ArrayLike) -> NDArray[np.float64]:
        """Class probabilities of each feature vector.

        Parameters
        ----------
        features : array_like, shape (F,) or (M, F)

        Returns
        -------
        ndarray, shape (K,) or (M, K)
            Probabilities in the order of ``classes`` [-].
        """
        x = np.asarray(features, dtype=np.float64)
        z = ((x - self.mean) / self.scale) @ self.coef.T + self.intercept
        z = z - z.max(axis=-1, keepdims=True)
        p = np.exp(z)
        return p / p.sum(axis=-1, keepdims=True)

    def predict(self, features: ArrayLike) -> NDArray[np.str_] | str:
        """The likeliest class of each feature vector."""
        p = self.predict_proba(features)
        idx = np.argmax(p, axis=-1)
        names = np.asarray(self.classes)
        return str(names[idx]) if p.ndim == 1 else names[idx]


def fit_classifier(
    features: ArrayLike,
    labels: ArrayLike,
    feature_names: tuple[str, ...],
    *,
    regularisation_c: float = 1.0,
    classes: tuple[str, ...] = CLASSES,
) -> LinearClassifier:
    """Fit the standardisation and the logistic regression.

    Parameters
    ----------
    features : array_like, shape (M, F)
        One feature vector per training record [-].
    labels : array_like of str, shape (M,)
        Each record's class, one of ``classes``.
    feature_names : tuple of str
        Names of the F features.
    regularisation_c : float
        Inverse L2 regularisation strength (scikit-learn's ``C``) [-].
    classes : tuple of str
        The classes, each present at least once.

    Returns
    -------
    LinearClassifier
    """
    from sklearn.linear_model import LogisticRegression

    x = np.asarray(features, dtype=np.float64)
    y = np.asarray(labels)
    missing = [c for c in classes if not np.any(y == c)]
    if missing:
        raise ValueError(f"labels: no training record of class {', '.join(missing)}")
    unknown = sorted(set(y.tolist()) - set(classes))
    if unknown:
        raise ValueError(f"labels: unknown class {', '.join(map(str, unknown))}")
    mean = x.mean(axis=0)
    scale = x.std(axis=0)
    scale = np.where(scale > 1e-12, scale, 1.0)
    target = np.array([classes.index(str(c)) for c in y.tolist()], dtype=np.int64)
    fit: Any = LogisticRegression(C=regularisation_c, max_iter=5000, tol=1e-8, random_state=0)
    fit.fit((x - mean) / scale, target)
    coef = np.zeros((len(classes), x.shape[1]))
    intercept = np.zeros(len(classes))
    coef[fit.classes_] = fit.coef_
    intercept[fit.classes_] = fit.intercept_
    return LinearClassifier(
        classes=tuple(classes),
        feature_names=tuple(feature_names),
        mean=mean,
        scale=scale,
        coef=coef,
        intercept=intercept,
    )
