"""Every leaf field of a configuration: its path, type, range, unit and description.

``gearsim config`` prints the whole configuration with these, and ``gearsim config --explain
FIELD`` one field. Descriptions and units come from the models' docstrings (see
``gearsim.config.docstrings``), set on each pydantic field, so the JSON schema says the same.
"""

from __future__ import annotations

import difflib
import re
import types
import typing
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import annotated_types
import tomli_w
from pydantic import BaseModel

from gearsim.config.docstrings import first_sentence, strip_units
from gearsim.config.errors import ConfigError
from gearsim.config.models import SimulationConfig
from gearsim.config.paths import parse_path

__all__ = ["FieldDoc", "commented_toml", "explain", "field_doc", "leaf_fields"]


@dataclass(frozen=True)
class FieldDoc:
    """What there is to know about one leaf field.

    Attributes
    ----------
    path : str
        Dotted path (``fault.width_m``; ``bearings.2.clearance_m`` for bearing 2).
    type_text : str
        The accepted values in words (``float``, ``one of 'pink', 'white', 'off'``).
    range_text : str
        The allowed range (``> 0 and <= 0.001``), or '' when there is none.
    unit : str or None
        The unit (``m``, ``Hz``, ``-`` for a pure number); None for words and switches.
    description : str
        The docstring's description.
    optional : bool
        True when the field may be unset (None; written as a comment in TOML).
    value : object
        Its value in the configuration it was read from.
    """

    path: str
    type_text: str
    range_text: str
    unit: str | None
    description: str
    optional: bool
    value: Any

    @property
    def summary(self) -> str:
        """One line: ``[unit] first sentence`` of the description."""
        plain = strip_units(self.description)
        text = first_sentence(plain)
        if self.value is None:
            # What unset means is what a reader of a commented-out line needs.
            rest = plain[len(text) :].strip()
            while rest and "None" not in text:
                sentence = first_sentence(rest)
                if "None" in sentence:
                    text = f"{text} {sentence}"
                    break
                rest = rest[len(sentence) :].strip()
        if self.type_text.startswith("one of"):
            text = f"{self.type_text}. {text}"
        return f"[{self.unit}] {text}" if self.unit else text


def _strip_optional(tp: Any) -> tuple[Any, bool]:
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if len(args) < len(typing.get_args(tp)) and len(args) == 1:
            return args[0], True
    return tp, False


def _constraints(tp: Any, field_metadata: list[Any]) -> list[Any]:
    found = list(field_metadata)
    if typing.get_origin(tp) is Annotated:
        for meta in typing.get_args(tp)[1:]:
            found.extend(getattr(meta, "metadata", [meta]))
    return found


def _base(tp: Any) -> Any:
    return typing.get_args(tp)[0] if typing.get_origin(tp) is Annotated else tp


def _describe_type(tp: Any, metadata: list[Any]) -> tuple[str, str]:
    """(type in words, range in words) of an annotation without its Optional."""
    base = _base(tp)
    if typing.get_origin(base) is Literal:
        return "one of " + ", ".join(repr(a) for a in typing.get_args(base)), ""
    if typing.get_origin(base) is tuple:
        args = typing.get_args(base)
        if len(args) == 2 and args[1] is Ellipsis:
            word, rng = _describe_type(args[0], [])
            return f"list of {word}s", rng
        word, rng = _describe_type(args[0], [])
        return f"{len(args)} {word}s", rng
    word = {float: "float", int: "integer", bool: "true or false", str: "text"}.get(
        base, getattr(base, "__name__", str(base))
    )
    parts = []
    for meta in _constraints(tp, metadata):
        for cls, attr, sign in (
            (annotated_types.Gt, "gt", ">"),
            (annotated_types.Ge, "ge", ">="),
            (annotated_types.Lt, "lt", "<"),
            (annotated_types.Le, "le", "<="),
        ):
            if isinstance(meta, cls):
                parts.append(f"{sign} {getattr(meta, attr):g}")
    return word, " and ".join(p for p in parts if p)


def _is_model(tp: Any) -> bool:
    return isinstance(tp, type) and issubclass(tp, BaseModel)


def leaf_fields(config: SimulationConfig | None = None) -> Iterator[FieldDoc]:
    """Every leaf field of ``config`` (default: the 'unsw' preset), in declaration order.

    Sub-models are walked into; the per-bearing tuples give one entry per bearing
    (``bearings.1.n_balls_per_row`` ... ``bearings.4.damping_n_s_per_m``).
    """
    yield from _walk(config if config is not None else SimulationConfig(), "")


def _walk(model: BaseModel, prefix: str) -> Iterator[FieldDoc]:
    for name, field in type(model).model_fields.items():
        value = getattr(model, name)
        path = f"{prefix}{name}"
        tp, optional = _strip_optional(field.annotation)
        if typing.get_origin(tp) is typing.Annotated and not optional:
            tp = typing.get_args(tp)[0]
        if _is_model(tp):
            if value is not None:  # an unset machine: the UNSW gearbox of rig and gears
                yield from _walk(value, path + ".")
            continue
        if typing.get_origin(tp) is tuple and _is_model(typing.get_args(tp)[0]):
            for k, item in enumerate(value, start=1):
                yield from _walk(item, f"{path}.{k}.")
            continue
        metadata = list(field.metadata)
        if optional:
            metadata = _constraints(field.annotation, []) + metadata
            inner = next(a for a in typing.get_args(field.annotation) if a is not type(None))
            type_text, range_text = _describe_type(inner, metadata)
        else:
            type_text, range_text = _describe_type(field.annotation, metadata)
        extra = field.json_schema_extra if isinstance(field.json_schema_extra, dict) else {}
        stated = extra.get("unit")
        unit = stated if isinstance(stated, str) else None
        if unit is None and (
            type_text in ("float", "integer") or type_text.endswith(("floats", "integers"))
        ):
            unit = "-"
        yield FieldDoc(
            path=path,
            type_text=type_text,
            range_text=range_text,
            unit=unit,
            description=field.description or "",
            optional=optional,
            value=value,
        )


