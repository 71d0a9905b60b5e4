"""Choose the feature groups and the regularisation of the sim-to-real model on simulated
signals only: train on the example spec's dataset, validate on a shifted simulated domain.

The validation set is the example spec (``examples/cwru_sim2real.toml``) with another seed
and its randomised ranges widened beyond the training ones: housing stiffness x0.7-1.4
(resonance about x0.84-1.18), housing damping x0.7-1.5, pedestal stiffness x0.7-1.4, shaft
speed x0.75-1.15, slip up to 4 %, SNR down to -10 dB, records of 1 and 2 s. Each candidate
(feature groups x C) is fitted on the training features and scored by its balanced accuracy
over the four classes on the validation features, at 48 and 12 kHz. No fault record is
read. Prints the grid and the choice (the best score; ties within 0.005 go to the fewer
features, then the smaller C).

With ``--validation-background`` every validation record gets a segment of the measured
healthy record under it before its features, as ``[model.background]`` does in training
(``gearsim.learn.background.mix_background``, the ratio range of the background table),
from its own random stream. The table is the ``--spec``'s own, else
``--background-spec``'s (default ``examples/cwru_sim2real_background.toml``). Where the
``--spec`` has a ``[model.background]`` (the background example), the training features
get it too. The healthy record is split in two halves: the validation records are mixed
from the second half only and, here, the training records from the first half only, so no
validation record carries a stretch of the background that a training record holds (a
``none`` validation record is otherwise the training background itself where the
background dominates). ``gearsim train`` mixes from the whole record.

Run: ``python benchmarks/sim_to_real_selection.py [--spec TOML] [--validation-background]
[--train-dataset DIR] [--workdir DIR]`` (about 5 minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import tomllib
from pathlib import Path

import numpy as np

from gearsim.dataset import generate, load
from gearsim.learn.background import BackgroundSpec, load_background, mix_background
from gearsim.learn.classifier import CLASSES, fit_classifier
from gearsim.learn.features import FeatureDefinition, feature_names
from gearsim.learn.spec import train_spec_from_dict
from gearsim.learn.trainer import _BACKGROUND_STREAM
from gearsim.learn.training_set import FeatureTask, case_frequencies, compute_features

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SPEC = EXAMPLES / "cwru_sim2real.toml"
BACKGROUND_SPEC = EXAMPLES / "cwru_sim2real_background.toml"
#: Stream of the validation set's background draws (the training's is _BACKGROUND_STREAM).
VALIDATION_STREAM = 0xB7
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


#: A background to mix: per bearing its channel, the ratio range, the seed and the stream.
Mix = tuple[dict[int, np.ndarray], tuple[float, float], int, int]


def background_halves(
    spec: BackgroundSpec, fs_hz: float
) -> tuple[dict[int, np.ndarray], dict[int, np.ndarray]]:
    """The healthy record's channels at ``fs_hz``, cut in a first and a second half."""
    full = load_background(spec, fs_hz)
    first = {k: v[: v.size // 2] for k, v in full.items()}
    second = {k: v[v.size // 2 :] for k, v in full.items()}
    return first, second


def features(
    folder: Path, decimations: tuple[int, ...], mix: Mix | None = None
) -> tuple[np.ndarray, np.ndarray]:
    data = load(folder)
    ok = data.labels[data.labels["status"] == "ok"]

    def record(case: int, row) -> np.ndarray:
        x = np.asarray(data.signal(case), dtype=np.float64)
        if mix is None:
            return x
        background, ratio_db, seed, stream = mix
        rng = np.random.default_rng([seed, case, stream])
        return mix_background(x, background[int(row["sensor_bearing"])], ratio_db, rng)

    tasks = [
        FeatureTask(
            record(int(i), row),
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
    ap.add_argument(
        "--validation-background",
        action="store_true",
        help="mix the healthy record's second half under every validation record",
    )
    ap.add_argument(
        "--background-spec",
        type=Path,
        default=BACKGROUND_SPEC,
        help="spec whose [model.background] is used when --spec has none",
    )
    args = ap.parse_args()
    doc = tomllib.loads(args.spec.read_text())
    spec = train_spec_from_dict(doc, base_dir=args.spec.parent)
    decimations = tuple(spec.decimation(fs) for fs in spec.feature_fs_hz)
    train_dir = args.train_dataset or args.workdir / "train.dataset"
    generate(spec.dataset, train_dir, workers=2, progress=True)
    val_doc = validation_document(doc)
    val_spec = train_spec_from_dict(val_doc).dataset
    generate(val_spec, args.workdir / "validation.dataset", workers=2, progress=True)
    train_mix = val_mix = None
    background = spec.background
    if background is None and args.validation_background:
        bdoc = tomllib.loads(args.background_spec.read_text())
        background = train_spec_from_dict(bdoc, base_dir=args.background_spec.parent).background
        if background is None:
            ap.error(f"{args.background_spec} has no [model.background]")
    if background is not None:
        first, second = background_halves(background, spec.dataset_fs_hz)
        seed = int(doc["dataset"]["seed"])
        if spec.background is not None:
            train_mix = (first, spec.background.ratio_db, seed, _BACKGROUND_STREAM)
        if args.validation_background:
            val_seed = int(val_doc["dataset"]["seed"])
            val_mix = (second, background.ratio_db, val_seed, VALIDATION_STREAM)
    print(
        f"training background: {'first half' if train_mix else 'none'}; "
        f"validation background: {'second half' if val_mix else 'none'}"
    )
    x, y = features(train_dir, decimations, train_mix)
    v, vy = features(args.workdir / "validation.dataset", decimations, val_mix)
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
