"""``gearsim train SPEC.toml --out MODEL``: simulate a training set and fit a classifier."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from gearsim.cli.common import WorkersOpt, fail, friendly_errors, interrupt_status


def register(app: typer.Typer) -> None:
    """Add the ``train`` command to ``app``."""
    app.command("train")(train)


@friendly_errors
def train(
    spec: Annotated[
        Path,
        typer.Argument(metavar="SPEC", help="Training spec (TOML): a dataset spec plus [model]."),
    ],
    out: Annotated[Path, typer.Option("--out", "-o", help="Model file to write.")],
    dataset: Annotated[
        Path | None,
        typer.Option(
            "--dataset",
            help="Folder of the simulated training set (default: OUT.dataset); an "
            "interrupted run resumes it.",
        ),
    ] = None,
    workers: WorkersOpt = None,
    progress: Annotated[
        bool, typer.Option("--progress/--no-progress", help="Show progress bars.")
    ] = True,
) -> None:
    """Simulate SPEC's training set, fit the classifier on it and write the model to OUT.

    Example: gearsim train examples/cwru_sim2real.toml --out cwru.model
    """
    from gearsim.atomic_files import check_output_path
    from gearsim.learn.spec import load_train_spec
    from gearsim.learn.trainer import train as run_train

    if workers is not None and workers < 0:
        fail(f"--workers must be 0 or more, got {workers}")
    check_output_path(out, what="--out")
    parsed = load_train_spec(spec)
    try:
        summary = run_train(parsed, out, dataset=dataset, workers=workers, progress=progress)
    except KeyboardInterrupt as exc:
        typer.echo(
            "interrupted: no model written; the simulated cases are kept, run the same "
            "command again to finish",
            err=True,
        )
        raise typer.Exit(interrupt_status(exc)) from None
    per_class = ", ".join(f"{k}: {v}" for k, v in summary.per_class.items())
    typer.echo(
        f"{summary.model_path}: spec {summary.spec_hash}, {summary.n_records} records "
        f"({per_class}), training accuracy {summary.training_accuracy:.3f}; simulation "
        f"{summary.simulate_s:.0f} s, features {summary.features_s:.0f} s, fit "
        f"{summary.fit_s:.1f} s, total {summary.wall_s:.0f} s"
    )
