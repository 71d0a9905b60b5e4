"""Simulated against measured CWRU records: the four comparison figures of the docs.

Simulates the CWRU drive-end cases at 1 HP, normal, IR007, OR007@6 and B007 (0.007 in =
0.178 mm spalls; the outer-race one centred in the load zone, 6:00), at a shaft speed of
29.53 Hz (1772 rpm) and a load of 1 hp at that speed (4.02 N m), 2 s long, with the
accelerometer on the faulty bearing, and compares each with the measured record
(``gearsim.diagnostics.comparison.compare_recordings``): PSDs and squared envelope spectra at
12 kHz, in m/s^2, the fault lines marked. Writes one figure per case and ``summary.json``
(the numbers of every case) into ``--out-dir``, and prints a table.

The simulated records are sampled at ``--fs`` (default 12 kHz, the records' rate; the model
has no anti-aliasing filter, so a machine with resonances above 6 kHz, as the UNSW rig's
15.7 kHz casing, is better sampled at 48 kHz and brought to 12 kHz by the comparison's
polyphase resampler, as a data acquisition's analogue filter would).

Run (the docs figures)::

    python benchmarks/compare_figures.py --preset cwru

and on another machine, e.g. the UNSW rig with the SKF 6205 as a stand-in (figures not for
the docs)::

    python benchmarks/compare_figures.py --preset unsw --set bearings.2.preset=skf6205 \\
        --fs 48000 --out-dir /tmp/compare-standin

Each case takes a few seconds of simulation. ``--fault-bearing`` names the bearing that
carries the spall and the sensor (default: the preset's ``fault.bearing``); every ``--set``
is applied last, over the case's own settings; ``--band LOW HIGH`` demodulates both envelope
spectra in that band instead of the whole one.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path
from typing import Any

from real_data import real_data_folder

SHAFT_HZ = 29.53  # CWRU 1 HP: 1772 rpm
LOAD_W = 745.7  # 1 hp [W]
FAULT_WIDTH_M = 0.007 * 25.4e-3  # 0.007 in = 0.1778 mm
DURATION_S = 2.0
COMPARE_FS_HZ = 12_000.0

# case -> (fault kind, extra config changes, measured records in order of preference)
CASES: dict[str, tuple[str, dict[str, Any], tuple[str, ...]]] = {
    "normal": ("none", {}, ("cwru/normal_1_98.mat", "cwru/normal_0_97.mat")),
    "ir007": ("inner", {}, ("cwru/12k_Drive_End_IR007_1_106.mat",)),
    "or007_6": ("outer", {"fault.position_deg": 0.0}, ("cwru/12k_Drive_End_OR007@6_1_131.mat",)),
    "b007": ("ball", {}, ("cwru/12k_Drive_End_B007_1_119.mat",)),
}
TITLES = {
    "normal": "normal",
    "ir007": "inner race 0.007 in (IR007)",
    "or007_6": "outer race 0.007 in at 6:00 (OR007@6)",
    "b007": "ball 0.007 in (B007)",
}


def case_config(
    preset_name: str, kind: str, extra: dict[str, Any], sets: list[str], fault_bearing: str | None,
    fs_hz: float, seed: int,
) -> Any:  # fmt: skip
    """The configuration of one case: the preset, the CWRU operating point, the fault, --set."""
    from gearsim.cli.common import parse_sets
    from gearsim.config import preset, updated

    base = updated(preset(preset_name), parse_sets(sets))  # e.g. the bearing geometry first
    bearing = fault_bearing if fault_bearing is not None else base.fault.bearing
    if bearing is not None and str(bearing).isdigit():
        bearing = int(bearing)
    # The reference speed that turns the faulty bearing at SHAFT_HZ: on the UNSW gearbox (no
    # ``machine``) bearings 1 and 2 turn with the input shaft (z_gear / z_pinion faster than
    # the reference output shaft); a machine's reference shaft is its motor or rotor shaft.
    ratio = 1.0
    if getattr(base, "machine", None) is None and bearing in (1, 2):
        ratio = base.gears.n_teeth_gear / base.gears.n_teeth_pinion
    changes: dict[str, Any] = {
        "operating.output_speed_hz": SHAFT_HZ / ratio,
        "operating.load_torque_nm": LOAD_W / (2.0 * math.pi * SHAFT_HZ / ratio),
        "sampling.fs_hz": fs_hz,
        "sampling.n_samples": None,
        "sampling.duration_s": DURATION_S,
        "fault.kind": kind,
        "fault.bearing": bearing,
        "sensor.bearing": bearing,
        "sensors": None,
        "seed": seed,
    }
    if kind != "none":
        changes["fault.width_m"] = FAULT_WIDTH_M
    changes.update(extra)
    return updated(updated(base, changes), parse_sets(sets))


def run_case(
    name: str, args: argparse.Namespace, data: Path, work: Path
) -> tuple[dict[str, Any], Any] | None:
    """Simulate one case, compare it with its record; (summary, figure), None without a record."""
    from gearsim.diagnostics.comparison import compare_recordings
    from gearsim.io import read_recording, write_signal
    from gearsim.io.units import acceleration_m_s2
    from gearsim.plotting.comparison import plot_comparison
    from gearsim.simulate import simulate

    kind, extra, records = CASES[name]
    record = next((data / r for r in records if (data / r).is_file()), None)
    if record is None:
        print(f"{name}: no measured record ({', '.join(records)}); skipped", file=sys.stderr)
        return None
    cfg = case_config(args.preset, kind, extra, args.set, args.fault_bearing, args.fs, args.seed)
    path = work / f"{name}.h5"
    write_signal(simulate(cfg), path)
    sim = read_recording(path)
    meas = read_recording(record, channel="DE")
    if sim.shaft_hz is None or abs(sim.shaft_hz / SHAFT_HZ - 1.0) > 1e-6:
        print(f"{name}: the simulated bearing turns at {sim.shaft_hz} Hz", file=sys.stderr)
    result = compare_recordings(
        acceleration_m_s2(sim),
        acceleration_m_s2(meas),
        float(sim.fs_hz),  # type: ignore[arg-type]
        float(meas.fs_hz),  # type: ignore[arg-type]
        frequencies=meas.bearing.frequencies(meas.shaft_hz)  # type: ignore[union-attr]
        if meas.shaft_hz
        else None,
        band_hz=None if args.band is None else tuple(args.band),
    )
    load = meas.record.load_hp if meas.record is not None else None
    other_load = f" ({load} HP: no 1 HP record)" if load is not None and load != 1 else ""
    title = f"{TITLES[name]}: simulated ({args.preset}) against CWRU {record.name}{other_load}"
    fig = plot_comparison(result, title=title)
    return {"case": name, "record": record.name, "preset": args.preset, **result.to_dict()}, fig


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", required=True, help="rig preset (cwru once it exists)")
    ap.add_argument("--set", action="append", default=[], metavar="PATH=VALUE")
    ap.add_argument(
        "--fault-bearing",
        default=None,
        help="1..4 or the machine's name, DE (default the preset's)",
    )
    ap.add_argument("--fs", type=float, default=12_000.0, help="simulated sampling rate [Hz]")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--band", type=float, nargs=2, metavar=("LOW", "HIGH"), default=None,
        help="band both envelope spectra demodulate [Hz] (default the whole band)",
    )  # fmt: skip
    ap.add_argument("--data", type=Path, default=None, help="the real recordings folder")
    ap.add_argument(
        "--out-dir", type=Path, default=Path(__file__).parents[1] / "docs" / "figures" / "compare"
    )
    ap.add_argument("--cases", nargs="*", default=list(CASES), choices=list(CASES))
    args = ap.parse_args()
    data = args.data or real_data_folder()
    if data is None or not data.is_dir():
        sys.exit("no real recordings folder: pass --data DIR or set GEARSIM_REAL_DATA")

    import matplotlib.pyplot as plt

    from gearsim.atomic_files import atomic_savefig, atomic_write_text

    args.out_dir.mkdir(parents=True, exist_ok=True)
    summaries = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.cases:
            done = run_case(name, args, data, Path(tmp))
            if done is None:
                continue
            summary, fig = done
            out = args.out_dir / f"compare_{name}.png"
            atomic_savefig(fig, out, dpi=90)
            plt.close(fig)
            summaries.append(summary)
            lines = {ln["label"]: ln for ln in summary["lines"]}
            prom = "  ".join(
                f"{k} {lines[k]['simulated_db']:.1f}/{lines[k]['measured_db']:.1f}"
                for k in ("BPFO", "BPFI", "2xBSF")
                if k in lines
            )
            s = summary
            print(
                f"{name:<8} {s['record']:<36} RMS {s['simulated']['rms']:.3g}/"
                f"{s['measured']['rms']:.3g} m/s^2  LSD {s['log_spectral_distance_db']:.1f} dB "
                f"(level {s['level_offset_db']:+.1f}, shape {s['shape_distance_db']:.1f})  "
                f"SES prominence sim/meas dB: {prom}  -> {out}"
            )
    atomic_write_text(args.out_dir / "summary.json", json.dumps(summaries, indent=1) + "\n")


if __name__ == "__main__":
    main()
