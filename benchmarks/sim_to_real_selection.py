"""Choose the feature groups and the regularisation of the sim-to-real model on simulated
signals only: train on the example spec's dataset, validate on a shifted simulated domain.

The validation set is the example spec (``examples/cwru_sim2real.toml``) with another seed
and its randomised ranges widened beyond the training ones: housing stiffness x0.7-1.4
(resonance about x0.84-1.18), housing damping x0.7-1.5, pedestal stiffness x0.7-1.4, shaft
speed x0.75-1.15, slip up to 4 %, SNR down to -10 dB, records of 1 and 2 s. Each candidate
(feature groups x C) is fitted on the training features and scored by its balanced accuracy
over the four classes on the validation features, at 48 and 12 kHz. No real record is
read. Prints the grid and the choice (the best score; ties within 0.005 go to the fewer
features, then the smaller C).

Run: ``python benchmarks/sim_to_real_selection.py [--train-dataset DIR] [--workdir DIR]``
(about 5 minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import tomllib
from pathlib import Path

import numpy as np

from gearsim.dataset import generate, load
from gearsim.learn.classifier import CLASSES, fit_classifier
from gearsim.learn.features import FeatureDefinition, feature_names
from gearsim.learn.spec import train_spec_from_dict
from gearsim.learn.training_set import FeatureTask, case_frequencies, compute_features

SPEC = Path(__file__).resolve().parents[1] / "examples" / "cwru_sim2real.toml"
GRID_C = (0.01, 0.03, 0.1, 0.3, 1.0)
GROUPS = {
    "all": {},
    "no rotation families": {"rotation_families": False},
    "no indicators": {"indicators": False},
    "neither": {"rotation_families": False, "indicators": False},
}


#: Range end factors of the validation set: field -> (factor on min, factor on max).
WIDEN = {
    "sprung_stiffness_n_per_m": (0.7, 1.4),
    "sprung_damping_n_s_per_m": (0.7, 1.5),
    "pedestal_stiffness_n_per_m": (0.7, 1.4),
    "output_speed_hz": (0.75, 1.15),
}


def validation_document(doc: dict) -> dict:
    """The shifted validation spec built from the training spec document: another seed, the
    ranges of ``WIDEN`` widened, slip to 4 %, SNR down to -10 dB, records of 1 and 2 s."""
    val = {k: v for k, v in doc.items() if k != "model"}
    val["dataset"] = {**doc["dataset"], "seed": doc["dataset"]["seed"] + 1000}
    sweep = dict(doc["sweep"])
    for path, value in doc["sweep"].items():
        factors = WIDEN.get(path.split(".")[-1])
        if factors is not None and isinstance(value, dict) and "min" in value:
            sweep[path] = {**value, "min": value["min"] * factors[0]}
            sweep[path]["max"] = value["max"] * factors[1]
    sweep["slip.slip_percent"] = {"min": 0.5, "max": 4.0}
    sweep["noise.snr_db"] = {"min": -10.0, "max": 20.0}
    sweep["sampling.duration_s"] = {"choices": [1.0, 2.0]}
    val["sweep"] = sweep
    val["classes"] = [{**c, "count": 60} for c in doc["classes"]]
    return val


def features(folder: Path, decimations: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    data = load(folder)
    ok = data.labels[data.labels["status"] == "ok"]
    tasks = [
        FeatureTask(
            np.asarray(data.signal(int(i)), dtype=np.float64),
            float(data.fs_hz),
            case_frequencies(row),
            decimations,
            FeatureDefinition(),
        )
        for i, row in ok.iterrows()
    ]
    vectors = compute_features(tasks, workers=2, progress=True)
    x = np.array([v for per in vectors for v in per])
    y = np.array([str(k) for k in ok["fault_kind"] for _ in decimations])
    return x, y


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--spec", type=Path, default=SPEC)
    ap.add_argument("--train-dataset", type=Path, default=None, help="the spec's dataset")
    ap.add_argument("--workdir", type=Path, default=Path("sim_to_real_selection"))
    args = ap.parse_args()
    doc = tomllib.loads(args.spec.read_text())
    spec = train_spec_from_dict(doc)
    decimations = tuple(spec.decimation(fs) for fs in spec.feature_fs_hz)
    train_dir = args.train_dataset or args.workdir / "train.dataset"
    generate(spec.dataset, train_dir, workers=2, progress=True)
    val_spec = train_spec_from_dict(validation_document(doc)).dataset
    generate(val_spec, args.workdir / "validation.dataset", workers=2, progress=True)
    x, y = features(train_dir, decimations)
    v, vy = features(args.workdir / "validation.dataset", decimations)
    all_names = feature_names(FeatureDefinition())
    rows = []
    for group, options in GROUPS.items():
        names = feature_names(FeatureDefinition(**options))
        idx = np.array([all_names.index(n) for n in names])
        for c in GRID_C:
            clf = fit_classifier(x[:, idx], y, names, regularisation_c=c)
            pred = clf.predict(v[:, idx])
            rec = {k: float(np.mean(pred[vy == k] == k)) for k in CLASSES}
            rows.append((float(np.mean(list(rec.values()))), group, c, len(names), rec))
    print(f"\n{'groups':<22} {'C':>5} {'F':>3}  balanced  none inner outer ball")
    for ba, group, c, f, rec in rows:
        r = " ".join(f"{rec[k]:.2f}" for k in CLASSES)
        print(f"{group:<22} {c:5g} {f:3d}  {ba:.3f}     {r}")
    best = max(r[0] for r in rows)
    near = [r for r in rows if r[0] >= best - 0.005]
    choice = min(near, key=lambda r: (r[3], r[2]))
    score = f"validation balanced accuracy {choice[0]:.3f}"
    print(f"\nchoice: {choice[1]}, C = {choice[2]:g} ({score})")


if __name__ == "__main__":
    main()
