"""Training specs: the [model] table is validated in one line naming the field."""

from __future__ import annotations

import pytest

from gearsim.config import ConfigError
from gearsim.learn.spec import load_train_spec

from .conftest import TINY_SPEC


def test_tiny_spec_parses(tiny_spec):
    spec = load_train_spec(tiny_spec)
    assert spec.feature_fs_hz == (48000.0, 12000.0)
    assert [spec.decimation(f) for f in spec.feature_fs_hz] == [1, 4]
    assert spec.definition.block_s == 0.25
    assert spec.dataset.n_cases == 8
    assert len(spec.hash()) == 16


def test_the_hash_follows_the_model_table(tmp_path):
    a, b = tmp_path / "a.toml", tmp_path / "b.toml"
    a.write_text(TINY_SPEC)
    b.write_text(TINY_SPEC.replace("regularisation_c = 1.0", "regularisation_c = 0.5"))
    assert load_train_spec(a).hash() != load_train_spec(b).hash()
    assert load_train_spec(a).hash() == load_train_spec(a).hash()


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("[48000.0, 12000.0]", "[48000.0, 10000.0]", "model.feature_fs_hz: 10000 Hz must be"),
        ("[48000.0, 12000.0]", "[96000.0]", "model.feature_fs_hz: 96000 Hz must be"),
        ("[48000.0, 12000.0]", "[12000.0, 12000.0]", "given twice"),
        ("[48000.0, 12000.0]", "[]", "model.feature_fs_hz: must be a non-empty list"),
        ("regularisation_c = 1.0", "regularisation_c = 0.0", "model.regularisation_c: must be in"),
        ("regularisation_c = 1.0", "regularisation = 1.0", "model.regularisation: unknown key"),
        ("block_s = 0.25", "block_s = 0.01", "model.features.block_s: must be in [0.1, 10] s"),
        ("block_s = 0.25", "blocks = 0.25", "model.features.blocks: unknown field"),
        (
            "max_duration_s = 0.5",
            "max_duration_s = 0.5\nindicators = 1",
            "model.features.indicators: must be true or false",
        ),
        (
            'count = 2\n[[classes]]\nfault = "inner"',
            'count = 0\n[[classes]]\nfault = "inner"',
            "classes",
        ),
    ],
)
def test_bad_fields_are_named(tmp_path, old, new, message):
    assert old in TINY_SPEC
    path = tmp_path / "bad.toml"
    path.write_text(TINY_SPEC.replace(old, new, 1))
    with pytest.raises(ConfigError) as info:
        load_train_spec(path)
    assert message in str(info.value)
    assert "\n" not in str(info.value)
