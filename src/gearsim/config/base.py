"""The base of every configuration model: frozen, strict, documented from its docstring."""

from __future__ import annotations

import types
import typing
from collections.abc import Mapping
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, model_validator

from gearsim.config.docstrings import parse_attributes

__all__ = ["FiniteFloat", "Frozen", "NonNegativeFloat", "PositiveFloat", "toml_text"]

PositiveFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]
FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]


def is_number_type(tp: Any) -> bool:
    """True for ``float``, ``int``, their optional forms and tuples of them (not ``bool``)."""
    if typing.get_origin(tp) is Annotated:
        return is_number_type(typing.get_args(tp)[0])
    if tp in (int, float):
        return True
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        return bool(args) and all(is_number_type(a) for a in args)
    if origin is tuple:
        args = [a for a in typing.get_args(tp) if a is not Ellipsis]
        return bool(args) and all(is_number_type(a) for a in args)
    return False


def toml_text(value: object) -> str:
    return str(value).lower() if isinstance(value, bool) else repr(value)


class Frozen(BaseModel):
    """Base: immutable, unknown keys rejected, NaN/inf rejected, assignment validated.

    Booleans and strings are refused where a number is expected (pydantic's lax mode would
    read ``true`` as 1 Hz). Each subclass's fields take their ``description`` and unit from
    the ``Attributes`` section of the class docstring (``gearsim.config.docstrings``), so the
    JSON schema, ``gearsim config`` and ``gearsim config --explain`` show the same text.
    """

    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)

    @classmethod
    def __pydantic_init_subclass__(cls, **kwargs: Any) -> None:
        super().__pydantic_init_subclass__(**kwargs)
        docs = parse_attributes(cls)
        for name, field in cls.model_fields.items():
            doc = docs.get(name)
            text = doc.description if doc is not None else ""
            if not text:
                # A sub-model documented by its own class: its docstring's first line.
                sub = field.annotation
                if typing.get_origin(sub) is tuple:
                    sub = typing.get_args(sub)[0]
                if isinstance(sub, type) and sub.__doc__:
                    text = sub.__doc__.strip().splitlines()[0]
            field.description = text
            if doc is not None and doc.unit is not None:
                field.json_schema_extra = {"unit": doc.unit}
        cls.__number_fields = frozenset(  # type: ignore[attr-defined]
            name for name, field in cls.model_fields.items() if is_number_type(field.annotation)
        )
        cls.model_rebuild(force=True)

    @model_validator(mode="before")
    @classmethod
    def _numbers_are_numbers(cls, data: Any) -> Any:
        if isinstance(data, Mapping):
            for name in getattr(cls, "_Frozen__number_fields", ()):
                value = data.get(name)
                for item in value if isinstance(value, list | tuple) else (value,):
                    if isinstance(item, bool | str):
                        raise ValueError(f"{name}: must be a number, got {toml_text(item)}")
        return data
