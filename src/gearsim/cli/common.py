"""Shared CLI helpers: one-line errors with exit status 2, one-line warnings, no tracebacks."""

from __future__ import annotations

import contextlib
import functools
import re
import signal
import sys
import threading
import tomllib
import warnings
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Annotated, Any, TypeVar

import typer

from gearsim.errors import GearsimError, shorten

F = TypeVar("F", bound=Callable[..., Any])

EXIT_USAGE = 2

#: ``--workers/-j`` of the commands that simulate many cases (``dataset``, ``train``).
WorkersOpt = Annotated[
    int | None,
    typer.Option(
        "--workers",
        "-j",
        help="Local worker processes [-] (default: all cores; 0: in-process).",
    ),
]


def fail(message: str) -> None:
    """Print ``error: message`` on stderr and exit with status 2.

    Parameters
    ----------
    message : str
        One line that names the option or field and the allowed range.

    Raises
    ------
    typer.Exit
        Always, with status 2.
    """
    typer.echo(f"error: {shorten(message)}", err=True)
    raise typer.Exit(EXIT_USAGE)


def option_message(message: str, names: Mapping[str, str]) -> str:
    """A library message with its argument names replaced by the CLI options they came from.

    A library refusal names its argument as the message's leading field (``out: ...``,
    ``workers: must be ...``); a snake_case argument (``shaft_speed_hz``) may also appear
    later in the message (``need shaft_speed_hz < 1108 Hz``), so it is replaced wherever it
    stands as a whole word. A plain word (``out``) is replaced only as the leading field.

    Parameters
    ----------
    message : str
        The library's one-line message.
    names : mapping of str to str
        Library argument name -> what the CLI calls it (``{"workers": "--workers"}``).

    Returns
    -------
    str
        The message, naming the options.
    """
    for name, option in names.items():
        head = re.match(rf"{re.escape(name)}(?=[:\s=])", message)
        if head:
            message = option + message[head.end() :]
        if "_" in name:
            message = re.sub(rf"(?<![\w.-]){re.escape(name)}(?!\w)", option, message)
    return message


@contextlib.contextmanager
def option_errors(names: Mapping[str, str]) -> Iterator[None]:
    """Refuse a gearsim error raised in the block in one line that names the CLI options.

    Parameters
    ----------
    names : mapping of str to str
        Library argument name -> CLI option, as for :func:`option_message`.

    Raises
    ------
    typer.Exit
        With status 2, after ``error: message`` on stderr, on a ``GearsimError``.
    """
    try:
        yield
    except GearsimError as exc:
        fail(option_message(str(exc), names))


def _one_line_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: Any = None,
    line: str | None = None,
) -> None:
    typer.echo(f"warning: {shorten(' '.join(str(message).split()))}", err=True)


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP arrived: unwound like Ctrl-C, so partial files are removed.

    Attributes
    ----------
    signum : int
        The signal; the command exits with ``128 + signum`` as the shell reports it.
    """

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum

    @property
    def exit_status(self) -> int:
        """``128 + signum`` [-]."""
        return 128 + self.signum


def interrupt_status(exc: KeyboardInterrupt) -> int:
    """The exit status for an interruption: 130 for Ctrl-C, ``128 + signum`` otherwise."""
    return exc.exit_status if isinstance(exc, Terminated) else 130


def _raise_terminated(signum: int, frame: Any) -> None:
    raise Terminated(signum)


@contextlib.contextmanager
def termination_as_interrupt() -> Iterator[None]:
    """Within the block, SIGTERM and SIGHUP unwind the command as Ctrl-C does.

    ``timeout``, systemd, docker and Slurm stop a job with SIGTERM, and closing a terminal
    sends SIGHUP; without a handler Python dies at once and leaves its partial files.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    wanted = [getattr(signal, n) for n in ("SIGTERM", "SIGHUP") if hasattr(signal, n)]
    old = {}
    for signum in wanted:
        with contextlib.suppress(ValueError, OSError):
            old[signum] = signal.signal(signum, _raise_terminated)
    try:
        yield
    finally:
        for signum, handler in old.items():
            with contextlib.suppress(ValueError, OSError):
                signal.signal(signum, handler)


