"""Sim-to-real: a classifier trained only on simulated signals, tested on the CWRU records.

Trains the model of ``examples/cwru_sim2real.toml`` (or loads one with ``--model``) and
classifies every record of ``cwru_labels.csv`` (the channel next to the faulty bearing, that
bearing's geometry, the stored speed checked against the signal, as ``gearsim diagnose``
does), whole and in 1 s segments. Prints the confusion matrices, per-class recall and the
balanced accuracy, the figures by fault size, load and end, the rule-based verdict on the
same records, and an upper bound: the same features and classifier trained on the real
records of the other loads (leave one load out). No real record enters the simulated
model's training or selection. Asserts nothing.

Run: ``python benchmarks/sim_to_real.py [--model cwru.model | --out cwru.model]
[--data DIR] [--markdown]`` (training: see docs/sim_to_real.md for its time).
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from collections import Counter
from pathlib import Path

import numpy as np

from cwru_benchmark import outcome
from gearsim.diagnostics import bearing_preset, bearing_verdict
from gearsim.io.recordings import read_recording
from gearsim.learn import load_model, model_verdict, signal_features, train
from real_data import real_data_folder
from tables import print_table

BEARINGS = {"DE": "skf6205", "FE": "skf6203"}
CLASSES = ("none", "inner", "outer", "ball")
FAULTS = ("inner", "outer", "ball")
RULE_NAMES = ("none", "inner", "outer", "ball", "cage", "uncertain")
SPEC = Path(__file__).resolve().parents[1] / "examples" / "cwru_sim2real.toml"
SEGMENT_S = 1.0


def recall(truth: list[str], pred: list[str], cls: str) -> float:
    """Share of the records of class ``cls`` named ``cls`` (NaN when there is none)."""
    sel = [p for t, p in zip(truth, pred, strict=True) if t == cls]
    return float(np.mean([p == cls for p in sel])) if sel else float("nan")


def balanced(truth: list[str], pred: list[str], classes: tuple[str, ...] = FAULTS) -> float:
    """Mean recall over ``classes`` [-]."""
    return float(np.nanmean([recall(truth, pred, c) for c in classes]))


def graded_balanced(results: list[dict], key: str) -> tuple[float, dict[str, str]]:
    """Balanced accuracy over the faults scored as the CWRU benchmark scores
    (``cwru_benchmark.outcome``: a record graded not diagnosable, N, is right when no fault
    is named), and each class's share."""
    shares, recalls = {}, []
    for cls in FAULTS:
        sel = [r for r in results if r["fault"] == cls]
        k = sum(outcome(r, r[key]) == "right" for r in sel)
        shares[cls] = f"{k} of {len(sel)}"
        recalls.append(k / len(sel))
    return float(np.mean(recalls)), shares


def _pct(x: float) -> str:
    return "-" if not np.isfinite(x) else f"{100 * x:.0f} %"


def _share(truth: list[str], pred: list[str]) -> str:
    k = sum(t == p for t, p in zip(truth, pred, strict=True))
    return f"{k} of {len(truth)}"


def _segments(x: np.ndarray, fs: float) -> list[np.ndarray]:
    n = round(SEGMENT_S * fs)
    return [x[i : i + n] for i in range(0, x.size - n + 1, n)]


def evaluate(folder: Path, model) -> list[dict]:
    """Per record: truth, rule verdict, model verdict and probabilities, segment verdicts,
    features of the record and of its segments (for the leave-one-load-out bound)."""
    rows = list(csv.DictReader((folder / "cwru_labels.csv").open()))
    out = []
    for row in rows:
        fs = float(row["fs_hz"])
        rec = read_recording(folder / "cwru" / row["file"], channel=row["end"], fs=fs)
        geom = bearing_preset(BEARINGS[row["end"]])
        x = np.asarray(rec.signal, dtype=np.float64)
        t0 = time.perf_counter()
        rule = bearing_verdict(x, fs, rec.shaft_hz, geom, trust_speed=False)
        rule_s = time.perf_counter() - t0
        freqs = rule.frequencies  # the stored speed checked against the signal
        mv = model_verdict(model, x, fs, freqs)
        segs = _segments(x, fs)
        seg_features = [signal_features(s, fs, freqs, model.definition) for s in segs]
        seg_pred = [str(model.classifier.predict(f)) for f in seg_features]
        out.append(
            {
                **row,
                "rule": rule.verdict,
                "rule_s": rule_s,
                "model": mv.verdict,
                "p": mv.probabilities[mv.verdict],
                "model_s": mv.elapsed_s,
                "duration_s": x.size / fs,
                "features": signal_features(x, fs, freqs, model.definition),
                "seg_features": seg_features,
                "seg_pred": seg_pred,
            }
        )
    return out


def leave_one_load_out(results: list[dict], c: float) -> tuple[list[str], list[str]]:
    """Upper bound: per load, the classifier fitted on the 1 s segments of the records of
    the other loads (their labels known), applied to the records of this load."""
    from sklearn.linear_model import LogisticRegression

    truth, pred = [], []
    for load in sorted({r["load_hp"] for r in results}):
        train_rows = [r for r in results if r["load_hp"] != load]
        x = np.array([f for r in train_rows for f in r["seg_features"]])
        y = np.array([r["fault"] for r in train_rows for _ in r["seg_features"]])
        mean, scale = x.mean(axis=0), x.std(axis=0)
        scale = np.where(scale > 1e-12, scale, 1.0)
        fit = LogisticRegression(C=c, max_iter=5000, class_weight="balanced", random_state=0)
        fit.fit((x - mean) / scale, y)
        for r in results:
            if r["load_hp"] == load:
                truth.append(r["fault"])
                pred.append(str(fit.predict(((r["features"] - mean) / scale)[None])[0]))
    return truth, pred


