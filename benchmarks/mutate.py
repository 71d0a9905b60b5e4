"""How many deliberate bugs do the quick tests catch? A fixed list of mutations, one at a time.

Each mutation is data: the file, the exact text it replaces (which must occur as often as
stated, or the entry is reported stale), the new text, what the bug means, and the quick tests
that should catch it. The script copies the checkout (tracked and untracked files that git
does not ignore) to a temporary folder, checks that the listed tests pass there unmutated,
then applies each mutation to the copy alone, runs its tests (``-x``, without the slow ones),
restores the file (with its time stamp, so that numba's cache stays valid) and reports
caught or not caught. The checkout itself is never written.

A mutation of numba-compiled code (``compiled=True``) runs with a fresh numba cache: numba
checks only the time stamp of a kernel's own file, so a kernel that inlines the mutated
function would otherwise come from the cache unchanged. The others share one cache, filled
by the unmutated run.

The real recordings are passed on as the tests find them (``GEARSIM_REAL_DATA``, else
``../shared/data/real`` beside the checkout); the mutations whose tests need them say so.

Run::

    .venv/bin/python benchmarks/mutate.py              # every mutation (about 15 min on 2 cores)
    .venv/bin/python benchmarks/mutate.py --only 3,4   # some of them
    .venv/bin/python benchmarks/mutate.py --list       # the list, without running

The exit status is 0 when every mutation is caught, 1 otherwise.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from real_data import real_data_folder

ROOT = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Edit:
    """One text replacement in one file of the checkout."""

    path: str
    old: str
    new: str
    count: int = 1  # occurrences of ``old`` in the file, all replaced


@dataclass(frozen=True)
class Mutation:
    """A deliberate bug and the quick tests that should catch it."""

    number: int
    description: str
    edits: tuple[Edit, ...]
    tests: tuple[str, ...]
    compiled: bool = False  # touches numba-compiled code: fresh numba cache
    real_data: bool = False  # its catching tests read the real recordings
    note: str = ""


def _m(number, description, edits, tests, **kw) -> Mutation:
    if isinstance(edits, Edit):
        edits = (edits,)
    return Mutation(number, description, tuple(edits), tuple(tests.split()), **kw)


FORCES = "src/gearsim/model/forces.py"
MODELS = "src/gearsim/config/models.py"
KINEMATICS = "src/gearsim/physics/bearing_kinematics.py"

MUTATIONS: tuple[Mutation, ...] = (
    # 1-26: the mutations of the test-suite audit of 5908b98, in its order.
    _m(
        1,
        "Hertz fast path: delta^1.5 -> delta^1.4",
        Edit(
            "src/gearsim/physics/hertz.py",
            "return hertz_constant * deflection_m * math.sqrt(deflection_m)",
            "return hertz_constant * deflection_m**1.4",
        ),
        "tests/physics tests/integrate/test_kernels.py tests/integrate/test_fault_branches.py",
        compiled=True,
    ),
    _m(
        2,
        "reference bearing_force_n: exponent 1.5 -> 1.4",
        Edit("src/gearsim/physics/hertz.py", "None) ** 1.5", "None) ** 1.4", count=2),
        "tests/physics tests/integrate/test_kernels.py",
    ),
    _m(
        3,
        "34-DOF forces: spall correction sign flipped (the spall pushes)",
        Edit(
            FORCES,
            "extra = _hertz(delta - depth[j], kb, 1.5)",
            "extra = _hertz(delta + depth[j], kb, 1.5)",
        ),
        "tests/integrate/test_fault_branches.py",
        compiled=True,
    ),
    _m(
        4,
        "the spall pushes instead of relieving the contact (the one force field every stepper "
        "uses), against the physics test of its direction alone",
        Edit(
            FORCES,
            "extra = _hertz(delta - depth[j], kb, 1.5)",
            "extra = _hertz(delta + depth[j], kb, 1.5)",
        ),
        "tests/integrate/test_fault_branches.py::test_a_spall_lowers_the_load_of_the_ball_on_it",
        compiled=True,
    ),
    _m(
        5,
        "BPFO without cos alpha",
        Edit(
            KINEMATICS,
            "bpfo_hz=n_balls * ftf,",
            "bpfo_hz=0.5 * n_balls * shaft_hz * (1.0 - ball_diameter_m / pitch_diameter_m),",
        ),
        "tests/physics/test_bearing_kinematics.py tests/diagnostics/test_fault_frequencies.py",
    ),
    _m(
        6,
        "BSF without cos alpha",
        Edit(
            KINEMATICS,
            "    return 0.5 * shaft_speed_hz * pitch_diameter_m / ball_diameter_m",
            "    ratio = ball_diameter_m / pitch_diameter_m\n"
            "    return 0.5 * shaft_speed_hz * pitch_diameter_m / ball_diameter_m",
        ),
        "tests/physics/test_bearing_kinematics.py",
    ),
    _m(
        7,
        "spall sagitta sign (ball - sign x race)",
        Edit(
            "src/gearsim/physics/spall.py",
            "depth = ball + race_sign * race",
            "depth = ball - race_sign * race",
        ),
        "tests/physics/test_spall.py",
        compiled=True,
    ),
    _m(
        8,
        "outer-race spall arc with the inner-race radius",
        Edit(
            "src/gearsim/model/fault_kinds.py",
            "    r_o = ctx.race_radii_m[1]\n"
            "    track = ContactTrack(1.0, 0.0, -ctx.position_rad, 0.0, r_o, r_o, -1.0)",
            "    r_i, r_o = ctx.race_radii_m\n"
            "    track = ContactTrack(1.0, 0.0, -ctx.position_rad, 0.0, r_i, r_o, -1.0)",
        ),
        "tests/validation/test_sawalhi_randall_2008_signatures.py::"
        "test_double_impulse_spacing_step_profile",
    ),
    _m(
        9,
        "slip spread without the 1/sqrt(2)",
        Edit(
            "src/gearsim/physics/slip.py",
            "sigma_offset = sigma_interval * (2.0 * math.pi / n_balls) / math.sqrt(2.0)",
            "sigma_offset = sigma_interval * (2.0 * math.pi / n_balls)",
        ),
        "tests/physics/test_contact_and_te.py::test_slip_interval_statistics",
    ),
    _m(
        10,
        "envelope not squared (|c| instead of |c|^2)",
        Edit(
            "src/gearsim/diagnostics/envelope.py",
            "sq = c.real**2 + c.imag**2",
            "sq = np.abs(c)",
        ),
        "tests/diagnostics/test_signal_tools.py",
    ),
    _m(
        11,
        "kurtogram: kurtosis offset -2 -> -3",
        Edit(
            "src/gearsim/diagnostics/kurtogram.py",
            "k = m4 / (m2 * m2) - 2.0",
            "k = m4 / (m2 * m2) - 3.0",
        ),
        "tests/diagnostics/test_kurtogram.py",
    ),
    _m(
        12,
        "kurtogram: best-band centre (i + 0.5) -> (i + 1)",
        Edit(
            "src/gearsim/diagnostics/kurtogram.py",
            "center_frequency_hz=(i_best + 0.5) * float(bandwidths[r_best]),",
            "center_frequency_hz=(i_best + 1) * float(bandwidths[r_best]),",
        ),
        "tests/diagnostics/test_kurtogram.py",
    ),
    _m(
        13,
        "detection level without the Bonferroni division",
        Edit(
            "src/gearsim/diagnostics/scoring.py",
            "level = false_alarm / max(n_tests, 1)",
            "level = false_alarm",
        ),
        "tests/diagnostics/test_verdict.py::test_false_alarm_rate_below_nominal",
    ),
    _m(
        14,
        "naming margin -log10(false_alarm) -> 0 decades (the best family always named)",
        Edit(
            "src/gearsim/diagnostics/decision.py",
            "    return -math.log10(false_alarm)\n",
            "    return 0.0\n",
        ),
        "tests/diagnostics/test_attribution.py",
    ),
    _m(
        15,
        "resume re-runs every case",
        Edit(
            "src/gearsim/dataset/runner.py",
            "todo = [c for c in cases if c.index not in done]",
            "todo = list(cases)",
        ),
        "tests/dataset/test_storage.py tests/dataset/test_reliability.py",
    ),
    _m(
        16,
        "atomic rename also on error",
        Edit(
            "src/gearsim/atomic_files.py",
            "        yield tmp\n        os.replace(tmp, target)\n    finally:\n",
            "        yield tmp\n    finally:\n        os.replace(tmp, target)\n",
        ),
        "tests/io/test_signal_files.py tests/dataset/test_storage.py",
    ),
    _m(
        17,
        "stale-partial cleanup ignores whether the writer lives",
        Edit(
            "src/gearsim/atomic_files.py",
            'stale = match["host"] == host and not _alive(int(match["pid"]))',
            'stale = match["host"] == host',
        ),
        "tests/io/test_signal_files.py tests/dataset/test_storage.py "
        "tests/dataset/test_reliability.py",
    ),
    _m(
        18,
        "diagnose --ball-mm scaled by 0.5e-3",
        Edit(
            "src/gearsim/cli/diagnose_cmd.py",
            "ball_m = None if ball_mm is None else ball_mm * 1e-3",
            "ball_m = None if ball_mm is None else ball_mm * 0.5e-3",
        ),
        "tests/diagnostics/test_diagnose_cli.py",
    ),
    _m(
        19,
        "simulate --fault-width-mm scaled by 1e-4",
        Edit(
            "src/gearsim/cli/simulate_cmd.py",
            '"fault.width_m": fault_width_mm * 1e-3',
            '"fault.width_m": fault_width_mm * 1e-4',
        ),
        "tests/cli/test_simulate_cli.py tests/cli/test_simulate_options.py",
    ),
    _m(
        20,
        "config: the last ball index refused (> -> >=)",
        Edit(
            MODELS,
            'if fault.kind == "ball" and fault.ball_index > bearing.n_balls_per_row:',
            'if fault.kind == "ball" and fault.ball_index >= bearing.n_balls_per_row:',
        ),
        "tests/config",
    ),
    _m(
        21,
        "config: clearance bounds (+-50 um) removed",
        Edit(
            MODELS,
            "clearance_m: Annotated[float, Field(ge=-50e-6, le=50e-6, allow_inf_nan=False)]",
            "clearance_m: Annotated[float, Field(allow_inf_nan=False)]",
        ),
        "tests/config",
    ),
    _m(
        22,
        "config: a spall as wide as the ball accepted (>= -> >)",
        Edit(
            MODELS,
            "if width >= bearing.ball_diameter_m:",
            "if width > bearing.ball_diameter_m:",
        ),
        "tests/config",
    ),
    _m(
        23,
        "unbalance: tangential term m e alpha with its sign flipped",
        (
            Edit(
                FORCES,
                "omega * omega * c + sign * alpha * s",
                "omega * omega * c - sign * alpha * s",
            ),
            Edit(
                FORCES,
                "omega * omega * s - sign * alpha * c",
                "omega * omega * s + sign * alpha * c",
            ),
        ),
        "tests/validation/test_speed_and_unbalance.py::test_unbalance_force_during_a_ramp_by_hand",
        compiled=True,
    ),
    _m(
        24,
        "ETDRK3 stage 2 with the full-step phi_1",
        Edit(
            "src/gearsim/integrate/modal_form.py",
            "a21 = basis.op(0.5 * h * half[1], 0.5 * h * blk_half[1])",
            "a21 = basis.op(0.5 * h * p1, 0.5 * h * blk[1])",
        ),
        "tests/integrate/test_modal.py::test_etdrk3_converges_at_third_order",
    ),
    _m(
        25,
        "dataset labels: the output shaft's speed for every bearing",
        Edit(
            "src/gearsim/dataset/plan.py",
            "        config.shaft_speed_of_bearing_hz(number),\n",
            "        config.operating.output_speed_hz,\n",
        ),
        "tests/dataset/test_spec.py",
    ),
    _m(
        26,
        "the cage comb alone named a fault (named_alone True)",
        Edit(
            "src/gearsim/diagnostics/families.py",
            '"cage", "FTF", "ftf_hz", (1, 2, 3, 4), (1, 2, 3, 4), (), "", (("h",),), 0, False',
            '"cage", "FTF", "ftf_hz", (1, 2, 3, 4), (1, 2, 3, 4), (), "", (("h",),), 0, True',
        ),
        "tests/diagnostics/test_attribution.py",
    ),
    # 27-: one for each physics test added since.
    _m(
        27,
        "rough race: the roughness pushes (+ depth) instead of relieving",
        Edit(
            FORCES,
            "delta = (dx * c_j + dy * s_j) * cos_a - clearance - rough[j]",
            "delta = (dx * c_j + dy * s_j) * cos_a - clearance + rough[j]",
        ),
        "tests/integrate/test_fault_branches.py",
        compiled=True,
    ),
    _m(
        28,
        "faulty row: the contact-angle projection dropped from the spall's change",
        Edit(FORCES, "fx += extra * cos_a * c_j", "fx += extra * c_j"),
        "tests/integrate/test_fault_branches.py",
        compiled=True,
    ),
    _m(
        29,
        "kernel cage speed without the contact angle",
        Edit(
            "src/gearsim/model/compile.py",
            "cage_speed_hz(\n            1.0, bearing.ball_diameter_m, bearing.pitch_diameter_m, "
            "bearing.contact_angle_deg\n",
            "cage_speed_hz(\n"
            "            1.0, bearing.ball_diameter_m, bearing.pitch_diameter_m, 0.0\n",
        ),
        "tests/integrate/test_fault_branches.py",
    ),
    _m(
        30,
        "kernel: every bearing on the output shaft (20:40 gears)",
        Edit(
            "src/gearsim/config/models.py",
            "                return gears.n_teeth_gear / gears.n_teeth_pinion\n",
            "                return 1.0\n",
        ),
        "tests/integrate/test_fault_branches.py",
    ),
    _m(
        31,
        "FTF without cos alpha",
        Edit(
            KINEMATICS,
            "    return 0.5 * shaft_speed_hz * (1.0 - ratio)\n",
            "    ratio = ball_diameter_m / pitch_diameter_m\n"
            "    return 0.5 * shaft_speed_hz * (1.0 - ratio)\n",
        ),
        "tests/physics/test_bearing_kinematics.py",
    ),
    _m(
        32,
        "diagnose --contact-deg ignored",
        Edit(
            "src/gearsim/cli/diagnose_cmd.py",
            "contact_deg = 0.0 if contact_deg is None else contact_deg",
            "contact_deg = 0.0",
        ),
        "tests/diagnostics/test_diagnose_cli.py",
    ),
    _m(
        33,
        "the pinion's unbalance turns at the output shaft's speed",
        Edit(
            FORCES,
            "theta_in + unb_in_phase, omega_in, ratio * alpha, 1.0)",
            "theta + unb_in_phase, omega, alpha, 1.0)",
        ),
        "tests/validation/test_speed_and_unbalance.py::test_unbalance_force_during_a_ramp_by_hand",
        compiled=True,
    ),
    _m(
        34,
        "the spall adds no relief: the ball on it keeps its healthy load (the one force field)",
        Edit(FORCES, "            extra -= _hertz(delta, kb, 1.5)\n", ""),
        "tests/regression/test_golden.py::test_physical_summaries_hold",
        compiled=True,
    ),
    _m(
        35,
        "a named family need not be carried by the random part",
        Edit(
            "src/gearsim/diagnostics/decision.py",
            "    if random_detected is False:\n",
            "    if False:\n",
        ),
        "tests/diagnostics/test_attribution.py",
    ),
    _m(
        36,
        "the families compared in one spectrum only (the first), not the median of all",
        Edit(
            "src/gearsim/diagnostics/decision.py",
            "delta = {key: float(np.median([d[key] for d in delta_v.values()])) for key in pairs}",
            "delta = {key: float([d[key] for d in delta_v.values()][0]) for key in pairs}",
        ),
        "tests/diagnostics/test_verdict.py tests/diagnostics/test_ranking_speed.py",
    ),
    _m(
        37,
        "a run-up is never order-tracked (the tracking threshold 1 % -> 1000 %)",
        Edit(
            "src/gearsim/diagnostics/varying_speed.py",
            "SPEED_CHANGE_REL = 0.01\n",
            "SPEED_CHANGE_REL = 10.0\n",
        ),
        "tests/diagnostics/test_varying_speed.py",
    ),
    _m(
        38,
        "the angle of the bearing's shaft taken as the tacho's (revolutions per pulse ignored)",
        Edit(
            "src/gearsim/diagnostics/varying_speed.py",
            "    revs = np.arange(p.size) * revs_per_pulse\n",
            "    revs = np.arange(p.size) * 1.0\n",
        ),
        "tests/diagnostics/test_varying_speed.py",
    ),
    _m(
        39,
        "a machine's body carried by one bearing only (the beam's second station dropped)",
        Edit(
            "src/gearsim/model/assembly.py",
            "                for b in body.bearings:\n"
            '                    g[d.index(f"{axis}_shaft{b}")] = -0.5\n',
            "                for b in body.bearings[:1]:\n"
            '                    g[d.index(f"{axis}_shaft{b}")] = -0.5\n',
        ),
        "tests/regression/test_golden.py tests/model/test_machines.py",
    ),
    _m(
        40,
        "a ball spall on a wandering axis meets the races on every pass",
        Edit(
            "src/gearsim/model/forces.py",
            "    return 1.0 if track >= 1.0 or draw < track else 0.0\n",
            "    return 1.0\n",
        ),
        "tests/model/test_ball_track.py",
    ),
    _m(
        41,
        "no continuation from closed clearances when Newton fails in a clearance",
        Edit(
            "src/gearsim/model/equilibrium.py",
            "        if not np.any(clearance > 0.0):\n            raise\n",
            "        raise\n",
        ),
        "tests/model/test_machines.py",
    ),
)


def _real_data() -> Path | None:
    folder = real_data_folder()
    return folder if folder is not None and folder.is_dir() else None


def _copy_checkout(dest: Path) -> None:
    files = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        check=True,
        capture_output=True,
    ).stdout.split(b"\0")
    for name in files:
        if not name:
            continue
        src = ROOT / os.fsdecode(name)
        if not src.is_file():
            continue  # deleted in the work tree
        target = dest / os.fsdecode(name)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, target)


def _apply(copy: Path, mutation: Mutation) -> str | None:
    """Mutate the copy; returns why not (a stale entry), or None."""
    texts = {}
    for edit in mutation.edits:
        path = copy / edit.path
        text = texts.get(edit.path, path.read_text(encoding="utf-8"))
        found = text.count(edit.old)
        if found != edit.count:
            return f"{edit.path}: the old text occurs {found} times, not {edit.count}"
        texts[edit.path] = text.replace(edit.old, edit.new)
    for name, text in texts.items():
        (copy / name).write_text(text, encoding="utf-8")
    return None


def _restore(copy: Path, mutation: Mutation) -> None:
    for edit in mutation.edits:
        shutil.copy2(ROOT / edit.path, copy / edit.path)  # content and time stamp


def _pytest(copy: Path, tests: tuple[str, ...], env: dict[str, str], timeout_s: float) -> int:
    cmd = [sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", "-m", "not slow"]
    try:
        out = subprocess.run(
            [*cmd, *tests], cwd=copy, env=env, capture_output=True, text=True, timeout=timeout_s
        )
    except subprocess.TimeoutExpired:
        return -1
    if out.returncode not in (0, 1):
        tail = (out.stdout + out.stderr).strip().splitlines()[-3:]
        print("      " + "\n      ".join(tail))
    return out.returncode


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", help="comma-separated mutation numbers")
    parser.add_argument("--list", action="store_true", help="print the list and stop")
    parser.add_argument("--timeout-s", type=float, default=900.0, help="per mutation")
    args = parser.parse_args(argv)
    chosen = MUTATIONS
    if args.only:
        wanted = {int(n) for n in args.only.split(",")}
        chosen = tuple(m for m in MUTATIONS if m.number in wanted)
    if args.list:
        for m in chosen:
            flags = ("compiled " if m.compiled else "") + ("real-data " if m.real_data else "")
            print(f"{m.number:3d}  {m.description}  [{flags.strip()}] {m.note}".rstrip())
            print(f"       {' '.join(m.tests)}")
        return 0

    real = _real_data()
    print(f"real recordings: {real if real else 'absent (their tests skip)'}")
    with tempfile.TemporaryDirectory(prefix="gearsim-mutate-") as tmp:
        copy = Path(tmp) / "checkout"
        shared_cache = Path(tmp) / "numba-cache"
        _copy_checkout(copy)
        env = {**os.environ, "PYTHONPATH": str(copy / "src"), "NUMBA_CACHE_DIR": str(shared_cache)}
        env.pop("GEARSIM_UPDATE_GOLDEN", None)
        env.pop("GEARSIM_UPDATE_SUMMARY", None)
        if real is not None:
            env["GEARSIM_REAL_DATA"] = str(real)
        tests = tuple(dict.fromkeys(t for m in chosen for t in m.tests))
        started = time.perf_counter()
        rc = _pytest(copy, tests, env, args.timeout_s * 4)
        took = time.perf_counter() - started
        print(f"unmutated: {'pass' if rc == 0 else f'FAIL (rc {rc})'} ({took:.0f} s)")
        if rc != 0:
            print("the listed tests must pass unmutated; nothing measured")
            return 2
        caught, missed, stale = [], [], []
        for m in chosen:
            why = _apply(copy, m)
            if why is not None:
                stale.append(m)
                print(f"{m.number:3d}  STALE        {m.description}: {why}")
                continue
            run_env = dict(env)
            if m.compiled:
                run_env["NUMBA_CACHE_DIR"] = str(Path(tmp) / f"numba-cache-{m.number}")
            started = time.perf_counter()
            try:
                rc = _pytest(copy, m.tests, run_env, args.timeout_s)
            finally:
                _restore(copy, m)
                if m.compiled:
                    shutil.rmtree(run_env["NUMBA_CACHE_DIR"], ignore_errors=True)
            took = time.perf_counter() - started
            # 1: a test failed; 2: collection or import failed (the suite fails too).
            verdict = "caught" if rc in (1, 2) else "NOT CAUGHT" if rc == 0 else f"error {rc}"
            (caught if rc in (1, 2) else missed).append(m)
            note = f"  ({m.note})" if m.note else ""
            print(f"{m.number:3d}  {verdict:<12} {m.description} [{took:.0f} s]{note}", flush=True)
    total = len(chosen)
    print(f"\ncaught {len(caught)} of {total} mutations", end="")
    if missed or stale:
        print(
            f"; not caught: {', '.join(str(m.number) for m in missed) or 'none'}"
            f"; stale: {', '.join(str(m.number) for m in stale) or 'none'}"
        )
    else:
        print()
    return 0 if len(caught) == total else 1


if __name__ == "__main__":
    sys.exit(main())
