"""Feature matrix of a simulated dataset: every 'ok' case at every feature sampling rate."""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gearsim.diagnostics.fault_frequencies import BearingFrequencies
from gearsim.learn.features import FeatureDefinition, signal_features

__all__ = ["FeatureTask", "TrainingFeatures", "case_frequencies", "compute_features"]

_FREQ_COLUMNS = ("ftf_hz", "bpfo_hz", "bpfi_hz", "bsf_hz", "two_bsf_hz", "shaft_hz")


@dataclass(frozen=True)
class FeatureTask:
    """One record to turn into features at several rates (picklable, for worker processes).

    Attributes
    ----------
    signal : ndarray
        The simulated record [m/s^2].
    fs_hz : float
        Its sampling rate [Hz].
    frequencies : BearingFrequencies
        The diagnosed bearing's fault frequencies [Hz].
    decimations : tuple of int
        Factors to decimate by before each feature vector [-] (1: the record as it is).
    definition : FeatureDefinition
    """

    signal: NDArray[np.float64]
    fs_hz: float
    frequencies: BearingFrequencies
    decimations: tuple[int, ...]
    definition: FeatureDefinition


@dataclass(frozen=True)
class TrainingFeatures:
    """Features and labels of a training set.

    Attributes
    ----------
    features : ndarray, shape (M, F)
    labels : ndarray of str, shape (M,)
    cases : ndarray of int, shape (M,)
        Dataset case of each row.
    fs_hz : ndarray, shape (M,)
        Sampling rate of each row's features [Hz].
    """

    features: NDArray[np.float64]
    labels: NDArray[np.str_]
    cases: NDArray[np.int64]
    fs_hz: NDArray[np.float64]


def case_frequencies(row: Any) -> BearingFrequencies:
    """The fault frequencies of a dataset label row (the faulty bearing's, or the sensor
    bearing's for a healthy case) [Hz]."""
    return BearingFrequencies(**{c: float(row[c]) for c in _FREQ_COLUMNS})


def features_of_task(task: FeatureTask) -> list[NDArray[np.float64]]:
    """The feature vector of a task's record at each of its decimations."""
    from scipy.signal import resample_poly

    out = []
    for q in task.decimations:
        x = task.signal if q == 1 else resample_poly(task.signal, 1, q)
        out.append(signal_features(x, task.fs_hz / q, task.frequencies, task.definition))
    return out


def compute_features(
    tasks: Sequence[FeatureTask], *, workers: int = 0, progress: bool = False
) -> list[list[NDArray[np.float64]]]:
    """Features of every task, in order (the same numbers whatever ``workers``).

    Parameters
    ----------
    tasks : sequence of FeatureTask
    workers : int
        Worker processes; 0 computes in this process.
    progress : bool
        A progress bar on stderr.

    Returns
    -------
    list
        Per task, one feature vector per decimation.
    """
    from gearsim.progress import progress_bar

    results: list[list[NDArray[np.float64]]] = []
    with progress_bar(len(tasks), "features", unit="case", disable=not progress) as bar:
        if workers <= 0:
            for task in tasks:
                results.append(features_of_task(task))
                bar.update()
            return results
        import multiprocessing

        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
            for res in pool.map(features_of_task, tasks, chunksize=4):
                results.append(res)
                bar.update()
    return results