def confusion(title: str, truth, pred, columns, md: bool) -> None:
    counts = Counter(zip(truth, pred, strict=True))
    print_table(
        title + " (rows: fault, columns: named)",
        ["fault", *columns],
        [[t, *[str(counts[t, c]) for c in columns]] for t in CLASSES if t in truth],
        md,
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", type=Path, default=None, help="folder with cwru_labels.csv")
    ap.add_argument("--model", type=Path, default=None, help="a trained model file")
    ap.add_argument("--spec", type=Path, default=SPEC, help="training spec (without --model)")
    ap.add_argument("--out", type=Path, default=Path("cwru.model"), help="model to write")
    ap.add_argument("--markdown", action="store_true", help="print the tables as Markdown")
    args = ap.parse_args()
    folder = args.data or real_data_folder() or Path("../shared/data/real")
    if not (folder / "cwru_labels.csv").is_file():
        raise SystemExit(f"error: {folder / 'cwru_labels.csv'} not found (pass --data DIR)")
    if args.model is None:
        t0 = time.perf_counter()
        summary = train(args.spec, args.out, progress=True)
        print(f"trained {summary!r}; wall {time.perf_counter() - t0:.0f} s", file=sys.stderr)
        print(
            f"training: {summary.wall_s:.0f} s (simulation {summary.simulate_s:.0f} s, "
            f"features {summary.features_s:.0f} s, fit {summary.fit_s:.1f} s)"
        )
        args.model = args.out
    model = load_model(args.model)
    print(f"model: {model!r}")
    results = evaluate(folder, model)
    md = args.markdown
    print_table(
        "Every record",
        ["file", "fault", "size [in]", "end", "load [HP]", "rule", "model", "p", "segments"],
        [
            [
                r["file"], r["fault"], r["size_in"] or "-", r["end"], r["load_hp"], r["rule"],
                r["model"], f"{r['p']:.2f}",
                f"{sum(s == r['fault'] for s in r['seg_pred'])}/{len(r['seg_pred'])}",
            ]
            for r in results
        ],
        md,
    )  # fmt: skip
    truth = [r["fault"] for r in results]
    model_pred = [r["model"] for r in results]
    rule_pred = [r["rule"] for r in results]
    seg_truth = [r["fault"] for r in results for _ in r["seg_pred"]]
    seg_pred = [s for r in results for s in r["seg_pred"]]
    lolo_truth, lolo_pred = leave_one_load_out(results, c=1.0)
    confusion("Model, per record", truth, model_pred, CLASSES, md)
    confusion("Model, per 1 s segment", seg_truth, seg_pred, CLASSES, md)
    confusion("Rule-based verdict, per record", truth, rule_pred, RULE_NAMES, md)
    confusion("Upper bound (leave one load out), per record", lolo_truth, lolo_pred, CLASSES, md)
    methods = {
        "model (simulated training only), per record": (truth, model_pred),
        "model, per 1 s segment": (seg_truth, seg_pred),
        "rule-based verdict, per record": (truth, rule_pred),
        "real-trained, leave one load out, per record": (lolo_truth, lolo_pred),
    }
    print_table(
        "Recall and balanced accuracy",
        ["method", "none", "inner", "outer", "ball", "balanced (inner/outer/ball)"],
        [
            [name, *[_pct(recall(t, p, c)) for c in CLASSES], _pct(balanced(t, p))]
            for name, (t, p) in methods.items()
        ],
        md,
    )
    graded = []
    for name, key in (("model, per record", "model"), ("rule-based verdict", "rule")):
        score, shares = graded_balanced(results, key)
        graded.append([name, *shares.values(), _pct(score)])
    print_table(
        "Scored as the CWRU benchmark scores: a record graded not diagnosable (N, Smith & "
        "Randall 2015) is right when named its fault or none",
        ["method", "inner", "outer", "ball", "balanced"],
        graded,
        md,
    )
    groups = []
    for key, name in (("size_in", "size [in]"), ("load_hp", "load [HP]"), ("end", "end")):
        for value in sorted({r[key] for r in results if r["fault"] != "none"}):
            sel = [r for r in results if r[key] == value and r["fault"] != "none"]
            t = [r["fault"] for r in sel]
            groups.append(
                [
                    f"{name} {value}",
                    _share(t, [r["model"] for r in sel]),
                    _share(t, [r["rule"] for r in sel]),
                    _pct(balanced(t, [r["model"] for r in sel])),
                ]
            )
    print_table(
        "Fault records named right, by group",
        ["group", "model", "rule", "model balanced"],
        groups,
        md,
    )
    healthy = [r for r in results if r["fault"] == "none"]
    for r in healthy:
        print(
            f"\nhealthy record {r['file']}: model {r['model']}, rule {r['rule']}, segments "
            f"{dict(Counter(r['seg_pred']))}"
        )
    ten = [r["model_s"] for r in results if r["duration_s"] >= 10.0]
    rule_s = sorted(r["rule_s"] for r in results)
    print(
        f"\nmodel time per record (features and probabilities; records of 10 s or more: "
        f"{len(ten)}): median {np.median(ten):.3f} s, longest {max(ten):.3f} s; rule-based "
        f"verdict (which also checks the speed the model uses): median "
        f"{rule_s[len(rule_s) // 2]:.2f} s, longest {rule_s[-1]:.2f} s"
    )


if __name__ == "__main__":
    main()
