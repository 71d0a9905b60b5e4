"""``train(spec, out)``: simulate a training spec's dataset, compute its features, fit, save.

The dataset is simulated by :func:`gearsim.dataset.generate` into a folder beside the model
(``<out>.dataset`` unless given), so an interrupted training resumes where the simulation
stopped; the features are computed in worker processes; the fit is deterministic. The same
spec gives the same model file bit for bit.
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gearsim._version import __version__
from gearsim.learn.background import load_background, mix_background
from gearsim.learn.classifier import CLASSES, fit_classifier
from gearsim.learn.features import feature_names
from gearsim.learn.model_file import ModelFile, save_model
from gearsim.learn.spec import TrainSpec, load_train_spec
from gearsim.learn.training_set import FeatureTask, case_frequencies, compute_features

__all__ = ["TrainSummary", "default_dataset_folder", "fit_model", "train"]

# Stream of the background draws in a case's generator (apart from the dataset's streams).
_BACKGROUND_STREAM = 0xB6


@dataclass(frozen=True)
class TrainSummary:
    """What one call of :func:`train` did.

    Attributes
    ----------
    model_path, dataset_path : Path
        The model file written and the dataset folder it was trained on.
    spec_hash : str
        Hash of the training spec.
    n_records : int
        Feature vectors fitted (cases times sampling rates) [-].
    per_class : dict of str to int
        Feature vectors per class [-].
    training_accuracy : float
        Share of the training vectors the fitted model names right [-].
    simulate_s, features_s, fit_s, wall_s : float
        Wall time of the simulation, the features, the fit, and of the whole call [s].
    """

    model_path: Path
    dataset_path: Path
    spec_hash: str
    n_records: int
    per_class: dict[str, int]
    training_accuracy: float
    simulate_s: float
    features_s: float
    fit_s: float
    wall_s: float

    def __repr__(self) -> str:
        return (
            f"TrainSummary({self.model_path}: {self.n_records} records, training accuracy "
            f"{self.training_accuracy:.3f}, {self.wall_s:.0f} s)"
        )


def default_dataset_folder(out: str | Path) -> Path:
    """The dataset folder of a model written to ``out``: ``<out>.dataset`` beside it."""
    p = Path(out)
    return p.with_name(p.name + ".dataset")


def fit_model(
    spec: TrainSpec,
    dataset: str | Path,
    *,
    workers: int = 0,
    progress: bool = False,
) -> tuple[ModelFile, float, dict[str, float]]:
    """Fit a model on a simulated dataset folder made from ``spec.dataset``.

    Parameters
    ----------
    spec : TrainSpec
    dataset : str or Path
        The folder :func:`gearsim.dataset.generate` wrote for ``spec.dataset``.
    workers : int
        Feature worker processes (0: this process).
    progress : bool
        A progress bar on stderr.

    Returns
    -------
    model : ModelFile
    training_accuracy : float
        Share of the training vectors named right [-].
    timings : dict
        ``features_s`` and ``fit_s`` [s].
    """
    from gearsim.dataset import load

    data = load(dataset)
    labels = data.labels
    ok = labels[labels["status"] == "ok"]
    decimations = tuple(spec.decimation(fs) for fs in spec.feature_fs_hz)
    background = (
        None if spec.background is None else load_background(spec.background, float(data.fs_hz))
    )
    seed = int(spec.dataset.dataset.seed)

    def record(case: int, row: Any) -> np.ndarray:
        x = np.asarray(data.signal(case), dtype=np.float64)
        if spec.background is None or background is None:
            return x
        # The same case gets the same segment and level on every run (seeded by case).
        rng = np.random.default_rng([seed, case, _BACKGROUND_STREAM])
        return mix_background(
            x, background[int(row["sensor_bearing"])], spec.background.ratio_db, rng
        )

    tasks = [
        FeatureTask(
            signal=record(int(case), row),
            fs_hz=float(data.fs_hz),
            frequencies=case_frequencies(row),
            decimations=decimations,
            definition=spec.definition,
        )
        for case, row in ok.iterrows()
    ]
    t0 = time.perf_counter()
    vectors = compute_features(tasks, workers=workers, progress=progress)
    t1 = time.perf_counter()
    x = np.array([v for per_case in vectors for v in per_case])
    y = np.array([str(k) for k in ok["fault_kind"] for _ in decimations])
    names = feature_names(spec.definition)
    classifier = fit_classifier(x, y, names, regularisation_c=spec.regularisation_c)
    accuracy = float(np.mean(classifier.predict(x) == y))
    t2 = time.perf_counter()
    counts = Counter(y.tolist())
    model = ModelFile(
        classifier=classifier,
        definition=spec.definition,
        gearsim_version=__version__,
        spec_hash=spec.hash(),
        training={
            "records_per_class": {c: int(counts.get(c, 0)) for c in CLASSES},
            "feature_fs_hz": list(spec.feature_fs_hz),
            "dataset_fs_hz": spec.dataset_fs_hz,
            "dataset_seed": int(spec.dataset.dataset.seed),
            "regularisation_c": spec.regularisation_c,
            "failed_cases": int((labels["status"] != "ok").sum()),
            "background": None if spec.background is None else spec.background.to_dict(),
        },
    )
    return model, accuracy, {"features_s": t1 - t0, "fit_s": t2 - t1}


def train(
    spec: TrainSpec | str | Path,
    out: str | Path,
    *,
    dataset: str | Path | None = None,
    workers: int | None = None,
    progress: bool = False,
) -> TrainSummary:
    """Simulate the training set of a spec, fit the classifier and write the model file.

    Parameters
    ----------
    spec : TrainSpec, str or Path
        The training spec or its TOML file.
    out : str or Path
        Model file to write (atomically).
    dataset : str or Path, optional
        Folder of the simulated training set (new, or made before from the same spec, which
        is resumed); default ``<out>.dataset``.
    workers : int, optional
        Worker processes for the simulation and the features; default every available
        core; 0 runs everything in this process.
    progress : bool
        Progress bars on stderr.

    Returns
    -------
    TrainSummary

    Raises
    ------
    ConfigError
        A bad spec, before anything is written.
    DatasetError
        The dataset folder holds something else.
    """
    from gearsim.atomic_files import check_output_path
    from gearsim.dataset import generate
    from gearsim.dataset.backends import default_workers

    t0 = time.perf_counter()
    tspec = spec if isinstance(spec, TrainSpec) else load_train_spec(spec)
    out_path = check_output_path(out, what="--out")
    folder = Path(dataset) if dataset is not None else default_dataset_folder(out_path)
    n_workers = default_workers() if workers is None else workers
    run = generate(tspec.dataset, folder, workers=n_workers, progress=progress)
    t1 = time.perf_counter()
    model, accuracy, timings = fit_model(tspec, folder, workers=n_workers, progress=progress)
    save_model(model, out_path)
    counts = model.training["records_per_class"]
    return TrainSummary(
        model_path=out_path,
        dataset_path=run.path,
        spec_hash=model.spec_hash,
        n_records=int(sum(counts.values())),
        per_class=dict(counts),
        training_accuracy=accuracy,
        simulate_s=t1 - t0,
        features_s=timings["features_s"],
        fit_s=timings["fit_s"],
        wall_s=time.perf_counter() - t0,
    )
