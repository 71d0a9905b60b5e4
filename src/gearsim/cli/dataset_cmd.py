"""``gearsim dataset SPEC.toml --out DIR``: simulate a labelled dataset (resumable)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from gearsim.cli.common import (
    WorkersOpt,
    fail,
    friendly_errors,
    interrupt_status,
    option_errors,
)

# The library's argument -> the option it came from, for the library's refusals.
_OPTIONS = {
    "out": "--out",
    "workers": "--workers",
    "dask_local": "--dask-local",
    "scheduler": "--scheduler",
}


def register(app: typer.Typer) -> None:
    """Add the ``dataset`` command to ``app``."""
    app.command("dataset")(dataset)


@friendly_errors
def dataset(
    spec: Annotated[
        Path, typer.Argument(metavar="SPEC", help="Dataset spec (TOML); see docs/datasets.md.")
    ],
    out: Annotated[
        Path, typer.Option("--out", "-o", help="Output folder (new, empty, or to resume).")
    ],
    workers: WorkersOpt = None,
    dask_local: Annotated[
        int | None,
        typer.Option(
            "--dask-local", metavar="N", help="Run on a new Dask LocalCluster of N workers."
        ),
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler", metavar="tcp://HOST:PORT", help="Run on an existing Dask cluster."
        ),
    ] = None,
    dry_run: Annotated[
        bool,
        typer.Option(
            "--dry-run", help="Validate the spec and every case, print the plan, write nothing."
        ),
    ] = False,
    progress: Annotated[
        bool, typer.Option("--progress/--no-progress", help="Show a progress bar.")
    ] = True,
) -> None:
    """Simulate every case of SPEC into DIR; run it again to finish an interrupted run."""
    from gearsim.dataset.plan import class_counts, plan_cases
    from gearsim.dataset.runner import check_backend_options, generate
    from gearsim.dataset.spec import load_spec, spec_hash

    if dask_local is not None and scheduler is not None:
        fail("give --dask-local or --scheduler, not both")
    if workers is not None and (dask_local is not None or scheduler is not None):
        fail("--workers is for the local pool; not with --dask-local or --scheduler")
    # Before the spec is planned and long before the folder is made.
    with option_errors(_OPTIONS):
        check_backend_options(workers=workers, dask_local=dask_local, scheduler=scheduler)
    parsed = load_spec(spec)
    if dry_run:
        cases = plan_cases(parsed)
        counts = ", ".join(f"{k}: {v}" for k, v in class_counts(cases).items())
        seconds = sum(c.simulated_s for c in cases)
        typer.echo(
            f"spec {spec_hash(parsed)}: {len(cases)} cases ({counts}), "
            f"{seconds:.4g} s of signal; all configurations valid"
        )
        return
    try:
        with option_errors(_OPTIONS):
            summary = generate(
                parsed,
                out,
                workers=workers,
                dask_local=dask_local,
                scheduler=scheduler,
                progress=progress,
            )
    except KeyboardInterrupt as exc:
        typer.echo(
            f"interrupted: the cases done so far are kept in {out}; "
            "run the same command again to finish",
            err=True,
        )
        raise typer.Exit(interrupt_status(exc)) from None
    line = (
        f"{summary.path}: {summary.n_ok} ok, {summary.n_failed} failed, "
        f"{summary.n_pending} pending of {summary.n_cases} cases"
    )
    if summary.n_run:
        line += (
            f"; ran {summary.n_run} on {summary.backend} in {summary.wall_s:.1f} s "
            f"({summary.throughput:.3g} simulated s per wall s)"
        )
    else:
        line += "; nothing to do"
    typer.echo(line)
    if summary.n_failed:
        typer.echo(
            f"{summary.n_failed} case(s) failed; see the status and error columns of "
            f"{summary.path / 'labels.parquet'}",
            err=True,
        )


def _standalone() -> typer.Typer:
    """``python -m gearsim.cli.dataset_cmd SPEC --out DIR``: the command without the others."""
    app = typer.Typer(add_completion=False, pretty_exceptions_enable=False)
    app.command()(dataset)
    return app


if __name__ == "__main__":  # pragma: no cover
    _standalone()()