def _last_resort(exc: BaseException) -> str | None:
    """One line for the failures no gearsim check foresaw, or None to let it propagate."""
    name = type(exc).__name__
    text = " ".join(str(exc).split())[:200]
    if isinstance(exc, MemoryError):
        return (
            "not enough memory for this run"
            + (f" ({text})" if text else "")
            + "; make it shorter (--duration-s, --n-samples) or smaller"
        )
    if isinstance(exc, RecursionError):
        return "an input is nested too deeply to read (arrays or tables within tables)"
    if isinstance(exc, OSError):
        from gearsim.atomic_files import describe_os_error

        return f"cannot read or write a file: {describe_os_error(exc)}"
    if name == "LinAlgError":
        return (
            f"the model's linear algebra failed ({text}): a configured value is far outside "
            "physical sense; check the values given with --set or --config"
        )
    return None


def friendly_errors(func: F) -> F:
    """Turn gearsim's errors, bad values, Ctrl-C, SIGTERM and SIGHUP into one line on stderr.

    Warnings print as one ``warning: ...`` line, without the library's source path. Memory
    exhaustion, input nested too deeply, a failed file operation and a failed factorisation
    also give one line (exit 2), not a traceback.

    Parameters
    ----------
    func : callable
        A command.

    Returns
    -------
    callable
        The command, exiting with status 2 on a ``GearsimError`` and 130 on Ctrl-C.
    """

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            with warnings.catch_warnings(), termination_as_interrupt():
                warnings.showwarning = _one_line_warning
                return func(*args, **kwargs)
        except GearsimError as exc:
            fail(str(exc))
        except KeyboardInterrupt as exc:
            what = f"stopped by {exc.args[0]}" if isinstance(exc, Terminated) else "interrupted"
            typer.echo(f"{what}: nothing was written", err=True)
            sys.exit(interrupt_status(exc))
        except Exception as exc:
            message = _last_resort(exc)
            if message is None:
                raise
            fail(message)
        return None

    return wrapper  # type: ignore[return-value]


def parse_sets(items: Sequence[str] | None) -> dict[str, Any]:
    """``--set PATH=VALUE`` options as config changes.

    A value is read as a TOML value (``0.6e-3``, ``true``, ``[1, 2]``, ``"x"``); anything else
    is taken as text, so ``--set fault.kind=outer`` needs no quotes. An empty value unsets an
    optional field (``--set solver.substeps=``).

    Parameters
    ----------
    items : sequence of str or None
        The ``--set`` values, in order.

    Returns
    -------
    dict
        Dotted field path -> value (None unsets), for :func:`gearsim.config.updated`.
    """
    changes: dict[str, Any] = {}
    for item in items or ():
        path, sep, text = item.partition("=")
        path = path.strip()
        if not sep or not path:
            fail(f"--set: expected PATH=VALUE (e.g. fault.width_m=0.6e-3), got {item!r}")
        text = text.strip()
        if not text:
            changes[path] = None
            continue
        try:
            changes[path] = tomllib.loads(f"v = {text}")["v"]
        except tomllib.TOMLDecodeError:
            changes[path] = text
    return changes


def build_config(
    preset_name: str,
    config: Path | None,
    options: dict[str, Any] | None = None,
    sets: Sequence[str] | None = None,
) -> Any:
    """The configuration of a command: preset, then ``--config``, named options, ``--set``.

    Parameters
    ----------
    preset_name : str
        ``--preset``.
    config : Path or None
        ``--config``, a TOML file.
    options : dict, optional
        Dotted field path -> value of the command's named options, in SI units; None values
        are left out.
    sets : sequence of str, optional
        ``--set PATH=VALUE`` items, applied last.

    Returns
    -------
    SimulationConfig
        The validated configuration.
    """
    from gearsim.config import load_config, preset, updated

    cfg = preset(preset_name)
    if config is not None:
        cfg = load_config(config, base=cfg)
    changes = {k: v for k, v in (options or {}).items() if v is not None}
    if changes:
        cfg = updated(cfg, changes)
    extra = parse_sets(sets)
    if extra:
        cfg = updated(cfg, extra)
    return cfg