def field_doc(path: str, config: SimulationConfig | None = None) -> list[FieldDoc]:
    """The leaf fields that ``path`` names.

    ``path`` is a leaf (``fault.width_m``, ``bearings.2.clearance_m``), a field of every
    bearing (``bearings.clearance_m``), or a group (``fault``, ``bearings.2``).

    Raises
    ------
    ConfigError
        Unknown path, with the closest known names.
    """
    docs = list(leaf_fields(config))
    ref = parse_path(path)  # the grammar of gearsim.config.paths
    # A field of a numbered group without its number, or with *, is that of every table.
    targets = ref.dotted()
    found = [d for d in docs if any(d.path == t or d.path.startswith(t + ".") for t in targets)]
    if found:
        return found
    key = targets[0]
    names = sorted({re.sub(r"\.\d+\.", ".", d.path) for d in docs})
    close = difflib.get_close_matches(re.sub(r"\.\d+\.", ".", key), names, n=3, cutoff=0.5)
    hint = f"; did you mean {', '.join(close)}?" if close else "; see `gearsim config`"
    raise ConfigError(f"{path}: unknown config field{hint}")


def _toml_value(value: Any) -> str:
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, BaseModel):  # an accelerometer of ``sensors``: an inline table
        items = value.model_dump(mode="json").items()
        return "{ " + ", ".join(f"{k} = {_toml_value(v)}" for k, v in items if v is not None) + " }"
    return tomli_w.dumps({"v": value}).split("=", 1)[1].strip()


def commented_toml(config: SimulationConfig | None = None) -> str:
    """TOML of every leaf field, each with its unit and a one-line description.

    Fields that are unset (None, which TOML cannot hold) are written as comments saying what
    unset means; the text loads back (``load_config``) to the same configuration.
    """
    docs = _leaves_first(list(leaf_fields(config)), 0)
    unused = _unused_sections(config)
    docs = [d for d in docs if d.path.split(".")[0] not in unused]
    width = 44
    lines: list[str] = [f"# [{name}]: not used by this machine" for name in unused]
    section: str | None = None
    for d in docs:
        table, _, name = d.path.rpartition(".")
        if table != section:
            lines.append("")
            lines.append(_table_header(table))
            section = table
        if d.value is None:
            text = f"# {name} = (unset)"
            comment = d.summary
        else:
            text = f"{name} = {_toml_value(d.value)}"
            comment = d.summary
        lines.append(f"{text:<{width}}  # {comment}" if comment else text)
    return "\n".join(lines).lstrip("\n") + "\n"


def _unused_sections(config: SimulationConfig | None) -> tuple[str, ...]:
    """Sections a machine does not read: ``rig`` (the UNSW gearbox's) with a ``machine``,
    ``gears`` without its gear pair."""
    if config is None or config.machine is None:
        return ()
    return ("rig",) if config.machine.gear_pair is not None else ("rig", "gears")


def _leaves_first(docs: list[FieldDoc], depth: int) -> list[FieldDoc]:
    """``docs`` with each table's own fields before its sub-tables (TOML cannot return to a
    table after a sub-table), tables in the order they first appear."""
    own = [d for d in docs if d.path.count(".") == depth]
    groups: dict[str, list[FieldDoc]] = {}
    for d in docs:
        if d.path.count(".") > depth:
            groups.setdefault(d.path.split(".")[depth], []).append(d)
    return own + [d for group in groups.values() for d in _leaves_first(group, depth + 1)]


def _table_header(table: str) -> str:
    """The TOML header of a table path: an entry of a list of tables (``bearings.2``,
    ``machine.shafts.1.stations.2``) is ``[[bearings]]``, ``[[machine.shafts.stations]]``."""
    if not table:
        return ""
    parts = table.split(".")
    name = ".".join(p for p in parts if not p.isdigit())
    if not parts[-1].isdigit():
        return f"[{name}]"
    note = f"  # bearing {parts[-1]}" if parts[0] in ("bearings", "supports") else ""
    return f"[[{name}]]{note}"


def explain(path: str, config: SimulationConfig | None = None) -> str:
    """Text about the field(s) ``path`` names: type, range, unit, value and description."""
    cfg = config if config is not None else SimulationConfig()
    default = {d.path: d.value for d in leaf_fields(SimulationConfig())}
    out = []
    for d in field_doc(path, cfg):
        shown = "(unset)" if d.value is None else _toml_value(d.value)
        base = default.get(d.path)
        lines = [
            d.path,
            f"  type:        {d.type_text}{' or unset' if d.optional else ''}",
            f"  range:       {d.range_text or 'any'}",
            f"  unit:        {d.unit or '(none)'}",
            f"  default:     {'(unset)' if base is None else _toml_value(base)} (preset 'unsw')",
            f"  value:       {shown}",
            f"  description: {d.description}",
        ]
        out.append("\n".join(lines))
    return "\n\n".join(out) + "\n"
