"""The ``gearsim`` command (also ``python -m gearsim``)."""

from __future__ import annotations

import re
from collections.abc import Sequence
from importlib import import_module
from typing import Annotated, Any

import typer

from gearsim._version import __version__
from gearsim.errors import shorten

app = typer.Typer(
    name="gearsim",
    help="Simulate gearbox vibration with bearing faults, and diagnose recordings.\n\n"
    "Every quantity is in SI units unless its option name says otherwise (--fault-width-mm); "
    "`gearsim COMMAND --help` shows each command's options and an example.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    # Plain help: rich markup would eat the bracketed units ("[mm]", "[s]", "[dB]").
    rich_markup_mode=None,
    context_settings={"help_option_names": ["-h", "--help"]},
)

# Each module defines ``register(app)``; importing them is cheap (no numba, no matplotlib).
_COMMAND_MODULES = (
    "gearsim.cli.simulate_cmd",
    "gearsim.cli.diagnose_cmd",
    "gearsim.cli.compare_cmd",
    "gearsim.cli.bearings_cmd",
    "gearsim.cli.dataset_cmd",
    "gearsim.cli.train_cmd",
    "gearsim.cli.reproduce_cmd",
    "gearsim.cli.presets_cmd",
)

for _name in _COMMAND_MODULES:
    import_module(_name).register(app)

# An example for each command whose own help has none ("\b" keeps click from rewrapping).
_EXAMPLES = {
    "diagnose": (
        "gearsim simulate --fault outer --out outer.h5 && gearsim diagnose outer.h5",
        "gearsim diagnose outer.h5 --json --plots figures/",
    ),
    "dataset": (
        "gearsim dataset examples/dataset_small.toml --out data/small --dry-run",
        "gearsim dataset examples/dataset_small.toml --out data/small -j 2",
    ),
}


class _Command(typer.core.TyperCommand):
    """A command whose usage line shows a required argument as ``FILE``, not ``{FILE}``.

    typer writes required arguments in braces; gearsim's help and documentation, like
    POSIX usage lines, write them bare and optional ones in brackets.
    """

    def collect_usage_pieces(self, ctx: Any) -> list[str]:
        pieces = super().collect_usage_pieces(ctx)
        return [re.sub(r"^\{([^{}]+)\}(\.\.\.)?$", r"\1\2", p) for p in pieces]


for _info in app.registered_commands:
    if _info.cls in (None, typer.core.TyperCommand):
        _info.cls = _Command
    _doc = (_info.callback.__doc__ or "") if _info.callback is not None else ""
    if _info.name in _EXAMPLES and "Example" not in _doc and not _info.epilog:
        _info.epilog = "\b\nExamples:\n" + "\n".join(f"  {e}" for e in _EXAMPLES[_info.name])


def _print_version(value: bool) -> None:
    if value:
        typer.echo(f"gearsim {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool,
        typer.Option(
            "--version",
            callback=_print_version,
            is_eager=True,
            help="Print the version and exit.",
        ),
    ] = False,
) -> None:
    """Simulate gearbox vibration with bearing faults, and diagnose recordings."""


def main(args: Sequence[str] | None = None) -> int:
    """Run the ``gearsim`` command and return its exit status (the console script).

    Click's usage errors (a missing argument, an unknown option, a value that does not
    parse) are printed as one ``error:`` line on stderr that names the command's help, like
    gearsim's own refusals, instead of click's four-line usage block. ``gearsim`` alone
    prints its help, as before.

    Parameters
    ----------
    args : sequence of str, optional
        The arguments after ``gearsim``; default: the command line.

    Returns
    -------
    int
        0 on success, 2 for bad input, 130 when interrupted.
    """
    command = typer.main.get_command(app)
    try:
        status = command.main(args=args, prog_name="gearsim", standalone_mode=False)
    except Exception as exc:
        # Click's exceptions are recognised by their interface, not their class: typer
        # releases differ in whether they carry click itself or a copy of it.
        if not (hasattr(exc, "format_message") and hasattr(exc, "exit_code")):
            raise
        if type(exc).__name__ == "NoArgsIsHelpError":
            exc.show()  # type: ignore[attr-defined]
        else:
            ctx = getattr(exc, "ctx", None)
            hint = f" (see '{ctx.command_path} -h')" if ctx is not None else ""
            message = " ".join(exc.format_message().split())
            message = shorten(re.sub(r"\b(Value|Assertion) error, ", "", message))
            typer.echo(f"error: {message}{hint}", err=True)
        return int(exc.exit_code)
    return status if isinstance(status, int) else 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
