"""The one grammar of configuration paths: ``--set``, ``config --explain`` and dataset sweeps.

A path names a field by its dotted names: ``fault.width_m``, ``operating.output_speed_hz``.
A field of one of the numbered groups (``bearings``, ``supports``, numbered 1..4 as TOML's
``[bearings.2]``) takes the number after the group, dotted or in brackets, or ``*`` for
all four: ``bearings.2.clearance_m`` = ``bearings[2].clearance_m``, ``bearings.*.clearance_m``
= ``bearings[*].clearance_m``. Without a number (``bearings.clearance_m``) a path names the
field of every bearing only where that reads naturally: ``config --explain`` lists them; a
change (``--set``) or a sweep must say which.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from gearsim.config.errors import ConfigError

__all__ = ["NUMBERED", "N_NUMBERED", "ConfigPath", "parse_path"]

NUMBERED: tuple[str, ...] = ("bearings", "supports")
"""Groups of numbered tables (1..4 on the UNSW gearbox, one per bearing of a machine)."""

N_NUMBERED = 4
"""Tables in each numbered group at most (``gearsim.config.machine.MAX_BEARINGS``) [-]."""

_BRACKET = re.compile(r"\[([^\[\]]*)\]")


@dataclass(frozen=True)
class ConfigPath:
    """A parsed configuration path.

    Attributes
    ----------
    text : str
        The path as written.
    group : str or None
        ``bearings`` or ``supports`` for a field of a numbered group, else None.
    index : str or None
        The number (``"1"`` .. ``"4"``) or ``"*"``; None when the path gives none.
    names : tuple of str
        The field's names after the group and number (or all of them, outside a group).
    """

    text: str
    group: str | None
    index: str | None
    names: tuple[str, ...]

    @property
    def numbers(self) -> tuple[int, ...]:
        """The 1-based numbers the path covers: all four for ``*`` or no number [-]."""
        return self.numbers_of(N_NUMBERED)

    def numbers_of(self, n_tables: int) -> tuple[int, ...]:
        """The numbers the path covers on a machine of ``n_tables`` bearings [-]."""
        if self.group is None:
            return ()
        if self.index is None or self.index == "*":
            return tuple(range(1, n_tables + 1))
        return (int(self.index),)

    @property
    def field(self) -> str:
        """The dotted field without its number: ``bearings.clearance_m``, ``fault.width_m``."""
        return ".".join(((self.group,) if self.group else ()) + self.names)

    def dotted(self, n_tables: int = N_NUMBERED) -> list[str]:
        """The path once per table it covers on a machine of ``n_tables`` bearings:
        ``bearings.1.clearance_m``, ... [-]."""
        if self.group is None:
            return [self.field]
        return [".".join((self.group, str(n), *self.names)) for n in self.numbers_of(n_tables)]


def parse_path(text: str, *, need_index: bool = False) -> ConfigPath:
    """Parse a configuration path (see the module's grammar).

    Parameters
    ----------
    text : str
        The path as written.
    need_index : bool
        Refuse a field of a numbered group without its number (a change or a sweep).

    Returns
    -------
    ConfigPath

    Raises
    ------
    ConfigError
        One line starting with the path: an empty name, or a number outside ``*``, 1..4.
    """
    if not isinstance(text, str) or not text.strip():
        raise ConfigError(f"path: expected a dotted field name, got {text!r}")
    dotted = _BRACKET.sub(r".\1", text.strip())
    parts = dotted.split(".")
    if any(not p for p in parts):
        raise ConfigError(f"{text}: empty name in the path (write fault.width_m, bearings.2.x)")
    head, rest = parts[0], parts[1:]
    if head not in NUMBERED:
        return ConfigPath(text, None, None, tuple(parts))
    index: str | None = None
    if rest and (rest[0] == "*" or rest[0].isdigit()):
        index, rest = rest[0], rest[1:]
        if index != "*" and not 1 <= int(index) <= N_NUMBERED:
            raise ConfigError(
                f"{head}: keys must be {head[:-1]} numbers 1..{N_NUMBERED} or *, got "
                f"{index!r} ({text})"
            )
    elif rest and need_index:
        raise ConfigError(
            f"{text}: write {head}[*] (all four) or {head}[N] with N in 1..{N_NUMBERED}"
        )
    return ConfigPath(text, head, index, tuple(rest))
