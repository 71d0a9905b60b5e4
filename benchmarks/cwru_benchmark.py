"""The automatic verdict on every record of the CWRU development set (``cwru_labels.csv``).

Each record gets the verdict that ``gearsim diagnose FILE --fs FS --channel END --bearing-type
skf6205|skf6203`` gives: the channel next to the faulty bearing, that bearing's geometry, the
stored speed checked against the signal. Prints the verdict of every record, the totals by
fault, end, load and Smith & Randall (2015) grade, the confusion matrix, the figures the
diagnostics guide states, and the records whose verdict changed against the previous release
(``cwru_verdicts_5908b98.csv`` beside this script). Asserts nothing.

Scoring: a record of a race fault is right when its family is named; a record graded N
(not diagnosable by the benchmark's methods, Smith & Randall 2015, Appendix B) is right when
it is named its family, ``uncertain`` or ``none``; on ball and N-graded records a name of
another family is a wrong name. ``uncertain`` on a Y- or P-graded race record is a miss.

Run: ``python benchmarks/cwru_benchmark.py [--data DIR] [--markdown]`` (about a minute).
"""

from __future__ import annotations

import argparse
import csv
import time
from collections import Counter
from pathlib import Path

from gearsim.diagnostics import bearing_verdict
from gearsim.io.recordings import read_recording, resolve_bearing
from real_data import real_data_folder
from tables import print_table

FAMILIES = ("none", "outer", "inner", "ball", "cage", "uncertain")
BEARINGS = {"DE": "skf6205", "FE": "skf6203"}
REFERENCE = Path(__file__).with_name("cwru_verdicts_5908b98.csv")


def diagnose(folder: Path, row: dict[str, str]) -> tuple[str, float]:
    """(verdict, seconds) of one record, as ``gearsim diagnose`` computes it."""
    rec = read_recording(folder / "cwru" / row["file"], channel=row["end"], fs=float(row["fs_hz"]))
    geom, _ = resolve_bearing(
        rec,
        preset=BEARINGS[row["end"]],
        n_balls=None,
        ball_diameter_m=None,
        pitch_diameter_m=None,
        contact_angle_deg=0.0,
    )
    t0 = time.perf_counter()
    v = bearing_verdict(rec.signal, rec.fs_hz, rec.shaft_hz, geom, trust_speed=False)
    return v.verdict, time.perf_counter() - t0


def outcome(row: dict[str, str], verdict: str) -> str:
    """``right``, ``miss`` (uncertain or none where a name was due) or ``wrong`` (another name)."""
    fault, grade = row["fault"], row["sr2015_grade"]
    if verdict == fault:
        return "right"
    if verdict in ("outer", "inner", "ball", "cage"):
        return "wrong"
    if fault == "none" or grade.startswith("N"):
        return "right"
    return "miss"


def _share(rows: list[tuple[dict[str, str], str]]) -> str:
    n = len(rows)
    k = sum(outcome(r, v) == "right" for r, v in rows)
    return f"{k} of {n} ({100.0 * k / n:.0f} %)" if n else "-"


def summary(results: list[tuple[dict[str, str], str]]) -> list[tuple[str, str]]:
    """The figures of the diagnostics guide: (what, value)."""
    race = [(r, v) for r, v in results if r["fault"] in ("outer", "inner")]
    graded = [(r, v) for r, v in race if r["sr2015_grade"][:1] in ("Y", "P")]
    ball_or_n = [
        (r, v) for r, v in results if r["fault"] == "ball" or r["sr2015_grade"].startswith("N")
    ]
    wrong = sum(outcome(r, v) == "wrong" for r, v in ball_or_n)
    ball = [(r, v) for r, v in results if r["fault"] == "ball"]
    ball_yp = [(r, v) for r, v in ball if r["sr2015_grade"][:1] in ("Y", "P")]
    healthy = [v for r, v in results if r["fault"] == "none"]
    return [
        ("race faults, Y/P-graded (named right)", _share(graded)),
        ("race faults, all (N-graded: uncertain or none right)", _share(race)),
        (
            "race faults named their family",
            f"{sum(v == r['fault'] for r, v in race)} of {len(race)}",
        ),
        ("race faults, drive end", _share([(r, v) for r, v in race if r["end"] == "DE"])),
        ("race faults, fan end", _share([(r, v) for r, v in race if r["end"] == "FE"])),
        ("wrong names on ball and N-graded records", f"{wrong} of {len(ball_or_n)}"),
        ("ball records named ball", f"{sum(v == 'ball' for _, v in ball)} of {len(ball)}"),
        (
            "ball records, Y/P-graded, named ball",
            f"{sum(v == 'ball' for _, v in ball_yp)} of {len(ball_yp)}",
        ),
        ("healthy record", ", ".join(healthy) or "-"),
    ]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", type=Path, default=None, help="folder with cwru_labels.csv")
    ap.add_argument("--markdown", action="store_true", help="print the tables as Markdown")
    args = ap.parse_args()
    folder = args.data or real_data_folder() or Path("../shared/data/real")
    labels = folder / "cwru_labels.csv"
    if not labels.is_file():
        raise SystemExit(f"error: {labels} not found (pass --data DIR or set GEARSIM_REAL_DATA)")
    rows = list(csv.DictReader(labels.open()))
    reference = {}
    if REFERENCE.is_file():
        reference = {r["file"]: r["verdict"] for r in csv.DictReader(REFERENCE.open())}
    results: list[tuple[dict[str, str], str]] = []
    times = []
    for row in rows:
        verdict, seconds = diagnose(folder, row)
        results.append((row, verdict))
        times.append(seconds)
    md = args.markdown
    print_table(
        "Every record",
        ["file", "fault", "size [in]", "end", "load [HP]", "grade", "verdict", "outcome"],
        [
            [
                r["file"],
                r["fault"],
                r["size_in"],
                r["end"],
                r["load_hp"],
                r["sr2015_grade"] or "-",
                v,
                outcome(r, v),
            ]
            for r, v in results
        ],
        md,
    )
    groups = []
    for key, name in (("fault", "fault"), ("end", "end"), ("load_hp", "load [HP]")):
        for value in sorted({r[key] for r, _ in results}):
            sel = [(r, v) for r, v in results if r[key] == value]
            groups.append([f"{name} {value}", _share(sel)])
    for grade in ("Y", "P", "N"):
        sel = [(r, v) for r, v in results if r["sr2015_grade"].startswith(grade)]
        groups.append([f"grade {grade}", _share(sel)])
    print_table("Right by group", ["group", "right"], groups, md)
    truth = ("none", "outer", "inner", "ball")
    counts = Counter((r["fault"], v) for r, v in results)
    print_table(
        "Confusion matrix (rows: fault, columns: verdict)",
        ["fault", *FAMILIES],
        [[t, *[str(counts[t, c]) for c in FAMILIES]] for t in truth],
        md,
    )
    print_table("Summary", ["figure", "value"], [list(x) for x in summary(results)], md)
    changed = [
        [r["file"], reference[r["file"]], v, outcome(r, reference[r["file"]]), outcome(r, v)]
        for r, v in results
        if r["file"] in reference and reference[r["file"]] != v
    ]
    print_table(
        f"Changed against 5908b98 ({len(changed)} records)",
        ["file", "5908b98", "now", "was", "is"],
        changed,
        md,
    )
    times.sort()
    print(
        f"\nverdict time per record: median {times[len(times) // 2]:.2f} s, "
        f"longest {times[-1]:.2f} s ({len(times)} records)"
    )


if __name__ == "__main__":
    main()
