"""Speed of the machines as data: CWRU's rig at 12 kHz, and the paper case against a baseline.

    python benchmarks/bench_rigs.py [--baseline-src /path/to/older/checkout/src]

Each figure is the CPU time of ``solve`` (start-up and compilation excluded) in a fresh
process with one thread, the best of the rounds, the sides interleaved round by round:
- ``cwru``: 10 s of signal at 12 kHz, outer-race fault at the drive end, as x real time;
- the ``unsw`` paper case (outer-race fault, 65,536 samples at 48 kHz) of this checkout and,
  with ``--baseline-src``, of another checkout's sources run by this interpreter, as the
  ratio of their times. Prints figures; asserts nothing.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

ONE_THREAD = {"NUMBA_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}

_SOLVE = r"""
import json, sys, time
from gearsim.config import preset, updated
from gearsim.model.compile import compile_model
from gearsim.integrate.solve import solve
name, changes, repeats = sys.argv[1], json.loads(sys.argv[2]), int(sys.argv[3])
model = compile_model(updated(preset(name), changes))
solve(model)  # compile or load the kernels
times = []
for _ in range(repeats):
    t0 = time.process_time()
    solve(model)
    times.append(time.process_time() - t0)
print(json.dumps(times))
"""

CASES = {
    "cwru, 10 s at 12 kHz": ("cwru", {"fault.kind": "outer", "sampling.duration_s": 10.0}, 10.0),
    "unsw paper case": ("unsw", {"fault.kind": "outer"}, 65536 / 48000),
}


def _times(src: str | None, name: str, changes: dict, repeats: int) -> list[float]:
    env = {**os.environ, **ONE_THREAD}
    if src is not None:
        env["PYTHONPATH"] = src
    out = subprocess.run(
        [sys.executable, "-c", _SOLVE, name, json.dumps(changes), str(repeats)],
        capture_output=True,
        text=True,
        env=env,
        check=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline-src", default=None, help="another checkout's src folder")
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    sides = [("this", None, label) for label in CASES]
    if args.baseline_src:
        sides.append(("baseline", args.baseline_src, "unsw paper case"))
    times: dict[tuple[str, str], list[float]] = {(s, label): [] for s, _, label in sides}
    for _ in range(args.rounds):
        for side, src, label in sides:
            name, changes, _ = CASES[label]
            times[(side, label)] += _times(src, name, changes, 2)
    for (side, label), values in times.items():
        seconds = CASES[label][2]
        best = min(values)
        print(f"{side:8s} {label:22s} best {best:.4f} s CPU; {seconds / best:6.1f}x real time")
    if args.baseline_src:
        ratio = min(times[("baseline", "unsw paper case")]) / min(
            times[("this", "unsw paper case")]
        )
        print(f"unsw paper case: this checkout runs at {ratio:.3f}x the baseline's speed")


if __name__ == "__main__":
    main()
