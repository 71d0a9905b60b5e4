"""Every configuration field carries a description and a unit, taken from its docstring."""

from __future__ import annotations

import typing

import pytest
from pydantic import BaseModel

import gearsim.config.gearbox as gearbox
import gearsim.config.machine as machine
import gearsim.config.models as models
from gearsim.config import SimulationConfig, preset
from gearsim.config.docstrings import parse_attributes
from gearsim.config.fields import explain, field_doc, leaf_fields

MODELS = [
    obj
    for module in (models, gearbox, machine)
    for obj in vars(module).values()
    if isinstance(obj, type)
    and issubclass(obj, BaseModel)
    and obj.__module__ == module.__name__
    and not obj.__name__.startswith("_")
]

# The unit a field's name promises (STYLE: the unit is in the name) and its docstring must give.
SUFFIX_UNITS = {
    "_hz": "Hz",
    "_m": "m",
    "_s": "s",
    "_deg": "deg",
    "_kg": "kg",
    "_rad": "rad",
    "_db": "dB",
    "_pa": "Pa",
    "_nm": "N m",
    "_percent": "%",
    "_kg_m": "kg m",
    "_kg_m2": "kg m^2",
    "_m_s2": "m/s^2",
    "_n_per_m": "N/m",
    "_n_s_per_m": "N s/m",
    "_n_per_m1_5": "N/m^1.5",
    "_nm_per_rad": "N m/rad",
    "_nm_s_per_rad": "N m s/rad",
}


def test_every_model_is_checked():
    assert {m.__name__ for m in MODELS} >= {"SimulationConfig", "FaultConfig", "SamplingConfig"}


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.__name__)
def test_every_field_has_a_description(model):
    for name, field in model.model_fields.items():
        assert field.description, f"{model.__name__}.{name} has no description"
    schema = model.model_json_schema()
    for name, prop in schema["properties"].items():
        assert prop.get("description"), f"{model.__name__}.{name}: none in the JSON schema"


def test_units_match_the_field_names():
    for doc in leaf_fields():
        name = doc.path.rsplit(".", 1)[-1]
        suffix = max((s for s in SUFFIX_UNITS if name.endswith(s)), key=len, default=None)
        if suffix is not None and doc.type_text != "text":
            assert doc.unit == SUFFIX_UNITS[suffix], f"{doc.path}: unit {doc.unit!r}"
        if doc.type_text in ("float", "integer"):
            assert doc.unit, f"{doc.path}: a number without a unit"


def _count_leaves(model: BaseModel) -> int:
    """Leaf fields of a model instance, walked independently of gearsim.config.fields: a
    sub-model is walked into, a tuple of sub-models item by item, an unset sub-model (the
    machine of the UNSW gearbox, a machine's absent gear pair) has none."""
    total = 0
    for name, field in type(model).model_fields.items():
        value = getattr(model, name)
        optional_model = any(
            isinstance(a, type) and issubclass(a, BaseModel)
            for a in typing.get_args(field.annotation)
        )
        if isinstance(value, BaseModel):
            total += _count_leaves(value)
        elif isinstance(value, tuple) and value and all(isinstance(v, BaseModel) for v in value):
            total += sum(_count_leaves(v) for v in value)
        elif value is None and optional_model:
            continue
        else:
            total += 1
    return total


def test_leaf_fields_are_all_the_fields():
    docs = list(leaf_fields())
    assert len(docs) == _count_leaves(SimulationConfig())
    assert len({d.path for d in docs}) == len(docs)
    cwru = preset("cwru")
    assert len(list(leaf_fields(cwru))) == _count_leaves(cwru)


def test_grouped_attribute_entries_share_text_and_split_units():
    class Example:
        """Example.

        Attributes
        ----------
        mass_kg, stiffness_n_per_m : float
            Mass m [kg] and stiffness k [N/m] of the support.
        a_m, b_m : float
            Two lengths [m].
        kind : {'x', 'y'}
            A choice.

        Notes
        -----
        not_a_field : int
        """

    docs = parse_attributes(Example)
    assert list(docs) == ["mass_kg", "stiffness_n_per_m", "a_m", "b_m", "kind"]
    assert (docs["mass_kg"].unit, docs["stiffness_n_per_m"].unit) == ("kg", "N/m")
    assert docs["a_m"].unit == docs["b_m"].unit == "m"
    assert docs["kind"].unit is None and docs["kind"].description == "A choice."


def test_explain_one_field():
    text = explain("fault.width_m")
    assert "type:        float or unset" in text
    assert "range:       >= 2e-05" in text
    assert "unit:        m" in text
    assert "Spall width" in text


def test_field_paths_of_bearings_and_groups():
    assert [d.path for d in field_doc("bearings[3].clearance_m")] == ["bearings.3.clearance_m"]
    assert len(field_doc("bearings.clearance_m")) == 4
    assert {d.path for d in field_doc("noise")} == {"noise.kind", "noise.snr_db"}
    with pytest.raises(ValueError, match=r"did you mean fault\.width_m"):
        field_doc("fault.widht_m")
